#include <seepfail/coupling/particle_mesh_transfer.h>
#include <seepfail/sph/kernel.h>
#include <seepfail/sph/neighbour_search.h>

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace seepfail::coupling
{
  template <int dim>
  SeededParticles<dim>
  seed_lattice(
    const dealii::Mapping<dim>    &mapping,
    const dealii::DoFHandler<dim> &dofs,
    const std::function<
      bool(const typename dealii::DoFHandler<dim>::active_cell_iterator &)>
                             &in_region,
    const double              dp,
    const dealii::Point<dim> &origin)
  {
    if (!(dp > 0))
      throw std::invalid_argument("particle spacing dp must be positive");
    SeededParticles<dim>            seeded;
    std::set<std::array<long, dim>> taken;
    const double                    cell_volume = std::pow(dp, dim);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !in_region(cell))
          continue;
        const auto            box = cell->bounding_box();
        std::array<long, dim> lo{}, hi{};
        for (int d = 0; d < dim; ++d)
          {
            lo[d] = static_cast<long>(
              std::ceil((box.lower_bound(d) - origin[d]) / dp - 0.5));
            hi[d] = static_cast<long>(
              std::floor((box.upper_bound(d) - origin[d]) / dp - 0.5));
          }
        std::array<long, dim> k = lo;
        while (true)
          {
            dealii::Point<dim> p;
            for (int d = 0; d < dim; ++d)
              p[d] = origin[d] + (k[d] + 0.5) * dp;
            if (taken.count(k) == 0)
              {
                // A point of the bounding box outside a distorted cell may
                // have no inverse image: it is not in this cell.
                dealii::Point<dim> unit;
                bool               mapped = true;
                try
                  {
                    unit = mapping.transform_real_to_unit_cell(cell, p);
                  }
                catch (
                  const typename dealii::Mapping<dim>::ExcTransformationFailed
                    &)
                  {
                    mapped = false;
                  }
                if (mapped &&
                    dealii::GeometryInfo<dim>::is_inside_unit_cell(unit, 1e-12))
                  {
                    taken.insert(k);
                    seeded.position.push_back(p);
                    seeded.volume.push_back(cell_volume);
                    seeded.cell.push_back(cell);
                    seeded.unit_point.push_back(unit);
                  }
              }
            // Odometer increment over the box's lattice indices.
            int d = 0;
            for (; d < dim; ++d)
              {
                if (++k[d] <= hi[d])
                  break;
                k[d] = lo[d];
              }
            if (d == dim)
              break;
          }
      }
    return seeded;
  }

  template <int dim, typename VectorType>
  std::vector<double>
  evaluate_at_particles(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dofs,
                        const VectorType              &field,
                        const SeededParticles<dim>    &particles)
  {
    std::vector<double> values(particles.size());
    std::size_t         first = 0;
    // Particles come in runs per cell (seed_lattice seeds cell by cell).
    while (first < particles.size())
      {
        std::size_t last = first + 1;
        while (last < particles.size() &&
               particles.cell[last] == particles.cell[first])
          ++last;
        const std::vector<dealii::Point<dim>> unit(
          particles.unit_point.begin() + first,
          particles.unit_point.begin() + last);
        const dealii::Quadrature<dim> points(unit);
        dealii::FEValues<dim>         fe_values(mapping,
                                        dofs.get_fe(),
                                        points,
                                        dealii::update_values);
        fe_values.reinit(particles.cell[first]);
        std::vector<double> local(unit.size());
        fe_values.get_function_values(field, local);
        std::copy(local.begin(), local.end(), values.begin() + first);
        first = last;
      }
    return values;
  }

  template <int dim>
  void
  shepard_to_mesh(const std::vector<dealii::Point<dim>> &positions,
                  const std::vector<double>             &values,
                  const std::vector<double>             &volumes,
                  const double                           h,
                  const dealii::Mapping<dim>            &mapping,
                  const dealii::DoFHandler<dim>         &dofs,
                  std::vector<double>                   &nodal,
                  std::vector<bool>                     &covered)
  {
    if (positions.size() != values.size() || positions.size() != volumes.size())
      throw std::invalid_argument(
        "shepard_to_mesh: positions, values and volumes differ in length");
    nodal.resize(dofs.n_dofs(), 0.0);
    covered.assign(dofs.n_dofs(), false);
    if (positions.empty())
      return;

    // The SPH's own linked-cell grid finds the particles near each node.
    using Kernel                  = sph::CubicSplineKernel<dim>;
    const double          support = Kernel::support(h);
    sph::ParticleSet<dim> cloud;
    sph::Vec<dim>         lower, upper;
    lower.setConstant(std::numeric_limits<double>::max());
    upper.setConstant(std::numeric_limits<double>::lowest());
    for (std::size_t j = 0; j < positions.size(); ++j)
      {
        sph::Vec<dim> x;
        for (int d = 0; d < dim; ++d)
          x[d] = positions[j][d];
        lower = lower.cwiseMin(x);
        upper = upper.cwiseMax(x);
        // add() numbers the particles: id[] follows them through the sort.
        cloud.add(x, sph::ParticleKind::fluid, 0, 1.0, 1.0, h);
      }
    sph::CellGrid<dim> grid;
    grid.setup(lower.array() - 2 * support,
               upper.array() + 2 * support,
               support);
    grid.sort(cloud);

    std::map<dealii::types::global_dof_index, dealii::Point<dim>> nodes;
    dealii::DoFTools::map_dofs_to_support_points(mapping, dofs, nodes);
    const auto                          owned = dofs.locally_owned_dofs();
    typename sph::CellGrid<dim>::Ranges ranges{};
    for (const auto &[dof, node] : nodes)
      {
        if (!owned.is_element(dof))
          continue;
        sph::Vec<dim> xi;
        bool          outside = false;
        for (int d = 0; d < dim; ++d)
          {
            xi[d] = node[d];
            outside |=
              node[d] < lower[d] - support || node[d] > upper[d] + support;
          }
        if (outside)
          continue;
        grid.neighbour_ranges(grid.cell_of(xi), ranges);
        double sum_w = 0, sum_fw = 0;
        for (std::size_t r = 0; r < ranges.size(); r += 2)
          for (std::uint32_t k = ranges[r]; k < ranges[r + 1]; ++k)
            {
              const double dist = (cloud.x[k] - xi).norm();
              if (dist >= support)
                continue;
              const std::size_t j = cloud.id[k];
              const double      w = volumes[j] * Kernel::value(dist, h);
              sum_w += w;
              sum_fw += w * values[j];
            }
        if (sum_w > 0)
          {
            nodal[dof]   = sum_fw / sum_w;
            covered[dof] = true;
          }
      }
  }

  // Instantiations: 2D and 3D, serial deal.II and PETSc MPI vectors.
