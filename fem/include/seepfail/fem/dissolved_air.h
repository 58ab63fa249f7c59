/**
 * @file dissolved_air.h
 * @brief Dissolved oxygen and air-bubble physics of the seed's Part 1
 *        (Sakai 2009, ch. 2 and 5): DO saturation, the index of
 *        supersaturation, Henry's law, Young-Laplace, Boyle.
 *
 * These are the closed-form relations the slow air-bubble model of the FEM
 * side is built from.  All pressures are absolute unless the name says
 * "gauge"; SI units throughout except where a name carries another unit
 * (mg/L for DO, as the seed reports it).
 */
#ifndef SEEPFAIL_FEM_DISSOLVED_AIR_H
#define SEEPFAIL_FEM_DISSOLVED_AIR_H

namespace seepfail::fem::dissolved_air
{
  /** @brief Standard atmosphere [Pa]. */
  inline constexpr double atmosphere = 101325.0;
  /** @brief Universal gas constant [J/(mol K)]. */
  inline constexpr double gas_constant = 8.314462618;
  /** @brief Molar mass of O2 [kg/mol]. */
  inline constexpr double molar_mass_oxygen = 31.998e-3;
  /** @brief Molar mass of water [kg/mol]. */
  inline constexpr double molar_mass_water = 18.015e-3;
  /** @brief Volume fraction of O2 in dry air [-]. */
  inline constexpr double oxygen_fraction_in_air = 0.2095;

  /** @brief Kelvin from degrees Celsius. */
  constexpr double
  kelvin(const double celsius)
  {
    return celsius + 273.15;
  }

  /**
   * @brief Mole fraction of O2 dissolved in water in equilibrium with pure
   *        oxygen at 1 atm (seed P1 Eq. 2.2.1):
   *        \f$ \ln m = A + B/(T/100) + C \ln(T/100) \f$,
   *        A, B, C = -66.735, 87.475, 24.453 (oxygen in water).
   * @param temperature_K absolute temperature [K]
   */
  double
  oxygen_mole_fraction_at_1atm(double temperature_K);

  /**
   * @brief Saturation vapour pressure of water [Pa] (Magnus-Tetens form,
   *        Alduchov & Eskridge 1996; 0.1 % near 20 degC).
   */
  double
  water_vapour_pressure(double temperature_C);

  /** @brief Density of liquid water [kg/m^3] (Kell 1975 fit, 0-40 degC). */
  double
  water_density(double temperature_C);

  /**
   * @brief Surface tension of water against air [N/m] (IAPWS 1994,
   *        Vargaftik et al. 1983): 0.0728 N/m at 20 degC.
   */
  double
  water_surface_tension(double temperature_C);

  /**
   * @brief Henry's law for oxygen: dissolved mass concentration [mg/L] in
   *        equilibrium with an O2 partial pressure @p p_O2 [Pa]; the
   *        constant follows from Eq. 2.2.1 (Henry's law is linear in the
   *        partial pressure, seed P1 Eq. 5.1.2).
   */
  double
  oxygen_concentration_at_partial_pressure(double p_O2, double temperature_C);

  /**
   * @brief DO saturation [mg/L] of water under moist air at total pressure
   *        @p pressure [Pa] (Eq. 2.2.1 with the O2 partial pressure
   *        0.2095 (p - p_vap(T))): about 9.09 mg/L at 20 degC and 1 atm.
   */
  double
  do_saturation(double temperature_C, double pressure = atmosphere);

  /**
   * @brief Index of supersaturation I_ss [%] (seed P1 Eq. 2.2.2):
   *        \f$ I_{ss} = (DO - DO_{sat})/DO_{sat} \times 100 \f$.
   */
  double
  index_of_supersaturation(double dissolved_oxygen_mg_per_L,
                           double do_saturation_mg_per_L);

  /** @brief Inverse of index_of_supersaturation: DO [mg/L] from I_ss [%]. */
  double
  dissolved_oxygen_from_iss(double iss_percent, double do_saturation_mg_per_L);

  /**
   * @brief Gas pressure in a bubble of curvature radius @p radius [m] in
   *        water at pressure @p water_pressure [Pa] (Young-Laplace, seed P1
   *        Eq. 5.1.1): \f$ u_a = u_w + 2 S_t / R \f$.
   */
  double
  bubble_pressure(double water_pressure, double radius, double surface_tension);

  /**
   * @brief Void (pore-throat) diameter of a sand [m]: 20-30 % of D50
   *        (Kamiya et al. 1996, quoted in seed P1 2.4); @p fraction is that
   *        ratio (default 0.25).
   */
  double
  void_diameter(double d50, double fraction = 0.25);

  /**
   * @brief Boyle's law at constant temperature: volume at pressure
   *        @p p_new of a gas that fills @p volume at @p p_old (absolute
   *        pressures): \f$ V_2 = V_1 p_1 / p_2 \f$.
   */
  double
  boyle_volume(double volume, double p_old, double p_new);

  /**
   * @brief Moles of ideal gas in @p volume [m^3] at absolute pressure
   *        @p pressure [Pa] and temperature @p temperature_K.
   */
  double
  ideal_gas_moles(double volume, double pressure, double temperature_K);

  /**
   * @brief Absolute pore-water pressure [Pa] at @p depth [m] below a free
   *        water surface under the atmosphere (hydrostatic).
   */
  double
  hydrostatic_pressure(double depth, double temperature_C = 20.0);
} // namespace seepfail::fem::dissolved_air

#endif
