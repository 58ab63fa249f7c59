/**
 * @file failure_monitor.h
 * @brief Seepage failure of the ground next to a sheet pile, detected from
 *        the motion of the soil (the seed's full-domain SPH run, P3 3.4.1).
 */
#ifndef SEEPFAIL_SPH_FAILURE_MONITOR_H
#define SEEPFAIL_SPH_FAILURE_MONITOR_H

#include <seepfail/sph/case_description.h>
#include <seepfail/sph/solver.h>

#include <fstream>
#include <string>
#include <vector>

namespace seepfail::sph
{
  /** @brief One evaluation of the FailureMonitor. */
  struct FailureSample
  {
    double time            = 0; ///< [s]
    double upstream_level  = 0; ///< reservoir level from the head table [m]
    double tailwater_level = 0; ///< measured downstream water level [m]
    double head_difference = 0; ///< Delta H = upstream - tailwater [m]
    double prism_velocity  = 0; ///< mean upward soil velocity, prism [m/s]
    double prism_uplift    = 0; ///< mean upward soil displacement, prism [m]
    double tip_speed       = 0; ///< largest soil speed near the pile tip [m/s]
    double max_soil_speed  = 0; ///< largest soil speed anywhere [m/s]
    /** Mean excess head h_a over the tailwater at the prism's base (the
     *  pore water within 0.6 dp of z = -D under the prism) [m]. */
    double prism_base_excess_head = 0;
    /** Terzaghi's FS = gamma' D / (gamma_w h_a) of the prism, with
     *  gamma' = (1 - n)(rho_s - rho_w) g of its soil now (Terzaghi 1943;
     *  the FEM's plain prism FS) [-]; infinity where h_a <= 0. */
    double prism_safety_factor = 0;
  };

  /**
   * @brief Watches a sheet-pile seepage run for the failure of the ground.
   *
   * Criterion: the soil that starts in Terzaghi's prism (D x D/2 next to the
   * pile on the downstream side; Terzaghi 1943, the seed's P1 2.4) has
   * risen on average by more than a threshold u_f.  Below the critical head
   * the ground is in equilibrium and the prism's mean displacement is
   * elastic, about sigma'/E D ~ 1e3 Pa / 1.5e6 Pa x 0.05 m ~ 0.03 mm (E0 =
   * 15 MPa at a mean pressure of 1 kPa); the soil next to the pile tip
   * jitters at a few mm/s (the SPH soil-wall contact), which averages out
   * in the displacement but not in the velocity.  Above the critical head
   * the prism is lifted by the unbalanced seepage force (i - i_cr) gamma_w
   * and rises without bound: u_f = 2 mm (D/25) is far above the elastic
   * heave and far below a boil.  The
   * water-level difference is the upstream reservoir level (the head table
   * of a pressure boundary) minus the measured tailwater level.
   */
  template <int dim>
  class FailureMonitor
  {
  public:
    /** @brief Remember where the prism's soil starts. */
    FailureMonitor(const FailureMonitorDescription &description,
                   const Solver<dim>               &solver);

    /** @brief Evaluate now; returns the sample and records the failure the
     *         first time the criterion holds. */
    FailureSample
    evaluate(const Solver<dim> &solver);

    /** @brief Whether the ground has failed. */
    bool
    failed() const
    {
      return has_failed;
    }
    /** @brief The sample at which the failure was detected. */
    const FailureSample &
    at_failure() const
    {
      return failure;
    }
    /** @brief Largest tip speed seen so far [m/s]. */
    double
    max_tip_speed() const
    {
      return tip_speed_max;
    }
    /** @brief CSV header of the samples. */
    static std::string
    csv_header();
    /** @brief One CSV row. */
    static std::string
    csv_row(const FailureSample &s);

  private:
    FailureMonitorDescription d;
    std::vector<double>       y0_of_id; ///< initial height by id (prism soil)
    std::vector<char>         in_prism; ///< by id
    bool                      has_failed = false;
    FailureSample             failure{};
    double                    tip_speed_max = 0;
  };
} // namespace seepfail::sph

#endif
