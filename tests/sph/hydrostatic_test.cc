// Hydrostatic tank: pressure against rho g d, spurious speeds (DESIGN.md 6).
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

// DESIGN.md section 6: "hydrostatic tank, p = rho g d at rest, < 1 %
// pressure error, no spurious drift"; issue 4: spurious speeds below 1 % of
// sqrt(g H) after settling.
TEST(HydrostaticTank, PressureWithinOnePercentOfRhoGDAndSpeedsBelowOnePercent)
{
  const double    H = 0.1, L = 0.1, g = 9.81;
  CaseDescription c;
  c.dp     = H / 30;
  c.phases = {water(20.0)};
  add_tank_2d(c, L, 1.5 * H);
  FillRegion f;
  f.box = Box{{0, 0, 0}, {L, H, 0}};
  c.fills.push_back(f);
  c.numerics.av_alpha = 0.02;
  Solver<2> solver(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  solver.advance_to(1.0);

  const auto &ps      = solver.particles();
  double      worst_p = 0, sum_err = 0, vmax = 0;
  int         n_band = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    {
      if (ps.kind[i] != ParticleKind::fluid)
        continue;
      vmax           = std::max(vmax, ps.v[i].norm());
      const double y = ps.x[i][1], x = ps.x[i][0];
      // Compare below the surface layer and away from the wall kernels.
      if (y < 0.7 * H && x > 3 * c.dp && x < L - 3 * c.dp)
        {
          const double exact = 1000.0 * g * (H - y);
          const double err   = std::abs(ps.p[i] / exact - 1);
          worst_p            = std::max(worst_p, err);
          sum_err += err;
          ++n_band;
        }
    }
  const double mean_err = sum_err / n_band;
  const double v_ref    = std::sqrt(g * H);
  std::cout << "hydrostatic: mean |p/(rho g d) - 1| = " << 100 * mean_err
            << " %, worst " << 100 * worst_p << " %, max speed "
            << 100 * vmax / v_ref << " % of sqrt(gH), steps "
            << solver.n_steps() << "\n";
  EXPECT_LT(mean_err, 0.01);
  EXPECT_LT(vmax, 0.01 * v_ref);
}
