// Suction in the SPH soil (P3 2.8): capillary rise of the pore water.
//
// The seed (P3 2.8) lifts the water particles found in the soil by an
// increment from the capillary height h_c = 0.38 / (D sqrt(e)) cm (P3 eq.
// 2.8.1, Yamaguchi 1988, D = D50) and a rising speed from k(theta) (P3 eq.
// 2.8.2); it gives no formula for the speed.  A kinematic lift outside the
// momentum equation must also beat the drainage under gravity, k / n, and
// leaves the continuity densities out of step with the moved particles.
// Here the suction is the cause of the rise in the continuum sense instead
// (Terzaghi 1943; Lu & Likos 2004): the menisci at the edge of the wetted
// zone hold the pore water there at the capillary pressure
//   p_c = -rho_w g h_c,                                  (P3 eq. 2.8.1)
// against the empty (or gas-filled) pores beyond; the momentum equation and
// the soil-water drag (P3 eqs. 2.5.1-2.5.2, relaxed exactly) then give
// Darcy's flow n dz/dt = k (h_c - z) / z to the front, Terzaghi's rise
// toward h_c above the free-water level, with the k of the permeability
// model (the seed's k(theta) included: step 4 of P3 2.8).  The seed's steps
// map on this pass: (1) pore water in the soil: the soil's coverage chi of
// the water particle's kernel; (2)-(3) void ratio and h_c: the Shepard
// average of h_c(D50, e) over the soil neighbours, e = n / (1 - n) from
// each soil particle's porosity; (4)-(5) speed and increment: the
// momentum equation and the drag.  Without suction nothing changes: the
// water's surface in the soil is at zero pressure and the water stays at
// its free-water level (capillary_rise_test.cc).
//
// Discretely: the pressure term of the pore water (multiphase form, P3 eq.
// 2.3.14 after Colagrossi & Landrini 2003, times n for the pore fluid) has
// at a truncated kernel the surface part 2 p_i sum_j V_j grad_i W_ij, which
// holds the free surface at p = 0.  Measuring the water's pressure from
// p_c instead, p_i + p_j -> (p_i - p_c) + (p_j - p_c) for the water, wall
// and pressure-layer neighbours (walls and layers carry pressures
// extrapolated from, or imposed on, the water), and p_i + p_g -> (p_i -
// p_c) + p_g for a pore gas (p_w = p_g + p_c across the meniscus), adds
//   a_i = p_c n_i / rho_i sum_j c_j V_j grad_i W_ij,  c_j = 2 (water,
//                                                       walls), 1 (gas),
// which vanishes in a full kernel and holds the edge of the wetted zone at
// p_c (a continuum-surface force, Brackbill et al. 1992, of the pressure
// jump): per unit area of the front n |p_c| pulls the water toward the dry
// pores (in any direction: imbibition is isotropic).  Algebraically it is
// a background pressure |p_c| in the water's pair terms, so that the pore
// water in tension (p_c <= p <= 0 in the capillary fringe) has repulsive
// pairs only: no tensile instability.
//
// Reaction: the menisci hang the fringe water on the grains (Terzaghi's
// effective stress sigma' = sigma - p grows by |p_c| at the front): the
// soil neighbours of each water particle receive -f_i / n_i, f_i = m_i a_i,
// shared by Shepard weights V_j W_ij.  The 1/n adds to the meniscus pull
// n |p_c| the jump from p_c to the empty pores over the solid fraction,
// (1 - n) |p_c|, that the soil's Shepard pore pressure (soil_stress() in
// soil_coupling.cc) does not see.
#include <seepfail/sph/drag.h>
#include <seepfail/sph/kernel.h>
#include <seepfail/sph/permeability.h>
#include <seepfail/sph/solver.h>

#include <algorithm>
#include <cmath>

