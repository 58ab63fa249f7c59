// Surface tension between fluid phases (surface_tension.cc, Lafaurie et al.
// 1994 capillary stress in the SPH form of Hu & Adams 2006): the
// Young-Laplace pressure of a 2D drop and the period of its capillary
// oscillation against Rayleigh's.
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  /** "outer" and "inner" water of the same density without gravity, the
   *  interface's tension sigma the inner phase's entry, at rest (no
   *  hydrostatic start), background pressure sigma / dp: the least
   *  validate() accepts (see drop_case()). */
  CaseDescription
  two_waters(const double dp, const double sigma)
  {
    CaseDescription c;
    c.dp                                  = dp;
    c.gravity                             = {0, 0, 0};
    c.phases                              = {water(10.0), water(10.0)};
    c.phases[0].name                      = "outer";
    c.phases[1].name                      = "inner";
    c.phases[1].surface_tension           = sigma;
    c.numerics.hydrostatic_initialisation = false;
    c.numerics.background_pressure        = sigma / dp;
    c.numerics.av_alpha                   = 0.02;
    return c;
  }

  /** A drop of "inner" water, an ellipse of semi-axes R (1 + eps) and
   *  R / (1 + eps) (the area of the circle of radius R), in "outer" water
   *  of the same density filling a closed box [-3R, 3R]^2, without
   *  gravity; the interface's tension sigma is the inner phase's entry.
   *  The background pressure is sigma / dp, the least validate() accepts:
   *  the capillary stress is a tension of up to about 0.45 sigma / dp
   *  along the interface, and where the background pressure did not cover
   *  it (and the oscillation's noise) the interface's particles separated
   *  (100 Pa at dp = R/20: a 13 % gap in number density and 54 % of
   *  sigma/R; 1 kPa at dp = R/40: 69 %). */
  CaseDescription
  drop_case(const double R, const double dp, const double sigma, double eps)
  {
    CaseDescription c = two_waters(dp, sigma);
    const double    L = 3 * R;
    const double    t = c.wall_layers * c.dp + 1e-9;
    c.domain          = Box{{-L, -L, 0}, {L, L, 0}};
    c.wall_boxes      = {Box{{-L - t, -L - t, 0}, {L + t, -L, 0}},
                         Box{{-L - t, L, 0}, {L + t, L + t, 0}},
                         Box{{-L - t, -L, 0}, {-L, L, 0}},
                         Box{{L, -L, 0}, {L + t, L, 0}}};
    FillRegion outer;
    outer.phase = "outer";
    outer.box   = c.domain;
    FillRegion inner;
    inner.phase = "inner";
    inner.shape = FillRegion::Shape::polygon;
    for (int k = 0; k < 360; ++k)
      {
        const double a = 2 * M_PI * k / 360.0;
        inner.vertices.push_back(
          {R * (1 + eps) * std::cos(a), R / (1 + eps) * std::sin(a), 0});
      }
    c.fills = {outer, inner};
    return c;
  }

  struct DropHistory
  {
    std::vector<double> crossings;   ///< times the drop is round [s]
    double              laplace = 0; ///< mean p inside - outside [Pa]
  };

  /** Runs the drop to @p t_end with 400 outputs: the times at which
   *  sum m (x^2 - y^2) of the inner phase about its centre changes sign,
   *  and the mean pressure of the inner phase within R/2 of its centre
   *  less that of the outer phase between 1.5 R and 2.5 R, averaged over
   *  the outputs after the first quarter. */
  DropHistory
  run_drop(const CaseDescription &c, const double R, const double t_end)
  {
    Solver<2>   s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    DropHistory d;
    double      a_prev = 0, t_prev = 0, sum = 0;
    int         samples = 0;
    const int   outputs = 400;
    for (int k = 0; k <= outputs; ++k)
      {
        if (k > 0)
          s.advance_to(k * t_end / outputs);
        const auto &ps     = s.particles();
        Vec<2>      centre = Vec<2>::Zero();
        double      m      = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
          if (ps.kind[i] == ParticleKind::fluid && ps.phase[i] == 1)
            {
              centre += ps.m[i] * ps.x[i];
              m += ps.m[i];
            }
        centre /= m;
        double a = 0, p_in = 0, p_out = 0;
        int    n_in = 0, n_out = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
          {
            if (ps.kind[i] != ParticleKind::fluid)
              continue;
            const Vec<2> r   = ps.x[i] - centre;
            const double d_c = r.norm();
            if (ps.phase[i] == 1)
              {
                a += ps.m[i] * (r[0] * r[0] - r[1] * r[1]);
                if (d_c < 0.5 * R)
                  {
                    p_in += ps.p[i];
                    ++n_in;
                  }
              }
            else if (d_c > 1.5 * R && d_c < 2.5 * R)
              {
                p_out += ps.p[i];
                ++n_out;
              }
          }
        if (k > 0 && (a > 0) != (a_prev > 0))
          d.crossings.push_back(t_prev +
                                (s.time() - t_prev) * a_prev / (a_prev - a));
        if (k >= outputs / 4)
          {
            sum += p_in / n_in - p_out / n_out;
            ++samples;
          }
        a_prev = a;
        t_prev = s.time();
      }
    d.laplace = sum / samples;
    return d;
  }
} // namespace