#define SEEPFAIL_TRANSFER_INSTANTIATE(DIM)                                \
  template SeededParticles<DIM> seed_lattice(                             \
    const dealii::Mapping<DIM> &,                                         \
    const dealii::DoFHandler<DIM> &,                                      \
    const std::function<bool(                                             \
      const typename dealii::DoFHandler<DIM>::active_cell_iterator &)> &, \
    double,                                                               \
    const dealii::Point<DIM> &);                                          \
  template std::vector<double> evaluate_at_particles(                     \
    const dealii::Mapping<DIM> &,                                         \
    const dealii::DoFHandler<DIM> &,                                      \
    const dealii::Vector<double> &,                                       \
    const SeededParticles<DIM> &);                                        \
  template std::vector<double> evaluate_at_particles(                     \
    const dealii::Mapping<DIM> &,                                         \
    const dealii::DoFHandler<DIM> &,                                      \
    const dealii::PETScWrappers::MPI::Vector &,                           \
    const SeededParticles<DIM> &);                                        \
  template void shepard_to_mesh(const std::vector<dealii::Point<DIM>> &,  \
                                const std::vector<double> &,              \
                                const std::vector<double> &,              \
                                double,                                   \
                                const dealii::Mapping<DIM> &,             \
                                const dealii::DoFHandler<DIM> &,          \
                                std::vector<double> &,                    \
                                std::vector<bool> &);
  SEEPFAIL_TRANSFER_INSTANTIATE(2)
  SEEPFAIL_TRANSFER_INSTANTIATE(3)
#undef SEEPFAIL_TRANSFER_INSTANTIATE
} // namespace seepfail::coupling
