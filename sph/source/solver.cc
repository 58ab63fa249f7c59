// The multi-phase WCSPH solver: step, pair loop, wall pressure, checks.
#include <seepfail/sph/drag.h>
#include <seepfail/sph/kernel.h>
#include <seepfail/sph/solver.h>

#include <seepfail/common/interrupt.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace seepfail::sph
{
  namespace
  {
    double
    now()
    {
      return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
    }
  } // namespace

  template <int dim>
  double
  PressureBoundary<dim>::pressure_at(const double time) const
  {
    if (times.empty())
      return 0.0;
    if (time <= times.front())
      return pressures.front();
    if (time >= times.back())
      return pressures.back();
    const auto   it = std::upper_bound(times.begin(), times.end(), time);
    const auto   k  = static_cast<std::size_t>(it - times.begin());
    const double w  = (time - times[k - 1]) / (times[k] - times[k - 1]);
    return (1 - w) * pressures[k - 1] + w * pressures[k];
  }

  template <int dim>
  Solver<dim>::Solver(SolverParameters<dim>        parameters,
                      std::vector<PhaseProperties> phases,
                      ParticleSet<dim>             particles)
      : prm(std::move(parameters))
      , phase_table(std::move(phases))
      , ps(std::move(particles))
  {
    if (phase_table.empty() || phase_table.size() >= no_phase)
      throw std::invalid_argument("SPH: need between 1 and 254 phases");
    // One treatment of the pore water's saw-tooth at a time (validate() in
    // case_description.cc: together they drift the pore pressure).
    if (prm.pore_water_filter_interval > 0 &&
        prm.pore_water_density_diffusion > 0)
      throw std::invalid_argument(
        "SPH: the pore water's filter (pore_water_filter_interval) and its "
        "density diffusion (pore_water_density_diffusion) cannot both be on");
    for (const auto &ph : phase_table)
      {
        sound_speed.push_back(ph.sound_speed());
        soil_phase.push_back(ph.is_soil() ? 1 : 0);
        soil_models.emplace_back(ph.is_soil() ? ph.soil : SoilParameters{});
        has_soil = has_soil || ph.is_soil();
        if (!(ph.surface_tension >= 0) || !std::isfinite(ph.surface_tension))
          throw std::invalid_argument("SPH: phase '" + ph.name +
                                      "': the surface tension must be a "
                                      "finite number >= 0 N/m");
        has_surface_tension =
          has_surface_tension || (!ph.is_soil() && ph.surface_tension > 0);
      }
    // Suction: the pore water holds tension down to the capillary pressure
    // p_c = -rho_w g h_c (P3 eq. 2.8.1, at n0), so walls extrapolate it down
    // to p_c: the clamp p_B >= p_b of the water's pressure measured from p_c
    // (capillary_suction.cc).
    for (const auto &s : phase_table)
      for (const auto &w : phase_table)
        if (s.is_soil() && s.suction && w.model == PhaseModel::tait_water)
          {
            const double e = s.porosity / (1.0 - s.porosity);
            has_suction    = true;
            wall_tension   = std::max(wall_tension,
                                    w.rho0 * standard_gravity *
                                      capillary_height(s.grain_size, e));
          }
    if (has_soil && has_surface_tension)
      throw std::invalid_argument(
        "SPH: a surface tension is not available with a soil phase (the "
        "capillarity in the pores is the soil's suction)");
    if (has_soil && prm.variable_smoothing_length)
      throw std::invalid_argument(
        "SPH: a variable smoothing length is not available with a soil "
        "phase (h would follow the partial densities)");
    if (has_soil && !ps.has_soil_fields())
      ps.enable_soil_fields();
    // Bounding box of the domain and of every particle (walls may lie
    // outside the fluid domain).
    Vec<dim> lower = prm.domain_lower, upper = prm.domain_upper;
    double   h0max = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        lower = lower.cwiseMin(ps.x[i]);
        upper = upper.cwiseMax(ps.x[i]);
        h0max = std::max(h0max, ps.h0[i]);
        if (ps.kind[i] == ParticleKind::fluid &&
            ps.phase[i] >= phase_table.size())
          throw std::invalid_argument("SPH: particle with unknown phase");
      }
    for (const auto id : ps.id)
      next_id = std::max(next_id, id + 1);
    inflow_mass.assign(phase_table.size(), 0.0);
    if (h0max <= 0)
      h0max = prm.h_factor * prm.dp;
    // With a variable h the grid allows h to grow by 25 % (the check in
    // step() stops a run that goes beyond).
    h_max = prm.variable_smoothing_length ? 1.25 * h0max : h0max;
    grid.setup(lower,
               upper,
               CubicSplineKernel<dim>::support(h_max),
               prm.cells_per_support);
    if (has_soil)
      grid.set_layers(3);
    // Slots of the pair list: 1.5 times the lattice neighbours in 2 h_max.
    const double reach    = 2.0 * h_max / prm.dp;
    const double expected = dim == 2 ? M_PI * reach * reach
                                     : 4.0 / 3.0 * M_PI * reach * reach * reach;
    nbr_cap               = static_cast<std::uint32_t>(1.5 * expected) + 8;

    sort_particles();
    continuity(0.0);
    if (has_soil)
      soil_porosity(true);
    update_pressure();
    wall_pressure();
    if (has_soil)
      soil_stress(0.0);
    interactions();
    compute_time_step();
    reset_timings();
  }

  template <int dim>
  void
  Solver<dim>::continuity(const double step_dt)
  {
    if (has_soil)
      continuity_pass<false, true>(step_dt);
    else if (prm.variable_smoothing_length)
      continuity_pass<true, false>(step_dt);
    else
      continuity_pass<false, false>(step_dt);
  }

  template <int dim>
  void
  Solver<dim>::interactions()
  {
    if (has_soil)
      {
        fluid_interactions<false, true>();
        soil_interactions();
        if (has_suction)
          capillary_suction();
      }
    else if (prm.variable_smoothing_length)
      fluid_interactions<true, false>();
    else
      fluid_interactions<false, false>();
    if (has_surface_tension)
      surface_tension();
  }

  template <int dim>
  void
  Solver<dim>::kick(const double half_dt, const bool closing)
  {
    if (has_soil)
      {
        kick_with_drag(half_dt, closing);
        return;
      }
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid)
        ps.v[i] += half_dt * ps.a[i];
  }

  template <int dim>
  void
  Solver<dim>::sort_particles()
  {
    if (!has_soil)
      {
        grid.sort(ps);
        return;
      }
    // A soil run sorts by (layer, cell): 0 the pore fluids, 1 the soil, 2
    // walls and pressure layers (CellGrid::set_layers(); the layer numbers
    // of layer_class).  continuity_pass() then lists each group of a
    // particle's pairs by a scan of one layer, without testing each
    // candidate's layer and without the thread buffers and copies that
    // grouped the pairs of a mixed scan, and the force loops read one
    // layer's contiguous data.  The full-domain loose sheet pile ran 4.5 to
    // 5.6 % faster (34.6-34.8 -> 32.7-33.2 s on 2 threads, the same failure
    // head and time); `seepfail bench sph`'s static soil block gains in the
    // forces what its pair search loses (README).
    const std::size_t n = ps.size();
    sort_layer.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      sort_layer[i] = ps.kind[i] != ParticleKind::fluid ? 2
                      : soil_phase[ps.phase[i]]         ? 1
                                                        : 0;
    grid.sort(ps, sort_layer.data());
  }

  template <int dim>
  void
  Solver<dim>::set_pressure_table(const std::size_t   k,
                                  std::vector<double> times,
                                  std::vector<double> pressures,
                                  const double        density)
  {
    if (k >= prm.pressure_boundaries.size())
      throw std::out_of_range(
        "SPH: pressure boundary " + std::to_string(k) + " does not exist (" +
        std::to_string(prm.pressure_boundaries.size()) + " boundaries)");
    if (times.empty() || times.size() != pressures.size() ||
        !std::is_sorted(times.begin(), times.end()) || !(density > 0))
      throw std::invalid_argument(
        "SPH: a pressure table needs as many pressures as times, at least "
        "one, times increasing, and a positive density");
    auto &b     = prm.pressure_boundaries[k];
    b.times     = std::move(times);
    b.pressures = std::move(pressures);
    b.density   = density;
  }

  template <int dim>
  void
  Solver<dim>::update_pressure()
  {
    const std::size_t n     = ps.size();
    const double      pb    = prm.background_pressure;
    const double      t_now = t;
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid &&
          !(has_soil && !soil_phase[ps.phase[i]])) // pore fluid: below
        ps.p[i] = phase_table[ps.phase[i]].pressure(ps.rho[i], pb);
    if (has_soil)
      {
        // Pore fluid: the equation of state of the true density
        // rho / n; the soil's p (its pore pressure) is set by soil_stress().
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] == ParticleKind::fluid && !soil_phase[ps.phase[i]])
            ps.p[i] =
              phase_table[ps.phase[i]].pressure(ps.rho[i] / ps.porosity[i], pb);
      }
    if (prm.pressure_boundaries.empty())
      return;
    const double g = prm.gravity.norm();
    // The table's pressure of boundary b at x: its reference pressure at
    // this time, p_ref, plus the head below the reference level.
    const auto table = [g](const PressureBoundary<dim> &b,
                           const double                 p_ref,
                           const Vec<dim>              &x) {
      return p_ref + b.density * g * (b.reference_level - x[dim - 1]);
    };
    for (const auto &b : prm.pressure_boundaries)
      {
        const double p_ref = b.pressure_at(t_now);
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] == ParticleKind::pressure &&
              (ps.x[i].array() >= b.lower.array()).all() &&
              (ps.x[i].array() <= b.upper.array()).all())
            ps.p[i] = table(b, p_ref, ps.x[i]);
      }
    // Layers that hold the pressure at their face (PressureBoundary::
    // mirrored): p_B = p_table(x_B) - [p - p_table](x_B'), x_B' the mirror
    // image of x_B in the face, the bracket a Shepard interpolation over
    // the fluid of the layer's phase: the excess extended oddly across the
    // face, so that it vanishes there (as the no-slip wall velocity of P3
    // eqs. 2.7.1-2.7.2 extends the fluid's velocity oddly across a wall).
    using K         = CubicSplineKernel<dim>;
    const double h0 = prm.h_factor * prm.dp;
    for (const auto &b : prm.pressure_boundaries)
      {
        if (!b.mirrored)
          continue;
        const int axis = b.inflow_axis();
        if (axis < 0)
          continue;
        const double face  = b.inner_face();
        const double p_ref = b.pressure_at(t_now);
        for (std::size_t i = 0; i < n; ++i)
          {
            if (ps.kind[i] != ParticleKind::pressure ||
                !(ps.x[i].array() >= b.lower.array()).all() ||
                !(ps.x[i].array() <= b.upper.array()).all())
              continue;
            Vec<dim> xm = ps.x[i];
            xm[axis]    = 2 * face - xm[axis];
            typename CellGrid<dim>::Ranges ranges;
            grid.neighbour_ranges(grid.cell_of(xm), ranges);
            double num = 0, den = 0;
            for (std::size_t k = 0; k < ranges.size(); k += 2)
              for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
                {
                  if (ps.kind[j] != ParticleKind::fluid ||
                      ps.phase[j] != b.phase)
                    continue;
                  const double r = (xm - ps.x[j]).norm();
                  if (r >= 2 * h0)
                    continue;
                  const double w = ps.m[j] / ps.rho[j] * K::value(r, h0);
                  num += w * (ps.p[j] - table(b, p_ref, ps.x[j]));
                  den += w;
                }
            if (den > 0)
              ps.p[i] = table(b, p_ref, ps.x[i]) - num / den;
          }
      }
  }

  template <int dim>
  void
  Solver<dim>::normalise_density()
  {
    // Per-phase normalised summation, P3 eqs. 2.3.8-2.3.9.
    using K             = CubicSplineKernel<dim>;
    const std::size_t n = ps.size();
    thread_scratch.resize(n);
    double *rho_new = thread_scratch.data();
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          {
            rho_new[i] = ps.rho[i];
            continue;
          }
        // A phase lies in one layer of the grid (sort_particles()): only
        // that layer's cells are scanned, in the order of a scan of all.
        const auto                          phase_i = ps.phase[i];
        typename CellGrid<dim>::LayerRanges ranges;
        grid.layer_ranges(grid.particle_cell(i),
                          has_soil ? soil_phase[phase_i] : 0,
                          ranges);
        const Vec<dim> xi = ps.x[i];
        // Pore fluid: filter the true density rho/n (a Shepard sum of the
        // partial density would smear the jump of n at the soil surface
        // into a pressure jump through the equation of state).
        const bool pore = has_soil && !soil_phase[phase_i];
        // Pore water (n < 1) is not filtered: the filter moves density
        // without moving particles, and water held by the drag of a low
        // permeability cannot flow back to undo it, so each pass would
        // leave a lasting pressure change (near walls, where the Shepard
        // sum is one-sided).
        if (pore && ps.porosity[i] < 1.0)
          {
            rho_new[i] = ps.rho[i];
            continue;
          }
        double num = 0, den = 0;
        if (pore)
          {
            for (std::size_t k = 0; k < ranges.size(); k += 2)
              for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
                {
                  if (ps.kind[j] != ParticleKind::fluid ||
                      ps.phase[j] != phase_i)
                    continue;
                  const double hij = 0.5 * (ps.h[i] + ps.h[j]);
                  const double r2  = (xi - ps.x[j]).squaredNorm();
                  if (r2 >= 4 * hij * hij)
                    continue;
                  const double vw =
                    ps.m[j] / ps.rho[j] * K::value(std::sqrt(r2), hij);
                  num += vw * ps.rho[j] / ps.porosity[j];
                  den += vw;
                }
            rho_new[i] = den > 0 ? ps.porosity[i] * num / den : ps.rho[i];
            continue;
          }
        for (std::size_t k = 0; k < ranges.size(); k += 2)
          for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
            {
              if (ps.kind[j] != ParticleKind::fluid || ps.phase[j] != phase_i)
                continue;
              const double hij = 0.5 * (ps.h[i] + ps.h[j]);
              const double r2  = (xi - ps.x[j]).squaredNorm();
              if (r2 >= 4 * hij * hij)
                continue;
              const double w = K::value(std::sqrt(r2), hij);
              num += ps.m[j] * w;
              den += ps.m[j] / ps.rho[j] * w;
            }
        rho_new[i] = den > 0 ? num / den : ps.rho[i];
      }
    ps.rho.swap(thread_scratch);
    if (volume.size() == n)
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
      for (std::size_t i = 0; i < n; ++i)
        volume[i] = ps.m[i] / ps.rho[i];
  }

  template <int dim>
  template <bool variable_h, bool with_soil>
  void
  Solver<dim>::continuity_pass(const double step_dt)
  {
    // P3 eq. 2.3.6 in volume form, d rho_i/dt = rho_i sum_j V_j v_ij .
    // grad_i W_ij, over all neighbours (other phases through their volume,
    // walls at rest), evaluated with the positions after the drift and the
    // half-step velocity that moved them: the density then stays in step
    // with the particle positions (the leapfrog of P3 eq. 2.6.1).
    using K                       = CubicSplineKernel<dim>;
    const std::size_t n           = ps.size();
    const double      h_const     = prm.h_factor * prm.dp;
    const double      inv_h_const = 1.0 / h_const;
    const double      dw_const    = K::alpha(inv_h_const) * inv_h_const;
    // The pairs found here are kept (fixed slots per particle) for the force
    // loop of the same step: the positions do not change in between.  With
    // a variable h the list radius has 10 % of margin for the h update.
    const double list_factor = variable_h ? 4.0 * 1.21 : 4.0;
    nbr_count.resize(n);
    std::uint32_t overflow = 0;
  search:
    nbr.resize(n * std::size_t(nbr_cap));
    const std::uint32_t cap = nbr_cap;
    if constexpr (with_soil)
      {
        pair_w.resize(nbr.size());
        pair_f.resize(nbr.size());
        nbr_layer_end.resize(n);
        nbr_fluid_end.resize(n);
      }
    [[maybe_unused]] const double w_const = K::alpha(inv_h_const);
    // V_j = m_j / rho_j once per particle, not once per pair: a division in
    // the pair loop (the same value to the last bit).
    volume.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      volume[i] = ps.m[i] / ps.rho[i];
    const double *V = volume.data();
    if constexpr (with_soil)
      {
        // One byte per particle for the grouping below: 0 a pore fluid, 1
        // a soil, 2 a wall, 3 a pressure layer.
        layer_class.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          layer_class[i] = ps.kind[i] == ParticleKind::wall       ? 2
                           : ps.kind[i] == ParticleKind::pressure ? 3
                           : soil_phase[ps.phase[i]]              ? 1
                                                                  : 0;
      }
#pragma omp parallel for schedule(dynamic, 128) \
  reduction(max                                 \
            : overflow) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          {
            ps.drho[i]   = 0;
            nbr_count[i] = 0;
            if constexpr (with_soil)
              nbr_layer_end[i] = nbr_fluid_end[i] = 0;
            continue;
          }
        std::uint32_t *list  = nbr.data() + i * cap;
        std::uint32_t  count = 0;
        const Vec<dim> xi    = ps.x[i];
        const Vec<dim> vi    = ps.v[i];
        double         sum   = 0;
        if constexpr (with_soil)
          {
            // Superposed layers (P3 Fig. 2.5.1): soil and pore fluid each
            // obey their own continuity; the list keeps the other layer's
            // pairs for the interaction terms, ordered as the particle's own
            // layer, the other layer, then walls and pressure layers
            // (nbr_layer_end, nbr_fluid_end), so that the soil passes loop
            // over the groups they need without testing each pair's layer.
            // The grid sorts by (layer, cell) (sort_particles()), so each
            // group is a scan of its own layer's cells.
            const std::uint8_t soil_i = soil_phase[ps.phase[i]];
            float             *Wl     = pair_w.data() + i * cap;
            float             *Fl     = pair_f.data() + i * cap;
            const auto         scan   = [&](auto group_constant) {
              // 0: own layer, 1: other layer, 2: walls and pressure layers.
              constexpr int group = decltype(group_constant)::value;
              typename CellGrid<dim>::LayerRanges ranges;
              grid.layer_ranges(grid.particle_cell(i),
                                group == 0   ? soil_i
                                          : group == 1 ? 1u - soil_i
                                                       : 2u,
                                ranges);
              for (std::size_t k = 0; k < ranges.size(); k += 2)
                for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
                  {
                    const Vec<dim> rij = xi - ps.x[j];
                    const double   r2  = rij.squaredNorm();
                    if (r2 >= 4.0 * h_const * h_const)
                      continue;
                    if constexpr (group == 0)
                      if (j == i)
                        continue;
                    const bool store = count < cap;
                    ++count;
                    // Coincident pairs (the superposed layers start on one
                    // lattice) keep W(0) for the Shepard sums, no gradient.
                    const bool coincident = r2 < 1e-24 * h_const * h_const;
                    double     w, F = 0;
                    if (coincident)
                      w = w_const * K::shape(std::sqrt(r2) * inv_h_const);
                    else
                      {
                        const double r = std::sqrt(r2);
                        double       dw;
                        K::shape_and_derivative(r * inv_h_const, w, dw);
                        w *= w_const;
                        F = dw_const * dw / r;
                      }
                    if (store)
                      {
                        list[count - 1] = j;
                        Wl[count - 1]   = float(w);
                        Fl[count - 1]   = float(F);
                      }
                    if constexpr (group == 1)
                      continue; // the other layer
                    if (coincident)
                      continue;
                    // Walls are at rest.  So is a pressure layer for the
                    // soil: it moves with its fluid's inflow speed, but the
                    // soil sees it as a wall (soil_coupling.cc) and as the
                    // ground continued beyond the face (the pore fraction).
                    // With the layer's speed a soil particle next to a cut
                    // face of a staged region saw a wall driven into it at
                    // the seepage speed: its density rose 0.9 % in 0.5 s
                    // (loose sheet pile, 140 mm), the pore water's porosity
                    // fell and the region's pore pressure rose 2-7 mm of
                    // head above the FEM's.
                    bool at_rest = false;
                    if constexpr (group == 2)
                      at_rest = layer_class[j] == 2 ||
                                (soil_i != 0 && layer_class[j] == 3);
                    const Vec<dim> vij = at_rest ? vi : Vec<dim>(vi - ps.v[j]);
                    sum += V[j] * F * vij.dot(rij);
                  }
            };
            scan(std::integral_constant<int, 0>());
            const std::uint32_t own_end = count;
            scan(std::integral_constant<int, 1>());
            nbr_layer_end[i] = own_end;
            nbr_fluid_end[i] = count;
            scan(std::integral_constant<int, 2>());
          }
        else
          {
            typename CellGrid<dim>::LayerRanges ranges;
            grid.layer_ranges(grid.particle_cell(i), 0, ranges);
            const double hi = ps.h[i];
            for (std::size_t k = 0; k < ranges.size(); k += 2)
              for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
                {
                  const Vec<dim> rij = xi - ps.x[j];
                  const double   r2  = rij.squaredNorm();
                  double         hij = h_const;
                  if constexpr (variable_h)
                    hij = 0.5 * (hi + ps.h[j]);
                  if (r2 >= list_factor * hij * hij || j == i)
                    continue;
                  if (count < cap)
                    list[count] = j;
                  ++count;
                  const bool inside = r2 < 4.0 * hij * hij;
                  if (!inside || r2 < 1e-24 * hij * hij)
                    continue;
                  const double r = std::sqrt(r2);
                  double       F;
                  if constexpr (variable_h)
                    F = K::derivative(r, hij) / r;
                  else
                    F = dw_const * K::shape_derivative(r * inv_h_const) / r;
                  const bool     at_rest = ps.kind[j] == ParticleKind::wall;
                  const Vec<dim> vij = at_rest ? vi : Vec<dim>(vi - ps.v[j]);
                  sum += V[j] * F * vij.dot(rij);
                }
          }
        ps.drho[i]   = ps.rho[i] * sum;
        nbr_count[i] = count;
        overflow     = std::max(overflow, count);
      }
    if (overflow > nbr_cap)
      {
        // Rare (strong compression): widen the slots and search again.
        nbr_cap  = overflow + overflow / 4 + 4;
        overflow = 0;
        goto search;
      }
    if (step_dt > 0)
      {
        // The volumes follow the new density (soil_porosity() reads them).
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] == ParticleKind::fluid)
            {
              ps.rho[i] += step_dt * ps.drho[i];
              volume[i] = ps.m[i] / ps.rho[i];
            }
      }
  }

  template <int dim>
  void
  Solver<dim>::wall_pressure()
  {
    // Dummy-particle pressure extrapolated from the fluid with the
    // hydrostatic correction (Adami, Hu & Adams 2012, eq. 27):
    // p_B = (sum_f p_f W + g . sum_f rho_f (x_B - x_f) W) / sum_f W.
    using K              = CubicSplineKernel<dim>;
    const std::size_t n  = ps.size();
    const double      pb = prm.background_pressure;
    // Fluid particles before each sorted index: a range [a, b) holds fluid
    // iff fluid_before[b] > fluid_before[a].
    fluid_before.resize(n + 1);
    fluid_before[0] = 0;
    for (std::size_t i = 0; i < n; ++i)
      fluid_before[i + 1] =
        fluid_before[i] + (ps.kind[i] == ParticleKind::fluid ? 1 : 0);
#pragma omp parallel for schedule(dynamic, 256) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] == ParticleKind::fluid)
          continue;
        const bool                   is_wall = ps.kind[i] == ParticleKind::wall;
        const PressureBoundary<dim> *layer =
          is_wall ? nullptr : open_layer_of(i);
        const Vec<dim> *n_in = layer ? &layer->inflow_normal : nullptr;
        if (!is_wall && n_in == nullptr)
          continue; // closed pressure layer: fixed, pressure prescribed
        if (has_soil && layer != nullptr)
          {
            // The particle's depth beyond the layer's inner face, for the
            // Morris / Takeda extrapolation of the soil's velocity
            // (soil_wall_velocity(): the soil sees the layer as a wall;
            // nothing else reads a layer particle's depth).
            const int axis = layer->inflow_axis();
            ps.depth[i] =
              std::max(0.0,
                       (*n_in)[axis] * (layer->inner_face() - ps.x[i][axis]));
          }
        // Only the pore fluid's layer in a soil run (the soil sees walls
        // through its stress): the same pairs in the same order as a scan
        // of all layers that skips the soil.
        typename CellGrid<dim>::LayerRanges ranges;
        grid.layer_ranges(grid.particle_cell(i), 0, ranges);
        // Dry walls (no fluid in the neighbour cells) keep the background.
        bool wet = false;
        for (std::size_t k = 0; k < ranges.size(); k += 2)
          wet = wet || fluid_before[ranges[k + 1]] > fluid_before[ranges[k]];
        if (!wet)
          {
            if (is_wall)
              ps.p[i] = pb;
            else
              ps.v[i].setZero();
            continue;
          }
        const Vec<dim> xi = ps.x[i];
        double         sw = 0, spw = 0;
        Vec<dim>       srw = Vec<dim>::Zero();
        Vec<dim>       svw = Vec<dim>::Zero();
        for (std::size_t k = 0; k < ranges.size(); k += 2)
          for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
            {
              if (ps.kind[j] != ParticleKind::fluid)
                continue;
              if (has_soil && soil_phase[ps.phase[j]])
                continue; // the soil sees walls through its stress
              const double   hij = 0.5 * (ps.h[i] + ps.h[j]);
              const Vec<dim> r   = xi - ps.x[j];
              const double   r2  = r.squaredNorm();
              if (r2 >= 4 * hij * hij)
                continue;
              const double w = K::value(std::sqrt(r2), hij);
              sw += w;
              spw += ps.p[j] * w;
              // The hydrostatic term weighs the pore fluid by its true
              // density rho / n.
              if (has_soil)
                srw += ps.rho[j] / ps.porosity[j] * w * r;
              else
                srw += ps.rho[j] * w * r;
              svw += w * ps.v[j];
            }
        if (!is_wall)
          {
            // Inflow layer: the normal part of the Shepard-averaged fluid
            // velocity, outwards only for an outlet.
            const double vn_raw = sw > 0 ? svw.dot(*n_in) / sw : 0.0;
            const double vn =
              open_layer_of(i)->outflow ? vn_raw : std::max(0.0, vn_raw);
            ps.v[i] = vn * *n_in;
            continue;
          }
        double p = pb;
        if (sw > 0)
          p = (spw + prm.gravity.dot(srw)) / sw;
        if (prm.clamp_wall_pressure)
          p = std::max(p, pb - wall_tension);
        ps.p[i] = p;
      }
  }

  template <int dim>
  template <bool variable_h, bool with_soil>
  void
  Solver<dim>::fluid_interactions()
  {
    using K                       = CubicSplineKernel<dim>;
    const std::size_t n           = ps.size();
    const double      h_const     = prm.h_factor * prm.dp;
    const double      alpha_const = K::alpha(1.0 / h_const);
    const double      eps_xsph    = prm.xsph_epsilon;
    const bool        multiphase =
      prm.pressure_gradient == PressureGradient::multiphase;
    const bool     no_slip  = prm.wall_condition == WallCondition::no_slip;
    const bool     laminar  = prm.laminar_viscosity;
    const auto     av       = prm.artificial_viscosity;
    const bool     use_av   = av.alpha > 0 || av.beta > 0;
    const bool     wall_av  = use_av && prm.wall_artificial_viscosity;
    const double   beta_max = prm.beta_max;
    const double   d_min    = 0.05 * prm.dp;
    const Vec<dim> gravity  = prm.gravity;

    const Vec<dim>      *X      = ps.x.data();
    const Vec<dim>      *V      = ps.v.data();
    const Vec<dim>      *N      = ps.normal.data();
    const double        *RHO    = ps.rho.data();
    const double        *P      = ps.p.data();
    const double        *M      = ps.m.data();
    const double        *H      = ps.h.data();
    const double        *DEP    = ps.depth.data();
    const std::uint8_t  *PH     = ps.phase.data();
    const ParticleKind  *KIND   = ps.kind.data();
    const double        *POR    = ps.porosity.data();
    const std::uint32_t *NBR    = nbr.data();
    const std::uint32_t *NCOUNT = nbr_count.data();
    const std::size_t    cap    = nbr_cap;
    Vec<dim>            *A      = ps.a.data();
    Vec<dim>            *XS     = ps.v_xsph.data();

    // Small per-phase tables, read by index in the loop.
    std::array<double, 8> mu{}, coh{}, cs{};
    for (std::size_t k = 0; k < phase_table.size() && k < 8; ++k)
      {
        mu[k]  = phase_table[k].viscosity;
        coh[k] = phase_table[k].cohesion;
        cs[k]  = sound_speed[k];
      }
    unsigned long pairs = 0;

#pragma omp parallel for schedule(dynamic, 128) reduction(+ : pairs) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (KIND[i] != ParticleKind::fluid)
          {
            A[i].setZero();
            XS[i].setZero();
            continue;
          }
        if constexpr (with_soil)
          if (soil_phase[PH[i]])
            continue; // soil_interactions()
        const Vec<dim>                xi          = X[i];
        const Vec<dim>                vi          = V[i];
        const double                  rhoi        = RHO[i];
        const double                  pi          = P[i];
        const double                  hi          = H[i];
        const std::uint8_t            phi         = PH[i];
        const double                  mui         = mu[phi];
        const double                  ci          = cs[phi];
        const double                  cohi        = coh[phi];
        const double                  inv_rhoi    = 1.0 / rhoi;
        [[maybe_unused]] const double n_i         = with_soil ? POR[i] : 1.0;
        Vec<dim>                      acc         = Vec<dim>::Zero();
        Vec<dim>                      xsph        = Vec<dim>::Zero();
        unsigned long                 local_pairs = 0;

        const std::uint32_t *list  = NBR + i * cap;
        const std::uint32_t  count = NCOUNT[i];
        // A pore fluid skips the soil layer's pairs (the drag is in
        // kick_with_drag(), the soil's pressure in soil_interactions()).
        [[maybe_unused]] std::uint32_t layer_end = 0, fluid_end = 0;
        if constexpr (with_soil)
          {
            layer_end = nbr_layer_end[i];
            fluid_end = nbr_fluid_end[i];
          }
        for (std::uint32_t q = 0; q < count; ++q)
          {
            if constexpr (with_soil)
              if (q == layer_end)
                {
                  q = fluid_end;
                  if (q >= count)
                    break;
                }
            const std::uint32_t j   = list[q];
            const Vec<dim>      rij = xi - X[j];
            const double        r2  = rij.squaredNorm();
            double              hij = h_const;
            if constexpr (variable_h)
              hij = 0.5 * (hi + H[j]);
            if (r2 >= 4.0 * hij * hij)
              continue;
            ++local_pairs;
            const double inv_h = 1.0 / hij;
            double       alpha = alpha_const;
            if constexpr (variable_h)
              alpha = K::alpha(inv_h);
            // F = (dW/dr)/r, so that grad_i W_ij = F r_ij (kept from the
            // continuity pass in a soil run, which then takes r only for
            // XSPH).
            double F;
            if constexpr (with_soil)
              F = pair_f[i * cap + q];
            else
              {
                const double r = std::sqrt(r2);
                F              = r > 1e-12 * hij
                                   ? alpha * inv_h * K::shape_derivative(r * inv_h) / r
                                   : 0.0;
              }
            const Vec<dim> grad = F * rij;
            const double   h2   = hij * hij;

            if (KIND[j] == ParticleKind::fluid)
              {
                const Vec<dim> vij   = vi - V[j];
                const double   vdotr = vij.dot(rij);
                const double   rhoj  = RHO[j];
                const double   mj    = M[j];
                // Pressure, P3 eq. 2.3.14 (or its multiphase form).
                double cp =
                  multiphase
                    ? mj * (pi + P[j]) * inv_rhoi / rhoj
                    : mj * (pi * inv_rhoi * inv_rhoi + P[j] / (rhoj * rhoj));
                // Pore fluid of partial density n rho_w: -(n/rho_bar) grad p
                // = -grad p / rho_w (the fluid's share -n grad p of the
                // mixture's pore-pressure gradient).
                if constexpr (with_soil)
                  cp *= n_i;
                acc -= cp * grad;
                if (laminar)
                  acc += ViscosityMorris1997::factor(mj,
                                                     mui + mu[PH[j]],
                                                     rhoi,
                                                     rhoj,
                                                     F * r2,
                                                     r2,
                                                     h2) *
                         vij;
                if (PH[j] == phi)
                  {
                    const double rho_mean = 0.5 * (rhoi + rhoj);
                    if (use_av)
                      acc -= mj * av.pi(vdotr, r2, hij, ci, rho_mean) * grad;
                    if (cohi != 0)
                      acc +=
                        SurfaceTensionNugentPosch2000::factor(cohi, mj) * grad;
                    if (eps_xsph > 0)
                      xsph += XsphMonaghan1989::factor(
                                eps_xsph,
                                mj,
                                rho_mean,
                                alpha * K::shape(std::sqrt(r2) * inv_h)) *
                              vij;
                  }
              }
            else
              {
                // Dummy wall (or pressure) particle B, P3 2.7: the
                // extrapolated relative velocity v_aB = beta v_a with
                // beta = min(beta_max, 1 + d_B/d_a) (eqs. 2.7.1-2.7.2).
                const double   VB = M[j] / RHO[j];
                const Vec<dim> nB = N[j];
                const double   pB = P[j];
                if constexpr (with_soil)
                  acc -= VB * (pi + pB) * n_i * inv_rhoi * grad;
                else
                  acc -= VB * (pi + pB) * inv_rhoi * grad;
                if (KIND[j] != ParticleKind::wall)
                  continue;
                const double   d_a  = std::max(rij.dot(nB) - DEP[j], d_min);
                const double   beta = std::min(beta_max, 1.0 + DEP[j] / d_a);
                const Vec<dim> vaB  = no_slip ? Vec<dim>(beta * vi)
                                              : Vec<dim>(beta * vi.dot(nB) * nB);
                if (laminar)
                  acc += ViscosityMorris1997::factor(rhoi * VB,
                                                     2.0 * mui,
                                                     rhoi,
                                                     rhoi,
                                                     F * r2,
                                                     r2,
                                                     h2) *
                         vaB;
                if (wall_av)
                  acc -=
                    rhoi * VB * av.pi(vaB.dot(rij), r2, hij, ci, rhoi) * grad;
              }
          }
        A[i]  = acc + gravity;
        XS[i] = xsph;
        pairs += local_pairs;
      }
    timing.pairs += pairs;
  }

  template <int dim>
  void
  Solver<dim>::compute_time_step(const char *check_stage)
  {
    // P3 eq. 2.6.2: acoustic, force and viscous limits.  With @p
    // check_stage the same pass checks the state as check_state() does
    // (one read of the particle arrays instead of two after the forces).
    const std::size_t n      = ps.size();
    double            dt_min = prm.max_time_step;
    std::size_t       bad    = n;
    Vec<dim>          lower, upper; // the box a particle must stay in
    state_bounds(lower, upper);
    const bool check = check_stage != nullptr;
#pragma omp parallel for schedule(static) \
  reduction(min                           \
            : dt_min, bad) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          continue;
        if (check && !state_ok(i, lower, upper))
          bad = std::min(bad, i);
        const auto  &ph  = phase_table[ps.phase[i]];
        const double hi  = ps.h[i];
        const double c0  = has_soil && soil_phase[ps.phase[i]]
                             ? soil_wave_speed[i]
                             : sound_speed[ps.phase[i]];
        const double c   = c0 + ps.v[i].norm();
        double       lim = prm.cfl * hi / c;
        const double an  = ps.a[i].norm();
        if (an > 0)
          lim = std::min(lim, prm.force_coefficient * std::sqrt(hi / an));
        if (prm.laminar_viscosity && ph.viscosity > 0)
          lim = std::min(lim,
                         prm.viscous_coefficient * hi * hi * ps.rho[i] /
                           ph.viscosity);
        dt_min = std::min(dt_min, lim);
      }
    if (bad < n)
      report_bad_state(bad, check_stage);
    dt = dt_min;
  }

  template <int dim>
  void
  Solver<dim>::fail(const std::string &what, const std::size_t i) const
  {
    std::ostringstream s;
    s.precision(6);
    s << "SPH failure at step " << steps << ", t = " << t << " s: " << what;
    if (i < ps.size())
      {
        s << " (particle id " << ps.id[i];
        if (ps.kind[i] == ParticleKind::fluid)
          s << ", phase " << phase_table[ps.phase[i]].name;
        s << ", at";
        for (int d = 0; d < dim; ++d)
          s << (d ? ", " : " (") << ps.x[i][d];
        s << ") m, speed " << ps.v[i].norm() << " m/s, density " << ps.rho[i]
          << " kg/m^3)";
      }
    throw SphFailure(s.str());
  }

  template <int dim>
  void
  Solver<dim>::state_bounds(Vec<dim> &lo, Vec<dim> &hi) const
  {
    // Half a spacing of tolerance: a particle that touches the wall surface
    // has not left; one that crossed the wall layers has.
    lo = prm.domain_lower - Vec<dim>::Constant(0.5 * prm.dp);
    hi = prm.domain_upper + Vec<dim>::Constant(0.5 * prm.dp);
  }

  template <int dim>
  bool
  Solver<dim>::state_finite(const std::size_t i) const
  {
    return ps.x[i].allFinite() && ps.v[i].allFinite() &&
           std::isfinite(ps.rho[i]) && ps.rho[i] > 0 && ps.a[i].allFinite();
  }

  template <int dim>
  bool
  Solver<dim>::state_ok(const std::size_t i,
                        const Vec<dim>   &lo,
                        const Vec<dim>   &hi) const
  {
    const bool inside = (ps.x[i].array() >= lo.array()).all() &&
                        (ps.x[i].array() <= hi.array()).all();
    return state_finite(i) && inside && ps.h[i] <= h_max;
  }

  template <int dim>
  void
  Solver<dim>::report_bad_state(const std::size_t bad, const char *stage) const
  {
    const int   why    = !state_finite(bad) ? 0 : (ps.h[bad] > h_max ? 2 : 1);
    const char *what[] = {"non-finite or non-positive state",
                          "particle left the domain",
                          "smoothing length grew beyond the grid cells"};
    fail(std::string(what[why]) + " after " + stage, bad);
  }

  template <int dim>
  void
  Solver<dim>::check_state(const char *stage) const
  {
    const std::size_t n   = ps.size();
    std::size_t       bad = n;
    Vec<dim>          lo, hi;
    state_bounds(lo, hi);
#pragma omp parallel for schedule(static) \
  reduction(min                           \
            : bad) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid && !state_ok(i, lo, hi))
        bad = std::min(bad, i);
    if (bad < n)
      report_bad_state(bad, stage);
  }

  template <int dim>
  void
  Solver<dim>::step()
  {
    std::size_t  n       = ps.size();
    const double t0      = now();
    const double half    = 0.5 * dt;
    const double step_dt = dt;
    // Half kick and drift.
    if (has_soil)
      {
        // The drag relaxation reads the neighbours' velocities: its own
        // pass before the drift.
        kick(half, false);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] != ParticleKind::wall)
            ps.x[i] += step_dt * (ps.v[i] + ps.v_xsph[i]);
      }
    else
      {
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          {
            if (ps.kind[i] == ParticleKind::pressure)
              ps.x[i] += step_dt * ps.v[i]; // inflow layers (v = 0 if closed)
            if (ps.kind[i] != ParticleKind::fluid)
              continue;
            ps.v[i] += half * ps.a[i];
            ps.x[i] += step_dt * (ps.v[i] + ps.v_xsph[i]);
          }
      }
    t += step_dt;
    ++steps;
    open_boundaries();
    if (!prm.pressure_boundaries.empty() && steps % 100 == 0)
      check_layer_packing();
    if (!prm.rainfalls.empty())
      rainfall(step_dt);
    n = ps.size();
    check_state("the drift");
    const double t1 = now();
    sort_particles();
    const double t2 = now();
    continuity(step_dt);
    if (prm.density_model ==
          DensityModel::continuity_with_phase_normalisation &&
        prm.normalisation_interval > 0 &&
        steps % prm.normalisation_interval == 0)
      normalise_density();
    if (prm.variable_smoothing_length)
      {
        // Integrated form of P3 eq. 2.9.1: h rho^(1/d) = const.
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] == ParticleKind::fluid)
            ps.h[i] =
              ps.h0[i] *
              std::pow(phase_table[ps.phase[i]].rho0 / ps.rho[i], 1.0 / dim);
      }
    if (has_soil && prm.stress_filter_interval > 0 &&
        steps % prm.stress_filter_interval == 0)
      smooth_soil_stress();
    if (has_soil)
      soil_porosity(false);
    if (has_soil && prm.pore_water_filter_interval > 0 &&
        steps % prm.pore_water_filter_interval == 0)
      smooth_pore_water();
    if (has_soil && prm.pore_water_density_diffusion > 0)
      diffuse_pore_water(step_dt);
    update_pressure();
    wall_pressure();
    if (has_soil)
      soil_stress(step_dt);
    const double t3 = now();
    interactions();
    const double t4 = now();
    kick(half, true);
    compute_time_step("the force evaluation");
    if (!(dt >= prm.min_time_step))
      {
        // Name the particle that sets the step.
        std::size_t worst = 0;
        double      amax  = -1;
        for (std::size_t i = 0; i < n; ++i)
          if (ps.kind[i] == ParticleKind::fluid && ps.a[i].norm() > amax)
            {
              amax  = ps.a[i].norm();
              worst = i;
            }
        std::ostringstream s;
        s << "time step collapsed to " << dt << " s (minimum "
          << prm.min_time_step << " s; largest acceleration " << amax
          << " m/s^2)";
        fail(s.str(), worst);
      }
    const double t5 = now();
    timing.integration += (t1 - t0) + (t5 - t4);
    timing.neighbour_search += t2 - t1;
    timing.density += t3 - t2;
    timing.forces += t4 - t3;
    ++timing.steps;
  }

  template <int dim>
  void
  Solver<dim>::advance_to(const double                 end_time,
                          const std::function<void()> &after_step)
  {
    while (t < end_time * (1 - 1e-14))
      {
        // Land on end_time; split the remainder so that the last step is not
        // tiny.
        const double remaining = end_time - t;
        if (dt >= remaining)
          dt = remaining;
        else if (dt > 0.5 * remaining)
          dt = 0.5 * remaining;
        step();
        if (after_step)
          after_step();
        if (interrupt_requested())
          {
            std::ostringstream s;
            s << "in the SPH at t = " << t << " s, step " << steps;
            throw Interrupted(s.str());
          }
      }
  }

  template <int dim>
  Diagnostics<dim>
  Solver<dim>::diagnostics() const
  {
    Diagnostics<dim> d;
    d.time = t;
    d.step = steps;
    d.dt   = dt;
    d.phase_mass.assign(phase_table.size(), 0.0);
    d.phase_count.assign(phase_table.size(), 0);
    d.inflow_mass        = inflow_mass;
    d.rain_mass          = rain_mass;
    d.rain_rejected_mass = rain_rejected_mass;
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          continue;
        const auto k = ps.phase[i];
        d.phase_mass[k] += ps.m[i];
        ++d.phase_count[k];
        d.momentum += ps.m[i] * ps.v[i];
        const double v2 = ps.v[i].squaredNorm();
        d.kinetic_energy += 0.5 * ps.m[i] * v2;
        d.max_speed = std::max(d.max_speed, std::sqrt(v2));
        // Soil and pore fluid carry partial densities: compare the soil
        // with (1 - n0) rho_s and the fluid's rho / n with rho0.
        double rho_ref = phase_table[k].rho0, rho = ps.rho[i];
        if (has_soil && soil_phase[k])
          rho_ref *= 1.0 - phase_table[k].porosity;
        else if (has_soil)
          rho /= ps.porosity[i];
        d.max_density_error =
          std::max(d.max_density_error, std::abs(rho / rho_ref - 1.0));
      }
    return d;
  }

  template <int dim>
  double
  Solver<dim>::bytes_per_particle() const
  {
    // Until 25 December this counted only the particle arrays, the grid and
    // thread_scratch: the pair list (nbr, 160 bytes per particle in the 2D
    // dam break) and the soil run's kernel values and work arrays were left
    // out.
    double     bytes = 0;
    const auto add   = [&bytes](const auto &v) {
      bytes += double(v.capacity() *
                      sizeof(typename std::decay_t<decltype(v)>::value_type));
    };
    add(thread_scratch);
    add(nbr);
    add(nbr_count);
    add(nbr_layer_end);
    add(nbr_fluid_end);
    add(layer_class);
    add(sort_layer);
    add(pair_w);
    add(pair_f);
    add(volume);
    add(stress_over_rho2);
    add(fluid_before);
    add(soil_wave_speed);
    add(kick_scratch);
    add(drag_terms);
    add(stress_scratch);
    add(surface_stress);
    add(capillary_force);
    add(capillary_soil_sum);
    add(stress_gradient);
    add(pore_data);
    add(diffusion_scratch);
    return ps.bytes_per_particle() + grid.bytes_per_particle(ps.size()) +
           bytes / double(std::max<std::size_t>(1, ps.size()));
  }

  template class Solver<2>;
  template class Solver<3>;
  template struct PressureBoundary<2>;
  template struct PressureBoundary<3>;
} // namespace seepfail::sph
