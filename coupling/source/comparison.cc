// `seepfail compare` (comparison.h): the FEM-only, full-domain SPH and
// staged analyses of one sheet-pile test, their failure heads and wall
// times against the experiment.
#include <seepfail/common/atomic_file.h>
#include <seepfail/coupling/case_file.h>
#include <seepfail/coupling/comparison.h>
#include <seepfail/fem/seepage_analysis.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace seepfail::coupling
{
  namespace
  {
    double
    seconds_since(const std::chrono::steady_clock::time_point t0)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                           t0)
        .count();
    }

    /** A result of @p r as a double, NaN where it is absent. */
    double
    number(const nlohmann::json &r, const std::string &key)
    {
      if (r.contains(key) && r[key].is_number())
        return r[key].get<double>();
      return std::numeric_limits<double>::quiet_NaN();
    }

    std::string
    millimetres(const double h)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(0) << 1000 * h;
      return s.str();
    }

    /** The row's failure head as text: "140", "(140, 150]", "> 180". */
    std::string
    head_text(const ComparisonRow &r)
    {
      const bool fail = std::isfinite(r.failure_head);
      const bool low  = std::isfinite(r.last_standing);
      if (fail && low && r.analysis == "full-domain SPH")
        return "(" + millimetres(r.last_standing) + ", " +
               millimetres(r.failure_head) + "]";
      if (fail)
        return millimetres(r.failure_head);
      if (low)
        return "> " + millimetres(r.last_standing);
      return "-";
    }

    /** Run @p c into @p dir; the sub-run's summary says failed on error. */
    nlohmann::json
    run_sub_case(const Case                                &c,
                 const std::filesystem::path               &dir,
                 const std::string                         &version,
                 MPI_Comm                                   communicator,
                 const std::function<void(RunDirectory &)> &figures,
                 const std::function<void(RunDirectory &)> &body)
    {
      const bool writer =
        dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
      RunDirectory run(dir, c.file().string(), version, writer);
      try
        {
          run.set_parameters(c.parameters_as_json());
          body(run);
          if (figures && writer)
            figures(run);
          run.finish();
        }
      catch (const std::exception &e)
        {
          run.fail(message_of(e));
          throw std::runtime_error(dir.filename().string() + ": " +
                                   message_of(e));
        }
      return run.results();
    }
  } // namespace

  void
  hold_reservoir_at(sph::CaseDescription &d, const double dH)
  {
    const auto &m = d.failure_monitor;
    if (!m.enabled || !m.has_upstream_probe)
      throw std::invalid_argument(
        "the full-domain case needs its failure monitor enabled with an "
        "upstream probe (subsection SPH / Failure monitor: Enable, "
        "Upstream probe)");
    const double tail = d.numerics.initial_water_level;
    if (!std::isfinite(tail))
      throw std::invalid_argument(
        "the full-domain case needs the tailwater level (subsection SPH / "
        "Numerics: Initial water level)");
    if (!(dH > 0))
      throw std::invalid_argument("a held head dH must be positive, not " +
                                  std::to_string(dH));
    const double ground = m.prism.upper[1];
    const double xc =
      0.5 * (m.upstream_probe.lower[0] + m.upstream_probe.upper[0]);
    sph::FillRegion *reservoir = nullptr;
    for (auto &f : d.fills)
      if (f.phase == "water" && f.shape == sph::FillRegion::Shape::box &&
          f.box.lower[1] >= ground - 1e-9 && f.box.lower[0] <= xc &&
          xc <= f.box.upper[0])
        {
          if (reservoir != nullptr)
            throw std::invalid_argument(
              "the full-domain case has more than one water fill box above "
              "the ground over the upstream probe; the reservoir must be one "
              "box");
          reservoir = &f;
        }
    if (reservoir == nullptr)
      throw std::invalid_argument(
        "the full-domain case has no water fill box above the ground (y >= " +
        std::to_string(ground) + ") over the upstream probe's centre x = " +
        std::to_string(xc) + " (the reservoir)");
    const double level = tail + dH;
    if (level > d.domain.upper[1])
      throw std::invalid_argument(
        "a reservoir at tailwater + dH = " + std::to_string(level) +
        " m is above the SPH domain's top " +
        std::to_string(d.domain.upper[1]) + " m");
    // The level need not lie on a lattice row (a 5 mm step at dp = 10 mm):
    // the row it cuts is filled in part (FillRegion::level_top).
    reservoir->box.upper[1] = level;
    reservoir->level_top    = true;
  }

  ComparisonResult
  run_comparison(const ComparisonOptions                   &options,
                 const std::filesystem::path               &output,
                 const std::string                         &version,
                 std::ostream                              &log,
                 MPI_Comm                                   communicator,
                 const std::function<void(RunDirectory &)> &figures)
  {
    // Everything is read and checked before the output folder is touched.
    if (dealii::Utilities::MPI::n_mpi_processes(communicator) != 1)
      throw CaseError("compare runs the SPH on one MPI process; start it "
                      "without mpirun");
    const Case staged(options.staged_case);
    if (staged.analysis().kind != AnalysisKind::staged)
      throw CaseError(options.staged_case.string() +
                      ": compare needs a staged case (set Analysis = staged), "
                      "not " +
                      to_string(staged.analysis().kind));
    std::unique_ptr<Case> full;
    if (!options.skip_full_domain)
      {
        full = std::make_unique<Case>(options.sph_case);
        if (full->analysis().kind != AnalysisKind::sph)
          throw CaseError(options.sph_case.string() +
                          ": compare needs a full-domain SPH case (set "
                          "Analysis = sph), not " +
                          to_string(full->analysis().kind));
        auto probe = full->sph();
        try
          {
            hold_reservoir_at(probe, 0.1);
          }
        catch (const std::invalid_argument &e)
          {
            throw CaseError(options.sph_case.string() + ": " + e.what());
          }
        for (std::size_t i = 0; i < options.heads.size(); ++i)
          if (!(options.heads[i] > 0) ||
              (i > 0 && !(options.heads[i] > options.heads[i - 1])))
            throw CaseError("--heads: the held heads must be positive and "
                            "ascending (entry " +
                            std::to_string(i + 1) + ")");
        if (!(options.head_step > 0))
          throw CaseError("--head-step must be positive");
        if (options.max_sph_runs == 0)
          throw CaseError("--max-runs must be at least 1");
      }

    const bool writer =
      dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
    RunDirectory     all(output,
                     options.staged_case.string() +
                       (full ? " + " + options.sph_case.string() : ""),
                     version,
                     writer);
    ComparisonResult result;
    result.measured_head = staged.staged().measured_critical_head;
    try
      {
        // 1. FEM only: Terzaghi's prism on the staged case's FEM.
        log << "compare: FEM only (" << staged.file().filename().string()
            << ", subsection FEM) ..." << std::endl;
        // Wall times are the analyses' own, without the figures.
        double     fem_wall = 0;
        const auto fem =
          run_sub_case(staged,
                       output / "fem",
                       version,
                       communicator,
                       figures,
                       [&](RunDirectory &run) {
                         run.set_result("analysis", "fem");
                         const auto t0 = std::chrono::steady_clock::now();
                         fem::run_seepage_analysis(staged.fem(),
                                                   staged.air_bubbles(),
                                                   staged.bubble_field(),
                                                   run,
                                                   communicator);
                         fem_wall = seconds_since(t0);
                       });
        for (const auto &[key, label] :
             {std::pair<std::string, std::string>{"fem_prism_critical_head_m",
                                                  "FEM Terzaghi prism"},
              {"fem_prism_critical_head_side_friction_m",
               "FEM prism with side friction"}})
          {
            ComparisonRow row;
            row.analysis     = label;
            row.failure_head = number(fem, key);
            row.wall_s       = fem_wall;
            row.note         = fem.contains(key + "_method")
                                 ? fem[key + "_method"].get<std::string>()
                                 : "FS = 1 not reached";
            result.rows.push_back(row);
            log << "compare: " << label
                << ": dH = " << millimetres(row.failure_head) << " mm"
                << std::endl;
          }

        // 2. Staged.
        log << "compare: staged (" << staged.file().filename().string()
            << ") ..." << std::endl;
        double        staged_wall = 0;
        const auto    stg         = run_sub_case(staged,
                                      output / "staged",
                                      version,
                                      communicator,
                                      figures,
                                      [&](RunDirectory &run) {
                                        const auto t0 =
                                          std::chrono::steady_clock::now();
                                        run_case(staged, run, communicator);
                                        staged_wall = seconds_since(t0);
                                      });
        ComparisonRow srow;
        srow.analysis      = "staged";
        srow.wall_s        = staged_wall;
        srow.failure_head  = number(stg, "staged_delta_H_at_failure_m");
        srow.last_standing = number(stg, "staged_last_standing_delta_H_m");
        srow.runs          = stg.contains("staged_n_handoffs")
                               ? stg["staged_n_handoffs"].get<unsigned>()
                               : 0;
        {
          std::ostringstream n;
          n << "SPH " << std::fixed << std::setprecision(0)
            << number(stg, "staged_sph_wall_s") << " s of it";
          srow.note = n.str();
        }
        result.rows.push_back(srow);
        log << "compare: staged: " << head_text(srow) << " mm in " << std::fixed
            << std::setprecision(0) << srow.wall_s << " s" << std::defaultfloat
            << std::endl;

        // 3. Full-domain SPH, one run per held head.
        if (full)
          {
            std::vector<double> heads = options.heads;
            if (heads.empty())
              {
                double first = 0.1;
                if (stg.contains("staged_handoffs") &&
                    !stg["staged_handoffs"].empty())
                  first = stg["staged_handoffs"][0]["delta_H_m"];
                for (unsigned k = 0; k < options.max_sph_runs; ++k)
                  heads.push_back(first + k * options.head_step);
              }
            if (heads.size() > options.max_sph_runs)
              heads.resize(options.max_sph_runs);
            ComparisonRow frow;
            frow.analysis = "full-domain SPH";
            for (const double dH : heads)
              {
                auto d = full->sph();
                hold_reservoir_at(d, dH);
                const auto dir = output / ("sph_dH_" + millimetres(dH) + "mm");
                log << "compare: full-domain SPH held at dH = "
                    << millimetres(dH) << " mm ..." << std::endl;
                double         wall = 0;
                nlohmann::json r;
                r = run_sub_case(*full,
                                 dir,
                                 version,
                                 communicator,
                                 figures,
                                 [&](RunDirectory &run) {
                                   run.set_result("analysis", "sph");
                                   run.set_result("held_delta_H_m", dH);
                                   const auto t0 =
                                     std::chrono::steady_clock::now();
                                   sph::run_case(d, run);
                                   wall = seconds_since(t0);
                                 });
                frow.wall_s += wall;
                ++frow.runs;
                const bool failed = r.contains("sph_ground_failed") &&
                                    r["sph_ground_failed"].get<bool>();
                log << "compare: full-domain SPH at " << millimetres(dH)
                    << " mm: " << (failed ? "failed" : "stood") << " ("
                    << std::fixed << std::setprecision(0) << wall << " s)"
                    << std::defaultfloat << std::endl;
                if (failed)
                  {
                    frow.failure_head = dH;
                    std::ostringstream n;
                    n << "measured dH at failure "
                      << millimetres(number(r, "sph_delta_H_at_failure_m"))
                      << " mm at t = " << std::setprecision(2)
                      << number(r, "sph_failure_time_s") << " s";
                    frow.note = n.str();
                    break;
                  }
                frow.last_standing = dH;
              }
            if (!std::isfinite(frow.failure_head))
              frow.note = "stood at every held head";
            result.rows.push_back(frow);
          }

        // compare.csv and the summary.
        std::ostringstream csv;
        csv << std::setprecision(6)
            << "analysis,failure_head_m,last_standing_head_m,wall_s,sph_runs,"
               "measured_critical_head_m\n";
        nlohmann::json rows = nlohmann::json::array();
        for (const auto &r : result.rows)
          {
            csv << r.analysis << "," << r.failure_head << "," << r.last_standing
                << "," << r.wall_s << "," << r.runs << ","
                << result.measured_head << "\n";
            rows.push_back(
              {{"analysis", r.analysis},
               {"failure_head_m",
                std::isfinite(r.failure_head) ? nlohmann::json(r.failure_head)
                                              : nlohmann::json(nullptr)},
               {"last_standing_head_m",
                std::isfinite(r.last_standing) ? nlohmann::json(r.last_standing)
                                               : nlohmann::json(nullptr)},
               {"wall_s", r.wall_s},
               {"sph_runs", r.runs},
               {"note", r.note}});
          }
        if (writer)
          write_file_atomically(all.file("compare.csv"), csv.str());
        all.add_file("compare.csv",
                     "one row per analysis: failure head, highest head that "
                     "stood, wall time, SPH runs, the experiment");
        all.set_result("compare", rows);
        if (figures && writer)
          figures(all);
        all.set_result("measured_critical_head_m", result.measured_head);
        if (full && std::isfinite(result.rows.back().failure_head) &&
            std::isfinite(srow.failure_head))
          {
            const auto &f = result.rows.back();
            all.set_result("staged_over_full_domain_head",
                           srow.failure_head / f.failure_head);
            all.set_result("full_domain_over_staged_wall_time",
                           f.wall_s / srow.wall_s);
          }
        all.finish();
      }
    catch (const std::exception &e)
      {
        all.fail(message_of(e));
        throw;
      }
    return result;
  }

  void
  print_comparison(const ComparisonResult &result, std::ostream &out)
  {
    const ComparisonRow *full = nullptr;
    for (const auto &r : result.rows)
      if (r.analysis == "full-domain SPH")
        full = &r;
    auto percent = [](const double a, const double b) {
      if (!std::isfinite(a) || !std::isfinite(b) || !(b > 0))
        return std::string("-");
      std::ostringstream s;
      s << std::showpos << std::fixed << std::setprecision(1)
        << 100 * (a / b - 1) << " %";
      return s.str();
    };
    out << std::left << std::setw(32) << "analysis" << std::setw(14)
        << "dH_fail [mm]" << std::setw(11) << "vs seed" << std::setw(17)
        << "vs full SPH" << std::right << std::setw(9) << "wall [s]"
        << "  note\n";
    for (const auto &r : result.rows)
      {
        const bool is_full = &r == full;
        out << std::left << std::setw(32) << r.analysis << std::setw(14)
            << head_text(r) << std::setw(11)
            << percent(r.failure_head, result.measured_head) << std::setw(17)
            << (full != nullptr && !is_full
                  ? percent(r.failure_head, full->failure_head)
                  : std::string("-"))
            << std::right << std::setw(9) << std::fixed << std::setprecision(0)
            << r.wall_s << std::defaultfloat << "  " << r.note;
        if (r.runs > 0)
          out << (r.note.empty() ? "" : "; ") << r.runs
              << (is_full ? " held heads" : " hand-offs");
        out << "\n";
      }
    if (result.measured_head > 0)
      out << std::left << std::setw(32) << "experiment (seed P1 T2.1.1)"
          << millimetres(result.measured_head) << "\n";
    const ComparisonRow *staged = nullptr;
    for (const auto &r : result.rows)
      if (r.analysis == "staged")
        staged = &r;
    if (full != nullptr && staged != nullptr && staged->wall_s > 0)
      out << "full-domain SPH / staged wall time: " << std::fixed
          << std::setprecision(1) << full->wall_s / staged->wall_s
          << std::defaultfloat << " (full domain from the staged first "
          << "hand-off's head)\n";
  }
} // namespace seepfail::coupling
