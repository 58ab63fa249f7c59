/**
 * @file case_description.h
 * @brief Plain description of a standalone SPH case (no deal.II types): the
 *        case file's SPH subsections are read into it by the coupling
 *        library, which owns the ParameterHandler.
 */
#ifndef SEEPFAIL_SPH_CASE_DESCRIPTION_H
#define SEEPFAIL_SPH_CASE_DESCRIPTION_H

#include <seepfail/common/run_directory.h>

namespace seepfail::sph
{
  /** @brief Everything a standalone SPH run needs. */
  struct CaseDescription
  {
    /** @brief Spatial dimension (2 or 3). */
    unsigned int dim = 2;
    /** @brief Simulated end time [s]. */
    double end_time = 1.0;
  };

  /** @brief Run a standalone SPH case, writing into @p run. */
  void
  run_case(const CaseDescription &description, RunDirectory &run);
} // namespace seepfail::sph

#endif
