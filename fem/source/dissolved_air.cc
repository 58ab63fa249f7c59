#include <seepfail/fem/dissolved_air.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace seepfail::fem::dissolved_air
{
  namespace
  {
    void
    require(const bool ok, const std::string &what)
    {
      if (!ok)
        throw std::invalid_argument(what);
    }
  } // namespace

  double
  oxygen_mole_fraction_at_1atm(const double temperature_K)
  {
    require(temperature_K > 250 && temperature_K < 400,
            "water temperature " + std::to_string(temperature_K) +
              " K is outside 250-400 K");
    // Seed P1 Eq. 2.2.1 (constants for oxygen in water).
    constexpr double A = -66.735, B = 87.475, C = 24.453;
    const double     t = temperature_K / 100.0;
    return std::exp(A + B / t + C * std::log(t));
  }

  double
  water_vapour_pressure(const double temperature_C)
  {
    // Magnus-Tetens over water (Alduchov & Eskridge 1996).
    return 610.94 * std::exp(17.625 * temperature_C / (temperature_C + 243.04));
  }

  double
  water_density(const double temperature_C)
  {
    // Kell (1975), valid 0-100 degC to better than 0.01 %.
    const double t = temperature_C;
    return (999.83952 + 16.945176 * t - 7.9870401e-3 * t * t -
            46.170461e-6 * t * t * t + 105.56302e-9 * t * t * t * t -
            280.54253e-12 * t * t * t * t * t) /
           (1.0 + 16.879850e-3 * t);
  }

  double
  water_surface_tension(const double temperature_C)
  {
    // IAPWS (1994): sigma = B tau^mu (1 + b tau), tau = 1 - T/Tc.
    const double tau = 1.0 - kelvin(temperature_C) / 647.096;
    return 0.2358 * std::pow(tau, 1.256) * (1.0 - 0.625 * tau);
  }

  double
  oxygen_concentration_at_partial_pressure(const double p_O2,
                                           const double temperature_C)
  {
    require(p_O2 >= 0, "oxygen partial pressure must not be negative");
    // Henry's law: the mole fraction is proportional to the partial
    // pressure; Eq. 2.2.1 gives it at 1 atm of pure O2.
    const double m =
      oxygen_mole_fraction_at_1atm(kelvin(temperature_C)) * p_O2 / atmosphere;
    const double water_mol_per_L =
      water_density(temperature_C) / molar_mass_water / 1000.0;
    const double o2_mol_per_L = m / (1.0 - m) * water_mol_per_L;
    return o2_mol_per_L * molar_mass_oxygen * 1e6; // kg -> mg
  }

  double
  do_saturation(const double temperature_C, const double pressure)
  {
    const double p_O2 = oxygen_fraction_in_air *
                        (pressure - water_vapour_pressure(temperature_C));
    return oxygen_concentration_at_partial_pressure(p_O2, temperature_C);
  }

  double
  index_of_supersaturation(const double dissolved_oxygen_mg_per_L,
                           const double do_saturation_mg_per_L)
  {
    require(do_saturation_mg_per_L > 0, "DO saturation must be positive");
    // Seed P1 Eq. 2.2.2.
    return (dissolved_oxygen_mg_per_L - do_saturation_mg_per_L) /
           do_saturation_mg_per_L * 100.0;
  }

  double
  dissolved_oxygen_from_iss(const double iss_percent,
                            const double do_saturation_mg_per_L)
  {
    return do_saturation_mg_per_L * (1.0 + iss_percent / 100.0);
  }

  double
  bubble_pressure(const double water_pressure,
                  const double radius,
                  const double surface_tension)
  {
    require(radius > 0, "bubble radius must be positive");
    // Seed P1 Eq. 5.1.1.
    return water_pressure + 2.0 * surface_tension / radius;
  }

  double
  void_diameter(const double d50, const double fraction)
  {
    require(d50 > 0, "D50 must be positive");
    require(fraction > 0 && fraction < 1,
            "void diameter fraction of D50 must be in (0, 1)");
    return fraction * d50;
  }

  double
  boyle_volume(const double volume, const double p_old, const double p_new)
  {
    require(p_old > 0 && p_new > 0,
            "Boyle's law needs positive absolute pressures");
    return volume * p_old / p_new;
  }

  double
  ideal_gas_moles(const double volume,
                  const double pressure,
                  const double temperature_K)
  {
    return pressure * volume / (gas_constant * temperature_K);
  }

  double
  hydrostatic_pressure(const double depth, const double temperature_C)
  {
    return atmosphere + water_density(temperature_C) * 9.80665 * depth;
  }
} // namespace seepfail::fem::dissolved_air
