// The soil layer of the SPH solver (P3 2.4-2.5, Fig. 2.5.1): porosity,
// effective stress, forces on the soil, and the soil-water drag integrated
// exactly over the kicks.
//
// Mixture equations per unit mixture volume (Biot 1941; Prevost 1979, the
// seed's mixture theory of P3 2.5), soil partial density rho_bar_s =
// (1-n) rho_s, pore water rho_bar_w = n rho_w:
//   rho_bar_s dv_s/dt = div sigma' - (1-n) grad p + rho_bar_s g + f
//   rho_bar_w dv_w/dt =            -  n    grad p + rho_bar_w g - f
//   f = n^2 rho_w g / k (v_w - v_s)                    (P3 eqs. 2.5.1-2.5.2)
// so that the soil feels -grad p / rho_s and the water -grad p / rho_w; the
// two sum to the total stress sigma' - p I of the mixture.  The steady water
// equation is Darcy's law n (v_w - v_s) = k (-grad p / (rho_w g) + g/|g|).
#include <seepfail/sph/drag.h>
#include <seepfail/sph/kernel.h>
#include <seepfail/sph/solver.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace seepfail::sph
{
  namespace
  {
    /** A fluid particle counts as fully inside the soil when the soil's
     *  kernel coverage is at least this fraction of the fluid layer's own:
     *  lattice ripples of the kernel sums then do not reach the stiff
     *  equation of state of the pore water. */
    constexpr double full_coverage = 0.9;

    /** Porosities are kept in [n_min, 1]: a crushed soil still has pores. */
    constexpr double n_min = 0.02;

    /** M += a b^T, entry by entry.  Eigen's M += a * b.transpose() built
     *  the product in a temporary on the stack that the next pair read back
     *  at once (a stalled store-to-load forward per pair): the velocity
     *  gradient loop of soil_stress() took 4.3 of the 37 ms of a step of
     *  `seepfail bench sph`'s soil block. */
    template <int dim>
    inline void
    add_outer(Eigen::Matrix<double, dim, dim> &M,
              const Vec<dim>                  &a,
              const Vec<dim>                  &b)
    {
      for (int r = 0; r < dim; ++r)
        for (int c = 0; c < dim; ++c)
          M(r, c) += a[r] * b[c];
    }

    /**
     * Linear moving-least-squares fit at particle @p i of a field over the
     * neighbours in @p list that @p include accepts (Dilts 1999; Nguyen et
     * al. 2017 for the soil stress).  With weights w_j = V_j W_ij and p_j =
     * (1, (x_j - x_i)/h) the fit is
     *   f_i = sum_j w_j (beta . p_j) f_j,  beta = M^-1 e_1,
     *   M = sum_j w_j p_j p_j^T  (particle i included):
     * a linear field is reproduced exactly, also in kernels truncated by
     * walls and free surfaces, where a Shepard average is biased toward the
     * interior.  A near-singular M (fewer than a row of neighbours) gives
     * the Shepard average.
     */
    template <int dim, typename T, typename Include, typename Field>
    T
    linear_mls_fit(const ParticleSet<dim> &ps,
                   const std::size_t       i,
                   const std::uint32_t    *list,
                   const std::uint32_t     count,
                   const double            h0,
                   const Include          &include,
                   const Field            &field)
    {
      using K         = CubicSplineKernel<dim>;
      using Mat       = Eigen::Matrix<double, dim + 1, dim + 1>;
      using Vp        = Eigen::Matrix<double, dim + 1, 1>;
      Vp pi           = Vp::Zero();
      pi[0]           = 1.0;
      const double wi = ps.m[i] / ps.rho[i] * K::value(0.0, h0);
      Mat          M  = wi * pi * pi.transpose();
      for (std::uint32_t q = 0; q < count; ++q)
        {
          const std::uint32_t j = list[q];
          if (!include(j))
            continue;
          const Vec<dim> d  = ps.x[j] - ps.x[i];
          const double   r2 = d.squaredNorm();
          if (r2 >= 4.0 * h0 * h0)
            continue;
          Vp pj;
          pj[0]                   = 1.0;
          pj.template tail<dim>() = d / h0;
          M += ps.m[j] / ps.rho[j] * K::value(std::sqrt(r2), h0) * pj *
               pj.transpose();
        }
      Vp beta = Vp::Zero();
      beta[0] = 1.0 / M(0, 0); // Shepard
      const Eigen::LDLT<Mat> ldlt(M);
      if (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
          std::abs(ldlt.vectorD().minCoeff()) > 0.05 * M(0, 0))
        beta = ldlt.solve(Vp::Unit(0));
      T f = wi * beta[0] * field(i);
      for (std::uint32_t q = 0; q < count; ++q)
        {
          const std::uint32_t j = list[q];
          if (!include(j))
            continue;
          const Vec<dim> d  = ps.x[j] - ps.x[i];
          const double   r2 = d.squaredNorm();
          if (r2 >= 4.0 * h0 * h0)
            continue;
          const double w = ps.m[j] / ps.rho[j] * K::value(std::sqrt(r2), h0) *
                           (beta[0] + beta.template tail<dim>().dot(d / h0));
          f += w * field(j);
        }
      return f;
    }
  } // namespace

  template <int dim>
  void
  Solver<dim>::soil_porosity(const bool initial)
  {
    using K               = CubicSplineKernel<dim>;
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const double      w0  = K::value(0.0, h0);
    const std::size_t cap = nbr_cap;
    // Soil: n = 1 - rho_bar_s / rho_s from its own continuity.
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid && soil_phase[ps.phase[i]])
        {
          const auto &ph = phase_table[ps.phase[i]];
          ps.porosity[i] =
            std::clamp(1.0 - ps.rho[i] / ph.rho0, n_min, 1.0 - 1e-6);
          if (initial && ps.permeability[i] <= 0)
            ps.permeability[i] = ph.permeability;
          if (ph.permeability_model == PermeabilityModel::kozeny_carman)
            ps.permeability[i] =
              kozeny_carman_conductivity(ph.permeability,
                                         ph.permeability_porosity > 0
                                           ? ph.permeability_porosity
                                           : ph.porosity,
                                         ps.porosity[i]);
          else if (ph.permeability_model ==
                   PermeabilityModel::seed_water_content)
            {
              // Volumetric water content at the soil particle: the water
              // layer's partial density there (a kernel sum, not a Shepard
              // average, so that a partly filled pore space counts as such)
              // over the water's true density; P3 eq. 2.8.2 gives k.
              const std::uint32_t *list  = nbr.data() + i * cap;
              const float         *W     = pair_w.data() + i * cap;
              double               theta = 0;
              // The pore fluids are [nbr_layer_end, nbr_fluid_end).
              for (std::uint32_t q = nbr_layer_end[i]; q < nbr_fluid_end[i];
                   ++q)
                {
                  const std::uint32_t j = list[q];
                  if (phase_table[ps.phase[j]].model == PhaseModel::tait_water)
                    theta +=
                      ps.m[j] * double(W[q]) / phase_table[ps.phase[j]].rho0;
                }
              ps.permeability[i] = seed_unsaturated_conductivity(theta);
            }
        }
        // Pore fluid: n = 1 - chi * (Shepard solidity of the soil neighbours),
        // chi = min(1, soil coverage / (0.9 fluid coverage)); P3 eq. 2.1.5 with
        // a Shepard denominator, so that a uniform soil gives exactly its n.
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid || soil_phase[ps.phase[i]])
          continue;
        const std::uint32_t *list = nbr.data() + i * cap;
        const float         *W    = pair_w.data() + i * cap;
        // V_j = m_j / rho_j from continuity_pass() (the densities after the
        // drift's continuity update).
        const double *V      = volume.data();
        double        s_soil = 0, solid = 0, s_fluid = V[i] * w0;
        // Own layer, other layer, boundaries (Solver::nbr_layer_end).
        const std::uint32_t layer_end = nbr_layer_end[i],
                            fluid_end = nbr_fluid_end[i];
        for (std::uint32_t q = 0; q < layer_end; ++q)
          {
            const std::uint32_t j = list[q];
            s_fluid += V[j] * double(W[q]);
          }
        for (std::uint32_t q = layer_end; q < fluid_end; ++q)
          {
            const std::uint32_t j  = list[q];
            const double        vw = V[j] * double(W[q]);
            s_soil += vw;
            solid += vw * (1.0 - ps.porosity[j]);
          }
        for (std::uint32_t q = fluid_end; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j = list[q];
            // A pressure layer that feeds the soil (pore fraction below 1)
            // continues the soil beyond its face: without it a water
            // particle that has just entered through the face saw half a
            // kernel of soil, n = 0.58 instead of 0.4, and its true
            // density rho / n put it at -3 kPa (capillary_rise_test.cc).
            if (W[q] != 0.0f && ps.kind[j] == ParticleKind::pressure &&
                ps.porosity[j] < 1.0)
              {
                const double vw = V[j] * double(W[q]);
                s_soil += vw;
                solid += vw * (1.0 - ps.porosity[j]);
              }
          }
        double n_i = 1.0;
        if (s_soil > 0)
          {
            const double chi =
              std::min(1.0, s_soil / (full_coverage * s_fluid));
            n_i = std::max(n_min, 1.0 - chi * solid / s_soil);
          }
        if (initial)
          {
            // Adopt the interpolated fraction: same true density, partial
            // mass and density scaled to it.
            const double scale = n_i / ps.porosity[i];
            ps.rho[i] *= scale;
            ps.m[i] *= scale;
          }
        ps.porosity[i] = n_i;
      }
    if (initial)
      for (std::size_t i = 0; i < n; ++i)
        if (ps.kind[i] == ParticleKind::pressure &&
            ps.normal[i].squaredNorm() == 0)
          if (const Vec<dim> *nn = inflow_normal_of(i))
            ps.normal[i] = *nn; // the soil sees the layer as a wall
  }

  template <int dim>
  void
  Solver<dim>::soil_stress(const double step_dt)
  {
    // Velocity gradient L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij over the
    // soil layer (P3 eqs. 2.3.21-2.3.22), walls at rest and friction-free
    // (only the normal part of the relative velocity, with the Morris /
    // Takeda extrapolation of P3 eqs. 2.7.1-2.7.2); then the Jaumann
    // Drucker-Prager update of P3 2.4.4-2.4.7.  The pore pressure at a soil
    // particle is the Shepard interpolation of the fluid and wall pressures
    // (P3 eq. 2.1.5, "substituted into Eq. (2.1.5)" of P3 2.5).
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const std::size_t cap = nbr_cap;
    const double      pb  = prm.background_pressure;
    soil_wave_speed.resize(n);
    volume.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      volume[i] = ps.m[i] / ps.rho[i];
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid || !soil_phase[ps.phase[i]])
          continue;
        const std::uint32_t            *list = nbr.data() + i * cap;
        const float                    *W    = pair_w.data() + i * cap;
        const float                    *F    = pair_f.data() + i * cap;
        const Vec<dim>                  xi   = ps.x[i];
        const Vec<dim>                  vi   = ps.v[i];
        Eigen::Matrix<double, dim, dim> L =
          Eigen::Matrix<double, dim, dim>::Zero();
        double p_num = 0, p_den = 0;
        bool   wet = false;
        // Own layer, other layer, boundaries (Solver::nbr_layer_end).
        const std::uint32_t layer_end = nbr_layer_end[i],
                            fluid_end = nbr_fluid_end[i];
        for (std::uint32_t q = 0; q < layer_end; ++q)
          {
            // F = 0 beyond 2 h and for coincident particles.
            if (F[q] == 0.0f)
              continue;
            const std::uint32_t j    = list[q];
            const Vec<dim>      grad = double(F[q]) * (xi - ps.x[j]);
            add_outer<dim>(L, volume[j] * (ps.v[j] - vi), grad);
          }
        for (std::uint32_t q = layer_end; q < fluid_end; ++q)
          {
            if (F[q] == 0.0f)
              continue; // beyond 2 h, or coincident
            const std::uint32_t j  = list[q];
            const double        Vw = volume[j] * double(W[q]);
            p_num += Vw * ps.p[j];
            p_den += Vw;
            wet = true;
          }
        for (std::uint32_t q = fluid_end; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j   = list[q];
            const Vec<dim>      rij = xi - ps.x[j];
            if (W[q] == 0.0f || rij.squaredNorm() < 1e-24 * h0 * h0)
              continue; // beyond 2 h, or coincident
            const Vec<dim> grad = double(F[q]) * rij;
            const double   Vj   = volume[j];
            const double   w    = W[q];
            // Rough wall: no slip (P3 eq. 2.7.1); friction-free: only the
            // normal part; Coulomb: the soil slips by 1 - lambda of its
            // tangential speed.
            const Vec<dim> viB = ps.normal[j].squaredNorm() > 0
                                   ? soil_wall_velocity(i, j, vi, rij)
                                   : vi;
            add_outer<dim>(L, Vec<dim>(-Vj * viB), grad);
            p_num += Vj * ps.p[j] * w;
            p_den += Vj * w;
          }
        ps.p[i]           = wet && p_den > 0 ? p_num / p_den : pb;
        const auto &model = soil_models[ps.phase[i]];
        if (step_dt > 0)
          {
            Tensor3 L3                            = Tensor3::Zero();
            L3.template topLeftCorner<dim, dim>() = L;
            model.update(ps.stress[i], L3, step_dt);
          }
        soil_wave_speed[i] =
          model.wave_speed(DruckerPragerSoil::pressure(ps.stress[i]),
                           ps.rho[i]);
      }
  }

  template <int dim>
  void
  Solver<dim>::smooth_soil_stress()
  {
    // Stress regularisation by a linear moving-least-squares fit over the
    // soil neighbours (linear_mls_fit(); Nguyen et al. 2017, Landslides 14,
    // 69-81): collocated SPH has a zero-energy mode, rows moving in
    // alternation give no velocity gradient, that leaves a saw-tooth in the
    // stress.  The fit reproduces a linear stress field exactly (the
    // geostatic sigma' = gamma' z included).
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const std::size_t cap = nbr_cap;
    stress_scratch.resize(n);
    const auto soil = [&](const std::uint32_t j) {
      return ps.kind[j] == ParticleKind::fluid && soil_phase[ps.phase[j]];
    };
    const auto stress = [&](const std::size_t j) -> const Tensor3 & {
      return ps.stress[j];
    };
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      stress_scratch[i] = soil(std::uint32_t(i))
                            ? linear_mls_fit<dim, Tensor3>(ps,
                                                           i,
                                                           nbr.data() + i * cap,
                                                           nbr_count[i],
                                                           h0,
                                                           soil,
                                                           stress)
                            : ps.stress[i];
    ps.stress.swap(stress_scratch);
  }

  template <int dim>
  void
  Solver<dim>::smooth_pore_water()
  {
    // Linear MLS fit (linear_mls_fit(); Colagrossi & Landrini 2003, section
    // 3.4, filter the density of free water the same way) of the pore
    // water's true density t = rho / n (its pressure through the equation
    // of state) over the water particles of the same phase, pore and free
    // water (t is continuous across the ground surface, n is not).  A
    // linear field (hydrostatic, steady one-dimensional seepage) passes
    // unchanged also in the kernels truncated by walls and the free
    // surface, where a Shepard average would leave a lasting change (the
    // water in a tight soil cannot flow back to undo it, normalise_density()
    // hence leaves pore water out); the row-to-row saw-tooth of the pore
    // pressure, which a linear fit cannot carry, is removed.  Particle
    // masses do not change.
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const std::size_t cap = nbr_cap;
    thread_scratch.resize(n);
    double *rho_new = thread_scratch.data();
    // The layers of a pressure boundary that feeds the soil (pore fraction
    // below 1: a cut face of a staged region) take part as data, with the
    // true density of their prescribed pressure: the fitted field then
    // meets the boundary's.  Without them the pore water next to a cut face
    // built up a head above the face's (+13 mm at 0.2 s, +21 mm at 0.8 s
    // at 130 mm in the loose staged sheet pile) that loaded the region
    // beyond the FEM's heads.
    const double pb           = prm.background_pressure;
    const auto   true_density = [&](const std::size_t j) {
      if (ps.kind[j] == ParticleKind::pressure)
        return phase_table[ps.phase[j]].density(ps.p[j], pb);
      return ps.rho[j] / ps.porosity[j];
    };
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        rho_new[i] = ps.rho[i];
        if (ps.kind[i] != ParticleKind::fluid || soil_phase[ps.phase[i]] ||
            phase_table[ps.phase[i]].model != PhaseModel::tait_water ||
            !(ps.porosity[i] < 1.0))
          continue;
        const auto phase_i = ps.phase[i];
        const auto water   = [&](const std::uint32_t j) {
          return ps.phase[j] == phase_i &&
                 (ps.kind[j] == ParticleKind::fluid ||
                  (ps.kind[j] == ParticleKind::pressure &&
                   ps.porosity[j] < 1.0));
        };
        const double t = linear_mls_fit<dim, double>(ps,
                                                     i,
                                                     nbr.data() + i * cap,
                                                     nbr_count[i],
                                                     h0,
                                                     water,
                                                     true_density);
        if (t > 0)
          rho_new[i] = ps.porosity[i] * t;
      }
    ps.rho.swap(thread_scratch);
  }

  template <int dim>
  void
  Solver<dim>::diffuse_pore_water(const double step_dt)
  {
    // delta-SPH term of the continuity equation (Molteni & Colagrossi 2009;
    // Antuono et al. 2010, eq. 10) for the pore water's true density t =
    // rho / n, over the water particles of the same phase in the kernel:
    //   dt_i/dt += 2 delta h c0 sum_j V_j psi_ij (x_j - x_i).grad_i W_ij
    //                                          / |x_j - x_i|^2,
    //   psi_ij = (t_j - t_i) - (G_i + G_j).(x_j - x_i) / 2,
    // G the renormalised gradient of t (Randles & Libersky 1996):
    //   G_i = M_i^-1 sum_j V_j (t_j - t_i) grad_i W_ij,
    //   M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij,
    // so that psi vanishes for a linear t also in a kernel truncated by a
    // wall or the free surface: the hydrostatic pore water and a steady
    // one-dimensional seepage stay as they are, and on a smooth field the
    // term is of order h^2 (a fourth-order dissipation).  A row-to-row
    // saw-tooth of t, which the symmetric pressure gradient does not see
    // (its G is zero), decays at a rate of order delta c0 / h.  With grad_i
    // W_ij = F_ij r_ij, r_ij = x_i - x_j (pair_f of the continuity pass):
    // (x_j - x_i).grad_i W_ij / |r_ij|^2 = -F_ij.  Applied to rho = n t
    // with the step's porosity; masses do not change.
    using Mat               = Eigen::Matrix<double, dim, dim>;
    const std::size_t n     = ps.size();
    const double      h0    = prm.h_factor * prm.dp;
    const std::size_t cap   = nbr_cap;
    const double      delta = prm.pore_water_density_diffusion;
    // Gradients for all water particles (the free water beside the ground
    // is data for the pore water's psi); only the pore water (n < 1) is
    // diffused.  The layers of a pressure boundary take part as data with
    // the true density of their prescribed pressure (as in
    // smooth_pore_water()), so that the diffused field meets the
    // boundary's instead of flattening the pore water's approach to it;
    // their gradient is taken as the particle's own.
    const double pb = prm.background_pressure;
    pore_data.resize(n);
    PoreDatum *D = pore_data.data();
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        PoreDatum &d = D[i];
        d.x          = ps.x[i];
        d.G.setZero();
        d.V            = ps.m[i] / ps.rho[i];
        d.t            = 0.0;
        d.phase        = -1;
        const auto &ph = phase_table[ps.phase[i]];
        if (ph.model != PhaseModel::tait_water)
          continue;
        if (ps.kind[i] == ParticleKind::fluid)
          {
            d.t     = ps.rho[i] / ps.porosity[i];
            d.phase = ps.phase[i];
          }
        else if (ps.kind[i] == ParticleKind::pressure)
          {
            d.t     = ph.density(ps.p[i], pb);
            d.phase = ps.phase[i];
          }
      }
    const auto water = [&](const std::size_t i) {
      return ps.kind[i] == ParticleKind::fluid && D[i].phase >= 0;
    };
    // Pairs of i's own fluid layer [0, nbr_layer_end) and of the layer
    // group [nbr_fluid_end, nbr_count) (walls have no phase here) that are
    // water of i's phase.
    const auto each_water_pair = [&](const std::size_t i, const auto &visit) {
      const std::uint32_t *list = nbr.data() + i * cap;
      const float         *F    = pair_f.data() + i * cap;
      const std::int32_t   phi  = D[i].phase;
      for (std::uint32_t q = 0; q < nbr_layer_end[i]; ++q)
        if (F[q] != 0.0f && D[list[q]].phase == phi)
          visit(D[list[q]], double(F[q]), false);
      for (std::uint32_t q = nbr_fluid_end[i]; q < nbr_count[i]; ++q)
        if (F[q] != 0.0f && D[list[q]].phase == phi)
          visit(D[list[q]], double(F[q]), true);
    };
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!water(i))
          continue;
        const Vec<dim> xi = D[i].x;
        const double   ti = D[i].t;
        Mat            M  = Mat::Zero();
        Vec<dim>       S  = Vec<dim>::Zero();
        each_water_pair(i, [&](const PoreDatum &dj, const double F, bool) {
          const Vec<dim> rij  = xi - dj.x;
          const Vec<dim> grad = F * dj.V * rij;
          M -= grad * rij.transpose();
          S += (dj.t - ti) * grad;
        });
        // S = M g for a linear field t = g.x (M symmetric); a near
        // singular M (a corner with few neighbours) gives no gradient.
        // (Writes only D[i].G, which this pass does not read.)
        if (std::abs(M.determinant()) > 0.25)
          D[i].G = M.inverse() * S;
      }
    std::vector<double> &rho_new = diffusion_scratch;
    rho_new.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        rho_new[i] = ps.rho[i];
        if (!water(i) || !(ps.porosity[i] < 1.0))
          continue;
        const Vec<dim> xi  = D[i].x;
        const double   ti  = D[i].t;
        const Vec<dim> Gi  = D[i].G;
        double         sum = 0;
        each_water_pair(
          i,
          [&](const PoreDatum &dj, const double F, const bool layer) {
            const Vec<dim> xji = dj.x - xi;
            const Vec<dim> Gj  = layer ? Gi : dj.G;
            const double   psi = (dj.t - ti) - 0.5 * (Gi + Gj).dot(xji);
            sum -= dj.V * psi * F;
          });
        const double dtdt = 2.0 * delta * h0 * sound_speed[ps.phase[i]] * sum;
        rho_new[i]        = ps.porosity[i] * (ti + step_dt * dtdt);
      }
    ps.rho.swap(rho_new);
  }

  template <int dim>
  void
  Solver<dim>::soil_stress_gradients()
  {
    // grad sigma_i = G_i^-1 sum_j V_j (sigma_j - sigma_i) (x) grad_i W_ij,
    // G_i = sum_j V_j grad_i W_ij (x) (x_j - x_i), over the soil neighbours
    // (the kernel-gradient correction of Bonet & Lok 1999, CMAME 180, eq.
    // 36): exact for a linear stress field also in a truncated kernel.  A
    // particle with a near singular G (a corner with few neighbours) keeps
    // the uncorrected sum.
    using Mat             = Eigen::Matrix<double, dim, dim>;
    const std::size_t n   = ps.size();
    const std::size_t cap = nbr_cap;
    stress_gradient.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid || !soil_phase[ps.phase[i]])
          continue;
        const std::uint32_t *list = nbr.data() + i * cap;
        const float         *F    = pair_f.data() + i * cap;
        // Only the continuation in soil_interactions() reads the gradient:
        // particles with no boundary particle within 2 h that carries it
        // skip it.  (Until 25 December only wall particles counted here,
        // while the side layers of pressure boundaries carried the
        // continued stress too: a soil particle next to a staged region's
        // cut face but 2 h or more from every wall read a gradient left
        // over from an earlier step, or never set.)
        bool by_wall = false;
        for (std::uint32_t q = nbr_fluid_end[i]; q < nbr_count[i] && !by_wall;
             ++q)
          by_wall = F[q] != 0.0f && continues_soil_stress(list[q]);
        if (!by_wall)
          continue;
        const Vec<dim> xi = ps.x[i];
        const Mat      si = ps.stress[i].template topLeftCorner<dim, dim>();
        Mat            G  = Mat::Zero();
        std::array<Mat, dim> S;
        for (auto &Sk : S)
          Sk.setZero();
        // The soil layer is [0, nbr_layer_end) of the list.
        for (std::uint32_t q = 0; q < nbr_layer_end[i]; ++q)
          {
            const std::uint32_t j = list[q];
            // F = 0 beyond 2 h and for coincident particles.
            if (F[q] == 0.0f)
              continue;
            const Vec<dim> rij  = xi - ps.x[j];
            const Vec<dim> grad = double(F[q]) * volume[j] * rij;
            G -= grad * rij.transpose();
            const Mat ds = ps.stress[j].template topLeftCorner<dim, dim>() - si;
            for (int k = 0; k < dim; ++k)
              S[k] += grad[k] * ds;
          }
        // grad_k sigma = sum_l (G^-1)_{kl} S_l
        Mat Ginv = Mat::Identity();
        if (std::abs(G.determinant()) > 0.25)
          Ginv = G.inverse();
        for (int k = 0; k < dim; ++k)
          {
            Mat g = Mat::Zero();
            for (int l = 0; l < dim; ++l)
              g += Ginv(k, l) * S[l];
            stress_gradient[i][k] = g;
          }
      }
  }

  template <int dim>
  void
  Solver<dim>::soil_interactions()
  {
    // a_i = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) . grad_i W_ij
    //       - m_j Pi_ij grad_i W_ij                (soil neighbours)
    //       - sum_f V_f (p_f - p_i) grad_i W_if / rho_s   (pore pressure)
    //       + g.
    // The stress term is P3 eq. 2.3.17 with the effective stress and the
    // partial density (Bui et al. 2008, eq. 30).  Against stress noise a
    // Monaghan artificial viscosity with the soil's P-wave speed (Bui et al.
    // 2008, eq. 41); no artificial stress: a cohesionless Drucker-Prager
    // cone with alpha < sqrt(3)/2 keeps every principal stress compressive
    // (tension cut-off to the apex), and the tensile instability of SPH
    // needs a tensile principal stress (Gray, Monaghan & Swift 2001).
    // The pore-pressure gradient in difference form -(1-n) grad p /
    // rho_bar_s = -grad p / rho_s vanishes for a uniform p however the
    // neighbourhood is truncated.
    // Walls (and the layers of pressure boundaries, a filter the water
    // passes and the soil does not): a mirror particle with the stress
    // R sigma_i R, R = I - 2 n n^T, so that the shear across the wall
    // cancels (friction-free) and the normal stress pushes back.
    using Mat             = Eigen::Matrix<double, dim, dim>;
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const std::size_t cap = nbr_cap;
    const auto        av  = prm.soil_artificial_viscosity;
    soil_stress_gradients();
    // sigma_j / rho_j^2 once per soil particle, not once per pair (a
    // division and a strided gather of the 3 x 3 stress in the pair loop;
    // the same values to the last bit).
    stress_over_rho2.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.kind[i] == ParticleKind::fluid && soil_phase[ps.phase[i]])
        stress_over_rho2[i] =
          Mat(ps.stress[i].template topLeftCorner<dim, dim>()) /
          (ps.rho[i] * ps.rho[i]);
    const Mat *S_R = stress_over_rho2.data();
