// Seepage failure next to a sheet pile from the motion of the soil.
#include <seepfail/sph/drag.h>
#include <seepfail/sph/failure_monitor.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace seepfail::sph
{
  namespace
  {
    template <int dim>
    bool
    inside(const Box &b, const Vec<dim> &x)
    {
      for (int k = 0; k < dim; ++k)
        if (x[k] < b.lower[k] || x[k] > b.upper[k])
          return false;
      return true;
    }
  } // namespace

  template <int dim>
  FailureMonitor<dim>::FailureMonitor(const FailureMonitorDescription &desc,
                                      const Solver<dim>               &solver)
      : d(desc)
  {
    const auto &p = solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid ||
            !solver.phases()[p.phase[i]].is_soil() ||
            !inside<dim>(d.prism, p.x[i]))
          continue;
        const std::size_t id = p.id[i];
        if (id >= y0_of_id.size())
          {
            y0_of_id.resize(id + 1, 0.0);
            in_prism.resize(id + 1, 0);
          }
        y0_of_id[id] = p.x[i][dim - 1];
        in_prism[id] = 1;
      }
  }

  template <int dim>
  FailureSample
  FailureMonitor<dim>::evaluate(const Solver<dim> &solver)
  {
    const auto   &p   = solver.particles();
    const auto   &prm = solver.parameters();
    const double  g   = std::abs(prm.gravity[dim - 1]);
    FailureSample s;
    s.time = solver.time();
    if (d.head_boundary < prm.pressure_boundaries.size())
      {
        const auto &b = prm.pressure_boundaries[d.head_boundary];
        s.upstream_level =
          b.reference_level +
          (b.pressure_at(s.time) - prm.background_pressure) / (b.density * g);
      }
    double tail = 0, up = 0, vy = 0, uplift = 0;
    long   n = 0;
    // Terzaghi's prism from the SPH's own fields: the excess head at its
    // base and the buoyant unit weight of its soil.
    const double z_base = d.prism.lower[dim - 1];
    const double D      = d.prism.upper[dim - 1] - d.prism.lower[dim - 1];
    double       rho_w  = 1000.0;
    for (const auto &ph : solver.phases())
      if (ph.model == PhaseModel::tait_water)
        rho_w = ph.rho0;
    double head_sum = 0, gamma_sum = 0;
    long   n_head = 0, n_soil = 0;
    auto   under_prism = [&](const Vec<dim> &x) {
      for (int k = 0; k + 1 < dim; ++k)
        if (x[k] < d.prism.lower[k] || x[k] > d.prism.upper[k])
          return false;
      return std::abs(x[dim - 1] - z_base) <= 0.6 * prm.dp;
    };
    Vec<dim> tip;
    for (int k = 0; k < dim; ++k)
      tip[k] = d.tip[k];
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid)
          continue;
        const auto &ph = solver.phases()[p.phase[i]];
        if (!ph.is_soil())
          {
            // Levels from the water volume in the probe, not its highest
            // particle: a splash does not move them.
            if (ph.model == PhaseModel::tait_water)
              {
                if (inside<dim>(d.tailwater_probe, p.x[i]))
                  tail += 1;
                if (d.has_upstream_probe &&
                    inside<dim>(d.upstream_probe, p.x[i]))
                  up += 1;
                if (under_prism(p.x[i]))
                  {
                    head_sum +=
                      (p.p[i] - prm.background_pressure) / (rho_w * g) +
                      p.x[i][dim - 1];
                    ++n_head;
                  }
              }
            continue;
          }
        const double speed = p.v[i].norm();
        s.max_soil_speed   = std::max(s.max_soil_speed, speed);
        if ((p.x[i] - tip).norm() <= d.tip_radius)
          s.tip_speed = std::max(s.tip_speed, speed);
        const std::size_t id = p.id[i];
        if (id < in_prism.size() && in_prism[id])
          {
            vy += p.v[i][dim - 1];
            uplift += p.x[i][dim - 1] - y0_of_id[id];
            ++n;
            gamma_sum += (1.0 - p.porosity[i]) * (ph.rho0 - rho_w) * g;
            ++n_soil;
          }
      }
    // Level = probe bottom + particle count x dp^dim / horizontal area.
    const auto level = [&](const Box &b, const double count) {
      double cell = 1, area = 1;
      for (int k = 0; k < dim; ++k)
        cell *= prm.dp;
      for (int k = 0; k + 1 < dim; ++k)
        area *= b.upper[k] - b.lower[k];
      return b.lower[dim - 1] + count * cell / area;
    };
    s.tailwater_level = level(d.tailwater_probe, tail);
    if (d.has_upstream_probe)
      s.upstream_level = level(d.upstream_probe, up);
    s.head_difference = s.upstream_level - s.tailwater_level;
    if (n_head > 0)
      s.prism_base_excess_head = head_sum / n_head - s.tailwater_level;
    s.prism_safety_factor =
      s.prism_base_excess_head > 1e-6 && n_soil > 0
        ? (gamma_sum / n_soil) * D / (rho_w * g * s.prism_base_excess_head)
        : std::numeric_limits<double>::infinity();
    if (n > 0)
      {
        s.prism_velocity = vy / n;
        s.prism_uplift   = uplift / n;
      }
    tip_speed_max = std::max(tip_speed_max, s.tip_speed);
    if (!has_failed && s.prism_uplift > d.uplift_threshold)
      {
        has_failed = true;
        failure    = s;
      }
    return s;
  }

  template <int dim>
  std::string
  FailureMonitor<dim>::csv_header()
  {
    return "time_s,upstream_level_m,tailwater_level_m,delta_H_m,"
           "prism_velocity_m_per_s,prism_uplift_m,tip_speed_m_per_s,"
           "max_soil_speed_m_per_s,prism_base_excess_head_m,"
           "prism_safety_factor";
  }

  template <int dim>
  std::string
  FailureMonitor<dim>::csv_row(const FailureSample &s)
  {
    std::ostringstream o;
    o.precision(8);
    o << s.time << ',' << s.upstream_level << ',' << s.tailwater_level << ','
      << s.head_difference << ',' << s.prism_velocity << ',' << s.prism_uplift
      << ',' << s.tip_speed << ',' << s.max_soil_speed << ','
      << s.prism_base_excess_head << ',' << s.prism_safety_factor;
    return o.str();
  }

  template class FailureMonitor<2>;
  template class FailureMonitor<3>;
} // namespace seepfail::sph
