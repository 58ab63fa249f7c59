// The soil phase of the case file (subsection SPH/Soil, soil fills, soil
// pressure layers): defaults, porosity from the relative density, the
// geostatic column against gamma' z, and the messages of bad input.
#include "sph_test_cases.h"

#include <seepfail/coupling/case_file.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>

using namespace seepfail::sph;

namespace
{
  namespace fs = std::filesystem;

  fs::path
  write_case(const std::string &name, const std::string &text)
  {
    const fs::path dir = fs::temp_directory_path() /
                         ("seepfail_soil_case_" + std::to_string(::getpid()));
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

  /** The saturated column of soil_column_test.cc (L = 0.04 m, soil 0.1 m
   *  under 0.12 m of water, dp = 5 mm) as a case file; @p soil_extra and
   *  @p sph_extra are inserted into the Soil and SPH subsections. */
  std::string
  column_case(const std::string &soil_extra = "",
              const std::string &sph_extra  = "")
  {
    return "set Analysis = sph\n"
           "subsection SPH\n"
           "  set End time = 0.1\n"
           "  set Particle spacing = 0.005\n"
           "  set Domain = 0,0 ; 0.04,0.156\n"
           "  set Tank = 0,0 ; 0.04,0.156\n"
           "  set Fill boxes = water: 0,0 ; 0.04,0.12 | soil: 0,0 ; "
           "0.04,0.1\n" +
           sph_extra +
           "  subsection Water\n"
           "    set Speed of sound = 20\n"
           "  end\n"
           "  subsection Soil\n"
           "    set Hydraulic conductivity = 8.5e-5\n" +
           soil_extra +
           "  end\n"
           "  subsection Numerics\n"
           "    set Artificial viscosity alpha = 0.02\n"
           "    set Soil stress filter interval = 20\n"
           "  end\n"
           "end\n";
  }

  const PhaseProperties *
  soil_of(const CaseDescription &c)
  {
    for (const auto &p : c.phases)
      if (p.is_soil())
        return &p;
    return nullptr;
  }
} // namespace

TEST(SoilCaseFile, SoilFillAddsTheSoilPhaseWithTheSeedDefaults)
{
  const seepfail::coupling::Case c(write_case("column.prm", column_case()));
  const auto                    *s = soil_of(c.sph());
  ASSERT_NE(s, nullptr);
  // P3 2.4: nu 0.3, tan phi 0.5, E0 150 MPa at p0 100 kPa, m 0.5, n0 0.4.
  EXPECT_DOUBLE_EQ(s->soil.nu, 0.3);
  EXPECT_DOUBLE_EQ(s->soil.tan_phi, 0.5);
  EXPECT_DOUBLE_EQ(s->soil.E0, 150e6);
  EXPECT_DOUBLE_EQ(s->soil.p0, 100e3);
  EXPECT_DOUBLE_EQ(s->soil.m, 0.5);
  EXPECT_DOUBLE_EQ(s->porosity, 0.4);
  EXPECT_DOUBLE_EQ(s->rho0, 2650.0); // G_s rho_w
  EXPECT_DOUBLE_EQ(s->permeability, 8.5e-5);
  EXPECT_EQ(c.sph().numerics.soil_stress_filter_interval, 20u);

  // Without a soil fill there is no soil phase (the solver stays fluid-only).
  const seepfail::coupling::Case w(
    write_case("water.prm",
               "set Analysis = sph\nsubsection SPH\n  set Domain = 0,0 ; "
               "1,1\n  set Fill boxes = water: 0,0 ; 1,0.5\nend\n"));
  EXPECT_EQ(soil_of(w.sph()), nullptr);
}

TEST(SoilCaseFile, PorosityFromRelativeDensityOfToyouraSand)
{
  // DESIGN.md: e = e_max - D_r (e_max - e_min), Toyoura 0.97 / 0.60; the
  // loose ground of P1 Table 2.1.1, D_r = 14 %: e = 0.9182, n = e/(1+e).
  const seepfail::coupling::Case c(
    write_case("loose.prm",
               column_case("    set Porosity from = relative density\n"
                           "    set Relative density = 0.14\n")));
  const double e = 0.97 - 0.14 * (0.97 - 0.60);
  EXPECT_NEAR(soil_of(c.sph())->porosity, e / (1 + e), 1e-12);
}

// Terzaghi's effective stress in the submerged column read from the case
// file: the mean over the column of |sigma'_v / (gamma' z) - 1| within the
// 2 % the programmatic column meets (soil_column_test.cc,
// FilteredSubmergedMeanEffectiveStressWithinTwoPercent: mean 0.9 % at
// t = 0.1 s), gamma' = (1 - n)(rho_s - rho_w) g.
TEST(SoilCaseFile, CaseFileColumnHasGeostaticEffectiveStressWithinTwoPercent)
{
  const seepfail::coupling::Case c(write_case("column.prm", column_case()));
  const auto                    &d = c.sph();
  Solver<2>    solver(solver_parameters<2>(d), d.phases, build_particles<2>(d));
  const double t_end = d.end_time;
  solver.advance_to(t_end);
  const auto  *s     = soil_of(d);
  const double gamma = (1 - s->porosity) * (s->rho0 - 1000.0) * 9.81;
  const double Hs = 0.1, dp = d.dp;
  double       sum = 0, worst = 0, settling = 0;
  int          n = 0, n_soil = 0;
  const auto  &p = solver.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    {
      if (p.kind[i] != ParticleKind::fluid || !d.phases[p.phase[i]].is_soil())
        continue;
      settling += p.v[i][1];
      ++n_soil;
      const double depth = Hs - p.x[i][1];
      if (depth < 3 * dp || p.x[i][1] < 2 * dp)
        continue;
      const double e = std::abs(-p.stress[i](1, 1) / (gamma * depth) - 1);
      sum += e;
      worst = std::max(worst, e);
      ++n;
    }
  ASSERT_GT(n, 0);
  const double mean = sum / n;
  settling /= n_soil;
  std::cout << "case-file column, t = " << t_end
            << " s: |sigma'_v/(gamma' z) - 1| mean " << 100 * mean
            << " %, worst " << 100 * worst << " %, mean settling " << settling
            << " m/s\n";
  EXPECT_LT(mean, 0.02);
  EXPECT_LT(std::abs(settling), 1e-4);
}

TEST(SoilCaseFile, PorosityOutsideItsRangeNamesTheEntryAndTheRange)
{
  const auto m =
    error_of(write_case("bad_n.prm", column_case("    set Porosity = 1.2\n")));
  EXPECT_NE(m.find("Porosity"), std::string::npos) << m;
  EXPECT_NE(m.find("1.2"), std::string::npos) << m;
  EXPECT_NE(m.find("bad_n.prm"), std::string::npos) << m;
  const auto z =
    error_of(write_case("zero_n.prm", column_case("    set Porosity = 0\n")));
  EXPECT_NE(z.find("'Soil/Porosity'"), std::string::npos) << z;
  EXPECT_NE(z.find("(0, 1)"), std::string::npos) << z;
}

TEST(SoilCaseFile, VoidRatiosInTheWrongOrderAreRefused)
{
  const auto m =
    error_of(write_case("bad_e.prm",
                        column_case("    set Porosity from = relative density\n"
                                    "    set Maximum void ratio = 0.6\n"
                                    "    set Minimum void ratio = 0.97\n")));
  EXPECT_NE(m.find("'Soil/Minimum void ratio'"), std::string::npos) << m;
  EXPECT_NE(m.find("below 'Maximum void ratio'"), std::string::npos) << m;
}

TEST(SoilCaseFile, NonPositiveStrengthStiffnessOrConductivityIsRefused)
{
  for (const auto &[entry, line] :
       std::vector<std::pair<std::string, std::string>>{
         {"Soil/Friction coefficient", "    set Friction coefficient = 0\n"},
         {"Soil/Young's modulus", "    set Young's modulus = 0\n"},
         {"Soil/Hydraulic conductivity",
          "    set Hydraulic conductivity = 0\n"},
         {"Soil/Poisson's ratio", "    set Poisson's ratio = 0.5\n"}})
    {
      const auto m = error_of(write_case("bad_soil.prm", column_case(line)));
      EXPECT_NE(m.find("'" + entry + "'"), std::string::npos) << m;
      EXPECT_NE(m.find("must"), std::string::npos) << m;
    }
  // Outside the pattern of the entry: deal.II names the entry and range.
  const auto m = error_of(
    write_case("bad_nu.prm", column_case("    set Poisson's ratio = 0.7\n")));
  EXPECT_NE(m.find("Poisson's ratio"), std::string::npos) << m;
  EXPECT_NE(m.find("0.5"), std::string::npos) << m;
}

TEST(SoilCaseFile, SoilPressureLayerOptionsAreChecked)
{
  // A layer marked 'soil' takes the soil's porosity and may name an inflow
  // direction when it lies inside the domain.
  const seepfail::coupling::Case c(write_case(
    "layer.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; soil ; inflow -y\n")));
  ASSERT_EQ(c.sph().pressure_boundaries.size(), 1u);
  const auto &b = c.sph().pressure_boundaries[0];
  EXPECT_DOUBLE_EQ(b.porosity, 0.4);
  EXPECT_DOUBLE_EQ(b.inflow_direction[1], -1.0);
  EXPECT_DOUBLE_EQ(
    solver_parameters<2>(c.sph()).pressure_boundaries[0].inflow_normal[1],
    -1.0);

