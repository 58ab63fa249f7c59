/**
 * @file crest_monitor.h
 * @brief The height of a dike's crest over time, from the soil particles:
 *        the residual height against overflow of the seed's dike
 *        experiments and analyses (P2 2.2, P2 Table 3.2.1, P4 Table 3.2.1).
 */
#ifndef SEEPFAIL_SPH_CREST_MONITOR_H
#define SEEPFAIL_SPH_CREST_MONITOR_H

#include <seepfail/sph/case_description.h>
#include <seepfail/sph/solver.h>

#include <string>
#include <vector>

namespace seepfail::sph
{
  /** @brief One evaluation of the CrestMonitor. */
  struct CrestSample
  {
    double time = 0; ///< [s]
    /** Highest soil surface over the footprint above the ground [m]: the
     *  crest that remains (the seed's residual height at the end). */
    double highest = 0;
    /** Mean soil surface over the crest's columns above the ground [m]. */
    double crest_mean = 0;
    /** Soil above the ground within the footprint as a fraction of the
     *  first sample's (by particle count) [-]. */
    double soil_fraction = 1;
    /** The surface height above the ground of every column of the
     *  footprint, left to right [m] (CrestMonitor::profile). */
    std::vector<double> surface;
  };

  /**
   * @brief Measures the soil surface of a dike column by column.
   *
   * The footprint is cut into columns one spacing dp wide along the first
   * axis (in 3D the other horizontal axis is lumped: a cross-section
   * measure).  A column's surface is found by walking up its soil
   * particles from the ground: the soil is contiguous while the gap to the
   * next particle up is at most 3 dp (a shear band dilates the lattice
   * columns past 2 dp), and the surface lies dp/2 above the
   * last contiguous particle.  Soil carried off as a suspension, or a
   * particle thrown up, does not count as height; soil that is eroded and
   * deposited beside the dike counts in its own column.
   */
  template <int dim>
  class CrestMonitor
  {
  public:
    /** @brief Take the first sample's soil count. */
    CrestMonitor(const CrestMonitorDescription &description,
                 const Solver<dim>             &solver);

    /** @brief Evaluate now. */
    CrestSample
    evaluate(const Solver<dim> &solver) const;

    /** @brief The surface height above the ground of every column of the
     *         footprint, left to right [m]. */
    std::vector<double>
    profile(const Solver<dim> &solver) const;

    /** @brief The first sample (the dike as built). */
    const CrestSample &
    initial() const
    {
      return first;
    }

    /** @brief CSV header of the samples. */
    static std::string
    csv_header();
    /** @brief One CSV row. */
    static std::string
    csv_row(const CrestSample &s);

  private:
    /** Number of soil particles above the ground in the footprint. */
    std::size_t
    soil_count(const Solver<dim> &solver) const;

    CrestMonitorDescription d;
    double                  dp     = 0;
    std::size_t             count0 = 0;
    CrestSample             first{};
  };
} // namespace seepfail::sph

#endif
