// Retention and conductivity models (see hydraulic_models.h for sources).
#include <seepfail/fem/hydraulic_models.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seepfail::fem
{
  VanGenuchtenMualem::VanGenuchtenMualem(double alpha, double n, double L)
      : alpha(alpha)
      , n(n)
      , m(1.0 - 1.0 / n)
      , L(L)
  {
    if (!(alpha > 0) || !(n > 1))
      throw std::runtime_error("van Genuchten needs alpha > 0 and n > 1");
  }

  void
  HydraulicModel::relative_conductivity_and_slope(double  psi,
                                                  double &kr,
                                                  double &dkr) const
  {
    const double h = 1e-6 * std::max(1.0, std::abs(psi));
    kr             = relative_conductivity(psi);
    dkr            = (kr - relative_conductivity(psi - h)) / h;
  }

  void
  HydraulicModel::relative_conductivities(const double      *psi,
                                          double            *kr,
                                          double            *dkr,
                                          const unsigned int count) const
  {
    for (unsigned int q = 0; q < count; ++q)
      relative_conductivity_and_slope(psi[q], kr[q], dkr[q]);
  }

  void
  HydraulicModel::effective_saturations(const double      *psi,
                                        double            *se,
                                        double            *dse,
                                        const unsigned int count) const
  {
    for (unsigned int q = 0; q < count; ++q)
      effective_saturation_and_slope(psi[q], se[q], dse[q]);
  }

  void
  HydraulicModel::effective_saturation_and_slope(double  psi,
                                                 double &se,
                                                 double &dse) const
  {
    se = effective_saturation(psi);
    if (psi >= 0)
      {
        dse = 0;
        return;
      }
    const double h = 1e-6 * std::max(1.0, std::abs(psi));
    const double b = std::min(psi + h, 0.0);
    dse            = (effective_saturation(b) - effective_saturation(psi - h)) /
          (b - (psi - h));
  }

  double
  VanGenuchtenMualem::effective_saturation(double psi) const
  {
    double se, dse;
    effective_saturations(&psi, &se, &dse, 1);
    return se;
  }

  double
  VanGenuchtenMualem::relative_conductivity(double psi) const
  {
    double kr, dkr;
    relative_conductivity_and_slope(psi, kr, dkr);
    return kr;
  }

  BrooksCorey::BrooksCorey(double air_entry_head, double lambda)
      : psi_b(air_entry_head)
      , lambda(lambda)
  {
    if (!(psi_b > 0) || !(lambda > 0))
      throw std::runtime_error(
        "Brooks-Corey needs an air-entry head > 0 and lambda > 0");
  }

  double
  BrooksCorey::effective_saturation(double psi) const
  {
    if (-psi <= psi_b)
      return 1.0;
    return std::pow(psi_b / -psi, lambda);
  }

  double
  BrooksCorey::relative_conductivity(double psi) const
  {
    return std::max(std::pow(effective_saturation(psi),
                             (2.0 + 3.0 * lambda) / lambda),
                    min_relative_conductivity);
  }

  SeedConductivity::SeedConductivity(double alpha,
                                     double n,
                                     double theta_r,
                                     double theta_s)
      : retention(alpha, n)
      , theta_r(theta_r)
      , theta_s(theta_s)
  {}

  double
  SeedConductivity::seed_conductivity_cm_per_s(double theta)
  {
    if (theta <= 0.1)
      return 1e-5;
    if (theta >= 0.4)
      return 1e-2;
    return std::exp(0.6356 + 5.514 * std::log(theta));
  }

  double
  SeedConductivity::effective_saturation(double psi) const
  {
    return retention.effective_saturation(psi);
  }

  double
  SeedConductivity::relative_conductivity(double psi) const
  {
    const double theta =
      theta_r + (theta_s - theta_r) * retention.effective_saturation(psi);
    return seed_conductivity_cm_per_s(theta) /
           seed_conductivity_cm_per_s(theta_s);
  }

  TabulatedModel::TabulatedModel(std::vector<std::array<double, 3>> rows_in,
                                 double                             theta_r,
                                 double                             theta_s)
      : rows(std::move(rows_in))
      , theta_r(theta_r)
      , theta_s(theta_s)
  {
    if (rows.size() < 2)
      throw std::runtime_error("a tabulated soil curve needs >= 2 rows");
    for (std::size_t j = 1; j < rows.size(); ++j)
      if (!(rows[j][0] > rows[j - 1][0]))
        throw std::runtime_error(
          "tabulated soil curve: pressure heads must increase strictly");
    for (const auto &r : rows)
      if (r[2] <= 0 || r[2] > 1 || r[1] < theta_r - 1e-12 ||
          r[1] > theta_s + 1e-12)
        throw std::runtime_error("tabulated soil curve: need theta_r <= "
                                 "theta <= theta_s and 0 < k_r <= 1");
  }

  namespace
  {
    // Index j with rows[j][0] <= psi < rows[j+1][0] and the weight of j+1.
    std::pair<std::size_t, double>
    locate(const std::vector<std::array<double, 3>> &rows, double psi)
    {
      if (psi <= rows.front()[0])
        return {0, 0.0};
      if (psi >= rows.back()[0])
        return {rows.size() - 2, 1.0};
      const auto it =
        std::upper_bound(rows.begin(),
                         rows.end(),
                         psi,
                         [](double p, const auto &r) { return p < r[0]; });
      const std::size_t j = (it - rows.begin()) - 1;
      return {j, (psi - rows[j][0]) / (rows[j + 1][0] - rows[j][0])};
    }
  } // namespace

  double
  TabulatedModel::effective_saturation(double psi) const
  {
    if (psi >= 0)
      return 1.0;
    const auto [j, w]  = locate(rows, psi);
    const double theta = (1 - w) * rows[j][1] + w * rows[j + 1][1];
    return std::clamp((theta - theta_r) / (theta_s - theta_r), 0.0, 1.0);
  }

  double
  TabulatedModel::relative_conductivity(double psi) const
  {
    if (psi >= 0)
      return 1.0;
    const auto [j, w] = locate(rows, psi);
    return std::exp((1 - w) * std::log(rows[j][2]) +
                    w * std::log(rows[j + 1][2]));
  }

  double
  Soil::moisture_capacity(double psi) const
  {
    if (psi >= 0)
      return 0.0;
    const double h = 1e-6 * std::max(1.0, std::abs(psi));
    const double b = std::min(psi + h, 0.0);
    return (water_content(b) - water_content(psi - h)) / (b - (psi - h));
  }
} // namespace seepfail::fem