  const auto m = error_of(write_case(
    "bad_dir.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; inflow down\n")));
  EXPECT_NE(m.find("'Pressure boundaries'"), std::string::npos) << m;
  EXPECT_NE(m.find("+x, -x, +y, -y"), std::string::npos) << m;
  const auto o = error_of(write_case(
    "bad_opt.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; porous\n")));
  EXPECT_NE(o.find("unknown option 'porous'"), std::string::npos) << o;
  const auto s = error_of(
    write_case("no_soil.prm",
               "set Analysis = sph\nsubsection SPH\n  set Domain = 0,0 ; "
               "1,1\n  set Fill boxes = water: 0,0 ; 1,0.5\n"
               "  set Pressure boundaries = water: 0,-0.1 ; 1,0 ; 0 ; 0:0 ; "
               "soil\nend\n"));
  EXPECT_NE(s.find("needs a soil fill"), std::string::npos) << s;
}

// Suction (P3 2.8) is off by default with the seed's D50 = 0.2 mm; 'Suction
// = true' and 'Mean grain size D50' reach the soil phase; a grain size
// outside (0, 0.1] m is refused naming the entry and the range (a D50
// typed in mm, 0.2, is caught).
TEST(SoilCaseFile, SuctionEntriesAndTheirRange)
{
  const seepfail::coupling::Case plain(write_case("plain.prm", column_case()));
  EXPECT_FALSE(soil_of(plain.sph())->suction);
  EXPECT_DOUBLE_EQ(soil_of(plain.sph())->grain_size, 0.2e-3);
  const seepfail::coupling::Case on(
    write_case("suction.prm",
               column_case("    set Suction = true\n"
                           "    set Mean grain size D50 = 1.5e-3\n")));
  EXPECT_TRUE(soil_of(on.sph())->suction);
  EXPECT_DOUBLE_EQ(soil_of(on.sph())->grain_size, 1.5e-3);
  for (const char *value : {"0", "0.2"})
    {
      const auto m = error_of(
        write_case("bad_d50.prm",
                   column_case(std::string("    set Suction = true\n"
                                           "    set Mean grain size D50 = ") +
                               value + "\n")));
      EXPECT_NE(m.find("'Soil/Mean grain size D50'"), std::string::npos) << m;
      EXPECT_NE(m.find("(0, 0.1]"), std::string::npos) << m;
      EXPECT_NE(m.find("bad_d50.prm"), std::string::npos) << m;
    }
  const auto b = error_of(
    write_case("bad_suction.prm", column_case("    set Suction = maybe\n")));
  EXPECT_NE(b.find("Suction"), std::string::npos) << b;
}

