// The shipped FEM case files validate, and the sheet-pile tank (Gmsh mesh
// with a slit made by the Crack plugin) gives a head jump across the pile
// and a Terzaghi prism safety factor of the right size.
#include "fem_test_utils.h"

#include <seepfail/fem/benchmark.h>
#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_output.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace seepfail::fem;

namespace
{
  SeepageParameters
  read_case(const std::filesystem::path &file)
  {
    dealii::ParameterHandler prm;
    SeepageParameters::declare_parameters(prm);
    prm.declare_entry("Analysis", "fem", dealii::Patterns::Anything());
    prm.parse_input(file.string(), "", true);
    SeepageParameters p;
    p.parse_parameters(prm, file.parent_path());
    return p;
  }

  const std::filesystem::path cases =
    std::filesystem::path(SEEPFAIL_SOURCE_DIR) / "apps" / "cases";
} // namespace

TEST(CaseFiles, EveryFemCaseValidates)
{
  unsigned int n = 0;
  for (const auto &e : std::filesystem::directory_iterator(cases))
    {
      const std::string name = e.path().filename().string();
      if (name.rfind("fem_", 0) != 0 && name.rfind("sheet_pile_", 0) != 0)
        continue;
      SCOPED_TRACE(name);
      EXPECT_NO_THROW(read_case(e.path()).validate());
      ++n;
    }
  EXPECT_GE(n, 4u);
}

TEST(SheetPileTank, PrismCriticalHeadsMatchTheSeedWithinTenPercent)
{
  const auto p = read_case(cases / "sheet_pile_tank.prm");
  p.validate();
  RichardsProblem<2> problem(p, MPI_COMM_SELF);
  problem.setup();
  problem.run([] {});
  double               up, down;
  dealii::Tensor<1, 2> g;
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(-0.002, -0.02), up, g));
  ASSERT_TRUE(problem.evaluate(dealii::Point<2>(0.002, -0.02), down, g));
  // dH = 0.1 m: the pile carries a good part of the head loss
  EXPECT_GT(up - down, 0.03);
  seepfail::RunDirectory run(test_support::scratch("tank"), "t", "t", false);
  SeepageOutput<2>       out(problem, run);
  const PrismResult      prism = out.terzaghi_prism();
  // loose sand: i_cr = 1.65 / (1 + 0.918) = 0.860 (seed P1 eq. 2.5.1)
  EXPECT_NEAR(prism.critical_gradient, 1.65 / 1.9182, 1e-3);
  const double dH_cr = 0.1 * prism.safety_factor;
  std::cout << "Sheet-pile tank: h_a/dH = " << prism.mean_excess_head / 0.1
            << ", Terzaghi FS at dH = 0.1 m: " << prism.safety_factor
            << " -> dH_cr = " << dH_cr << " m (with side friction "
            << 0.1 * prism.safety_factor_friction
            << " m; seed P1 Table 2.1.1: 0.142 m)\n";
  // DESIGN §6 / seed P1 Table 2.1.1: Delta H_cr = 142 mm (loose, D_r =
  // 14 %) and 194 mm (dense, 81 %).  The plain prism is conservative (below
  // the measurement); with side friction within 10 % of it.  Saturated
  // steady flow is linear in the head and k cancels, so the dense ground's
  // critical head is the loose one scaled by i_cr (e = 0.670 at 81 %).
  const double dH_cr_friction = 0.1 * prism.safety_factor_friction;
  EXPECT_LT(dH_cr, 0.142);
  EXPECT_NEAR(dH_cr_friction, 0.142, 0.10 * 0.142);
  const double icr_dense = 1.65 / (1 + 0.97 - 0.81 * 0.37);
  const double dense     = dH_cr_friction * icr_dense / prism.critical_gradient;
  EXPECT_LT(dH_cr * icr_dense / prism.critical_gradient, 0.194);
  EXPECT_NEAR(dense, 0.194, 0.10 * 0.194);
}

// The pile as the SPH cases model it (meshes/sheet_pile_tank_thick_pile.geo:
// 40 mm thick, a notch instead of the slit) in the steady tank at dH = 0.1
// m, with the prism D x D/2 next to its downstream face (x = 0.02 m).  The
// flow's longer way round the thick pile's 40 mm bottom face takes head off
// the prism's base: measured h_a / dH = 0.255 against 0.356 with the slit
// (0.72 times; the loose case's hydrograph at 125 mm: 0.0319 against
// 0.0445 m, FS 1.35 against 0.97).  The full-domain SPH with its 40 mm pile
// holds 0.027-0.034 m there at 120 mm (README, "The FEM's pile and the
// SPH's").
TEST(SheetPileTank, ThickPileAsInTheSphTakesHeadOffThePrism)
{
  auto slit       = read_case(cases / "sheet_pile_tank.prm");
  auto thick      = slit;
  thick.mesh.file = std::filesystem::path(SEEPFAIL_SOURCE_DIR) / "meshes" /
                    "sheet_pile_tank_thick_pile.msh";
  thick.post.pile_x = 0.02;
  double ratio[2];
  int    k = 0;
  for (auto *p : {&slit, &thick})
    {
      p->validate();
      RichardsProblem<2> problem(*p, MPI_COMM_SELF);
      problem.setup();
      problem.run([] {});
      seepfail::RunDirectory run(test_support::scratch(k == 0 ? "slit"
                                                              : "thick"),
                                 "t",
                                 "t",
                                 false);
      SeepageOutput<2>       out(problem, run);
      const PrismResult      prism = out.terzaghi_prism();
      ratio[k++]                   = prism.mean_excess_head / 0.1;
    }
  std::cout << "h_a / dH: slit " << ratio[0] << ", 40 mm pile " << ratio[1]
            << " (" << ratio[1] / ratio[0] << " times)\n";
  EXPECT_NEAR(ratio[1] / ratio[0], 0.72, 0.03);
}

