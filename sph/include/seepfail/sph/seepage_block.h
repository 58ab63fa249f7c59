/**
 * @file seepage_block.h
 * @brief A saturated soil block with steady upward seepage, ready to run:
 *        the set-up shared by the upward-seepage check
 *        (tests/sph/upward_seepage_test.cc) and the soil-water case of
 *        `seepfail bench sph`.
 *
 * A soil block L x H (2D) between friction-free side walls, the water
 * layer superposed on it (P3 Fig. 2.5.1) and Hw of free water above; water
 * enters through an open pressure boundary below (a filter the soil does
 * not pass) and leaves through one at the top.  The layers carry the steady
 * pressure p(y) = rho_w g (H + Hw - y) + i rho_w g (H - y) below the soil
 * surface (head drop i H across the soil) and the hydrostatic field above
 * it; the soil starts at sigma'_v = (gamma' - i gamma_w)(H - y) (zero
 * above the critical gradient i_cr = (1 - n)(G_s - 1), Terzaghi 1943) and
 * K0 = 1 - sin phi laterally, everything at rest.
 */
#ifndef SEEPFAIL_SPH_SEEPAGE_BLOCK_H
#define SEEPFAIL_SPH_SEEPAGE_BLOCK_H

#include <seepfail/sph/solver.h>

#include <vector>

namespace seepfail::sph
{
  /** @brief Geometry and loading of the block. */
  struct SeepageBlockOptions
  {
    double L          = 0.05;  ///< width [m]
    double H          = 0.1;   ///< soil height [m]
    double Hw         = 0.03;  ///< free water above the soil [m]
    double dp         = 0.005; ///< particle spacing [m]
    double i_over_icr = 0.5;   ///< upward gradient / critical gradient [-]
    double av_alpha   = 0.02;  ///< artificial viscosity of the water [-]
  };

  /** @brief The prepared block: what a Solver<2> is built from. */
  struct SeepageBlock
  {
    SolverParameters<2>          prm;
    std::vector<PhaseProperties> phases;    ///< water (0), soil (1)
    ParticleSet<2>               particles; ///< in the steady state
    double                       i_cr = 0;  ///< (1 - n0)(G_s - 1) [-]
  };

  /** @brief The block for @p water and @p soil (a soil phase named "soil"),
   *         gravity -9.81 m/s^2 along y. */
  SeepageBlock
  upward_seepage_block(const SeepageBlockOptions &options,
                       const PhaseProperties     &water,
                       const PhaseProperties     &soil);
} // namespace seepfail::sph

#endif
