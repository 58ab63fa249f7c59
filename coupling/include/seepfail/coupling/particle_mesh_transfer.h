/**
 * @file particle_mesh_transfer.h
 * @brief The two directions of the hand-off between the FEM mesh and the SPH
 *        particles: lattice seeding of a mesh region with FE fields evaluated
 *        at the particles, and Shepard-normalised kernel interpolation of
 *        particle values back to the mesh nodes (DESIGN §5).
 */
#ifndef SEEPFAIL_COUPLING_PARTICLE_MESH_TRANSFER_H
#define SEEPFAIL_COUPLING_PARTICLE_MESH_TRANSFER_H

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <vector>

namespace seepfail::coupling
{
  /**
   * @brief Particles seeded on a lattice inside a region of the mesh, each
   *        knowing the (locally owned) cell that contains it.
   */
  template <int dim>
  struct SeededParticles
  {
    /** @brief Particle positions [m]. */
    std::vector<dealii::Point<dim>> position;
    /** @brief Volume each particle represents, dp^dim [m^dim]. */
    std::vector<double> volume;
    /** @brief The cell containing each particle. */
    std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cell;
    /** @brief Position in the reference cell of that cell. */
    std::vector<dealii::Point<dim>> unit_point;

    /** @brief Number of particles. */
    std::size_t
    size() const
    {
      return position.size();
    }
  };

  /**
   * @brief Seed the locally owned cells for which @p in_region is true with
   *        the lattice \f$ x = x_0 + (k + 1/2)\,dp \f$ (k integer), the
   *        lattice the SPH fills boxes with.
   *
   * Each lattice point goes to exactly one cell (the first that contains it
   * in the active-cell order), so a point on a shared face is not seeded
   * twice.  The particle volume is dp^dim; the seeded volume converges to
   * the region's volume as dp shrinks.
   */
  template <int dim>
  SeededParticles<dim>
  seed_lattice(
    const dealii::Mapping<dim>    &mapping,
    const dealii::DoFHandler<dim> &dofs,
    const std::function<
      bool(const typename dealii::DoFHandler<dim>::active_cell_iterator &)>
                             &in_region,
    double                    dp,
    const dealii::Point<dim> &origin = dealii::Point<dim>());

  /**
   * @brief Values of the scalar FE field @p field (any deal.II vector type
   *        with locally relevant entries readable) at the seeded particles.
   */
  template <int dim, typename VectorType>
  std::vector<double>
  evaluate_at_particles(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dofs,
                        const VectorType              &field,
                        const SeededParticles<dim>    &particles);

  /**
   * @brief Shepard-normalised SPH interpolation of particle values to the
   *        support points (nodes) of @p dofs:
   *        \f$ f_I = \sum_j f_j V_j W(x_I - x_j, h) /
   *                  \sum_j V_j W(x_I - x_j, h) \f$
   *        (Shepard 1968; the normalisation makes constants exact, unlike
   *        the plain SPH sum, and keeps nodes near the region's edge
   *        unbiased).  Cubic B-spline kernel (P3 2.1.8).
   *
   * @param positions, values, volumes  particles (all of them, on every rank)
   * @param h        smoothing length [m]; the kernel support is 2h
   * @param mapping, dofs  the mesh side (scalar Q_p element)
   * @param[out] nodal  value per locally owned DoF (index = DoF index);
   *        untouched where no particle is within 2h
   * @param[out] covered  true where a value was written
   */
  template <int dim>
  void
  shepard_to_mesh(const std::vector<dealii::Point<dim>> &positions,
                  const std::vector<double>             &values,
                  const std::vector<double>             &volumes,
                  double                                 h,
                  const dealii::Mapping<dim>            &mapping,
                  const dealii::DoFHandler<dim>         &dofs,
                  std::vector<double>                   &nodal,
                  std::vector<bool>                     &covered);
} // namespace seepfail::coupling

#endif
