// Rainfall onto a free surface as an inflow of water particles (solver.h,
// Rainfall).  Mass balance: every released particle's mass enters
// inflow_mass, so that the run's mass check (case_description.cc) holds
// with rain; the rain that could not be released (its site occupied by
// ponded water) is reported apart.
#include <seepfail/sph/solver.h>

#include <array>
#include <cmath>
#include <vector>

namespace seepfail::sph
{
  template <int dim>
  void
  Solver<dim>::rainfall(const double step_dt)
  {
    // Serial: rows are rare (one per dp of rain) and the order of new
    // particles must not depend on threads.
    rain_depth.resize(prm.rainfalls.size(), 0.0);
    const double  dp    = prm.dp;
    const double  h     = prm.h_factor * dp;
    const double  t_end = t;               // after the drift
    const double  t_beg = t_end - step_dt; // the step's interval
    constexpr int up    = dim - 1;         // the vertical axis
    for (std::size_t r = 0; r < prm.rainfalls.size(); ++r)
      {
        const auto  &rain = prm.rainfalls[r];
        const double wet =
          std::min(t_end, rain.end) - std::max(t_beg, rain.start);
        if (!(wet > 0))
          continue;
        rain_depth[r] += rain.intensity * wet;
        if (rain_depth[r] < dp)
          continue;
        // Lattice sites of one row (layer): cell centres of the extent.
        std::array<int, dim> sites{};
        int                  total = 1;
        for (int d = 0; d < up; ++d)
          {
            sites[d] =
              int(std::floor((rain.upper[d] - rain.lower[d]) / dp + 1e-9));
            total *= std::max(sites[d], 0);
          }
        const auto  &ph   = phase_table[rain.phase];
        const double rho  = ph.density(0.0, prm.background_pressure);
        const double mass = ph.rho0 * std::pow(dp, dim);
        while (rain_depth[r] >= dp)
          {
            rain_depth[r] -= dp;
            // The top of the water or ground in each site's column (the
            // site's dp x dp cell of the extent), and the velocity there.
            std::vector<double>   top(std::size_t(total), -1e300);
            std::vector<Vec<dim>> top_v(std::size_t(total), Vec<dim>::Zero());
            for (std::size_t j = 0; j < ps.size(); ++j)
              {
                if (ps.kind[j] != ParticleKind::fluid)
                  continue;
                int  k = 0, stride = 1;
                bool inside = true;
                for (int d = 0; d < up; ++d)
                  {
                    const int c =
                      int(std::floor((ps.x[j][d] - rain.lower[d]) / dp));
                    inside = inside && c >= 0 && c < sites[d];
                    k += c * stride;
                    stride *= std::max(sites[d], 1);
                  }
                if (inside && ps.x[j][up] > top[std::size_t(k)])
                  {
                    top[std::size_t(k)]   = ps.x[j][up];
                    top_v[std::size_t(k)] = ps.v[j];
                  }
              }
            for (int k = 0; k < total; ++k)
              {
                Vec<dim> x    = Vec<dim>::Zero();
                int      rest = k;
                for (int d = 0; d < up; ++d)
                  {
                    x[d] = rain.lower[d] + (rest % sites[d] + 0.5) * dp;
                    rest /= sites[d];
                  }
                // The drop joins the surface one spacing above its top
                // particle, moving with it (the rain's own momentum, rho I
                // v_t, is negligible); an empty column gets it at the
                // release height.  Water ponded up to the release height
                // leaves no room: the drop is rejected and reported.
                const bool empty = top[std::size_t(k)] < -1e299;
                x[up] = empty ? rain.release_height : top[std::size_t(k)] + dp;
                if (x[up] > rain.release_height + 1e-9 * dp)
                  {
                    rain_rejected_mass += mass;
                    continue;
                  }
                ps.add(x, ParticleKind::fluid, rain.phase, mass, rho, h);
                ps.id.back() = next_id++;
                if (!empty)
                  ps.v.back() = top_v[std::size_t(k)];
                inflow_mass[rain.phase] += mass;
                rain_mass += mass;
              }
          }
      }
  }

  template void
  Solver<2>::rainfall(double);
  template void
  Solver<3>::rainfall(double);
} // namespace seepfail::sph