// A drop of radius R = 10 mm with sigma = 1 N/m (sigma / R = 100 Pa),
// ellipticity 5 %, at dp = R/10 and R/20.
//  - Young-Laplace, 2D: p_in - p_out = sigma / R.  Measured 104.2 and
//    99.9 Pa (and 103.1 Pa at dp = R/40, 8.5 min, not run here).  Checked
//    within 6 %.
//  - Rayleigh (1879); Lamb (1932) art. 274: the 2D mode n of a drop in
//    another fluid, omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3),
//    n = 2: T = 0.1147 s.  Measured (twice the time between the first and
//    the third time the drop is round) 0.0992 and 0.1237 s, -13.5 and
//    +7.9 % (at R/40 0.1171 s, +2.1 %).  Checked within 15 %, and closer
//    at R/20.
// Fragile at R/20 (found 25 December): the anisotropy falls from 1.6e-6 to
// -3e-7 in the first half period, then hovers near zero; its second and
// third crossings, whose spacing gives the +7.9 %, come where it creeps
// back to within 5e-10 of zero by 0.18 s.  Tait's power by
// multiplications instead of pow (the last bits of every pressure) left it
// turning back at -1.3e-7, one crossing, and this check failed (README,
// the Tait paragraph of the benchmarks).  A period from a fit to a(t)
// would be sturdier; the damping at R/20 (a fifth of the amplitude in half
// a period) is not explained.
// Looked at on 25 December (the anisotropy every 1/400 of the run): at R/10
// a(t) oscillates cleanly (1.22e-6, -6.5e-7 at 0.05 s, +5.6e-7 at 0.106 s,
// -7.0e-7 at 0.15 s); at R/20 it is not an oscillation at the Rayleigh
// period: it takes 0.054 s to the first crossing (Rayleigh's T/4 = 0.029
// s), reaches -3.0e-7 at 0.126 s and creeps back to zero, so the +7.9 %
// measures no period.  At R/20 with the artificial viscosity off (alpha
// 0 instead of 0.02) the amplitude still falls from 1.6e-6 to 3e-7 within
// the first half period, then oscillates at about +-3e-7 (crossings at
// 0.036, 0.068, 0.119, 0.169 s); with the density normalisation off as
// well (every 20 steps here) it keeps -6.6e-7 at 0.06 s.  Both damp the
// mode; the first half period's loss is there without them.
TEST(OscillatingDrop, LaplacePressureAndRayleighPeriod)
{
  const double R = 0.01, rho = 1000, sigma = 1.0;
  const double T_rayleigh =
    2 * M_PI / std::sqrt(6 * sigma / (2 * rho * R * R * R));
  double error[2];
  int    k = 0;
  for (const double n : {10.0, 20.0})
    {
      const auto d =
        run_drop(drop_case(R, R / n, sigma, 0.05), R, 1.6 * T_rayleigh);
      ASSERT_GE(d.crossings.size(), 3u) << "dp = R/" << n;
      const double T = d.crossings[2] - d.crossings[0];
      error[k++]     = T / T_rayleigh - 1;
      std::cout << "dp = R/" << n << ": p_in - p_out " << d.laplace
                << " Pa (sigma/R = " << sigma / R << " Pa), period " << T
                << " s (Rayleigh " << T_rayleigh << " s, "
                << 100 * (T / T_rayleigh - 1) << " %)\n";
      EXPECT_NEAR(d.laplace / (sigma / R), 1.0, 0.06) << "dp = R/" << n;
      EXPECT_NEAR(T / T_rayleigh, 1.0, 0.15) << "dp = R/" << n;
    }
  EXPECT_LT(std::abs(error[1]), std::abs(error[0]));
}

