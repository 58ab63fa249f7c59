#include <seepfail/sph/soil_model.h>

#include <cmath>
#include <stdexcept>

namespace seepfail::sph
{
  YieldMatching
  yield_matching_from_string(const std::string &name)
  {
    if (name == "plane strain")
      return YieldMatching::plane_strain;
    if (name == "triaxial compression")
      return YieldMatching::triaxial_compression;
    if (name == "seed literal")
      return YieldMatching::seed_literal;
    throw std::invalid_argument("unknown yield matching '" + name +
                                "'; allowed: plane strain, triaxial "
                                "compression, seed literal");
  }

  void
  SoilParameters::check() const
  {
    if (!(E0 > 0))
      throw std::invalid_argument("soil: E0 must be positive [Pa]");
    if (!(p0 > 0))
      throw std::invalid_argument("soil: reference pressure p0 must be "
                                  "positive [Pa]");
    if (!(m >= 0 && m <= 1))
      throw std::invalid_argument("soil: stiffness exponent m must be in "
                                  "[0, 1]");
    if (!(nu > -1 && nu < 0.5))
      throw std::invalid_argument("soil: Poisson's ratio must be in "
                                  "(-1, 0.5)");
    if (!(tan_phi > 0))
      throw std::invalid_argument("soil: tan(phi) must be positive");
    if (!(p_min_stiffness > 0))
      throw std::invalid_argument("soil: minimum stiffness pressure must be "
                                  "positive [Pa]");
  }

  DruckerPragerSoil::DruckerPragerSoil(const SoilParameters &p)
      : parameters(p)
  {
    parameters.check();
    const double phi = std::atan(p.tan_phi);
    switch (p.matching)
      {
        case YieldMatching::plane_strain:
          cone_slope = std::sin(phi);
          break;
        case YieldMatching::triaxial_compression:
          cone_slope =
            2.0 * std::sqrt(3.0) * std::sin(phi) / (3.0 - std::sin(phi));
          break;
        case YieldMatching::seed_literal:
          cone_slope = p.tan_phi;
          break;
      }
  }

  double
  DruckerPragerSoil::youngs_modulus(const double p) const
  {
    // P3 2.4.4.
    const double pe = std::max(p, parameters.p_min_stiffness);
    const double x  = pe / parameters.p0;
    // m = 0.5 (the seed's default) and m = 0 without pow.
    if (parameters.m == 0.5)
      return parameters.E0 * std::sqrt(x);
    if (parameters.m == 0.0)
      return parameters.E0;
    return parameters.E0 * std::pow(x, parameters.m);
  }

  double
  DruckerPragerSoil::shear_modulus(const double p) const
  {
    return shear_of(youngs_modulus(p));
  }

  double
  DruckerPragerSoil::bulk_modulus(const double p) const
  {
    return bulk_of(youngs_modulus(p));
  }

  double
  DruckerPragerSoil::wave_speed(const double p, const double density) const
  {
    // P-wave modulus K + 4/3 G = E (1 - nu) / ((1 + nu)(1 - 2 nu)), with
    // E evaluated once.
    const double nu = parameters.nu;
    return std::sqrt(youngs_modulus(p) * (1.0 - nu) /
                     ((1.0 + nu) * (1.0 - 2.0 * nu) * density));
  }

  double
  DruckerPragerSoil::sqrt_j2(const Tensor3 &stress)
  {
    const Tensor3 s = stress - stress.trace() / 3.0 * Tensor3::Identity();
    return std::sqrt(0.5 * (s.array() * s.array()).sum());
  }

  DruckerPragerSoil::Update
  DruckerPragerSoil::return_to_yield_surface(Tensor3 &stress) const
  {
    Update       result;
    const double p = pressure(stress);
    if (p <= 0)
      {
        // Tension cut-off: a cohesionless soil returns to the apex.
        stress.setZero();
        result.tension_cut = true;
        result.plastic     = true;
        return result;
      }
    const double q     = sqrt_j2(stress);
    const double limit = cone_slope * p;
    if (q > limit)
      {
        // Zero dilatancy: keep p, scale the deviator radially.
        const Tensor3 s = stress + p * Tensor3::Identity();
        stress          = -p * Tensor3::Identity() + (limit / q) * s;
        result.plastic  = true;
      }
    return result;
  }

  DruckerPragerSoil::Update
  DruckerPragerSoil::update(Tensor3       &stress,
                            const Tensor3 &L,
                            const double   dt) const
  {
    const Tensor3 D = 0.5 * (L + L.transpose());
    const Tensor3 W = 0.5 * (L - L.transpose());
    const double  p = pressure(stress);
    // E evaluated once for both moduli.
    const double  E     = youngs_modulus(p);
    const double  G     = shear_of(E);
    const double  K     = bulk_of(E);
    const double  tr_D  = D.trace();
    const Tensor3 D_dev = D - tr_D / 3.0 * Tensor3::Identity();
    // Jaumann rate, P3 2.4.7: objective under rigid rotation.
    const Tensor3 rate = 2.0 * G * D_dev + K * tr_D * Tensor3::Identity() +
                         W * stress - stress * W;
    stress += dt * rate;
    return return_to_yield_surface(stress);
  }
} // namespace seepfail::sph
