/**
 * @file case_file.h
 * @brief A seepfail case file: the top-level entries, the declaration of
 *        every module's subsection, parsing with clear errors, and running
 *        the analysis it describes.
 */
#ifndef SEEPFAIL_COUPLING_CASE_FILE_H
#define SEEPFAIL_COUPLING_CASE_FILE_H

#include <seepfail/common/run_directory.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/fem/air_bubble_parameters.h>
#include <seepfail/fem/seepage_analysis.h>
#include <seepfail/sph/case_description.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace seepfail::coupling
{
  /** @brief What a case computes. */
  enum class AnalysisKind
  {
    /** FEM seepage only (Richards equation over time). */
    fem,
    /** A standalone SPH run (water, air, later soil). */
    sph,
    /** FEM seepage, hand-off of the failing region to SPH, mapping back. */
    staged,
    /** The seed's holding test with the air-bubble model (P1 2.1, 6.1). */
    holding
  };

  /** @brief "fem", "sph", "staged" or "holding test". */
  std::string
  to_string(AnalysisKind kind);

  /**
   * @brief A case file that cannot be used: the message names the file, the
   *        line or entry, and what is allowed.
   */
  class CaseError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /** @brief The top-level entries of a case file. */
  struct AnalysisParameters
  {
    /** @brief Declare `Analysis`, `Title`. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** @brief Read them. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** @brief Which analysis runs. */
    AnalysisKind kind = AnalysisKind::fem;
    /** @brief Free text shown in reports. */
    std::string title;
  };

  /**
   * @brief Declare every entry of every module (the complete case-file
   *        grammar); `seepfail params` prints what this declares.
   */
  void
  declare_case_parameters(dealii::ParameterHandler &prm);

  /**
   * @brief Print the whole case-file grammar as a valid, commented `.prm`:
   *        every entry with its documentation (units), allowed values and
   *        default.
   */
  void
  print_parameter_reference(std::ostream &out);

  /**
   * @brief Declared entry names closest to a misspelt @p name (edit distance
   *        with transpositions at most 3), as "subsection/entry" paths,
   *        those in @p subsection (where the typo stands) first.
   */
  std::vector<std::string>
  closest_entry_names(const std::string &name,
                      const std::string &subsection = "");

  /**
   * @brief A parsed and validated case file.
   *
   * Construction reads the file (`.prm` in deal.II's ParameterHandler
   * syntax, or `.json` as written by `seepfail params --format json`),
   * parses every module's parameters and validates those of the selected
   * analysis, so that a bad case stops here, before any computation.
   */
  class Case
  {
  public:
    /** @throws CaseError with the file, line/entry and what is allowed. */
    explicit Case(const std::filesystem::path &file);

    /** @brief The case file. */
    const std::filesystem::path &
    file() const
    {
      return case_file;
    }

    /** @brief Case name: the file name without extension. */
    std::string
    name() const
    {
      return case_file.stem().string();
    }

    /** @brief Top-level parameters. */
    const AnalysisParameters &
    analysis() const
    {
      return analysis_parameters;
    }

    /** @brief FEM parameters. */
    const fem::SeepageParameters &
    fem() const
    {
      return fem_parameters;
    }

    /** @brief SPH description. */
    const sph::CaseDescription &
    sph() const
    {
      return sph_description;
    }

    /** @brief Air-bubble model parameters. */
    const fem::AirBubbleParameters &
    air_bubbles() const
    {
      return air_bubble_parameters;
    }

    /** @brief How the bubble model couples to an FEM analysis. */
    const fem::BubbleFieldSettings &
    bubble_field() const
    {
      return bubble_field_settings;
    }

    /** @brief Holding-test description. */
    const fem::HoldingTestParameters &
    holding_test() const
    {
      return holding_test_parameters;
    }

    /** @brief Staged-analysis parameters (hand-off criterion, region). */
    const StagedParameters &
    staged() const
    {
      return staged_parameters;
    }

    /** @brief Every entry's value, for summary.json. */
    const nlohmann::json &
    parameters_as_json() const
    {
      return parameter_values;
    }

  private:
    std::filesystem::path      case_file;
    AnalysisParameters         analysis_parameters;
    fem::SeepageParameters     fem_parameters;
    sph::CaseDescription       sph_description;
    fem::AirBubbleParameters   air_bubble_parameters;
    fem::BubbleFieldSettings   bubble_field_settings;
    fem::HoldingTestParameters holding_test_parameters;
    StagedParameters           staged_parameters;
    nlohmann::json             parameter_values;
  };

  /**
   * @brief Run the analysis of @p c into @p run.  Exceptions propagate; the
   *        caller marks the run failed.
   */
  void
  run_case(const Case &c, RunDirectory &run, MPI_Comm communicator);

  /**
   * @brief What only the mesh can tell, for `seepfail check`: a FEM or
   *        staged case's mesh is built (not solved) and its probes,
   *        Terzaghi prism and staged region checked against it
   *        (fem::check_postprocessing_geometry(), check_staged_region()).
   *        Throws std::runtime_error naming the entry.
   */
  void
  check_case_geometry(const Case &c, MPI_Comm communicator);

  /**
   * @brief The useful text of an exception: for deal.II exceptions only the
   *        "additional information" (no source location or stack trace).
   */
  std::string
  message_of(const std::exception &e);
} // namespace seepfail::coupling

#endif
