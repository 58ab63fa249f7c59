/**
 * @file seepage_output.h
 * @brief Postprocessors of the seepage solution: VTU/PVD fields, phreatic
 *        line, exit gradient, safety factors, probes, boundary fluxes and
 *        water balance, written over time into a RunDirectory.
 */
#ifndef SEEPFAIL_FEM_SEEPAGE_OUTPUT_H
#define SEEPFAIL_FEM_SEEPAGE_OUTPUT_H

#include <seepfail/common/csv.h>
#include <seepfail/common/run_directory.h>
#include <seepfail/fem/richards_problem.h>

#include <deal.II/lac/vector.h>

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace seepfail::fem
{
  /** @brief Terzaghi (1943) prism check downstream of a sheet pile. */
  struct PrismResult
  {
    double mean_excess_head  = 0; ///< h_a on the prism base [m]
    double critical_gradient = 0; ///< i_cr of the prism soil [-]
    /** @brief \f$FS = W'/U = i_{cr} D / h_a\f$ for a prism D deep and D/2
     *         wide (Terzaghi 1943, Theoretical Soil Mechanics §XI). */
    double safety_factor = 0;
    /** @brief With friction \f$\tfrac12 K_0 \tan\phi'\,\gamma' D^2\f$ on
     *         the free vertical face: \f$FS (1 + K_0\tan\phi')\f$. */
    double safety_factor_friction = 0;
  };

  /**
   * @brief Writes the postprocessed quantities of a RichardsProblem; every
   *        method is collective over the problem's communicator, only the
   *        writer rank touches files.
   */
  /** @brief Throws std::runtime_error naming the entry when a point probe,
   *         a whole line probe or the Terzaghi prism's base lies outside the
   *         mesh of @p problem (after its setup(); collective).  The
   *         SeepageOutput constructor calls it before any file is written,
   *         `seepfail check` without running. */
  template <int dim>
  void
  check_postprocessing_geometry(const RichardsProblem<dim> &problem);

  template <int dim>
  class SeepageOutput
  {
  public:
    SeepageOutput(const RichardsProblem<dim> &problem, RunDirectory &run);

    /** @brief Write everything enabled for the current time. */
    void
    write();

    /** @brief Key results into the run summary (after the last write). */
    void
    finish();

    /** @brief ψ = 0 segments (x1, z1, x2, z2) [m] on every rank (2D). */
    std::vector<std::array<double, 4>>
    phreatic_segments() const;

    /** @brief Highest ψ = 0 crossing above @p x [m], NaN if none (2D). */
    static double
    water_table_height(const std::vector<std::array<double, 4>> &segments,
                       double                                    x);

    /** @brief (x, z, i_up = -dh/dz, |i|) at the face quadrature points of
     *         @p group, sorted by x, on every rank. */
    std::vector<std::array<double, 4>>
    exit_gradient(const std::string &group) const;

    /** @brief Smallest local FS = i_cr / i_up over cell centres where the
     *         flow is upward (i_up > 0); infinity if none. */
    double
    min_local_safety_factor() const;

    /** @brief The Terzaghi prism of the Postprocessing entries. */
    PrismResult
    terzaghi_prism() const;

    /**
     * @brief Write @p field (one value per active cell, indexed by
     *        active_cell_index()) into every VTU from now on as @p name.
     *        The vector must outlive this object; its values are read at
     *        each write.
     */
    void
    add_cell_field(const std::string &name, const dealii::Vector<float> &field)
    {
      cell_fields.emplace_back(name, &field);
    }

  private:
    std::string
    numbered(const std::string &stem, const std::string &ext) const;
    void
    write_vtu();
    /** Cell-centre samples (2D) into fem_field_NNNN.csv. */
    void
    write_field_samples();

    const RichardsProblem<dim>                 &problem;
    RunDirectory                               &run;
    const PostprocessingParameters             &post;
    unsigned int                                counter = 0;
    std::vector<std::pair<double, std::string>> pvd;
    std::unique_ptr<CsvTable> fluxes, probes, water_table, safety;
    /** (head difference [m], prism FS, FS with side friction) per output. */
    std::vector<std::array<double, 3>> prism_history;
    /** Extra cell data of the VTU (name, values per active cell). */
    std::vector<std::pair<std::string, const dealii::Vector<float> *>>
      cell_fields;

    /** Largest total head prescribed at time @p t less the tailwater [m]. */
    double
           head_difference(double t) const;
    double max_exit_gradient = 0;
  };
} // namespace seepfail::fem

#endif
