/**
 * @file hydraulic_models.h
 * @brief Soil-water retention and relative-conductivity models of the
 *        Richards equation, and the hydraulic description of one soil.
 *
 * Sign convention: pressure head \f$\psi\f$ [m] is negative in the
 * unsaturated zone; \f$\psi \ge 0\f$ is saturated.
 */
#ifndef SEEPFAIL_FEM_HYDRAULIC_MODELS_H
#define SEEPFAIL_FEM_HYDRAULIC_MODELS_H

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace seepfail::fem
{
  /**
   * @brief Floor of k_r [-]: dry soil keeps this much conductivity so that
   *        the Picard matrix stays well conditioned (10^-9 of K_s carries
   *        no water that matters over any time of these analyses).
   */
  constexpr double min_relative_conductivity = 1e-9;

  /**
   * @brief A retention curve \f$S_e(\psi)\f$ and a relative conductivity
   *        \f$k_r(\psi)\f$, both dimensionless in [0, 1].
   */
  class HydraulicModel
  {
  public:
    virtual ~HydraulicModel() = default;

    /** @brief Effective saturation \f$S_e =
     * (\theta-\theta_r)/(\theta_s-\theta_r)\f$ at pressure head @p psi [m]. */
    virtual double
    effective_saturation(double psi) const = 0;

    /** @brief Relative conductivity \f$k_r\f$ at pressure head @p psi [m]. */
    virtual double
    relative_conductivity(double psi) const = 0;

    /**
     * @brief \f$k_r\f$ and \f$dk_r/d\psi\f$ [1/m] at @p psi [m] (the
     *        Newton Jacobian); by default a backward difference, so that
     *        the kink at \f$\psi = 0\f$ gives the unsaturated slope.
     */
    virtual void
    relative_conductivity_and_slope(double psi, double &kr, double &dkr) const;

    /**
     * @brief \f$k_r\f$ and \f$dk_r/d\psi\f$ at @p count heads at once
     *        (a cell's quadrature points, for the assembly); by default
     *        relative_conductivity_and_slope() head by head.
     */
    virtual void
    relative_conductivities(const double *psi,
                            double       *kr,
                            double       *dkr,
                            unsigned int  count) const;

    /** @brief \f$S_e\f$ and \f$dS_e/d\psi\f$ [1/m] at @p psi [m]; by
     *         default a central difference (one-sided at 0). */
    virtual void
    effective_saturation_and_slope(double psi, double &se, double &dse) const;

    /** @brief \f$S_e\f$ and \f$dS_e/d\psi\f$ at @p count heads at once
     *         (the nodes of the storage term); by default
     *         effective_saturation_and_slope() head by head. */
    virtual void
    effective_saturations(const double *psi,
                          double       *se,
                          double       *dse,
                          unsigned int  count) const;

    /** @brief Model name as written in the case file. */
    virtual std::string
    name() const = 0;
  };

  /**
   * @brief van Genuchten (1980) retention with Mualem (1976) conductivity:
   * \f$S_e = [1 + (\alpha|\psi|)^n]^{-m}\f$, \f$m = 1 - 1/n\f$,
   * \f$k_r = S_e^{L}\,[1 - (1 - S_e^{1/m})^m]^2\f$.
   */
  class VanGenuchtenMualem : public HydraulicModel
  {
  public:
    /**
     * @param alpha inverse air-entry head \f$\alpha\f$ [1/m]
     * @param n     pore-size index \f$n > 1\f$ [-]
     * @param L     pore connectivity (Mualem: 0.5) [-]
     */
    VanGenuchtenMualem(double alpha, double n, double L = 0.5);
    double
    effective_saturation(double psi) const override;
    double
    relative_conductivity(double psi) const override;
    /** @brief Closed form: with \f$y = (\alpha|\psi|)^n\f$,
     *  \f$dk_r/d\psi = k_r\,n m\,[-L y - 2E/T] / (\psi (1+y))\f$,
     *  \f$E = (y/(1+y))^m\f$, \f$T = 1 - E\f$ (differentiating the
     *  formula above); the formulae of relative_conductivities() for one
     *  head (glibc's scalar functions there, its vector ones for several
     *  heads: a few ulp apart). */
    void
    relative_conductivity_and_slope(double  psi,
                                    double &kr,
                                    double &dkr) const override;
    /** @brief The closed forms at @p count heads, vectorised
     *         (van_genuchten_batch.cc). */
    void
    relative_conductivities(const double *psi,
                            double       *kr,
                            double       *dkr,
                            unsigned int  count) const override;
    /** @brief Closed form: \f$dS_e/d\psi = -m n S_e y / (\psi (1+y))\f$;
     *  the formulae of effective_saturations() for one head. */
    void
    effective_saturation_and_slope(double  psi,
                                   double &se,
                                   double &dse) const override;
    /** @brief The closed forms at @p count heads, vectorised
     *         (van_genuchten_batch.cc). */
    void
    effective_saturations(const double *psi,
                          double       *se,
                          double       *dse,
                          unsigned int  count) const override;
    std::string
    name() const override
    {
      return "van genuchten";
    }

  private:
    double alpha, n, m, L;
  };

  /**
   * @brief Brooks and Corey (1964):
   * \f$S_e = (\psi_b/|\psi|)^\lambda\f$ for \f$|\psi| > \psi_b\f$, else 1;
   * \f$k_r = S_e^{(2 + 3\lambda)/\lambda}\f$ (Burdine).
   */
  class BrooksCorey : public HydraulicModel
  {
  public:
    /**
     * @param air_entry_head \f$\psi_b > 0\f$ [m]
     * @param lambda         pore-size distribution index [-]
     */
    BrooksCorey(double air_entry_head, double lambda);
    double
    effective_saturation(double psi) const override;
    double
    relative_conductivity(double psi) const override;
    std::string
    name() const override
    {
      return "brooks corey";
    }

  private:
    double psi_b, lambda;
  };

  /**
   * @brief The seed's conductivity curve (seed P3 eq. 2.8.2, read as in
   *        DESIGN.md §3) with a van Genuchten retention curve.
   *
   * \f$k = 10^{-5}\f$ cm/s for \f$\theta \le 0.1\f$;
   * \f$\ln k = 0.6356 + 5.514 \ln\theta\f$ for \f$0.1 < \theta < 0.4\f$;
   * \f$k = 10^{-2}\f$ cm/s for \f$\theta \ge 0.4\f$.  It is used here as a
   * relative curve \f$k_r = k(\theta)/k(\theta_s)\f$ scaled by the soil's
   * saturated conductivity, so that anisotropy and the case's K_s apply;
   * with \f$\theta_s \ge 0.4\f$ and K_s = 1e-4 m/s it gives the seed's
   * absolute values.
   */
  class SeedConductivity : public HydraulicModel
  {
  public:
    /**
     * @param alpha, n van Genuchten retention parameters [1/m], [-]
     * @param theta_r, theta_s residual and saturated water content [-]
     */
    SeedConductivity(double alpha, double n, double theta_r, double theta_s);
    double
    effective_saturation(double psi) const override;
    double
    relative_conductivity(double psi) const override;
    std::string
    name() const override
    {
      return "seed k theta";
    }
    /** @brief The seed's \f$k(\theta)\f$ [cm/s] (P3 eq. 2.8.2). */
    static double
    seed_conductivity_cm_per_s(double theta);

  private:
    VanGenuchtenMualem retention;
    double             theta_r, theta_s;
  };

  /**
   * @brief A tabulated curve: rows \f$(\psi_j, \theta_j, k_{r,j})\f$ sorted by
   *        \f$\psi\f$; \f$\theta\f$ is interpolated linearly, \f$k_r\f$
   *        log-linearly; outside the table the end values hold, and
   *        \f$\psi \ge 0\f$ is saturated.
   */
  class TabulatedModel : public HydraulicModel
  {
  public:
    /** @param rows (ψ [m], θ [-], k_r [-]) @param theta_r, theta_s [-] */
    TabulatedModel(std::vector<std::array<double, 3>> rows,
                   double                             theta_r,
                   double                             theta_s);
    double
    effective_saturation(double psi) const override;
    double
    relative_conductivity(double psi) const override;
    std::string
    name() const override
    {
      return "tabulated";
    }

  private:
    std::vector<std::array<double, 3>> rows;
    double                             theta_r, theta_s;
  };

  /**
   * @brief Hydraulic and index properties of one soil region.
   */
  struct Soil
  {
    std::string                     name;  ///< first physical-group name
    std::shared_ptr<HydraulicModel> model; ///< retention + conductivity
    /** @brief Saturated conductivity along the principal axes [m/s]. */
    std::array<double, 3> saturated_conductivity{{1e-5, 1e-5, 1e-5}};
    double anisotropy_angle = 0;   ///< rotation of the principal axes [rad], 2D
    double theta_r          = 0.0; ///< residual water content [-]
    double theta_s          = 0.4; ///< saturated water content [-]
    double specific_storage = 0.0; ///< \f$S_s\f$ [1/m]
    double porosity         = 0.4; ///< \f$n = e/(1+e)\f$ [-]
    double void_ratio       = 0.667; ///< \f$e\f$ [-]
    double specific_gravity = 2.65;  ///< \f$G_s\f$ [-]
    /** @brief Relative density \f$D_r = (e_{max} - e)/(e_{max} - e_{min})\f$
     *         [-] in 0..1 (the bubble model's generation rate, P1 3.3). */
    double relative_density = 0.5;

    /** @brief \f$\theta(\psi) = \theta_r + (\theta_s - \theta_r) S_e\f$ [-]. */
    double
    water_content(double psi) const
    {
      return theta_r + (theta_s - theta_r) * model->effective_saturation(psi);
    }
    /** @brief Specific moisture capacity \f$d\theta/d\psi\f$ [1/m]
     *         (central difference). */
    double
    moisture_capacity(double psi) const;
    /** @brief \f$\theta\f$ [-] and \f$C = d\theta/d\psi\f$ [1/m] from
     *         the model's slope (closed form for van Genuchten). */
    void
    water_content_and_capacity(double psi, double &theta, double &C) const
    {
      double se, dse;
      model->effective_saturation_and_slope(psi, se, dse);
      theta = theta_r + (theta_s - theta_r) * se;
      C     = (theta_s - theta_r) * dse;
    }
    /** @brief Degree of saturation \f$S_w = \theta/\theta_s\f$ [-]. */
    double
    saturation(double psi) const
    {
      return water_content(psi) / theta_s;
    }
    /** @brief Relative conductivity [-]. */
    double
    relative_conductivity(double psi) const
    {
      return model->relative_conductivity(psi);
    }
    /** @brief Critical gradient \f$i_{cr} = (G_s - 1)/(1 + e)\f$
     *         (seed P1 eq. 2.5.1) [-]. */
    double
    critical_gradient() const
    {
      return (specific_gravity - 1.0) / (1.0 + void_ratio);
    }
  };
} // namespace seepfail::fem

#endif
