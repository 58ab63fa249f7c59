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
  bubble_case(double surface_tension)
  {
    CaseDescription c;
    c.dp                           = 0.002;
    c.phases                       = {water(10.0), air(1000.0)};
    c.phases[0].surface_tension    = surface_tension; // water-air [N/m]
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
    double      radius = 0; ///< of the disc of the bubble's area [m]
    std::size_t n      = 0;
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
          b.radius += ps.m[i] / ps.rho[i];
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
    b.radius   = std::sqrt(b.radius / M_PI);
    return b;
  }
} // namespace

// P3 3.2: the bubble rises by buoyancy, keeps its mass, its particles stay
// together (no leak into the water), and with surface tension it stays
// more compact than without (P3 Fig. 3.2.2 against 3.2.1).  The seed's
// cohesion (P3 eq. 3.2.1, a = 1 for air) is not used: with the pressure's
// kernel the fluid's pressure cancels it (surface_tension.cc; its effect
// here was 8.04 against 8.08 mm of gyration radius, round-off).  Water's
// own 0.0728 N/m gives this 20 mm bubble an Eotvos number rho g d^2 /
// sigma of 54, where surface tension barely shapes a bubble (Clift, Grace
// & Weber 1978, Fig. 2.5: spherical cap); 1 N/m gives 3.9, where bubbles
// stay nearly round.  Measured at 0.15 s, the bubble's area (sum of m/rho)
// the same in both runs (radius 7.87 and 7.85 mm from the initial 8.44 mm:
// the air settles to the water's pressure): the radius of gyration over
// that of the disc of the bubble's area (1 for a disc) 1.417 without and
// 1.208 with 1 N/m, the farthest air particle 1.40 R and 1.06 R from the
// centre (R = 10 mm, the seeded circle).
TEST(RisingBubble, RisesKeepsMassDoesNotLeakAndIsRounderWithSurfaceTension)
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
      std::cout << (with ? "with" : "without") << " surface tension: rise "
                << 1000 * (b.y - b0.y) << " mm in " << t_end
                << " s, radius of gyration " << 1000 * b0.gyration << " -> "
                << 1000 * b.gyration << " mm, over the disc's "
                << b.gyration / (b.radius / std::sqrt(2.0))
                << ", farthest air particle " << b.farthest / R
                << " R from the centre, area radius " << 1000 * b0.radius
                << " -> " << 1000 * b.radius << " mm, " << s.n_steps()
                << " steps\n";
      EXPECT_EQ(b.mass, b0.mass);
      EXPECT_EQ(b.n, b0.n);
      EXPECT_GT(b.y - b0.y, 0.5 * R); // it rises
      EXPECT_LT(b.farthest, 3.0 * R); // no air particle strays away
    }
  const auto shape = [](const BubbleState &b) {
    return b.gyration / (b.radius / std::sqrt(2.0));
  };
  EXPECT_LT(shape(end[1]) - 1, 0.6 * (shape(end[0]) - 1));
  EXPECT_LT(end[1].farthest, 1.15 * R);
  EXPECT_GT(end[0].farthest, 1.25 * R);
}
