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

  /**
   * @brief Soil and boundaries of the issue's recharge benchmark box
   *        (K_s = 0.35 m/h, porosity 0.30, theta_r = 0.01, alpha = 3.3 1/m,
   *        n = 4.1; influx on `top`, water table 0.65 m on `right`), shared
   *        by the tests that run it in 2D and 3D.
   */
  inline const std::string recharge_soil_and_boundaries = R"(
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 9.7e-5
      set Porosity = 0.3
      set Residual water content = 0.01
      set Alpha = 3.3
      set N = 4.1
    end
    subsection Boundary 1
      set Physical groups = top
      set Type = rainfall
      set Flux = 0:4.1e-5
    end
    subsection Boundary 2
      set Physical groups = right
      set Type = reservoir
      set Hydrograph = 0:0.65
    end
)";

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
