// Hydraulic conductivity from the state of an SPH soil particle
// (permeability.h): Kozeny-Carman, the seed's k(theta) (P3 eq. 2.8.2), the
// capillary height of P3 eq. 2.8.1, the case-file entries, and the
// conductivity the solver hands to the drag.
#include "sph_test_cases.h"

#include <seepfail/coupling/case_file.h>
#include <seepfail/sph/permeability.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  namespace fs = std::filesystem;

  fs::path
  write_case(const std::string &name, const std::string &soil_lines)
  {
    const fs::path dir =
      fs::temp_directory_path() /
      ("seepfail_permeability_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / name)
      << "set Analysis = sph\n"
         "subsection SPH\n"
         "  set Particle spacing = 0.005\n"
         "  set Domain = 0,0 ; 0.04,0.156\n"
         "  set Tank = 0,0 ; 0.04,0.156\n"
         "  set Fill boxes = water: 0,0 ; 0.04,0.12 | soil: 0,0 ; 0.04,0.1\n"
         "  subsection Soil\n"
      << soil_lines << "  end\nend\n";
    return dir / name;
  }

  const PhaseProperties &
  soil_of(const CaseDescription &c)
  {
    for (const auto &p : c.phases)
      if (p.is_soil())
        return p;
    throw std::runtime_error("no soil phase");
  }
} // namespace

// Kozeny-Carman, k ~ n^3 / (1 - n)^2: from n = 0.40 to 0.45 the ratio is
// (0.45^3 / 0.55^2) / (0.40^3 / 0.60^2) = 0.301240 / 0.177778 = 1.69448
// (hand calculation); at the reference porosity k is k_ref.
TEST(Permeability, KozenyCarmanRatio)
{
  EXPECT_NEAR(kozeny_carman_conductivity(1e-4, 0.40, 0.45) / 1e-4,
              1.69448,
              1e-5);
  EXPECT_DOUBLE_EQ(kozeny_carman_conductivity(3e-5, 0.37, 0.37), 3e-5);
  // Denser is tighter.
  EXPECT_LT(kozeny_carman_conductivity(1e-4, 0.40, 0.35), 1e-4);
}

// P3 eq. 2.8.2 in cm/s, here in m/s: 1e-5 cm/s below theta = 0.1, 1e-2
// cm/s above 0.4, and exp(0.6356 + 5.514 ln 0.2) = 2.6419e-4 cm/s at 0.2;
// continuous where the fitted line meets the plateaus (theta = 0.1105 and
// 0.3866, hand calculation).
TEST(Permeability, SeedWaterContentFit)
{
  EXPECT_DOUBLE_EQ(seed_unsaturated_conductivity(0.05), 1e-7);
  EXPECT_DOUBLE_EQ(seed_unsaturated_conductivity(0.5), 1e-4);
  EXPECT_NEAR(seed_unsaturated_conductivity(0.2) / 2.6419e-6, 1.0, 1e-4);
  EXPECT_DOUBLE_EQ(seed_unsaturated_conductivity(0.105), 1e-7);
  EXPECT_DOUBLE_EQ(seed_unsaturated_conductivity(0.395), 1e-4);
  EXPECT_NEAR(seed_unsaturated_conductivity(0.1106) / 1e-7, 1.0, 0.01);
  EXPECT_NEAR(seed_unsaturated_conductivity(0.3865) / 1e-4, 1.0, 0.01);
  // Wetter is more conductive inside the fitted range.
  EXPECT_LT(seed_unsaturated_conductivity(0.15),
            seed_unsaturated_conductivity(0.3));
}

// P3 eq. 2.8.1 with the seed's D50 = 0.2 mm and e0 = 0.7 (P3 2.8):
// h_c = 0.38 / (0.02 sqrt(0.7)) = 22.71 cm.
TEST(Permeability, CapillaryHeightOfTheSeedsSand)
{
  EXPECT_NEAR(capillary_height(0.2e-3, 0.7), 0.2271, 1e-4);
}

