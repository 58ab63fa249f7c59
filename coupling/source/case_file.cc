#include <seepfail/coupling/case_file.h>
#include <seepfail/coupling/sph_case_parameters.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_output.h>

#include <deal.II/base/exceptions.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <tuple>

namespace seepfail::coupling
{
  std::string
  to_string(const AnalysisKind kind)
  {
    switch (kind)
      {
        case AnalysisKind::fem:
          return "fem";
        case AnalysisKind::sph:
          return "sph";
        case AnalysisKind::staged:
          return "staged";
        case AnalysisKind::holding:
          return "holding test";
      }
    return "unknown";
  }

  void
  AnalysisParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry(
      "Analysis",
      "fem",
      dealii::Patterns::Selection("fem|sph|staged|holding test"),
      "What the case computes: 'fem' = saturated-unsaturated seepage "
      "(Richards equation) on the mesh over time; 'sph' = a standalone SPH "
      "run of the particles described in subsection SPH; 'staged' = FEM "
      "seepage, hand-off of the failing region to the SPH, mapping back; "
      "'holding test' = the seed's sheet-pile holding test with the "
      "air-bubble model (subsections Holding test, Air bubbles).");
    prm.declare_entry("Title",
                      "",
                      dealii::Patterns::Anything(),
                      "Free text describing the case, shown in reports.");
  }

  void
  AnalysisParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    const std::string k = prm.get("Analysis");
    if (k == "sph")
      kind = AnalysisKind::sph;
    else if (k == "staged")
      kind = AnalysisKind::staged;
    else if (k == "holding test")
      kind = AnalysisKind::holding;
    else
      kind = AnalysisKind::fem;
    title = prm.get("Title");
  }

  void
  declare_case_parameters(dealii::ParameterHandler &prm)
  {
    AnalysisParameters::declare_parameters(prm);
    fem::SeepageParameters::declare_parameters(prm);
    declare_sph_parameters(prm);
    fem::declare_air_bubble_parameters(prm);
    fem::HoldingTestParameters::declare_parameters(prm);
    StagedParameters::declare_parameters(prm);
  }

  std::string
  message_of(const std::exception &e)
  {
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      {
        std::ostringstream s;
        d->print_info(s);
        // deal.II indents and wraps its messages over several lines;
        // collapse the white space into one readable line.
        std::string text =
          std::regex_replace(s.str(), std::regex("[ \n\t]+"), " ");
        text = std::regex_replace(text, std::regex("^ +| +$"), "");
        return text.empty() ? std::string(d->get_exc_name()) : text;
      }
    return e.what();
  }

  namespace
  {
    /** Edit distance with adjacent transpositions (optimal string
     *  alignment), case-insensitive, for "did you mean" hints: "Tilte" is
     *  one edit from "Title". */
    std::size_t
    edit_distance(const std::string &a, const std::string &b)
    {
      const std::size_t                     n = a.size(), m = b.size();
      std::vector<std::vector<std::size_t>> d(n + 1,
                                              std::vector<std::size_t>(m + 1));
      const auto same = [](const char x, const char y) {
        return std::tolower(x) == std::tolower(y);
      };
      for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
      for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
      for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j)
          {
            d[i][j] =
              std::min({d[i - 1][j] + 1,
                        d[i][j - 1] + 1,
                        d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
            if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) &&
                same(a[i - 2], b[j - 1]))
              d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
          }
      return d[n][m];
    }

    /** The subsection path ("FEM/Mesh") in force at line @p line of a
     *  .prm file: subsection ... end nesting up to that line. */
    std::string
    subsection_at_line(const std::filesystem::path &file,
                       const unsigned int           line)
    {
      std::ifstream            in(file);
      std::vector<std::string> stack;
      std::string              text;
      const std::regex         open("^\\s*subsection\\s+(.*?)\\s*(#.*)?$");
      const std::regex         close("^\\s*end\\s*(#.*)?$");
      for (unsigned int k = 1; k < line && std::getline(in, text); ++k)
        {
          std::smatch m;
          if (std::regex_match(text, m, open))
            stack.push_back(m[1].str());
          else if (std::regex_match(text, close) && !stack.empty())
            stack.pop_back();
        }
      std::string path;
      for (const auto &s : stack)
        path += (path.empty() ? "" : "/") + s;
      return path;
    }

    /** The documented JSON tree of every declared entry. */
    nlohmann::json
    declared_tree()
    {
      dealii::ParameterHandler prm;
      declare_case_parameters(prm);
      std::ostringstream s;
      prm.print_parameters(s, dealii::ParameterHandler::JSON);
      return nlohmann::json::parse(s.str());
    }

    bool
    is_entry(const nlohmann::json &node)
    {
      return node.is_object() && node.contains("documentation") &&
             node.contains("default_value");
    }

    /** Visit every entry with its subsection path. */
    void
    for_each_entry(const nlohmann::json                              &node,
                   const std::string                                 &path,
                   const std::function<void(const std::string &,
                                            const std::string &,
                                            const nlohmann::json &)> &visit)
    {
      for (const auto &[key, child] : node.items())
        if (is_entry(child))
          visit(path, key, child);
        else if (child.is_object())
          for_each_entry(child, path.empty() ? key : path + "/" + key, visit);
    }

    /** Wrap @p text into '# ' comment lines of at most 78 columns. */
    void
    print_comment(std::ostream      &out,
                  const std::string &indent,
                  const std::string &text)
    {
      std::istringstream words(text);
      std::string        word, line;
      while (words >> word)
        {
          if (!line.empty() &&
              indent.size() + 2 + line.size() + 1 + word.size() > 78)
            {
              out << indent << "# " << line << "\n";
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        out << indent << "# " << line << "\n";
    }

    void
    print_section(std::ostream         &out,
                  const nlohmann::json &node,
                  const std::string    &indent)
    {
      for (const auto &[key, child] : node.items())
        if (is_entry(child))
          {
            print_comment(out,
                          indent,
                          child["documentation"].get<std::string>());
            print_comment(out,
                          indent,
                          "Allowed: " +
                            child["pattern_description"].get<std::string>());
            out << indent << "set " << key << " = "
                << child["default_value"].get<std::string>() << "\n\n";
          }
      for (const auto &[key, child] : node.items())
        if (!is_entry(child) && child.is_object())
          {
            out << indent << "subsection " << key << "\n";
            print_section(out, child, indent + "  ");
            out << indent << "end\n\n";
          }
    }

    /** Values only, as nested JSON objects (no docs or patterns). */
    nlohmann::json
    values_as_json(const dealii::ParameterHandler &prm)
    {
      std::ostringstream s;
      prm.print_parameters(s, dealii::ParameterHandler::ShortJSON);
      return nlohmann::json::parse(s.str());
    }
  } // namespace

  void
  print_parameter_reference(std::ostream &out)
  {
    out << "# seepfail case-file reference: every entry with its meaning "
           "(units in\n# brackets), allowed values and default.  This is "
           "itself a valid case file.\n\n";
    print_section(out, declared_tree(), "");
  }

  std::vector<std::string>
  closest_entry_names(const std::string &name, const std::string &subsection)
  {
    // Rank: entries of the subsection the typo is in first, then the
    // distance.
    std::vector<std::tuple<bool, std::size_t, std::string>> candidates;
    for_each_entry(declared_tree(),
                   "",
                   [&](const std::string &path,
                       const std::string &key,
                       const nlohmann::json &) {
                     const std::size_t d = edit_distance(name, key);
                     if (d <= 3 && d < key.size())
                       candidates.emplace_back(path != subsection,
                                               d,
                                               path.empty() ? key
                                                            : path + "/" + key);
                   });
    std::stable_sort(candidates.begin(),
                     candidates.end(),
                     [](const auto &a, const auto &b) {
                       return std::tie(std::get<0>(a), std::get<1>(a)) <
                              std::tie(std::get<0>(b), std::get<1>(b));
                     });
    std::vector<std::string> names;
    for (const auto &c : candidates)
      if (names.size() < 3)
        names.push_back(std::get<2>(c));
    return names;
  }

  namespace
  {
    /** Subsections of @p parent ('A/B', empty: the top) named like
     *  @p name: containing it or contained in it (case-insensitive), or
     *  within 3 edits of it; at most 3. */
    std::vector<std::string>
    closest_subsection_names(const std::string &parent, const std::string &name)
    {
      const auto lower = [](std::string t) {
        for (auto &ch : t)
          ch = char(std::tolower(static_cast<unsigned char>(ch)));
        return t;
      };
      std::vector<std::string> subsections;
      for_each_entry(declared_tree(),
                     "",
                     [&](const std::string &path,
                         const std::string &,
                         const nlohmann::json &) {
                       std::string rest;
                       if (parent.empty())
                         rest = path;
                       else if (path.rfind(parent + "/", 0) == 0)
                         rest = path.substr(parent.size() + 1);
                       if (rest.empty())
                         return;
                       const std::string first = rest.substr(0, rest.find('/'));
                       if (std::find(subsections.begin(),
                                     subsections.end(),
                                     first) == subsections.end())
                         subsections.push_back(first);
                     });
      std::vector<std::pair<std::size_t, std::string>> ranked;
      const std::string                                n = lower(name);
      for (const auto &sub : subsections)
        {
          const std::string l = lower(sub);
          const std::size_t d = edit_distance(name, sub);
          if (l.find(n) != std::string::npos || n.find(l) != std::string::npos)
            ranked.emplace_back(0, sub);
          else if (d <= 3 && d < sub.size())
            ranked.emplace_back(d, sub);
        }
      std::stable_sort(ranked.begin(),
                       ranked.end(),
                       [](const auto &a, const auto &b) {
                         return a.first < b.first;
                       });
      std::vector<std::string> names;
      for (const auto &r : ranked)
        if (names.size() < 3)
          names.push_back(parent.empty() ? r.second : parent + "/" + r.second);
      return names;
    }
  } // namespace

  namespace
  {
    /** " Did you mean <what>'a' or 'b'?" for the names @p near (empty if
     *  none). */
    std::string
    did_you_mean(const std::vector<std::string> &near, const std::string &what)
    {
      std::string m;
      for (std::size_t i = 0; i < near.size(); ++i)
        m += (i ? " or '" : " Did you mean " + what + "'") + near[i] + "'";
      return near.empty() ? m : m + "?";
    }
  } // namespace

  namespace
  {
    /**
     * Sets the entries of a JSON case (@p node, the subsection at @p path)
     * in @p prm, checked against the declared tree @p declared, so that
     * each mistake names the entry or subsection by its path: an entry is
     * a string, number or boolean, or an object {"value": ...} (the form
     * `seepfail params --format json` writes, whose "default_value",
     * "documentation", "pattern", "pattern_description" and "actions" are
     * ignored); a subsection is an object of its entries and subsections.
     * deal.II's own JSON reader names neither the entry of a value that
     * does not match its pattern nor the subsection of an unknown entry,
     * and reads '_' in a name as the start of a hex escape ("I_ss").
     */
    void
    set_from_json(const boost::property_tree::ptree &node,
                  const nlohmann::json              &declared,
                  const std::string                 &path,
                  dealii::ParameterHandler          &prm)
    {
      static const std::vector<std::string> description{"value",
                                                        "default_value",
                                                        "documentation",
                                                        "pattern",
                                                        "pattern_description",
                                                        "actions"};
      const std::string here = path.empty() ? std::string("the top level")
                                            : "subsection '" + path + "'";
      for (const auto &[key, child] : node)
        {
          if (key.empty())
            throw CaseError(
              "'" + (path.empty() ? std::string("the top level") : path) +
              "' is a JSON array: give a subsection as an object of its "
              "entries and subsections, an entry as a string or as "
              "{\"value\": \"...\"}");
          const std::string name   = path.empty() ? key : path + "/" + key;
          const bool        object = !child.empty();
          if (!declared.contains(key))
            {
              const bool as_entry =
                !object || child.find("value") != child.not_found();
              if (as_entry)
                throw CaseError(
                  "'" + key + "' is not an entry of " + here + "." +
                  did_you_mean(closest_entry_names(key, path), ""));
              throw CaseError("'" + key + "' is not a subsection of " + here +
                              "." +
                              did_you_mean(closest_subsection_names(path, key),
                                           "subsection "));
            }
          const nlohmann::json &d = declared[key];
          if (is_entry(d))
            {
              std::string value = child.data();
              if (object)
                {
                  const auto v = child.find("value");
                  if (v == child.not_found())
                    throw CaseError(
                      "entry '" + name +
                      "' is given as an object without \"value\": give "
                      "its value as a string or as {\"value\": \"...\"}");
                  for (const auto &[k, c] : child)
                    if (std::find(description.begin(), description.end(), k) ==
                        description.end())
                      throw CaseError("entry '" + name + "' has the key '" + k +
                                      "': an entry's object holds \"value\" "
                                      "(and what `seepfail params --format "
                                      "json` writes beside it)");
                  if (!v->second.empty())
                    throw CaseError("entry '" + name +
                                    "': its \"value\" is an object or array, "
                                    "not a value");
                  value = v->second.data();
                }
              try
                {
                  prm.set(key, value);
                }
              catch (const std::exception &e)
                {
                  throw CaseError("entry '" + name + "': " + message_of(e));
                }
            }
          else
            {
              if (!object)
                throw CaseError("'" + name +
                                "' is a subsection: give it as an object of "
                                "its entries and subsections, not as the "
                                "value '" +
                                child.data() + "'");
              prm.enter_subsection(key);
              set_from_json(child, d, name, prm);
              prm.leave_subsection();
            }
        }
    }
  } // namespace

  Case::Case(const std::filesystem::path &file)
      : case_file(file)
  {
    const std::string where = file.string();
    {
      std::ifstream probe(file);
      if (!probe)
        throw CaseError(where + ": cannot open the case file (does it exist?)");
    }
    dealii::ParameterHandler prm;
    declare_case_parameters(prm);
    try
      {
        if (file.extension() == ".json")
          {
            boost::property_tree::ptree tree;
            try
              {
                std::ifstream in(file);
                boost::property_tree::read_json(in, tree);
              }
            catch (const boost::property_tree::json_parser_error &e)
              {
                throw CaseError(where + ": line " + std::to_string(e.line()) +
                                ": " + e.message() + " (not valid JSON)");
              }
            set_from_json(tree, declared_tree(), "", prm);
          }
        else
          prm.parse_input(file.string());
      }
    catch (const std::exception &e)
      {
        std::string m = message_of(e);
        if (m.find(file.filename().string()) == std::string::npos)
          m = where + ": " + m;
        std::smatch match;
        if (std::regex_search(m,
                              match,
                              std::regex("No entry with name <([^>]*)>")))
          {
            std::smatch line;
            std::string subsection;
            if (std::regex_search(m, line, std::regex("Line <([0-9]+)>")))
              subsection = subsection_at_line(file, std::stoul(line[1].str()));
            m +=
              did_you_mean(closest_entry_names(match[1].str(), subsection), "");
          }
        if (std::regex_search(
              m,
              match,
              std::regex("no such subsection to be entered: (.+?)[ .]*$")))
          {
            // deal.II names the path with dots: FEM.Solver
            std::string       path = match[1].str(), parent, name = path;
            const std::size_t dot = path.rfind('.');
            if (dot != std::string::npos)
              {
                parent = std::regex_replace(path.substr(0, dot),
                                            std::regex("\\."),
                                            "/");
                name   = path.substr(dot + 1);
              }
            m += did_you_mean(closest_subsection_names(parent, name),
                              "subsection ");
          }
        throw CaseError(m + "\n(`seepfail params` lists every entry, its "
                            "allowed values and its default.)");
      }

    const auto directory = std::filesystem::absolute(file).parent_path();
    try
      {
        // Each analysis reads (and checks) only the modules it uses, so a
        // standalone SPH case need not describe a mesh.
        analysis_parameters.parse_parameters(prm);
        switch (analysis_parameters.kind)
          {
            case AnalysisKind::fem:
              fem_parameters.parse_parameters(prm, directory);
              fem_parameters.validate();
              bubble_field_settings = fem::parse_bubble_field_settings(prm);
              if (bubble_field_settings.enabled)
                air_bubble_parameters = fem::parse_air_bubble_parameters(prm);
              break;
            case AnalysisKind::sph:
              sph_description = parse_sph_parameters(prm, directory);
              break;
            case AnalysisKind::staged:
              fem_parameters.parse_parameters(prm, directory);
              fem_parameters.validate();
              sph_description = parse_sph_parameters(prm, directory, true);
              staged_parameters.parse_parameters(prm);
              bubble_field_settings = fem::parse_bubble_field_settings(prm);
              if (bubble_field_settings.enabled)
                air_bubble_parameters = fem::parse_air_bubble_parameters(prm);
              break;
            case AnalysisKind::holding:
              air_bubble_parameters = fem::parse_air_bubble_parameters(prm);
              holding_test_parameters.parse_parameters(prm);
              break;
          }
      }
    catch (const std::exception &e)
      {
        throw CaseError(where + ": " + message_of(e));
      }
    parameter_values = values_as_json(prm);
  }

  void
  check_case_geometry(const Case &c, MPI_Comm communicator)
  {
    const auto kind = c.analysis().kind;
    if (kind != AnalysisKind::fem && kind != AnalysisKind::staged)
      return;
    if (c.fem().dim == 3)
      {
        fem::RichardsProblem<3> problem(c.fem(), communicator);
        problem.setup();
        fem::check_postprocessing_geometry(problem);
        return;
      }
    fem::RichardsProblem<2> problem(c.fem(), communicator);
    problem.setup();
    fem::check_postprocessing_geometry(problem);
    if (kind == AnalysisKind::staged)
      check_staged_region(problem, c.staged());
  }

  void
  run_case(const Case &c, RunDirectory &run, MPI_Comm communicator)
  {
    run.set_parameters(c.parameters_as_json());
    run.set_result("analysis", to_string(c.analysis().kind));
    run.checkpoint();
    switch (c.analysis().kind)
      {
        case AnalysisKind::fem:
          fem::run_seepage_analysis(c.fem(),
                                    c.air_bubbles(),
                                    c.bubble_field(),
                                    run,
                                    communicator);
          break;
        case AnalysisKind::sph:
          if (dealii::Utilities::MPI::n_mpi_processes(communicator) != 1)
            throw std::runtime_error(
              "the SPH solver runs on one MPI process with OpenMP threads "
              "(set OMP_NUM_THREADS); start it without mpirun");
          sph::run_case(c.sph(), run);
          break;
        case AnalysisKind::holding:
          fem::run_holding_test_case(c.holding_test(), c.air_bubbles(), run);
          break;
        case AnalysisKind::staged:
          run_staged_analysis(c.fem(),
                              c.sph(),
                              c.staged(),
                              run,
                              communicator,
                              c.air_bubbles(),
                              c.bubble_field());
          break;
      }
  }
} // namespace seepfail::coupling
