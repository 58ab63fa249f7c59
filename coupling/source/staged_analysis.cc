// The staged seepage-to-failure analysis (staged_analysis.h): the case-file
// entries and the driver FEM -> hand-off -> SPH -> mapping back -> FEM.
#include <seepfail/common/csv.h>
#include <seepfail/common/progress.h>
#include <seepfail/coupling/particle_mesh_transfer.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/fem/bubble_field.h>
#include <seepfail/fem/seepage_output.h>
#include <seepfail/sph/failure_monitor.h>
#include <seepfail/sph/output.h>

#include <deal.II/base/patterns.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/vector.h>

#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace seepfail::coupling
{
  namespace
  {
    std::string
    trimmed(const std::string &s)
    {
      const auto a = s.find_first_not_of(" \t");
      if (a == std::string::npos)
        return "";
      const auto b = s.find_last_not_of(" \t");
      return s.substr(a, b - a + 1);
    }

    std::vector<double>
    numbers(const std::string &entry, const std::string &text)
    {
      std::vector<double> v;
      std::string         item;
      std::string         t = text;
      for (char &ch : t)
        if (ch == ';')
          ch = ',';
      std::istringstream in(t);
      while (std::getline(in, item, ','))
        {
          item = trimmed(item);
          if (item.empty())
            continue;
          std::size_t used = 0;
          double      x    = 0;
          try
            {
              x = std::stod(item, &used);
            }
          catch (...)
            {
              used = 0;
            }
          if (used == 0 || !trimmed(item.substr(used)).empty())
            throw std::runtime_error("entry 'Staged/" + entry + "' = '" + text +
                                     "': '" + item + "' is not a number");
          v.push_back(x);
        }
      return v;
    }

    /** Thrown from the FEM's output callback when the SPH reports the
     *  ground failed and the analysis stops there. */
    struct GroundCollapsed
    {};
  } // namespace

  void
  StagedParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;
    prm.enter_subsection("Staged");
    prm.declare_entry("Criterion",
                      "prism",
                      Selection("prism|local|time"),
                      "When the FEM hands a region to the SPH: prism = "
                      "Terzaghi's prism FS (FEM/Postprocessing/Terzaghi "
                      "prism) at or below the threshold; local = local FS = "
                      "i_cr / i_up below the threshold over a connected area "
                      "of at least 'Minimum area'; time = at 'Hand-off "
                      "time'.  Checked at every FEM output time.");
    prm.declare_entry("Safety factor threshold",
                      "1",
                      Double(0),
                      "FS below which the criterion holds [-]");
    prm.declare_entry("Minimum area",
                      "0",
                      Double(0),
                      "Smallest connected area with local FS below the "
                      "threshold (criterion local) [m^2]");
    prm.declare_entry("Hand-off time",
                      "0",
                      Double(0),
                      "FEM time of the hand-off (criterion time) [s]");
    prm.declare_entry("Buffer",
                      "0.1",
                      Double(0),
                      "Distance by which the failing area is dilated into "
                      "the hand-off region (which also reaches up to the "
                      "ground surface) [m]");
    prm.declare_entry("Region",
                      "",
                      dealii::Patterns::Anything(),
                      "x0,z0 ; x1,z1 [m]: the hand-off region instead of "
                      "the one the criterion finds (needed by criterion "
                      "time); empty: from the criterion");
    prm.declare_entry("Hold time",
                      "0.8",
                      Double(0),
                      "SPH time of each hand-off [s]: the FEM heads at the "
                      "hand-off are held this long");
    prm.declare_entry("Maximum hand-offs",
                      "10",
                      Integer(1),
                      "Most hand-offs in one analysis");
    prm.declare_entry("Head increment",
                      "0.005",
                      Double(0),
                      "A further hand-off only after the head difference "
                      "has grown by this since the last one whose ground "
                      "stood [m]");
    prm.declare_entry("Safety factor decrement",
                      "0",
                      Double(0),
                      "A further hand-off at a head that has not grown "
                      "also once the criterion's FS (the prism's, or the "
                      "smallest local one) has fallen by this since the "
                      "last hand-off whose ground stood [-] (trapped air "
                      "lowers it under a held head); 0: only the head "
                      "increment starts one");
    prm.declare_entry("Wall boxes",
                      "",
                      dealii::Patterns::Anything(),
                      "SPH walls inside the region that the mesh has as "
                      "slits (a sheet pile), x0,z0 ; x1,z1 | ... [m]");
    prm.declare_entry("Boundary segment",
                      "3",
                      Integer(1),
                      "Length of one pressure-boundary segment along a cut "
                      "face of the region, in particle spacings [-]; each "
                      "carries the FEM head at its centre");
    prm.declare_entry("Initial pore pressure",
                      "hydrostatic",
                      Selection("hydrostatic|fem"),
                      "Pore pressure the SPH starts from: hydrostatic below "
                      "each column's free-water level (the FEM heads enter "
                      "through the pressure boundaries of the cut faces "
                      "within the seepage diffusion time), or fem (rho_w g "
                      "psi of the FEM at each particle)");
    // 0.02 s: in the full-domain SPH of the loose sheet pile the heads at
    // the place of the cut face (x = -0.1 m, 130 mm) fall from the
    // hydrostatic start to within 1-4 mm of the FEM's steady heads by 0.1 s.
    // A 0.2 s ramp held the face near the reservoir head, loaded the prism
    // early (0.74 mm uplift at 0.1 s against the full domain's 0.23 mm)
    // and failed the ground at 140 mm at 0.18 s (full domain: stands 0.8 s).
    prm.declare_entry("Ramp time",
                      "0.02",
                      Double(0),
                      "With Initial pore pressure = hydrostatic: SPH time "
                      "over which the heads of the cut faces go linearly "
                      "from hydrostatic to the FEM's [s] (included in the "
                      "hold time)");
    prm.declare_entry("Exchange interval",
                      "0",
                      Double(0),
                      "Two-way staggered coupling during a hold: every this "
                      "much SPH time [s] the soil's porosity is mapped back "
                      "to the mesh (Kozeny-Carman conductivity), the FEM "
                      "re-solves the seepage (one backward Euler step of "
                      "this length at the hand-off's boundary heads) and the "
                      "cut faces take its new heads over the ramp time; 0: "
                      "one-way (the hand-off's heads held)");
    prm.declare_entry("Map gas back",
                      "true",
                      Bool(),
                      "With the air-bubble field: move the field's gas "
                      "with the SPH air particles' slip relative to the "
                      "soil at each mapping back, and let the gas of those "
                      "that left the ground escape (coupling/"
                      "staged_analysis.h, map_gas_back); false: the field "
                      "keeps its gas through the holds");
    // Off by default: the shipped cases' failure heads were measured
    // without it (with it the loose sheet pile fails at the same head, the
    // dense one at its marginal 150 mm hold instead of 170 mm; README:
    // Moving the mesh).  The mesh takes the latest hand-off's ground
    // (mesh_move_step), tapered towards the cut faces (ground_displacement).
    prm.declare_entry("Move mesh",
                      "false",
                      Bool(),
                      "Move the FEM mesh with the ground the SPH deformed, "
                      "at each mapping back (exchanges and the end of a "
                      "hold): vertices to their original place plus the "
                      "latest hold's mean displacement of their cells "
                      "(tapered to zero towards a cut face), the walls, the "
                      "pile and the floor fixed, the ground surface free; a "
                      "later hand-off seeds the original ground with the "
                      "FEM state of where its material points are now");
    prm.declare_entry("Cut faces",
                      "inflow only",
                      Selection("inflow only|any"),
                      "Where the region may cut the ground: inflow only = a "
                      "face across which the FEM seepage leaves anywhere is "
                      "moved out to the mesh boundary (the SPH's outlet "
                      "layers let the ground fail early); any = every face "
                      "of the dilated region");
    prm.declare_entry("Measured critical head",
                      "0",
                      Double(0),
                      "The experiment's critical head difference, for the "
                      "report's comparison [m]; 0: none");
    prm.declare_entry("Stop at failure",
                      "true",
                      Bool(),
                      "Stop the FEM when the SPH reports the ground failed");
    prm.leave_subsection();
  }

  void
  StagedParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Staged");
    criterion              = prm.get("Criterion");
    threshold              = prm.get_double("Safety factor threshold");
    min_area               = prm.get_double("Minimum area");
    time                   = prm.get_double("Hand-off time");
    buffer                 = prm.get_double("Buffer");
    hold_time              = prm.get_double("Hold time");
    fs_decrement           = prm.get_double("Safety factor decrement");
    max_handoffs           = prm.get_integer("Maximum hand-offs");
    head_increment         = prm.get_double("Head increment");
    segment_spacings       = prm.get_integer("Boundary segment");
    stop_at_failure        = prm.get_bool("Stop at failure");
    initial_pore_pressure  = prm.get("Initial pore pressure");
    ramp_time              = prm.get_double("Ramp time");
    exchange_interval      = prm.get_double("Exchange interval");
    move_mesh              = prm.get_bool("Move mesh");
    map_gas_back           = prm.get_bool("Map gas back");
    cut_faces              = prm.get("Cut faces");
    measured_critical_head = prm.get_double("Measured critical head");
    const std::string r    = prm.get("Region");
    region.clear();
    if (!trimmed(r).empty())
      {
        region = numbers("Region", r);
        if (region.size() != 4 || !(region[2] > region[0]) ||
            !(region[3] > region[1]))
          throw std::runtime_error("entry 'Staged/Region' = '" + r +
                                   "': allowed is x0,z0 ; x1,z1 [m] with "
                                   "x1 > x0 and z1 > z0");
      }
    wall_boxes.clear();
    const std::string  w = prm.get("Wall boxes");
    std::string        item;
    std::istringstream in(w);
    while (std::getline(in, item, '|'))
      {
        if (trimmed(item).empty())
          continue;
        const auto v = numbers("Wall boxes", item);
        if (v.size() != 4 || !(v[2] > v[0]) || !(v[3] > v[1]))
          throw std::runtime_error("entry 'Staged/Wall boxes' = '" + w +
                                   "': each box is x0,z0 ; x1,z1 [m] with "
                                   "x1 > x0 and z1 > z0, boxes separated "
                                   "by '|'");
        wall_boxes.push_back(sph::Box{{v[0], v[1], 0}, {v[2], v[3], 0}});
      }
    if (hold_time <= 0)
      throw std::runtime_error("entry 'Staged/Hold time' must be positive [s]");
    prm.leave_subsection();
  }

  namespace
  {
    /** The largest total head or reservoir level prescribed at @p t less
     *  the tailwater head of the prism check [m]. */
    double
    head_difference(const fem::SeepageParameters &fem, const double t)
    {
      double h = -std::numeric_limits<double>::infinity();
      for (const auto &bc : fem.boundaries)
        if ((bc.type == "total head" || bc.type == "reservoir") &&
            !bc.hydrograph.rows.empty())
          h = std::max(h, bc.hydrograph.value(t));
      return h - fem.post.tailwater_head;
    }

    /** One hand-off's record. */
    struct HandOffRecord
    {
      double        fem_time = 0, delta_h = 0, prism_fs = 0;
      HandOffRegion region;
      HandOffMass   mass;
      std::size_t   particles    = 0;
      unsigned      segments     = 0;
      bool          failed       = false;
      double        failure_time = 0, sph_delta_h = 0, tip_speed = 0;
      double        max_uplift = 0, sph_seconds = 0, sph_end = 0;
      double        upstream_level = 0, tailwater_level = 0;
      unsigned long steps     = 0;
      unsigned      exchanges = 0, failed_exchanges = 0; ///< two-way
      /// largest vertex displacement from the original mesh [m]
      double max_mesh_move            = 0;
      double mesh_move_fraction       = 1; ///< smallest part applied
      double max_exchange_head_change = 0; ///< [m]
      /** Gas [mol per m]: the bubble field's over the region, the part the
       *  SPH's air particles carry, that of the particles that left the
       *  ground in the SPH, and the net change the mapping back gave the
       *  field. */
      double gas_moles_mesh = 0, gas_moles_particles = 0;
      double gas_moles_out_of_ground = 0, gas_moles_mapped_back = 0;
      /** Gas the mapping back moved between cells, and gas of parcels that
       *  found too little in the field about them (map_gas_back). */
      double gas_moles_moved = 0, gas_moles_short = 0;
      /** The air particles' slip relative to the soil since the hand-off,
       *  mean weighted by their gas [m]. */
      double gas_slip = 0;
      /** Range of the Kozeny-Carman factor of the mapped cells [-]. */
      double k_factor_min = std::numeric_limits<double>::infinity();
      double k_factor_max = -std::numeric_limits<double>::infinity();
    };

    /** Run the SPH of one hand-off; writes handoff_NN_* files. */
    void
    run_sph(HandOffState                                &state,
            const std::string                           &stem,
            const sph::CaseDescription                  &sph_case,
            const StagedParameters                      &staged,
            RunDirectory                                &run,
            HandOffRecord                               &rec,
            sph::ParticleSet<2>                         &final_particles,
            const std::function<void(sph::Solver<2> &)> &exchange,
            const std::function<void(sph::Solver<2> &)> &started)
    {
      const auto     start = std::chrono::steady_clock::now();
      sph::Solver<2> solver(state.prm, state.phases, state.particles);
      started(solver);
      sph::ParticleSnapshots<2> snapshots(run, stem + "_particles");
      std::unique_ptr<sph::FailureMonitor<2>> monitor;
      std::ofstream                           csv;
      if (state.monitor.enabled)
        {
          monitor =
            std::make_unique<sph::FailureMonitor<2>>(state.monitor, solver);
          csv.open(run.file(stem + "_sph_monitor.csv"));
          csv << sph::FailureMonitor<2>::csv_header() << "\n";
          run.add_file(stem + "_sph_monitor.csv",
                       "SPH of a hand-off: levels, Delta H, uplift and "
                       "velocity of Terzaghi's prism, tip speed over time");
        }
      auto output = [&]() {
        if (sph_case.write_snapshots)
          snapshots.write(solver);
        if (monitor)
          {
            const auto s   = monitor->evaluate(solver);
            rec.max_uplift = std::max(rec.max_uplift, s.prism_uplift);
            csv << sph::FailureMonitor<2>::csv_row(s) << "\n" << std::flush;
          }
      };
      output();
      const double dt_out = sph_case.output_interval;
      const double dt_ex  = staged.exchange_interval;
      double       next_exchange =
        dt_ex > 0 ? dt_ex : std::numeric_limits<double>::infinity();
      try
        {
          while (solver.time() < staged.hold_time * (1 - 1e-12))
            {
              if (monitor && monitor->failed() &&
                  solver.time() >= monitor->at_failure().time +
                                     sph_case.failure_monitor.stop_after -
                                     1e-12)
                break;
              const double k = std::floor(solver.time() / dt_out + 1e-9) + 1;
              const double t_output = std::min(staged.hold_time, k * dt_out);
              solver.advance_to(std::min(t_output, next_exchange));
              // the exchange first, so that an output shows its heads
              if (solver.time() >= next_exchange * (1 - 1e-12) &&
                  solver.time() < staged.hold_time * (1 - 1e-12))
                {
                  exchange(solver);
                  next_exchange += dt_ex;
                }
              if (solver.time() >= t_output * (1 - 1e-12))
                output();
            }
        }
      catch (const sph::SphFailure &e)
        {
          throw std::runtime_error(
            stem + ": the SPH stopped at t = " + std::to_string(solver.time()) +
            " s: " + e.what());
        }
      if (monitor && monitor->failed())
        {
          rec.failed       = true;
          rec.failure_time = monitor->at_failure().time;
          rec.sph_delta_h  = monitor->at_failure().head_difference;
          rec.tip_speed    = monitor->at_failure().tip_speed;
        }
      rec.steps   = solver.n_steps();
      rec.sph_end = solver.time();
      rec.sph_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      final_particles = solver.particles();
      // The last state for the report's snapshot figure and for a look at
      // the numbers without an HDF5 reader: position, velocity, phase name,
      // kind, pressure (a soil particle's: the pore pressure about it),
      // density, porosity and the soil's effective stress (compression
      // negative; zero for the fluids).
      {
        std::ofstream out(run.file(stem + "_particles_final.csv"));
        out << "# SPH particles at the end of " << stem
            << " (t = " << solver.time()
            << " s); kind: fluid, wall, pressure; effective stress of the "
               "soil, compression negative\n"
            << "x_m,z_m,vx_m_per_s,vz_m_per_s,phase,kind,pressure_Pa,"
               "density_kg_per_m3,porosity,stress_xx_Pa,stress_zz_Pa,"
               "stress_xz_Pa\n";
        const auto &ps       = solver.particles();
        const bool  has_soil = !ps.stress.empty() && !ps.porosity.empty();
        out << std::setprecision(9);
        for (std::size_t i = 0; i < ps.size(); ++i)
          {
            out << ps.x[i][0] << "," << ps.x[i][1] << "," << ps.v[i][0] << ","
                << ps.v[i][1] << ","
                << (ps.kind[i] == sph::ParticleKind::wall
                      ? std::string("wall")
                      : state.phases[ps.phase[i]].name)
                << ","
                << (ps.kind[i] == sph::ParticleKind::fluid
                      ? "fluid"
                      : (ps.kind[i] == sph::ParticleKind::wall ? "wall"
                                                               : "pressure"))
                << "," << ps.p[i] << "," << ps.rho[i] << ","
                << (has_soil ? ps.porosity[i] : 1.0);
            const bool soil =
              has_soil && ps.kind[i] == sph::ParticleKind::fluid &&
              state.phases[ps.phase[i]].model == sph::PhaseModel::soil;
            if (soil)
              out << "," << ps.stress[i](0, 0) << "," << ps.stress[i](1, 1)
                  << "," << ps.stress[i](0, 1) << "\n";
            else
              out << ",0,0,0\n";
          }
        run.add_file(stem + "_particles_final.csv",
                     "SPH particles at the end of the hand-off");
      }
    }
  } // namespace

  void
  check_staged_region(const fem::RichardsProblem<2> &problem,
                      const StagedParameters        &staged)
  {
    if (staged.region.size() != 4)
      return;
    // A given region off the mesh would fail only at its hand-off.
    const auto box = dealii::GridTools::compute_bounding_box(
                       problem.get_dof_handler().get_triangulation())
                       .get_boundary_points();
    const auto &r = staged.region; // x0, z0, x1, z1
    if (r[2] <= box.first[0] || r[0] >= box.second[0] || r[3] <= box.first[1] ||
        r[1] >= box.second[1])
      {
        std::ostringstream s;
        s << "entry 'Staged/Region' = " << r[0] << "," << r[1] << " ; " << r[2]
          << "," << r[3] << " lies outside the mesh [" << box.first[0] << ", "
          << box.second[0] << "] x [" << box.first[1] << ", " << box.second[1]
          << "] m";
        throw std::runtime_error(s.str());
      }
  }

  void
  run_staged_analysis(const fem::SeepageParameters   &fem,
                      const sph::CaseDescription     &sph_case,
                      const StagedParameters         &staged,
                      RunDirectory                   &run,
                      MPI_Comm                        comm,
                      const fem::AirBubbleParameters &bubbles,
                      const fem::BubbleFieldSettings &bubble_settings)
  {
    if (fem.dim != 2 || sph_case.dim != 2)
      throw std::runtime_error(
        "Analysis = staged: this version is two-dimensional (FEM and SPH "
        "Dimension = 2)");
    if (dealii::Utilities::MPI::n_mpi_processes(comm) != 1)
      throw std::runtime_error(
        "Analysis = staged runs on one MPI process in this version (the SPH "
        "uses OpenMP threads); start it without mpirun");
    if (fem.time.mode != "transient")
      throw std::runtime_error(
        "Analysis = staged needs FEM/Time/Mode = transient (the FEM marches "
        "the hydrograph and hands off when the criterion holds)");
    fem.validate();
    const auto t_start = std::chrono::steady_clock::now();

    fem::RichardsProblem<2> problem(fem, comm);
    problem.setup();
    check_staged_region(problem, staged);
    fem::SeepageOutput<2> output(problem, run);
    const auto            n_cells =
      problem.get_dof_handler().get_triangulation().n_active_cells();
    // Cell fields of the mapping back, shown in every VTU from the start.
    dealii::Vector<float> porosity(n_cells), disp_x(n_cells), disp_z(n_cells),
      stress_xx(n_cells), stress_zz(n_cells), stress_xz(n_cells),
      k_factor(n_cells);
    for (const auto &cell : problem.get_dof_handler().active_cell_iterators())
      porosity[cell->active_cell_index()] =
        problem.soil(cell->material_id()).porosity;
    k_factor = 1.0f;
    output.add_cell_field("sph_porosity", porosity);
    output.add_cell_field("sph_displacement_x", disp_x);
    output.add_cell_field("sph_displacement_z", disp_z);
    output.add_cell_field("sph_effective_stress_xx", stress_xx);
    output.add_cell_field("sph_effective_stress_zz", stress_zz);
    output.add_cell_field("sph_effective_stress_xz", stress_xz);
    output.add_cell_field("conductivity_factor", k_factor);
    // The slow air-bubble model on the cells (fem/bubble_field.h): its gas
    // lowers the critical gradient the criterion sees and is seeded as SPH
    // air particles at each hand-off.
    std::unique_ptr<fem::BubbleField<2>> bubble_field;
    if (bubble_settings.enabled)
      bubble_field = std::make_unique<fem::BubbleField<2>>(problem,
                                                           bubbles,
                                                           bubble_settings,
                                                           run,
                                                           output);

    CsvTable table(run.file("staged_handoffs.csv"),
                   {"handoff",
                    "fem_time_s",
                    "delta_H_m",
                    "prism_safety_factor",
                    "min_local_safety_factor",
                    "low_fs_area_m2",
                    "region_x0_m",
                    "region_z0_m",
                    "region_x1_m",
                    "region_z1_m",
                    "particles",
                    "pressure_segments",
                    "soil_mass_error",
                    "water_mass_error",
                    "gas_volume_mesh_m2",
                    "gas_volume_particles_m2",
                    "gas_mesh_mol",
                    "gas_particles_mol",
                    "gas_out_of_ground_mol",
                    "gas_mapped_back_mol",
                    "gas_moved_mol",
                    "sph_upstream_level_m",
                    "sph_tailwater_level_m",
                    "sph_failed",
                    "sph_failure_time_s",
                    "sph_delta_H_at_failure_m",
                    "sph_tip_speed_m_per_s",
                    "sph_max_uplift_m",
                    "sph_steps",
                    "sph_wall_s"},
                   {"one row per FEM -> SPH hand-off: the FEM state that "
                    "triggered it, the region, the hand-off's mass balance "
                    "(particles / mesh - 1), the gas [mol per m] of the "
                    "bubble field over the region, on the air particles, "
                    "on those that left the ground in the SPH, the net "
                    "change its mapping back gave the field and what it "
                    "moved between cells, the SPH's result"});
    run.add_file("staged_handoffs.csv",
                 "hand-offs: criterion, region, mass balance, SPH failure");

    std::vector<HandOffRecord> records;
    // Staged / Move mesh: the vertices' displacement from the original
    // mesh (the ground of the latest hand-off that mapped back).
    std::vector<dealii::Tensor<1, 2>> mesh_moved(
      problem.get_dof_handler().get_triangulation().n_vertices());
    const std::vector<dealii::Point<2>> original_vertices =
      problem.get_dof_handler().get_triangulation().get_vertices();
    double           last_standing = -std::numeric_limits<double>::infinity();
    double           last_standing_fs = std::numeric_limits<double>::infinity();
    double           sph_seconds      = 0;
    bool             collapsed        = false;
    ProgressReporter progress(std::cerr,
                              ProgressReporter::stderr_is_terminal(),
                              "staged",
                              fem.time.end_time);

    auto hand_off = [&]() {
      const double t  = problem.time();
      const double dh = head_difference(fem, t);
      if (records.size() >= staged.max_handoffs ||
          (!(dh > 0) && staged.criterion != "time"))
        return;
      // A further hand-off once the head has grown, or (with a decrement)
      // once the FS has fallen at the same head, since the last one whose
      // ground stood.
      const bool head_grown =
        dh >= last_standing + staged.head_increment - 1e-12;
      if (!head_grown && !(staged.fs_decrement > 0))
        return;
      double     prism_fs = fem.post.prism
                              ? output.terzaghi_prism().safety_factor
                              : std::numeric_limits<double>::infinity();
      HandOffGas gas;
      if (bubble_field)
        {
          bubble_field->gas_by_cell(gas.air_content, gas.excess_pressure);
          gas.moles = bubble_field->moles_by_cell();
          // Terzaghi's prism FS is i_cr D / (mean head loss over D) for the
          // plain prism, so with bubbles it scales by the D x D square's
          // i_cr(e) over the bubble-free i_cr (P1 eq. 2.5.1).
          const auto sq = bubble_field->square();
          if (sq.found && std::isfinite(prism_fs))
            {
              const auto &soil0 = problem.soil(
                problem.get_dof_handler().begin_active()->material_id());
              prism_fs *= sq.i_cr / soil0.critical_gradient();
            }
        }
      HandOffRegion region;
      if (!find_hand_off_region(problem, fem, staged, prism_fs, region, &gas))
        return;
      const double fs_now =
        staged.criterion == "local" ? region.min_local_fs : prism_fs;
      if (!head_grown &&
          !(fs_now <= last_standing_fs - staged.fs_decrement + 1e-12))
        return;
      HandOffRecord rec;
      rec.fem_time = t;
      rec.delta_h  = dh;
      rec.prism_fs = prism_fs;
      rec.region   = region;
      std::ostringstream stem;
      stem << "handoff_" << std::setw(2) << std::setfill('0')
           << records.size() + 1;
      auto state =
        seed_hand_off(problem,
                      fem,
                      sph_case,
                      staged,
                      region,
                      &gas,
                      staged.move_mesh ? &original_vertices : nullptr);
      rec.mass            = state.mass;
      rec.particles       = state.particles.size();
      rec.segments        = state.n_pressure_segments;
      rec.upstream_level  = state.upstream_level;
      rec.tailwater_level = state.tailwater_level;
      int soil_phase      = -1;
      for (std::size_t k = 0; k < state.phases.size(); ++k)
        if (state.phases[k].is_soil())
          soil_phase = static_cast<int>(k);
      // The air particles as of the last mapping back (map_gas_back): the
      // bubble field's gas moves with them.
      const bool track_gas = bubble_field && staged.map_gas_back &&
                             state.air_phase >= 0 && state.gas_moles_per_kg > 0;
      rec.gas_moles_mesh = state.mass.gas_moles_mesh;
      auto parcels =
        gas_parcels(state.particles, state.air_phase, state.gas_moles_per_kg);
      for (const auto &pc : parcels)
        rec.gas_moles_particles += pc.second.amount;
      // The initial soil positions by id, for the displacement.
      std::map<std::uint32_t, sph::Vec<2>> x0;
      for (std::size_t i = 0; i < state.particles.size(); ++i)
        if (state.particles.kind[i] == sph::ParticleKind::fluid &&
            state.particles.phase[i] == soil_phase)
          x0[state.particles.id[i]] = state.particles.x[i];
      // Particles -> mesh (map_back_to_mesh): porosity, displacement and
      // effective stress per cell; the conductivity follows the void ratio
      // (Kozeny-Carman).
      const auto &R = state.description.domain;
      // With the bubble field's gas in the region the soil particles were
      // seeded with the porosity n0 + a (the gas in the place of soil, P1
      // 2.5), which the FEM's field already counts (i_cr, S_w^3): the
      // Kozeny-Carman factor then takes the SPH's change from its own seeded
      // state, mapped the same way (so that the interpolation's smoothing at
      // the gas zone's edge cancels), not from the bubble-free n0.  Without
      // it the factor of a cell at a = 0.02 of the loose sand was
      // KC(0.99)/KC(0.92) = 1.22 where nothing had moved.
      std::map<unsigned int, double> seeded_porosity;
      auto                           seeded = [&](sph::Solver<2> &solver) {
        // The SPH's own porosity of the seeded state (its first kernel sum
        // of the soil's density, which smooths the n0 + a of the seeding).
        if (gas.any())
          for (const auto &m : map_back_to_mesh(problem,
                                                solver.particles(),
                                                soil_phase,
                                                x0,
                                                sph_case.h_factor * sph_case.dp,
                                                R))
            seeded_porosity[m.cell] = m.porosity;
      };
      auto map_back = [&](const sph::ParticleSet<2> &particles) {
        if (problem.conductivity_factor.empty())
          problem.conductivity_factor.assign(n_cells, 1.0);
        const auto cells = map_back_to_mesh(problem,
                                            particles,
                                            soil_phase,
                                            x0,
                                            sph_case.h_factor * sph_case.dp,
                                            R);
        if (staged.move_mesh)
          {
            // To the latest ground (mesh_move_step), from where the mesh
            // is: the earlier hand-offs' and exchanges' moves are in it.
            std::vector<bool> reached;
            const auto        step = mesh_move_step(
              ground_displacement(problem, cells, R, staged.buffer, &reached),
              mesh_moved,
              reached);
            double largest = 0;
            for (const auto &u : step)
              largest = std::max(largest, u.norm());
            if (largest > 0)
              {
                const double fraction = problem.move_vertices(step);
                for (std::size_t k = 0; k < step.size(); ++k)
                  mesh_moved[k] += fraction * step[k];
                rec.mesh_move_fraction =
                  std::min(rec.mesh_move_fraction, fraction);
              }
            for (const auto &u : mesh_moved)
              rec.max_mesh_move = std::max(rec.max_mesh_move, u.norm());
          }
        for (const auto &m : cells)
          {
            const auto &soil   = problem.soil(m.material_id);
            const auto  id     = m.cell;
            porosity[id]       = m.porosity;
            disp_x[id]         = m.ux;
            disp_z[id]         = m.uz;
            stress_xx[id]      = m.stress_xx;
            stress_zz[id]      = m.stress_zz;
            stress_xz[id]      = m.stress_xz;
            const auto   n_ref = seeded_porosity.find(id);
            const double e_ref = n_ref == seeded_porosity.end()
                                   ? soil.void_ratio
                                   : n_ref->second / (1 - n_ref->second);
            const double f =
              kozeny_carman_ratio(m.porosity / (1 - m.porosity), e_ref);
            problem.conductivity_factor[id] = f;
            k_factor[id]                    = f;
            rec.k_factor_min                = std::min(rec.k_factor_min, f);
            rec.k_factor_max                = std::max(rec.k_factor_max, f);
          }
        if (bubble_field)
          bubble_field->set_base_conductivity_factor(
            std::vector<double>(k_factor.begin(), k_factor.end()));
        if (track_gas)
          {
            // On the mesh as moved above.
            const auto g =
              map_gas_back(problem,
                           bubble_field->moles_by_cell(),
                           parcels,
                           particles,
                           state.air_phase,
                           soil_phase,
                           x0,
                           sph_case.h_factor * sph_case.dp,
                           soil_phase >= 0
                             ? state.phases[soil_phase].permeability
                             : 0.0);
            rec.gas_moles_mapped_back += bubble_field->add_gas(g.change);
            rec.gas_moles_moved += g.moved;
            rec.gas_moles_short += g.short_of_gas;
            rec.gas_moles_out_of_ground += g.left_ground;
            double w = 0, ws = 0;
            for (const auto &pc : parcels)
              {
                w += pc.second.amount;
                ws += pc.second.amount * pc.second.slip.norm();
              }
            rec.gas_slip = w > 0 ? ws / w : 0.0;
          }
      };

      // The two-way staggered exchange (Exchange interval): the SPH's
      // ground to the mesh, one FEM step at the hand-off's boundary heads,
      // the FEM's new heads to the cut faces.  The FEM's time goes on by
      // the hold, and the air-bubble field with it.
      std::unique_ptr<CsvTable> exchanges;
      if (staged.exchange_interval > 0)
        {
          exchanges = std::make_unique<CsvTable>(
            run.file(stem.str() + "_exchanges.csv"),
            std::vector<std::string>{"sph_time_s",
                                     "fem_time_s",
                                     "fem_converged",
                                     "fem_iterations",
                                     "segments",
                                     "max_head_change_m",
                                     "mean_head_change_m",
                                     "fem_wall_s"},
            std::vector<std::string>{
              "two-way exchanges of the hold: the FEM step with the SPH's "
              "porosity and the change of the cut faces' heads it gave"});
          run.add_file(stem.str() + "_exchanges.csv",
                       "two-way exchanges of a hand-off's hold (FEM step, "
                       "change of the cut faces' heads)");
        }
      auto exchange = [&](sph::Solver<2> &solver) {
        const auto started = std::chrono::steady_clock::now();
        map_back(solver.particles());
        problem.boundary_time = t;
        fem::StepStatistics st;
        try
          {
            st = problem.step(staged.exchange_interval);
          }
        catch (...)
          {
            problem.boundary_time = std::numeric_limits<double>::quiet_NaN();
            throw;
          }
        problem.boundary_time = std::numeric_limits<double>::quiet_NaN();
        CutFaceUpdate u;
        // The bubble field goes on with the FEM's step (the SPH's air
        // particles gave it their moves just before, map_back).
        if (st.converged && bubble_field)
          bubble_field->advance(staged.exchange_interval);
        if (st.converged)
          u = update_cut_face_heads(problem, state, solver, staged.ramp_time);
        else
          ++rec.failed_exchanges;
        ++rec.exchanges;
        rec.max_exchange_head_change =
          std::max(rec.max_exchange_head_change, u.max_head_change);
        exchanges->add_row({solver.time(),
                            problem.time(),
                            st.converged ? 1.0 : 0.0,
                            double(st.nonlinear_iterations),
                            double(u.segments),
                            u.max_head_change,
                            u.mean_head_change,
                            std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - started)
                              .count()});
        exchanges->flush();
      };

      sph::ParticleSet<2> after;
      run_sph(state,
              stem.str(),
              sph_case,
              staged,
              run,
              rec,
              after,
              exchange,
              seeded);
      sph_seconds += rec.sph_seconds;
      map_back(after);

      table.add_row({double(records.size() + 1),
                     rec.fem_time,
                     rec.delta_h,
                     rec.prism_fs,
                     region.min_local_fs,
                     region.low_fs_area,
                     R.lower[0],
                     R.lower[1],
                     R.upper[0],
                     state.description.fills.front().box.upper[1],
                     double(rec.particles),
                     double(rec.segments),
                     rec.mass.soil_error(),
                     rec.mass.water_error(),
                     rec.mass.gas_mesh,
                     rec.mass.gas_particles,
                     rec.gas_moles_mesh,
                     rec.gas_moles_particles,
                     rec.gas_moles_out_of_ground,
                     rec.gas_moles_mapped_back,
                     rec.gas_moles_moved,
                     rec.upstream_level,
                     rec.tailwater_level,
                     rec.failed ? 1.0 : 0.0,
                     rec.failed ? rec.failure_time : NAN,
                     rec.failed ? rec.sph_delta_h : NAN,
                     rec.failed ? rec.tip_speed : NAN,
                     rec.max_uplift,
                     double(rec.steps),
                     rec.sph_seconds});
      table.flush();
      records.push_back(rec);
      if (!rec.failed)
        {
          last_standing    = dh;
          last_standing_fs = fs_now;
        }
      else
        {
          collapsed = true;
          if (staged.stop_at_failure)
            throw GroundCollapsed{};
        }
    };

    try
      {
        problem.run([&]() {
          if (bubble_field)
            bubble_field->write(); // first: the VTU shows its cell fields
          output.write();
          hand_off();
          std::ostringstream note;
          note << records.size()
               << " hand-offs, dt = " << problem.last_step_size << " s";
          progress.update(problem.time(), problem.n_steps, note.str());
          run.checkpoint();
        });
      }
    catch (const GroundCollapsed &)
      {
        output.write(); // the state with the mapped-back ground
      }
    progress.finish();
    output.finish();
    if (bubble_field)
      bubble_field->finish();

    nlohmann::json list = nlohmann::json::array();
    for (const auto &r : records)
      list.push_back(
        {{"fem_time_s", r.fem_time},
         {"delta_H_m", r.delta_h},
         {"prism_safety_factor", r.prism_fs},
         {"reason", r.region.reason},
         {"region_m", {r.region.x0, r.region.z0, r.region.x1, r.region.z1}},
         {"particles", r.particles},
         {"soil_mass_error", r.mass.soil_error()},
         {"water_mass_error", r.mass.water_error()},
         {"gas_volume_mesh_m2", r.mass.gas_mesh},
         {"gas_volume_particles_m2", r.mass.gas_particles},
         {"gas_mesh_mol", r.gas_moles_mesh},
         {"gas_particles_mol", r.gas_moles_particles},
         {"gas_out_of_ground_mol", r.gas_moles_out_of_ground},
         {"gas_mapped_back_mol", r.gas_moles_mapped_back},
         {"gas_moved_mol", r.gas_moles_moved},
         {"gas_short_mol", r.gas_moles_short},
         {"gas_slip_m", r.gas_slip},
         {"conductivity_factor_min",
          std::isfinite(r.k_factor_min) ? r.k_factor_min : 1.0},
         {"conductivity_factor_max",
          std::isfinite(r.k_factor_max) ? r.k_factor_max : 1.0},
         {"pile_wall_area_m2", r.mass.wall_volume},
         {"sph_upstream_level_m", r.upstream_level},
         {"sph_tailwater_level_m", r.tailwater_level},
         {"sph_failed", r.failed},
         {"sph_failure_time_s", r.failed ? r.failure_time : -1.0},
         {"sph_delta_H_at_failure_m", r.failed ? r.sph_delta_h : -1.0},
         {"sph_max_uplift_m", r.max_uplift},
         {"exchanges", r.exchanges},
         {"failed_exchanges", r.failed_exchanges},
         {"max_exchange_head_change_m", r.max_exchange_head_change},
         {"max_mesh_move_m", r.max_mesh_move},
         {"mesh_move_fraction", r.mesh_move_fraction},
         {"sph_wall_s", r.sph_seconds}});
    run.set_result("staged_handoffs", list);
    run.set_result("staged_n_handoffs", records.size());
    run.set_result("staged_ground_failed", collapsed);
    if (collapsed)
      {
        run.set_result("staged_delta_H_at_failure_m", records.back().delta_h);
        run.set_result("staged_sph_delta_H_at_failure_m",
                       records.back().sph_delta_h);
        run.set_result("staged_fem_time_at_failure_s", records.back().fem_time);
      }
    if (std::isfinite(last_standing))
      run.set_result("staged_last_standing_delta_H_m", last_standing);
    const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start)
        .count();
    if (staged.measured_critical_head > 0)
      run.set_result("measured_critical_head_m", staged.measured_critical_head);
    run.set_result("staged_sph_wall_s", sph_seconds);
    run.set_result("staged_wall_s", wall);
    run.set_result("staged_threads", omp_get_max_threads());
  }
} // namespace seepfail::coupling
