// Retention and conductivity models against their closed forms.
#include <seepfail/fem/hydraulic_models.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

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

// The vectorised k_r, dk_r/dpsi, S_e and dS_e/dpsi (van_genuchten_batch.cc)
// against the closed forms evaluated in long double (van Genuchten 1980,
// eqs. 3 and 8; the slopes differentiated by hand, hydraulic_models.h),
// from psi = -1e-8 m to -10 m, for the box3d soil (alpha = 3.3 1/m, n =
// 4.1) and a fine one (alpha = 1 1/m, n = 1.5), with 13 heads per call so
// that both the vector body and the remainder are exercised, and the
// one-head functions (glibc's scalar exp/log, against its vector ones in
// the batch: a few ulp apart) within 1e-13 of the batch.  The earlier scalar
// form, 1 - T for (y/(1+y))^m, was off by up to 100 % in dk_r/dpsi at psi =
// -1e-8 m and 2.4e-9 in k_r (dry); measured here: within 7e-14 relative.
TEST(VanGenuchtenMualem, VectorisedClosedFormsMatchLongDouble)
{
  for (const auto &[alpha, n] : {std::pair{3.3, 4.1}, std::pair{1.0, 1.5}})
    {
      const VanGenuchtenMualem vg(alpha, n);
      const long double        m = 1.0L - 1.0L / n, L = 0.5L;
      std::vector<double>      psi;
      for (double e = -8; e <= 1.0001; e += 0.05)
        psi.push_back(-std::pow(10.0, e));
      psi.push_back(0.0);
      psi.push_back(0.3);
      double worst = 0;
      for (std::size_t start = 0; start < psi.size(); start += 13)
        {
          const unsigned int count =
            std::min<std::size_t>(13, psi.size() - start);
          std::vector<double> kr(count), dkr(count), se(count), dse(count);
          vg.relative_conductivities(&psi[start], kr.data(), dkr.data(), count);
          vg.effective_saturations(&psi[start], se.data(), dse.data(), count);
          for (unsigned int q = 0; q < count; ++q)
            {
              const double p = psi[start + q];
              double       k1, d1, s1, ds1;
              vg.relative_conductivity_and_slope(p, k1, d1);
              vg.effective_saturation_and_slope(p, s1, ds1);
              EXPECT_NEAR(k1, kr[q], 1e-13 * kr[q]) << p;
              EXPECT_NEAR(d1, dkr[q], 1e-13 * std::abs(dkr[q])) << p;
              EXPECT_NEAR(s1, se[q], 1e-13 * se[q]) << p;
              EXPECT_NEAR(ds1, dse[q], 1e-13 * std::abs(dse[q])) << p;
              if (p >= 0)
                {
                  EXPECT_EQ(kr[q], 1.0);
                  EXPECT_EQ(dkr[q], 0.0);
                  EXPECT_EQ(se[q], 1.0);
                  EXPECT_EQ(dse[q], 0.0);
                  continue;
                }
              const long double y  = std::pow((long double)alpha * -p, n);
              const long double S  = std::pow(1.0L + y, -m);
              const long double E  = std::pow(y / (1.0L + y), m);
              const long double T  = -std::expm1(m * std::log(y / (1.0L + y)));
              const long double K  = std::pow(S, L) * T * T;
              const long double dK = K * n * m * (-L * y - 2 * E / T) /
                                     ((long double)p * (1.0L + y));
              const long double dS =
                -m * n * S * y / ((long double)p * (1 + y));
              const auto rel = [](double a, long double b) {
                return double(std::abs((long double)a / b - 1.0L));
              };
              worst = std::max({worst, rel(se[q], S), rel(dse[q], dS)});
              if (K > min_relative_conductivity)
                worst = std::max({worst, rel(kr[q], K), rel(dkr[q], dK)});
              else
                {
                  EXPECT_EQ(kr[q], min_relative_conductivity) << p;
                  EXPECT_EQ(dkr[q], 0.0) << p;
                }
            }
        }
      std::cout << "alpha " << alpha << ", n " << n << ": worst relative error "
                << worst << "\n";
      EXPECT_LT(worst, 1e-13);
    }
}