namespace seepfail::sph
{
  namespace
  {
    /** As in soil_coupling.cc: full soil coverage at 0.9 of the fluid
     *  layer's own kernel sum, so that lattice ripples do not count. */
    constexpr double full_coverage = 0.9;
  } // namespace

  template <int dim>
  void
  Solver<dim>::capillary_suction()
  {
    using K               = CubicSplineKernel<dim>;
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const double      w0  = K::value(0.0, h0);
    const std::size_t cap = nbr_cap;
    capillary_force.resize(n);
    capillary_soil_sum.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        capillary_soil_sum[i] = 0;
        if (ps.kind[i] != ParticleKind::fluid ||
            phase_table[ps.phase[i]].model != PhaseModel::tait_water)
          continue;
        const std::uint32_t *list   = nbr.data() + i * cap;
        const float         *W      = pair_w.data() + i * cap;
        const float         *F      = pair_f.data() + i * cap;
        const Vec<dim>       xi     = ps.x[i];
        double               s_soil = 0, s_fluid = volume[i] * w0, hc_sum = 0;
        Vec<dim> edge = Vec<dim>::Zero(); // sum_j c_j V_j grad_i W_ij
        for (std::uint32_t q = 0; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j = list[q];
            if (W[q] == 0.0f)
              continue; // beyond 2 h
            const double   Vj   = volume[j];
            const Vec<dim> grad = double(F[q]) * (xi - ps.x[j]);
            if (ps.kind[j] != ParticleKind::fluid)
              {
                edge += 2.0 * Vj * grad; // wall or pressure layer
                continue;
              }
            const auto &ph_j = phase_table[ps.phase[j]];
            if (soil_phase[ps.phase[j]])
              {
                const double vw = Vj * double(W[q]);
                s_soil += vw;
                if (ph_j.suction)
                  {
                    const double nj = ps.porosity[j];
                    hc_sum +=
                      vw * capillary_height(ph_j.grain_size, nj / (1.0 - nj));
                  }
                continue;
              }
            s_fluid += Vj * double(W[q]);
            edge +=
              (ph_j.model == PhaseModel::tait_water ? 2.0 : 1.0) * Vj * grad;
          }
        if (!(s_soil > 0) || hc_sum == 0)
          continue;
        // Suction fades with the soil's coverage toward the soil's edge.
        const double chi = std::min(1.0, s_soil / (full_coverage * s_fluid));
        const double p_c = -phase_table[ps.phase[i]].rho0 * standard_gravity *
                           chi * hc_sum / s_soil;
        const Vec<dim> a = p_c * ps.porosity[i] / ps.rho[i] * edge;
        ps.a[i] += a;
        capillary_force[i]    = ps.m[i] * a / ps.porosity[i];
        capillary_soil_sum[i] = s_soil;
      }
      // Reaction on the soil, gathered (the pair lists are symmetric, W_ij =
      // W_ji): soil particle j takes -f_i V_j W_ij / S_i from each water
      // neighbour i, so that sum_j of the shares is -f_i exactly.
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t j = 0; j < n; ++j)
      {
        if (ps.kind[j] != ParticleKind::fluid || !soil_phase[ps.phase[j]])
          continue;
        const std::uint32_t *list = nbr.data() + j * cap;
        const float         *W    = pair_w.data() + j * cap;
        Vec<dim>             f    = Vec<dim>::Zero();
        for (std::uint32_t q = 0; q < nbr_count[j]; ++q)
          {
            const std::uint32_t i = list[q];
            if (W[q] == 0.0f || ps.kind[i] != ParticleKind::fluid ||
                capillary_soil_sum[i] == 0)
              continue;
            f -= capillary_force[i] *
                 (volume[j] * double(W[q]) / capillary_soil_sum[i]);
          }
        ps.a[j] += f / ps.m[j];
      }
  }

  template void
  Solver<2>::capillary_suction();
  template void
  Solver<3>::capillary_suction();
} // namespace seepfail::sph
