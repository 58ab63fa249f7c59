// The soil phase of the case file: used by sph_case_parameters.cc only.
#ifndef SEEPFAIL_COUPLING_SPH_SOIL_PARAMETERS_H
#define SEEPFAIL_COUPLING_SPH_SOIL_PARAMETERS_H

#include <seepfail/sph/materials.h>

#include <deal.II/base/parameter_handler.h>

namespace seepfail::coupling
{
  /** @brief Declare the entries of subsection SPH/Soil (seed defaults, P3
   *         2.4, units in the doc strings). */
  void
  declare_soil(dealii::ParameterHandler &prm);

  /**
   * @brief The soil phase from subsection SPH/Soil; grain density G_s
   *        @p rho_water [kg/m^3], porosity from n0 or from the relative
   *        density.  Throws std::runtime_error naming 'Soil/<entry>' and
   *        what is allowed.
   */
  sph::PhaseProperties
  parse_soil(dealii::ParameterHandler &prm, double rho_water);
} // namespace seepfail::coupling

#endif
