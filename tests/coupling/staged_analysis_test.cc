// The staged analysis: the hand-off criterion and region, the seeding of the
// region from the FEM state (mass, pore pressure, boundary heads), the
// Kozeny-Carman map back, and the staged sheet-pile run against the seed's
// experiment and the full-domain SPH (issue: staged seepage-to-failure).
#include <seepfail/coupling/case_file.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

namespace
{
  namespace fs = std::filesystem;
  using namespace seepfail;

  const fs::path cases = fs::path(SEEPFAIL_SOURCE_DIR) / "apps" / "cases";

  fs::path
  scratch(const std::string &name)
  {
    const fs::path d = fs::temp_directory_path() /
                       ("seepfail_staged_" + std::to_string(::getpid())) / name;
    fs::create_directories(d);
    return d;
  }

  /** The shipped staged case with @p edit applied to its text (the mesh
   *  path made absolute), parsed. */
  coupling::Case
  staged_case(const std::function<std::string(std::string)> &edit = {})
  {
    std::ifstream     in(cases / "staged_sheet_pile_loose.prm");
    std::stringstream s;
    s << in.rdbuf();
    std::string text =
      std::regex_replace(s.str(),
                         std::regex("\\.\\./\\.\\./meshes"),
                         (fs::path(SEEPFAIL_SOURCE_DIR) / "meshes").string());
    if (edit)
      text = edit(text);
    const fs::path file = scratch("cases") / "staged.prm";
    std::ofstream(file) << text;
    return coupling::Case(file);
  }

  /** The FEM steady state of the tank at the upstream head 0.03 + dH. */
  struct SteadyTank
  {
    fem::SeepageParameters  p;
    fem::RichardsProblem<2> problem;

    SteadyTank(const coupling::Case &c, const double dH)
        : p(with_head(c.fem(), dH))
        , problem(p, MPI_COMM_SELF)
    {
      problem.setup();
      problem.run([] {});
    }

    static fem::SeepageParameters
    with_head(fem::SeepageParameters p, const double dH)
    {
      p.time.mode = "steady";
      std::ostringstream h;
      h << "0:" << 0.03 + dH;
      p.boundaries[0].hydrograph = fem::TimeSeries::parse(h.str(), "test");
      return p;
    }
  };
} // namespace

TEST(StagedHandOff, KozenyCarmanRatio)
{
  // k ~ e^3 / (1 + e) (Carrier 2003): 1 at the initial void ratio; e = 1
  // against e0 = 0.5: (1/2) / (0.125/1.5) = 6.
  EXPECT_DOUBLE_EQ(coupling::kozeny_carman_ratio(0.7, 0.7), 1.0);
  EXPECT_NEAR(coupling::kozeny_carman_ratio(1.0, 0.5), 6.0, 1e-12);
  EXPECT_LT(coupling::kozeny_carman_ratio(0.6, 0.7), 1.0);
}

TEST(StagedHandOff, RegionDilatesThePrismAndKeepsOnlyInflowCutFaces)
{
  const auto              c = staged_case();
  SteadyTank              tank(c, 0.13);
  auto                    staged = c.staged();
  coupling::HandOffRegion r;
  // Terzaghi's prism FS above the threshold: no hand-off.
  EXPECT_FALSE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 1.1, r));
  // At or below it: the prism [0, D/2] x [-D, 0] dilated by the 0.1 m
  // buffer, up to the ground.  Downstream and below, the seepage leaves
  // that box, so with cut faces only where it enters the region reaches
  // the tank's right wall and floor; upstream it enters (a cut face).
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  EXPECT_NEAR(r.x0, -0.1, 1e-9);
  EXPECT_NEAR(r.x1, 0.4, 1e-9);
  EXPECT_NEAR(r.z0, -0.3, 1e-9);
  EXPECT_NEAR(r.z1, 0.0, 1e-9);
  // The local FS (i_cr / i_up) falls below 1 next to the pile at this head
  // (the plain prism FS is 0.93).
  EXPECT_LT(r.min_local_fs, 1.0);
  EXPECT_GT(r.low_fs_area, 0.0);
  staged.cut_faces = "any";
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  EXPECT_NEAR(r.x0, -0.1, 1e-9);
  EXPECT_NEAR(r.x1, 0.125, 1e-9);
  EXPECT_NEAR(r.z0, -0.15, 1e-9);
}

