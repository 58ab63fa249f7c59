/**
 * @file permeability.h
 * @brief Hydraulic conductivity of an SPH soil particle from its state, and
 *        the capillary height of the seed's suction model.
 *
 * - Kozeny-Carman (Kozeny 1927; Carman 1939; e.g. Chapuis & Aubertin 2003,
 *   Can. Geotech. J. 40, 616-628, eq. 1): k proportional to
 *   n^3 / (1 - n)^2, scaled to the conductivity k_ref the case gives at a
 *   reference porosity n_ref, so that a loosening soil (n up) drains faster
 *   and a compacting one slower.
 * - The seed's unsaturated conductivity k(theta) (P3 eq. 2.8.2, fitted for
 *   its sand, D50 = 0.2 mm, e0 = 0.7), in cm/s: k = 1e-5 for theta <= 0.1,
 *   ln k = 0.6356 + 5.514 ln theta for 0.1 < theta < 0.4, k = 1e-2 for
 *   theta >= 0.4.  The text prints "ln(k) = 1.0e-5" for the first branch;
 *   the fit's values at theta = 0.1 (5.8e-6 cm/s) and 0.4 (1.2e-2 cm/s) show
 *   that k itself is meant.  As printed, k jumps at both ends (by a factor
 *   1.7 at 0.1 and 1.2 at 0.4: a saturated particle whose kernel sum puts
 *   theta just below n = 0.4 would drain 20 % faster).  Here the plateaus
 *   bound the fitted line, k = min(1e-2, max(1e-5, exp(...))) cm/s: the
 *   same as printed except in 0.1 < theta < 0.1105 and 0.3866 < theta < 0.4,
 *   where the line crosses the plateaus, and continuous.
 * - Capillary height h_c = 0.38 / (D sqrt(e)) in cm with D in cm (P3 eq.
 *   2.8.1 after Yamaguchi 1988; D = D50 in the seed).
 * - Terzaghi's kinetics of capillary rise in a soil column (Terzaghi 1943,
 *   Theoretical Soil Mechanics, chapter on capillary forces; Lu & Likos
 *   2004, Unsaturated Soil Mechanics, capillary rise kinetics), the closed
 *   form the SPH suction is checked
 *   against (tests/sph/capillary_rise_test.cc).
 */
#ifndef SEEPFAIL_SPH_PERMEABILITY_H
#define SEEPFAIL_SPH_PERMEABILITY_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace seepfail::sph
{
  /** @brief How a soil particle's hydraulic conductivity follows its state. */
  enum class PermeabilityModel : std::uint8_t
  {
    constant,          ///< the phase's k throughout
    kozeny_carman,     ///< k(n), Kozeny-Carman about (n_ref, k_ref)
    seed_water_content ///< k(theta) of P3 eq. 2.8.2 (unsaturated sand)
  };

  /** @brief The model of a case-file name ('constant', 'kozeny carman',
   *         'seed water content'); throws naming the allowed values. */
  inline PermeabilityModel
  permeability_model_from_string(const std::string &name)
  {
    if (name == "constant")
      return PermeabilityModel::constant;
    if (name == "kozeny carman")
      return PermeabilityModel::kozeny_carman;
    if (name == "seed water content")
      return PermeabilityModel::seed_water_content;
    throw std::invalid_argument("permeability model '" + name +
                                "' (allowed: constant, kozeny carman, seed "
                                "water content)");
  }

  /** @brief Kozeny-Carman conductivity [m/s] at porosity @p n, given
   *         @p k_ref [m/s] at porosity @p n_ref:
   *  \f$ k = k_{ref} \frac{n^3/(1-n)^2}{n_{ref}^3/(1-n_{ref})^2} \f$. */
  inline double
  kozeny_carman_conductivity(const double k_ref,
                             const double n_ref,
                             const double n)
  {
    const auto f = [](const double x) {
      return x * x * x / ((1.0 - x) * (1.0 - x));
    };
    return k_ref * f(n) / f(n_ref);
  }

  /** @brief The seed's unsaturated conductivity [m/s] at volumetric water
   *         content @p theta [-] (P3 eq. 2.8.2 bounded by its plateaus,
   *         its cm/s times 1e-2). */
  inline double
  seed_unsaturated_conductivity(const double theta)
  {
    double k_cm = 1.0e-5;
    if (theta > 0.1)
      k_cm =
        std::clamp(std::exp(0.6356 + 5.514 * std::log(theta)), 1.0e-5, 1.0e-2);
    return 1.0e-2 * k_cm;
  }

  /** @brief Capillary height [m] of a soil of mean grain size @p d50 [m]
   *         and void ratio @p e [-]: P3 eq. 2.8.1, h_c [cm] = 0.38 / (D
   *         [cm] sqrt(e)) (Yamaguchi 1988). */
  inline double
  capillary_height(const double d50, const double e)
  {
    const double d_cm = 100.0 * d50;
    return 1.0e-2 * 0.38 / (d_cm * std::sqrt(e));
  }

  /**
   * @brief Terzaghi's capillary rise in a soil column that stands in free
   *        water (Terzaghi 1943; Lu & Likos 2004).
   *
   * The pores below the wetting front are saturated, the water at the
   * front is at the capillary pressure \f$ -\rho_w g h_c \f$ and the free
   * water at zero, so Darcy's law over the wetted length gives
   * \f$ n\,dz/dt = k\,(h_c - z)/(z + a) \f$, with z the height of the
   * front above the free-water level and a the saturated length below that
   * level through which the water flows as well (a = 0: the column's foot
   * at the free-water surface, Terzaghi's case).  Integrated from z0:
   * \f[ t(z) = \frac{n}{k}\Big[(h_c + a)\ln\frac{h_c - z_0}{h_c - z}
   *     - (z - z_0)\Big], \f]
   * for a = z0 = 0 the textbook \f$ t = (n h_c/k)[\ln(h_c/(h_c - z)) -
   * z/h_c] \f$.  The front approaches h_c without reaching it.
   */
  struct CapillaryRiseTerzaghi
  {
    double capillary_height = 0; ///< h_c [m]
    double conductivity     = 0; ///< k of the wetted soil [m/s]
    double porosity         = 0; ///< n, the water content gained [-]
    double submerged_length = 0; ///< a [m]
    double initial_height   = 0; ///< z0 [m], below h_c

    /** @brief Time [s] for the front to rise from z0 to @p z (z0 <= z <
     *         h_c). */
    double
    time_to_reach(const double z) const
    {
      const double hc = capillary_height, a = submerged_length;
      const double z0 = initial_height;
      return porosity / conductivity *
             ((hc + a) * std::log((hc - z0) / (hc - z)) - (z - z0));
    }

    /** @brief Height [m] of the front above the free-water level at time
     *         @p t >= 0 (time_to_reach inverted by bisection: t(z) grows
     *         monotonically on [z0, h_c)). */
    double
    height_at(const double t) const
    {
      double lo = initial_height, hi = capillary_height;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * capillary_height; ++it)
        {
          const double mid                   = 0.5 * (lo + hi);
          (time_to_reach(mid) < t ? lo : hi) = mid;
        }
      return 0.5 * (lo + hi);
    }
  };
} // namespace seepfail::sph

#endif
