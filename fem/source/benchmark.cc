// `seepfail bench fem` (see benchmark.h).
#include <seepfail/fem/benchmark.h>
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/mpi.h>

#include <chrono>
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
    tank(unsigned int level, bool nonlinear)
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
      return p;
    }
  } // namespace

  void
  run_fem_benchmark(unsigned int max_level, std::ostream &out, MPI_Comm comm)
  {
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    using clock     = std::chrono::steady_clock;
    if (root)
      out << "# FEM benchmark: sheet-pile tank 800 x 300 mm, D = 50 mm, "
          << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n"
          << std::setw(6) << "level" << std::setw(11) << "dofs" << std::setw(7)
          << "steps" << std::setw(8) << "picard" << std::setw(12) << "cg/solve"
          << std::setw(13) << "nonlin_s" << std::setw(13) << "poisson_s"
          << std::setw(8) << "ratio\n";
    for (unsigned int level = 0; level <= max_level; ++level)
      {
        const auto         pn = tank(level, true);
        RichardsProblem<2> nonlinear(pn, comm);
        nonlinear.setup();
        const auto t0 = clock::now();
        nonlinear.run([] {});
        const double t_nl =
          std::chrono::duration<double>(clock::now() - t0).count();

        const auto         pl = tank(level, false);
        RichardsProblem<2> poisson(pl, comm);
        poisson.setup();
        const auto t1 = clock::now();
        poisson.step(1e10); // one saturated step: linear, 2 Picard solves
        const double t_lin =
          std::chrono::duration<double>(clock::now() - t1).count() /
          std::max<unsigned long>(poisson.n_linear_solves, 1);
        if (root)
          out << std::setw(6) << level << std::setw(11)
              << nonlinear.get_dof_handler().n_dofs() << std::setw(7)
              << nonlinear.n_steps << std::setw(8) << nonlinear.total_nonlinear
              << std::setw(12) << std::setprecision(3)
              << double(nonlinear.total_linear) /
                   std::max<unsigned long>(nonlinear.n_linear_solves, 1)
              << std::setw(13) << t_nl << std::setw(13) << t_lin << std::setw(8)
              << t_nl / t_lin << "\n"
              << std::flush;
      }
  }
} // namespace seepfail::fem
