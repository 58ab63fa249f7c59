// Exact drag relaxation (P3 2.5.1-2.5.2): conservation, the analytic decay,
// and Darcy's law at the acoustic time step for k = 1e-2 ... 1e-8 cm/s.
#include <seepfail/sph/drag.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using V = Eigen::Matrix<double, 2, 1>;
}

TEST(DragRelaxation, ConservesPairMomentumWithoutExternalForces)
{
  const double rs = 1600, rf = 400;
  V            vs(0.1, -0.2), vf(-0.3, 0.5);
  const V      before = rs * vs + rf * vf;
  seepfail::sph::relax_drag_exactly<2>(rs,
                                       rf,
                                       1e6,
                                       vs,
                                       vf,
                                       V::Zero(),
                                       V::Zero(),
                                       1e-4);
  EXPECT_NEAR((rs * vs + rf * vf - before).norm(), 0.0, 1e-12);
}

TEST(DragRelaxation, SlipDecaysAsTheAnalyticExponential)
{
  const double rs = 1600, rf = 400, beta = 2e5, dt = 1e-5;
  V            vs(1.0, 0.0), vf(0.0, 0.0);
  const double lambda = beta * (1 / rs + 1 / rf);
  for (int k = 0; k < 100; ++k)
    seepfail::sph::relax_drag_exactly<2>(rs,
                                         rf,
                                         beta,
                                         vs,
                                         vf,
                                         V::Zero(),
                                         V::Zero(),
                                         dt);
  EXPECT_NEAR(vs[0] - vf[0], std::exp(-lambda * 100 * dt), 1e-12);
}

TEST(DragRelaxation, DarcyFluxAtTheAcousticStepForEveryPermeability)
{
  // Upward seepage through supported soil under gradient i: the fluid is
  // driven by a_f = g i (per unit mass, -grad p / rho_f - g for a head
  // gradient i); with f = n^2 rho_f g / k (v_s - v_f) the steady flux must
  // be Darcy's q = n (v_f - v_s) = k i (the seed's P3 3.3.2 columns use
  // k = 1e-2, 1e-5, 1e-8 cm/s).  The soil is held by an equal and opposite
  // support acceleration; one step at dt = 1e-5 s (an acoustic step of the
  // seed's SPH) from rest.
  const double n = 0.4, rho_f = 1000, rho_s = 2650, i = 0.8;
  const double g = seepfail::sph::standard_gravity;
  for (const double k_cm_s : {1e-2, 1e-5, 1e-8})
    {
      const double k    = k_cm_s * 1e-2;
      const double beta = seepfail::sph::drag_coefficient(n, rho_f, k);
      const double rs = (1 - n) * rho_s, rf = n * rho_f;
      // Soil held in place: its support balances the drag it receives.
      V       vs = V::Zero(), vf = V::Zero();
      const V a_f(0.0, g * i);
      // Iterate steps until steady; for small k it is steady after one.
      const int steps = k_cm_s > 1e-3 ? 2000 : 1;
      for (int s = 0; s < steps; ++s)
        {
          // Support of the soil skeleton: balances the drag the fluid
          // exerts on it, so the pair's momentum stays zero.
          const V a_s = -rf / rs * a_f;
          seepfail::sph::relax_drag_exactly<2>(rs,
                                               rf,
                                               beta,
                                               vs,
                                               vf,
                                               a_s,
                                               a_f,
                                               1e-5);
        }
      const double q = n * (vf[1] - vs[1]);
      EXPECT_NEAR(q, k * i, 0.03 * k * i) << "k = " << k_cm_s << " cm/s";
      EXPECT_TRUE(std::isfinite(vf[1]));
    }
}