// The shipped capillary-rise case (apps/cases/sph_capillary_rise.prm) reads
// with suction on and the coarse sand of tests/sph/capillary_rise_test.cc.
TEST(SoilCaseFile, ShippedCapillaryRiseCaseHasSuction)
{
  const seepfail::coupling::Case c(fs::path(SEEPFAIL_SOURCE_DIR) /
                                   "apps/cases/sph_capillary_rise.prm");
  const auto                    *s = soil_of(c.sph());
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->suction);
  EXPECT_DOUBLE_EQ(s->grain_size, 1.5e-3);
  EXPECT_NEAR(capillary_height(s->grain_size, s->porosity / (1 - s->porosity)),
              0.0310269,
              1e-6);
}

// The drag of a pore fluid with the soil (materials.h, soil_drag_factor):
// water 1, air 0 by default; the bubble case traps its air (1) and filters
// the pore water; a water factor other than 1 is refused, naming the entry.
TEST(SoilCaseFile, SoilDragFactorsAndThePoreWaterFilter)
{
  const seepfail::coupling::Case column(write_case("drag.prm", column_case()));
  for (const auto &p : column.sph().phases)
    {
      if (p.model == PhaseModel::tait_water)
        {
          EXPECT_EQ(p.soil_drag_factor, 1.0);
        }
      else if (p.model == PhaseModel::ideal_gas)
        {
          EXPECT_EQ(p.soil_drag_factor, 0.0);
        }
    }
  EXPECT_EQ(column.sph().numerics.pore_water_filter_interval, 0u);

  const seepfail::coupling::Case bubbles(
    fs::path(SEEPFAIL_SOURCE_DIR) /
    "apps/cases/sph_sheet_pile_loose_bubbles.prm");
  bool air = false;
  for (const auto &p : bubbles.sph().phases)
    if (p.model == PhaseModel::ideal_gas)
      {
        EXPECT_EQ(p.soil_drag_factor, 1.0);
        air = true;
      }
  EXPECT_TRUE(air);
  EXPECT_EQ(bubbles.sph().numerics.pore_water_filter_interval, 20u);

  const auto m = error_of(write_case(
    "bad_drag.prm",
    column_case("",
                "  subsection Water\n    set Soil drag factor = 0.5\n  "
                "end\n")));
  EXPECT_NE(m.find("'Water/Soil drag factor'"), std::string::npos) << m;
  EXPECT_NE(m.find("must be 1"), std::string::npos) << m;
}

