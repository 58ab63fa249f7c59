// Celia, Bouloutas & Zarba (1990), Water Resour. Res. 26(7):1483-1496,
// infiltration test: a 1 m column of van Genuchten soil (alpha = 0.0335 1/cm,
// n = 2, theta_s = 0.368, theta_r = 0.102, K_s = 0.00922 cm/s), psi = -10 m
// initially and at the bottom, psi = -0.75 m at the top, for 24 h.  The
// modified Picard scheme conserves mass: the water-balance error stays below
// 1e-6 relative; the infiltrated volume converges under refinement in space and
// time together.  Both transient iterations (Nonlinear solver/Transient method
// = picard, newton) must pass the same checks with the same tolerances, and,
// solving the same discrete equations, agree with each other to the nonlinear
// tolerance.
#include "fem_test_utils.h"

#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace seepfail::fem;

namespace
{
  struct CeliaResult
  {
    double        front_depth;   ///< depth of psi = -5 m below the top [m]
    double        balance_error; ///< relative
    double        inflow;        ///< cumulative [m^3 per m]
    unsigned long steps;         ///< accepted time steps
    unsigned long fallbacks;     ///< steps Newton lost and Picard took
  };

  CeliaResult
  run_celia(unsigned int n_cells, double dt, const std::string &method)
  {
    std::ostringstream s;
    s << R"(
      subsection Mesh
        set Source = box
        set Lower corner = 0, 0
        set Upper corner = 0.01, 1
        set Subdivisions = 1, )"
      << n_cells << R"(
      end
      subsection Soil 1
        set Physical groups = domain
        set Saturated conductivity = 9.22e-5
        set Residual water content = 0.102
        set Saturated water content = 0.368
        set Alpha = 3.35
        set N = 2
        set Specific storage = 0
      end
      subsection Boundary 1
        set Physical groups = top
        set Type = total head
        set Hydrograph = 0:0.25
      end
      subsection Boundary 2
        set Physical groups = bottom
        set Type = total head
        set Hydrograph = 0:-10
      end
      subsection Time
        set Mode = transient
        set End time = 86400
        set Initial time step = )"
      << dt << R"(
        set Maximum time step = )"
      << dt << R"(
        set Minimum time step = 1e-3
        set Initial condition = uniform
        set Initial pressure head = -10
      end
      subsection Nonlinear solver
        set Tolerance = 1e-10
        set Maximum iterations = 100
        set Transient method = )"
      << method << R"(
      end
      subsection Linear solver
        set Tolerance = 1e-13
      end
    )";
    const auto         p = test_support::parse_case(s.str());
    RichardsProblem<2> problem(p, MPI_COMM_SELF);
    problem.setup();
    problem.run([] {});
    EXPECT_NEAR(problem.time(), 86400, 1e-6);
    // front: scan down the column for psi = -5 m
    double               prev_z = 1, prev_psi = -0.75, front = 0;
    dealii::Tensor<1, 2> g;
    for (unsigned int k = 1; k <= 1000; ++k)
      {
        const double z = 1 - k * 1e-3;
        double       psi;
        problem.evaluate(dealii::Point<2>(0.005, z), psi, g);
        if (psi < -5 && prev_psi >= -5)
          {
            front =
              1 - (prev_z + (z - prev_z) * (-5 - prev_psi) / (psi - prev_psi));
            break;
          }
        prev_z   = z;
        prev_psi = psi;
      }
    return {front,
            problem.water_balance().relative_error(),
            problem.water_balance().inflow,
            problem.n_steps,
            problem.n_newton_fallbacks};
  }
} // namespace

class Celia1990Infiltration : public testing::TestWithParam<std::string>
{};

TEST_P(Celia1990Infiltration, ConservesMassAndConvergesUnderRefinement)
{
  const std::string method = GetParam();
  const CeliaResult coarse = run_celia(25, 1800, method);
  const CeliaResult medium = run_celia(50, 900, method);
  const CeliaResult fine   = run_celia(100, 450, method);
  for (const auto &r : {coarse, medium, fine})
    {
      std::cout << "Celia (" << method << "): front depth " << r.front_depth
                << " m, water balance error " << r.balance_error
                << ", infiltrated " << r.inflow << " m^3/m\n";
      EXPECT_LT(r.balance_error, 1e-6);
      EXPECT_GT(r.inflow, 0);
    }
  // front between 0.1 and 0.9 m down after 24 h (Celia et al. Fig. 5 shows
  // it in the upper half of the column)
  EXPECT_GT(fine.front_depth, 0.1);
  EXPECT_LT(fine.front_depth, 0.9);
  // the infiltrated volume converges (h and dt halved together); the front
  // depth moves by less than a millimetre between the levels
  const double d1 = std::abs(coarse.inflow - medium.inflow);
  const double d2 = std::abs(medium.inflow - fine.inflow);
  std::cout << "Celia: infiltration change under refinement " << d1 << " -> "
            << d2 << " m^3/m (ratio " << d2 / d1 << ")\n";
  EXPECT_LT(d2, 0.5 * d1);
  EXPECT_NEAR(fine.front_depth, medium.front_depth, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(TransientMethods,
                         Celia1990Infiltration,
                         testing::Values("picard", "newton"));

TEST(Celia1990Infiltration, NewtonAndPicardSolveTheSameDiscreteSteps)
{
  // same mesh, same steps, same residual: the two iterations differ only by
  // what is left of the nonlinear tolerance (1e-10 m per iterate), far below
  // the discretisation change of the refinement test (d2 above)
  const CeliaResult picard = run_celia(50, 900, "picard");
  const CeliaResult newton = run_celia(50, 900, "newton");
  std::cout << "Celia: infiltrated picard " << picard.inflow << ", newton "
            << newton.inflow << " m^3/m, fronts " << picard.front_depth << ", "
            << newton.front_depth << " m; steps " << picard.steps << ", "
            << newton.steps << ", Newton lost " << newton.fallbacks
            << " (taken by Picard)\n";
  ASSERT_EQ(newton.steps, picard.steps);
  // Newton itself takes at least 90 % of the steps
  EXPECT_LE(10 * newton.fallbacks, newton.steps);
  EXPECT_NEAR(newton.inflow, picard.inflow, 1e-6 * picard.inflow);
  EXPECT_NEAR(newton.front_depth, picard.front_depth, 1e-5);
}
