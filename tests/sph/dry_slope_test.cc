// Dry cohesionless slope (issue 5: dry soil runs as a granular material on
// its own) against limit equilibrium.
//
// Closed form: a slope of a cohesionless soil at angle beta has the safety
// factor FS = tan(phi) / tan(beta) against sliding on a plane parallel to
// its face (the infinite slope; Taylor 1948, Fundamentals of Soil
// Mechanics, ch. 16; Duncan & Wright 2005, Soil Strength and Slope
// Stability, ch. 6), independent of the slope's height and of the depth of
// the sliding plane, so that a finite dry slope too stands for beta < phi
// and slides for beta > phi (the angle of repose).
//
// Set-up (2D, dp = 5 mm): a dry soil slope 80 mm high on the tank floor,
// its toe 50 mm from the left wall and its crest level running to the right
// wall; the seed's soil (nu = 0.3, n0 = 0.4, G_s = 2.65, P3 2.4) with E0 =
// 15 MPa (the sheet-pile cases' scaling; the limit equilibrium does not
// depend on the stiffness); geostatic start (sigma'_v from the top of each
// column, K0 horizontal), at rest.  The walls are rough for the soil
// (SolverParameters::rough_soil_walls): on the default friction-free floor
// no slope can stand, its base spreading under the lateral earth pressure
// (measured with a stop 2 dp high at the toe, tan phi = 0.5, t = 0.25 s:
// the face moved 31.5 mm at FS = 1.25 and 12.9 mm at FS = 4).
//
// Measured: the displacement of the soil within 3 dp of the face (above
// the bottom three rows) after 0.5 s.
#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  struct SlopeResult
  {
    double max_face_displacement  = 0; ///< largest in the face zone [m]
    double mean_face_displacement = 0; ///< mean in the face zone [m]
    double max_speed              = 0; ///< at the end [m/s]
  };

  /** A slope of tan(beta) = @p tan_beta in soil of tan(phi) = @p tan_phi,
   *  run for @p t_end; the face zone is the soil within 3 dp of the face. */
  SlopeResult
  run_slope(const double tan_beta, const double tan_phi, const double t_end)
  {
    const double    L = 0.5, Hf = 0.0, Hs = 0.08, x_toe = 0.05;
    const double    x_crest = x_toe + Hs / tan_beta;
    CaseDescription c;
    c.dp           = 0.005;
    auto s         = soil(1e-4);
    s.soil.E0      = 15e6;
    s.soil.tan_phi = tan_phi;
    c.phases       = {s};
    add_tank_2d(c, L, 0.2);
    FillRegion f;
    f.phase    = "soil";
    f.shape    = FillRegion::Shape::polygon;
    f.vertices = {{0, 0, 0},
                  {L, 0, 0},
                  {L, Hf + Hs, 0},
                  {x_crest, Hf + Hs, 0},
                  {x_toe, Hf, 0},
                  {0, Hf, 0}};
    c.fills.push_back(f);
    c.numerics.rough_soil_walls = true; // the floor holds the base
    auto ps                     = build_particles<2>(c);
    // Initial positions by permanent id.
    std::vector<Vec<2>> x0(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i)
      x0[ps.id[i]] = ps.x[i];
    Solver<2> solver(solver_parameters<2>(c), c.phases, ps);
    solver.advance_to(t_end);

    // Face zone: within 3 dp of the face line, above the foundation.
    const Vec<2> t_face = Vec<2>(x_crest - x_toe, Hs).normalized();
    const Vec<2> n_face(-t_face[1], t_face[0]); // outward (up-left)
    SlopeResult  r;
    int          count = 0;
    const auto  &p     = solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid)
          continue;
        const Vec<2> &a     = x0[p.id[i]];
        const double  depth = -(a - Vec<2>(x_toe, Hf)).dot(n_face);
        r.max_speed         = std::max(r.max_speed, p.v[i].norm());
        if (a[1] < Hf + 3 * c.dp || a[1] > Hf + Hs - c.dp || depth > 3 * c.dp ||
            depth < 0)
          continue;
        const double d          = (p.x[i] - a).norm();
        r.max_face_displacement = std::max(r.max_face_displacement, d);
        r.mean_face_displacement += d;
        ++count;
      }
    r.mean_face_displacement /= std::max(1, count);
    std::cout << "dry slope tan(beta) = " << tan_beta
              << ", tan(phi) = " << tan_phi << " (FS = " << tan_phi / tan_beta
              << "), t = " << t_end << " s: face zone (" << count
              << " particles) displacement mean "
              << 1000 * r.mean_face_displacement << " mm, max "
              << 1000 * r.max_face_displacement << " mm; max soil speed "
              << r.max_speed << " m/s, " << solver.n_steps() << " steps\n";
    return r;
  }
} // namespace

