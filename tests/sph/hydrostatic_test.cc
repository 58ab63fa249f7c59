// Hydrostatic tank: pressure against rho g d, spurious speeds (DESIGN.md 6).
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double g = 9.81;

  /** Settled tank: pressure against rho g (level - y) below the surface
   *  layer (y < 0.7 H) and away from the wall kernels (3 dp), and the
   *  largest fluid speed. */
  struct TankError
  {
    double mean = 0, worst = 0, v_max = 0;
  };

  TankError
  tank_error(const Solver<2> &solver,
             const double     level,
             const double     H,
             const double     L,
             const double     dp)
  {
    const auto &ps = solver.particles();
    TankError   e;
    int         n_band = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          continue;
        e.v_max        = std::max(e.v_max, ps.v[i].norm());
        const double y = ps.x[i][1], x = ps.x[i][0];
        if (y < 0.7 * H && x > 3 * dp && x < L - 3 * dp)
          {
            const double err =
              std::abs(ps.p[i] / (1000.0 * g * (level - y)) - 1);
            e.worst = std::max(e.worst, err);
            e.mean += err;
            ++n_band;
          }
      }
    e.mean /= n_band;
    return e;
  }

  /** Water at rest in a 2D tank L wide, dp = H / 30, filled to @p level
   *  (a free-water level between lattice rows with @p level_top). */
  CaseDescription
  water_tank(const double H,
             const double L,
             const double level,
             const bool   level_top)
  {
    CaseDescription c;
    c.dp     = H / 30;
    c.phases = {water(20.0)};
    add_tank_2d(c, L, 1.5 * H);
    FillRegion f;
    f.box       = Box{{0, 0, 0}, {L, level, 0}};
    f.level_top = level_top;
    c.fills.push_back(f);
    c.numerics.av_alpha = 0.02;
    return c;
  }
} // namespace

// DESIGN.md section 6: "hydrostatic tank, p = rho g d at rest, < 1 %
// pressure error, no spurious drift"; issue 4: spurious speeds below 1 % of
// sqrt(g H) after settling.
TEST(HydrostaticTank, PressureWithinOnePercentOfRhoGDAndSpeedsBelowOnePercent)
{
  const double          H = 0.1, L = 0.1;
  const CaseDescription c = water_tank(H, L, H, false);
  Solver<2> solver(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  solver.advance_to(1.0);

  const auto   e     = tank_error(solver, H, H, L, c.dp);
  const double v_ref = std::sqrt(g * H);
  std::cout << "hydrostatic: mean |p/(rho g d) - 1| = " << 100 * e.mean
            << " %, worst " << 100 * e.worst << " %, max speed "
            << 100 * e.v_max / v_ref << " % of sqrt(gH), steps "
            << solver.n_steps() << "\n";
  EXPECT_LT(e.mean, 0.01);
  EXPECT_LT(e.v_max, 0.01 * v_ref);
}

// A free-water level between two lattice rows (FillRegion::level_top, the
// seed's 5 mm raising steps at dp = 10 mm): the row the level cuts holds
// the cut fraction of its columns, and the tank settles to the hydrostatic
// pressure of that level, p = rho g (H_level - y) within 1 % as above (the
// lattice top, half a row lower, would be 3.3 % low at mid-depth).
TEST(HydrostaticTank, LevelBetweenLatticeRowsGivesItsHydrostaticPressure)
{
  const double          H = 0.1, L = 0.1;
  const double          level     = H + 0.5 * H / 30; // half a row above H
  const CaseDescription c         = water_tank(H, L, level, true);
  const auto            particles = build_particles<2>(c);
  // 30 columns: 30 whole rows and half of the 31st row.
  std::size_t n_fluid = 0, n_top = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.kind[i] == ParticleKind::fluid)
      {
        ++n_fluid;
        n_top += particles.x[i][1] > H;
      }
  EXPECT_EQ(n_fluid, 30u * 30u + 15u);
  EXPECT_EQ(n_top, 15u);
  Solver<2> solver(solver_parameters<2>(c), c.phases, particles);
  solver.advance_to(1.0);

  const auto e       = tank_error(solver, level, H, L, c.dp);
  const auto lattice = tank_error(solver, H, H, L, c.dp);
  std::cout << "level between rows: mean |p/(rho g (H_level - y)) - 1| = "
            << 100 * e.mean
            << " % (against the lattice top H: " << 100 * lattice.mean
            << " %), max speed " << 100 * e.v_max / std::sqrt(g * H)
            << " % of sqrt(gH)\n";
  EXPECT_LT(e.mean, 0.01);
  EXPECT_LT(e.v_max, 0.01 * std::sqrt(g * H));
}
