/**
 * @file holding_test.h
 * @brief The seed's holding test (P1 2.1, Table 2.1.2) evaluated the way the
 *        seed evaluates it (P1 2.5, 4.5): the D x D square downstream of the
 *        sheet pile, its void ratio from the bubble volume, the critical
 *        gradient \f$ i_{cr} = (G_s - 1)/(1+e) \f$ and the gradient
 *        \f$ i = \Delta H / L \f$ over the seepage length L, so that
 *        \f$ FS = i_{cr}/i \f$ evolves over the hours of the test.
 *
 * Seepage length (P1 4.5, Fig. 4.5.2): parallel to the pile on both sides
 * and a semicircle of radius W = D/2 under its tip,
 * \f$ L_0 = 2D + \pi W \f$.  The heave of the downstream ground lengthens
 * it (the gradient first falls, P1 4.5); escaping gas shears and loosens
 * the ground it passes (P1 4.3, 5.2) and shortens the effective length,
 * \f$ L = L_0 + s - L_d (1 - e^{-V_{esc}/V_d}) \f$, with s the heave,
 * \f$ V_{esc} \f$ the escaped gas volume (at 1 atm) per unit plan area,
 * \f$ L_d \f$ the depth of the loosened zone and \f$ V_d \f$ a
 * calibrated volume.
 *
 * Calibration (stated, not hidden): the transfer rate, density factor and
 * agitation tension of AirBubbleParameters and L_d, V_d here were fitted by
 * hand on all eight holding tests of P1 Table 2.1.2 (no case held out), with
 * the DO states read as I_ss = +8 % (supersaturation), 0 % (saturated) and
 * -8 % (unsaturated) -- the seed gives 5-10 % for its supersaturated
 * inflow (P1 3.3) and no number for the others.
 *
 * Failure criterion: the ground fails when FS reaches the value it has at
 * the critical head of the monotonic raising test (same evaluation, no
 * bubbles), \f$ FS_{cr} = i_{cr,0} L_0 / \Delta H_{cr} \f$, so a ground
 * without bubbles fails exactly at \f$ \Delta H_{cr} \f$ (P1 Table 2.1.1).
 */
#ifndef SEEPFAIL_FEM_HOLDING_TEST_H
#define SEEPFAIL_FEM_HOLDING_TEST_H

#include <seepfail/fem/air_bubble_model.h>

#include <string>
#include <vector>

namespace seepfail::fem
{
  /** @brief Ground and apparatus of a sheet-pile holding test. */
  struct SheetPileGround
  {
    /** @brief Penetration depth of the sheet pile D [m]. */
    double penetration = 0.05;
    /** @brief Relative density D_r [-]. */
    double relative_density = 0.14;
    /** @brief Largest and smallest void ratio (Toyoura sand) [-]. */
    double e_max = 0.97, e_min = 0.60;
    /** @brief Critical head of the monotonic raising test [m]. */
    double critical_head = 0.142;
    /** @brief Water depth above the downstream ground [m]. */
    double downstream_water_depth = 0.0;
    /** @brief Layers the D x D square is divided into. */
    unsigned int n_layers = 10;
    /** @brief Depth of the zone loosened by escaping gas over D,
     *         L_d / D [-] (calibrated; the seed saw deformation widths of
     *         D/2 to D, P1 6.2). */
    double loosened_depth_fraction = 0.7;
    /** @brief Escaped gas per unit area for 63 % loosening, V_d [m]
     *         (calibrated). */
    double loosening_volume = 1e-3;

    /** @brief Void ratio from the relative density, e_max - D_r (e_max -
     *         e_min) (DESIGN; P1 2.1). */
    double
    void_ratio() const
    {
      return e_max - relative_density * (e_max - e_min);
    }
  };

  /** @brief One output time of a holding test. */
  struct HoldingTestState
  {
    double time_h;         ///< holding time [h]
    double air_volume;     ///< gas in the D x D square [m^3 per m width]
    double void_ratio;     ///< mean void ratio of the square [-]
    double i_cr;           ///< critical gradient [-]
    double i;              ///< gradient Delta H / L [-]
    double safety_factor;  ///< i_cr / i [-]
    double seepage_length; ///< L [m]
    double heave;          ///< ground-surface heave of the square [m]
  };

  /** @brief Outcome of a holding test. */
  struct HoldingTestResult
  {
    bool                          failed         = false;
    double                        failure_time_h = 0; ///< if failed
    double                        fs_critical    = 0; ///< FS_cr
    std::vector<HoldingTestState> history;
    /** Gas generated, stored, escaped over the test [mol per m width]. */
    double generated = 0, stored = 0, escaped = 0;
    /**
     * Re-raising test after the holding time (P1 2.1): the head at which
     * the degraded ground fails, over the monotonic critical head [-].
     */
    double reraise_ratio = 1.0;
  };

  /**
   * @brief Hold @p head [m] for @p duration_s [s]; state every
   *        @p output_interval_s [s]; stop at failure.
   */
  HoldingTestResult
  run_holding_test(const SheetPileGround     &ground,
                   const AirBubbleParameters &bubbles,
                   double                     head,
                   double                     duration_s,
                   double                     output_interval_s = 900.0);

  /** @brief One row of the seed's Table 2.1.2 (P1). */
  struct SeedHoldingCase
  {
    std::string name;      ///< L-1 ... D-4
    bool        dense;     ///< dense (D_r 81 %) or loose (14 %)
    double      head;      ///< held Delta H [m]
    std::string do_state;  ///< supersaturation, saturated, unsaturated
    bool        failed;    ///< observed
    double      failure_h; ///< observed holding time to failure [h]
  };

  /** @brief The eight holding tests of P1 Table 2.1.2. */
  std::vector<SeedHoldingCase>
  seed_holding_cases();

  /**
   * @brief I_ss [%] this project reads for a DO state of the seed:
   *        "supersaturation" +8, "saturated" 0, "unsaturated" -8.
   * @throws std::invalid_argument for another name.
   */
  double
  iss_of_do_state(const std::string &do_state);

  /**
   * @brief Run one case of Table 2.1.2 with the seed's ground (Toyoura
   *        sand, D = 50 mm, D_r = 14 % / 81 %, Delta H_cr = 142 / 194 mm,
   *        P1 Table 2.1.1) and @p bubbles (its I_ss replaced by the case's)
   *        for @p duration_s (the seed held up to 114 h).
   */
  HoldingTestResult
  run_seed_holding_case(const SeedHoldingCase &c,
                        AirBubbleParameters    bubbles,
                        double                 duration_s = 114 * 3600.0);
} // namespace seepfail::fem

#endif
