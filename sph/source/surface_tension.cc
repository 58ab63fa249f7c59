// Surface tension between fluid phases as a capillary stress (Lafaurie et
// al. 1994, J. Comput. Phys. 113: 134-147) in the SPH form of Hu & Adams
// (2006, J. Comput. Phys. 213: 844-861, section 2.3), from the phases'
// `Surface tension` entries.
//
// Why not the seed's cohesion (P3 eq. 3.2.1, the `Cohesion` entry): its
// pair term 2a sum_j m_j grad_i W_ij has the form of the pressure term
// -sum_j m_j (p_i + p_j) / (rho_i rho_j) grad_i W_ij at a uniform pressure
// p = a rho^2, so the fluid builds that pressure and the two cancel particle
// by particle whatever the shape: no surface tension.  Measured on a water
// drop without gravity (R = 10 mm, dp = 1 mm, a set for 0.0728 N/m), its
// ellipticity crept instead of oscillating.  Giving the attraction another
// kernel than the pressure's (Nugent & Posch 2000 use a longer range) does
// give a tension, sigma = a rho^2 (M_c - M) / 2 with the kernels' first
// absolute moments M = int |x_1| W (from the pair virial of a flat
// surface), but through a pair potential with a minimum: the particles
// lock into a lattice whose shear stiffness, of order a rho^2 ~ 2 sigma /
// h, exceeds the capillary stress sigma / R once R > h; measured (S^2 w(S)
// as the attraction's kernel, R = 7.7 h), the drop stopped at a fixed
// ellipticity instead of rounding.  The capillary stress acts only where
// the colour function changes and has no bulk stiffness.
//
// With C the indicator of particle i's phase among the fluid phases (soil,
// walls and pressure layers not counted), its gradient at i
//   g_i = sum_j V_j (C_j - C_i) grad_i W_ij = -sum_{j of another phase}
//         V_j grad_i W_ij
// (the sign is immaterial: the stress is quadratic in g; on a flat lattice
// interface sum V |g| across it is 1.01) and the capillary stress
//   Pi_i = sigma_i / |g_i| (|g_i|^2 I - g_i g_i^T)
// (Lafaurie et al. 1994: a tension sigma |g| along the interface,
// none across it).  Its divergence is sigma kappa n |g|, the Young-Laplace
// jump sigma / R across a circle (2D).  The momentum term is the divergence
// in the pressure term's symmetric form,
//   (dv_i/dt)_s = 1 / rho_i sum_j V_j (Pi_i + Pi_j) grad_i W_ij,
// over the fluid neighbours, antisymmetric per pair (momentum conserved;
// tests/sph/conservation_test.cc).  Hu & Adams's traceless form (I / d
// instead of I) has the same divergence in the continuum but a compressive
// stress sigma |g| / 2 across the interface, which the pressure there must
// drop by: measured on the drop of tests/sph/surface_tension_test.cc, the
// Laplace jump 95 and 77 % of sigma / R at dp = R/10 and R/20 against 104
// and 95 % with this form (the period, though, 8 and 2 % short against 13
// and 10 %; with 1 kPa of background pressure both).  Either way the
// background pressure must cover the tension along the interface, up to
// about 0.45 sigma / dp, and the noise: at 100 Pa the interface's
// particles separated (a 13 % gap in number density) and the jump fell to
// 54 % at R/20; at R/40, 69 % with 1 kPa and 103 % with sigma / dp = 4
// kPa (validate() in case_description.cc asks for sigma / dp).
//
// sigma_i is the tension of the interface between i's phase and the
// others: the sum of the two phases' entries, averaged over i's
// other-phase neighbours by volume when there are more than two fluid
// phases.  A free surface (no particles beyond it) gets no tension.
#include <seepfail/sph/kernel.h>
#include <seepfail/sph/solver.h>

#include <cmath>

namespace seepfail::sph
{
  template <int dim>
  void
  Solver<dim>::surface_tension()
  {
    using K                      = CubicSplineKernel<dim>;
    using Mat                    = Eigen::Matrix<double, dim, dim>;
    const std::size_t n          = ps.size();
    const std::size_t cap        = nbr_cap;
    const bool        variable_h = prm.variable_smoothing_length;
    const double      h_const    = prm.h_factor * prm.dp;
    surface_stress.resize(n);
    const auto takes_part = [&](const std::size_t j) {
      return ps.kind[j] == ParticleKind::fluid && !soil_phase[ps.phase[j]];
    };
    const auto grad_w = [&](const std::size_t i, const std::size_t j) {
      const Vec<dim> rij = ps.x[i] - ps.x[j];
      const double   r2  = rij.squaredNorm();
      const double   hij = variable_h ? 0.5 * (ps.h[i] + ps.h[j]) : h_const;
      if (r2 >= 4.0 * hij * hij || r2 < 1e-24 * hij * hij)
        return Vec<dim>(Vec<dim>::Zero());
      const double r = std::sqrt(r2);
      return Vec<dim>(K::derivative(r, hij) / r * rij);
    };
    // The stress at each particle.
#pragma omp parallel for schedule(dynamic, 128) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        surface_stress[i].setZero();
        if (!takes_part(i))
          continue;
        const std::uint8_t   phi     = ps.phase[i];
        const std::uint32_t *list    = nbr.data() + i * cap;
        Vec<dim>             g       = Vec<dim>::Zero();
        double               v_other = 0, sigma_other = 0;
        for (std::uint32_t q = 0; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j = list[q];
            if (!takes_part(j) || ps.phase[j] == phi)
              continue;
            const double Vj = ps.m[j] / ps.rho[j];
            g -= Vj * grad_w(i, j);
            v_other += Vj;
            sigma_other += Vj * phase_table[ps.phase[j]].surface_tension;
          }
        const double sigma = phase_table[phi].surface_tension +
                             (v_other > 0 ? sigma_other / v_other : 0.0);
        const double g_norm = g.norm();
        const double h_i    = variable_h ? ps.h[i] : h_const;
        if (sigma <= 0 || g_norm * h_i < 1e-6)
          continue;
        surface_stress[i] =
          sigma / g_norm *
          (Mat::Identity() * (g_norm * g_norm) - g * g.transpose());
      }
      // Its divergence.
#pragma omp parallel for schedule(dynamic, 128) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!takes_part(i))
          continue;
        const std::uint32_t *list = nbr.data() + i * cap;
        Vec<dim>             f    = Vec<dim>::Zero();
        for (std::uint32_t q = 0; q < nbr_count[i]; ++q)
          {
            const std::uint32_t j = list[q];
            if (!takes_part(j))
              continue;
            const Mat s = surface_stress[i] + surface_stress[j];
            if (s.isZero(0.0))
              continue;
            f += (ps.m[j] / ps.rho[j]) * (s * grad_w(i, j));
          }
        ps.a[i] += f / ps.rho[i];
      }
  }

  template void
  Solver<2>::surface_tension();
  template void
  Solver<3>::surface_tension();
} // namespace seepfail::sph
