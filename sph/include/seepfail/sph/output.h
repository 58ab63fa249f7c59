/**
 * @file output.h
 * @brief Particle snapshots as HDF5 files with one XDMF index (ParaView:
 *        open the .xdmf, choose the Xdmf3 reader), diagnostics as CSV.
 */
#ifndef SEEPFAIL_SPH_OUTPUT_H
#define SEEPFAIL_SPH_OUTPUT_H

#include <seepfail/common/csv.h>
#include <seepfail/common/run_directory.h>
#include <seepfail/sph/solver.h>

#include <string>
#include <vector>

namespace seepfail::sph
{
  /**
   * @brief Writes `<prefix>_NNNNN.h5` snapshots (position and vectors padded
   *        to 3 components, scalars, phase, kind, id) and rewrites
   *        `<prefix>.xdmf` after each one; every file goes through a
   *        temporary and a rename.
   */
  template <int dim>
  class ParticleSnapshots
  {
  public:
    /** @brief Snapshots in @p run named after @p prefix. */
    ParticleSnapshots(RunDirectory &run, std::string prefix = "particles");

    /** @brief Write the current state of @p solver. */
    void
    write(const Solver<dim> &solver);

    /** @brief Number of snapshots written. */
    std::size_t
    n_snapshots() const
    {
      return entries.size();
    }

  private:
    struct Entry
    {
      double      time;
      std::size_t n;
      std::string file;
    };
    RunDirectory      &run;
    std::string        prefix;
    std::vector<Entry> entries;
  };

  /** @brief Read one dataset of a snapshot back (tests). */
  std::vector<double>
  read_snapshot_dataset(const std::filesystem::path &file,
                        const std::string           &name);

  /** @brief The diagnostics CSV (time series, one row per output). */
  template <int dim>
  class DiagnosticsTable
  {
  public:
    /** @brief Table in @p file with one mass column per phase. */
    DiagnosticsTable(const std::filesystem::path        &file,
                     const std::vector<PhaseProperties> &phases);
    /** @brief Append a row and flush the file atomically. */
    void
    add(const Diagnostics<dim> &d);

  private:
    CsvTable table;
  };
} // namespace seepfail::sph

#endif