// 'Numerics/Rough soil walls' reaches the solver (off by default).
TEST(SoilCaseFile, RoughSoilWalls)
{
  const seepfail::coupling::Case plain(write_case("smooth.prm", column_case()));
  EXPECT_FALSE(solver_parameters<2>(plain.sph()).rough_soil_walls);
  const seepfail::coupling::Case rough(write_case(
    "rough.prm",
    column_case("",
                "  subsection Numerics\n    set Rough soil walls = true\n  "
                "end\n")));
  EXPECT_TRUE(rough.sph().numerics.rough_soil_walls);
  EXPECT_TRUE(solver_parameters<2>(rough.sph()).rough_soil_walls);
}

// 'Numerics/Soil wall friction coefficient' (tan delta) reaches the solver
// (0, friction-free, by default); a negative one is refused naming it.
TEST(SoilCaseFile, SoilWallFrictionCoefficient)
{
  const seepfail::coupling::Case plain(write_case("smooth.prm", column_case()));
  EXPECT_EQ(solver_parameters<2>(plain.sph()).soil_wall_friction, 0.0);
  const std::string numerics =
    "  subsection Numerics\n    set Soil wall friction coefficient = ";
  const seepfail::coupling::Case coulomb(
    write_case("coulomb.prm", column_case("", numerics + "0.32\n  end\n")));
  EXPECT_EQ(coulomb.sph().numerics.soil_wall_friction, 0.32);
  EXPECT_EQ(solver_parameters<2>(coulomb.sph()).soil_wall_friction, 0.32);
  const auto m = error_of(
    write_case("bad_delta.prm", column_case("", numerics + "-0.1\n  end\n")));
  EXPECT_NE(m.find("Soil wall friction coefficient"), std::string::npos) << m;
}

