// Rectangular dam (L = 4 m, h1 = 3 m, h2 = 0.5 m, K = 1e-4 m/s, no-flow top
// and bottom, seepage face above the tailwater found by the solver).
//
// Charny (1951) proved q = K (h1^2 - h2^2) / (2 L) for the free-surface
// problem.  His argument carries over exactly to saturated-unsaturated flow
// with the Kirchhoff potential Phi(psi) = int_{-inf}^{psi} k_r ds (q_x =
// -K dPhi/dx, as z does not depend on x):
//   q = K / L * ( int_0^T Phi(psi(0, z)) dz - int_0^T Phi(psi(L, z)) dz ),
// which adds to Dupuit-Charny a capillary term between 0 and
// K I (h1 - h2) / L, I = Phi(0).  The solver's discharge is checked against
// this exact identity within 1 %, and against the plain Dupuit-Charny value
// within its capillary bound.
#include "fem_test_utils.h"

#include <seepfail/fem/hydraulic_models.h>
#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace seepfail::fem;

namespace
{
  const char *dam_case = R"(
    subsection Mesh
      set Source = box
      set Lower corner = 0, 0
      set Upper corner = 4, 3
      set Subdivisions = 40, 30
    end
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 1e-4
      set Residual water content = 0.05
      set Porosity = 0.35
      set Alpha = 5
      set N = 4
    end
    subsection Boundary 1
      set Physical groups = left
      set Type = total head
      set Hydrograph = 0:3
    end
    subsection Boundary 2
      set Physical groups = right
      set Type = reservoir
      set Hydrograph = 0:0.5
    end
    subsection Time
      set Mode = steady
      set Initial time step = 100
      set Growth factor = 3
      set Maximum time step = 1e9
      set Easy iterations = 60
      set Initial water table = 1.5
    end
    subsection Nonlinear solver
      set Tolerance = 1e-8
      set Maximum iterations = 150
      set Relaxation = 0.7
    end
  )";

  /// Kirchhoff potential of the test soil [m].
  double
  kirchhoff(double psi)
  {
    const VanGenuchtenMualem vg(5.0, 4.0);
    const double             a = -20, b = std::min(psi, 0.0);
    if (b <= a)
      return 0;
    const unsigned int n = 20000; // Simpson
    const double       h = (b - a) / n;
    double s = vg.relative_conductivity(a) + vg.relative_conductivity(b);
    for (unsigned int k = 1; k < n; ++k)
      s += (k % 2 ? 4 : 2) * vg.relative_conductivity(a + k * h);
    return s * h / 3 + std::max(psi, 0.0);
  }
} // namespace

TEST(RectangularDam, DischargeMatchesCharnyWithSeepageFaceFoundBySolver)
{
  const auto         p = test_support::parse_case(dam_case);
  RichardsProblem<2> problem(p, MPI_COMM_SELF);
  problem.setup();
  problem.run([] {});
  const double K = 1e-4, h1 = 3, h2 = 0.5, L = 4, T = 3;
  const double q_in  = problem.boundary_inflow()[0];
  const double q_out = -problem.boundary_inflow()[1];
  EXPECT_NEAR(q_in, q_out, 1e-6 * q_in); // steady: what enters leaves

  // Charny's identity with the Kirchhoff potential on the two faces
  double               right = 0;
  const unsigned int   n     = 300;
  dealii::Tensor<1, 2> g;
  for (unsigned int k = 0; k < n; ++k)
    {
      const double z = (k + 0.5) * T / n;
      double       psi;
      ASSERT_TRUE(problem.evaluate(dealii::Point<2>(L, z), psi, g));
      right += kirchhoff(psi) * T / n;
    }
  const double I      = kirchhoff(0.0);
  const double left   = h1 * h1 / 2 + I * h1; // psi = h1 - z >= 0
  const double exact  = K / L * (left - right);
  const double dupuit = K * (h1 * h1 - h2 * h2) / (2 * L);
  std::cout << "Rectangular dam: FEM q = " << q_in << " m^2/s, Charny identity "
            << exact << " (error " << std::abs(q_in - exact) / exact
            << "), Dupuit-Charny " << dupuit << " (capillary excess "
            << (q_in - dupuit) / dupuit << ", bound "
            << I * (h1 - h2) / (2 * L) * K / dupuit * 2 << "), "
            << problem.n_steps << " pseudo-steps, " << problem.total_nonlinear
            << " Picard iterations\n";
  EXPECT_LT(std::abs(q_in - exact) / exact, 0.01);
  EXPECT_GT(q_in, dupuit * 0.99);
  EXPECT_LT(q_in, dupuit + K * I * (h1 - h2) / L);

  // The seepage face: psi = 0 on the downstream face above the tailwater
  // (Dupuit would put the exit at h2; the true exit point is higher), dry
  // near the top.
  double psi;
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(L, 0.7), psi, g));
  EXPECT_NEAR(psi, 0.0, 1e-7);
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(L, 2.9), psi, g));
  EXPECT_LT(psi, -0.5);
}
