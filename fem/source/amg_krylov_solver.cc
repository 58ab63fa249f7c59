// Krylov solver with a BoomerAMG hierarchy kept across solves (see
// amg_krylov_solver.h).
#include <seepfail/fem/amg_krylov_solver.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace seepfail::fem
{
  namespace
  {
    void
    check(PetscErrorCode ierr, const char *what)
    {
      if (ierr != 0)
        throw std::runtime_error(std::string("FEM linear solver: PETSc error "
                                             "in ") +
                                 what + " (code " + std::to_string(ierr) + ")");
    }

    /// Options of this solver only (the prefix keeps them apart from any
    /// other PETSc user of the process).
    constexpr const char *prefix = "seepfail_fem_";

    void
    set_option(const std::string &name, const std::string &value)
    {
      check(PetscOptionsSetValue(nullptr,
                                 ("-" + std::string(prefix) + name).c_str(),
                                 value.c_str()),
            "PetscOptionsSetValue");
    }
  } // namespace

  AMGKrylovSolver::AMGKrylovSolver(MPI_Comm comm, const AMGSettings &settings)
      : comm(comm)
      , settings(settings)
  {}

  AMGKrylovSolver::~AMGKrylovSolver()
  {
    reset();
  }

  void
  AMGKrylovSolver::reset()
  {
    if (ksp != nullptr)
      KSPDestroy(&ksp);
    ksp          = nullptr;
    must_rebuild = true;
  }

  unsigned int
  AMGKrylovSolver::solve(Mat          A,
                         Vec          x,
                         Vec          b,
                         double       relative_tolerance,
                         unsigned int max_iterations,
                         bool         symmetric,
                         bool         may_reuse,
                         double       acceptable_ratio)
  {
    if (ksp == nullptr)
      {
        check(KSPCreate(comm, &ksp), "KSPCreate");
        check(KSPSetOptionsPrefix(ksp, prefix), "KSPSetOptionsPrefix");
        PC pc;
        check(KSPGetPC(ksp, &pc), "KSPGetPC");
        check(PCSetType(pc, PCHYPRE), "PCSetType");
        check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
        set_option("pc_hypre_boomeramg_strong_threshold",
                   std::to_string(settings.strong_threshold));
        set_option("pc_hypre_boomeramg_coarsen_type", settings.coarsening);
        set_option("pc_hypre_boomeramg_interp_type", settings.interpolation);
        set_option("pc_hypre_boomeramg_agg_nl",
                   std::to_string(settings.aggressive_levels));
        set_option("pc_hypre_boomeramg_P_max",
                   std::to_string(settings.max_interp_entries));
        // forward Gauss-Seidel down, backward up: the V-cycle stays
        // symmetric (for CG) at half the smoothing work of symmetric
        // sweeps both ways (box3d, 105 456 cells: Krylov 12.2 -> 9.5 s,
        // 878 -> 1016 iterations; sheet-pile tank level 3: the Poisson
        // solve's Krylov 0.147 -> 0.108 s, the Newton solve's 1.51 -> 1.11 s)
        if (settings.smoother == "forward-backward")
          {
            set_option("pc_hypre_boomeramg_relax_type_down", "SOR/Jacobi");
            set_option("pc_hypre_boomeramg_relax_type_up",
                       "backward-SOR/Jacobi");
          }
        else
          {
            set_option("pc_hypre_boomeramg_relax_type_down",
                       "symmetric-SOR/Jacobi");
            set_option("pc_hypre_boomeramg_relax_type_up",
                       "symmetric-SOR/Jacobi");
          }
        check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
        must_rebuild = true;
      }
    if (symmetric != last_symmetry)
      must_rebuild = true; // CG and GMRES see different matrices
    last_symmetry = symmetric;
    check(KSPSetType(ksp, symmetric ? KSPCG : KSPGMRES), "KSPSetType");
    // the true residual for both, as the Picard/Newton tolerances assume
    if (!symmetric)
      check(KSPSetPCSide(ksp, PC_RIGHT), "KSPSetPCSide");
    else
      check(KSPSetPCSide(ksp, PC_LEFT), "KSPSetPCSide");
    check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    const bool reuse = settings.reuse && may_reuse && !must_rebuild;
    check(KSPSetOperators(ksp, A, A), "KSPSetOperators");
    check(KSPSetReusePreconditioner(ksp, reuse ? PETSC_TRUE : PETSC_FALSE),
          "KSPSetReusePreconditioner");
    check(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE),
          "KSPSetInitialGuessNonzero");
    // A kept hierarchy gets a few times the iterations of a fresh one: when
    // it has drifted too far (Newton Jacobians at a moving front) GMRES
    // stalls, and running it to max_iterations cost more than the rebuild
    // (box3d, 13 182 cells: two 1000-iteration solves against 765
    // iterations in all the converged ones)
    const unsigned int cap =
      reuse ? std::min(max_iterations, 4 * fresh_iters + 20) : max_iterations;
    check(KSPSetTolerances(ksp,
                           relative_tolerance,
                           1e-300,
                           PETSC_DEFAULT,
                           static_cast<PetscInt>(cap)),
          "KSPSetTolerances");
    using clock = std::chrono::steady_clock;
    if (!reuse)
      {
        ++n_setups;
        const auto t0 = clock::now();
        check(KSPSetUp(ksp), "KSPSetUp"); // builds the AMG hierarchy
        setup_seconds +=
          std::chrono::duration<double>(clock::now() - t0).count();
      }
    PetscReal b_norm = 0;
    if (acceptable_ratio > 0)
      check(VecNorm(b, NORM_2, &b_norm), "VecNorm");
    const auto t1 = clock::now();
    check(KSPSolve(ksp, b, x), "KSPSolve");
    solve_seconds += std::chrono::duration<double>(clock::now() - t1).count();
    KSPConvergedReason reason;
    PetscInt           its;
    check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
    check(KSPGetIterationNumber(ksp, &its), "KSPGetIterationNumber");
    const auto iterations = static_cast<unsigned int>(its);
    if (!reuse)
      fresh_iters = iterations;
    // a kept hierarchy that costs clearly more iterations than a fresh one
    // is rebuilt for the next solve
    must_rebuild = reuse && iterations > 1.5 * fresh_iters + 3;
    if (reason == KSP_DIVERGED_ITS && acceptable_ratio > 0)
      {
        // GMRES that stagnates (box3d, 13 182 cells, the Jacobian at a
        // front into dry soil: 6.8e-2 down to 1.03e-3 in 100 iterations,
        // then 900 more without a digit) has still given an inexact Newton
        // direction if its residual ratio is below one (Eisenstat & Walker
        // 1996, eq. 1.2: ||F + J s|| <= eta ||F||, eta < 1, so that s
        // descends on ||F||); the caller's line search judges it.
        PetscReal r_norm;
        check(KSPGetResidualNorm(ksp, &r_norm), "KSPGetResidualNorm");
        if (r_norm <= acceptable_ratio * b_norm)
          {
            ++n_inexact;
            must_rebuild = reuse;
            return iterations;
          }
      }
    if (reason < 0 && reuse)
      { // the kept hierarchy failed: once more with a fresh one
        must_rebuild = true;
        // (the iterations of the failed try count too)
        return iterations + solve(A,
                                  x,
                                  b,
                                  relative_tolerance,
                                  max_iterations,
                                  symmetric,
                                  false,
                                  acceptable_ratio);
      }
    if (reason < 0)
      {
        must_rebuild = true;
        throw std::runtime_error(
          "FEM linear solver: no convergence (PETSc reason " +
          std::to_string(static_cast<int>(reason)) + ") after " +
          std::to_string(iterations) + " iterations");
      }
    return iterations;
  }
} // namespace seepfail::fem
