/**
 * @file geometry.h
 * @brief Particles of a case: fluid fills, dummy walls, pressure layers.
 */
#ifndef SEEPFAIL_SPH_GEOMETRY_H
#define SEEPFAIL_SPH_GEOMETRY_H

#include <seepfail/sph/case_description.h>
#include <seepfail/sph/solver.h>

namespace seepfail::sph
{
  /** @brief Index of phase @p name in @p description.phases.
   *  @throws std::runtime_error naming @p entry. */
  std::uint8_t
  phase_index(const CaseDescription &description,
              const std::string     &name,
              const std::string     &entry);

  /**
   * @brief Particles on the lattice \f$ x = x_{domain} + (k + 1/2) dp \f$:
   *        fluid where a fill region covers the point (last one wins),
   *        dummy particles in the skin of the wall boxes (up to wall_layers
   *        deep, each with the normal and depth to the nearest free lattice
   *        point), layers along the wall polylines, fixed particles in the
   *        pressure boxes.  With hydrostatic initialisation the density of
   *        each fluid particle follows from the weight of the column above.
   */
  template <int dim>
  ParticleSet<dim>
  build_particles(const CaseDescription &description);

  /**
   * @brief Wall boxes of an open-top tank whose inside is @p inside: a
   *        floor and side walls (four in 3D) of @p thickness [m], reaching
   *        @p thickness above the top of @p inside.
   */
  std::vector<Box>
  open_tank_walls(const Box &inside, double thickness, unsigned int dim);

  /** @brief Solver parameters of a description. */
  template <int dim>
  SolverParameters<dim>
  solver_parameters(const CaseDescription &description);
} // namespace seepfail::sph

#endif
