// `seepfail bench sph`: particle-steps/s, pairs/s, time split, memory.
#include <seepfail/sph/benchmark.h>
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/seepage_block.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <utility>

namespace seepfail::sph
{
  namespace
  {
    PhaseProperties
    benchmark_water(const double c0)
    {
      PhaseProperties w;
      w.name      = "water";
      w.c0        = c0;
      w.viscosity = 1.0e-3;
      return w;
    }

    /** 2D dam break: column a x 2a, a = 0.05715 m, tank 5a x 3a. */
    CaseDescription
    dam_break_2d(const double n_particles)
    {
      CaseDescription c;
      const double    a = 0.05715;
      c.dim             = 2;
      c.dp              = a / std::sqrt(n_particles / 2.0);
      c.phases          = {benchmark_water(22.0)};
      const Box inside{{0, 0, 0}, {5 * a, 3 * a, 0}};
      c.domain     = inside;
      c.wall_boxes = open_tank_walls(inside, c.wall_layers * c.dp, 2);
      FillRegion f;
      f.box               = Box{{0, 0, 0}, {a, 2 * a, 0}};
      c.fills             = {f};
      c.numerics.av_alpha = 0.1;
      return c;
    }

    /** The 3D dam break with a square obstacle (see benchmark.h). */
    CaseDescription
    dam_break_3d(const double dp)
    {
      CaseDescription c;
      c.dim         = 3;
      c.dp          = dp;
      c.h_factor    = std::sqrt(3.0);
      c.wall_layers = 4; // support 2h = 3.46 dp
      c.gravity     = {0, 0, -9.81};
      c.phases      = {benchmark_water(33.7)};
      const Box tank{{0, 0, 0}, {1.6, 0.67, 0.4}};
      c.domain     = Box{{0, 0, 0}, {1.6, 0.67, 0.8}};
      c.wall_boxes = open_tank_walls(tank, c.wall_layers * dp, 3);
      c.wall_boxes.push_back(Box{{0.9, 0.24, 0}, {1.02, 0.36, 0.45}});
      FillRegion f;
      f.box               = Box{{0, 0, 0}, {0.4, 0.67, 0.3}};
      c.fills             = {f};
      c.numerics.cfl      = 0.2;
      c.numerics.av_alpha = 0.1;
      return c;
    }

    /** A prepared case: parameters, phases and the initial particles. */
    template <int dim>
    struct PreparedCase
    {
      SolverParameters<dim>        prm;
      std::vector<PhaseProperties> phases;
      ParticleSet<dim>             particles;
    };

    template <int dim>
    PreparedCase<dim>
    prepare(const CaseDescription &c)
    {
      return {solver_parameters<dim>(c), c.phases, build_particles<dim>(c)};
    }

    /** Saturated soil block with upward seepage, the soil-water case of
     *  `bench sph`: a block L x L/2 of soil (the seed's Drucker-Prager
     *  defaults, n0 = 0.4, G_s = 2.65, k = 1e-4 m/s) and the water layer
     *  superposed on it (P3 Fig. 2.5.1), 2 % of the block height of free
     *  water above, friction-free side walls, an open pressure boundary
     *  below through which water enters at half the critical gradient
     *  i = 0.5 (1 - n)(G_s - 1) (Terzaghi 1943) and one at the top through
     *  which it leaves.  It starts from the steady state (pressure with the
     *  head drop i H across the soil, sigma'_v = (gamma' - i gamma_w)(H - y),
     *  K0 = 1 - sin phi laterally; upward_seepage_block(), the set-up of
     *  upward_seepage_test.cc), so the timed steps are the steady seepage of a
     *  production run rather than a start-up transient.  @p n_particles
     *  counts both layers. */
    PreparedCase<2>
    soil_block_2d(const double n_particles)
    {
      SeepageBlockOptions o;
      o.L  = 0.5;
      o.H  = 0.25;
      o.Hw = 0.02 * o.H;
      // Soil and the water in its pores: 2 L H / dp^2 particles.
      o.dp         = std::sqrt(2.0 * o.L * o.H / n_particles);
      o.i_over_icr = 0.5;
      PhaseProperties s;
      s.name         = "soil";
      s.model        = PhaseModel::soil;
      s.rho0         = 2650.0;
      s.porosity     = 0.4;
      s.permeability = 1e-4;
      s.viscosity    = 0.0;
      auto b         = upward_seepage_block(o, benchmark_water(20.0), s);
      return {std::move(b.prm), std::move(b.phases), std::move(b.particles)};
    }

