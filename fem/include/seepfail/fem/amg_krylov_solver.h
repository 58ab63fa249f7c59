/**
 * @file amg_krylov_solver.h
 * @brief CG or GMRES preconditioned by hypre BoomerAMG, on a PETSc KSP that
 *        lives as long as the matrix, so that the AMG hierarchy can be kept
 *        over several solves while the matrix changes little (Picard and
 *        Newton iterations of the Richards solver).
 *
 * The AMG hierarchy is rebuilt when the caller forbids reuse, or when a
 * solve with the kept hierarchy took clearly more iterations than the solve
 * right after the last rebuild (the matrix has drifted away from it).
 */
#ifndef SEEPFAIL_FEM_AMG_KRYLOV_SOLVER_H
#define SEEPFAIL_FEM_AMG_KRYLOV_SOLVER_H

#include <deal.II/base/mpi.h>

#include <petscksp.h>

#include <string>

namespace seepfail::fem
{
  /** @brief BoomerAMG settings (case file `subsection Linear solver`). */
  struct AMGSettings
  {
    double strong_threshold = 0.25; ///< [-], 0.25 suits 2D scalar problems
    /** hypre coarsening: Falgout | HMIS | PMIS (PETSc names) */
    std::string coarsening = "HMIS";
    /** hypre interpolation: classical | ext+i | standard (PETSc names) */
    std::string  interpolation      = "ext+i";
    unsigned int aggressive_levels  = 0;    ///< levels of aggressive coarsening
    unsigned int max_interp_entries = 4;    ///< P_max, 0: no truncation
    bool         reuse              = true; ///< keep the hierarchy if it works
    /** Smoother: "forward-backward" (hybrid Gauss-Seidel forward before the
     *  coarse-grid correction, backward after it: a symmetric V-cycle at
     *  one matrix pass per sweep) or "symmetric" (symmetric hybrid
     *  Gauss-Seidel both ways, PETSc's default: two passes per sweep). */
    std::string smoother = "forward-backward";
  };

  /**
   * @brief A Krylov solver with a BoomerAMG preconditioner that may be kept
   *        across solves with changed matrix values (same sparsity).
   */
  class AMGKrylovSolver
  {
  public:
    AMGKrylovSolver(MPI_Comm comm, const AMGSettings &settings);
    ~AMGKrylovSolver();
    AMGKrylovSolver(const AMGKrylovSolver &) = delete;
    AMGKrylovSolver &
    operator=(const AMGKrylovSolver &) = delete;

    /**
     * @brief Solve A x = b to ||b - A x|| <= @p relative_tolerance ||b||
     *        from the initial guess in @p x; CG if @p symmetric, else
     *        right-preconditioned GMRES.  @p may_reuse: the caller allows the
     *        hierarchy of an earlier matrix (same sparsity) to be kept.
     *        A solve that stops at @p max_iterations with
     *        \f$\|b - A x\| \le\f$ @p acceptable_ratio \f$\|b\|\f$ is
     *        returned as it is (an inexact Newton step; 0: never).
     * @return the Krylov iterations.
     * @throws std::runtime_error if the solver did not converge.
     */
    unsigned int
    solve(Mat          A,
          Vec          x,
          Vec          b,
          double       relative_tolerance,
          unsigned int max_iterations,
          bool         symmetric,
          bool         may_reuse,
          double       acceptable_ratio = 0);

    /** @brief Forget the hierarchy (the matrix was rebuilt). */
    void
    reset();

    unsigned long n_setups      = 0; ///< AMG hierarchies built
    double        setup_seconds = 0; ///< wall time of the AMG setups [s]
    double        solve_seconds = 0; ///< wall time of the Krylov solves [s]
    /** @brief Solves returned unconverged within the acceptable ratio. */
    unsigned long n_inexact = 0;

  private:
    MPI_Comm     comm;
    AMGSettings  settings;
    KSP          ksp           = nullptr;
    unsigned int fresh_iters   = 0; ///< iterations right after a rebuild
    bool         must_rebuild  = true;
    bool         last_symmetry = true;
  };
} // namespace seepfail::fem

#endif