// The angle of repose: the slope stands at FS = 1.1 and slides at FS = 0.9
// (tan beta = tan phi / FS), for the seed's tan phi = 0.5 and for the dense
// sheet-pile case's 0.84.  Measured (t = 0.5 s, mean / max displacement of
// the face zone): tan phi 0.5: FS 1.25 0.019 / 0.057 mm, FS 1.1 0.043 /
// 0.149 mm, FS 0.9 12.1 / 19.7 mm, FS 0.8 25.5 / 37.3 mm; tan phi 0.84:
// FS 1.1 0.092 / 0.53 mm, FS 0.9 15.2 / 26.3 mm.
TEST(DrySlope, StandsBelowAndSlidesAboveTheFrictionAngle)
{
  const double dp = 0.005;
  for (const double tan_phi : {0.5, 0.84})
    {
      const auto stands = run_slope(tan_phi / 1.1, tan_phi, 0.5);
      EXPECT_LT(stands.mean_face_displacement, 0.1 * dp) << tan_phi;
      EXPECT_LT(stands.max_face_displacement, 0.2 * dp) << tan_phi;
      const auto slides = run_slope(tan_phi / 0.9, tan_phi, 0.5);
      EXPECT_GT(slides.mean_face_displacement, 1.0 * dp) << tan_phi;
    }
}

namespace
{
  /** Mean displacement and velocity along the floor of a dry soil block on
   *  a floor tilted by tan(theta) = @p tan_theta (gravity turned instead),
   *  with the floor's Coulomb friction @p tan_delta, after @p t_end. */
  struct BlockResult
  {
    double displacement = 0; ///< mean along the floor [m]
    double velocity     = 0; ///< mean along the floor [m/s]
  };

  BlockResult
  run_block(const double tan_theta, const double tan_delta, const double t_end)
  {
    // A low trapezoid 200 mm long and 20 mm high with 1:5 ends, so that
    // neither end slumps under the turned gravity (tan phi = 1: its
    // steeper end stands at 28 deg to the turned vertical, well below 45).
    const double    L = 0.6, H = 0.02, x0 = 0.05, len = 0.2, run = 5 * H;
    CaseDescription c;
    c.dp           = 0.005;
    auto s         = soil(1e-4);
    s.soil.E0      = 15e6;
    s.soil.tan_phi = 1.0;
    c.phases       = {s};
    add_tank_2d(c, L, 0.1);
    FillRegion f;
    f.phase    = "soil";
    f.shape    = FillRegion::Shape::polygon;
    f.vertices = {{x0, 0, 0},
                  {x0 + len, 0, 0},
                  {x0 + len - run, H, 0},
                  {x0 + run, H, 0}};
    c.fills.push_back(f);
    const double theta = std::atan(tan_theta);
    c.gravity          = {9.81 * std::sin(theta), -9.81 * std::cos(theta), 0};
    c.numerics.soil_wall_friction = tan_delta;
    auto        ps                = build_particles<2>(c);
    double      xm0               = 0;
    std::size_t ns                = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        {
          xm0 += ps.x[i][0];
          ++ns;
        }
    Solver<2> solver(solver_parameters<2>(c), c.phases, ps);
    solver.advance_to(t_end);
    BlockResult r;
    const auto &p  = solver.particles();
    double      xm = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid)
        {
          xm += p.x[i][0];
          r.velocity += p.v[i][0];
        }
    r.displacement = (xm - xm0) / ns;
    r.velocity /= ns;
    std::cout << "block on a floor tilted by tan(theta) = " << tan_theta
              << ", tan(delta) = " << tan_delta << ", t = " << t_end
              << " s: mean displacement " << 1000 * r.displacement
              << " mm, mean velocity " << r.velocity << " m/s (rigid block "
              << 9.81 *
                   std::max(0.0,
                            std::sin(theta) - tan_delta * std::cos(theta)) *
                   t_end
              << " m/s)\n";
    return r;
  }
} // namespace

// Coulomb friction of a wall for the soil (SolverParameters::
// soil_wall_friction, tan delta): a rigid block on a plane tilted by theta
// slides with a = g (sin theta - tan delta cos theta) when tan delta <
// tan theta and stays at rest otherwise (Coulomb's law of friction; e.g.
// Meriam & Kraige, Engineering Mechanics: Dynamics, ch. 3).  A soil block
// stronger than its base (tan phi = 1 > tan delta) slides on the base as a
// rigid block: its mean speed after 0.1 s within 5 % of a t, for tan theta
// = 0.3 with tan delta = 0.15 and 0 (friction-free); with tan delta = 0.4
// it stays (mean displacement below 1 % of the friction-free block's).
// Measured (dp = 5 mm): tan delta 0: 0.2823 m/s against 0.2819 (+0.2 %),
// 14.1 mm; 0.15: 0.1376 against 0.1409 (-2.3 %); 0.4: 0.042 mm (0.3 %).
TEST(WallFriction, BlockSlidesWithCoulombsAccelerationOrStays)
{
  const double tan_theta = 0.3, t = 0.1, g = 9.81;
  const double theta = std::atan(tan_theta);
  double       free  = 0;
  for (const double tan_delta : {0.0, 0.15})
    {
      const auto   r = run_block(tan_theta, tan_delta, t);
      const double v = g * (std::sin(theta) - tan_delta * std::cos(theta)) * t;
      EXPECT_NEAR(r.velocity / v, 1.0, 0.05) << tan_delta;
      if (tan_delta == 0.0)
        free = r.displacement;
    }
  const auto held = run_block(tan_theta, 0.4, t);
  EXPECT_GT(free, 0.0);
  EXPECT_LT(std::abs(held.displacement), 0.01 * free);
}
