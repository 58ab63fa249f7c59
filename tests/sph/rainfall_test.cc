// Rainfall onto a free surface as an inflow of water particles (issue 5;
// solver.h, Rainfall; rainfall.cc).
//
// Set-up (2D, dp = 5 mm): a tank 0.2 m wide holding a pool 0.05 m deep at
// rest; rain of intensity I = 0.05 m/s (an extreme rate, so that rows come
// every 0.1 s) over the whole width, from t = 0 to 0.52 s, each row joining
// the surface (release height 0.1 m, above any level reached); the run goes
// on to 1.2 s.
//
// Closed forms: the rain fallen is rho I L T = 5.2 kg per metre, less than
// one row (rho dp L = 1 kg/m) of it still in the air as depth below dp:
// floor(I T / dp) = 5 rows of L / dp = 40 particles, 5.0 kg/m.  The mass of
// the water is the initial one plus that (the run's mass balance with the
// inflow).  A level pool of depth H = 0.05 m + rain volume / L has its
// centroid at H / 2 (time-averaged over the last 0.3 s).  Measured: 200
// particles, none rejected, centroid -0.54 % off H / 2 (the weakly
// compressible water is 0.2 % compressed at the floor; drops released at
// rest 2.5-5 cm above the pool instead left a foam, +10.6 %).

#include "sph_test_cases.h"

#include <seepfail/coupling/case_file.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  constexpr double L = 0.2, depth = 0.05, dp = 0.005, rho = 1000.0, g = 9.81;

  Solver<2>
  pool_with_rain(const double release_height, const double intensity)
  {
    CaseDescription c;
    c.dp      = dp;
    c.gravity = {0, -g, 0};
    c.phases  = {water(20.0)};
    add_tank_2d(c, L, 0.2);
    FillRegion w;
    w.box               = Box{{0, 0, 0}, {L, depth, 0}};
    c.fills             = {w};
    c.numerics.av_alpha = 0.1;
    auto        prm     = solver_parameters<2>(c);
    Rainfall<2> rain;
    rain.lower          = seepfail::sph::Vec<2>(0.0, 0.0);
    rain.upper          = seepfail::sph::Vec<2>(L, 0.0);
    rain.release_height = release_height;
    rain.intensity      = intensity;
    rain.end            = 0.52;
    prm.rainfalls       = {rain};
    return Solver<2>(prm, c.phases, build_particles<2>(c));
  }
} // namespace

TEST(Rainfall, ReleasedMassIsTheRainAndThePoolTakesIt)
{
  auto         s     = pool_with_rain(0.1, 0.05);
  const auto   start = s.diagnostics();
  const double m0    = start.phase_mass[0];
  // Centroid height of the water, averaged over the last 0.3 s.
  double y_sum = 0;
  long   y_n   = 0;
  s.advance_to(1.2, [&] {
    if (s.time() < 0.9)
      return;
    const auto &p  = s.particles();
    double      my = 0, m = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
      if (p.kind[a] == ParticleKind::fluid)
        {
          my += p.m[a] * p.x[a][1];
          m += p.m[a];
        }
    y_sum += my / m;
    ++y_n;
  });
  const auto   end  = s.diagnostics();
  const double row  = 40 * rho * dp * dp; // mass of one row [kg/m]
  const double rain = end.rain_mass + end.rain_rejected_mass;
  // Five rows fell; each particle either joined the water or was reported.
  EXPECT_NEAR(rain, 5 * row, 1e-9);
  EXPECT_LE(std::abs(rain - rho * 0.05 * L * 0.52), row);
  EXPECT_LE(end.rain_rejected_mass, 0.02 * rain);
  EXPECT_NEAR(double(end.phase_count[0] - start.phase_count[0]) * row / 40,
              end.rain_mass,
              1e-9);
  EXPECT_NEAR(end.inflow_mass[0], end.rain_mass, 1e-12);
  EXPECT_NEAR(end.phase_mass[0], m0 + end.inflow_mass[0], 1e-9 * m0);
  // A level pool of depth H = volume / L has its centroid at H / 2.
  const double H        = depth + end.rain_mass / (rho * L);
  const double centroid = y_sum / y_n;
  std::cout << "rain: " << end.phase_count[0] - start.phase_count[0]
            << " particles, " << end.rain_mass << " kg/m released, "
            << end.rain_rejected_mass << " kg/m rejected; centroid " << centroid
            << " m against H/2 = " << 0.5 * H << " m ("
            << 100 * (centroid / (0.5 * H) - 1) << " %), max speed "
            << end.max_speed << " m/s\n";
  EXPECT_NEAR(centroid / (0.5 * H), 1.0, 0.02);
}

// Rain released below the pool's surface finds every site taken: nothing
// is added and all of it is reported as rejected.
TEST(Rainfall, PondedSitesAreRejectedAndReported)
{
  auto       s     = pool_with_rain(0.5 * depth, 0.05);
  const auto start = s.diagnostics();
  s.advance_to(0.25);
  const auto end = s.diagnostics();
  EXPECT_EQ(end.phase_count[0], start.phase_count[0]);
  EXPECT_EQ(end.rain_mass, 0.0);
  EXPECT_NEAR(end.rain_rejected_mass, 2 * 40 * rho * dp * dp, 1e-9);
}

namespace
{
  std::filesystem::path
  rain_case(const std::string &name, const std::string &rain)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("seepfail_rain_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / name) << "set Analysis = sph\n"
                                 "subsection SPH\n"
                                 "  set Particle spacing = 0.005\n"
                                 "  set Domain = 0,0 ; 0.2,0.2\n"
                                 "  set Tank = 0,0 ; 0.2,0.2\n"
                                 "  set Fill boxes = water: 0,0 ; 0.2,0.05\n"
                                 "  set Rainfall = "
                              << rain << "\nend\n";
    return dir / name;
  }

  std::string
  error_of(const std::filesystem::path &file)
  {
    try
      {
        seepfail::coupling::Case c(file);
        seepfail::sph::validate(c.sph());
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

// The case-file entry: intensity in mm/h (180 000 mm/h = 0.05 m/s), the
// box's top as the release height, optional start and end; bad items are
// refused naming the entry.
TEST(Rainfall, CaseFileEntry)
{
  const seepfail::coupling::Case c(
    rain_case("rain.prm", "water: 0,0 ; 0.2,0.1 ; 180000 ; 0 ; 0.52"));
  ASSERT_EQ(c.sph().rainfalls.size(), 1u);
  const auto prm = solver_parameters<2>(c.sph());
  ASSERT_EQ(prm.rainfalls.size(), 1u);
  EXPECT_NEAR(prm.rainfalls[0].intensity, 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(prm.rainfalls[0].release_height, 0.1);
  EXPECT_DOUBLE_EQ(prm.rainfalls[0].end, 0.52);
  EXPECT_EQ(error_of(rain_case("ok.prm", "water: 0,0 ; 0.2,0.1 ; 50")), "");

  for (const auto &[item, what] :
       std::vector<std::pair<std::string, std::string>>{
         {"water: 0,0 ; 0.2,0.1", "expected"},
         {"water: 0,0 ; 0.2,0.3 ; 50", "not inside the domain"},
         {"water: 0,0 ; 0.2,0.1 ; -5", "positive"},
         {"water: 0,0 ; 0.2,0.1 ; 50 ; 2 ; 1", "end time"}})
    {
      const auto m = error_of(rain_case("bad.prm", item));
      EXPECT_NE(m.find("Rainfall"), std::string::npos) << item << ": " << m;
      EXPECT_NE(m.find(what), std::string::npos) << item << ": " << m;
    }
}
