// `seepfail bench fem` (see benchmark.h).
#include <seepfail/fem/benchmark.h>
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace seepfail::fem
{
  namespace
  {
    /// The tank: upstream head 0.1 m above the ground; downstream water
    /// level @p tail below the ground surface with a seepage face above it
    /// (unsaturated: nonlinear), or 0 (saturated: one linear solve).
    SeepageParameters
    tank(unsigned int level, bool nonlinear, const FemBenchmarkOptions &o)
    {
      SeepageParameters p;
      p.dim                     = 2;
      p.mesh.source             = "box with sheet pile";
      p.mesh.lower              = {-0.4, -0.3};
      p.mesh.upper              = {0.4, 0.0};
      p.mesh.subdivisions       = {80, 30};
      p.mesh.pile_x             = 0;
      p.mesh.pile_depth         = 0.05;
      p.mesh.global_refinements = level;
      p.mesh.cell_groups        = {{"domain", 1}};
      p.mesh.face_groups        = {{"left", 1},
                                   {"right", 2},
                                   {"bottom", 3},
                                   {"upstream surface", 7},
                                   {"downstream surface", 8},
                                   {"sheet pile", 9}};
      SoilParameters s;
      s.physical_groups        = {"domain"};
      s.saturated_conductivity = {8.5e-5};
      s.theta_r                = 0.05;
      s.porosity               = 0.45;
      s.vg_alpha               = 3.0;
      s.vg_n                   = 4.0;
      p.soils                  = {s};
      BoundaryParameters up, down, right;
      up.physical_groups = {"upstream surface"};
      up.type            = "total head";
      up.hydrograph.rows = {{0.0, 0.1}};
      p.boundaries.push_back(up);
      if (nonlinear)
        {
          down.physical_groups  = {"downstream surface"};
          down.type             = "seepage face";
          right.physical_groups = {"right"};
          right.type            = "reservoir";
          right.hydrograph.rows = {{0.0, -0.1}};
          p.boundaries.push_back(down);
          p.boundaries.push_back(right);
        }
      else
        {
          down.physical_groups = {"downstream surface"};
          down.type            = "total head";
          down.hydrograph.rows = {{0.0, 0.0}};
          p.boundaries.push_back(down);
        }
      p.time.mode               = "steady";
      p.time.initial_step       = nonlinear ? 1e4 : 1e10;
      p.time.max_step           = 1e10;
      p.time.growth             = 10;
      p.time.easy_iters         = 20;
      p.time.water_table        = nonlinear ? -0.05 : 0.2;
      p.solver.tolerance        = 1e-7;
      p.solver.max_iterations   = 100;
      p.solver.relaxation       = nonlinear ? 0.8 : 1.0;
      p.solver.linear_tolerance = 1e-8;
      p.solver.steady_method    = o.steady_method;
      if (o.old_amg)
        {
          p.solver.amg.coarsening         = "Falgout";
          p.solver.amg.interpolation      = "classical";
          p.solver.amg.max_interp_entries = 0;
          p.solver.amg.reuse              = false;
          p.solver.amg.smoother           = "symmetric";
        }
      if (!nonlinear)
        p.solver.amg.reuse = false; // every Poisson solve from scratch
      else if (o.nested && o.steady_method == "newton" && level > 0)
        {
          p.mesh.global_refinements     = 0;
          p.refinement.cycles           = level;
          p.refinement.refine_fraction  = 1;
          p.refinement.coarsen_fraction = 0;
          p.refinement.max_level        = level;
        }
      return p;
    }
    /// The 3D recharge box of issue 3: 3 x 1 x 2 m, K_s = 0.35 m/h,
    /// porosity 0.30, theta_r = 0.01, van Genuchten alpha = 3.3 1/m, n =
    /// 4.1, S_s = 1e-5 1/m; hydrostatic start with the water table at 0.65
    /// m; influx 0.148 m/h on the top where x < 0.5 m; total head 0.65 m on
    /// the whole face x = 3 m; no flow elsewhere; 2 h in 20 backward Euler
    /// steps of 0.1 h.  Cells: 6 n^3 8^r, the (n, r) with the most
    /// refinements within 10 % of @p cells.
    SeepageParameters
    box3d(unsigned int cells, const FemBenchmarkOptions &o)
    {
      unsigned int n = 1, r = 0;
      for (int level = 4; level >= 0; --level)
        {
          const double       c = cells / (6.0 * std::pow(8.0, level));
          const unsigned int m =
            std::max(1u, static_cast<unsigned int>(std::lround(std::cbrt(c))));
          if (std::abs(6.0 * m * m * m * std::pow(8.0, level) - cells) <
                0.1 * cells ||
              level == 0)
            {
              n = m;
              r = level;
              break;
            }
        }
      SeepageParameters p;
      p.dim                     = 3;
      p.mesh.source             = "box";
      p.mesh.lower              = {0, 0, 0};
      p.mesh.upper              = {3, 1, 2};
      p.mesh.subdivisions       = {3 * n, n, 2 * n};
      p.mesh.global_refinements = r;
      p.mesh.top_strip          = 0.5;
      p.mesh.cell_groups        = {{"domain", 1}};
      p.mesh.face_groups        = {{"left", 1},
                                   {"right", 2},
                                   {"bottom", 3},
                                   {"top", 4},
                                   {"front", 5},
                                   {"back", 6},
                                   {"top strip", 10}};
      SoilParameters s;
      s.physical_groups        = {"domain"};
      s.saturated_conductivity = {0.35 / 3600};
      s.porosity               = 0.30;
      s.theta_r                = 0.01;
      s.vg_alpha               = 3.3;
      s.vg_n                   = 4.1;
      s.specific_storage       = 1e-5;
      p.soils                  = {s};
      BoundaryParameters influx, head;
      influx.physical_groups   = {"top strip"};
      influx.type              = "flux";
      influx.flux_history.rows = {{0.0, 0.148 / 3600}};
      head.physical_groups     = {"right"};
      head.type                = "total head";
      head.hydrograph.rows     = {{0.0, 0.65}};
      p.boundaries             = {influx, head};
      p.time.mode              = "transient";
      p.time.end_time          = 7200;
      p.time.initial_step      = 360;
      p.time.max_step          = 360;
      p.time.min_step          = 1;
      p.time.output_every      = 7200;
      p.time.water_table       = 0.65;
      p.solver.tolerance       = 1e-6;
      // The front into dry soil (K_r ~ 1e-7 at psi = -1.35 m, n = 4.1):
      // with K ~ 0 and the floored C the first modified-Picard iterates
      // (Celia et al. 1990) of the flux nodes jump by ~1e3 m and the
      // iteration never settles at dt = 0.1 h.  Clipping |dpsi| per
      // iteration (cf. the damping of Paniconi & Putti 1994; Lehmann &
      // Ackerer 1998) lets the front advance a bounded amount per iterate;
      // the converged step, and so the water balance, is unchanged.  1 m
      // cycles between clipped iterates here, 0.5 m and 0.25 m converge.
      // More iterations allowed, so that the step is not shrunk at 35.
      p.solver.max_update       = o.max_update < 0 ? 0.5 : o.max_update;
      p.solver.max_iterations   = 100;
      p.solver.transient_method = o.transient_method;
      p.solver.linear_tolerance = 1e-8;
      // One level of aggressive coarsening (hypre Reference Manual,
      // HYPRE_BoomerAMGSetAggNumLevels; Yang 2010, Numer. Linear Algebra
      // Appl. 17:453-472, for the long-range interpolation it needs) keeps
      // the 27-point Q1 hierarchy small: 105 456 cells, 1 rank, GMRES 19 ms
      // instead of 46 ms per iteration, and fewer iterations.  With it the
      // default strong threshold 0.25 measured better than the 0.5 that
      // hypre's manual suggests for 3D (Krylov 16.3 s, 878 iterations,
      // water balance 7e-11, against 20.3 s, 920, 4e-9).  P_max 2 instead
      // of 4 cost iterations and left the water balance at 1.1e-8.
      p.solver.amg.aggressive_levels = 1;
      return p;
    }

    void
    run_box3d(const FemBenchmarkOptions &o, std::ostream &out, MPI_Comm comm)
    {
      const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
      using clock     = std::chrono::steady_clock;
      const auto         p  = box3d(o.cells, o);
      const auto         t0 = clock::now();
      RichardsProblem<3> problem(p, comm);
      problem.setup();
      const double t_setup =
        std::chrono::duration<double>(clock::now() - t0).count();
      const auto t1 = clock::now();
      problem.run([] {});
      const double t_run =
        std::chrono::duration<double>(clock::now() - t1).count();
      if (root)
        out << "# FEM benchmark: 3D recharge box 3 x 1 x 2 m, 2 h in 0.1 h "
               "steps, "
            << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n"
            << "cells "
            << problem.get_dof_handler()
                 .get_triangulation()
                 .n_global_active_cells()
            << ", dofs " << problem.get_dof_handler().n_dofs() << ", steps "
            << problem.n_steps << " (failed " << problem.n_failed_steps << "), "
            << o.transient_method << " " << problem.total_nonlinear
            << " (steps Newton lost, taken by Picard: "
            << problem.n_newton_fallbacks << "), krylov "
            << problem.total_linear << " in " << problem.n_linear_solves
            << " solves (" << problem.n_inexact_solves()
            << " stopped at the cap), setup " << t_setup << " s, run " << t_run
            << " s, water balance " << problem.water_balance().relative_error()
            << " (inflow " << problem.water_balance().inflow << " m^3)\n"
            << "time split (rank 0): assembly " << problem.assembly_seconds
            << " s in " << problem.n_assemblies << ", residuals "
            << problem.residual_seconds << " s in " << problem.n_residuals
            << ", AMG setup " << problem.amg_setup_seconds() << " s in "
            << problem.n_amg_setups() << ", Krylov " << problem.krylov_seconds()
            << " s\n";
    }
  } // namespace

  void
  run_fem_benchmark(const FemBenchmarkOptions &o,
                    std::ostream              &out,
                    MPI_Comm                   comm)
  {
    if (o.case_name == "box3d")
      return run_box3d(o, out, comm);
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    using clock     = std::chrono::steady_clock;
    if (root)
      out << "# FEM benchmark: sheet-pile tank 800 x 300 mm, D = 50 mm, "
          << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s), "
          << o.steady_method << (o.old_amg ? ", old AMG settings" : "")
          << (o.nested ? ", nested iteration" : "") << "\n"
          << std::setw(6) << "level" << std::setw(11) << "dofs" << std::setw(7)
          << "steps" << std::setw(8) << "nonlin" << std::setw(8) << "solves"
          << std::setw(8) << "amg" << std::setw(10) << "its/solve"
          << std::setw(11) << "nonlin_s" << std::setw(11) << "poisson_s"
          << std::setw(10) << "poi_its" << std::setw(8) << "ratio\n";
    for (unsigned int level = 0; level <= o.max_level; ++level)
      {
        const auto         pn = tank(level, true, o);
        RichardsProblem<2> nonlinear(pn, comm);
        nonlinear.setup();
        const auto t0 = clock::now();
        nonlinear.run([] {});
        const double t_nl =
          std::chrono::duration<double>(clock::now() - t0).count();

        const auto         pl = tank(level, false, o);
        RichardsProblem<2> poisson(pl, comm);
        poisson.setup();
        const auto t1 = clock::now();
        poisson.step(1e10); // one saturated step: linear, 2 Picard solves
        const auto n_poisson =
          std::max<unsigned long>(poisson.n_linear_solves, 1);
        const double t_lin =
          std::chrono::duration<double>(clock::now() - t1).count() / n_poisson;
        if (root)
          out << std::setw(6) << level << std::setw(11)
              << nonlinear.get_dof_handler().n_dofs() << std::setw(7)
              << nonlinear.n_steps << std::setw(8) << nonlinear.total_nonlinear
              << std::setw(8) << nonlinear.n_linear_solves << std::setw(8)
              << nonlinear.n_amg_setups() << std::setw(10)
              << std::setprecision(3)
              << double(nonlinear.total_linear) /
                   std::max<unsigned long>(nonlinear.n_linear_solves, 1)
              << std::setw(11) << t_nl << std::setw(11) << t_lin
              << std::setw(10) << double(poisson.total_linear) / n_poisson
              << std::setw(8) << t_nl / t_lin << "\n"
              << "       split [s]: nonlinear assembly "
              << nonlinear.assembly_seconds << " in " << nonlinear.n_assemblies
              << ", residuals " << nonlinear.residual_seconds << " in "
              << nonlinear.n_residuals << ", AMG setup "
              << nonlinear.amg_setup_seconds() << ", Krylov "
              << nonlinear.krylov_seconds() << "; Poisson assembly "
              << poisson.assembly_seconds / n_poisson << ", AMG setup "
              << poisson.amg_setup_seconds() / n_poisson << ", Krylov "
              << poisson.krylov_seconds() / n_poisson << " per solve\n";
        // What a solve on the finest mesh from the start spends in setup()
        // before its clock starts (the plain Newton solve's set-up).
        double t_fresh_setup = 0;
        if (nonlinear.refinement_seconds > 0)
          {
            FemBenchmarkOptions plain = o;
            plain.nested              = false;
            RichardsProblem<2> fresh(tank(level, true, plain), comm);
            const auto         t_fs = clock::now();
            fresh.setup();
            t_fresh_setup =
              std::chrono::duration<double>(clock::now() - t_fs).count();
          }
        if (root && nonlinear.refinement_seconds > 0)
          out
            << "       nested: " << nonlinear.refinement_seconds
            << " s of it refining the meshes and setting up their systems "
               "(which the Poisson solve and the plain Newton solve do "
               "before their clocks start); without it the ratio is "
            << (t_nl - nonlinear.refinement_seconds) / t_lin << "\n"
            << "       nested, on the footing of the other two (the set-up of "
               "the finest mesh outside the clock: a solve there from the "
               "start spends "
            << t_fresh_setup
            << " s in setup(); the coarser meshes' set-up and the refinement "
               "stay in): ratio "
            << (t_nl - t_fresh_setup) / t_lin << "\n"
            << std::flush;
      }
  }
} // namespace seepfail::fem
