// The seed's dike under overflow (P4 3.2, Table 3.2.1: residual height
// against overflow 246 mm with the seepage-control sheet over the whole
// dike, "perfectly protected"; 95 mm with the air-vent hole, 5 mm without a
// countermeasure) with the shipped full-domain cases
// (apps/cases/sph_dike_overflow_sheet.prm, sph_dike_overflow_hole.prm),
// the first 0.2 s (sheet) and 0.3 s (bare) of the overflow (the cases run
// 2.5 s).
//
// Checks: behind the sheet the dike does not move (crest within 1 mm of its
// 300 mm, no soil leaving the footprint); the bare rain-wetted dike's crest
// is eroded by the overflow from the start (more than 10 mm, a column of
// dp, lower; 24 mm measured at 0.3 s, 55 mm at 2.5 s); the sheet's crest
// stands above the bare one's (the seed's ranking sheet > hole).  The
// seed's ranking hole > none is not reproduced by these cases (the trapped
// air of sph_dike_overflow.prm leaves the crest 20 mm higher at 2.5 s;
// README, Dike overflow), and is not checked here.
#include "sph_test_cases.h"

#include <seepfail/coupling/case_file.h>
#include <seepfail/sph/crest_monitor.h>
#include <seepfail/sph/geometry.h>

#include <gtest/gtest.h>

#include <iostream>

using namespace seepfail::sph;

namespace
{
  constexpr double H = 0.3; // the dike's height (meshes/dike.geo) [m]

  CrestSample
  overflow(const std::string &name, const double t_end)
  {
    const seepfail::coupling::Case c(
      std::filesystem::path(SEEPFAIL_SOURCE_DIR) / "apps/cases" / name);
    const auto &d = c.sph();
    EXPECT_TRUE(d.crest_monitor.enabled) << name;
    Solver<2> solver(solver_parameters<2>(d), d.phases, build_particles<2>(d));
    const CrestMonitor<2> monitor(d.crest_monitor, solver);
    EXPECT_NEAR(monitor.initial().crest_mean, H, 1e-9) << name;
    solver.advance_to(t_end);
    const auto s = monitor.evaluate(solver);
    std::cout << name << ": t = " << s.time
              << " s, crest mean = " << s.crest_mean * 1e3
              << " mm, highest = " << s.highest * 1e3
              << " mm, soil left in the footprint = " << s.soil_fraction
              << "\n";
    return s;
  }
} // namespace

TEST(DikeOverflow, TheSheetProtectsTheDikeAndTheBareCrestErodes)
{
  const auto sheet = overflow("sph_dike_overflow_sheet.prm", 0.2);
  EXPECT_NEAR(sheet.crest_mean, H, 1e-3);
  EXPECT_DOUBLE_EQ(sheet.soil_fraction, 1.0);

  const auto bare = overflow("sph_dike_overflow_hole.prm", 0.3);
  EXPECT_LT(bare.crest_mean, H - 0.01);
  EXPECT_GT(sheet.crest_mean, bare.crest_mean + 0.01);
}
