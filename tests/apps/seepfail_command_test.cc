// The seepfail command as a user meets it: exit codes and messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace
{
  namespace fs = std::filesystem;

  struct Result
  {
    int         exit_code;
    std::string output; // stdout and stderr together
  };

  Result
  seepfail(const std::string &arguments)
  {
    const std::string command =
      std::string(SEEPFAIL_EXECUTABLE) + " " + arguments + " 2>&1";
    FILE *pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr)
      return {-1, "popen failed"};
    std::string           output;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr)
      output += buffer.data();
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
  }

  fs::path
  write_case(const std::string &name, const std::string &text)
  {
    const fs::path dir = fs::temp_directory_path() /
                         ("seepfail_cmd_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / name;
    std::ofstream(file) << text;
    return file;
  }

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace

TEST(SeepfailCommand, VersionNamesGitRevision)
{
  const auto r = seepfail("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "seepfail 0.")) << r.output;
  EXPECT_TRUE(contains(r.output, "(git ")) << r.output;
  EXPECT_TRUE(contains(r.output, "deal.II 9.4")) << r.output;
}

TEST(SeepfailCommand, HelpListsSubcommands)
{
  const auto r = seepfail("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char *sub : {"run", "check", "params", "compare", "bench"})
    EXPECT_TRUE(contains(r.output, sub)) << sub;
}

TEST(SeepfailCommand, CheckNamesMisspeltEntryAndLine)
{
  const auto file =
    write_case("typo.prm", "set Analysis = sph\n\nset Tilte = x\n");
  const auto r = seepfail("check " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "typo.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "Line <3>")) << r.output;
  EXPECT_TRUE(contains(r.output, "Tilte")) << r.output;
  EXPECT_TRUE(contains(r.output, "Did you mean 'Title'")) << r.output;
}

TEST(SeepfailCommand, CheckNamesMisspeltSubsectionWithItsNeighbours)
{
  const auto file = write_case(
    "typo_sub.prm",
    "set Analysis = fem\nsubsection FEM\n  subsection Solver\n  end\nend\n");
  const auto r = seepfail("check " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "Line <3>")) << r.output;
  EXPECT_TRUE(contains(r.output, "FEM.Solver")) << r.output;
  EXPECT_TRUE(contains(r.output, "'FEM/Nonlinear solver'")) << r.output;
  EXPECT_TRUE(contains(r.output, "'FEM/Linear solver'")) << r.output;
}

// `check` and `run` read a FEM case's mesh: a point probe off it is bad
// input (exit code 2, no output folder).
TEST(SeepfailCommand, CheckRefusesAProbeOffTheMesh)
{
  std::ifstream     in(fs::path(SEEPFAIL_SOURCE_DIR) /
                   "apps/cases/sheet_pile_tank.prm");
  std::stringstream text;
  text << in.rdbuf();
  std::string t =
    std::regex_replace(text.str(),
                       std::regex("\\.\\./\\.\\./meshes"),
                       (fs::path(SEEPFAIL_SOURCE_DIR) / "meshes").string());
  t               = std::regex_replace(t,
                         std::regex("set Point probes = [^\n]*"),
                         "set Point probes = 0.01, -0.05; 3, 3");
  const auto file = write_case("probe_off.prm", t);
  const auto ok   = seepfail("check " + (fs::path(SEEPFAIL_SOURCE_DIR) /
                                       "apps/cases/sheet_pile_tank.prm")
                                        .string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const auto r = seepfail("check " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "probe_off.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "Point probes")) << r.output;
  EXPECT_TRUE(contains(r.output, "outside the mesh")) << r.output;
  // `run` refuses it the same way, before it makes the output folder.
  const auto out = file.parent_path() / "probe_off_results";
  fs::remove_all(out);
  const auto run = seepfail("run " + file.string() + " -o " + out.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(contains(run.output, "Point probes")) << run.output;
  EXPECT_FALSE(fs::exists(out)) << run.output;
}

TEST(SeepfailCommand, CheckRejectsValueOutsideItsPattern)
{
  const auto file = write_case("bad_value.prm", "set Analysis = dem\n");
  const auto r    = seepfail("check " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "bad_value.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "dem")) << r.output;
  EXPECT_TRUE(contains(r.output, "fem|sph|staged")) << r.output;
}

TEST(SeepfailCommand, MissingCaseFileIsBadInputAndWritesNothing)
{
  const fs::path out = fs::temp_directory_path() / "seepfail_cmd_never";
  fs::remove_all(out);
  const auto r = seepfail("run /nonexistent/case.prm --output " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "/nonexistent/case.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot open")) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SeepfailCommand, InvalidCaseLeavesEarlierResultsUntouched)
{
  const fs::path out = fs::temp_directory_path() /
                       ("seepfail_cmd_keep_" + std::to_string(::getpid()));
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{\"status\": \"finished\"}\n";
  const auto file = write_case("bad.prm", "set Analysis = fem\nset X = 1\n");
  const auto r = seepfail("run " + file.string() + " --output " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  std::ifstream in(out / "summary.json");
  std::string   text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"status\": \"finished\"}\n");
  fs::remove_all(out);
}

TEST(SeepfailCommand, ParamsPrintsDocumentationAllowedValuesAndDefaults)
{
  const auto r = seepfail("params");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "set Analysis = fem")) << r.output;
  EXPECT_TRUE(
    contains(r.output, "# Allowed: [Selection fem|sph|staged|holding test ]"));
  EXPECT_TRUE(contains(r.output, "subsection SPH"));
  EXPECT_TRUE(contains(r.output, "subsection FEM"));
  const auto j = seepfail("params --format json");
  EXPECT_EQ(j.exit_code, 0);
  EXPECT_TRUE(contains(j.output, "\"documentation\""));
}

// The JSON that `seepfail params --format json` writes is a case file
// (README, Case files): read back, with Analysis = sph, it passes `check`.
// Names with '_' (Air bubbles/I_ss) had broken deal.II's reading ("You
// can't ask for entry <I").  A JSON array is refused, naming where; a
// syntax error names its line.
TEST(SeepfailCommand, ParamsJsonReadsBackAndArraysAreNamed)
{
  const auto j = seepfail("params --format json");
  ASSERT_EQ(j.exit_code, 0);
  ASSERT_TRUE(contains(j.output, "\"I_ss\"")) << j.output.substr(0, 200);
  const std::string sph =
    std::regex_replace(j.output,
                       std::regex("\"Analysis\": \\{\\s*\"value\": \"fem\""),
                       "\"Analysis\": {\"value\": \"sph\"",
                       std::regex_constants::format_first_only);
  ASSERT_NE(sph, j.output);
  const auto back = seepfail("check " + write_case("all.json", sph).string());
  EXPECT_EQ(back.exit_code, 0) << back.output;
  const auto arr = seepfail(
    "check " +
    write_case("array.json", R"({"Analysis": {"value": "sph"}, "SPH": [1, 2]})")
      .string());
  EXPECT_EQ(arr.exit_code, 2) << arr.output;
  EXPECT_TRUE(contains(arr.output, "'SPH' is a JSON array")) << arr.output;
  EXPECT_TRUE(contains(arr.output, "array.json")) << arr.output;
  const auto syntax = seepfail(
    "check " +
    write_case("syntax.json", "{\"Analysis\": {\"value\": \"sph\"},\n oops}")
      .string());
  EXPECT_EQ(syntax.exit_code, 2) << syntax.output;
  EXPECT_TRUE(contains(syntax.output, "syntax.json: line 2")) << syntax.output;
}

TEST(SeepfailCommand, UnknownSubcommandIsBadInput)
{
  const auto r = seepfail("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

// `seepfail compare` checks its cases and options before it runs anything.
TEST(SeepfailCommand, CompareRefusesWrongCasesAndOptionsAndWritesNothing)
{
  const fs::path out = fs::temp_directory_path() /
                       ("seepfail_cmd_compare_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cases = std::string(SEEPFAIL_SOURCE_DIR) + "/apps/cases/";
  // the staged case where the full-domain SPH case belongs
  auto r = seepfail("compare --sph " + cases +
                    "staged_sheet_pile_loose.prm -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "staged_sheet_pile_loose.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "Analysis = sph")) << r.output;
  // an SPH case without a failure monitor has no reservoir to hold
  r =
    seepfail("compare --sph " + cases + "sph_dam_break.prm -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "sph_dam_break.prm")) << r.output;
  EXPECT_TRUE(contains(r.output, "Upstream probe")) << r.output;
  // held heads out of order
  r = seepfail("compare --heads 0.15,0.14 -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "ascending (entry 2)")) << r.output;
  r = seepfail("compare --ground medium -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "loose")) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SeepfailCommand, HoldingTestsPrintTheSeedTableAndWriteCsv)
{
  // P1 Table 2.1.2 with the air-bubble model (calibration guarded in
  // tests/fem/air_bubble_model_test.cc): a table, a CSV per case and a
  // finished summary.
  const fs::path out = fs::temp_directory_path() /
                       ("seepfail_cmd_holding_" + std::to_string(::getpid()));
  const auto r = seepfail("holding-tests --no-figures -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "classification right in 7 of 8")) << r.output;
  EXPECT_TRUE(contains(r.output, "D-3")) << r.output;
  EXPECT_TRUE(fs::exists(out / "L-2" / "holding_test.csv"));
  std::ifstream in(out / "summary.json");
  std::string   text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "\"status\": \"finished\"")) << text;
  fs::remove_all(out);
}

TEST(SeepfailCommand, EveryShippedCaseFilePassesCheck)
{
  std::size_t n = 0;
  for (const auto &entry :
       fs::directory_iterator(fs::path(SEEPFAIL_SOURCE_DIR) / "apps/cases"))
    {
      if (entry.path().extension() != ".prm")
        continue;
      const auto r = seepfail("check " + entry.path().string());
      EXPECT_EQ(r.exit_code, 0) << r.output;
      ++n;
    }
  EXPECT_GE(n, 10u);
}

// Ctrl-C (SIGINT) during a run: the SPH stops after its current step, keeps
// a restart state, and the run ends as a failure that summary.json states
// (before, the process died and summary.json said "running" for good).
TEST(SeepfailCommand, InterruptedRunSaysSoAndKeepsARestartState)
{
  const fs::path out = fs::temp_directory_path() /
                       ("seepfail_cmd_interrupt_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string dam_break =
    std::string(SEEPFAIL_SOURCE_DIR) + "/apps/cases/sph_dam_break.prm";
  // The shipped dam break runs about a minute.  SIGINT once its SPH has
  // started (its diagnostics file exists) and run 0.5 s: a signal at a fixed
  // 3 s after the start could land before the handlers were installed on a
  // loaded machine (MPI's start-up) and kill the process outright.  The
  // shell's exit status is the run's (wait).
  const std::string diagnostics = (out / "sph_diagnostics.csv").string();
  const std::string command =
    "sh -c '" + std::string(SEEPFAIL_EXECUTABLE) + " run " + dam_break +
    " -o " + out.string() + " --no-figures 2>&1 & pid=$!; i=0; " +
    "while [ ! -f " + diagnostics + " ] && [ $i -lt 1200 ]; do sleep 0.05; " +
    "i=$((i + 1)); done; sleep 0.5; kill -INT $pid; wait $pid'";
  FILE *pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string           output;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr)
    output += buffer.data();
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_TRUE(contains(output, "interrupted by SIGINT in the SPH at t = "))
    << output;
  std::ifstream     in(out / "summary.json");
  std::stringstream summary;
  summary << in.rdbuf();
  EXPECT_TRUE(contains(summary.str(), "\"status\": \"failed\""))
    << summary.str();
  EXPECT_TRUE(contains(summary.str(), "sph_interrupted_at_s")) << summary.str();
  EXPECT_TRUE(fs::exists(out / "sph_checkpoint.bin"));
  fs::remove_all(out);
}
