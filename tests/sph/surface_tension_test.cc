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
    CaseDescription c;
    c.dp                                  = dp;
    c.gravity                             = {0, 0, 0};
    c.phases                              = {water(10.0), water(10.0)};
    c.phases[0].name                      = "outer";
    c.phases[1].name                      = "inner";
    c.phases[1].surface_tension           = sigma;
    c.numerics.hydrostatic_initialisation = false;
    c.numerics.background_pressure        = sigma / dp; // see validate()
    c.numerics.av_alpha                   = 0.02;
    const double L                        = 3 * R;
    const double t                        = c.wall_layers * c.dp + 1e-9;
    c.domain                              = Box{{-L, -L, 0}, {L, L, 0}};
    c.wall_boxes = {Box{{-L - t, -L - t, 0}, {L + t, -L, 0}},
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
