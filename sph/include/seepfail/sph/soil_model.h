/**
 * @file soil_model.h
 * @brief Elastic-perfectly plastic soil of the seed's SPH (P3 2.4.4-2.4.7):
 *        pressure-dependent stiffness, Jaumann stress rate, Drucker-Prager
 *        yield matched to Mohr-Coulomb, zero cohesion, zero dilatancy,
 *        tension cut-off.
 *
 * Sign convention: stress positive in tension (continuum mechanics); the
 * mean effective pressure is \f$ p = -\mathrm{tr}\,\sigma'/3 \f$ (positive
 * in compression).  The stress is always the full 3x3 tensor; a 2D (plane
 * strain) analysis passes a velocity gradient with zero third row and
 * column, and \f$ \sigma_{zz} \f$ evolves with it.
 */
#ifndef SEEPFAIL_SPH_SOIL_MODEL_H
#define SEEPFAIL_SPH_SOIL_MODEL_H

#include <Eigen/Core>

#include <string>

namespace seepfail::sph
{
  /** @brief Symmetric stress or strain-rate tensor [Pa, 1/s]. */
  using Tensor3 = Eigen::Matrix3d;

  /**
   * @brief How the Drucker-Prager cone \f$ \sqrt{J_2} \le \alpha\, p \f$ is
   *        fitted to Mohr-Coulomb \f$ \tau_f = \sigma'_n \tan\phi \f$.
   */
  enum class YieldMatching
  {
    /** Plane strain with zero dilatancy: at failure \f$ s_{zz} = 0 \f$, so
     *  \f$ \sqrt{J_2} = \tau_{max} \f$ and \f$ \alpha = \sin\phi \f$ (Davis
     *  1968); exact MC in plane strain for this flow rule (default). */
    plane_strain,
    /** Outer cone through the triaxial-compression meridian:
     *  \f$ \alpha = 2\sqrt3 \sin\phi / (3 - \sin\phi) \f$. */
    triaxial_compression,
    /** The seed's literal statement \f$ \tau_f = p \tan\phi \f$ read as
     *  \f$ \alpha = \tan\phi \f$ (P3 2.4). */
    seed_literal
  };

  /** @brief Parse "plane strain", "triaxial compression", "seed literal". */
  YieldMatching
  yield_matching_from_string(const std::string &name);

  /** @brief Parameters of DruckerPragerSoil (seed defaults, P3 2.4). */
  struct SoilParameters
  {
    /** @brief Young's modulus at the reference pressure [Pa]. */
    double E0 = 150e6;
    /** @brief Reference mean effective pressure [Pa]. */
    double p0 = 100e3;
    /** @brief Exponent of the pressure dependence [-]. */
    double m = 0.5;
    /** @brief Poisson's ratio [-]. */
    double nu = 0.3;
    /** @brief Tangent of the friction angle at failure [-]. */
    double tan_phi = 0.5;
    /** @brief Cone fitted to Mohr-Coulomb. */
    YieldMatching matching = YieldMatching::plane_strain;
    /**
     * @brief Lowest pressure used in the stiffness law [Pa]: the law
     *        \f$ E_0 (p/p_0)^m \f$ vanishes at p = 0, where a freshly
     *        deposited or boiling soil still has a small stiffness.
     */
    double p_min_stiffness = 1e3;

    /** @brief Throws std::invalid_argument naming the bad parameter. */
    void
    check() const;
  };

  /**
   * @brief Elastic-perfectly plastic Drucker-Prager soil, updated explicitly
   *        once per SPH step.
   *
   * Stiffness (P3 2.4.4-2.4.5): \f$ E = E_0 (p/p_0)^m \f$,
   * \f$ G = E / (2(1+\nu)) \f$, \f$ K = E / (3(1-2\nu)) \f$.  (The seed's
   * 2.4.5 prints \f$ E/(2(1-\nu)) \f$, the areal modulus of plane
   * *stress*; with plane-strain kinematics and the 3x3 stress the
   * three-dimensional K is the consistent one.)
   *
   * Jaumann rate (P3 2.4.7): \f$ \dot\sigma = 2G\dot e + K\,\mathrm{tr}(D)
   * I + \omega\sigma - \sigma\omega \f$, \f$ D = (L + L^T)/2 \f$,
   * \f$ \omega = (L - L^T)/2 \f$, \f$ L_{ij} = \partial v_i/\partial x_j \f$.
   *
   * Return: zero dilatancy means the plastic potential is \f$ \sqrt{J_2} \f$,
   * so a trial state outside the cone keeps its pressure and its deviator is
   * scaled back radially onto \f$ \sqrt{J_2} = \alpha p \f$.  Tension
   * cut-off: a cohesionless soil carries no mean tension; a trial state
   * with p < 0 returns to the apex (stress-free), as in Bui et al. (2008).
   */
  class DruckerPragerSoil
  {
  public:
    /** @brief Soil with parameters @p parameters (checked). */
    explicit DruckerPragerSoil(const SoilParameters &parameters);

    /** @brief Cone slope \f$ \alpha \f$ of \f$ \sqrt{J_2} \le \alpha p \f$. */
    double
    alpha() const
    {
      return cone_slope;
    }

    /** @brief Young's modulus at mean effective pressure @p p [Pa]. */
    double
    youngs_modulus(double p) const;

    /** @brief Shear modulus at @p p [Pa]. */
    double
    shear_modulus(double p) const;

    /** @brief Bulk modulus at @p p [Pa]. */
    double
    bulk_modulus(double p) const;

    /** @brief P-wave speed \f$ \sqrt{(K + 4G/3)/\rho} \f$ [m/s] (CFL). */
    double
    wave_speed(double p, double density) const;

    /** @brief Result of one stress update. */
    struct Update
    {
      /** True if the trial state was outside the cone (plastic). */
      bool plastic = false;
      /** True if the tension cut-off acted. */
      bool tension_cut = false;
    };

    /**
     * @brief Advance the effective stress @p stress [Pa] over @p dt [s]
     *        under velocity gradient @p L [1/s].
     */
    Update
    update(Tensor3 &stress, const Tensor3 &L, double dt) const;

    /** @brief Mean effective pressure \f$ -\mathrm{tr}\,\sigma/3 \f$ [Pa]. */
    static double
    pressure(const Tensor3 &stress)
    {
      return -stress.trace() / 3.0;
    }

    /** @brief \f$ \sqrt{J_2} \f$ of @p stress [Pa]. */
    static double
    sqrt_j2(const Tensor3 &stress);

    /** @brief Return @p stress onto the cone / apex (no elastic step). */
    Update
    return_to_yield_surface(Tensor3 &stress) const;

  private:
    /** G = E / (2 (1 + nu)) and K = E / (3 (1 - 2 nu)) of a given E. */
    double
    shear_of(const double E) const
    {
      return E / (2.0 * (1.0 + parameters.nu));
    }
    double
    bulk_of(const double E) const
    {
      return E / (3.0 * (1.0 - 2.0 * parameters.nu));
    }

    SoilParameters parameters;
    double         cone_slope;
  };
} // namespace seepfail::sph

#endif
