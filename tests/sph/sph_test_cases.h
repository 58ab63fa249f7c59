// Case descriptions shared by the SPH tests.
#ifndef SEEPFAIL_TESTS_SPH_TEST_CASES_H
#define SEEPFAIL_TESTS_SPH_TEST_CASES_H

#include <seepfail/sph/case_description.h>
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/solver.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace seepfail::sph::testing
{
  inline PhaseProperties
  water(double c0)
  {
    PhaseProperties p;
    p.name      = "water";
    p.model     = PhaseModel::tait_water;
    p.rho0      = 1000.0;
    p.c0        = c0;
    p.gamma     = 7.0;
    p.viscosity = 1.0e-3;
    return p;
  }

  inline PhaseProperties
  air(double reference_pressure)
  {
    PhaseProperties p;
    p.name               = "air";
    p.model              = PhaseModel::ideal_gas;
    p.rho0               = 1.207; // P3 3.2
    p.gamma              = 1.403; // P3 eq. 2.4.2
    p.reference_pressure = reference_pressure;
    p.viscosity          = 1.81e-5; // P3 3.2
    p.soil_drag_factor   = 0.0;     // no drag with a soil (materials.h)
    return p;
  }

  /** Soil of the seed (P3 2.4): n0 0.4, Drucker-Prager defaults; grain
   *  density G_s rho_w, hydraulic conductivity k [m/s]. */
  inline PhaseProperties
  soil(double k, double Gs = 2.65, double n0 = 0.4)
  {
    PhaseProperties p;
    p.name         = "soil";
    p.model        = PhaseModel::soil;
    p.rho0         = Gs * 1000.0;
    p.porosity     = n0;
    p.permeability = k;
    p.viscosity    = 0.0;
    return p;
  }

  /** Open tank [0, L] x [0, H] with walls of the needed layers. */
  inline void
  add_tank_2d(CaseDescription &c, double L, double H)
  {
    const double t = c.wall_layers * c.dp + 1e-9;
    c.domain       = Box{{0, 0, 0}, {L, H, 0}};
    c.wall_boxes.push_back(Box{{-t, -t, 0}, {L + t, 0, 0}});
    c.wall_boxes.push_back(Box{{-t, 0, 0}, {0, H + t, 0}});
    c.wall_boxes.push_back(Box{{L, 0, 0}, {L + t, H + t, 0}});
  }

  /** Martin & Moyce (1952) dam break: column a x 2a in a tank 5a long. */
  inline CaseDescription
  dam_break_2d(double a, double dp, double c0 = 22.0)
  {
    CaseDescription c;
    c.dim      = 2;
    c.dp       = dp;
    c.h_factor = 1.3;
    c.phases   = {water(c0)};
    add_tank_2d(c, 5.0 * a, 3.0 * a);
    FillRegion f;
    f.box = Box{{0, 0, 0}, {a, 2 * a, 0}};
    c.fills.push_back(f);
    // alpha = 0.1: the artificial viscosity of the benchmark code's standard
    // dam break.
    c.numerics.av_alpha = 0.1;
    return c;
  }

  /** Read the Martin & Moyce (1952) table (T, Z). */
  inline std::vector<std::pair<double, double>>
  martin_moyce()
  {
    std::ifstream in(std::string(SEEPFAIL_SHARED_DATA_DIR) +
                     "/martin_moyce_1952.csv");
    std::vector<std::pair<double, double>> data;
    std::string                            line;
    while (std::getline(in, line))
      {
        if (line.empty() || line[0] == '#' || line[0] == 'T')
          continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream s(line);
        double             T, Z;
        if (s >> T >> Z)
          data.emplace_back(T, Z);
      }
    return data;
  }

  /** A fresh empty folder under the build tree. */
  inline std::filesystem::path
  scratch_folder(const std::string &name)
  {
    const auto p =
      std::filesystem::temp_directory_path() / ("seepfail_sph_test_" + name);
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
  }

  /** Acoustic limit of compute_time_step (P3 eq. 2.6.2) from the state. */
  inline double
  acoustic_limit(const Solver<2> &s)
  {
    const auto &p   = s.particles();
    const auto &prm = s.parameters();
    double      dt  = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid)
          continue;
        const auto  &ph = s.phases()[p.phase[i]];
        const double c =
          ph.is_soil()
            ? DruckerPragerSoil(ph.soil).wave_speed(DruckerPragerSoil::pressure(
                                                      p.stress[i]),
                                                    p.rho[i])
            : ph.sound_speed();
        dt = std::min(dt, prm.cfl * p.h[i] / (c + p.v[i].norm()));
      }
    return dt;
  }
} // namespace seepfail::sph::testing

#endif
