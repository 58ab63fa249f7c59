#ifndef SEEPFAIL_COUPLING_COMPARISON_H
#define SEEPFAIL_COUPLING_COMPARISON_H

/**
 * @file
 * @brief `seepfail compare`: the FEM-only, full-domain SPH and staged
 * analyses of one sheet-pile test side by side (DESIGN §5, issue 7).
 *
 * The three answers to "at which water-level difference does the ground
 * next to the pile fail?":
 *  - FEM only: the head at which Terzaghi's prism safety factor reaches 1
 *    (plain and with side friction), from the FEM part of the staged case
 *    run on its own (same mesh, same hydrograph);
 *  - full-domain SPH: the seed's P3 3.4.1 analysis, one run per held head
 *    (the reservoir filled to tailwater + dH), raised in steps until the
 *    ground fails; the failure head is bracketed by the last head that
 *    stood and the first that failed;
 *  - staged: the FEM raises the head, the SPH computes the failure of the
 *    hand-off region (staged_analysis.h).
 * with the wall time of each and the experiment's critical head.
 */

#include <seepfail/common/run_directory.h>
#include <seepfail/sph/case_description.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace seepfail::coupling
{
  struct ComparisonOptions
  {
    /** The staged case (Analysis = staged); its FEM part is also the
     *  FEM-only analysis. */
    std::filesystem::path staged_case;
    /** The full-domain SPH case (Analysis = sph) of the same tank, with a
     *  failure monitor and an upstream probe. */
    std::filesystem::path sph_case;
    /** Held heads dH [m] for the full-domain SPH, ascending; empty: from
     *  the staged analysis's first hand-off head in steps of head_step. */
    std::vector<double> heads;
    double              head_step    = 0.005; ///< [m] (the seed's last steps)
    unsigned            max_sph_runs = 8;     ///< full-domain holds at most
    /** Skip the full-domain SPH (the slow part). */
    bool skip_full_domain = false;
  };

  /** One analysis's answer. */
  struct ComparisonRow
  {
    std::string analysis;
    /** The failure head dH [m]; NaN if the ground did not fail. */
    double failure_head = std::numeric_limits<double>::quiet_NaN();
    /** The highest head that stood [m]; NaN if none was run. */
    double      last_standing = std::numeric_limits<double>::quiet_NaN();
    double      wall_s        = 0; ///< wall time [s]
    unsigned    runs          = 0; ///< SPH runs (holds or hand-offs)
    std::string note;
  };

  struct ComparisonResult
  {
    std::vector<ComparisonRow> rows;
    double measured_head = 0; ///< the experiment's [m] (0: not given)
  };

  /**
   * Fill the upstream reservoir of a full-domain sheet-pile case to
   * tailwater + @p dH: the water fill box above the ground (the prism's
   * top) whose x-range contains the centre of the failure monitor's
   * upstream probe.  The tailwater level is Numerics/Initial water level.
   * Throws std::invalid_argument naming what is missing.
   */
  void
  hold_reservoir_at(sph::CaseDescription &d, double dH);

  /**
   * Run the three analyses into @p output (subfolders fem/, staged/,
   * sph_dH_NNNmm/), write compare.csv and the summary's results, print a
   * line per analysis to @p log while they run, and return the rows.
   * @p figures is called on each finished sub-run (may be empty).
   */
  ComparisonResult
  run_comparison(const ComparisonOptions                   &options,
                 const std::filesystem::path               &output,
                 const std::string                         &version,
                 std::ostream                              &log,
                 MPI_Comm                                   communicator,
                 const std::function<void(RunDirectory &)> &figures = {});

  /** The table: analysis, failure head, bracket, wall time, vs the
   *  experiment and vs the full-domain SPH. */
  void
  print_comparison(const ComparisonResult &result, std::ostream &out);
} // namespace seepfail::coupling

#endif