#pragma omp parallel for schedule(dynamic, 128) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid || !soil_phase[ps.phase[i]])
          continue;
        const std::uint32_t *list  = nbr.data() + i * cap;
        const float         *F     = pair_f.data() + i * cap;
        const Vec<dim>       xi    = ps.x[i];
        const Vec<dim>       vi    = ps.v[i];
        const double         rhoi  = ps.rho[i];
        const double         rho_s = phase_table[ps.phase[i]].rho0;
        const double         pi    = ps.p[i];
        const double         ci    = soil_wave_speed[i];
        const Mat si   = ps.stress[i].template topLeftCorner<dim, dim>();
        const Mat si_r = S_R[i];
        Vec<dim>  acc  = Vec<dim>::Zero();
        Vec<dim>  gp   = Vec<dim>::Zero(); // sum V (p_j - p_i) grad W
        bool      wet  = false;
        // Own layer, other layer, boundaries (Solver::nbr_layer_end).
        const std::uint32_t layer_end = nbr_layer_end[i],
                            fluid_end = nbr_fluid_end[i];
        for (std::uint32_t q = 0; q < layer_end; ++q)
          {
            if (F[q] == 0.0f)
              continue; // beyond 2 h, or coincident
            const std::uint32_t j    = list[q];
            const Vec<dim>      rij  = xi - ps.x[j];
            const double        r2   = rij.squaredNorm();
            const Vec<dim>      grad = double(F[q]) * rij;
            const double        rhoj = ps.rho[j];
            acc += ps.m[j] * (si_r + S_R[j]) * grad;
            const double vdotr = (vi - ps.v[j]).dot(rij);
            acc -= ps.m[j] *
                   av.pi(vdotr,
                         r2,
                         h0,
                         0.5 * (ci + soil_wave_speed[j]),
                         0.5 * (rhoi + rhoj)) *
                   grad;
          }
        for (std::uint32_t q = layer_end; q < fluid_end; ++q)
          {
            if (F[q] == 0.0f)
              continue;
            const std::uint32_t j = list[q];
            gp += volume[j] * (ps.p[j] - pi) * (double(F[q]) * (xi - ps.x[j]));
            wet = true;
          }
        for (std::uint32_t q = fluid_end; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j = list[q];
            if (F[q] == 0.0f)
              continue; // beyond 2 h, or coincident
            const Vec<dim> rij  = xi - ps.x[j];
            const double   r2   = rij.squaredNorm();
            const Vec<dim> grad = double(F[q]) * rij;
            const double   Vj   = volume[j];
            // A wall particle carries the soil's stress field continued
            // linearly to its position (the corrected gradient of
            // soil_stress_gradients()) and reflected, R = I - 2 n n^T, so
            // that the shear across the wall cancels (friction-free): beside
            // or below the soil it then supports the soil as the soil it
            // replaces would.  A constant mirror sigma_i misses the
            // geostatic gradient: the particles next to a side wall must
            // then carry a steeper gradient, +5 % on sigma'_v in a column
            // 8 particles wide, and the difference feeds the saw-tooth
            // (worst 23 % -> 6.5 %, soil_column_test.cc).  The layers of a
            // pressure boundary keep the mirror sigma_i: continued there,
            // the Darcy column's seepage went from -1.7 % to +7.8 % off k i
            // with ten times the soil's velocity noise.
            const Vec<dim> nB = ps.normal[j];
            // A rough wall keeps the shear (no reflection), a friction-free
            // one reflects it; a Coulomb wall keeps the fraction lambda of
            // it (wall_shear_fraction).
            const double lambda = wall_shear_fraction(j, si, nB);
            const Mat    R      = Mat::Identity() - 2.0 * nB * nB.transpose();
            Mat          sw     = si;
            // Continued also into a side layer (a pressure boundary with a
            // horizontal normal, the cut face of a staged hand-off region):
            // there the mirror sigma_i misses the geostatic gradient as a
            // side wall's would.  A wall above the soil (normal pointing
            // down) only if SolverParameters::soil_stress_into_ceilings.
            if (continues_soil_stress(j))
              for (int k = 0; k < dim; ++k)
                sw -= rij[k] * stress_gradient[i][k];
            // Beyond the soil's free surface (a wall above the ground beside
            // a tank wall) the continued field turns tensile: there is no
            // soil there, and the wall particle is left out as empty space.
            if (sw.trace() < 0)
              acc += Vj * (si + lambda * sw + (1.0 - lambda) * (R * sw * R)) /
                     rhoi * grad;
            const Vec<dim> viB = nB.squaredNorm() > 0
                                   ? soil_wall_velocity(j, vi, rij, lambda)
                                   : vi;
            acc -= rhoi * Vj * av.pi(viB.dot(rij), r2, h0, ci, rhoi) * grad;
            gp += Vj * (ps.p[j] - pi) * grad;
          }
        if (wet)
          acc -= gp / rho_s;
        ps.a[i]      = acc + prm.gravity;
        ps.v_xsph[i] = Vec<dim>::Zero();
      }
  }

  template <int dim>
  void
  Solver<dim>::kick_with_drag(const double half_dt, const bool closing)
  {
    // Half kick v += dt/2 a with the drag f = n^2 rho_w g / k (v_s - v_w)
    // (P3 eqs. 2.5.1-2.5.2) relaxed exactly (relax_drag_exactly, drag.h):
    // each particle forms a two-body mixture with the other layer
    // interpolated at its position (Shepard partial density, velocity and
    // acceleration, P3 eq. 2.1.5); the mixture keeps its
    // momentum plus the external impulse, the slip relaxes as
    // exp(-lambda dt).  No time-step limit for any k: for lambda dt >> 1 the
    // slip is Darcy's.  All particles are updated from the velocities
    // before the kick (Jacobi), so the result does not depend on the order.
    //
    // Between a step's closing kick and the next step's opening kick only
    // the velocities change (the pair list, volumes, masses, accelerations
    // and permeabilities are those of the same force evaluation), so the
    // closing kick keeps its terms (drag_terms) and the opening kick
    // gathers only the other layer's velocity: it no longer sums the own
    // layer's coverage nor gathers the other layer's masses, accelerations
    // and permeabilities.  The result is the same to the last bit as
    // evaluating the terms again (the capillary rise's diagnostics and
    // checkpoint compared); the soil block of `seepfail bench sph` spends
    // 0.8 ms less of its 34 ms step in the kicks.
    using K               = CubicSplineKernel<dim>;
    const std::size_t n   = ps.size();
    const double      h0  = prm.h_factor * prm.dp;
    const double      w0  = K::value(0.0, h0);
    const std::size_t cap = nbr_cap;
    // The water's density, for the drag of every pore fluid.
    double water_rho0 = 1000.0;
    for (const auto &ph : phase_table)
      if (ph.model == PhaseModel::tait_water)
        {
          water_rho0 = ph.rho0;
          break;
        }
    // Every pore fluid water of that density dragging fully (no gas phase,
    // the shipped soil cases without bubbles): a soil particle's loops then
    // skip the per-pair look-up of the neighbour's phase, whose outcome is
    // known (the drag factor's mean is exactly 1, rho_w the water's); the
    // same sums in the same order, so the same bits.
    bool plain_water = true;
    for (std::size_t k = 0; k < phase_table.size(); ++k)
      if (!soil_phase[k] && (phase_table[k].model != PhaseModel::tait_water ||
                             phase_table[k].soil_drag_factor != 1.0 ||
                             phase_table[k].rho0 != water_rho0))
        plain_water = false;
    kick_scratch.resize(n);
    const bool reuse = !closing && drag_terms_valid && drag_terms.size() == n;
    drag_terms_valid = false;
    if (closing)
      drag_terms.resize(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (ps.kind[i] != ParticleKind::fluid)
          {
            kick_scratch[i] = ps.v[i];
            continue;
          }
        const auto &ph_i   = phase_table[ps.phase[i]];
        const bool  soil_i = soil_phase[ps.phase[i]];
        Vec<dim>    v_new  = ps.v[i] + half_dt * ps.a[i];
        // A pore fluid drags with the skeleton by its soil_drag_factor
        // (materials.h): the water by 1, a gas by its choice (0: none).
        const bool drags = soil_i || ph_i.soil_drag_factor > 0;
        if (!drags)
          {
            kick_scratch[i] = v_new;
            continue;
          }
        const std::uint32_t *list = nbr.data() + i * cap;
        const float         *W    = pair_w.data() + i * cap;
        // Own layer, other layer, boundaries (Solver::nbr_layer_end).
        const std::uint32_t layer_end = nbr_layer_end[i],
                            fluid_end = nbr_fluid_end[i];
        // Relaxes the slip of i and the other layer (velocity v_o), given
        // the terms d, into v_new.
        const auto relax = [&](const DragTerms &d, const Vec<dim> &v_o) {
          Vec<dim> v_s = soil_i ? ps.v[i] : v_o, v_f = soil_i ? v_o : ps.v[i];
          const Vec<dim> a_s = soil_i ? ps.a[i] : d.a_other,
                         a_f = soil_i ? d.a_other : ps.a[i];
          const double rs    = soil_i ? ps.rho[i] : d.rho_other,
                       rf    = soil_i ? d.rho_other : ps.rho[i];
          relax_drag_exactly<dim>(rs, rf, d.beta, v_s, v_f, a_s, a_f, half_dt);
          v_new = soil_i ? v_s : v_f;
        };
        if (reuse)
          {
            const DragTerms &d = drag_terms[i];
            if (d.active)
              {
                // The velocity sum of the closing kick's loop, term for
                // term.
                Vec<dim>   v_sum     = Vec<dim>::Zero();
                const bool by_factor = soil_i && !plain_water;
                for (std::uint32_t q = layer_end; q < fluid_end; ++q)
                  {
                    if (W[q] == 0.0f)
                      continue;
                    const std::uint32_t j = list[q];
                    if (by_factor &&
                        !(phase_table[ps.phase[j]].soil_drag_factor > 0))
                      continue;
                    v_sum += (volume[j] * double(W[q])) * ps.v[j];
                  }
                relax(d, Vec<dim>(v_sum / d.s_other));
              }
            kick_scratch[i] = v_new;
            continue;
          }
        // The drag n^2 rho_w g / k is the water's, for every pore fluid
        // (scaled by the fluid's factor): rho_w is the water's density.
        double s_other = 0, rho_other = 0, k_sum = 0, f_sum = 0,
               rho_w0 =
                 ph_i.model == PhaseModel::tait_water ? ph_i.rho0 : water_rho0;
        double    s_fluid = soil_i ? 0.0 : volume[i] * w0;
        Vec<dim>  v_sum = Vec<dim>::Zero(), a_sum = Vec<dim>::Zero();
        DragTerms d;
        if (!soil_i)
          for (std::uint32_t q = 0; q < layer_end; ++q)
            s_fluid += volume[list[q]] * double(W[q]);
        for (std::uint32_t q = layer_end; q < fluid_end; ++q)
          {
            if (W[q] == 0.0f)
              continue; // beyond 2 h
            const std::uint32_t j  = list[q];
            const double        w  = W[q];
            const double        vw = volume[j] * w;
            if (soil_i && plain_water)
              f_sum += vw; // the factor 1 (the same bits as vw * 1.0)
            else if (soil_i)
              {
                const auto &ph_j = phase_table[ps.phase[j]];
                if (!(ph_j.soil_drag_factor > 0))
                  continue; // a pore fluid without drag (a free gas)
                if (ph_j.model == PhaseModel::tait_water)
                  rho_w0 = ph_j.rho0;
                f_sum += vw * ph_j.soil_drag_factor;
              }
            s_other += vw;
            rho_other += ps.m[j] * w;
            v_sum += vw * ps.v[j];
            a_sum += vw * ps.a[j];
            if (!soil_i) // a soil particle's k is its own
              k_sum += vw * ps.permeability[j];
          }
        if (s_other > 0 && rho_other > 0)
          {
            const double k = soil_i ? ps.permeability[i] : k_sum / s_other;
            // Toward the edge of the soil the drag fades with the soil's
            // coverage of the fluid particle's kernel.
            const double chi =
              soil_i ? 1.0 : std::min(1.0, s_other / (full_coverage * s_fluid));
            // The factor of the pore fluid: its own, or for a soil particle
            // the mean over its pore-fluid neighbours (exactly 1 with water
            // alone).
            const double factor =
              soil_i ? f_sum / s_other : ph_i.soil_drag_factor;
            d.beta = chi * factor * drag_coefficient(ps.porosity[i], rho_w0, k);
            d.a_other = a_sum / s_other;
            d.s_other = s_other;
            // The other layer's partial density as a Shepard average, like
            // its velocity and acceleration: a raw kernel sum is truncated
            // next to walls, pressure layers and the soil's edge, so that the
            // two sides of the exchange would see mixtures of different
            // composition; their mixture impulses dt (rho_s a_s + rho_f
            // a_f) / (rho_s + rho_f) then differ and leave a slip of order
            // dt |a| independent of k (darcy_column_test.cc, side walls: q
            // = 1.5e-7 m/s for k i = 5e-11 m/s, +294 % at k = 1e-7 m/s;
            // -1.5 % with this average).  The drag fades there by chi.
            d.rho_other = rho_other / s_other;
            d.active    = true;
            relax(d, Vec<dim>(v_sum / s_other));
          }
        if (closing)
          drag_terms[i] = d;
        kick_scratch[i] = v_new;
      }
    drag_terms_valid = closing;
    ps.v.swap(kick_scratch);
  }

#define SEEPFAIL_SOIL_INSTANTIATE(D)                   \
  template void Solver<D>::soil_porosity(bool);        \
  template void Solver<D>::soil_stress(double);        \
  template void Solver<D>::soil_interactions();        \
  template void Solver<D>::smooth_soil_stress();       \
  template void Solver<D>::smooth_pore_water();        \
  template void Solver<D>::diffuse_pore_water(double); \
  template void Solver<D>::soil_stress_gradients();    \
  template void Solver<D>::kick_with_drag(double, bool);
  SEEPFAIL_SOIL_INSTANTIATE(2)
  SEEPFAIL_SOIL_INSTANTIATE(3)
#undef SEEPFAIL_SOIL_INSTANTIATE
} // namespace seepfail::sph
