// The case-file grammar: reference output, JSON input, error messages.
#include <seepfail/coupling/case_file.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
  namespace fs = std::filesystem;

  fs::path
  write_case(const std::string &name, const std::string &text)
  {
    const fs::path dir = fs::temp_directory_path() /
                         ("seepfail_case_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / name) << text;
    return dir / name;
  }

  std::string
  error_of(const fs::path &file)
  {
    try
      {
        seepfail::coupling::Case c(file);
      }
    catch (const seepfail::coupling::CaseError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(CaseFile, ReferenceListingIsItselfParseable)
{
  std::ostringstream reference;
  seepfail::coupling::print_parameter_reference(reference);
  dealii::ParameterHandler prm;
  seepfail::coupling::declare_case_parameters(prm);
  EXPECT_NO_THROW(prm.parse_input_from_string(reference.str()));
  EXPECT_NE(reference.str().find("# Allowed:"), std::string::npos);
}

TEST(CaseFile, ClosestEntryNamesSuggestsTheDeclaredSpelling)
{
  const auto near = seepfail::coupling::closest_entry_names("Analyis");
  ASSERT_FALSE(near.empty());
  EXPECT_EQ(near.front(), "Analysis");
  EXPECT_TRUE(seepfail::coupling::closest_entry_names("Zzzzzzzzzzzz").empty());
}

TEST(CaseFile, UndeclaredEntryNamesFileLineAndEntry)
{
  const auto file =
    write_case("undeclared.prm", "set Analysis = sph\nset Titel = dam\n");
  const std::string m = error_of(file);
  EXPECT_NE(m.find("undeclared.prm"), std::string::npos) << m;
  EXPECT_NE(m.find("Line <2>"), std::string::npos) << m;
  EXPECT_NE(m.find("Titel"), std::string::npos) << m;
}

TEST(CaseFile, MissingFileIsReported)
{
  const std::string m = error_of("/nonexistent/none.prm");
  EXPECT_NE(m.find("/nonexistent/none.prm"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
}

TEST(CaseFile, StagedAnalysisNeedsItsFemMesh)
{
  // A staged case reads the FEM subsection first: without a mesh file the
  // error names the entry.
  const auto        file = write_case("staged.prm",
                               "set Analysis = staged\n"
                                      "subsection FEM\n  subsection Mesh\n"
                                      "    set Source = gmsh\n"
                                      "    set File = no_such_mesh.msh\n  end\nend\n");
  const std::string m    = error_of(file);
  EXPECT_NE(m.find("no_such_mesh.msh"), std::string::npos) << m;
}

TEST(CaseFile, JsonInputGivesTheSameValues)
{
  // A JSON case as `seepfail params --format json` writes it, edited.
  const auto                     file = write_case("case.json",
                               R"({"Analysis": {"value": "sph"},
                                   "Title": {"value": "from json"}})");
  const seepfail::coupling::Case c(file);
  EXPECT_EQ(c.analysis().kind, seepfail::coupling::AnalysisKind::sph);
  EXPECT_EQ(c.analysis().title, "from json");
  EXPECT_EQ(c.parameters_as_json()["Title"], "from json");
}

// A JSON case's entries as values or {"value": ...}, names with '_' (which
// deal.II's own reader took for hex escapes), and each mistake named by its
// path: deal.II's reader had said "You can't ask for entry <default_value>
// you have not yet declared" or "The string <abc> does not match the given
// pattern" without the entry.
TEST(CaseFile, JsonEntriesAreSetAndMistakesNamedByPath)
{
  const seepfail::coupling::Case c(
    write_case("values.json",
               R"({"Analysis": "sph", "SPH": {"End time": 0.25,
        "Output": {"Write snapshots": false}},
        "Air bubbles": {"I_ss": {"value": "12.5", "documentation": "x"}}})"));
  const auto &v = c.parameters_as_json();
  EXPECT_EQ(v["SPH"]["End time"], "0.25");
  EXPECT_EQ(v["SPH"]["Output"]["Write snapshots"], "false");
  EXPECT_EQ(v["Air bubbles"]["I_ss"], "12.5");
  EXPECT_DOUBLE_EQ(c.sph().end_time, 0.25);

  const auto error = [](const std::string &name, const std::string &text) {
    return error_of(write_case(name, text));
  };
  std::string m = error("object.json",
                        R"({"Analysis": "sph",
                            "SPH": {"End time": {"default_value": "1"}}})");
  EXPECT_NE(m.find("object.json"), std::string::npos) << m;
  EXPECT_NE(m.find("entry 'SPH/End time' is given as an object without "
                   "\"value\""),
            std::string::npos)
    << m;
  m = error("pattern.json", R"({"SPH": {"Water": {"Speed of sound": "abc"}}})");
  EXPECT_NE(m.find("entry 'SPH/Water/Speed of sound': The string <abc>"),
            std::string::npos)
    << m;
  m = error("typo.json", R"({"SPH": {"End tme": "1"}})");
  EXPECT_NE(m.find("'End tme' is not an entry of subsection 'SPH'. Did you "
                   "mean 'SPH/End time'"),
            std::string::npos)
    << m;
  m = error("section.json", R"({"SPHH": {"End time": "1"}})");
  EXPECT_NE(m.find("'SPHH' is not a subsection of the top level. Did you "
                   "mean subsection 'SPH'"),
            std::string::npos)
    << m;
  m = error("flat.json", R"({"SPH": "x"})");
  EXPECT_NE(m.find("'SPH' is a subsection"), std::string::npos) << m;
  m = error("key.json", R"({"Title": {"value": "t", "valeu": "u"}})");
  EXPECT_NE(m.find("entry 'Title' has the key 'valeu'"), std::string::npos)
    << m;
}

TEST(CaseFile, ShippedSphCasesParse)
{
  for (const char *name : {"sph_dam_break.prm",
                           "sph_hydrostatic_tank.prm",
                           "sph_rising_bubble.prm"})
    {
      const fs::path file = fs::path(SEEPFAIL_SOURCE_DIR) / "apps/cases" / name;
      EXPECT_NO_THROW(seepfail::coupling::Case c(file)) << name;
    }
}

TEST(CaseFile, SphFillBoxOutsideTheDomainIsNamed)
{
  const auto        file = write_case("sph_bad_box.prm",
                               "set Analysis = sph\n"
                                      "subsection SPH\n"
                                      "  set Domain = 0,0 ; 0.3,0.2\n"
                                      "  set Tank = 0,0 ; 0.3,0.2\n"
                                      "  set Fill boxes = water: 0,0 ; 0.5,0.1\n"
                                      "end\n");
  const std::string m    = error_of(file);
  EXPECT_NE(m.find("sph_bad_box.prm"), std::string::npos) << m;
  EXPECT_NE(m.find("'Fill boxes'"), std::string::npos) << m;
}

// A fill's phase must be one the case file can make: water, air or soil.
// The soil layer exists only where a fill names it, so the solver's own
// check listed only water and air; the case file's lists all three.
TEST(CaseFile, SphFillWithAnUnknownPhaseListsTheAllowedOnes)
{
  const std::string head = "set Analysis = sph\n"
                           "subsection SPH\n"
                           "  set Domain = 0,0 ; 0.3,0.2\n"
                           "  set Tank = 0,0 ; 0.3,0.2\n";
  for (const std::string entry : {"Fill boxes = sand: 0,0 ; 0.1,0.1",
                                  "Fill polygons = sand: 0,0 ; 0.1,0 ; 0,0.1",
                                  "Fill spheres = sand: 0.1,0.1 ; 0.02"})
    {
      const auto file =
        write_case("sph_bad_phase.prm", head + "  set " + entry + "\nend\n");
      const std::string m = error_of(file);
      EXPECT_NE(m.find("sph_bad_phase.prm"), std::string::npos) << m;
      EXPECT_NE(m.find("'" + entry.substr(0, entry.find(" =")) + "'"),
                std::string::npos)
        << m;
      EXPECT_NE(m.find("unknown phase 'sand'; allowed: water, air, soil"),
                std::string::npos)
        << m;
    }
}

// A fill box's optional third field 'level': its top is a free-water level
// between lattice rows (sph::FillRegion::level_top); anything else there is
// named with what is allowed.
TEST(CaseFile, SphFillBoxLevelFieldIsReadAndAWrongOneNamed)
{
  const std::string head = "set Analysis = sph\n"
                           "subsection SPH\n"
                           "  set Domain = 0,0 ; 0.3,0.2\n"
                           "  set Tank = 0,0 ; 0.3,0.2\n";
  const auto        good =
    write_case("sph_level_box.prm",
               head +
                 "  set Fill boxes = water: 0,0 ; 0.3,0.105 ; level | water: "
                 "0,0.15 ; 0.1,0.2\nend\n");
  const auto d = seepfail::coupling::Case(good).sph();
  ASSERT_EQ(d.fills.size(), 2u);
  EXPECT_TRUE(d.fills[0].level_top);
  EXPECT_NEAR(d.fills[0].box.upper[1], 0.105, 1e-15);
  EXPECT_FALSE(d.fills[1].level_top);
  const auto bad =
    write_case("sph_bad_level.prm",
               head + "  set Fill boxes = water: 0,0 ; 0.3,0.105 ; "
                      "levle\nend\n");
  const std::string m = error_of(bad);
  EXPECT_NE(m.find("sph_bad_level.prm"), std::string::npos) << m;
  EXPECT_NE(m.find("'Fill boxes'"), std::string::npos) << m;
  EXPECT_NE(m.find("'level'"), std::string::npos) << m;
}

TEST(CaseFile, ShippedHoldingCasesParse)
{
  for (const char *name : {"holding_L-1.prm", "holding_D-3.prm"})
    {
      const fs::path file = fs::path(SEEPFAIL_SOURCE_DIR) / "apps/cases" / name;
      const seepfail::coupling::Case c(file);
      EXPECT_EQ(c.analysis().kind, seepfail::coupling::AnalysisKind::holding);
      EXPECT_FALSE(c.holding_test().name.empty());
    }
}