// Terzaghi's capillary rise (permeability.h): with a = z0 = 0 the textbook
// t = (n h_c / k) [ln(h_c / (h_c - z)) - z / h_c]; for the seed's sand (h_c
// = 22.71 cm, n = 0.4, k = 1e-4 m/s) the front reaches h_c / 2 at 908.4 s
// (ln 2 - 1/2) = 175.45 s (hand calculation).  height_at inverts
// time_to_reach; the closed form solves n dz/dt = k (h_c - z) / (z + a)
// (a central difference of time_to_reach against it); the front stays
// below h_c and approaches it.
TEST(Permeability, TerzaghiCapillaryRiseClosedForm)
{
  const double                hc = capillary_height(0.2e-3, 0.7);
  const CapillaryRiseTerzaghi seed{hc, 1e-4, 0.4, 0.0, 0.0};
  EXPECT_NEAR(seed.time_to_reach(0.5 * hc),
              0.4 * hc / 1e-4 * (std::log(2.0) - 0.5),
              1e-9);
  EXPECT_NEAR(seed.time_to_reach(0.5 * hc), 175.45, 0.01);
  EXPECT_DOUBLE_EQ(seed.time_to_reach(0.0), 0.0);

  const CapillaryRiseTerzaghi box{0.031, 1e-3, 0.4, 0.008, 0.002};
  for (const double z : {0.003, 0.01, 0.02, 0.03})
    {
      EXPECT_NEAR(box.height_at(box.time_to_reach(z)), z, 1e-12) << z;
      const double dz = 1e-7;
      const double dzdt =
        2 * dz / (box.time_to_reach(z + dz) - box.time_to_reach(z - dz));
      EXPECT_NEAR(0.4 * dzdt / (1e-3 * (0.031 - z) / (z + 0.008)), 1.0, 1e-6)
        << z;
    }
  EXPECT_NEAR(box.height_at(0.0), 0.002, 1e-12);
  EXPECT_LT(box.height_at(1e4), 0.031);
  EXPECT_GT(box.height_at(1e4), 0.031 * (1 - 1e-6));
}

TEST(Permeability, CaseFileEntries)
{
  const seepfail::coupling::Case plain(write_case("plain.prm", ""));
  EXPECT_EQ(soil_of(plain.sph()).permeability_model,
            PermeabilityModel::constant);
  const seepfail::coupling::Case kc(
    write_case("kc.prm",
               "    set Permeability model = kozeny carman\n"
               "    set Permeability reference porosity = 0.35\n"));
  EXPECT_EQ(soil_of(kc.sph()).permeability_model,
            PermeabilityModel::kozeny_carman);
  EXPECT_DOUBLE_EQ(soil_of(kc.sph()).permeability_porosity, 0.35);
  const seepfail::coupling::Case th(
    write_case("theta.prm",
               "    set Permeability model = seed water content\n"));
  EXPECT_EQ(soil_of(th.sph()).permeability_model,
            PermeabilityModel::seed_water_content);

  try
    {
      seepfail::coupling::Case bad(
        write_case("bad.prm", "    set Permeability model = darcy\n"));
      ADD_FAILURE() << "an unknown model was accepted";
    }
  catch (const seepfail::coupling::CaseError &e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.prm"), std::string::npos) << m;
      EXPECT_NE(m.find("Permeability model"), std::string::npos) << m;
    }
}

// The solver's per-particle conductivity (what the drag reads): a
// saturated column at rest, n0 = 0.4.  Kozeny-Carman about n_ref = 0.35
// gives every soil particle k_ref (0.4^3/0.6^2) / (0.35^3/0.65^2) = 1.75187
// k_ref (its porosity is n0 while it has not deformed); the seed's k(theta)
// gives 1e-2 cm/s = 1e-4 m/s inside the saturated column (theta = n = 0.4)
// and 1e-5 cm/s in dry soil above the water.
TEST(Permeability, SolverParticlesCarryTheModelsConductivity)
{
  const auto column = [](const PermeabilityModel model, const double top) {
    CaseDescription c;
    c.dp                              = 0.005;
    c.gravity                         = {0, -9.81, 0};
    c.phases                          = {water(20.0), soil(1e-5)};
    c.phases[1].permeability_model    = model;
    c.phases[1].permeability_porosity = 0.35;
    add_tank_2d(c, 0.04, 0.2);
    FillRegion w;
    w.box = Box{{0, 0, 0}, {0.04, top, 0}};
    FillRegion s;
    s.phase = "soil";
    s.box   = Box{{0, 0, 0}, {0.04, 0.15, 0}};
    c.fills = {w, s};
    return Solver<2>(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  };
  {
    const auto  s = column(PermeabilityModel::kozeny_carman, 0.16);
    const auto &p = s.particles();
    long        n = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
      if (p.kind[a] == ParticleKind::fluid && p.phase[a] == 1)
        {
          EXPECT_NEAR(p.permeability[a] / 1e-5, 1.75187, 1e-4);
          ++n;
        }
    EXPECT_GT(n, 100);
  }
  {
    // Water up to 0.075 m, soil to 0.15 m: wet below, dry above.
    const auto  s   = column(PermeabilityModel::seed_water_content, 0.075);
    const auto &p   = s.particles();
    long        wet = 0, dry = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
      if (p.kind[a] == ParticleKind::fluid && p.phase[a] == 1)
        {
          const double y = p.x[a][1];
          if (y < 0.075 - 3 * 0.005 && y > 3 * 0.005 && p.x[a][0] > 0.01 &&
              p.x[a][0] < 0.03)
            {
              EXPECT_DOUBLE_EQ(p.permeability[a], 1e-4) << "y = " << y;
              ++wet;
            }
          if (y > 0.075 + 3 * 0.005)
            {
              EXPECT_DOUBLE_EQ(p.permeability[a], 1e-7) << "y = " << y;
              ++dry;
            }
        }
    EXPECT_GT(wet, 10);
    EXPECT_GT(dry, 10);
  }
}
