/**
 * @file seepage_analysis.h
 * @brief Entry points of the FEM seepage analysis used by the case file and
 *        the staged analysis (the contract between fem/ and coupling/).
 */
#ifndef SEEPFAIL_FEM_SEEPAGE_ANALYSIS_H
#define SEEPFAIL_FEM_SEEPAGE_ANALYSIS_H

#include <seepfail/common/run_directory.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <filesystem>

namespace seepfail::fem
{
  /**
   * @brief All parameters of an FEM seepage analysis, read from the case
   *        file's FEM subsections.
   */
  struct SeepageParameters
  {
    /** @brief Declare every FEM subsection and entry (with units). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * @brief Read the entries.
     * @param case_directory folder of the case file; relative paths (mesh,
     *        tables) are resolved against it.
     */
    void
    parse_parameters(dealii::ParameterHandler     &prm,
                     const std::filesystem::path &case_directory);

    /**
     * @brief Checks that need more than one entry or a file (the mesh exists
     *        and has the physical groups the case names, soils are
     *        consistent...).  Throws std::runtime_error with a message that
     *        names the entry and what is allowed.  No computation.
     */
    void
    validate() const;

    /** @brief Spatial dimension of the analysis (2 or 3). */
    unsigned int dim = 2;
  };

  /**
   * @brief Run the FEM seepage analysis described by @p parameters, writing
   *        results into @p run and key results into its summary.
   */
  void
  run_seepage_analysis(const SeepageParameters &parameters,
                       RunDirectory            &run,
                       MPI_Comm                 communicator);
} // namespace seepfail::fem

#endif
