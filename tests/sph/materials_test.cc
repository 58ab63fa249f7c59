// Equations of state (P3 eqs. 2.4.1-2.4.3) and pair terms.
#include <seepfail/sph/materials.h>

#include <gtest/gtest.h>

using namespace seepfail::sph;

TEST(TaitWater, ReturnsBackgroundPressureAtRestDensityAndInvertsExactly)
{
  const TaitWater w{1000.0, 20.0, 7.0, 100.0};
  EXPECT_DOUBLE_EQ(w.pressure(1000.0), 100.0);
  // B = rho0 c0^2 / gamma (Monaghan 1994).
  EXPECT_DOUBLE_EQ(w.stiffness(), 1000.0 * 400.0 / 7.0);
  // 1 % compression: p = B (1.01^7 - 1).
  EXPECT_NEAR(w.pressure(1010.0) - 100.0,
              w.stiffness() * (std::pow(1.01, 7) - 1),
              1e-9);
  for (const double p : {-500.0, 0.0, 981.0, 1.0e4})
    EXPECT_NEAR(w.pressure(w.density(p)), p, 1e-9 * (1 + std::abs(p)));
}

TEST(GasLaw, HasStiffnessGammaTimesPressureAndInvertsExactly)
{
  // P3 eqs. 2.4.1-2.4.2: p - p0 = B (rho - rho0)/rho0, B = 1.403 p.
  const GasLaw a{1.207, 1.403, 1.0e5, 1.0e5};
  EXPECT_DOUBLE_EQ(a.pressure(1.207), 1.0e5);
  EXPECT_DOUBLE_EQ(a.stiffness(), 1.403e5);
  EXPECT_NEAR(a.pressure(1.207 * 1.01), 1.0e5 + 0.01 * 1.403e5, 1e-6);
  EXPECT_NEAR(a.density(a.pressure(1.3)), 1.3, 1e-12);
  // Speed of sound of air at 1 atm: sqrt(1.403e5 / 1.207) = 341 m/s.
  EXPECT_NEAR(a.sound_speed(), 340.9, 0.1);
}

TEST(PhaseProperties, DispatchesToTheNamedModel)
{
  PhaseProperties w;
  w.model = PhaseModel::tait_water;
  w.c0    = 15.0;
  EXPECT_DOUBLE_EQ(w.pressure(1000.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(w.sound_speed(), 15.0);
  PhaseProperties a;
  a.model              = PhaseModel::ideal_gas;
  a.rho0               = 1.207;
  a.gamma              = 1.403;
  a.reference_pressure = 1000.0;
  EXPECT_NEAR(a.sound_speed(), std::sqrt(1403.0 / 1.207), 1e-12);
  EXPECT_NEAR(a.density(a.pressure(1.25, 50.0), 50.0), 1.25, 1e-12);
}

TEST(ArtificialViscosityMonaghan1983, ActsOnlyOnApproachingPairs)
{
  const ArtificialViscosityMonaghan1983 av{0.1, 0.0};
  EXPECT_EQ(av.pi(+1.0, 1e-4, 0.01, 20.0, 1000.0), 0.0);
  // mu = h v.r/(r^2 + 0.01 h^2) (DESIGN.md erratum of P3 eq. 2.3.19).
  const double mu = 0.01 * -1e-3 / (1e-4 + 0.01 * 1e-4);
  EXPECT_NEAR(av.pi(-1e-3, 1e-4, 0.01, 20.0, 1000.0),
              -0.1 * 20.0 * mu / 1000.0,
              1e-15);
}
