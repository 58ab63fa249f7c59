// Bad case-file input gives a clear error before any computation: the
// message names the entry and what is allowed.
#include "fem_test_utils.h"

#include <gtest/gtest.h>

#include <string>

using namespace seepfail::fem;

namespace
{
  const std::string good_soil = R"(
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 1e-5
    end
  )";

  /// The message of what parse_case(body) throws ("" if nothing).
  std::string
  error_of(const std::string &body)
  {
    try
      {
        test_support::parse_case(body);
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }

  void
  expect_error(const std::string &body,
               const std::string &entry,
               const std::string &what)
  {
    EXPECT_THROW(test_support::parse_case(body), std::exception);
    const std::string m = error_of(body);
    EXPECT_NE(m.find(entry), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
} // namespace

TEST(SeepageParameters, AcceptsAMinimalBoxCase)
{
  EXPECT_NO_THROW(test_support::parse_case(good_soil));
  const auto p = test_support::parse_case(good_soil);
  EXPECT_EQ(p.soils.size(), 1u);
  EXPECT_EQ(p.dim, 2u);
}

TEST(SeepageParameters, RejectsAMissingMeshFile)
{
  expect_error(R"(
    subsection Mesh
      set Source = gmsh
      set File = no_such_mesh.msh
    end)" + good_soil,
               "FEM/Mesh/File",
               "does not exist");
}

TEST(SeepageParameters, RejectsUnknownPhysicalGroups)
{
  expect_error(R"(
    subsection Soil 1
      set Physical groups = sand
    end)",
               "FEM/Soil 1/Physical groups",
               "no cell group 'sand'");
  expect_error(good_soil + R"(
    subsection Boundary 1
      set Physical groups = leftt
      set Type = seepage face
    end)",
               "FEM/Boundary 1/Physical groups",
               "no face group 'leftt' (it has: bottom, left, right, top)");
}

TEST(SeepageParameters, RejectsResidualAboveSaturatedWaterContent)
{
  expect_error(R"(
    subsection Soil 1
      set Physical groups = domain
      set Porosity = 0.4
      set Residual water content = 0.45
    end)",
               "FEM/Soil 1/Residual water content",
               "must be below theta_s");
}

TEST(SeepageParameters, RejectsNegativeOrZeroPermeability)
{
  // negative: the entry's pattern (deal.II names the entry)
  expect_error(R"(
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = -1e-5
    end)",
               "Saturated conductivity",
               "-1e-5");
  expect_error(R"(
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 0
    end)",
               "FEM/Soil 1/Saturated conductivity",
               "must be positive");
}

TEST(SeepageParameters, RejectsAHydrographNotSortedInTime)
{
  expect_error(good_soil + R"(
    subsection Boundary 1
      set Physical groups = left
      set Type = total head
      set Hydrograph = 0:0.3, 600:0.35, 300:0.36
    end)",
               "FEM/Boundary 1/Hydrograph",
               "must not decrease");
  expect_error(good_soil + R"(
    subsection Boundary 1
      set Physical groups = left
      set Type = total head
      set Hydrograph = 0-0.3
    end)",
               "Boundary 1/Hydrograph",
               "is not 'time:value'");
}

TEST(SeepageParameters, RejectsUnknownModelNames)
{
  expect_error(R"(
    subsection Soil 1
      set Physical groups = domain
      set Model = gardner
    end)",
               "Model",
               "gardner");
}

TEST(SeepageParameters, RejectsAnUnknownTransientMethod)
{
  expect_error(good_soil + R"(
    subsection Nonlinear solver
      set Transient method = newtn
    end)",
               "Transient method",
               "newtn");
  // the allowed values are named in the message
  const std::string m = error_of(good_soil + R"(
    subsection Nonlinear solver
      set Transient method = newtn
    end)");
  EXPECT_NE(m.find("picard|newton"), std::string::npos) << m;
}

TEST(SeepageParameters, RejectsASheetPileOffTheGrid)
{
  expect_error(R"(
    subsection Mesh
      set Source = box with sheet pile
      set Subdivisions = 10, 10
      set Sheet pile x = 0.55
    end)" + good_soil,
               "FEM/Mesh/Sheet pile x",
               "grid line");
}

TEST(SeepageParameters, RejectsAdaptiveRefinementInATransientRun)
{
  expect_error(good_soil + R"(
    subsection Time
      set Mode = transient
    end
    subsection Adaptive refinement
      set Cycles = 2
    end)",
               "FEM/Adaptive refinement/Cycles",
               "Mode = steady");
}

TEST(SeepageParameters, RejectsRefineAndCoarsenFractionsAboveOne)
{
  expect_error(good_soil + R"(
    subsection Adaptive refinement
      set Cycles = 1
      set Refine fraction = 0.8
      set Coarsen fraction = 0.3
    end)",
               "FEM/Adaptive refinement/Refine fraction",
               "must not exceed 1");
  expect_error(good_soil + R"(
    subsection Adaptive refinement
      set Refine fraction = 1.5
    end)",
               "Refine fraction",
               "1.5");
}

TEST(SeepageParameters, RejectsAMaximumLevelThatAllowsNoRefinement)
{
  expect_error(R"(
    subsection Mesh
      set Global refinements = 3
    end)" + good_soil +
                 R"(
    subsection Adaptive refinement
      set Cycles = 1
      set Maximum level = 3
    end)",
               "FEM/Adaptive refinement/Maximum level",
               "must exceed Mesh/Global refinements");
}

TEST(TimeSeries, StepsAreLeftContinuousAndHeldAfterTheEnd)
{
  // the seed's raising test: +50 mm, then 10 mm steps with 5 min holds
  const auto h =
    TimeSeries::parse("0:0, 300:0, 300:0.05, 600:0.05, 600:0.06", "test");
  EXPECT_TRUE(h.is_sorted());
  EXPECT_DOUBLE_EQ(h.value(300), 0.0);
  EXPECT_DOUBLE_EQ(h.value(300.5), 0.05);
  EXPECT_DOUBLE_EQ(h.value(1e6), 0.06);
  EXPECT_DOUBLE_EQ(h.next_break_after(300), 600);
}
