// Mesh -> particles -> mesh: the hand-off's mapping round trip and the
// conservation of water mass in the seeding (issue: staged analysis).
#include <seepfail/coupling/particle_mesh_transfer.h>

#include <deal.II/base/function.h>
#include <deal.II/base/function_lib.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace dealii;

  /** A smooth head-like field [m]. */
  class SmoothField : public Function<2>
  {
  public:
    double
    value(const Point<2> &p, unsigned int = 0) const override
    {
      return 0.3 + 0.2 * std::sin(M_PI * p[0]) * std::cos(0.5 * M_PI * p[1]) +
             0.1 * p[0] * p[0];
    }
  };

  struct Mesh
  {
    Triangulation<2> tria;
    FE_Q<2>          fe{1};
    DoFHandler<2>    dofs;
    Vector<double>   field;
    MappingQ1<2>     mapping;

    explicit Mesh(const unsigned int refinement)
    {
      GridGenerator::hyper_rectangle(tria, Point<2>(0, 0), Point<2>(1, 0.5));
      tria.refine_global(refinement);
      dofs.reinit(tria);
      dofs.distribute_dofs(fe);
      field.reinit(dofs.n_dofs());
      VectorTools::interpolate(mapping, dofs, SmoothField(), field);
    }
  };

  /** Max error at interior nodes (more than 2h from the region's edge). */
  double
  round_trip_error(const double dp)
  {
    Mesh       mesh(6);
    const auto all = [](const DoFHandler<2>::active_cell_iterator &) {
      return true;
    };
    const auto seeded =
      seepfail::coupling::seed_lattice(mesh.mapping, mesh.dofs, all, dp);
    const auto values = seepfail::coupling::evaluate_at_particles(mesh.mapping,
                                                                  mesh.dofs,
                                                                  mesh.field,
                                                                  seeded);
    const double        h = 1.3 * dp;
    std::vector<double> nodal;
    std::vector<bool>   covered;
    seepfail::coupling::shepard_to_mesh(seeded.position,
                                        values,
                                        seeded.volume,
                                        h,
                                        mesh.mapping,
                                        mesh.dofs,
                                        nodal,
                                        covered);
    std::map<types::global_dof_index, Point<2>> nodes;
    DoFTools::map_dofs_to_support_points(mesh.mapping, mesh.dofs, nodes);
    double worst = 0;
    for (const auto &[dof, x] : nodes)
      {
        if (x[0] < 2 * h || x[0] > 1 - 2 * h || x[1] < 2 * h ||
            x[1] > 0.5 - 2 * h)
          continue;
        EXPECT_TRUE(covered[dof]);
        worst = std::max(worst, std::abs(nodal[dof] - mesh.field[dof]));
      }
    return worst;
  }
} // namespace

TEST(ParticleMeshTransfer, LatticeSeedingFillsTheRegionVolumeOnce)
{
  Mesh         mesh(4);
  const double dp = 0.01;
  // The region: cells whose centre has x > 0.25 (a 0.75 x 0.5 rectangle).
  const auto region = [](const DoFHandler<2>::active_cell_iterator &cell) {
    return cell->center()[0] > 0.25;
  };
  const auto seeded =
    seepfail::coupling::seed_lattice(mesh.mapping, mesh.dofs, region, dp);
  // 75 x 50 lattice points, each exactly once.
  EXPECT_EQ(seeded.size(), 75u * 50u);
  double volume = 0;
  for (const double v : seeded.volume)
    volume += v;
  EXPECT_NEAR(volume, 0.75 * 0.5, 1e-12);
}

TEST(ParticleMeshTransfer, EvaluationAtParticlesIsExactForLinearFields)
{
  // Q1 reproduces a linear field exactly, so the particle values must equal
  // the function at the particle positions to round-off.
  Mesh       mesh(3);
  const auto linear = [&](const Point<2> &p) {
    return 1.0 + 2.0 * p[0] - 3.0 * p[1];
  };
  VectorTools::interpolate(mesh.mapping,
                           mesh.dofs,
                           ScalarFunctionFromFunctionObject<2>(linear),
                           mesh.field);
  const auto all = [](const DoFHandler<2>::active_cell_iterator &) {
    return true;
  };
  const auto seeded =
    seepfail::coupling::seed_lattice(mesh.mapping, mesh.dofs, all, 0.013);
  const auto values = seepfail::coupling::evaluate_at_particles(mesh.mapping,
                                                                mesh.dofs,
                                                                mesh.field,
                                                                seeded);
  ASSERT_GT(seeded.size(), 1000u);
  for (std::size_t j = 0; j < seeded.size(); ++j)
    EXPECT_NEAR(values[j], linear(seeded.position[j]), 1e-12);
}

TEST(ParticleMeshTransfer, RoundTripErrorFallsWithParticleSpacing)
{
  const double coarse = round_trip_error(1.0 / 40);
  const double fine   = round_trip_error(1.0 / 80);
  const double finer  = round_trip_error(1.0 / 160);
  // The field varies by O(0.3).  Shepard interpolation on a regular lattice
  // is second order in h for a smooth field (measured ratio 3.6 from
  // dp = 1/20 to 1/40); once the kernel is narrower than the mesh cells
  // (h < 1/64 here) it sees the kinks of the piecewise-bilinear FE field at
  // the nodes and the error falls like h (measured 1.48e-4 -> 6.4e-5 ->
  // 3.2e-5 for dp = 1/80, 1/160, 1/320).
  EXPECT_LT(coarse, 1e-3);
  EXPECT_LT(fine, coarse / 1.8);
  EXPECT_LT(finer, fine / 1.8);
}

TEST(ParticleMeshTransfer, SeededWaterMassMatchesTheMeshIntegral)
{
  // Water mass of a partly saturated region: rho_w n S_w integrated on the
  // mesh (Gauss quadrature) against the sum over particles rho_w n S_w dp^2.
  Mesh mesh(5);
  VectorTools::interpolate(mesh.mapping, mesh.dofs, SmoothField(), mesh.field);
  const auto all = [](const DoFHandler<2>::active_cell_iterator &) {
    return true;
  };
  const double rho_w = 1000.0, n = 0.45;
  // S_w = field / max(field) in [0.5, 1]: use the field itself as S_w.
  const double mesh_mass = rho_w * n *
                           VectorTools::compute_mean_value(mesh.mapping,
                                                           mesh.dofs,
                                                           QGauss<2>(3),
                                                           mesh.field,
                                                           0) *
                           0.5;
  for (const double dp : {0.02, 0.005})
    {
      const auto seeded =
        seepfail::coupling::seed_lattice(mesh.mapping, mesh.dofs, all, dp);
      const auto s_w = seepfail::coupling::evaluate_at_particles(mesh.mapping,
                                                                 mesh.dofs,
                                                                 mesh.field,
                                                                 seeded);
      double     particle_mass = 0;
      for (std::size_t j = 0; j < seeded.size(); ++j)
        particle_mass += rho_w * n * s_w[j] * seeded.volume[j];
      EXPECT_LT(std::abs(particle_mass - mesh_mass) / mesh_mass, 0.01)
        << "dp = " << dp;
    }
}
