/**
 * @file benchmark.h
 * @brief `seepfail bench fem`: cost of the steady nonlinear seepage solve on
 *        the sheet-pile tank against one linear Poisson solve on the same
 *        mesh, over refinement levels; and the 3D recharge box of issue 3
 *        (a transient case to time beside a finite-difference code).
 */
#ifndef SEEPFAIL_FEM_BENCHMARK_H
#define SEEPFAIL_FEM_BENCHMARK_H

#include <deal.II/base/mpi.h>

#include <ostream>
#include <string>

namespace seepfail::fem
{
  /** @brief What `seepfail bench fem` runs. */
  struct FemBenchmarkOptions
  {
    /** "tank" (sheet-pile tank, steady) or "box3d" (3D recharge box). */
    std::string  case_name = "tank";
    unsigned int max_level = 3; ///< tank: levels 0..max_level
    /** tank: the steady solver ("newton" or "pseudo time"). */
    std::string steady_method = "newton";
    /** tank: the AMG settings of the earlier code (Falgout coarsening,
     *  classical interpolation, no truncation, rebuilt every solve). */
    bool old_amg = false;
    /** tank, newton: nested iteration, i.e. solve on the level-0 mesh and
     *  refine all cells level by level, re-solving from the carried-over
     *  solution (Adaptive refinement with Refine fraction = 1). */
    bool         nested = false;
    unsigned int cells  = 105000; ///< box3d: about this many cells
    /** box3d: the nonlinear iteration of each step, "picard" or "newton"
     *  (the faster here: 147 against 871 iterations, 74-99 s against 426 s
     *  at 105 456 cells) */
    std::string transient_method = "newton";
    /** box3d: largest change of psi per iteration [m] (Maximum update;
     *  negative: the case's 0.5 m, 0: none) */
    double max_update = -1;
  };

  /**
   * @brief Tank: the sheet-pile tank (800 x 300 mm, D = 50 mm, 10 mm cells
   *        at level 0, 2^-level finer) at levels 0..max_level, one table row
   *        per level: DoFs, Newton/Picard iterations, linear solves, AMG
   *        setups, mean Krylov iterations per solve, wall time of the
   *        nonlinear steady solve, wall time of one linear (saturated)
   *        Poisson solve, ratio.  Box3d: cells, DoFs, wall time, Picard and
   *        Krylov iterations, water-balance error.  Collective over @p comm;
   *        rank 0 prints.
   */
  void
  run_fem_benchmark(const FemBenchmarkOptions &options,
                    std::ostream              &out,
                    MPI_Comm                   comm);
} // namespace seepfail::fem

#endif
