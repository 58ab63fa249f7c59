// The crest height of a dike from the soil particles (residual height).
#include <seepfail/sph/crest_monitor.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace seepfail::sph
{
  template <int dim>
  CrestMonitor<dim>::CrestMonitor(const CrestMonitorDescription &description,
                                  const Solver<dim>             &solver)
      : d(description)
      , dp(solver.parameters().dp)
  {
    count0 = soil_count(solver);
    first  = evaluate(solver);
  }

  template <int dim>
  std::size_t
  CrestMonitor<dim>::soil_count(const Solver<dim> &solver) const
  {
    const auto &p     = solver.particles();
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid &&
          solver.phases()[p.phase[i]].is_soil() &&
          p.x[i][0] >= d.footprint_lower && p.x[i][0] <= d.footprint_upper &&
          p.x[i][dim - 1] > d.ground_level)
        ++count;
    return count;
  }

  template <int dim>
  std::vector<double>
  CrestMonitor<dim>::profile(const Solver<dim> &solver) const
  {
    const auto       &p       = solver.particles();
    const std::size_t columns = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(
        std::ceil((d.footprint_upper - d.footprint_lower) / dp - 1e-9)));
    std::vector<std::vector<double>> heights(columns);
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (p.kind[i] != ParticleKind::fluid ||
            !solver.phases()[p.phase[i]].is_soil())
          continue;
        const double x = p.x[i][0];
        if (x < d.footprint_lower || x > d.footprint_upper)
          continue;
        const auto c =
          std::min(columns - 1,
                   static_cast<std::size_t>((x - d.footprint_lower) / dp));
        heights[c].push_back(p.x[i][dim - 1]);
      }
    std::vector<double> surface(columns, 0.0);
    for (std::size_t c = 0; c < columns; ++c)
      {
        auto &y = heights[c];
        std::sort(y.begin(), y.end());
        // Walk up from the ground: the first particle within a spacing of
        // it (the foundation's top row, or soil lying on it).
        double top   = d.ground_level - 0.5 * dp;
        bool   found = false;
        for (const double z : y)
          {
            if (z < d.ground_level - 1.5 * dp)
              continue;
            if (!found)
              {
                if (z > d.ground_level + 1.5 * dp)
                  break; // nothing on the ground: the column is empty
                found = true;
                top   = z;
                continue;
              }
            if (z - top > 3.0 * dp)
              break; // a gap: what lies above is not the dike's body
            top = z;
          }
        surface[c] =
          found ? std::max(0.0, top + 0.5 * dp - d.ground_level) : 0.0;
      }
    return surface;
  }

  template <int dim>
  CrestSample
  CrestMonitor<dim>::evaluate(const Solver<dim> &solver) const
  {
    CrestSample s;
    s.time               = solver.time();
    s.surface            = profile(solver);
    const auto  &surface = s.surface;
    double       sum     = 0;
    unsigned int n       = 0;
    for (std::size_t c = 0; c < surface.size(); ++c)
      {
        s.highest = std::max(s.highest, surface[c]);
        const double xc =
          d.footprint_lower + (static_cast<double>(c) + 0.5) * dp;
        if (xc >= d.crest_lower && xc <= d.crest_upper)
          {
            sum += surface[c];
            ++n;
          }
      }
    s.crest_mean = n > 0 ? sum / n : 0.0;
    s.soil_fraction =
      count0 > 0 ? static_cast<double>(soil_count(solver)) / count0 : 0.0;
    return s;
  }

  template <int dim>
  std::string
  CrestMonitor<dim>::csv_header()
  {
    return "time_s,highest_soil_surface_m,crest_mean_height_m,"
           "dike_soil_fraction";
  }

  template <int dim>
  std::string
  CrestMonitor<dim>::csv_row(const CrestSample &s)
  {
    std::ostringstream o;
    o.precision(9);
    o << s.time << "," << s.highest << "," << s.crest_mean << ","
      << s.soil_fraction;
    return o.str();
  }

  template class CrestMonitor<2>;
  template class CrestMonitor<3>;
} // namespace seepfail::sph
