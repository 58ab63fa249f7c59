// Validation and the standalone run of an SPH case.
#include <seepfail/common/interrupt.h>
#include <seepfail/common/progress.h>
#include <seepfail/sph/case_description.h>
#include <seepfail/sph/crest_monitor.h>
#include <seepfail/sph/failure_monitor.h>
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/output.h>

#include <omp.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace seepfail::sph
{
  namespace
  {
    [[noreturn]] void
    bad(const std::string &entry, const std::string &what)
    {
      throw std::runtime_error("SPH entry '" + entry + "': " + what);
    }

    /** Whether a fill, a pressure boundary or a rainfall uses a phase. */
    bool
    phase_in_use(const CaseDescription &c, const std::string &name)
    {
      return std::any_of(c.fills.begin(),
                         c.fills.end(),
                         [&](const auto &f) { return f.phase == name; }) ||
             std::any_of(c.pressure_boundaries.begin(),
                         c.pressure_boundaries.end(),
                         [&](const auto &b) { return b.phase == name; }) ||
             std::any_of(c.rainfalls.begin(),
                         c.rainfalls.end(),
                         [&](const auto &r) { return r.phase == name; });
    }

    /** The case file's subsection of a phase: its name capitalised. */
    std::string
    phase_subsection(const PhaseProperties &ph)
    {
      std::string name = ph.name;
      if (!name.empty())
        name[0] = char(std::toupper(name[0]));
      return name;
    }

    std::string
    box_text(const Box &b, unsigned int dim)
    {
      std::ostringstream s;
      for (unsigned d = 0; d < dim; ++d)
        s << (d ? "," : "") << b.lower[d];
      s << " ; ";
      for (unsigned d = 0; d < dim; ++d)
        s << (d ? "," : "") << b.upper[d];
      return s.str();
    }

    bool
    box_inside(const Box &inner, const Box &outer, unsigned int dim)
    {
      for (unsigned d = 0; d < dim; ++d)
        if (inner.lower[d] < outer.lower[d] - 1e-12 ||
            inner.upper[d] > outer.upper[d] + 1e-12)
          return false;
      return true;
    }
  } // namespace

  void
  validate(const CaseDescription &c)
  {
    if (c.dim != 2 && c.dim != 3)
      bad("Dimension", "must be 2 or 3");
    if (!(c.dp > 0))
      bad("Particle spacing", "must be positive");
    if (!(c.h_factor >= 1.0 && c.h_factor <= 2.5))
      bad("Smoothing length factor", "must lie in [1, 2.5]");
    if (c.wall_layers * c.dp < 2.0 * c.h_factor * c.dp - 1e-12)
      bad("Wall layers",
          std::to_string(c.wall_layers) +
            " layers do not cover the kernel support 2h = " +
            std::to_string(2.0 * c.h_factor) + " dp");
    for (unsigned d = 0; d < c.dim; ++d)
      if (!(c.domain.upper[d] > c.domain.lower[d]))
        bad("Domain", "upper corner must exceed the lower corner");
    {
      // The particles are placed on a lattice of spacing dp over the domain
      // and its wall skin: refuse a spacing that would walk (and fill) more
      // sites than a machine holds, before the walk starts (dp = 1e-7 m in a
      // 0.29 x 0.2 m tank: 6e12 sites, a run that never starts).
      double sites = 1;
      for (unsigned d = 0; d < c.dim; ++d)
        sites *= (c.domain.upper[d] - c.domain.lower[d]) / c.dp +
                 2.0 * (c.wall_layers + 1);
      if (sites > max_lattice_sites)
        {
          std::ostringstream s;
          s << "dp = " << c.dp << " m gives " << std::setprecision(2) << sites
            << " lattice sites over the domain " << box_text(c.domain, c.dim)
            << " and its walls (at most " << max_lattice_sites
            << ", about 250 bytes a particle); raise the spacing or shrink "
               "the domain";
          bad("Particle spacing", s.str());
        }
    }
    if (c.phases.empty())
      bad("Phases", "at least one phase is needed");
    for (const auto &f : c.fills)
      {
        bool        known = false;
        std::string names;
        for (const auto &p : c.phases)
          {
            known = known || p.name == f.phase;
            names += (names.empty() ? "" : ", ") + p.name;
          }
        if (!known)
          bad(f.shape == FillRegion::Shape::box       ? "Fill boxes"
              : f.shape == FillRegion::Shape::polygon ? "Fill polygons"
                                                      : "Fill spheres",
              "unknown phase '" + f.phase + "' (the phases: " + names + ")");
        if (f.shape == FillRegion::Shape::box)
          {
            if (!box_inside(f.box, c.domain, c.dim))
              bad("Fill boxes",
                  "box " + box_text(f.box, c.dim) +
                    " is not inside the domain " + box_text(c.domain, c.dim));
            // The lattice sites lie at lower + (k + 1/2) dp: a box that
            // spans none of them in some direction holds no particle (a
            // box filled to a level may: its partial row is spread).
            for (unsigned d = 0; d < c.dim && !f.level_top; ++d)
              {
                const double k =
                  std::ceil((f.box.lower[d] - c.domain.lower[d]) / c.dp - 0.5);
                bool spans = false;
                for (const double kk : {k - 1, k})
                  {
                    // the same rounding as build_particles()
                    const double x = c.domain.lower[d] + (kk + 0.5) * c.dp;
                    spans =
                      spans || (x >= f.box.lower[d] && x <= f.box.upper[d]);
                  }
                if (!spans)
                  {
                    std::ostringstream s;
                    s << "the " << f.phase << " box " << box_text(f.box, c.dim)
                      << " holds no lattice site at dp = " << c.dp
                      << " m (the sites lie at the domain's lower corner + "
                         "(k + 1/2) dp): lower 'Particle spacing' or widen "
                         "the box";
                    bad("Fill boxes", s.str());
                  }
              }
          }
        else if (f.shape == FillRegion::Shape::polygon)
          {
            if (c.dim != 2)
              bad("Fill polygons", "polygons are two-dimensional");
            if (f.vertices.size() < 3)
              bad("Fill polygons", "a polygon needs at least 3 vertices");
            for (const auto &v : f.vertices)
              for (unsigned d = 0; d < 2; ++d)
                if (v[d] < c.domain.lower[d] || v[d] > c.domain.upper[d])
                  bad("Fill polygons", "a vertex lies outside the domain");
          }
        else
          {
            if (!(f.radius > 0))
              bad("Fill spheres", "radius must be positive");
            for (unsigned d = 0; d < c.dim; ++d)
              if (f.centre[d] - f.radius < c.domain.lower[d] ||
                  f.centre[d] + f.radius > c.domain.upper[d])
                bad("Fill spheres", "the sphere is not inside the domain");
          }
      }
    if (!c.wall_polylines.empty() && c.dim != 2)
      bad("Wall polylines", "polylines are two-dimensional");
    for (const auto &l : c.wall_polylines)
      if (l.size() < 2)
        bad("Wall polylines", "a polyline needs at least 2 points");
    for (const auto &b : c.pressure_boundaries)
      {
        if (b.times.empty() || b.times.size() != b.pressures.size())
          bad("Pressure boundaries",
              "the time and pressure tables must have the same length");
        for (std::size_t k = 1; k < b.times.size(); ++k)
          if (!(b.times[k] > b.times[k - 1]))
            bad("Pressure boundaries", "times must increase");
      }
    // The two treatments of the pore water's pressure saw-tooth are used
    // one at a time: together they drift.  Measured on the saturated soil
    // column of tests/sph/soil_column_test.cc (dp = 5 mm) at 0.1 s, mean
    // p / (rho_w g d) - 1 of the pore water: filter every 20 steps -1.2 %,
    // delta = 0.1 -0.6 %, both -7.2 % (-23 % with the filter every step),
    // the effective stress 8 % above gamma' z.
    if (c.numerics.pore_water_filter_interval > 0 &&
        c.numerics.pore_water_density_diffusion > 0)
      bad("Numerics/Pore water density diffusion",
          std::to_string(c.numerics.pore_water_density_diffusion) +
            " with 'Numerics/Pore water filter interval' = " +
            std::to_string(c.numerics.pore_water_filter_interval) +
            ": use one of the two (set the other to 0); together they "
            "drift the pore pressure of a soil at rest (7 % low after 0.1 s "
            "in a test column)");
    for (const auto &ph : c.phases)
      if (ph.is_soil())
        {
          const std::string where = "Soil";
          if (!(ph.porosity > 0 && ph.porosity < 1))
            bad(where + "/Porosity",
                "porosity " + std::to_string(ph.porosity) +
                  " must lie in (0, 1)");
          if (!(ph.permeability > 0))
            bad(where + "/Hydraulic conductivity", "must be positive [m/s]");
          if (!(ph.rho0 > 0))
            bad(where + "/Specific gravity", "must be positive");
          try
            {
              ph.soil.check();
            }
          catch (const std::invalid_argument &e)
            {
              bad(where, e.what());
            }
        }
    const bool soil_case =
      std::any_of(c.phases.begin(), c.phases.end(), [](const auto &ph) {
        return ph.is_soil();
      });
    {
      // A weakly compressible fluid needs a sound speed of about ten times
      // its largest flow speed (P3 2.4, Monaghan 1994); one below the free
      // fall over the domain's height gives a Mach number above 1 and a
      // run whose pressures mean nothing (Speed of sound = 0.001 m/s in the
      // dam break had passed the check).
      double g2 = 0, fall = 0;
      for (unsigned d = 0; d < c.dim; ++d)
        g2 += c.gravity[d] * c.gravity[d];
      for (unsigned d = 0; g2 > 0 && d < c.dim; ++d)
        fall += std::abs(c.gravity[d]) / std::sqrt(g2) *
                (c.domain.upper[d] - c.domain.lower[d]);
      const double v_fall = std::sqrt(2.0 * std::sqrt(g2) * fall);
      for (const auto &ph : c.phases)
        if (!ph.is_soil() && phase_in_use(c, ph.name) &&
            ph.sound_speed() < v_fall)
          {
            std::ostringstream s;
            s << "the sound speed " << ph.sound_speed()
              << " m/s is below the free-fall speed sqrt(2 g H) = " << v_fall
              << " m/s over the domain's height H = " << fall
              << " m: a weakly compressible fluid needs about 10 times its "
                 "largest flow speed";
            bad(phase_subsection(ph) + (ph.model == PhaseModel::ideal_gas
                                          ? "/Reference pressure"
                                          : "/Speed of sound"),
                s.str());
          }
    }
    {
      // The capillary stress sigma |g| (I - n n) (surface_tension.cc) is a
      // tension of up to about 0.45 sigma / dp along the interface; where
      // the background pressure does not cover it the particles of the
      // interface separate (tensile instability).  Measured on the drop of
      // tests/sph/surface_tension_test.cc (sigma = 1 N/m, R = 10 mm): at
      // dp = R/40 with 1 kPa the Young-Laplace jump was 69 % of sigma/R,
      // with 4 kPa = sigma/dp 103 %.
      unsigned fluids = 0;
      double   sigma  = 0;
      for (const auto &ph : c.phases)
        if (!ph.is_soil())
          {
            fluids += phase_in_use(c, ph.name);
            sigma += ph.surface_tension;
          }
      if (fluids > 1 && sigma > 0 &&
          c.numerics.background_pressure < sigma / c.dp)
        {
          std::ostringstream s;
          s << c.numerics.background_pressure << " Pa with a surface tension "
            << sigma << " N/m at dp = " << c.dp
            << " m: it must be at least sigma / dp = " << sigma / c.dp
            << " Pa, or the capillary stress pulls the interface's particles "
               "apart";
          bad("Numerics/Background pressure", s.str());
        }
    }
    // The surface stress (surface_tension.cc) acts between fluid phases
    // wherever they meet, also in the pores, where the capillarity of the
    // grains is the soil's suction model (P3 2.8) instead.
    for (const auto &ph : c.phases)
      if (soil_case && !ph.is_soil() && ph.surface_tension > 0)
        {
          bad(phase_subsection(ph) + "/Surface tension",
              std::to_string(ph.surface_tension) +
                " N/m in a case with a soil: not available (the "
                "capillarity in the pores is the soil's suction, 'Soil/"
                "Suction'); set it to 0");
        }
    for (const auto &b : c.pressure_boundaries)
      {
        if (b.feeds_soil && !soil_case)
          bad("Pressure boundaries",
              "a layer marked 'soil' needs a soil fill (phase soil)");
        if (!(b.porosity > 0 && b.porosity <= 1))
          bad("Pressure boundaries", "porosity must lie in (0, 1]");
        if (b.outflow && !b.inflow)
          bad("Pressure boundaries",
              "a closed layer cannot be an outlet ('closed' and 'outflow' "
              "exclude each other)");
        if (b.mirrored && !b.inflow)
          bad("Pressure boundaries",
              "'mirrored' needs an open layer (its face is the one water "
              "enters through; 'closed' and 'mirrored' exclude each other)");
        int nonzero = 0;
        for (unsigned d = 0; d < 3; ++d)
          if (b.inflow_direction[d] != 0)
            {
              ++nonzero;
              if (std::abs(b.inflow_direction[d]) != 1.0 || d >= c.dim)
                nonzero = 99;
            }
        if (nonzero > 1)
          bad("Pressure boundaries",
              "an inflow direction is one of +x, -x, +y, -y (+z, -z in 3D)");
      }
    if (c.failure_monitor.enabled)
      {
        const auto &m = c.failure_monitor;
        if (!box_inside(m.prism, c.domain, c.dim))
          bad("Failure monitor/Prism",
              "box " + box_text(m.prism, c.dim) + " is not inside the domain " +
                box_text(c.domain, c.dim));
        if (!m.has_upstream_probe &&
            m.head_boundary >= c.pressure_boundaries.size())
          bad("Failure monitor/Head boundary",
              "index " + std::to_string(m.head_boundary) + " but only " +
                std::to_string(c.pressure_boundaries.size()) +
                " pressure boundaries (0-based)");
        if (!(m.uplift_threshold > 0))
          bad("Failure monitor/Uplift threshold", "must be positive [m]");
        if (!(m.tip_radius > 0))
          bad("Failure monitor/Tip radius", "must be positive [m]");
        if (!(m.stop_after >= 0))
          bad("Failure monitor/Stop after failure", "must not be negative");
      }
    if (c.crest_monitor.enabled)
      {
        const auto &m = c.crest_monitor;
        if (!(m.footprint_upper > m.footprint_lower) ||
            m.footprint_lower < c.domain.lower[0] ||
            m.footprint_upper > c.domain.upper[0])
          bad("Crest monitor/Footprint",
              "must be 'x0, x1' with x0 < x1 inside the domain's x range [" +
                std::to_string(c.domain.lower[0]) + ", " +
                std::to_string(c.domain.upper[0]) + "]");
        if (!(m.crest_upper >= m.crest_lower) ||
            m.crest_lower < m.footprint_lower ||
            m.crest_upper > m.footprint_upper)
          bad("Crest monitor/Crest",
              "must be 'x0, x1' with x0 <= x1 inside the footprint");
        if (m.ground_level < c.domain.lower[c.dim - 1] ||
            m.ground_level > c.domain.upper[c.dim - 1])
          bad("Crest monitor/Ground level", "must lie inside the domain");
        if (!std::any_of(c.phases.begin(), c.phases.end(), [](const auto &ph) {
              return ph.is_soil();
            }))
          bad("Crest monitor/Enable", "the crest monitor needs a soil fill");
      }
    for (const auto &r : c.rainfalls)
      {
        if (!box_inside(r.box, c.domain, c.dim))
          bad("Rainfall",
              "box " + box_text(r.box, c.dim) + " is not inside the domain " +
                box_text(c.domain, c.dim));
        if (!(r.intensity > 0))
          bad("Rainfall", "the intensity must be positive");
        if (!(r.end > r.start))
          bad("Rainfall", "the end time must follow the start time");
        bool water = false;
        for (const auto &p : c.phases)
          water =
            water || (p.name == r.phase && p.model == PhaseModel::tait_water);
        if (!water)
          bad("Rainfall", "phase '" + r.phase + "' is not a water phase");
      }
    if (!(c.end_time >= 0))
      bad("End time", "must not be negative");
    if (!(c.output_interval > 0))
      bad("Output interval", "must be positive");
    const auto &n = c.numerics;
    if (n.density_model != "continuity" &&
        n.density_model != "continuity with phase normalisation")
      bad("Density model",
          "'" + n.density_model +
            "' (allowed: continuity, continuity with phase normalisation)");
    if (n.pressure_gradient != "multiphase" &&
        n.pressure_gradient != "symmetric")
      bad("Pressure gradient",
          "'" + n.pressure_gradient + "' (allowed: multiphase, symmetric)");
    if (n.wall_condition != "no slip" && n.wall_condition != "free slip")
      bad("Wall condition",
          "'" + n.wall_condition + "' (allowed: no slip, free slip)");
    if (!(n.beta_max >= 1.0))
      bad("Beta max", "must be at least 1");
    if (!(n.cfl > 0 && n.cfl <= 1))
      bad("CFL number", "must lie in (0, 1]");
  }

  namespace
  {
    template <int dim>
    void
    run_dim(const CaseDescription &c, RunDirectory &run)
    {
      const auto  start = std::chrono::steady_clock::now();
      Solver<dim> solver(solver_parameters<dim>(c),
                         c.phases,
                         build_particles<dim>(c));
      if (!c.restart_file.empty())
        solver.load_checkpoint(c.restart_file);
      const auto initial = solver.diagnostics();

      ParticleSnapshots<dim> snapshots(run);
      DiagnosticsTable<dim>  table(run.file("sph_diagnostics.csv"), c.phases);
      run.add_file("sph_diagnostics.csv",
                   "time series: mass per phase, momentum, kinetic energy, "
                   "time step, max speed, max density error");
      ProgressReporter progress(std::cerr,
                                ProgressReporter::stderr_is_terminal(),
                                "sph",
                                c.end_time);
      std::size_t      fluid = 0;
      for (const auto k : initial.phase_count)
        fluid += k;
      run.set_result("sph_particles_fluid", fluid);
      run.set_result("sph_particles_total", solver.particles().size());
      run.set_result("sph_threads", omp_get_max_threads());

      // Seepage-failure watch (sheet-pile cases): a row per output.
      std::unique_ptr<FailureMonitor<dim>> monitor;
      std::ofstream                        monitor_csv;
      if (c.failure_monitor.enabled)
        {
          monitor =
            std::make_unique<FailureMonitor<dim>>(c.failure_monitor, solver);
          monitor_csv.open(run.file("sph_failure_monitor.csv"));
          monitor_csv << FailureMonitor<dim>::csv_header() << "\n";
          run.add_file("sph_failure_monitor.csv",
                       "time series: reservoir and tailwater levels, Delta H, "
                       "mean upward velocity and uplift of the soil prism "
                       "next to the pile, soil speed at the pile tip");
        }
      // Crest watch (dike cases): a row per output; the last is the
      // residual height.
      std::unique_ptr<CrestMonitor<dim>> crest;
      std::ofstream                      crest_csv;
      unsigned int                       crest_profiles = 0;
      if (c.crest_monitor.enabled)
        {
          crest = std::make_unique<CrestMonitor<dim>>(c.crest_monitor, solver);
          crest_csv.open(run.file("sph_crest_monitor.csv"));
          crest_csv << CrestMonitor<dim>::csv_header() << "\n";
          run.add_file("sph_crest_monitor.csv",
                       "time series: highest soil surface over the dike's "
                       "footprint, mean crest height, fraction of the "
                       "dike's soil left in the footprint");
          run.set_result("sph_crest_height_initial_m",
                         crest->initial().highest);
        }
      auto record_crest = [&](const CrestSample &s) {
        run.set_result("sph_residual_crest_height_m", s.highest);
        run.set_result("sph_residual_crest_mean_height_m", s.crest_mean);
        run.set_result("sph_dike_soil_fraction", s.soil_fraction);
        run.set_result("sph_crest_time_s", s.time);
      };
      auto record_failure = [&]() {
        if (!monitor)
          return;
        const auto &f = monitor->at_failure();
        run.set_result("sph_ground_failed", monitor->failed());
        run.set_result("sph_max_tip_speed_m_per_s", monitor->max_tip_speed());
        if (monitor->failed())
          {
            run.set_result("sph_failure_time_s", f.time);
            run.set_result("sph_delta_H_at_failure_m", f.head_difference);
            run.set_result("sph_tip_speed_at_failure_m_per_s", f.tip_speed);
            run.set_result("sph_prism_velocity_at_failure_m_per_s",
                           f.prism_velocity);
          }
      };
      auto output = [&]() {
        if (c.write_snapshots)
          snapshots.write(solver);
        table.add(solver.diagnostics());
        if (crest)
          {
            const auto s = crest->evaluate(solver);
            crest_csv << CrestMonitor<dim>::csv_row(s) << "\n" << std::flush;
            record_crest(s);
            // The surface profile of this output (the report draws them).
            char name[64];
            std::snprintf(name,
                          sizeof name,
                          "sph_crest_profile_%04u.csv",
                          crest_profiles++);
            std::ofstream prof(run.file(name));
            prof.precision(9);
            prof << "# soil surface above the ground at time_s = " << s.time
                 << "\nx_m,soil_surface_m\n";
            const double x0 = c.crest_monitor.footprint_lower;
            for (std::size_t k = 0; k < s.surface.size(); ++k)
              prof << x0 + (k + 0.5) * c.dp << "," << s.surface[k] << "\n";
            run.add_file(name, "soil surface of the dike over its footprint");
          }
        if (monitor)
          {
            const bool before = monitor->failed();
            const auto s      = monitor->evaluate(solver);
            monitor_csv << FailureMonitor<dim>::csv_row(s) << "\n"
                        << std::flush;
            run.set_result("sph_last_delta_H_m", s.head_difference);
            if (monitor->failed() && !before)
              record_failure();
          }
      };
      output();
      double next_checkpoint = c.checkpoint_interval > 0
                                 ? solver.time() + c.checkpoint_interval
                                 : 1e300;
      try
        {
          while (solver.time() < c.end_time * (1 - 1e-14))
            {
              if (monitor && monitor->failed() &&
                  solver.time() >= monitor->at_failure().time +
                                     c.failure_monitor.stop_after - 1e-12)
                break;
              const double k =
                std::floor(solver.time() / c.output_interval + 1e-9) + 1;
              const double target = std::min(c.end_time, k * c.output_interval);
              solver.advance_to(target, [&]() {
                std::ostringstream note;
                note.precision(3);
                note << "dt " << solver.time_step() << " s";
                progress.update(solver.time(), solver.n_steps(), note.str());
              });
              output();
              if (solver.time() >= next_checkpoint * (1 - 1e-12))
                {
                  solver.save_checkpoint(run.file("sph_checkpoint.bin"));
                  run.add_file("sph_checkpoint.bin", "SPH restart state");
                  next_checkpoint += c.checkpoint_interval;
                }
              run.checkpoint();
            }
        }
      catch (const SphFailure &e)
        {
          progress.finish();
          table.add(solver.diagnostics());
          record_failure();
          run.set_result("sph_failure", e.what());
          run.set_result("sph_snapshots_kept", snapshots.n_snapshots());
          throw;
        }
      catch (const Interrupted &e)
        {
          // Stopped after a whole step: its state is a valid restart point.
          progress.finish();
          table.add(solver.diagnostics());
          record_failure();
          solver.save_checkpoint(run.file("sph_checkpoint.bin"));
          run.add_file("sph_checkpoint.bin",
                       "SPH restart state (where the run was interrupted)");
          run.set_result("sph_interrupted_at_s", solver.time());
          run.set_result("sph_snapshots_kept", snapshots.n_snapshots());
          throw;
        }
      progress.finish();
      record_failure();
      solver.save_checkpoint(run.file("sph_checkpoint.bin"));
      run.add_file("sph_checkpoint.bin", "SPH restart state (end of run)");
      const auto final = solver.diagnostics();
      double     worst = 0;
      for (std::size_t k = 0; k < final.phase_mass.size(); ++k)
        if (initial.phase_mass[k] > 0)
          worst =
            std::max(worst,
                     std::abs((final.phase_mass[k] - final.inflow_mass[k]) /
                                initial.phase_mass[k] -
                              1.0));
      const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      run.set_result("sph_end_time_s", solver.time());
      run.set_result("sph_steps", solver.n_steps());
      run.set_result("sph_mass_relative_error", worst);
      double inflow = 0;
      for (const double m : final.inflow_mass)
        inflow += m;
      run.set_result("sph_inflow_mass_kg", inflow);
      if (!c.rainfalls.empty())
        {
          run.set_result("sph_rain_mass_kg", final.rain_mass);
          run.set_result("sph_rain_rejected_mass_kg", final.rain_rejected_mass);
        }
      run.set_result("sph_max_speed_m_per_s", final.max_speed);
      run.set_result("sph_max_density_error", final.max_density_error);
      run.set_result("sph_particle_steps_per_s",
                     double(fluid) * double(solver.timings().steps) / wall);
    }
  } // namespace

  void
  run_case(const CaseDescription &description, RunDirectory &run)
  {
    validate(description);
    if (description.dim == 2)
      run_dim<2>(description, run);
    else
      run_dim<3>(description, run);
  }
} // namespace seepfail::sph
