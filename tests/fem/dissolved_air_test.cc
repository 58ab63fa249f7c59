// Dissolved-oxygen and bubble relations of the seed's Part 1 against
// published numbers.
#include <seepfail/fem/dissolved_air.h>

#include <gtest/gtest.h>

#include <cmath>

namespace da = seepfail::fem::dissolved_air;

TEST(DissolvedAir, DoSaturationAt20CIsAbout9Point1)
{
  // DESIGN.md / seed P1 Eq. 2.2.1 with 0.2095 atm O2: about 9.1 mg/L;
  // APHA Standard Methods 4500-O (Benson & Krause 1984): 9.09 mg/L.
  EXPECT_NEAR(da::do_saturation(20.0), 9.09, 0.03);
}

TEST(DissolvedAir, DoSaturationFollowsBensonKrauseTable)
{
  // Benson & Krause (1984), as tabulated in APHA Standard Methods 4500-O,
  // fresh water at 1 atm: 0 degC 14.62, 10 degC 11.29, 30 degC 7.56 mg/L.
  EXPECT_NEAR(da::do_saturation(0.0), 14.62, 0.005 * 14.62);
  EXPECT_NEAR(da::do_saturation(10.0), 11.29, 0.005 * 11.29);
  EXPECT_NEAR(da::do_saturation(30.0), 7.56, 0.005 * 7.56);
}

TEST(DissolvedAir, DoSaturationScalesWithPressureAsHenrysLaw)
{
  // Henry's law (seed P1 Eq. 5.1.2): concentration proportional to the O2
  // partial pressure, 0.2095 (p - p_vap).
  const double pv    = da::water_vapour_pressure(20.0);
  const double ratio = da::do_saturation(20.0, 2 * da::atmosphere) /
                       da::do_saturation(20.0, da::atmosphere);
  // Linear up to the mole-fraction to mole-ratio conversion m/(1 - m),
  // with m ~ 5e-6: a relative deviation of order m.
  EXPECT_NEAR(ratio / ((2 * da::atmosphere - pv) / (da::atmosphere - pv)),
              1.0,
              2e-5);
}

TEST(DissolvedAir, IndexOfSupersaturationRoundTrips)
{
  // Seed P1 Eq. 2.2.2.
  const double sat = da::do_saturation(20.0);
  EXPECT_DOUBLE_EQ(da::index_of_supersaturation(sat, sat), 0.0);
  EXPECT_NEAR(da::index_of_supersaturation(1.1 * sat, sat), 10.0, 1e-12);
  EXPECT_NEAR(da::dissolved_oxygen_from_iss(-15.0, sat), 0.85 * sat, 1e-12);
  EXPECT_THROW(da::index_of_supersaturation(1.0, 0.0), std::invalid_argument);
}

TEST(DissolvedAir, YoungLaplaceExcessInAToyouraSandVoid)
{
  // Seed P1 Eq. 5.1.1 with the void diameter 0.25 D50 (Kamiya et al. 1996),
  // D50 = 0.2 mm: R = 25 um, S_t(20 degC) = 0.07274 N/m (IAPWS 1994),
  // 2 S_t / R = 5819 Pa.
  const double sigma = da::water_surface_tension(20.0);
  EXPECT_NEAR(sigma, 0.07274, 0.00005);
  const double r = da::void_diameter(0.2e-3) / 2.0;
  EXPECT_DOUBLE_EQ(r, 25e-6);
  const double pw = da::atmosphere;
  EXPECT_NEAR(da::bubble_pressure(pw, r, sigma) - pw, 2 * 0.07274 / 25e-6, 5.0);
  EXPECT_THROW(da::bubble_pressure(pw, 0.0, sigma), std::invalid_argument);
}

TEST(DissolvedAir, BoyleVolumeGrowsTowardsTheSurface)
{
  // A bubble rising from 0.3 m depth to the surface expands by
  // p(0.3 m)/p_atm = 1 + rho g 0.3 / p_atm = 1.0290 (20 degC).
  const double p_deep = da::hydrostatic_pressure(0.3);
  EXPECT_NEAR(p_deep / da::atmosphere,
              1.0 + 998.2 * 9.80665 * 0.3 / 101325,
              1e-5);
  EXPECT_NEAR(da::boyle_volume(1.0, p_deep, da::atmosphere),
              p_deep / da::atmosphere,
              1e-14);
  // pV = nRT: 1 L of gas at 1 atm and 0 degC is 1/22.414 mol.
  EXPECT_NEAR(da::ideal_gas_moles(1e-3, da::atmosphere, 273.15),
              1 / 22.414,
              1e-4);
  EXPECT_THROW(da::boyle_volume(1.0, 0.0, 1.0), std::invalid_argument);
}