    template <int dim>
    SphBenchmarkResult
    time_case(const std::string  &name,
              PreparedCase<dim>   c,
              const unsigned long steps,
              const double        flow_time)
    {
      using Clock = std::chrono::steady_clock;
      SphBenchmarkResult r;
      r.name = name;
      Solver<dim> solver(c.prm, c.phases, std::move(c.particles));
      for (const auto k : solver.particles().kind)
        (k == ParticleKind::fluid ? r.fluid_particles : r.wall_particles)++;
      std::vector<double>                step_s;
      std::array<std::vector<double>, 4> part_s;
      const auto                         start = Clock::now();
      auto                               one   = [&]() {
        const StepTimings before = solver.timings();
        const auto        t0     = Clock::now();
        solver.step();
        step_s.push_back(
          std::chrono::duration<double>(Clock::now() - t0).count());
        const StepTimings &after = solver.timings();
        part_s[0].push_back(after.neighbour_search - before.neighbour_search);
        part_s[1].push_back(after.density - before.density);
        part_s[2].push_back(after.forces - before.forces);
        part_s[3].push_back(after.integration - before.integration);
      };
      if (flow_time > 0)
        while (solver.time() < flow_time)
          one();
      else
        for (unsigned long k = 0; k < steps; ++k)
          one();
      r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
      const auto &t    = solver.timings();
      r.steps          = t.steps;
      const double per = 1e3 / double(std::max(1ul, t.steps));
      r.particle_steps_per_s =
        double(r.fluid_particles) * double(t.steps) / r.wall_s;
      r.pairs_per_s         = double(t.pairs) / r.wall_s;
      r.neighbour_search_ms = t.neighbour_search * per;
      r.density_ms          = t.density * per;
      r.forces_ms           = t.forces * per;
      r.integration_ms      = t.integration * per;
      if (!step_s.empty())
        {
          r.first_step_ms = 1e3 * step_s.front();
          std::sort(step_s.begin(), step_s.end());
          r.median_step_ms = 1e3 * step_s[step_s.size() / 2];
          r.max_step_ms    = 1e3 * step_s.back();
          for (int k = 0; k < 4; ++k)
            {
              std::sort(part_s[k].begin(), part_s[k].end());
              r.median_part_ms[k] = 1e3 * part_s[k][part_s[k].size() / 2];
            }
        }
      r.bytes_per_particle = solver.bytes_per_particle();
      return r;
    }

    /** The OpenMP wait policy.  Where other programs share the cores, a
     *  thread that spins at one of the ~25 barriers of a step holds the
     *  core its partner waits for: the 2D case on the 2-core machine at a
     *  load of 5 ran at 0.46-0.48 million particle-steps/s on 2 threads
     *  with the default, 1.90-1.98 with 'passive' (1 thread: 1.5-1.8). */
    std::string
    wait_policy()
    {
      const char *p = std::getenv("OMP_WAIT_POLICY");
      return p ? std::string(p)
               : std::string("unset (threads spin at barriers; set passive "
                             "where other programs share the cores)");
    }

    void
    print(std::ostream &out, const SphBenchmarkResult &r, unsigned threads)
    {
      out << std::fixed << std::setprecision(3);
      out << "sph benchmark: " << r.name << "\n"
          << "  particles            " << r.fluid_particles << " fluid + "
          << r.wall_particles << " wall, " << threads << " threads\n"
          << "  OMP_WAIT_POLICY      " << wait_policy() << "\n"
          << "  steps                " << r.steps << " in " << r.wall_s
          << " s (median step " << r.median_step_ms << " ms, first "
          << r.first_step_ms << " ms, slowest " << r.max_step_ms << " ms)\n"
          << "  particle-steps/s     " << r.particle_steps_per_s / 1e6
          << " million (fluid particles)\n"
          << "  pair interactions/s  " << r.pairs_per_s / 1e6
          << " million (force loop, i != j within 2h)\n"
          << "  per step [ms]        neighbour search " << r.neighbour_search_ms
          << ", density " << r.density_ms << ", forces " << r.forces_ms
          << ", integration " << r.integration_ms << "\n"
          << "  median [ms]          neighbour search " << r.median_part_ms[0]
          << ", density " << r.median_part_ms[1] << ", forces "
          << r.median_part_ms[2] << ", integration " << r.median_part_ms[3]
          << "\n"
          << "  bytes per particle   " << std::setprecision(0)
          << r.bytes_per_particle << "\n";
    }
  } // namespace

  std::vector<SphBenchmarkResult>
  run_sph_benchmark(const SphBenchmarkOptions &o, std::ostream &out)
  {
    const int previous = omp_get_max_threads();
    omp_set_num_threads(int(std::max(1u, o.threads)));
    std::vector<SphBenchmarkResult> results;
    try
      {
        if (o.run_2d)
          {
            results.push_back(
              time_case<2>("2D dam break (Martin & Moyce "
                           "column, a x 2a)",
                           prepare<2>(dam_break_2d(o.particles_2d)),
                           o.steps_2d,
                           0.0));
            print(out, results.back(), o.threads);
            const double water = results.back().particle_steps_per_s;
            if (o.run_soil)
              {
                results.push_back(
                  time_case<2>("2D saturated soil block, upward seepage at "
                               "0.5 i_cr (soil and water layers)",
                               soil_block_2d(o.particles_soil),
                               o.steps_2d,
                               0.0));
                print(out, results.back(), o.threads);
                if (o.particles_soil == o.particles_2d)
                  out << std::setprecision(2) << "  against the dam break "
                      << results.back().particle_steps_per_s / water
                      << " x its particle-steps/s (issue target: at least "
                         "0.5)\n";
                else
                  out << "  (no ratio: the dam break has another particle "
                         "count)\n";
              }
          }
        if (o.run_3d)
          {
            results.push_back(time_case<3>(
              "3D dam break with obstacle (1.6 x 0.67 x 0.4 m tank, dp = " +
                std::to_string(o.dp_3d) + " m)",
              prepare<3>(dam_break_3d(o.dp_3d)),
              0,
              o.flow_time_3d));
            print(out, results.back(), o.threads);
          }
      }
    catch (...)
      {
        omp_set_num_threads(previous);
        throw;
      }
    omp_set_num_threads(previous);
    return results;
  }
} // namespace seepfail::sph
