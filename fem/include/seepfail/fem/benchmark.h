/**
 * @file benchmark.h
 * @brief `seepfail bench fem`: cost of the steady nonlinear seepage solve on
 *        the sheet-pile tank against one linear Poisson solve on the same
 *        mesh, over refinement levels.
 */
#ifndef SEEPFAIL_FEM_BENCHMARK_H
#define SEEPFAIL_FEM_BENCHMARK_H

#include <deal.II/base/mpi.h>

#include <ostream>

namespace seepfail::fem
{
  /**
   * @brief Run the sheet-pile tank (800 x 300 mm, D = 50 mm, 10 mm cells at
   *        level 0, 2^-level finer) at levels 0..@p max_level and print one
   *        table row per level: DoFs, pseudo-steps, Picard iterations, mean
   *        AMG-CG iterations per solve, wall time of the nonlinear steady
   *        solve, wall time of one linear (saturated) Poisson solve, ratio.
   *        Collective over @p comm; rank 0 prints.
   */
  void
  run_fem_benchmark(unsigned int max_level, std::ostream &out, MPI_Comm comm);
} // namespace seepfail::fem

#endif
