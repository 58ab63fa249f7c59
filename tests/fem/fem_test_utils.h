/**
 * @file fem_test_utils.h
 * @brief Helpers of the FEM tests: a case from a string of case-file text.
 */
#ifndef SEEPFAIL_TESTS_FEM_TEST_UTILS_H
#define SEEPFAIL_TESTS_FEM_TEST_UTILS_H

#include <seepfail/fem/seepage_analysis.h>

#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <string>

namespace seepfail::fem::test_support
{
  /** @brief Parse @p fem_body (the inside of `subsection FEM`), validate. */
  inline SeepageParameters
  parse_case(const std::string           &fem_body,
             const std::filesystem::path &dir      = SEEPFAIL_SOURCE_DIR,
             bool                         validate = true)
  {
    dealii::ParameterHandler prm;
    SeepageParameters::declare_parameters(prm);
    prm.parse_input_from_string("subsection FEM\n" + fem_body + "\nend\n");
    SeepageParameters p;
    p.parse_parameters(prm, dir);
    if (validate)
      p.validate();
    return p;
  }

  /** @brief A fresh scratch folder under the test's working directory. */
  inline std::filesystem::path
  scratch(const std::string &name)
  {
    const auto d = std::filesystem::current_path() / ("fem_test_" + name);
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }
} // namespace seepfail::fem::test_support

#endif
