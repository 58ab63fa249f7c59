// Upward seepage through a soil column (DESIGN.md section 6; Terzaghi 1943,
// Theoretical Soil Mechanics, section 102, the seed's P1 2.1): the ground
// stays put while the upward gradient is below the critical gradient
// i_cr = (G_s - 1)/(1 + e) = (1 - n)(G_s - 1), and heaves (boils) above it.
//
// Set-up (2D, dp = 5 mm; upward_seepage_block() of seepage_block.h): a soil
// column H = 0.1 m high and L = 0.05 m wide
// between friction-free side walls, on an open pressure boundary (a filter
// the water passes and the soil does not, PressureBoundary in solver.h)
// through which water enters; Hw = 0.03 m of free water above the soil
// leaves through a second open pressure boundary at the top.  The layers
// carry the steady pressure field p(y) = rho_w g (H + Hw - y) + i rho_w g
// (H - y) below the soil surface (head drop i H across the soil) and the
// hydrostatic field above it; the run starts from that steady state with
// sigma'_v = (gamma' - i gamma_w)(H - y) (zero above i_cr) and K0 = 1 - sin
// phi laterally.
//
// Measured: the mean vertical displacement of the soil after 0.2 s, in
// particle spacings, and the mean soil velocity at the end.  At rest it
// stays below 0.01 dp; a free plug at i = 1.05 i_cr, the net upward force
// (i - i_cr) gamma_w over the mixture's density, would accelerate at about
// 0.25 m/s^2 and rise 5 mm = 1 dp in 0.2 s; the column rises at a steady
// few mm/s instead (the water has to follow it through the bottom layer),
// and a rise of 0.05 dp with the column still moving counts as heave.
// Both layers are outlet buffers (PressureBoundary::outflow): the seepage
// leaves through the top one, and the bottom one lets a surging column push
// water back.
#include "sph_test_cases.h"

#include <seepfail/sph/drag.h>
#include <seepfail/sph/seepage_block.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double rho_w = 1000.0;
  constexpr double g     = standard_gravity;

  struct SeepageResult
  {
    double i_cr          = 0; ///< (1 - n)(G_s - 1)
    double mean_rise     = 0; ///< mean soil displacement upward [m]
    double max_soil_v    = 0; ///< [m/s]
    double mean_soil_v_y = 0; ///< [m/s]
  };

  SeepageResult
  run_upward_seepage(const double       i_over_icr,
                     const double       t_end,
                     const unsigned int pore_water_filter = 0,
                     const double       density_diffusion = 0.0)
  {
    SeepageBlockOptions o; // L 0.05, H 0.1, Hw 0.03, dp 5 mm
    o.i_over_icr = i_over_icr;
    auto b       = upward_seepage_block(o, water(20.0), soil(1e-4));
    b.prm.pore_water_filter_interval   = pore_water_filter;
    b.prm.pore_water_density_diffusion = density_diffusion;
    SeepageResult r;
    r.i_cr = b.i_cr;
    std::vector<double> y0;
    Solver<2>           solver(b.prm, b.phases, std::move(b.particles));
    for (std::size_t a = 0; a < solver.particles().size(); ++a)
      if (solver.particles().kind[a] == ParticleKind::fluid &&
          solver.particles().phase[a] == 1)
        y0.push_back(solver.particles().x[a][1]);
    const double mean_y0 = [&] {
      double s = 0;
      for (double y : y0)
        s += y;
      return s / y0.size();
    }();
    solver.advance_to(t_end);
    const auto &p   = solver.particles();
    double      sum = 0;
    long        n   = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
      if (p.kind[a] == ParticleKind::fluid && p.phase[a] == 1)
        {
          sum += p.x[a][1];
          r.mean_soil_v_y += p.v[a][1];
          r.max_soil_v = std::max(r.max_soil_v, p.v[a].norm());
          ++n;
        }
    r.mean_rise = sum / n - mean_y0;
    r.mean_soil_v_y /= n;
    std::cout << "upward seepage i/i_cr = " << i_over_icr << " (i_cr " << r.i_cr
              << ", pore water filter every " << pore_water_filter
              << " steps, density diffusion " << density_diffusion
              << "), t = " << t_end << " s: mean rise " << r.mean_rise / o.dp
              << " dp, mean soil v_y " << r.mean_soil_v_y
              << " m/s, max soil speed " << r.max_soil_v << " m/s, "
              << solver.n_steps() << " steps\n";
    return r;
  }
} // namespace

// Terzaghi's criterion bracketed at +-10 %: the column stays at 0.9 i_cr
// and heaves at 1.1 i_cr.  Measured (t = 0.15 s): mean rise 4.8e-4 dp at
// 0.9 i_cr, 0.11 dp at 1.1 i_cr (3.7e-4 m/s); with the density diffusion
// of the next test 5.6e-5 dp and 0.21 dp (9.3e-3 m/s).
TEST(UpwardSeepage, GroundStaysBelowAndHeavesAboveCriticalGradient)
{
  const double dp = 0.005;
  EXPECT_LT(run_upward_seepage(0.9, 0.15).mean_rise, 0.01 * dp);
  EXPECT_GT(run_upward_seepage(1.1, 0.15).mean_rise, 0.05 * dp);
}

