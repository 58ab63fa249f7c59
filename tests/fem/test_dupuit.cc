// Rectangular dam: the discharge per unit width is exactly the
// Dupuit-Charny value q = K (h1^2 - h2^2) / (2 L) (Charny 1951; Harr 1962
// ch. 3), although the free surface is not Dupuit's parabola and a seepage
// face forms above the tailwater.  The unsaturated zone is made thin (van
// Genuchten alpha = 20 1/m) so that the Richards solution approaches the
// free-surface problem.
#include "fem_test_utils.h"

#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace seepfail::fem;

namespace
{
  // L = 10 m, h1 = 10 m, h2 = 2 m, K = 1e-4 m/s.  The unsaturated zone
  // adds a discharge of order K/L * (h1 - z_exit) * int k_r dpsi (Charny's
  // argument with the Kirchhoff potential), here about 0.5 %.
  const char *dam_case = R"(
    subsection Mesh
      set Source = box
      set Lower corner = 0, 0
      set Upper corner = 10, 10
      set Subdivisions = 40, 40
    end
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 1e-4
      set Residual water content = 0.05
      set Porosity = 0.35
      set Alpha = 20
      set N = 4
    end
    subsection Boundary 1
      set Physical groups = left
      set Type = total head
      set Hydrograph = 0:10
    end
    subsection Boundary 2
      set Physical groups = right
      set Type = reservoir
      set Hydrograph = 0:2
    end
    subsection Time
      set Mode = steady
      set Initial time step = 1000
      set Growth factor = 3
      set Maximum time step = 1e9
      set Easy iterations = 60
      set Initial water table = 6
    end
    subsection Nonlinear solver
      set Tolerance = 1e-6
      set Maximum iterations = 150
      set Relaxation = 0.7
    end
  )";
} // namespace

TEST(RectangularDam, DischargeMatchesDupuitCharnyWithinOnePercent)
{
  std::string text = dam_case;
  if (const char *extra = std::getenv("FEM_EXTRA"))
    text += extra;
  const auto         p = test_support::parse_case(text);
  RichardsProblem<2> problem(p, MPI_COMM_SELF);
  problem.setup();
  problem.run([] {});
  const double K = 1e-4, h1 = 10, h2 = 2, L = 10;
  const double exact = K * (h1 * h1 - h2 * h2) / (2 * L);
  const double q_in  = problem.boundary_inflow()[0];
  const double q_out = -problem.boundary_inflow()[1];
  std::cout << "Dupuit-Charny: exact " << exact << " m^2/s, inflow " << q_in
            << ", outflow " << q_out << ", error "
            << std::abs(q_in - exact) / exact << " (" << problem.n_steps
            << " pseudo-steps, " << problem.total_nonlinear
            << " Picard iterations)\n";
  EXPECT_LT(std::abs(q_in - exact) / exact, 0.01);
  EXPECT_LT(std::abs(q_out - exact) / exact, 0.01);

  // The seepage face: psi = 0 on the downstream face above the tailwater
  // (Dupuit would put the exit at h2; the true exit point is higher).
  double               psi;
  dealii::Tensor<1, 2> g;
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(10.0, 2.5), psi, g));
  EXPECT_NEAR(psi, 0.0, 1e-6);
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(10.0, 9.9), psi, g));
  EXPECT_LT(psi, -1.0); // dry above the exit point
}