// Modified Picard from a small first step (Celia et al. 1990, with the
// floor of C in the matrix): the raising case's tank from a 1 ms step, the
// ground saturated below the 50 mm head.  With the floor C_min = 1e-4 1/m
// also at saturated nodes (S_s = 1e-5 1/m) the iteration had contracted
// by about 0.89 per step (4e-6 m left after 50 iterations), the step shrank
// below the minimum and the run failed at t = 0; without it at nodes
// saturated at both levels each step converges in 2 iterations.
TEST(SheetPileRaising, ModifiedPicardConvergesFromAMillisecondFirstStep)
{
  auto p              = read_case(cases / "sheet_pile_raising.prm");
  p.time.initial_step = 1e-3;
  p.time.end_time     = 20;
  p.validate();
  RichardsProblem<2> problem(p, MPI_COMM_SELF);
  problem.setup();
  ASSERT_NO_THROW(problem.run([] {}));
  std::cout << "1 ms first step: " << problem.n_steps << " steps, "
            << problem.total_nonlinear << " Picard iterations, "
            << problem.n_failed_steps << " failed\n";
  EXPECT_EQ(problem.n_failed_steps, 0u);
  EXPECT_LE(problem.total_nonlinear, 3 * problem.n_steps);
}

// A probe or the Terzaghi prism off the mesh is refused before any output
// (a 5 m deep prism in the 0.3 m deep tank had counted its missing base as
// zero excess head and finished the run).
TEST(SheetPileTank, ProbesAndPrismOffTheMeshAreRefusedNamingTheEntry)
{
  const auto message = [](const SeepageParameters &p) {
    RichardsProblem<2> problem(p, MPI_COMM_SELF);
    problem.setup();
    seepfail::RunDirectory run(test_support::scratch("tank_off_mesh"),
                               "t",
                               "t",
                               false);
    try
      {
        SeepageOutput<2> out(problem, run);
      }
    catch (const std::runtime_error &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  auto p = read_case(cases / "sheet_pile_tank.prm");
  p.validate();
  EXPECT_EQ(message(p), "");
  auto deep             = p;
  deep.post.penetration = 5.0;
  const auto m          = message(deep);
  EXPECT_NE(m.find("Terzaghi prism"), std::string::npos) << m;
  EXPECT_NE(m.find("leaves the mesh"), std::string::npos) << m;
  auto far = p;
  far.post.point_probes.push_back({10.0, 10.0});
  const auto m2 = message(far);
  EXPECT_NE(m2.find("Point probes"), std::string::npos) << m2;
  EXPECT_NE(m2.find("outside the mesh"), std::string::npos) << m2;
}

TEST(RechargeCase, ReportsARisingWaterTableUnderTheInfiltration)
{
  auto p          = read_case(cases / "fem_recharge.prm");
  p.time.end_time = 1440; // two output times of the 2 h case
  p.post.vtu      = false;
  p.validate();
  const auto             dir = test_support::scratch("recharge");
  seepfail::RunDirectory run(dir, "recharge", "test", true);
  run_seepage_analysis(p, run, MPI_COMM_SELF);
  ASSERT_TRUE(std::filesystem::exists(dir / "fem_water_table.csv"));
  ASSERT_TRUE(std::filesystem::exists(dir / "fem_phreatic_line_0002.csv"));
  const auto r = run.results();
  EXPECT_LT(r.at("fem_water_balance_relative_error").get<double>(), 1e-5);
  // infiltration enters through the recharge strip
  EXPECT_GT(
    r.at("fem_boundary_inflow_m3_per_s").at("top_recharge").get<double>(),
    0);
}

TEST(FemBenchmark, RunsAndPrintsOneRowPerLevel)
{
  // `seepfail bench fem` entry; SEEPFAIL_FEM_BENCH_LEVEL=N for more levels
  unsigned int max_level = 0;
  if (const char *l = std::getenv("SEEPFAIL_FEM_BENCH_LEVEL"))
    max_level = std::stoi(l);
  std::ostringstream  out;
  FemBenchmarkOptions options;
  options.max_level = max_level;
  run_fem_benchmark(options, out, MPI_COMM_SELF);
  std::cout << out.str();
  // comment, header, then per level its row and the row of its time split
  std::istringstream       in(out.str());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  ASSERT_EQ(lines.size(), 2 + 2 * (max_level + 1));
  for (unsigned int level = 0; level <= max_level; ++level)
    {
      std::istringstream row(lines[2 + 2 * level]);
      unsigned int       l = 99;
      row >> l;
      EXPECT_EQ(l, level);
      EXPECT_NE(lines[3 + 2 * level].find("split [s]: nonlinear assembly"),
                std::string::npos);
    }
}