TEST(StagedHandOff, SeedsTheRegionWithItsMassTheFemPorePressureAndHeads)
{
  const auto c = staged_case();
  SteadyTank tank(c, 0.13);
  auto       staged            = c.staged();
  staged.cut_faces             = "any";
  staged.initial_pore_pressure = "fem";
  coupling::HandOffRegion r;
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  const auto s =
    coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r);
  // On the lattice of the region (x from the pile, z from the ground) the
  // soil fills it exactly; the pile's wall box (4 dp x D) is the slit the
  // mesh has without thickness, left out of the mesh side.
  EXPECT_NEAR(s.mass.soil_error(), 0.0, 1e-9);
  EXPECT_NEAR(s.mass.wall_volume, 0.04 * 0.05, 1e-9);
  // Water: the FEM's theta(psi) over the region and the free water to the
  // FEM heads on the ground; the free-water levels fall on lattice rows at
  // this head (0.16 and 0.03 m), so the difference is the quadrature's.
  EXPECT_LT(std::abs(s.mass.water_error()), 0.01)
    << "pore water " << s.mass.pore_water_particles << " / "
    << s.mass.pore_water_mesh << ", free water " << s.mass.free_water_particles
    << " / " << s.mass.free_water_mesh;
  EXPECT_NEAR(s.upstream_level, 0.16, 1e-9);
  EXPECT_NEAR(s.tailwater_level, 0.03, 1e-9);
  // Pore water at rho_w g psi of the FEM, particle by particle.
  const auto &ps     = s.particles;
  double      worst  = 0;
  std::size_t n_pore = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == sph::ParticleKind::fluid && ps.phase[i] == 0 &&
        ps.x[i][1] < 0)
      {
        double               psi;
        dealii::Tensor<1, 2> g;
        ASSERT_TRUE(
          tank.problem.evaluate(dealii::Point<2>(ps.x[i][0], ps.x[i][1]),
                                psi,
                                g));
        worst = std::max(worst, std::abs(ps.p[i] - 1000 * 9.81 * psi));
        ++n_pore;
      }
  EXPECT_GT(n_pore, 300u);
  EXPECT_LT(worst, 1e-6);
  // Each cut-face segment carries the FEM head at its centre:
  // h = z_ref + p_ref / (rho_w g).
  const auto &d = s.description;
  ASSERT_EQ(d.pressure_boundaries.size(), s.n_pressure_segments);
  unsigned checked = 0;
  for (const auto &b : d.pressure_boundaries)
    if (b.porosity < 1)
      {
        const double xc = 0.5 * (b.box.lower[0] + b.box.upper[0]);
        const double zc = b.reference_level;
        // on the face, just inside the region (on the lattice: x1 = 0.13)
        const double xs =
          std::clamp(xc, d.domain.lower[0] + 1e-7, d.domain.upper[0] - 1e-7);
        double               psi;
        dealii::Tensor<1, 2> g;
        ASSERT_TRUE(tank.problem.evaluate(dealii::Point<2>(xs, zc), psi, g));
        EXPECT_NEAR(b.pressures.back(), 1000 * 9.81 * psi, 1e-6);
        ++checked;
      }
  EXPECT_GE(checked, 10u);
}

// The staged analysis of the seed's sheet-pile test, loose sand (apps/cases/
// staged_sheet_pile_loose.prm; its header says how it is set up).  Seed P1
// Table 2.1.1: dH_cr = 142 mm.  The full-domain SPH of the same tank at the
// same dp (tests/sph/sheet_pile_test.cc) stands at 140 mm and fails at 150.
TEST(StagedSheetPile, FailsWithinTenPercentOfTheExperiment)
{
  const auto     c   = staged_case([](std::string t) {
    return std::regex_replace(t,
                              std::regex("set Write snapshots = true"),
                              "set Write snapshots = false");
  });
  const fs::path dir = scratch("run");
  RunDirectory   run(dir, "staged", "test");
  coupling::run_case(c, run, MPI_COMM_SELF);
  const auto &res = run.results();
  ASSERT_TRUE(res.at("staged_ground_failed").get<bool>());
  const auto &h = res.at("staged_handoffs");
  ASSERT_GE(h.size(), 1u);
  // The first hand-off: the first 10 mm step at which the FEM's plain
  // Terzaghi prism FS has fallen below 1 (121 mm in this tank).
  EXPECT_NEAR(h[0].at("delta_H_m").get<double>(), 0.13, 1e-9);
  EXPECT_LE(h[0].at("prism_safety_factor").get<double>(), 1.0);
  for (const auto &x : h)
    {
      EXPECT_LT(std::abs(x.at("soil_mass_error").get<double>()), 0.01);
      EXPECT_LT(std::abs(x.at("water_mass_error").get<double>()), 0.01);
    }
  const double dH = res.at("staged_delta_H_at_failure_m").get<double>();
  std::cout << "Staged sheet pile (loose): " << h.size()
            << " hand-offs, failed at dH = " << dH
            << " m (seed 0.142 m; full-domain SPH: stands 0.140, fails "
               "0.150), SPH "
            << res.at("staged_sph_wall_s").get<double>() << " s of "
            << res.at("staged_wall_s").get<double>() << " s\n";
  EXPECT_NEAR(dH, 0.142, 0.10 * 0.142);
  // Every hand-off before the failing one stood.
  for (std::size_t k = 0; k + 1 < h.size(); ++k)
    EXPECT_FALSE(h[k].at("sph_failed").get<bool>());
  // Within one head step of the full-domain SPH's first failing head.
  EXPECT_LE(std::abs(dH - 0.150), 0.010 + 1e-9);
}

TEST(StagedCaseFile, BadStagedEntriesAreNamed)
{
  const auto error = [](const std::string &from, const std::string &to) {
    try
      {
        staged_case([&](std::string t) {
          return std::regex_replace(t, std::regex(from), to);
        });
      }
    catch (const coupling::CaseError &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  auto m = error("set Hold time               = 0.8", "set Hold time = 0");
  EXPECT_NE(m.find("Staged/Hold time"), std::string::npos) << m;
  m = error("set Buffer                  = 0.1",
            "set Buffer = 0.1\n  set Region = 0.1,0 ; 0,1");
  EXPECT_NE(m.find("Staged/Region"), std::string::npos) << m;
  EXPECT_NE(m.find("x1 > x0"), std::string::npos) << m;
  m = error("-0.02,-0.05 ; 0.02,0.5", "-0.02,-0.05 ; 0.02");
  EXPECT_NE(m.find("Staged/Wall boxes"), std::string::npos) << m;
  m = error("set Criterion               = prism", "set Criterion = sometimes");
  EXPECT_NE(m.find("Criterion"), std::string::npos) << m;
}
