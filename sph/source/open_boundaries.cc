// The solver's open pressure boundaries (P3 2.7; DESIGN.md section 4):
// inflow and outflow through the layers of a pressure boundary, the removal
// of particles that leave, and the check that an inflow-only layer does not
// pack with fluid pushed back into it.
#include <seepfail/sph/solver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace seepfail::sph
{
  template <int dim>
  const Vec<dim> *
  Solver<dim>::inflow_normal_of(const std::size_t i) const
  {
    const auto *b = open_layer_of(i);
    return b ? &b->inflow_normal : nullptr;
  }

  template <int dim>
  const PressureBoundary<dim> *
  Solver<dim>::open_layer_of(const std::size_t i) const
  {
    // The inflow layer a particle belongs to: inside its box, or beyond the
    // inner face by less than a layer (it is about to enter).
    for (const auto &b : prm.pressure_boundaries)
      {
        if (b.inflow_normal.squaredNorm() == 0)
          continue;
        bool inside = true;
        for (int d = 0; d < dim; ++d)
          {
            double       lo = b.lower[d], hi = b.upper[d];
            const double extent = hi - lo;
            if (b.inflow_normal[d] > 0)
              hi += extent;
            else if (b.inflow_normal[d] < 0)
              lo -= extent;
            inside = inside && ps.x[i][d] >= lo && ps.x[i][d] <= hi;
          }
        if (inside)
          return &b;
      }
    return nullptr;
  }

  template <int dim>
  void
  Solver<dim>::remove_particles(const std::vector<char> &keep)
  {
    const std::size_t n = ps.size();
    ps.for_each_array([&](auto &array) {
      if (array.size() != n)
        return; // an unused (empty) soil array
      std::size_t w = 0;
      for (std::size_t r = 0; r < n; ++r)
        if (keep[r])
          array[w++] = array[r];
      array.resize(w);
    });
  }


  namespace
  {
    /** Whether @p x lies within the lateral extent of the open layer @p b;
     *  then its inflow @p axis, how far @p x lies beyond the layer's inner
     *  face into the domain (@p beyond, negative inside the layer) and the
     *  layer's @p thickness. */
    template <int dim>
    bool
    beside_layer(const PressureBoundary<dim> &b,
                 const Vec<dim>              &x,
                 int                         &axis,
                 double                      &beyond,
                 double                      &thickness)
    {
      axis = b.inflow_axis();
      if (axis < 0)
        return false;
      for (int d = 0; d < dim; ++d)
        if (d != axis && (x[d] < b.lower[d] || x[d] > b.upper[d]))
          return false;
      thickness = b.upper[axis] - b.lower[axis];
      beyond    = b.inflow_normal[axis] * (x[axis] - b.inner_face());
      return true;
    }
  } // namespace

  template <int dim>
  void
  Solver<dim>::open_boundaries()
  {
    // Serial: crossings are rare and the order of new particles must not
    // depend on threads.
    // Outlets: a layer particle carried past the layer's far side leaves.
    bool any_outlet = false;
    for (const auto &b : prm.pressure_boundaries)
      any_outlet = any_outlet || b.outflow;
    if (any_outlet)
      {
        std::vector<char> keep(ps.size(), 1);
        bool              gone = false;
        for (std::size_t i = 0; i < ps.size(); ++i)
          {
            if (ps.kind[i] != ParticleKind::pressure)
              continue;
            for (const auto &b : prm.pressure_boundaries)
              {
                int    axis;
                double beyond, thickness;
                if (b.outflow &&
                    beside_layer(b, ps.x[i], axis, beyond, thickness) &&
                    beyond < -thickness && beyond > -3 * thickness)
                  {
                    keep[i] = 0;
                    gone    = true;
                    break;
                  }
              }
          }
        if (gone)
          remove_particles(keep);
      }
    const std::size_t n = ps.size();
    // Fluid that joined an outlet layer: (boundary, particle).
    std::vector<std::pair<std::size_t, std::size_t>> joined;
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] == ParticleKind::wall)
          continue;
        const bool fluid = ps.kind[i] == ParticleKind::fluid;
        for (std::size_t k = 0; k < prm.pressure_boundaries.size(); ++k)
          {
            const auto &b = prm.pressure_boundaries[k];
            int         axis;
            double      beyond, thickness;
            if (!beside_layer(b, ps.x[i], axis, beyond, thickness))
              continue;
            const double sgn = b.inflow_normal[axis];
            if (fluid && has_soil && soil_phase[ps.phase[i]])
              {
                // A layer feeding a soil is the ground continued beyond the
                // face, a filter the water passes and the soil does not:
                // the soil sees it as a wall (soil_coupling.cc), and a soil
                // particle that the drift carried past the face is put back
                // on it, its velocity into the layer taken away (the
                // filter's reaction, a unilateral constraint).  The layer's
                // particles move with the inflow and turn into water as
                // they cross, so the support that their kernel sums give
                // jumps; in a capillary-rise box the soil's bottom row sank
                // from dp/2 to the face in 0.3 s and a particle left the
                // domain through the layer at 0.55 s
                // (tests/sph/capillary_rise_test.cc).  The face, not dp/2:
                // held at dp/2 the soil of a Darcy column, which rests a
                // little closer, was pushed up each step and the seepage
                // rose 10-15 % above k i (darcy_column_test.cc).
                if (b.porosity < 1.0 && beyond < 0 && beyond >= -thickness)
                  {
                    ps.x[i][axis] -= sgn * beyond;
                    if (sgn * ps.v[i][axis] < 0)
                      ps.v[i][axis] = 0;
                  }
                continue;
              }
            if (fluid)
              {
                // Fluid of the layer's phase pushed back into the layer
                // joins it (outflow).  Another phase does not: a soil
                // particle there would come out again as the layer's water
                // with a soil particle's mass.
                if (ps.phase[i] == b.phase && beyond < 0 &&
                    beyond >= -thickness)
                  {
                    ps.kind[i] = ParticleKind::pressure;
                    ps.v[i].setZero();
                    inflow_mass[ps.phase[i]] -= ps.m[i];
                    if (b.outflow)
                      joined.emplace_back(k, i);
                    break;
                  }
                continue;
              }
            if (beyond <= 0 || beyond > thickness)
              continue;
            // Enter the domain as fluid; a new layer particle behind it.
            Vec<dim> behind = ps.x[i];
            behind[axis] -= sgn * thickness;
            const double   mass = ps.m[i], density = ps.rho[i], h = ps.h0[i];
            const Vec<dim> velocity = ps.v[i];
            ps.kind[i]              = ParticleKind::fluid;
            ps.phase[i]             = b.phase;
            ps.rho[i] =
              b.porosity *
              phase_table[b.phase].density(ps.p[i], prm.background_pressure);
            ps.a[i].setZero();
            inflow_mass[b.phase] += mass;
            ps.add(behind, ParticleKind::pressure, b.phase, mass, density, h);
            ps.v.back()  = velocity;
            ps.id.back() = next_id++;
            if (has_soil)
              {
                ps.normal.back()   = b.inflow_normal;
                ps.porosity.back() = b.porosity;
                ps.porosity[i]     = b.porosity;
              }
            break;
          }
      }
    if (!joined.empty())
      leave_through_outlets(joined);
  }

  template <int dim>
  void
  Solver<dim>::leave_through_outlets(
    const std::vector<std::pair<std::size_t, std::size_t>> &joined)
  {
    // One in, one out: for each fluid particle that joined an outlet layer,
    // the deepest layer particle of its column (lateral distance below dp / 2
    // from it, the nearest column if none is that close) leaves the domain.
    // The layer's particles move with the fluid velocity next to them, and
    // those deeper than the kernel's reach (2 h = 2.6 dp, against a layer
    // wall_layers = 3 dp thick) see no fluid and stop: without this exchange
    // a fluid particle going back and forth across the face turned into a
    // layer particle on each return and a new one appeared behind the face
    // on each entry, and the layer grew without bound (a staged cut face
    // went from 150 to 5 017 layer particles in 0.25 s, all stacked at its
    // far side).
    std::vector<char> keep(ps.size(), 1);
    const double      half_dp = 0.5 * prm.dp;
    for (const auto &[k, i] : joined)
      {
        const auto &b          = prm.pressure_boundaries[k];
        std::size_t deepest    = ps.size();
        double      best_lat   = std::numeric_limits<double>::infinity();
        double      best_depth = std::numeric_limits<double>::infinity();
        int         axis;
        double      beyond_i, thickness;
        if (!beside_layer(b, ps.x[i], axis, beyond_i, thickness))
          continue;
        for (std::size_t j = 0; j < ps.size(); ++j)
          {
            if (j == i || !keep[j] || ps.kind[j] != ParticleKind::pressure)
              continue;
            double beyond;
            if (!beside_layer(b, ps.x[j], axis, beyond, thickness) ||
                beyond >= 0 || beyond < -3 * thickness)
              continue;
            double lat = 0;
            for (int d = 0; d < dim; ++d)
              if (d != axis)
                lat = std::max(lat, std::abs(ps.x[j][d] - ps.x[i][d]));
            // The column: laterally within dp / 2; among those the deepest.
            // Outside it, the nearest column counts.
            const double lat_key = std::max(lat, half_dp);
            if (lat_key < best_lat ||
                (lat_key == best_lat && beyond < best_depth))
              {
                best_lat   = lat_key;
                best_depth = beyond;
                deepest    = j;
              }
          }
        if (deepest < ps.size())
          keep[deepest] = 0;
      }
    remove_particles(keep);
  }

  template <int dim>
  void
  Solver<dim>::check_layer_packing()
  {
    const auto              &bs = prm.pressure_boundaries;
    std::vector<std::size_t> count(bs.size(), 0);
    // A particle new behind an entering one lies at the box's far face, to
    // round-off on either side of it: the box is widened by dp / 100.
    const double tol = 0.01 * prm.dp;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == ParticleKind::pressure)
        for (std::size_t k = 0; k < bs.size(); ++k)
          if ((ps.x[i].array() >= bs[k].lower.array() - tol).all() &&
              (ps.x[i].array() <= bs[k].upper.array() + tol).all())
            {
              ++count[k];
              break;
            }
    if (layer_count0.empty())
      {
        layer_count0 = count;
        return;
      }
    for (std::size_t k = 0; k < bs.size(); ++k)
      if (bs[k].inflow_normal.squaredNorm() > 0 &&
          count[k] > 2 * layer_count0[k] + 8)
        fail("the open layer of pressure boundary " + std::to_string(k) +
               " (0-based) holds " + std::to_string(count[k]) + " particles, " +
               std::to_string(layer_count0[k]) + " at the start: " +
               (bs[k].outflow
                  ? std::string("an outlet's layer keeps its count (one "
                                "particle leaves for each that joins); "
                                "this is a defect of the solver")
                  : std::string(
                      "fluid flowing back into an inflow-only layer "
                      "joins it and packs it; end the boundary's item with "
                      "'; outflow' to let the fluid leave through it")),
             ps.size());
  }

#define SEEPFAIL_OPEN_BOUNDARIES_INSTANTIATE(D)                             \
  template const Vec<D> *Solver<D>::inflow_normal_of(std::size_t) const;    \
  template const PressureBoundary<D> *Solver<D>::open_layer_of(std::size_t) \
    const;                                                                  \
  template void Solver<D>::remove_particles(const std::vector<char> &);     \
  template void Solver<D>::open_boundaries();                               \
  template void Solver<D>::leave_through_outlets(                           \
    const std::vector<std::pair<std::size_t, std::size_t>> &);              \
  template void Solver<D>::check_layer_packing();
  SEEPFAIL_OPEN_BOUNDARIES_INSTANTIATE(2)
  SEEPFAIL_OPEN_BOUNDARIES_INSTANTIATE(3)
#undef SEEPFAIL_OPEN_BOUNDARIES_INSTANTIATE
} // namespace seepfail::sph
