// Rising air bubble in water, density ratio ~1000 (P3 3.2, Figs. 3.2.1-2).
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double W = 0.06, H = 0.10, R = 0.01; // box and bubble [m]

  CaseDescription
  bubble_case(double air_cohesion)
  {
    CaseDescription c;
    c.dp                           = 0.002;
    c.phases                       = {water(10.0), air(1000.0)};
    c.phases[1].cohesion           = air_cohesion; // P3 3.2.2: a = 1 for air
    c.numerics.background_pressure = 1000.0;
    c.numerics.av_alpha            = 0.1;
    add_tank_2d(c, W, H);
    // Closed lid: the box is full of water.
    const double t = c.wall_layers * c.dp + 1e-9;
    c.wall_boxes.push_back(Box{{-t, H, 0}, {W + t, H + t, 0}});
    FillRegion w;
    w.box = Box{{0, 0, 0}, {W, H, 0}};
    FillRegion b;
    b.phase  = "air";
    b.shape  = FillRegion::Shape::sphere;
    b.centre = {0.5 * W, 0.03, 0};
    b.radius = R;
    c.fills  = {w, b};
    return c;
  }

  struct BubbleState
  {
    double      mass = 0, y = 0, gyration = 0, farthest = 0;
    std::size_t n = 0;
  };

  BubbleState
  measure(const Solver<2> &s)
  {
    const auto &ps = s.particles();
    BubbleState b;
    Vec<2>      centre = Vec<2>::Zero();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid && ps.phase[i] == 1)
        {
          b.mass += ps.m[i];
          centre += ps.x[i];
          ++b.n;
        }
    centre /= double(b.n);
    b.y = centre[1];
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid && ps.phase[i] == 1)
        {
          const double d = (ps.x[i] - centre).norm();
          b.gyration += d * d;
          b.farthest = std::max(b.farthest, d);
        }
    b.gyration = std::sqrt(b.gyration / double(b.n));
    return b;
  }
} // namespace

// P3 3.2: the bubble rises by buoyancy, keeps its mass, its particles stay
// together (no leak into the water), and with the Nugent-Posch cohesion
// (P3 eq. 3.2.1) it stays more compact than without (P3 Fig. 3.2.2 vs
// 3.2.1).
TEST(RisingBubble, RisesKeepsMassDoesNotLeakAndIsMoreCompactWithCohesion)
{
  const double t_end = 0.15;
  BubbleState  end[2];
  for (int with = 0; with < 2; ++with)
    {
      const auto c = bubble_case(with ? 1.0 : 0.0);
      Solver<2>  s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
      const auto b0 = measure(s);
      s.advance_to(t_end);
      end[with]     = measure(s);
      const auto &b = end[with];
      std::cout << (with ? "with" : "without") << " cohesion: rise "
                << 1000 * (b.y - b0.y) << " mm in " << t_end
                << " s, radius of gyration " << 1000 * b0.gyration << " -> "
                << 1000 * b.gyration << " mm, farthest air particle "
                << b.farthest / R << " R from the centre, " << s.n_steps()
                << " steps\n";
      EXPECT_EQ(b.mass, b0.mass);
      EXPECT_EQ(b.n, b0.n);
      EXPECT_GT(b.y - b0.y, 0.5 * R); // it rises
      EXPECT_LT(b.farthest, 3.0 * R); // no air particle strays away
    }
  EXPECT_LT(end[1].gyration, end[0].gyration);
}
