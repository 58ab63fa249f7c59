/**
 * @file sph_case_parameters.h
 * @brief The case file's SPH subsections: declared here, in the coupling
 *        library, because the SPH library must not know deal.II's
 *        ParameterHandler.  Parsing fills a plain sph::CaseDescription.
 */
#ifndef SEEPFAIL_COUPLING_SPH_CASE_PARAMETERS_H
#define SEEPFAIL_COUPLING_SPH_CASE_PARAMETERS_H

#include <seepfail/sph/case_description.h>

#include <deal.II/base/parameter_handler.h>

#include <filesystem>

namespace seepfail::coupling
{
  /** @brief Declare the SPH subsections and entries (with units). */
  void
  declare_sph_parameters(dealii::ParameterHandler &prm);

  /**
   * @brief Read the SPH entries into a description; throws
   *        std::runtime_error naming the entry on inconsistent input.
   */
  sph::CaseDescription
  parse_sph_parameters(dealii::ParameterHandler     &prm,
                       const std::filesystem::path &case_directory);
} // namespace seepfail::coupling

#endif
