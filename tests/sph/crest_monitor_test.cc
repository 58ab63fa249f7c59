// The crest monitor of a dike (the residual height against overflow of the
// seed's P2 2.2 and P4 Table 3.2.1) against the geometry it is seeded from.
//
// Closed form: a trapezoidal dike of height H = 0.3 m, crest 0.1 m wide and
// slopes 1:2 (meshes/dike.geo) on a foundation 0.1 m deep, seeded on the
// dp lattice.  Each column of the footprint then holds the soil up to the
// last lattice row inside the trapezoid, so its measured surface lies
// within dp of the trapezoid's height at the column's centre; the crest's
// columns measure H exactly (top row at H - dp/2).  A soil particle thrown
// up above the crest, or lying apart on the downstream ground, is not part
// of the dike's body and must not count; a column emptied down to the
// foundation measures zero.
#include <seepfail/sph/crest_monitor.h>
#include <seepfail/sph/geometry.h>

#include "sph_test_cases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double H = 0.3, dp = 0.01;

  /** Height of the trapezoid (toes 0.05 and 1.35, crest 0.65-0.75). */
  double
  dike_height(const double x)
  {
    if (x <= 0.05 || x >= 1.35)
      return 0.0;
    if (x < 0.65)
      return (x - 0.05) / 2.0;
    if (x <= 0.75)
      return H;
    return (1.35 - x) / 2.0;
  }

  CaseDescription
  dry_dike()
  {
    CaseDescription c;
    c.dp     = dp;
    auto s   = soil(1e-4);
    c.phases = {s};
    c.domain = {{0, -0.1, 0}, {1.6, 0.6, 0}};
    FillRegion foundation;
    foundation.phase = "soil";
    foundation.box   = {{0, -0.1, 0}, {1.6, 0, 0}};
    FillRegion dike;
    dike.phase    = "soil";
    dike.shape    = FillRegion::Shape::polygon;
    dike.vertices = {{0.05, 0, 0}, {0.65, H, 0}, {0.75, H, 0}, {1.35, 0, 0}};
    c.fills       = {foundation, dike};
    c.crest_monitor.enabled         = true;
    c.crest_monitor.ground_level    = 0;
    c.crest_monitor.footprint_lower = 0.05;
    c.crest_monitor.footprint_upper = 1.35;
    c.crest_monitor.crest_lower     = 0.65;
    c.crest_monitor.crest_upper     = 0.75;
    return c;
  }
} // namespace

TEST(CrestMonitor, MeasuresTheSeededDikeColumnByColumn)
{
  const auto c = dry_dike();
  Solver<2>  solver(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  const CrestMonitor<2> monitor(c.crest_monitor, solver);
  const auto            profile = monitor.profile(solver);
  ASSERT_EQ(profile.size(), 130u);
  double worst = 0;
  for (std::size_t k = 0; k < profile.size(); ++k)
    {
      const double xc = 0.05 + (k + 0.5) * dp;
      worst           = std::max(worst, std::abs(profile[k] - dike_height(xc)));
    }
  EXPECT_LE(worst, dp) << "a column's surface is off the trapezoid";
  EXPECT_NEAR(monitor.initial().highest, H, 1e-9);
  EXPECT_NEAR(monitor.initial().crest_mean, H, 1e-9);
  EXPECT_DOUBLE_EQ(monitor.initial().soil_fraction, 1.0);
}

TEST(CrestMonitor, IgnoresLooseSoilAndMeasuresAnEmptiedColumnAsZero)
{
  const auto c  = dry_dike();
  auto       ps = build_particles<2>(c);
  // Remove the soil of the crest's column 0.70-0.71 above the ground, and
  // throw one soil particle 0.1 m above the crest and another 5 dp above
  // the downstream slope.
  std::vector<char> keep(ps.size(), 1);
  std::size_t       soil_particle = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        if (ps.x[i][0] > 0.70 && ps.x[i][0] < 0.71 && ps.x[i][1] > 0)
          keep[i] = 0;
        else
          soil_particle = i;
      }
  const std::size_t n = ps.size();
  ps.for_each_array([&](auto &array) {
    if (array.size() != n)
      return;
    std::size_t w = 0;
    for (std::size_t r = 0; r < n; ++r)
      if (keep[r])
        array[w++] = array[r];
    array.resize(w);
  });
  for (std::size_t r = 0, w = 0; r < n; ++r)
    if (keep[r])
      {
        if (r == soil_particle)
          soil_particle = w;
        ++w;
      }
  for (const Vec<2> &x : {Vec<2>(0.685, H + 0.1), Vec<2>(1.205, 0.125)})
    {
      const auto k = soil_particle;
      ps.add(x, ParticleKind::fluid, ps.phase[k], ps.m[k], ps.rho[k], ps.h0[k]);
      ps.porosity.back() = ps.porosity[k];
    }
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.id[i] = static_cast<std::uint32_t>(i);
  Solver<2>             solver(solver_parameters<2>(c), c.phases, ps);
  const CrestMonitor<2> monitor(c.crest_monitor, solver);
  const auto            profile = monitor.profile(solver);
  EXPECT_EQ(profile[65], 0.0) << "the emptied column 0.70-0.71";
  EXPECT_NEAR(profile[63], H, 1e-9) << "under the thrown particle";
  EXPECT_NEAR(profile[115], dike_height(1.205), dp)
    << "under the particle lying apart on the downstream slope";
  EXPECT_NEAR(monitor.initial().highest, H, 1e-9);
  // Crest columns 0.65-0.75: ten, one of them empty.
  EXPECT_NEAR(monitor.initial().crest_mean, 0.9 * H, 1e-9);
}
