/**
 * @file sph_case_parameters.h
 * @brief The case file's SPH subsections: declared here, in the coupling
 *        library, because the SPH library must not know deal.II's
 *        ParameterHandler.  Parsing fills a plain sph::CaseDescription.
 *
 * Layout (every entry has a doc string with units; `seepfail params`):
 * @code
 * set Analysis = sph
 * subsection SPH
 *   set Dimension        = 2
 *   set End time         = 0.3                  # [s]
 *   set Particle spacing = 0.0014288            # dp [m]
 *   set Domain           = 0,0 ; 0.28575,0.2    # lower ; upper [m]
 *   set Tank             = 0,0 ; 0.28575,0.2    # open tank walls around it
 *   set Wall boxes       = x,y ; x,y | ...      # solid blocks
 *   set Wall polylines   = x,y ; x,y ; x,y | ...# fluid on the left
 *   set Fill boxes       = water: 0,0 ; 0.05715,0.1143 | air: ...
 *   set Fill polygons    = water: x,y ; x,y ; x,y | ...
 *   set Fill spheres     = air: 0.03,0.03 ; 0.01
 *   set Pressure boundaries = water: 0,-0.01 ; 0.1,0 ; 0 ; 0:490, 10:735
 *                             # options: ; closed ; soil ; inflow -y
 *   subsection Soil      # used where a fill names 'soil' (P3 2.4-2.5):
 *                        # Specific gravity, Porosity (from), Relative
 *                        # density, Hydraulic conductivity, Young's modulus,
 *                        # Poisson's ratio, Friction coefficient, ...
 *   subsection Water     # Model, Density, Speed of sound, Exponent, ...
 *   subsection Air       # Model, Density, Reference pressure, Cohesion,
 *                        # Surface tension, ...
 *   subsection Numerics  # Density model, Pressure gradient, Wall condition,
 *                        # Artificial viscosity alpha, XSPH epsilon, CFL ...
 *   subsection Output    # Output interval, Checkpoint interval, Restart file
 * end
 * @endcode
 * Inconsistent input (a fill outside the domain, too few wall layers for
 * the kernel support, an unknown phase) throws std::runtime_error naming
 * the entry.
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
   * @param with_soil add the soil phase even if no fill names it (the
   *        staged analysis seeds the soil itself)
   */
  sph::CaseDescription
  parse_sph_parameters(dealii::ParameterHandler    &prm,
                       const std::filesystem::path &case_directory,
                       bool                         with_soil = false);
} // namespace seepfail::coupling

#endif
