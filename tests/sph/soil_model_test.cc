// The seed's elastic-perfectly plastic soil (P3 2.4.4-2.4.7) against
// closed-form elastic and limit-state values.
#include <seepfail/sph/soil_model.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using seepfail::sph::DruckerPragerSoil;
  using seepfail::sph::SoilParameters;
  using seepfail::sph::Tensor3;
  using seepfail::sph::YieldMatching;

  Tensor3
  isotropic(const double p)
  {
    return -p * Tensor3::Identity();
  }

  /** Plane-strain simple shear: v_x = gamma_dot * y. */
  Tensor3
  simple_shear(const double gamma_dot)
  {
    Tensor3 L = Tensor3::Zero();
    L(0, 1)   = gamma_dot;
    return L;
  }
} // namespace

TEST(DruckerPragerSoil, StiffnessFollowsTheSeedsPressureLaw)
{
  // P3 2.4.4 with the seed's E0 = 150 MPa at p0 = 100 kPa, m = 0.5.
  const DruckerPragerSoil soil{SoilParameters{}};
  EXPECT_DOUBLE_EQ(soil.youngs_modulus(100e3), 150e6);
  EXPECT_NEAR(soil.youngs_modulus(25e3), 75e6, 1e-6);
  EXPECT_NEAR(soil.shear_modulus(100e3), 150e6 / 2.6, 1e-6);
  EXPECT_NEAR(soil.bulk_modulus(100e3), 150e6 / 1.2, 1e-6);
  // Below p_min_stiffness the stiffness stays at its floor value.
  EXPECT_DOUBLE_EQ(soil.youngs_modulus(0.0), soil.youngs_modulus(1e3));
}

TEST(DruckerPragerSoil, SmallStrainIsHookean)
{
  const DruckerPragerSoil soil{SoilParameters{}};
  const double            p = 50e3, dt = 1e-5, rate = 1e-3;
  // Isotropic compression: dp = K d(eps_v), eps_v = 3 rate dt.
  Tensor3 s = isotropic(p);
  soil.update(s, -rate * Tensor3::Identity(), dt);
  EXPECT_NEAR(DruckerPragerSoil::pressure(s) - p,
              soil.bulk_modulus(p) * 3 * rate * dt,
              1e-9 * p);
  // Simple shear: d(tau_xy) = G gamma_dot dt (engineering shear strain).
  s = isotropic(p);
  soil.update(s, simple_shear(rate), dt);
  EXPECT_NEAR(s(0, 1), soil.shear_modulus(p) * rate * dt, 1e-9 * p);
  EXPECT_NEAR(DruckerPragerSoil::pressure(s), p, 1e-9 * p);
}

TEST(DruckerPragerSoil, JaumannRateKeepsInvariantsUnderRigidRotation)
{
  // A rigidly rotating body keeps its stress invariants (P3 2.4.7):
  // rotate a deviatoric state by 90 degrees in small steps.
  const DruckerPragerSoil soil{SoilParameters{}};
  Tensor3                 s = isotropic(80e3);
  s(0, 0) -= 20e3;
  s(1, 1) += 20e3;
  const double p0    = DruckerPragerSoil::pressure(s);
  const double q0    = DruckerPragerSoil::sqrt_j2(s);
  const double omega = 1.0, dt = 1e-5;
  Tensor3      L = Tensor3::Zero();
  L(0, 1)        = -omega;
  L(1, 0)        = omega;
  const int n    = static_cast<int>(M_PI / 2 / (omega * dt));
  for (int k = 0; k < n; ++k)
    soil.update(s, L, dt);
  EXPECT_NEAR(DruckerPragerSoil::pressure(s), p0, 1e-9 * p0);
  EXPECT_NEAR(DruckerPragerSoil::sqrt_j2(s), q0, 1e-3 * q0);
  // After a quarter turn the principal stresses have swapped axes.
  EXPECT_NEAR(s(0, 0), -60e3, 0.01 * 60e3);
  EXPECT_NEAR(s(1, 1), -100e3, 0.01 * 100e3);
}

TEST(DruckerPragerSoil, SimpleShearLimitIsSinPhiForZeroDilatancy)
{
  // Plane-strain simple shear of a non-dilatant Mohr-Coulomb soil from an
  // isotropic state: tau_xy / p -> sin(phi) (Davis 1968), tan(phi) = 0.5
  // (seed P3 2.4): sin(phi) = 0.4472.
  const DruckerPragerSoil soil{SoilParameters{}};
  Tensor3                 s = isotropic(40e3);
  for (int k = 0; k < 20000; ++k)
    soil.update(s, simple_shear(1e-2), 1e-4);
  const double p = DruckerPragerSoil::pressure(s);
  EXPECT_NEAR(p, 40e3, 1e-6 * 40e3); // zero dilatancy: p does not change
  EXPECT_NEAR(s(0, 1) / p, std::sin(std::atan(0.5)), 1e-3);
  EXPECT_LE(DruckerPragerSoil::sqrt_j2(s), soil.alpha() * p * (1 + 1e-12));
}

TEST(DruckerPragerSoil, ConeSlopesOfTheThreeMatchings)
{
  const double   phi = std::atan(0.5);
  SoilParameters sp;
  sp.matching = YieldMatching::plane_strain;
  EXPECT_NEAR(DruckerPragerSoil(sp).alpha(), std::sin(phi), 1e-15);
  sp.matching = YieldMatching::triaxial_compression;
  // q = M p with M = 6 sin(phi)/(3 - sin(phi)) and sqrt(J2) = q / sqrt(3).
  EXPECT_NEAR(DruckerPragerSoil(sp).alpha(),
              6 * std::sin(phi) / (3 - std::sin(phi)) / std::sqrt(3.0),
              1e-15);
  sp.matching = YieldMatching::seed_literal;
  EXPECT_DOUBLE_EQ(DruckerPragerSoil(sp).alpha(), 0.5);
}

TEST(DruckerPragerSoil, TensionIsCutOffAtTheApex)
{
  const DruckerPragerSoil soil{SoilParameters{}};
  Tensor3                 s = isotropic(1e3);
  // Stretch it: the mean stress would turn tensile.
  const auto r = soil.update(s, 1.0 * Tensor3::Identity(), 1e-3);
  EXPECT_TRUE(r.tension_cut);
  EXPECT_DOUBLE_EQ(s.norm(), 0.0);
}

TEST(DruckerPragerSoil, BadParametersAreNamed)
{
  SoilParameters sp;
  sp.nu = 0.5;
  try
    {
      DruckerPragerSoil soil(sp);
      FAIL();
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("Poisson"), std::string::npos);
    }
  EXPECT_THROW(seepfail::sph::yield_matching_from_string("cone"),
               std::invalid_argument);
}
