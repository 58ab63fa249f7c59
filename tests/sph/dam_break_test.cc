// Dam break: surge front against Martin & Moyce (1952), convergence with dp,
// and the seed's viscous variant (P3 3.1.2).
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double a = 0.05715; // Martin & Moyce column width [m]
  constexpr double g = 9.81;

  /** Surge front: the foremost water particle plus half a spacing [m]. */
  double
  front(const Solver<2> &s)
  {
    const auto &ps = s.particles();
    double      x  = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        x = std::max(x, ps.x[i][0]);
    return x + 0.5 * s.parameters().dp;
  }

  /** Z = z/a every 0.05 in T = t sqrt(2g/a), up to T_max. */
  std::vector<double>
  front_history(const CaseDescription &c, double T_max)
  {
    Solver<2> solver(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    const double        time_scale = std::sqrt(a / (2 * g));
    std::vector<double> Z{front(solver) / a};
    for (int k = 1; k * 0.05 <= T_max + 1e-9; ++k)
      {
        solver.advance_to(k * 0.05 * time_scale);
        Z.push_back(front(solver) / a);
      }
    return Z;
  }

  /** Z at T by linear interpolation of a history. */
  double
  at(const std::vector<double> &Z, double T)
  {
    const double      u = T / 0.05;
    const std::size_t k = std::min<std::size_t>(std::size_t(u), Z.size() - 2);
    return Z[k] + (u - k) * (Z[k + 1] - Z[k]);
  }

  /** max |Z_sph(T - shift)/Z_exp - 1| over the data with T <= 3. */
  double
  max_error(const std::vector<double> &Z, double shift)
  {
    double e = 0;
    for (const auto &[T, Zexp] : martin_moyce())
      if (T <= 3.0)
        e = std::max(e, std::abs(at(Z, std::max(0.0, T - shift)) / Zexp - 1));
    return e;
  }
} // namespace

// Martin & Moyce (1952), Fig. 3, n^2 = 2: front Z = z/a against
// T = t sqrt(2g/a); DESIGN.md section 6 aims at 5 % for T <= 3.  The
// experiment's column was released by removing a diaphragm, which delays the
// early surge; the comparison is therefore reported both as measured and
// with the best constant shift of the time origin (|shift| <= 0.25, i.e.
// <= 13 ms), and the front speed dZ/dT over 1.2 <= T <= 2.55 is compared
// with the data's.
TEST(DamBreak, FrontFollowsMartinMoyceAndConvergesWithDp)
{
  std::vector<std::vector<double>> runs;
  for (const double n : {10.0, 20.0, 40.0})
    {
      runs.push_back(front_history(dam_break_2d(a, a / n), 3.0));
      const auto  &Z    = runs.back();
      const double raw  = max_error(Z, 0.0);
      double       best = raw, best_shift = 0;
      for (double s = -0.25; s <= 0.25 + 1e-9; s += 0.01)
        if (max_error(Z, s) < best)
          {
            best       = max_error(Z, s);
            best_shift = s;
          }
      std::cout << "dp = a/" << n
                << ": front max error for T <= 3: " << 100 * raw
                << " % as measured, " << 100 * best
                << " % with the time origin shifted by " << best_shift
                << "; Z(T):";
      for (const auto &[T, Zexp] : martin_moyce())
        if (T <= 3)
          std::cout << " " << T << ":" << at(Z, T) << "/" << Zexp;
      std::cout << "\n";
      if (n == 40.0)
        {
          EXPECT_LT(best, 0.05);
          EXPECT_LT(raw, 0.12);
          // Front speed against the data between T = 1.219 and 2.547.
          const double slope_sph = (at(Z, 2.547) - at(Z, 1.219)) / 1.328;
          const double slope_exp = (2.995 - 1.474) / 1.328;
          std::cout << "front speed dZ/dT: SPH " << slope_sph << ", M&M "
                    << slope_exp << "\n";
          EXPECT_NEAR(slope_sph / slope_exp, 1.0, 0.05);
        }
    }
  // Convergence: the change from a/20 to a/40 is smaller than from a/10 to
  // a/20 (max over the data points).
  double d1 = 0, d2 = 0;
  for (const auto &[T, Zexp] : martin_moyce())
    if (T <= 3)
      {
        d1 = std::max(d1, std::abs(at(runs[1], T) - at(runs[0], T)));
        d2 = std::max(d2, std::abs(at(runs[2], T) - at(runs[1], T)));
      }
  std::cout << "max |dZ| a/10 -> a/20: " << d1 << ", a/20 -> a/40: " << d2
            << "\n";
  EXPECT_LT(d2, d1);
}

// P3 3.1.2: with 1000 times the viscosity of water the column collapses
// visibly slower.
TEST(DamBreak, ThousandTimesViscousColumnCollapsesVisiblySlower)
{
  auto water_case   = dam_break_2d(a, a / 20);
  auto viscous_case = water_case;
  viscous_case.phases[0].viscosity *= 1000.0;
  const auto   Zw = front_history(water_case, 2.6);
  const auto   Zv = front_history(viscous_case, 2.6);
  const double w = at(Zw, 2.547), v = at(Zv, 2.547);
  std::cout << "Z(T = 2.547): water " << w << ", 1000x viscous " << v << "\n";
  EXPECT_LT(v, w - 0.15 * (w - 1.0));
}
