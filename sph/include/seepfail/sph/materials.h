/**
 * @file materials.h
 * @brief Per-phase constitutive models (equations of state) and the pair
 *        terms of the momentum equation, one class per method.
 *
 * The hot loop of the solver reads these as plain values (no virtual call
 * per pair): a phase is described by a PhaseProperties record, and the
 * equation of state is chosen once per particle by a switch on its model.
 * The soil phase of a later issue adds a model here (stress instead of a
 * pressure) without changing the storage.
 */
#ifndef SEEPFAIL_SPH_MATERIALS_H
#define SEEPFAIL_SPH_MATERIALS_H

#include <seepfail/sph/permeability.h>
#include <seepfail/sph/soil_model.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace seepfail::sph
{
  /** @brief Constitutive model of a phase, chosen by name in the case file. */
  enum class PhaseModel : std::uint8_t
  {
    tait_water, ///< TaitWater, P3 eq. 2.4.3
    ideal_gas,  ///< GasLaw, P3 eqs. 2.4.1-2.4.2
    /** Soil skeleton on its own layer (P3 2.5, Fig. 2.5.1): effective
     *  stress from DruckerPragerSoil instead of an equation of state. */
    soil
  };

  /**
   * @brief Tait equation of state for weakly compressible water
   *        (P3 eq. 2.4.3, Monaghan 1994):
   * \f$ p = p_b + B\{(\rho/\rho_0)^{\gamma} - 1\},\
   *     B = \rho_0 c_0^2/\gamma \f$.
   * Units: Pa, kg/m^3, m/s.
   */
  struct TaitWater
  {
    double rho0;       ///< rest density [kg/m^3]
    double c0;         ///< artificial speed of sound [m/s]
    double gamma;      ///< exponent, 7 for water [-]
    double background; ///< background pressure p_b [Pa]

    /** @brief Stiffness B [Pa]. */
    double
    stiffness() const
    {
      return rho0 * c0 * c0 / gamma;
    }
    /** @brief Pressure [Pa] at density @p rho [kg/m^3]. */
    double
    pressure(const double rho) const
    {
      return background + stiffness() * (std::pow(rho / rho0, gamma) - 1.0);
    }
    /** @brief Density [kg/m^3] at pressure @p p [Pa] (inverse of pressure()).
     */
    double
    density(const double p) const
    {
      return rho0 * std::pow(1.0 + (p - background) / stiffness(), 1.0 / gamma);
    }
  };

  /**
   * @brief Linear gas law (P3 eqs. 2.4.1-2.4.2):
   * \f$ p - p_0 = B(\rho - \rho_0)/\rho_0,\ B = \gamma_{gas} p_0 \f$,
   * with the stiffness taken at the reference pressure \f$ p_0 \f$
   * (the seed's B = 1.403 p linearised about p0).  Units: Pa, kg/m^3.
   */
  struct GasLaw
  {
    double rho0;       ///< density at the reference pressure [kg/m^3]
    double gamma;      ///< polytropic exponent, 1.403 for air [-]
    double p0;         ///< reference (absolute) pressure [Pa]
    double background; ///< pressure level of the simulation at rho0 [Pa]

    /** @brief Stiffness B [Pa]. */
    double
    stiffness() const
    {
      return gamma * p0;
    }
    /** @brief Pressure [Pa] at density @p rho. */
    double
    pressure(const double rho) const
    {
      return background + stiffness() * (rho - rho0) / rho0;
    }
    /** @brief Density [kg/m^3] at pressure @p p. */
    double
    density(const double p) const
    {
      return rho0 * (1.0 + (p - background) / stiffness());
    }
    /** @brief Speed of sound \f$ \sqrt{B/\rho_0} \f$ [m/s]. */
    double
    sound_speed() const
    {
      return std::sqrt(stiffness() / rho0);
    }
  };

  /**
   * @brief Everything the pair loop needs to know about one phase.
   */
  struct PhaseProperties
  {
    std::string name  = "water"; ///< phase name used in the case file
    PhaseModel  model = PhaseModel::tait_water; ///< equation of state
    double      rho0  = 1000.0;                 ///< rest density [kg/m^3]
    double      c0    = 20.0;                   ///< speed of sound [m/s]
    double      gamma = 7.0;                    ///< EOS exponent [-]
    double      reference_pressure = 1.0e5;  ///< gas p0 [Pa] (ideal gas only)
    double      viscosity          = 1.0e-3; ///< dynamic viscosity mu [Pa s]
    double      cohesion           = 0.0;    ///< Nugent-Posch a [Pa m^6/kg^2]
    /** Tension of this phase's interface with the other fluid phases
     *  [N/m]; an interface carries the sum of its two phases' entries
     *  (surface_tension.cc).  0.0728 N/m for water against air at 20 C. */
    double surface_tension = 0.0;
    /** Pore fluids only: the drag of this phase with a soil skeleton as a
     *  multiple of the water's n^2 rho_w g / k (P3 eqs. 2.5.1-2.5.2).
     *  Darcy's law with the skeleton's intrinsic permeability
     *  kappa = k mu_w / (rho_w g) (Bear 1972, section 5.10) gives mu/mu_w
     *  for any fluid: about 0.018 for air flowing freely through the
     *  pores.  1 holds a bubble in the pores as the pore water is held:
     *  a bubble larger than the pore throats is trapped, its buoyancy
     *  across a diameter d, rho_w g d, being far below the capillary entry
     *  pressure 4 sigma / d_throat (Young-Laplace; for Toyoura sand,
     *  d_throat ~ 0.05 mm, 5.8 kPa against 0.2 kPa for d = 20 mm), and it
     *  moves with the skeleton it lifts (the seed's P1 4.2: the soil at
     *  the top and bottom of a bubble moves with it).  0: no drag. */
    double soil_drag_factor = 1.0;
    /** @name Soil phase only (model soil)
     *  For a soil phase rho0 is the grain density \f$ \rho_s = G_s\rho_w
     *  \f$; a soil particle carries the partial (dry bulk) density
     *  \f$ \bar\rho_s = (1-n)\rho_s \f$ of the mixture it represents. */
    ///@{
    SoilParameters soil{};                ///< skeleton (P3 2.4.4-2.4.7)
    double         porosity     = 0.4;    ///< initial porosity n0 [-] (P3 2.4)
    double         permeability = 8.5e-5; ///< hydraulic conductivity k [m/s]
    /** How k follows the particle's state (permeability.h); for
     *  Kozeny-Carman, @p permeability is k at porosity
     *  @p permeability_porosity (<= 0: at the initial porosity). */
    PermeabilityModel permeability_model    = PermeabilityModel::constant;
    double            permeability_porosity = -1.0; ///< n_ref [-]
    /** Suction (P3 2.8): the pore water at the edge of the wetted zone of
     *  this soil is at the capillary pressure -rho_w g h_c, h_c from P3 eq.
     *  2.8.1 (capillary_suction.cc); off: the water's surface in the soil is
     *  at zero pressure, as in free water. */
    bool   suction    = false;
    double grain_size = 0.2e-3; ///< mean grain size D = D50 of P3 2.8 [m]
    ///@}

    /** @brief Whether this phase is a soil skeleton. */
    bool
    is_soil() const
    {
      return model == PhaseModel::soil;
    }

    /** @brief Pressure [Pa] at density @p rho for background @p pb. */
    double
    pressure(const double rho, const double pb) const
    {
      if (model == PhaseModel::tait_water)
        return TaitWater{rho0, c0, gamma, pb}.pressure(rho);
      if (model == PhaseModel::soil)
        return pb; // the skeleton carries a stress, not a pressure
      return GasLaw{rho0, gamma, reference_pressure, pb}.pressure(rho);
    }
    /** @brief Density [kg/m^3] at pressure @p p for background @p pb. */
    double
    density(const double p, const double pb) const
    {
      if (model == PhaseModel::tait_water)
        return TaitWater{rho0, c0, gamma, pb}.density(p);
      if (model == PhaseModel::soil)
        return (1.0 - porosity) * rho0; // partial density at n0
      return GasLaw{rho0, gamma, reference_pressure, pb}.density(p);
    }
    /** @brief Reference speed of sound [m/s] used in the CFL limit and the
     *         artificial viscosity. */
    double
    sound_speed() const
    {
      if (model == PhaseModel::tait_water)
        return c0;
      if (model == PhaseModel::soil)
        // P-wave speed at the reference pressure; the solver uses the
        // particle's own (pressure-dependent) speed.
        return DruckerPragerSoil(soil).wave_speed(soil.p0,
                                                  (1.0 - porosity) * rho0);
      return GasLaw{rho0, gamma, reference_pressure, 0.0}.sound_speed();
    }
  };

  /**
   * @brief Laminar viscosity of Morris, Fox & Zhu (1997), the viscous term
   *        of P3 eq. 2.3.16:
   * \f$ \sum_j m_j (\mu_i+\mu_j) \mathbf{v}_{ij}
   *     \mathbf{r}_{ij}\cdot\nabla_i W_{ij} /
   *     (\rho_i\rho_j (r_{ij}^2 + 0.01 h^2)) \f$ [m/s^2].
   */
  struct ViscosityMorris1997
  {
    /** @brief Scalar factor multiplying v_ij (already divided by rho_i). */
    static double
    factor(const double m_j,
           const double mu_sum,
           const double rho_i,
           const double rho_j,
           const double r_dot_grad,
           const double r2,
           const double h2)
    {
      return m_j * mu_sum * r_dot_grad / (rho_i * rho_j * (r2 + 0.01 * h2));
    }
  };

  /**
   * @brief Artificial viscosity of Monaghan & Gingold (1983), P3 eqs.
   *        2.3.18-2.3.19 with the DESIGN.md erratum:
   * \f$ \Pi_{ij} = (-\alpha \bar c_{ij}\mu_{ij} +
   * \beta\mu_{ij}^2)/\bar\rho_{ij} \f$ for \f$
   * \mathbf{v}_{ij}\cdot\mathbf{r}_{ij} < 0 \f$, \f$ \mu_{ij} =
   * h\,\mathbf{v}_{ij}\cdot\mathbf{r}_{ij}/(r_{ij}^2+\varepsilon
   *     h^2),\ \varepsilon = 0.01 \f$.  \f$ \Pi \f$ in m^5/(kg s^2).
   */
  struct ArtificialViscosityMonaghan1983
  {
    double alpha = 0.02; ///< linear coefficient [-]
    double beta  = 0.0;  ///< quadratic coefficient [-]

    /** @brief \f$ \Pi_{ij} \f$; zero for separating pairs. */
    double
    pi(const double v_dot_r,
       const double r2,
       const double h,
       const double c_mean,
       const double rho_mean) const
    {
      if (v_dot_r >= 0.0)
        return 0.0;
      const double mu = h * v_dot_r / (r2 + 0.01 * h * h);
      return (-alpha * c_mean * mu + beta * mu * mu) / rho_mean;
    }
  };

  /**
   * @brief Cohesion force of Nugent & Posch (2000), P3 eq. 3.2.1: the van
   *        der Waals term \f$ -a\rho^2 \f$ added to the pressure gives
   *        \f$ (d\mathbf{v}_i/dt)_a = 2a \sum_j m_j \nabla_i W_{ij} \f$
   *        between particles of the same phase (a in Pa m^6/kg^2), an
   *        attraction that acts only where the neighbourhood is incomplete:
   *        at interfaces and free surfaces.  It has the form of the
   *        pressure term at a uniform pressure \f$ a\rho^2 \f$, which the
   *        fluid builds, so the two cancel and no surface tension results
   *        (surface_tension.cc, which gives one as a surface stress).
   */
  struct SurfaceTensionNugentPosch2000
  {
    /** @brief Scalar factor multiplying \f$ \nabla_i W_{ij} \f$ [m^5/s^2]. */
    static double
    factor(const double a, const double m_j)
    {
      return 2.0 * a * m_j;
    }
  };

  /**
   * @brief XSPH velocity correction (P3 eq. 2.9.2, Monaghan 1989):
   * \f$ \mathbf{v}_i = \mathbf{v}'_i - \varepsilon \sum_j
   *     (m_j/\bar\rho_{ij}) \mathbf{v}'_{ij} W_{ij} \f$ (the seed prints
   *     the sum without \f$ \bar\rho_{ij} \f$, needed for the units);
   *     used to move the particles, not in the momentum.
   */
  struct XsphMonaghan1989
  {
    /** @brief Scalar factor multiplying v_ij [-]. */
    static double
    factor(const double epsilon,
           const double m_j,
           const double rho_mean,
           const double w)
    {
      return -epsilon * m_j * w / rho_mean;
    }
  };
} // namespace seepfail::sph

#endif
