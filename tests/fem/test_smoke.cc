// Smoke tests: a 3D transient case runs and conserves water; a 2D case run
// through run_seepage_analysis writes its files and key results.
#include "fem_test_utils.h"

#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace seepfail::fem;

class RichardsProblem3D : public testing::TestWithParam<std::string>
{};

// both transient iterations, with the rainfall (ponding) and reservoir
// (seepage face) active sets of the recharge case
TEST_P(RichardsProblem3D, TransientRechargeRunsAndConservesWater)
{
  const auto p = test_support::parse_case(R"(
    subsection Mesh
      set Dimension = 3
      set Lower corner = 0, 0, 0
      set Upper corner = 3, 1, 2
      set Subdivisions = 6, 2, 4
    end
)" + test_support::recharge_soil_and_boundaries +
                                          R"(
    subsection Time
      set Mode = transient
      set End time = 720
      set Initial time step = 360
      set Maximum time step = 360
      set Initial water table = 0.65
    end
    subsection Nonlinear solver
      set Tolerance = 1e-10
      set Transient method = )" + GetParam() +
                                          R"(
    end
  )");
  RichardsProblem<3> problem(p, MPI_COMM_SELF);
  problem.setup();
  problem.run([] {});
  EXPECT_NEAR(problem.time(), 720, 1e-9);
  EXPECT_GT(problem.water_balance().inflow, 0);
  EXPECT_LT(problem.water_balance().relative_error(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(TransientMethods,
                         RichardsProblem3D,
                         testing::Values("picard", "newton"));

// RichardsProblem::boundary_time (the staged analysis' exchanges during an
// SPH hold): the step takes the hydrograph at that time, not at its end,
// while the time advances.  A saturated column 1 x 1 m between a total head
// rising linearly 1 -> 2 m over 100 s on the left and 1 m on the right:
// after a step of 10 s at boundary_time = 0 the left face has the head 1 m
// (psi = 0.5 m at z = 0.5 m), without it 1.1 m; the water balance closes
// (at rest when frozen: head 1 m on both faces).
TEST(RichardsProblem2D, BoundaryTimeHoldsTheHydrographWhileTheTimeAdvances)
{
  const auto p = test_support::parse_case(R"(
    subsection Mesh
      set Lower corner = 0, 0
      set Upper corner = 1, 1
      set Subdivisions = 8, 8
    end
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 1e-4
      set Porosity = 0.3
      set Specific storage = 1e-4
    end
    subsection Boundary 1
      set Physical groups = left
      set Type = total head
      set Hydrograph = 0:1, 100:2
    end
    subsection Boundary 2
      set Physical groups = right
      set Type = total head
      set Hydrograph = 0:1
    end
    subsection Time
      set Mode = transient
      set End time = 100
      set Initial water table = 1
    end
    subsection Nonlinear solver
      set Tolerance = 1e-10
    end
  )");
  for (const bool frozen : {true, false})
    {
      RichardsProblem<2> problem(p, MPI_COMM_SELF);
      problem.setup();
      if (frozen)
        problem.boundary_time = 0;
      ASSERT_TRUE(problem.step(10).converged);
      EXPECT_NEAR(problem.time(), 10, 1e-12);
      double               psi;
      dealii::Tensor<1, 2> g;
      ASSERT_TRUE(problem.evaluate(dealii::Point<2>(0, 0.5), psi, g));
      EXPECT_NEAR(psi, frozen ? 0.5 : 0.6, 1e-9) << "frozen " << frozen;
      if (frozen) // head 1 m on both faces: the column stays at rest
        EXPECT_LT(std::abs(problem.water_balance().inflow), 1e-12);
      else
        {
          EXPECT_GT(problem.water_balance().inflow, 1e-6);
          EXPECT_LT(problem.water_balance().relative_error(), 1e-6);
        }
    }
}

TEST(SeepageAnalysis, WritesFieldsCsvAndKeyResults)
{
  const auto             p   = test_support::parse_case(R"(
    subsection Mesh
      set Source = box with sheet pile
      set Lower corner = -0.4, -0.3
      set Upper corner = 0.4, 0
      set Subdivisions = 16, 6
      set Sheet pile x = 0
      set Sheet pile penetration = 0.1
    end
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 8.5e-5
      set Porosity from = relative density
      set Relative density = 0.14
    end
    subsection Boundary 1
      set Physical groups = upstream surface
      set Type = total head
      set Hydrograph = 0:0.1
    end
    subsection Boundary 2
      set Physical groups = downstream surface
      set Type = total head
      set Hydrograph = 0:0
    end
    subsection Time
      set Initial time step = 1e8
      set Maximum time step = 1e8
      set Initial water table = 0.2
    end
    subsection Postprocessing
      set Point probes = 0.1, -0.05
      set Line probes = 0, -0.3, 0, 0, 11
      set Exit gradient group = downstream surface
      subsection Terzaghi prism
        set Enable = true
        set Penetration depth = 0.1
      end
    end
  )");
  const auto             dir = test_support::scratch("analysis");
  seepfail::RunDirectory run(dir, "smoke", "test", true);
  run_seepage_analysis(p, run, MPI_COMM_WORLD);
  run.finish();
  for (const char *f : {"fem.pvd",
                        "fem_0000.vtu",
                        "fem_boundary_fluxes.csv",
                        "fem_probes.csv",
                        "fem_line_probe_1_0001.csv",
                        "fem_exit_gradient_0001.csv",
                        "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto r = run.results();
  // loose Toyoura sand, D_r = 0.14: e = 0.97 - 0.14 (0.37) = 0.918,
  // i_cr = 1.65 / 1.918 = 0.860 (seed P1 eq. 2.5.1)
  EXPECT_GT(r.at("fem_prism_safety_factor").get<double>(), 0);
  EXPECT_GT(r.at("fem_prism_safety_factor_side_friction").get<double>(),
            r.at("fem_prism_safety_factor").get<double>());
  EXPECT_GT(r.at("fem_max_exit_gradient").get<double>(), 0);
  const auto q = r.at("fem_boundary_inflow_m3_per_s");
  EXPECT_NEAR(q.at("upstream_surface").get<double>(),
              -q.at("downstream_surface").get<double>(),
              1e-9 * std::abs(q.at("upstream_surface").get<double>()));
}