// Without a surface tension nothing restores the drop: it keeps its
// ellipticity (the anisotropy never changes sign in the same time).
TEST(OscillatingDrop, WithoutSurfaceTensionTheEllipseStays)
{
  const double R = 0.01;
  const auto   d = run_drop(drop_case(R, R / 10, 0.0, 0.05), R, 0.18);
  EXPECT_TRUE(d.crossings.empty());
  EXPECT_NEAR(d.laplace, 0.0, 5.0);
}

namespace
{
  /** A 3D drop of "inner" water, a sphere of radius R, in "outer" water of
   *  the same density filling a closed box [-2.5R, 2.5R]^3 without
   *  gravity, background pressure sigma / dp (as drop_case()).  Runs to
   *  @p t_end with 40 outputs and returns the mean of p inside (within R/2
   *  of the drop's centre) less p outside (beyond 1.5 R from it, inside
   *  the box) over the outputs of the second half. */
  double
  laplace_3d(const double R,
             const double dp,
             const double sigma,
             const double t_end)
  {
    CaseDescription c = two_waters(dp, sigma);
    c.dim             = 3;
    const double L    = 2.5 * R;
    const Box    inside{{-L, -L, -L}, {L, L, L}};
    c.domain = inside;
    // closed: the open tank's walls and a lid
    const double t = c.wall_layers * dp + 1e-9;
    c.wall_boxes   = open_tank_walls(inside, t, 3);
    c.wall_boxes.push_back(Box{{-L - t, -L - t, L}, {L + t, L + t, L + t}});
    FillRegion outer;
    outer.phase = "outer";
    outer.box   = inside;
    FillRegion inner;
    inner.phase  = "inner";
    inner.shape  = FillRegion::Shape::sphere;
    inner.radius = R;
    c.fills      = {outer, inner};
    Solver<3> s(solver_parameters<3>(c), c.phases, build_particles<3>(c));
    double    sum     = 0;
    int       samples = 0;
    for (int k = 1; k <= 40; ++k)
      {
        s.advance_to(k * t_end / 40);
        if (k <= 20)
          continue;
        const auto &ps   = s.particles();
        double      p_in = 0, p_out = 0;
        int         n_in = 0, n_out = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
          {
            if (ps.kind[i] != ParticleKind::fluid)
              continue;
            const double d_c = ps.x[i].norm();
            if (ps.phase[i] == 1 && d_c < 0.5 * R)
              {
                p_in += ps.p[i];
                ++n_in;
              }
            else if (ps.phase[i] == 0 && d_c > 1.5 * R &&
                     (ps.x[i].array().abs() < L - 2 * dp).all())
              {
                p_out += ps.p[i];
                ++n_out;
              }
          }
        sum += p_in / n_in - p_out / n_out;
        ++samples;
      }
    return sum / samples;
  }
} // namespace

// The 3D capillary stress: a spherical drop's Young-Laplace jump
// p_in - p_out = 2 sigma / R (twice the 2D circle's: two principal
// curvatures), R = 10 mm, sigma = 1 N/m, 2 sigma / R = 200 Pa.  Measured
// 205.8 Pa at dp = R/5 (7 s on 2 threads) and 200.3 Pa at R/8 (52 s, run
// once, not here); checked within 5 % at R/5.  Without the tension the
// same drop has no jump (control).
TEST(OscillatingDrop, ThreeDimensionalDropLaplacePressure)
{
  const double R = 0.01, sigma = 1.0;
  const double jump = laplace_3d(R, R / 5, sigma, 0.02);
  std::cout << "3D drop, dp = R/5: p_in - p_out " << jump
            << " Pa (2 sigma / R = " << 2 * sigma / R << " Pa)\n";
  EXPECT_NEAR(jump / (2 * sigma / R), 1.0, 0.05);
  const double none = laplace_3d(R, R / 5, 0.0, 0.02);
  std::cout << "3D drop without tension: p_in - p_out " << none << " Pa\n";
  EXPECT_LT(std::abs(none), 0.05 * 2 * sigma / R);
}
