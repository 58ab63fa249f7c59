// Particles of a case on the lattice of spacing dp.
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace seepfail::sph
{
  namespace
  {
    template <int dim>
    Vec<dim>
    to_vec(const Point3 &p)
    {
      Vec<dim> v;
      for (int d = 0; d < dim; ++d)
        v[d] = p[d];
      return v;
    }

    template <int dim>
    bool
    in_box(const Box &b, const Vec<dim> &x)
    {
      for (int d = 0; d < dim; ++d)
        if (x[d] < b.lower[d] || x[d] > b.upper[d])
          return false;
      return true;
    }

    bool
    in_polygon(const std::vector<Point3> &poly, const double x, const double y)
    {
      bool              inside = false;
      const std::size_t n      = poly.size();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++)
        {
          const double xi = poly[i][0], yi = poly[i][1];
          const double xj = poly[j][0], yj = poly[j][1];
          if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi)
            inside = !inside;
        }
      return inside;
    }

    /** Whether lattice column i (its index along x) is one of the
     *  fraction f of the columns that carry the part row of a level-top
     *  fill (FillRegion::level_top): evenly spread, Bresenham's rule. */
    bool
    carries_part_row(const long i, const double f)
    {
      return std::floor((i + 1) * f + 0.5) > std::floor(i * f + 0.5);
    }

    /** Fraction of the lattice row centred at height y (spacing dp) that
     *  lies below the level: 0 for a row above it, 1 below it. */
    double
    row_fraction_below(const double y, const double level, const double dp)
    {
      double f = (level - (y - 0.5 * dp)) / dp;
      if (std::abs(f - std::round(f)) < 1e-6) // on a lattice line
        f = std::round(f);
      return std::clamp(f, 0.0, 1.0);
    }

    template <int dim>
    bool
    in_fill(const FillRegion &f,
            const Vec<dim>   &x,
            const long        column,
            const double      dp)
    {
      switch (f.shape)
        {
          case FillRegion::Shape::box:
            if (f.level_top)
              {
                // the box's lateral extent and bottom as usual, its top the
                // level: rows below it whole, the cut row in part
                Box b = f.box;
                b.upper[dim - 1] += dp;
                if (!in_box<dim>(b, x))
                  return false;
                const double frac =
                  row_fraction_below(x[dim - 1], f.box.upper[dim - 1], dp);
                return frac >= 1.0 ||
                       (frac > 0 && carries_part_row(column, frac));
              }
            return in_box<dim>(f.box, x);
          case FillRegion::Shape::polygon:
            return in_polygon(f.vertices, x[0], x[1]);
          case FillRegion::Shape::sphere:
            return (x - to_vec<dim>(f.centre)).norm() <= f.radius;
        }
      return false;
    }
  } // namespace

  std::uint8_t
  phase_index(const CaseDescription &description,
              const std::string     &name,
              const std::string     &entry)
  {
    std::string known;
    for (std::size_t k = 0; k < description.phases.size(); ++k)
      {
        if (description.phases[k].name == name)
          return static_cast<std::uint8_t>(k);
        known += (k ? ", " : "") + description.phases[k].name;
      }
    throw std::runtime_error("SPH entry '" + entry + "': unknown phase '" +
                             name + "' (known: " + known + ")");
  }

  template <int dim>
  ParticleSet<dim>
  build_particles(const CaseDescription &c)
  {
    const double   dp     = c.dp;
    const double   h      = c.h_factor * dp;
    const int      layers = static_cast<int>(c.wall_layers);
    const Vec<dim> origin = to_vec<dim>(c.domain.lower);
    const Vec<dim> top    = to_vec<dim>(c.domain.upper);
    double         vol    = 1;
    for (int d = 0; d < dim; ++d)
      vol *= dp;
    const double rho_wall = c.phases.front().rho0;

    auto free_space = [&](const Vec<dim> &x) {
      for (int d = 0; d < dim; ++d)
        if (x[d] < origin[d] || x[d] > top[d])
          return false;
      for (const auto &b : c.wall_boxes)
        if (in_box<dim>(b, x))
          return false;
      for (const auto &b : c.pressure_boundaries)
        if (in_box<dim>(b.box, x))
          return false;
      return true;
    };

    // Lattice over the domain widened by the wall skin.
    std::array<long, 3> lo{0, 0, 0}, hi{0, 0, 0};
    for (int d = 0; d < dim; ++d)
      {
        lo[d] = -layers - 1;
        hi[d] =
          static_cast<long>(std::ceil((top[d] - origin[d]) / dp)) + layers + 1;
      }
    std::vector<std::uint8_t> fluid_phase_of_point;
    // The free-water level of the fill that placed each fluid particle
    // (FillRegion::level_top; NaN: the lattice top of its column).
    std::vector<double> fill_level;
    ParticleSet<dim>    ps;
    struct Column
    {
      std::vector<std::pair<double, std::size_t>> points; // height, index
    };
    std::map<std::array<long, 2>, Column> columns;

    std::vector<std::uint8_t> fill_phase(c.fills.size());
    for (std::size_t f = 0; f < c.fills.size(); ++f)
      fill_phase[f] = phase_index(c, c.fills[f].phase, "Fill");
    // Soil lies on its own layer (P3 Fig. 2.5.1): a lattice point may hold a
    // soil particle and a fluid particle that fills its pores.
    const bool soil_case =
      std::any_of(c.phases.begin(), c.phases.end(), [](const auto &ph) {
        return ph.is_soil();
      });
    if (soil_case)
      ps.enable_soil_fields();
    std::map<std::array<long, 2>, Column> soil_columns;
    std::vector<char>                     soil_wet; // per particle
    std::vector<std::uint8_t> pressure_phase(c.pressure_boundaries.size());
    for (std::size_t b = 0; b < c.pressure_boundaries.size(); ++b)
      pressure_phase[b] =
        phase_index(c, c.pressure_boundaries[b].phase, "Pressure boundaries");

    // Lattice sites inside each fill (a fill that holds none is an error).
    std::vector<std::size_t> fill_sites(c.fills.size(), 0);
    std::array<long, 3>      k{0, 0, 0};
    for (k[2] = (dim == 3 ? lo[2] : 0); k[2] <= (dim == 3 ? hi[2] : 0); ++k[2])
      for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1])
        for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0])
          {
            Vec<dim> x;
            for (int d = 0; d < dim; ++d)
              x[d] = origin[d] + (k[d] + 0.5) * dp;
            if (free_space(x))
              {
                int    phase = -1, soil = -1;
                double level = std::numeric_limits<double>::quiet_NaN();
                for (std::size_t f = 0; f < c.fills.size(); ++f)
                  if (in_fill<dim>(c.fills[f], x, k[0], dp))
                    {
                      ++fill_sites[f];
                      if (c.phases[fill_phase[f]].is_soil())
                        soil = fill_phase[f];
                      else
                        {
                          phase = fill_phase[f];
                          level = c.fills[f].shape == FillRegion::Shape::box &&
                                      c.fills[f].level_top
                                    ? c.fills[f].box.upper[dim - 1]
                                    : std::numeric_limits<double>::quiet_NaN();
                        }
                    }
                // Pore fraction: the soil's n0, 1 outside soil.
                const double n_pore = soil >= 0 ? c.phases[soil].porosity : 1.0;
                if (soil >= 0)
                  {
                    const auto  &ph    = c.phases[soil];
                    const double rho_b = (1.0 - ph.porosity) * ph.rho0;
                    ps.add(x,
                           ParticleKind::fluid,
                           std::uint8_t(soil),
                           rho_b * vol,
                           rho_b,
                           h);
                    ps.porosity.back()     = ph.porosity;
                    ps.permeability.back() = ph.permeability;
                    soil_columns[{k[0], dim == 3 ? k[1] : 0}].points.push_back(
                      {x[dim - 1], ps.size() - 1});
                    soil_wet.resize(ps.size(), 0);
                    soil_wet.back() = phase >= 0 && c.phases[phase].model ==
                                                      PhaseModel::tait_water;
                  }
                if (phase < 0)
                  continue;
                const double rho0 = c.phases[phase].rho0;
                ps.add(x,
                       ParticleKind::fluid,
                       std::uint8_t(phase),
                       n_pore * rho0 * vol,
                       n_pore * rho0,
                       h);
                if (soil_case)
                  ps.porosity.back() = n_pore;
                columns[{k[0], dim == 3 ? k[1] : 0}].points.push_back(
                  {x[dim - 1], ps.size() - 1});
                fill_level.resize(ps.size(),
                                  std::numeric_limits<double>::quiet_NaN());
                fill_level.back() = level;
                continue;
              }
            bool in_pressure = false;
            for (std::size_t b = 0; b < c.pressure_boundaries.size(); ++b)
              if (in_box<dim>(c.pressure_boundaries[b].box, x) &&
                  !std::any_of(c.wall_boxes.begin(),
                               c.wall_boxes.end(),
                               [&](const Box &w) { return in_box<dim>(w, x); }))
                {
                  const double n_b  = c.pressure_boundaries[b].porosity;
                  const double rho0 = n_b * c.phases[pressure_phase[b]].rho0;
                  ps.add(x,
                         ParticleKind::pressure,
                         pressure_phase[b],
                         rho0 * vol,
                         rho0,
                         h);
                  if (soil_case)
                    ps.porosity.back() = n_b;
                  in_pressure = true;
                  break;
                }
            if (in_pressure)
              continue;
            bool in_wall = false;
            for (const auto &b : c.wall_boxes)
              in_wall = in_wall || in_box<dim>(b, x);
            if (!in_wall)
              continue;
            // Nearest free lattice point within the skin.
            double             best   = 1e300;
            Vec<dim>           best_x = x;
            std::array<int, 3> o{0, 0, 0};
            for (o[2] = (dim == 3 ? -layers : 0);
                 o[2] <= (dim == 3 ? layers : 0);
                 ++o[2])
              for (o[1] = -layers; o[1] <= layers; ++o[1])
                for (o[0] = -layers; o[0] <= layers; ++o[0])
                  {
                    Vec<dim> y;
                    for (int d = 0; d < dim; ++d)
                      y[d] = x[d] + o[d] * dp;
                    const double dist = (y - x).norm();
                    if (dist < best && dist <= (layers + 0.01) * dp &&
                        free_space(y))
                      {
                        best   = dist;
                        best_x = y;
                      }
                  }
            if (best > 1e299)
              continue;
            ps.add(x,
                   ParticleKind::wall,
                   no_phase,
                   rho_wall * vol,
                   rho_wall,
                   h);
            ps.normal.back() = (best_x - x) / best;
            ps.depth.back()  = best - 0.5 * dp;
          }
    // A fill the lattice misses (thinner than dp, or dp larger than the
    // region) would leave a run that looks complete without its water or
    // soil.  A box filled to a level (FillRegion::level_top) may hold no
    // site by right: its partial row is spread over the columns, and a
    // hand-off's one-column pond fills are such boxes.
    for (std::size_t f = 0; f < c.fills.size(); ++f)
      if (fill_sites[f] == 0 && !c.fills[f].level_top)
        {
          const auto        &fill = c.fills[f];
          std::ostringstream s;
          const char        *entry = "Fill boxes";
          s << "the " << fill.phase << " ";
          if (fill.shape == FillRegion::Shape::box)
            {
              s << "box ";
              for (int d = 0; d < dim; ++d)
                s << (d ? "," : "") << fill.box.lower[d];
              s << " ; ";
              for (int d = 0; d < dim; ++d)
                s << (d ? "," : "") << fill.box.upper[d];
            }
          else if (fill.shape == FillRegion::Shape::polygon)
            {
              entry = "Fill polygons";
              s << "polygon of " << fill.vertices.size() << " vertices";
            }
          else
            {
              entry = "Fill spheres";
              s << "sphere of radius " << fill.radius << " m";
            }
          s << " holds no lattice site at dp = " << dp
            << " m (the sites lie at the domain's lower corner + (k + 1/2) "
               "dp, outside walls): lower 'Particle spacing' or widen the "
               "region";
          throw std::runtime_error("SPH entry '" + std::string(entry) +
                                   "': " + s.str());
        }

    if constexpr (dim == 2)
      for (const auto &line : c.wall_polylines)
        for (std::size_t s = 0; s + 1 < line.size(); ++s)
          {
            const Vec<dim> a = to_vec<dim>(line[s]),
                           b = to_vec<dim>(line[s + 1]);
            const double L   = (b - a).norm();
            if (L <= 0)
              continue;
            const Vec<dim> t = (b - a) / L;
            const Vec<dim> n(-t[1], t[0]); // fluid on the left
            const long     n_along = std::max(1l, std::lround(L / dp));
            const double   ds      = L / n_along;
            for (long q = 0; q < n_along; ++q)
              for (int l = 0; l < layers; ++l)
                {
                  const Vec<dim> x =
                    a + (q + 0.5) * ds * t - (l + 0.5) * dp * n;
                  ps.add(x,
                         ParticleKind::wall,
                         no_phase,
                         rho_wall * vol,
                         rho_wall,
                         h);
                  ps.normal.back() = n;
                  ps.depth.back()  = (l + 0.5) * dp;
                }
          }

    // Corners of polylines that turn towards the fluid leave a wedge
    // without layers on the wall side: fill it (normal towards the vertex).
    if constexpr (dim == 2)
      for (const auto &line : c.wall_polylines)
        for (std::size_t s = 1; s + 1 < line.size(); ++s)
          {
            const Vec<dim> p0 = to_vec<dim>(line[s - 1]),
                           v  = to_vec<dim>(line[s]),
                           p2 = to_vec<dim>(line[s + 1]);
            if ((v - p0).norm() <= 0 || (p2 - v).norm() <= 0)
              continue;
            const Vec<dim> t1 = (v - p0).normalized(),
                           t2 = (p2 - v).normalized();
            if (t1[0] * t2[1] - t1[1] * t2[0] <= 1e-12)
              continue; // right turn: the layers overlap, no gap
            const Vec<dim> n1(-t1[1], t1[0]), n2(-t2[1], t2[0]);
            for (int a = 0; a < layers; ++a)
              for (int b = 0; b < layers; ++b)
                {
                  const Vec<dim> x =
                    v - (a + 0.5) * dp * n1 - (b + 0.5) * dp * n2;
                  ps.add(x,
                         ParticleKind::wall,
                         no_phase,
                         rho_wall * vol,
                         rho_wall,
                         h);
                  ps.normal.back() = (v - x).normalized();
                  ps.depth.back()  = (v - x).norm();
                }
          }

    // Hydrostatic initial density: weight of the column above (gravity along
    // the last axis), each phase through its own equation of state.
    const double g  = std::abs(c.gravity[dim - 1]);
    const double pb = c.numerics.background_pressure;
    if (c.numerics.hydrostatic_initialisation && g > 0)
      for (auto &[key, col] : columns)
        {
          auto &pts = col.points;
          std::sort(pts.begin(), pts.end(), [](const auto &p, const auto &q) {
            return p.first > q.first;
          });
          double p_gauge = 0, z_prev = 0, rho_prev = 0;
          for (std::size_t q = 0; q < pts.size(); ++q)
            {
              const std::size_t i  = pts[q].second;
              const auto       &ph = c.phases[ps.phase[i]];
              const double      z  = pts[q].first;
              const bool        level_fill =
                i < fill_level.size() && std::isfinite(fill_level[i]);
              if (q == 0 || z_prev - z > 1.5 * dp)
                // the top of a column: half a cell of weight above the
                // particle, or the weight below a level-top fill's level
                p_gauge =
                  (level_fill ? std::max(0.0, fill_level[i] - z) : 0.5 * dp) *
                  ph.rho0 * g,
                rho_prev = ph.rho0;
              else
                p_gauge += 0.5 * (rho_prev + ph.rho0) * g * (z_prev - z);
              // A common water table: at least its head below a pile or a
              // pressure layer, where the column above starts at the
              // obstacle (a deeper column, a reservoir, keeps its weight).
              if (std::isfinite(c.numerics.initial_water_level) &&
                  ph.model == PhaseModel::tait_water)
                p_gauge =
                  std::max(p_gauge,
                           ph.rho0 * g * (c.numerics.initial_water_level - z));
              ps.rho[i] = ph.density(pb + p_gauge, pb);
              if (soil_case)
                ps.rho[i] *= ps.porosity[i]; // partial density n rho
              rho_prev = ph.rho0;
              z_prev   = z;
            }
        }
    // Geostatic effective stress of the soil: sigma'_v = sum of the buoyant
    // unit weight (1-n)(rho_s - rho_w) g below water, (1-n) rho_s g when dry,
    // from the top of each soil column; sigma'_h = K0 sigma'_v with Jaky's
    // K0 = 1 - sin(phi) (inside the Drucker-Prager cone for every phi).
    if (c.numerics.hydrostatic_initialisation && g > 0)
      for (auto &[key, col] : soil_columns)
        {
          auto &pts = col.points;
          std::sort(pts.begin(), pts.end(), [](const auto &p, const auto &q) {
            return p.first > q.first;
          });
          double sigma_v = 0, z_prev = 0, weight_prev = 0;
          for (std::size_t q = 0; q < pts.size(); ++q)
            {
              const std::size_t i     = pts[q].second;
              const auto       &ph    = c.phases[ps.phase[i]];
              const double      z     = pts[q].first;
              double            rho_w = 0;
              if (soil_wet[i])
                for (const auto &f : c.phases)
                  if (f.model == PhaseModel::tait_water)
                    {
                      rho_w = f.rho0;
                      break;
                    }
              const double weight = (1.0 - ph.porosity) * (ph.rho0 - rho_w) * g;
              if (q == 0 || z_prev - z > 1.5 * dp)
                sigma_v = 0.5 * dp * weight;
              else
                sigma_v += 0.5 * (weight_prev + weight) * (z_prev - z);
              // A common ground level: the soil below a pile tip carries
              // the overburden of its neighbours (wished-in-place pile).
              if (std::isfinite(c.numerics.initial_ground_level))
                sigma_v =
                  weight * std::max(0.0, c.numerics.initial_ground_level - z);
              const double K0     = 1.0 - std::sin(std::atan(ph.soil.tan_phi));
              Tensor3      s      = -K0 * sigma_v * Tensor3::Identity();
              s(dim - 1, dim - 1) = -sigma_v;
              ps.stress[i]        = s;
              weight_prev         = weight;
              z_prev              = z;
            }
        }
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.id[i] = static_cast<std::uint32_t>(i);
    return ps;
  }

  std::vector<Box>
  open_tank_walls(const Box &in, const double t, const unsigned int dim)
  {
    // Slightly thicker than the layers so that the last lattice row is in.
    const double     e = t + 1e-9 * (1 + t);
    std::vector<Box> walls;
    const unsigned   up = dim - 1; // vertical axis
    Box              floor;
    for (unsigned d = 0; d < 3; ++d)
      {
        floor.lower[d] = d < dim ? in.lower[d] - e : 0;
        floor.upper[d] = d < dim ? in.upper[d] + e : 0;
      }
    floor.upper[up] = in.lower[up];
    walls.push_back(floor);
    for (unsigned d = 0; d + 1 < dim; ++d)
      for (int side = 0; side < 2; ++side)
        {
          Box w;
          for (unsigned k = 0; k < 3; ++k)
            {
              w.lower[k] = k < dim ? in.lower[k] - e : 0;
              w.upper[k] = k < dim ? in.upper[k] + e : 0;
            }
          w.lower[up] = in.lower[up];
          if (side == 0)
            w.upper[d] = in.lower[d];
          else
            w.lower[d] = in.upper[d];
          walls.push_back(w);
        }
    return walls;
  }

  template <int dim>
  SolverParameters<dim>
  solver_parameters(const CaseDescription &c)
  {
    SolverParameters<dim> p;
    p.domain_lower                    = to_vec<dim>(c.domain.lower);
    p.domain_upper                    = to_vec<dim>(c.domain.upper);
    p.gravity                         = to_vec<dim>(c.gravity);
    p.dp                              = c.dp;
    p.h_factor                        = c.h_factor;
    const auto &n                     = c.numerics;
    p.background_pressure             = n.background_pressure;
    p.density_model                   = n.density_model == "continuity"
                                          ? DensityModel::continuity
                                          : DensityModel::continuity_with_phase_normalisation;
    p.normalisation_interval          = n.normalisation_interval;
    p.pressure_gradient               = n.pressure_gradient == "symmetric"
                                          ? PressureGradient::symmetric
                                          : PressureGradient::multiphase;
    p.wall_condition                  = n.wall_condition == "free slip"
                                          ? WallCondition::free_slip
                                          : WallCondition::no_slip;
    p.beta_max                        = n.beta_max;
    p.artificial_viscosity.alpha      = n.av_alpha;
    p.artificial_viscosity.beta       = n.av_beta;
    p.wall_artificial_viscosity       = n.wall_artificial_viscosity;
    p.xsph_epsilon                    = n.xsph_epsilon;
    p.variable_smoothing_length       = n.variable_smoothing_length;
    p.laminar_viscosity               = n.laminar_viscosity;
    p.cfl                             = n.cfl;
    p.force_coefficient               = n.force_coefficient;
    p.min_time_step                   = n.min_time_step;
    p.max_time_step                   = n.max_time_step;
    p.soil_artificial_viscosity.alpha = n.soil_av_alpha;
    p.stress_filter_interval          = n.soil_stress_filter_interval;
    p.pore_water_filter_interval      = n.pore_water_filter_interval;
    p.pore_water_density_diffusion    = n.pore_water_density_diffusion;
    p.rough_soil_walls                = n.rough_soil_walls;
    p.soil_wall_friction              = n.soil_wall_friction;
    p.soil_stress_into_ceilings       = n.soil_stress_into_ceilings;
    for (const auto &b : c.pressure_boundaries)
      {
        PressureBoundary<dim> pbnd;
        pbnd.lower           = to_vec<dim>(b.box.lower);
        pbnd.upper           = to_vec<dim>(b.box.upper);
        pbnd.times           = b.times;
        pbnd.pressures       = b.pressures;
        pbnd.reference_level = b.reference_level;
        pbnd.phase           = phase_index(c, b.phase, "Pressure boundaries");
        pbnd.density         = c.phases[pbnd.phase].rho0;
        pbnd.porosity        = b.porosity;
        pbnd.outflow         = b.inflow && b.outflow;
        pbnd.mirrored        = b.mirrored;
        // The inflow face: the face of the box that lies on the domain.
        if (b.inflow)
          for (int d = 0; d < dim; ++d)
            {
              const double e = 1e-9 * (1 + std::abs(c.domain.upper[d]));
              if (b.box.upper[d] <= c.domain.lower[d] + e)
                pbnd.inflow_normal[d] = 1;
              else if (b.box.lower[d] >= c.domain.upper[d] - e)
                pbnd.inflow_normal[d] = -1;
            }
        // A layer inside the domain (a reservoir on a ground surface) names
        // its inflow direction.
        if (b.inflow &&
            (b.inflow_direction[0] != 0 || b.inflow_direction[1] != 0 ||
             b.inflow_direction[2] != 0))
          pbnd.inflow_normal = to_vec<dim>(b.inflow_direction);
        if (pbnd.inflow_normal.squaredNorm() > 1.5)
          throw std::runtime_error(
            "SPH entry 'Pressure boundaries': an inflow box must touch the "
            "domain on one face only");
        // An open layer whose box neither lies against a face of the domain
        // nor names its direction would silently be a closed one: the
        // fluid it should let in or out would be held at it (a seepage
        // block's top layer inside the domain raised the head under it).
        if (b.inflow && pbnd.inflow_normal.squaredNorm() == 0)
          throw std::runtime_error(
            "SPH entry 'Pressure boundaries': the open boundary of phase '" +
            b.phase +
            "' lies against no face of the domain; put its box against "
            "one face, name its direction ('; inflow -y' and the like), or "
            "end the item with '; closed'");
        p.pressure_boundaries.push_back(pbnd);
      }
    for (const auto &r : c.rainfalls)
      {
        Rainfall<dim> rain;
        rain.lower          = to_vec<dim>(r.box.lower);
        rain.upper          = to_vec<dim>(r.box.upper);
        rain.release_height = r.box.upper[dim - 1];
        rain.intensity      = r.intensity;
        rain.start          = r.start;
        rain.end            = r.end;
        rain.phase          = phase_index(c, r.phase, "Rainfall");
        p.rainfalls.push_back(rain);
      }
    return p;
  }

  template ParticleSet<2>
  build_particles<2>(const CaseDescription &);
  template ParticleSet<3>
  build_particles<3>(const CaseDescription &);
  template SolverParameters<2>
  solver_parameters<2>(const CaseDescription &);
  template SolverParameters<3>
  solver_parameters<3>(const CaseDescription &);
} // namespace seepfail::sph