// The brief's target: the onset within 5 % of i_cr, with the pore water's
// delta-SPH density diffusion (delta = 0.1, SolverParameters::
// pore_water_density_diffusion).  Measured at t = 0.2 s, mean rise in dp
// (mean soil velocity at the end): 0.95 i_cr 4.4e-5 (2.3e-6 m/s, at rest),
// 1.05 i_cr 0.149 (4.6e-3 m/s, rising; 0.24-0.28 dp at 0.3 s).  Without
// the diffusion 0.95 i_cr crept 0.030 dp (2.1e-3 m/s: the pore pressure's
// saw-tooth, about a quarter of the 49 Pa margin of the effective stress
// at the base, let the top of the column move) and 1.05 i_cr rose 0.087
// dp and stopped.  Before the top layer was an outlet (seepage_block.cc)
// the water the seepage carried up was held under a closed layer, its head
// rose 1.3 dp above hydrostatic in 0.3 s and brought the gradient across
// the soil back to i_cr: every column above i_cr lifted by a fraction of dp
// and stopped (1.05 i_cr: 0.036 dp with the diffusion).
TEST(UpwardSeepage, OnsetWithinFivePercentOfCriticalGradient)
{
  const double dp    = 0.005;
  const auto   below = run_upward_seepage(0.95, 0.2, 0, 0.1);
  const auto   above = run_upward_seepage(1.05, 0.2, 0, 0.1);
  EXPECT_LT(below.mean_rise, 0.01 * dp);
  EXPECT_LT(std::abs(below.mean_soil_v_y), 1e-4);
  EXPECT_GT(above.mean_rise, 0.05 * dp);
  EXPECT_GT(above.mean_soil_v_y, 1e-3); // still rising
}

// With the pore water's pressure saw-tooth filtered (linear MLS of rho/n
// every 20 steps, Solver::smooth_pore_water(), as in the sheet-pile cases)
// the ground holds at 0.95 i_cr, and heaves at 1.2 i_cr.  Measured (t = 0.2
// s, mean rise in dp, mean soil v_y at the end): 0.95 i_cr 4.5e-5 (1.4e-6
// m/s), 1.2 i_cr 0.33 (surging: mean v_y -0.024 m/s, max soil speed 0.059
// m/s).  With the closed top layer (before) the column stopped up to 1.1
// i_cr (0.05 dp) and rose 0.105 dp at 1.2 i_cr.
TEST(UpwardSeepage, FilteredGroundHoldsAtNinetyFivePercentAndHeavesAbove)
{
  const double dp = 0.005;
  EXPECT_LT(run_upward_seepage(0.95, 0.2, 20).mean_rise, 0.01 * dp);
  EXPECT_GT(run_upward_seepage(1.2, 0.2, 20).mean_rise, 0.05 * dp);
}

// The inflow layer under the column moves with its water's inflow speed,
// q / n; the soil sees it as a wall at rest (its continuity too).  With the
// layer's speed in the soil's continuity equation the soil next to it was
// compressed by a wall driven into it at the seepage speed: in a staged
// region of the loose sheet pile (k = 1e-2 m/s) the soil density next to
// the cut face rose 0.9 % in 0.5 s and the pore pressure of the region
// 2-7 mm of head above the FEM's.  Here, at k = 1e-2 m/s and 0.5 i_cr
// (inflow q / n = 11 mm/s), the soil's partial density after 0.1 s (2.2 dp
// of inflow) must stay within 0.1 % of its start at every particle, the
// mean within 0.02 %; closed-form: a rigid skeleton at rest has
// d rho_s / dt = 0.
TEST(UpwardSeepage, SoilNextToTheInflowLayerKeepsItsDensity)
{
  SeepageBlockOptions o;
  o.i_over_icr = 0.5;
  auto b       = upward_seepage_block(o, water(20.0), soil(1e-2));
  b.prm.pore_water_filter_interval = 20;
  Solver<2>           solver(b.prm, b.phases, std::move(b.particles));
  std::vector<double> rho0(solver.particles().size(), 0.0);
  for (std::size_t a = 0; a < solver.particles().size(); ++a)
    rho0[a] = solver.particles().rho[a];
  std::vector<std::uint32_t>      id0(solver.particles().id.begin(),
                                 solver.particles().id.end());
  std::map<std::uint32_t, double> rho_of_id;
  for (std::size_t a = 0; a < rho0.size(); ++a)
    if (solver.particles().kind[a] == ParticleKind::fluid &&
        solver.particles().phase[a] == 1)
      rho_of_id[id0[a]] = rho0[a];
  solver.advance_to(0.1);
  const auto &p     = solver.particles();
  double      worst = 0, mean = 0, y_worst = 0;
  long        n = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    if (p.kind[a] == ParticleKind::fluid && p.phase[a] == 1)
      {
        const double e = p.rho[a] / rho_of_id.at(p.id[a]) - 1;
        if (std::abs(e) > worst)
          worst = std::abs(e), y_worst = p.x[a][1];
        mean += e;
        ++n;
      }
  mean /= n;
  std::cout << "soil on an inflow layer (k 1e-2 m/s, 0.5 i_cr), 0.1 s: "
            << "max |rho/rho0 - 1| " << worst << " (at y = " << y_worst
            << " m), mean " << mean << "\n";
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(std::abs(mean), 2e-4);
}
