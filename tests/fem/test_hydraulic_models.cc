// Retention and conductivity models against their closed forms.
#include <seepfail/fem/hydraulic_models.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace seepfail::fem;

TEST(VanGenuchtenMualem, MatchesClosedFormAtOneMetreSuction)
{
  // alpha = 1 1/m, n = 2, m = 1/2: Se(-1) = 2^(-1/2);
  // k_r = Se^0.5 (1 - (1 - Se^2)^0.5)^2 (van Genuchten 1980, eq. 8)
  const VanGenuchtenMualem vg(1.0, 2.0);
  const double             se = 1 / std::sqrt(2.0);
  EXPECT_NEAR(vg.effective_saturation(-1.0), se, 1e-14);
  const double kr = std::sqrt(se) * std::pow(1 - std::sqrt(1 - se * se), 2);
  EXPECT_NEAR(vg.relative_conductivity(-1.0), kr, 1e-14);
  EXPECT_EQ(vg.effective_saturation(0.3), 1.0);
  EXPECT_EQ(vg.relative_conductivity(0.0), 1.0);
}

TEST(VanGenuchtenMualem, KeepsThePositiveFloorWhenDry)
{
  const VanGenuchtenMualem vg(3.35, 2.0);
  EXPECT_GE(vg.relative_conductivity(-1e4), min_relative_conductivity);
}

TEST(VanGenuchtenMualem, ClosedFormSlopesMatchCentralDifferences)
{
  // the Newton Jacobian's dk_r/dpsi and dS_e/dpsi (box3d soil: alpha = 3.3
  // 1/m, n = 4.1) against central differences of k_r and S_e, from wet to
  // dry (k_r from ~1 to ~3e-7)
  const VanGenuchtenMualem vg(3.3, 4.1);
  for (const double psi : {-0.01, -0.1, -0.3, -0.6, -1.0, -1.35})
    {
      double kr, dkr, se, dse;
      vg.relative_conductivity_and_slope(psi, kr, dkr);
      vg.effective_saturation_and_slope(psi, se, dse);
      const double h      = 1e-4 * std::abs(psi); // truncation ~1e-8 relative
      const double dkr_fd = (vg.relative_conductivity(psi + h) -
                             vg.relative_conductivity(psi - h)) /
                            (2 * h);
      const double dse_fd =
        (vg.effective_saturation(psi + h) - vg.effective_saturation(psi - h)) /
        (2 * h);
      EXPECT_NEAR(kr, vg.relative_conductivity(psi), 1e-15);
      EXPECT_NEAR(se, vg.effective_saturation(psi), 1e-15);
      EXPECT_GT(dkr, 0) << psi;
      EXPECT_NEAR(dkr, dkr_fd, 1e-5 * std::abs(dkr_fd)) << psi;
      EXPECT_NEAR(dse, dse_fd, 1e-5 * std::abs(dse_fd)) << psi;
    }
  double kr, dkr;
  vg.relative_conductivity_and_slope(0.2, kr, dkr);
  EXPECT_EQ(kr, 1.0);
  EXPECT_EQ(dkr, 0.0);
  // at the floor of k_r (psi = -3 m here) the slope is that of the floor
  vg.relative_conductivity_and_slope(-3.0, kr, dkr);
  EXPECT_EQ(kr, min_relative_conductivity);
  EXPECT_EQ(dkr, 0.0);
}

TEST(BrooksCorey, IsSaturatedAboveAirEntryAndFollowsPowerLaw)
{
  const BrooksCorey bc(0.2, 2.0);
  EXPECT_EQ(bc.effective_saturation(-0.1), 1.0);
  EXPECT_NEAR(bc.effective_saturation(-0.4), 0.25, 1e-14);
  EXPECT_NEAR(bc.relative_conductivity(-0.4), std::pow(0.25, 4.0), 1e-14);
}

TEST(SeedConductivity, ReproducesSeedEquation282)
{
  // seed P3 eq. 2.8.2: ln k = 0.6356 + 5.514 ln(theta), k in cm/s
  EXPECT_NEAR(SeedConductivity::seed_conductivity_cm_per_s(0.25),
              std::exp(0.6356 + 5.514 * std::log(0.25)),
              1e-15);
  EXPECT_EQ(SeedConductivity::seed_conductivity_cm_per_s(0.05), 1e-5);
  EXPECT_EQ(SeedConductivity::seed_conductivity_cm_per_s(0.45), 1e-2);
  const SeedConductivity s(3.0, 2.0, 0.05, 0.42);
  EXPECT_NEAR(s.relative_conductivity(0.0), 1.0, 1e-15);
}

TEST(TabulatedModel, InterpolatesThetaLinearlyAndKrLogLinearly)
{
  const TabulatedModel t({{{-1.0, 0.1, 1e-4}, {-0.5, 0.2, 1e-2}}}, 0.1, 0.4);
  EXPECT_NEAR(t.effective_saturation(-0.75), (0.15 - 0.1) / 0.3, 1e-14);
  EXPECT_NEAR(t.relative_conductivity(-0.75), 1e-3, 1e-15);
  EXPECT_EQ(t.relative_conductivity(0.1), 1.0);
  EXPECT_THROW(TabulatedModel({{{-1.0, 0.1, 1e-4}, {-2.0, 0.2, 1e-2}}},
                              0.1,
                              0.4),
               std::runtime_error);
}

TEST(Soil, MoistureCapacityMatchesAnalyticDerivative)
{
  Soil s;
  s.model   = std::make_shared<VanGenuchtenMualem>(1.0, 2.0);
  s.theta_r = 0.05;
  s.theta_s = 0.4;
  // dSe/dpsi = m n alpha (alpha|psi|)^(n-1) (1 + (alpha|psi|)^n)^(-m-1)
  const double psi = -0.7, x = 0.7;
  const double dse = 0.5 * 2 * x * std::pow(1 + x * x, -1.5);
  EXPECT_NEAR(s.moisture_capacity(psi), 0.35 * dse, 1e-8);
  // seed P1 eq. 2.5.1 with Toyoura sand G_s = 2.65, e = 0.65
  s.void_ratio = 0.65;
  EXPECT_NEAR(s.critical_gradient(), 1.65 / 1.65, 1e-15);
}