// The dike entries: an outlet layer ('outflow'), refused with 'closed'; the
// crest monitor's ranges are read and checked (a reversed footprint, a
// crest outside it) naming the entry.
TEST(SoilCaseFile, OutletLayersAndTheCrestMonitorAreReadAndChecked)
{
  const std::string              crest = "  subsection Crest monitor\n"
                                         "    set Enable = true\n"
                                         "    set Ground level = 0.01\n"
                                         "    set Footprint = 0, 0.04\n"
                                         "    set Crest = 0.01, 0.03\n"
                                         "  end\n";
  const seepfail::coupling::Case c(write_case(
    "outlet.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; inflow -y ; outflow\n" +
                  crest)));
  ASSERT_EQ(c.sph().pressure_boundaries.size(), 1u);
  EXPECT_TRUE(c.sph().pressure_boundaries[0].outflow);
  EXPECT_TRUE(solver_parameters<2>(c.sph()).pressure_boundaries[0].outflow);
  const auto &m = c.sph().crest_monitor;
  EXPECT_TRUE(m.enabled);
  EXPECT_DOUBLE_EQ(m.ground_level, 0.01);
  EXPECT_DOUBLE_EQ(m.footprint_lower, 0.0);
  EXPECT_DOUBLE_EQ(m.footprint_upper, 0.04);
  EXPECT_DOUBLE_EQ(m.crest_lower, 0.01);
  EXPECT_DOUBLE_EQ(m.crest_upper, 0.03);

  const auto closed = error_of(write_case(
    "closed_outlet.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; closed ; outflow\n")));
  EXPECT_NE(closed.find("'Pressure boundaries'"), std::string::npos) << closed;
  EXPECT_NE(closed.find("cannot be an outlet"), std::string::npos) << closed;

  // '; mirrored' (the pressure held at the face) reaches the solver; a
  // closed layer has no face for it
  const seepfail::coupling::Case mirrored(write_case(
    "mirrored.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; inflow -y ; outflow ; mirrored\n")));
  EXPECT_TRUE(mirrored.sph().pressure_boundaries[0].mirrored);
  EXPECT_TRUE(
    solver_parameters<2>(mirrored.sph()).pressure_boundaries[0].mirrored);
  EXPECT_FALSE(c.sph().pressure_boundaries[0].mirrored);
  const auto closed_mirror = error_of(write_case(
    "closed_mirrored.prm",
    column_case("",
                "  set Pressure boundaries = water: 0,0.1 ; 0.04,0.115 ; 0.1 ; "
                "0:0 ; closed ; mirrored\n")));
  EXPECT_NE(closed_mirror.find("'mirrored' needs an open layer"),
            std::string::npos)
    << closed_mirror;

  auto with = [&](const std::string &from, const std::string &to) {
    std::string s = crest;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const auto reversed = error_of(write_case(
    "reversed.prm",
    column_case("", with("Footprint = 0, 0.04", "Footprint = 0.04, 0"))));
  EXPECT_NE(reversed.find("'Crest monitor/Footprint'"), std::string::npos)
    << reversed;
  const auto outside = error_of(write_case(
    "outside.prm",
    column_case("", with("Crest = 0.01, 0.03", "Crest = 0.01, 0.05"))));
  EXPECT_NE(outside.find("'Crest monitor/Crest'"), std::string::npos)
    << outside;
  const auto one = error_of(
    write_case("one_value.prm",
               column_case("", with("Crest = 0.01, 0.03", "Crest = 0.01"))));
  EXPECT_NE(one.find("'Crest monitor/Crest'"), std::string::npos) << one;
  EXPECT_NE(one.find("two x values"), std::string::npos) << one;
}

// The pore water's density diffusion (solver.h, delta-SPH): off unless the
// case says so; a delta outside [0, 1] is refused, naming the file, the
// entry and the value.
TEST(SoilCaseFile, PoreWaterDensityDiffusionIsReadAndChecked)
{
  const seepfail::coupling::Case plain(write_case("delta0.prm", column_case()));
  EXPECT_EQ(plain.sph().numerics.pore_water_density_diffusion, 0.0);
  const std::string              numerics = "  subsection Numerics\n"
                                            "    set Pore water density diffusion = ";
  const seepfail::coupling::Case on(
    write_case("delta.prm", column_case("", numerics + "0.1\n  end\n")));
  EXPECT_EQ(on.sph().numerics.pore_water_density_diffusion, 0.1);
  const auto m = error_of(
    write_case("bad_delta.prm", column_case("", numerics + "-0.1\n  end\n")));
  EXPECT_NE(m.find("bad_delta.prm"), std::string::npos) << m;
  EXPECT_NE(m.find("Pore water density diffusion"), std::string::npos) << m;
  EXPECT_NE(m.find("-0.1"), std::string::npos) << m;
  // with the pore water's filter on too: refused, naming both entries
  const auto both = error_of(write_case(
    "both.prm",
    column_case("",
                numerics + "0.1\n    set Pore water filter interval = 20\n"
                           "  end\n")));
  EXPECT_NE(both.find("both.prm"), std::string::npos) << both;
  EXPECT_NE(both.find("Pore water density diffusion"), std::string::npos)
    << both;
  EXPECT_NE(both.find("Pore water filter interval"), std::string::npos) << both;
}
