/**
 * @file seepfail.cc
 * @brief The seepfail command: run, check, params, compare, holding-tests,
 *        bench.
 *
 * Exit codes: 0 success; 1 the analysis failed while running; 2 bad input
 * (usage, case file) -- in that case nothing was computed or written.
 */
#include <seepfail/common/interrupt.h>
#include <seepfail/common/progress.h>
#include <seepfail/common/run_directory.h>
#include <seepfail/common/version.h>
#include <seepfail/coupling/case_file.h>
#include <seepfail/coupling/comparison.h>
#include <seepfail/fem/benchmark.h>
#include <seepfail/sph/benchmark.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/revision.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
  using namespace seepfail;

  constexpr int exit_failed    = 1;
  constexpr int exit_bad_input = 2;

  bool
  is_root(MPI_Comm comm)
  {
    return dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /** Print an error on rank 0 only. */
  void
  report_error(MPI_Comm comm, const std::string &message)
  {
    if (is_root(comm))
      std::cerr << "seepfail: error: " << message << std::endl;
  }

  std::string
  full_version()
  {
    std::ostringstream s;
    s << version_string << "\n  deal.II " << DEAL_II_PACKAGE_VERSION
      << ", MPI processes: "
      << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    return s.str();
  }

  int
  command_params(const std::string &format)
  {
    dealii::ParameterHandler prm;
    coupling::declare_case_parameters(prm);
    using PH                    = dealii::ParameterHandler;
    const PH::OutputStyle style = format == "prm"    ? PH::ShortPRM
                                  : format == "json" ? PH::JSON
                                                     : PH::Description;
    if (!is_root(MPI_COMM_WORLD))
      return 0;
    if (format == "text")
      coupling::print_parameter_reference(std::cout);
    else
      prm.print_parameters(std::cout, style);
    return 0;
  }

  /** The message of a case's input error, with the file's name (the mesh
   *  checks name only the entry). */
  std::string
  input_error_message(const std::string &file, const std::exception &e)
  {
    std::string m = coupling::message_of(e);
    if (m.find(std::filesystem::path(file).filename().string()) ==
        std::string::npos)
      m = file + ": " + m;
    return m;
  }

  int
  command_check(const std::string &file)
  {
    try
      {
        const coupling::Case c(file);
        coupling::check_case_geometry(c, MPI_COMM_WORLD);
        if (is_root(MPI_COMM_WORLD))
          std::cout << file << ": OK (Analysis = "
                    << coupling::to_string(c.analysis().kind) << ")\n";
        return 0;
      }
    catch (const std::exception &e)
      {
        report_error(MPI_COMM_WORLD, input_error_message(file, e));
        return exit_bad_input;
      }
  }

  /** The report script: installed beside the program, else the source's. */
  std::filesystem::path
  report_script()
  {
    if (const char *env = std::getenv("SEEPFAIL_REPORT_SCRIPT"))
      return env;
    std::error_code ec;
    const auto      self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec)
      {
        const auto installed =
          self.parent_path().parent_path() / "share/seepfail/plot_report.py";
        if (std::filesystem::exists(installed))
          return installed;
      }
    return SEEPFAIL_SOURCE_REPORT_SCRIPT;
  }

  /**
   * Draw the run's figures (apps/plot_report.py, matplotlib) and list them
   * in the summary.  A plotting problem is reported as a warning in the
   * summary; it does not fail an analysis whose results are written.
   */
  void
  draw_figures(RunDirectory &run)
  {
    // Debian's python3 carries python3-matplotlib; another python3 earlier
    // on PATH (a pyenv, a venv) may not.  SEEPFAIL_PYTHON overrides.
    const char       *env_python = std::getenv("SEEPFAIL_PYTHON");
    const std::string python     = env_python != nullptr ? env_python
                                   : std::filesystem::exists("/usr/bin/python3")
                                     ? "/usr/bin/python3"
                                     : "python3";
    const std::string command    = python + " '" + report_script().string() +
                                "' '" + run.path().string() + "' 2>&1";
    FILE *pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr)
      {
        run.set_result("figures_warning", "cannot start python3");
        return;
      }
    std::string           output, line;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr)
      output += buffer.data();
    const int status = ::pclose(pipe);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      {
        run.set_result("figures_warning", "plot_report.py failed: " + output);
        std::cerr << "seepfail: warning: figures not drawn:\n"
                  << output << std::endl;
        return;
      }
    std::istringstream names(output);
    while (std::getline(names, line))
      if (line.size() > 4 && line.substr(line.size() - 4) == ".png")
        run.add_file(line, "figure");
  }

  /** Folder of the shipped case files: installed, else the source's. */
  std::filesystem::path
  cases_directory()
  {
    std::error_code ec;
    const auto      self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec)
      {
        const auto installed =
          self.parent_path().parent_path() / "share/seepfail/cases";
        if (std::filesystem::exists(installed))
          return installed;
      }
    return SEEPFAIL_SOURCE_CASES_DIR;
  }

  /**
   * The seed's eight holding tests (P1 Table 2.1.2): runs every
   * apps/cases/holding_*.prm with the air-bubble model into
   * @p output/<case>/ and prints predicted against observed failure and the
   * re-raising head of the cases that hold.
   */
  int
  command_holding_tests(const std::string &output, const bool figures)
  {
    if (!is_root(MPI_COMM_WORLD))
      return 0;
    std::vector<std::filesystem::path> files;
    for (const auto &entry :
         std::filesystem::directory_iterator(cases_directory()))
      {
        const auto name = entry.path().filename().string();
        if (name.rfind("holding_", 0) == 0 &&
            entry.path().extension() == ".prm")
          files.push_back(entry.path());
      }
    std::sort(files.begin(), files.end());
    if (files.empty())
      {
        report_error(MPI_COMM_WORLD,
                     "no holding_*.prm case files in " +
                       cases_directory().string());
        return exit_bad_input;
      }
    RunDirectory all(output,
                     cases_directory().string() + "/holding_*.prm",
                     version_string);
    try
      {
        std::printf("%-5s %8s  %-13s %6s  %-16s %-16s %9s\n",
                    "case",
                    "dH/dHcr",
                    "I_ss",
                    "FS_0",
                    "predicted",
                    "seed (P1 T2.1.2)",
                    "re-raise");
        int n_right = 0;
        for (const auto &file : files)
          {
            const coupling::Case c(file);
            RunDirectory         run(std::filesystem::path(output) /
                               c.holding_test().name,
                             file.string(),
                             version_string);
            coupling::run_case(c, run, MPI_COMM_WORLD);
            if (figures)
              draw_figures(run);
            run.finish();
            const auto r        = run.results();
            const bool failed   = r["failed"];
            const bool observed = c.holding_test().observed_failure;
            char       pred[32], seen[32], reraise[16] = "-";
            std::snprintf(pred,
                          sizeof pred,
                          failed ? "fails at %.1f h" : "no failure",
                          r["failure_time_h"].get<double>());
            std::snprintf(seen,
                          sizeof seen,
                          observed ? "fails at %.0f h" : "no failure",
                          c.holding_test().observed_failure_time);
            if (!failed)
              std::snprintf(reraise,
                            sizeof reraise,
                            "%.0f %%",
                            100 *
                              r["reraise_head_over_critical"].get<double>());
            std::printf("%-5s %8.2f  %+5.1f %%      %6.3f  %-16s %-16s %9s\n",
                        c.holding_test().name.c_str(),
                        r["head_over_critical"].get<double>(),
                        r["iss_percent"].get<double>(),
                        r["fs_initial"].get<double>(),
                        pred,
                        seen,
                        reraise);
            n_right += failed == observed;
            all.set_result(c.holding_test().name, r);
          }
        std::printf("classification right in %d of %zu cases; results in "
                    "%s/<case>/\n",
                    n_right,
                    files.size(),
                    output.c_str());
        all.set_result("classification_right", n_right);
        all.finish();
        return 0;
      }
    catch (const std::exception &e)
      {
        all.fail(coupling::message_of(e));
        report_error(MPI_COMM_WORLD, coupling::message_of(e));
        return exit_failed;
      }
  }

  /**
   * `seepfail compare`: the FEM-only, full-domain SPH and staged analyses
   * of a sheet-pile test, their failure heads and wall times against the
   * experiment (coupling/comparison.h).
   */
  int
  command_compare(coupling::ComparisonOptions options,
                  const std::string          &ground,
                  std::string                 output,
                  const bool                  figures)
  {
    if (options.staged_case.empty())
      options.staged_case =
        cases_directory() / ("staged_sheet_pile_" + ground + ".prm");
    if (options.sph_case.empty())
      options.sph_case =
        cases_directory() / ("sph_sheet_pile_" + ground + ".prm");
    if (output.empty())
      output = "results/compare_" + ground;
    try
      {
        const auto r = coupling::run_comparison(
          options,
          output,
          version_string,
          std::cerr,
          MPI_COMM_WORLD,
          figures ? std::function<void(RunDirectory &)>(draw_figures)
                  : std::function<void(RunDirectory &)>());
        if (is_root(MPI_COMM_WORLD))
          {
            coupling::print_comparison(r, std::cout);
            std::cout << "results in " << output
                      << "/ (compare.csv, summary.json, one folder per run)\n";
          }
        return 0;
      }
    catch (const coupling::CaseError &e)
      {
        report_error(MPI_COMM_WORLD, coupling::message_of(e));
        return exit_bad_input;
      }
    catch (const std::exception &e)
      {
        report_error(MPI_COMM_WORLD,
                     coupling::message_of(e) + "\n(" + output +
                       "/summary.json says status \"failed\")");
        return exit_failed;
      }
  }

  /** `seepfail bench fem|sph`: the speed benchmarks (not tests). */
  int
  command_bench(const std::string                        &what,
                const seepfail::fem::FemBenchmarkOptions &fem_options,
                const seepfail::sph::SphBenchmarkOptions &sph_options)
  {
    try
      {
        if (what == "fem")
          seepfail::fem::run_fem_benchmark(fem_options,
                                           std::cout,
                                           MPI_COMM_WORLD);
        else if (is_root(MPI_COMM_WORLD))
          seepfail::sph::run_sph_benchmark(sph_options, std::cout);
        return 0;
      }
    catch (const std::exception &e)
      {
        report_error(MPI_COMM_WORLD, coupling::message_of(e));
        return exit_failed;
      }
  }

  int
  command_run(const std::string &file, std::string output, bool figures)
  {
    const MPI_Comm comm = MPI_COMM_WORLD;
    // Parse and validate everything before touching the output folder.
    // What only the mesh can tell (probes, prisms, a staged region off the
    // mesh) is checked here too, so that such input leaves no output
    // folder behind either (it reads the mesh once more: about 1 s for the
    // shipped cases).
    std::unique_ptr<coupling::Case> c;
    try
      {
        c = std::make_unique<coupling::Case>(file);
        coupling::check_case_geometry(*c, comm);
      }
    catch (const std::exception &e)
      {
        report_error(comm, input_error_message(file, e));
        return exit_bad_input;
      }
    if (output.empty())
      output = "results/" + c->name();

    std::unique_ptr<RunDirectory> run;
    try
      {
        run = std::make_unique<RunDirectory>(output,
                                             file,
                                             version_string,
                                             is_root(comm));
      }
    catch (const std::exception &e)
      {
        report_error(comm,
                     "cannot create the output folder '" + output +
                       "': " + e.what());
        return exit_bad_input;
      }

    if (is_root(comm))
      std::cerr << "seepfail: running " << file << " ("
                << coupling::to_string(c->analysis().kind) << ") into "
                << output << "/" << std::endl;
    try
      {
        coupling::run_case(*c, *run, comm);
        if (figures && is_root(comm))
          draw_figures(*run);
        run->finish();
      }
    catch (const std::exception &e)
      {
        const std::string m = coupling::message_of(e);
        try
          {
            run->fail(m);
          }
        catch (...)
          {}
        report_error(comm,
                     m + "\n(the run failed; " + output +
                       "/summary.json says status \"failed\")");
        return exit_failed;
      }
    if (is_root(comm))
      std::cout << "seepfail: finished; results in " << output
                << "/ (summary.json lists every file)\n";
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  CLI::App app{"seepfail: staged seepage-to-failure analysis of sandy ground "
               "and river dikes (deal.II FEM seepage + three-phase SPH)"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", full_version());

  std::string case_file, output, format = "text";
  auto       *run =
    app.add_subcommand("run", "run the analysis a case file describes");
  run->add_option("case", case_file, "case file (.prm or .json)")->required();
  run->add_option("-o,--output",
                  output,
                  "output folder (default: results/<case name>)");
  bool no_figures = false;
  run->add_flag("--no-figures",
                no_figures,
                "do not draw the PNG figures (apps/plot_report.py)");

  auto *holding = app.add_subcommand(
    "holding-tests",
    "the seed's eight holding tests (P1 Table 2.1.2) with the air-bubble "
    "model: predicted and observed failure, and the re-raising head");
  std::string holding_output = "results/holding_tests";
  holding->add_option("-o,--output", holding_output, "output folder");
  holding->add_flag("--no-figures", no_figures, "do not draw PNG figures");

  auto *compare = app.add_subcommand(
    "compare",
    "the sheet pile's FEM-only, full-domain SPH and staged analyses: failure "
    "heads and wall times against the seed's experiment");
  std::string                 compare_ground = "loose", compare_output;
  coupling::ComparisonOptions compare_options;
  compare
    ->add_option("--ground",
                 compare_ground,
                 "loose (default) or dense: picks apps/cases/"
                 "staged_sheet_pile_<ground>.prm and sph_sheet_pile_<ground>"
                 ".prm")
    ->check(CLI::IsMember({"loose", "dense"}));
  compare->add_option("--staged",
                      compare_options.staged_case,
                      "the staged case (its FEM part is the FEM-only run)");
  compare->add_option("--sph",
                      compare_options.sph_case,
                      "the full-domain SPH case (reservoir, failure monitor)");
  compare
    ->add_option("--heads",
                 compare_options.heads,
                 "full-domain SPH: held heads dH [m], ascending (default: "
                 "from the staged first hand-off's head up in "
                 "--head-step steps, until the ground fails)")
    ->delimiter(',');
  compare->add_option(
    "--head-step",
    compare_options.head_step,
    "full-domain SPH: head step [m] (default 0.005, the seed's last raising "
    "steps; a level between lattice rows fills its row in part)");
  compare->add_option("--max-runs",
                      compare_options.max_sph_runs,
                      "full-domain SPH: held heads at most (default 8)");
  compare->add_flag("--no-full-domain",
                    compare_options.skip_full_domain,
                    "skip the full-domain SPH (the slow part)");
  compare->add_option("-o,--output",
                      compare_output,
                      "output folder (default results/compare_<ground>)");
  compare->add_flag("--no-figures", no_figures, "do not draw PNG figures");

  auto *bench = app.add_subcommand(
    "bench",
    "speed benchmarks: 'fem' (sheet-pile tank over refinement "
    "levels, against one Poisson solve) or 'sph' (2D and 3D dam "
    "breaks: particle-steps/s, pairs/s, time split, bytes/particle)");
  std::string                        bench_what;
  seepfail::fem::FemBenchmarkOptions fem_options;
  seepfail::sph::SphBenchmarkOptions sph_options;
  bench->add_option("what", bench_what, "fem or sph")
    ->required()
    ->check(CLI::IsMember({"fem", "sph"}));
  bench->add_option("--levels",
                    fem_options.max_level,
                    "fem: refinement levels above the base mesh (default 3)");
  bench
    ->add_option("--case",
                 fem_options.case_name,
                 "fem: 'tank' (steady sheet-pile tank against Poisson, "
                 "default) or 'box3d' (3D recharge box, 2 h transient)")
    ->check(CLI::IsMember({"tank", "box3d"}));
  bench
    ->add_option("--steady",
                 fem_options.steady_method,
                 "fem tank: steady solver 'newton' (default) or "
                 "'pseudo time'")
    ->check(CLI::IsMember({"newton", "pseudo time"}));
  bench->add_flag("--old-amg",
                  fem_options.old_amg,
                  "fem tank: the earlier AMG settings (Falgout, classical, "
                  "symmetric smoothing, rebuilt every solve)");
  bench->add_flag("--nested",
                  fem_options.nested,
                  "fem tank: nested iteration (solve level 0, refine all "
                  "cells, re-solve, up to the level)");
  bench->add_option("--cells",
                    fem_options.cells,
                    "fem box3d: about this many cells (default 105000)");
  bench
    ->add_option("--transient",
                 fem_options.transient_method,
                 "fem box3d: nonlinear iteration per step, 'newton' "
                 "(default) or 'picard' (the case files' default)")
    ->check(CLI::IsMember({"picard", "newton"}));
  bench->add_option("--max-update",
                    fem_options.max_update,
                    "fem box3d: largest change of psi per iteration [m] "
                    "(default 0.5, 0: none)");
  bench->add_option("--threads",
                    sph_options.threads,
                    "sph: OpenMP threads (default 2)");
  bench->add_option("--particles-2d",
                    sph_options.particles_2d,
                    "sph: water particles of the 2D dam break (default 1e5)");
  bench->add_option("--particles-soil",
                    sph_options.particles_soil,
                    "sph: soil + water particles of the 2D soil block "
                    "(default 1e5; the ratio to the dam break is printed "
                    "when the two counts are equal)");
  bench->add_option("--steps-2d",
                    sph_options.steps_2d,
                    "sph: timed steps of the 2D dam break (default 200)");
  bool only_2d = false;
  bench->add_flag("--only-2d", only_2d, "sph: skip the 3D case");

  auto *check = app.add_subcommand(
    "check",
    "validate a case file without running it (a FEM or staged case's mesh is "
    "read and its probes, prism and region checked against it)");
  check->add_option("case", case_file, "case file (.prm or .json)")->required();

  auto *params = app.add_subcommand(
    "params",
    "print every parameter with its documentation, unit and default");
  params
    ->add_option("--format",
                 format,
                 "text (default: a commented .prm of every entry), prm (values "
                 "only), json, description")
    ->check(CLI::IsMember({"text", "prm", "json", "description"}));

  try
    {
      app.parse(argc, argv);
    }
  catch (const CLI::ParseError &e)
    {
      const int code = app.exit(e);
      return code == 0 ? 0 : exit_bad_input;
    }

  // Ctrl-C or SIGTERM stops a long analysis after its current step, as a
  // failure that summary.json states (a second signal kills at once).
  if (*run || *compare || *holding)
    seepfail::install_interrupt_handlers();
  if (*run)
    return command_run(case_file, output, !no_figures);
  if (*check)
    return command_check(case_file);
  if (*holding)
    return command_holding_tests(holding_output, !no_figures);
  if (*compare)
    return command_compare(compare_options,
                           compare_ground,
                           compare_output,
                           !no_figures);
  if (*bench)
    {
      sph_options.run_3d = !only_2d;
      return command_bench(bench_what, fem_options, sph_options);
    }
  if (*params)
    return command_params(format);
  if (is_root(MPI_COMM_WORLD))
    std::cout << app.help();
  return 0;
}
