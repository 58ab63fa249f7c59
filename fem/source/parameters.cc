// The FEM case-file entries: declaration, parsing and validation.
#include <seepfail/fem/seepage_analysis.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace seepfail::fem
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::FileName;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  using dealii::Patterns::Selection;

  namespace
  {
    const char *time_series_doc =
      "a list 't1:v1, t2:v2, ...' with time t [s]; two rows with the same "
      "time make a step, the value is linear between rows and held after "
      "the last one";

    std::vector<std::string>
    split_names(const std::string &s)
    {
      std::vector<std::string> out;
      for (const auto &n : dealii::Utilities::split_string_list(s, ','))
        if (!n.empty())
          out.push_back(n);
      return out;
    }

    std::vector<std::vector<double>>
    parse_rows(const std::string &s)
    {
      std::vector<std::vector<double>> out;
      for (const auto &row : dealii::Utilities::split_string_list(s, ';'))
        if (!row.empty())
          out.push_back(dealii::Utilities::string_to_double(
            dealii::Utilities::split_string_list(row, ',')));
      return out;
    }

    std::vector<double>
    parse_doubles(const std::string &s)
    {
      return dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(s, ','));
    }

    [[noreturn]] void
    fail(const std::string &entry, const std::string &what)
    {
      throw std::runtime_error("FEM case entry '" + entry + "': " + what);
    }
  } // namespace

  // ---------------------------------------------------------------- TimeSeries
  TimeSeries
  TimeSeries::parse(const std::string &text, const std::string &entry)
  {
    TimeSeries series;
    for (const auto &item : dealii::Utilities::split_string_list(text, ','))
      {
        if (item.empty())
          continue;
        const auto parts = dealii::Utilities::split_string_list(item, ':');
        if (parts.size() != 2)
          fail(entry, "'" + item + "' is not 'time:value'");
        try
          {
            series.rows.emplace_back(
              dealii::Utilities::string_to_double(parts[0]),
              dealii::Utilities::string_to_double(parts[1]));
          }
        catch (...)
          {
            fail(entry, "'" + item + "' is not two numbers 'time:value'");
          }
      }
    return series;
  }

  bool
  TimeSeries::is_sorted() const
  {
    for (std::size_t j = 1; j < rows.size(); ++j)
      if (rows[j].first < rows[j - 1].first)
        return false;
    return true;
  }

  double
  TimeSeries::value(double t) const
  {
    if (rows.empty())
      return 0.0;
    if (t <= rows.front().first)
      return rows.front().second;
    for (std::size_t j = 1; j < rows.size(); ++j)
      if (t <= rows[j].first)
        {
          const auto &[t0, v0] = rows[j - 1];
          const auto &[t1, v1] = rows[j];
          if (t1 == t0)
            return v0;
          return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
        }
    return rows.back().second;
  }

  double
  TimeSeries::next_break_after(double t) const
  {
    for (const auto &r : rows)
      if (r.first > t * (1 + 1e-12) + 1e-12)
        return r.first;
    return std::numeric_limits<double>::infinity();
  }

  // ------------------------------------------------------------ SoilParameters
  double
  SoilParameters::effective_void_ratio() const
  {
    if (porosity_from == "void ratio")
      return void_ratio;
    if (porosity_from == "relative density")
      // e = e_max - D_r (e_max - e_min)   (DESIGN.md, Toyoura sand)
      return e_max - relative_density * (e_max - e_min);
    return porosity / (1 - porosity);
  }

  double
  SoilParameters::effective_porosity() const
  {
    const double e = effective_void_ratio();
    return e / (1 + e);
  }

  // ----------------------------------------------------------------- declare
  void
  SeepageParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("FEM");
    prm.enter_subsection("Mesh");
    {
      prm.declare_entry("Dimension",
                        "2",
                        Integer(2, 3),
                        "Spatial dimension (2 = vertical cross-section x-z "
                        "with z the second coordinate, 3 = x-y-z). The last "
                        "coordinate is the elevation z [m].");
      prm.declare_entry(
        "Source",
        "box",
        Selection("gmsh|box|box with sheet pile"),
        "Where the mesh comes from. 'gmsh': the file below (physical groups "
        "name soils and boundaries). 'box': a rectangle/box with cell group "
        "'domain' and faces 'left','right' (x), 'front','back' (y, 3D), "
        "'bottom','top' (z). 'box with sheet pile': 2D box with an "
        "impermeable slit (face group 'sheet pile') from the top down at x "
        "= Sheet pile x, the top split into 'upstream surface' (x < pile) and "
        "'downstream surface'.");
      prm.declare_entry("File",
                        "",
                        FileName(),
                        "Gmsh .msh file (format 2 or 4, ASCII), relative to "
                        "the case file.");
      prm.declare_entry("Lower corner",
                        "0, 0",
                        List(Double(), 2, 3),
                        "Box lower corner [m].");
      prm.declare_entry("Upper corner",
                        "1, 1",
                        List(Double(), 2, 3),
                        "Box upper corner [m].");
      prm.declare_entry("Subdivisions",
                        "10, 10",
                        List(Integer(1), 2, 3),
                        "Box cells per direction before refinement.");
      prm.declare_entry("Sheet pile x",
                        "0.5",
                        Double(),
                        "x of the sheet pile slit [m] (must be a grid line).");
      prm.declare_entry("Sheet pile penetration",
                        "0.25",
                        Double(0),
                        "Depth of the slit below the top D [m] (a multiple "
                        "of the cell height).");
      prm.declare_entry("Top strip width",
                        "0",
                        Double(0),
                        "Source = box: the top faces with x < lower x + this "
                        "width form the face group 'top strip' (e.g. a "
                        "recharge strip), the rest stays 'top' [m]; 0: no "
                        "strip.");
      prm.declare_entry("Global refinements",
                        "0",
                        Integer(0, 12),
                        "Uniform refinements of the coarse mesh.");
      prm.declare_entry("Degree",
                        "1",
                        Integer(1, 3),
                        "Polynomial degree of the Lagrange (Q_p) elements.");
    }
    prm.leave_subsection();

    for (unsigned int s = 1; s <= max_soils; ++s)
      {
        prm.enter_subsection("Soil " + std::to_string(s));
        prm.declare_entry("Physical groups",
                          "",
                          dealii::Patterns::Anything(),
                          "Comma-separated cell physical-group names of this "
                          "soil ('domain' for a box). Empty: slot unused.");
        prm.declare_entry(
          "Model",
          "van genuchten",
          Selection("van genuchten|brooks corey|seed k theta|tabulated"),
          "Retention/conductivity model: van Genuchten-Mualem, Brooks-Corey, "
          "the seed's k(theta) (P3 eq. 2.8.2) with van Genuchten retention, "
          "or a table.");
        prm.declare_entry("Saturated conductivity",
                          "1e-5",
                          List(Double(0), 1, 3),
                          "K_s [m/s]: one value (isotropic) or one per "
                          "principal axis (x, z) / (x, y, z).");
        prm.declare_entry("Anisotropy angle",
                          "0",
                          Double(-90, 90),
                          "Rotation of the first principal axis from x "
                          "[degrees] (2D).");
        prm.declare_entry("Residual water content",
                          "0.05",
                          Double(0, 1),
                          "theta_r [-].");
        prm.declare_entry("Saturated water content",
                          "-1",
                          Double(-1, 1),
                          "theta_s [-]; -1 means equal to the porosity.");
        prm.declare_entry("Porosity from",
                          "porosity",
                          Selection("porosity|void ratio|relative density"),
                          "How porosity n and void ratio e are given; "
                          "relative density: e = e_max - D_r (e_max - e_min).");
        prm.declare_entry("Porosity", "0.4", Double(0, 1), "n [-].");
        prm.declare_entry("Void ratio", "0.667", Double(0), "e [-].");
        prm.declare_entry("Maximum void ratio",
                          "0.97",
                          Double(0),
                          "e_max [-] (Toyoura sand 0.97).");
        prm.declare_entry("Minimum void ratio",
                          "0.60",
                          Double(0),
                          "e_min [-] (Toyoura sand 0.60).");
        prm.declare_entry("Relative density",
                          "0.5",
                          Double(0, 1),
                          "D_r [-] (fraction, e.g. 0.14 loose, 0.81 dense).");
        prm.declare_entry("Specific storage",
                          "1e-5",
                          Double(0),
                          "S_s [1/m] of the saturated zone.");
        prm.declare_entry("Specific gravity",
                          "2.65",
                          Double(1),
                          "G_s of the grains [-] (for i_cr).");
        prm.declare_entry("Alpha",
                          "3.0",
                          Double(0),
                          "van Genuchten alpha [1/m].");
        prm.declare_entry("N", "2.0", Double(1), "van Genuchten n [-] (> 1).");
        prm.declare_entry("Pore connectivity",
                          "0.5",
                          Double(),
                          "Mualem L [-].");
        prm.declare_entry("Air entry head",
                          "0.1",
                          Double(0),
                          "Brooks-Corey psi_b [m] (> 0).");
        prm.declare_entry("Lambda",
                          "2.0",
                          Double(0),
                          "Brooks-Corey lambda [-].");
        prm.declare_entry("Table",
                          "",
                          List(List(Double(), 3, 3, ","), 0, 10000, ";"),
                          "Tabulated curve 'psi,theta,kr; psi,theta,kr; ...' "
                          "with psi [m] increasing, theta [-], k_r [-].");
        prm.leave_subsection();
      }

    for (unsigned int b = 1; b <= max_boundaries; ++b)
      {
        prm.enter_subsection("Boundary " + std::to_string(b));
        prm.declare_entry("Physical groups",
                          "",
                          dealii::Patterns::Anything(),
                          "Comma-separated face physical-group names. Empty: "
                          "slot unused. Faces in no slot are no-flow.");
        prm.declare_entry(
          "Type",
          "no flow",
          Selection("no flow|total head|reservoir|seepage face|flux|rainfall"),
          "'total head': h = hydrograph(t). 'reservoir': h = level(t) where "
          "z < level, seepage face above. 'seepage face': outflow only at "
          "psi = 0, else no flow (active set). 'flux': given inflow. "
          "'rainfall': given inflow, switching to psi = 0 where the soil "
          "ponds.");
        prm.declare_entry("Hydrograph",
                          "0:0",
                          dealii::Patterns::Anything(),
                          std::string("Total head or reservoir level [m]: ") +
                            time_series_doc);
        prm.declare_entry("Flux",
                          "0:0",
                          dealii::Patterns::Anything(),
                          std::string("Inflow flux normal to the face [m/s] "
                                      "(positive into the soil): ") +
                            time_series_doc);
        prm.leave_subsection();
      }

    prm.enter_subsection("Time");
    {
      prm.declare_entry("Mode",
                        "steady",
                        Selection("steady|transient"),
                        "steady: march in pseudo-time with growing steps "
                        "until psi stops changing; transient: to End time.");
      prm.declare_entry("End time", "3600", Double(0), "[s].");
      prm.declare_entry("Initial time step", "1", Double(0), "[s].");
      prm.declare_entry("Minimum time step",
                        "1e-6",
                        Double(0),
                        "[s]; below it the run fails.");
      prm.declare_entry("Maximum time step", "3600", Double(0), "[s].");
      prm.declare_entry("Growth factor",
                        "1.5",
                        Double(1),
                        "Step growth after an easy convergence [-].");
      prm.declare_entry("Shrink factor",
                        "0.5",
                        Double(0, 1),
                        "Step reduction after a failed step [-].");
      prm.declare_entry("Easy iterations",
                        "6",
                        Integer(1),
                        "Picard iterations at or below which the step grows.");
      prm.declare_entry("Output interval",
                        "0",
                        Double(0),
                        "Simulated time between outputs [s]; 0: every step.");
      prm.declare_entry("Steady tolerance",
                        "1e-8",
                        Double(0),
                        "Steady mode: stop when max |dpsi| per step [m] is "
                        "below this (after at least 2 steps).");
      prm.declare_entry("Initial condition",
                        "hydrostatic",
                        Selection("hydrostatic|uniform"),
                        "hydrostatic: psi = water table - z; uniform: psi = "
                        "Initial pressure head.");
      prm.declare_entry("Initial water table",
                        "0",
                        Double(),
                        "Elevation of the initial water table [m].");
      prm.declare_entry("Initial pressure head",
                        "-1",
                        Double(),
                        "Uniform initial psi [m].");
    }
    prm.leave_subsection();

    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Maximum iterations",
                      "50",
                      Integer(1),
                      "Picard or Newton iterations per step before the step "
                      "is retried with a smaller one.");
    prm.declare_entry("Tolerance",
                      "1e-7",
                      Double(0),
                      "Convergence: max |psi^{m+1} - psi^m| [m].");
    prm.declare_entry("Relaxation",
                      "1.0",
                      Double(0, 1),
                      "Picard under-relaxation factor [-].");
    prm.declare_entry("Minimum moisture capacity",
                      "1e-4",
                      Double(0),
                      "Floor of C = dtheta/dpsi in the Picard matrix [1/m]; "
                      "it changes the iteration, not the converged (mass-"
                      "conservative) step.");
    prm.declare_entry("Maximum update",
                      "0",
                      Double(0),
                      "Largest change of psi per Picard iteration [m]; "
                      "larger updates are clipped (0: no clipping). Newton: "
                      "each node's update is clipped to it before the line "
                      "search.");
    prm.declare_entry("Steady method",
                      "newton",
                      Selection("newton|pseudo time"),
                      "Steady mode only. newton: from the saturated (linear) "
                      "solution, Newton's method with a line search on the "
                      "steady equation, falling back to pseudo time if it "
                      "fails; pseudo time: march with growing steps.");
    prm.declare_entry("Transient method",
                      "picard",
                      Selection("picard|newton"),
                      "Transient mode only: the nonlinear iteration of each "
                      "backward Euler step. picard: modified Picard (Celia "
                      "et al. 1990); newton: Newton's method with the exact "
                      "Jacobian (storage dtheta/dpsi + S_s S_w and dk_r/dpsi) "
                      "and a line search, GMRES-AMG linear solves. Both keep "
                      "theta in the time derivative (mass-conservative).");
    prm.declare_entry("Newton forcing",
                      "1e-2",
                      Double(0, 1),
                      "Largest relative tolerance of the linear solves of "
                      "inexact Newton [-]; it shrinks with the nonlinear "
                      "residual (Eisenstat and Walker 1996).");
    prm.declare_entry("Newton linear iterations",
                      "100",
                      Integer(1),
                      "Most GMRES iterations of one Newton linear solve [-]; "
                      "a solve stopped there is still used (the line search "
                      "judges it) if it reduced the linear residual to 10 x "
                      "the Newton forcing (at most 0.5), else the step is "
                      "lost.");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    prm.declare_entry("Solver",
                      "cg",
                      Selection("cg|gmres"),
                      "Krylov solver (the Picard matrix is symmetric).");
    // The true (unpreconditioned) residual relative to |b|: at 1e-10 the
    // default sheet-pile raising case lost 2.5e-3 of its water balance
    // (the boundary inflow is read from the residual), at 1e-12 3.7e-5,
    // for 48 % more CG iterations and no measurable wall time.
    prm.declare_entry("Tolerance",
                      "1e-12",
                      Double(0),
                      "Linear solves: true residual relative to the right-hand "
                      "side [-].");
    prm.declare_entry("Maximum iterations", "1000", Integer(1), "[-].");
    prm.declare_entry("AMG strong threshold",
                      "0.25",
                      Double(0, 1),
                      "hypre BoomerAMG strong threshold [-] (0.25 suits 2D "
                      "scalar problems; hypre suggests 0.5 in 3D, but the 3D "
                      "bench box ran faster at 0.25 with one aggressive "
                      "level).");
    prm.declare_entry("AMG coarsening",
                      "HMIS",
                      Selection("Falgout|HMIS|PMIS"),
                      "hypre BoomerAMG coarsening (PETSc's names).");
    prm.declare_entry("AMG interpolation",
                      "ext+i",
                      Selection("classical|ext+i|standard|direct"),
                      "hypre BoomerAMG interpolation (PETSc's names); ext+i "
                      "goes with HMIS/PMIS.");
    prm.declare_entry("AMG aggressive levels",
                      "0",
                      Integer(0, 10),
                      "Levels of aggressive coarsening (cheaper setup and "
                      "cycles, maybe more iterations) [-]; 1 suits 3D Q1 "
                      "meshes (27-point stencils: the 3D bench box's GMRES "
                      "iteration took 19 ms instead of 46 ms).");
    prm.declare_entry("AMG interpolation entries",
                      "4",
                      Integer(0, 20),
                      "Largest number of interpolation entries per row "
                      "(P_max; 0: no truncation) [-].");
    prm.declare_entry("AMG smoother",
                      "forward-backward",
                      Selection("forward-backward|symmetric"),
                      "hypre BoomerAMG smoother: hybrid Gauss-Seidel forward "
                      "before the coarse-grid correction and backward after "
                      "it (a symmetric V-cycle, one matrix pass per sweep), "
                      "or symmetric sweeps both ways (PETSc's default, two "
                      "passes per sweep).");
    prm.declare_entry("AMG reuse",
                      "true",
                      Bool(),
                      "Keep the AMG hierarchy over Picard/Newton iterations "
                      "while it still converges about as fast as a fresh "
                      "one.");
    prm.leave_subsection();

    AdaptiveRefinementParameters::declare_parameters(prm);

    prm.enter_subsection("Postprocessing");
    prm.declare_entry("VTU output",
                      "true",
                      Bool(),
                      "Write VTU/PVD fields for ParaView.");
    prm.declare_entry("Fields",
                      "pressure head, total head, water content, saturation, "
                      "darcy flux, gradient, critical gradient, safety factor",
                      dealii::Patterns::MultipleSelection(
                        "pressure head|total head|water content|saturation|"
                        "darcy flux|gradient|critical gradient|safety factor"),
                      "VTU fields: psi [m], h [m], theta [-], S_w [-], q "
                      "[m/s], i = -grad h [-], i_cr [-], FS = i_cr / i_up.");
    prm.declare_entry("Phreatic line",
                      "true",
                      Bool(),
                      "psi = 0 segments as CSV per output time (2D).");
    prm.declare_entry("Boundary fluxes",
                      "true",
                      Bool(),
                      "Inflow per boundary slot [m^3/s (per m in 2D)].");
    prm.declare_entry("Water balance",
                      "true",
                      Bool(),
                      "Storage change vs boundary inflow, relative error.");
    prm.declare_entry("Point probes",
                      "",
                      List(List(Double(), 2, 3, ","), 0, 1000, ";"),
                      "Points 'x,z; x,z' (3D 'x,y,z') [m]: psi, h in "
                      "probes.csv per output time.");
    prm.declare_entry("Line probes",
                      "",
                      List(List(Double(), 5, 7, ","), 0, 100, ";"),
                      "Lines 'x1,z1,x2,z2,n; ...' (3D 'x1,y1,z1,x2,y2,z2,n') "
                      "[m]: n points, CSV per output time.");
    prm.declare_entry("Exit gradient group",
                      "",
                      dealii::Patterns::Anything(),
                      "Face group of the ground surface where the exit "
                      "gradient i_z = -dh/dz is reported (empty: none).");
    prm.declare_entry("Water table stations",
                      "",
                      List(Double()),
                      "x [m] where the water-table height is reported over "
                      "time (2D).");
    prm.enter_subsection("Terzaghi prism");
    prm.declare_entry("Enable",
                      "false",
                      Bool(),
                      "Terzaghi prism FS downstream of a sheet pile.");
    prm.declare_entry("Sheet pile x", "0", Double(), "[m].");
    prm.declare_entry("Ground level",
                      "0",
                      Double(),
                      "Downstream ground surface z [m].");
    prm.declare_entry("Penetration depth",
                      "0.05",
                      Double(0),
                      "D [m]; prism D deep, D/2 wide.");
    prm.declare_entry("Tailwater head",
                      "0",
                      Double(),
                      "Total head of the downstream water [m].");
    prm.declare_entry("Downstream side",
                      "1",
                      Double(-1, 1),
                      "+1: prism at x > pile, -1: at x < pile.");
    prm.declare_entry("Earth pressure coefficient",
                      "0.5",
                      Double(0),
                      "K_0 on the free side of the prism [-] (friction "
                      "variant).");
    prm.declare_entry("Friction coefficient",
                      "0.5",
                      Double(0),
                      "tan(phi') on the free side of the prism [-].");
    prm.leave_subsection();
    prm.leave_subsection();
    prm.leave_subsection(); // FEM
  }

  // ------------------------------------------------------------------- parse
  void
  SeepageParameters::parse_parameters(dealii::ParameterHandler    &prm,
                                      const std::filesystem::path &case_dir)
  {
    prm.enter_subsection("FEM");
    prm.enter_subsection("Mesh");
    dim         = prm.get_integer("Dimension");
    mesh.source = prm.get("Source");
    if (!prm.get("File").empty())
      mesh.file = case_dir / prm.get("File");
    mesh.lower = parse_doubles(prm.get("Lower corner"));
    mesh.upper = parse_doubles(prm.get("Upper corner"));
    mesh.subdivisions.clear();
    for (double v : parse_doubles(prm.get("Subdivisions")))
      mesh.subdivisions.push_back(static_cast<unsigned int>(v));
    mesh.pile_x             = prm.get_double("Sheet pile x");
    mesh.pile_depth         = prm.get_double("Sheet pile penetration");
    mesh.top_strip          = prm.get_double("Top strip width");
    mesh.global_refinements = prm.get_integer("Global refinements");
    mesh.degree             = prm.get_integer("Degree");
    prm.leave_subsection();

    soils.clear();
    for (unsigned int s = 1; s <= max_soils; ++s)
      {
        prm.enter_subsection("Soil " + std::to_string(s));
        SoilParameters soil;
        soil.physical_groups = split_names(prm.get("Physical groups"));
        soil.model           = prm.get("Model");
        soil.saturated_conductivity =
          parse_doubles(prm.get("Saturated conductivity"));
        soil.anisotropy_angle_deg = prm.get_double("Anisotropy angle");
        soil.theta_r              = prm.get_double("Residual water content");
        soil.theta_s              = prm.get_double("Saturated water content");
        soil.porosity_from        = prm.get("Porosity from");
        soil.porosity             = prm.get_double("Porosity");
        soil.void_ratio           = prm.get_double("Void ratio");
        soil.e_max                = prm.get_double("Maximum void ratio");
        soil.e_min                = prm.get_double("Minimum void ratio");
        soil.relative_density     = prm.get_double("Relative density");
        soil.specific_storage     = prm.get_double("Specific storage");
        soil.specific_gravity     = prm.get_double("Specific gravity");
        soil.vg_alpha             = prm.get_double("Alpha");
        soil.vg_n                 = prm.get_double("N");
        soil.mualem_L             = prm.get_double("Pore connectivity");
        soil.bc_air_entry         = prm.get_double("Air entry head");
        soil.bc_lambda            = prm.get_double("Lambda");
        for (const auto &r : parse_rows(prm.get("Table")))
          soil.table.push_back({{r[0], r[1], r[2]}});
        prm.leave_subsection();
        if (!soil.physical_groups.empty())
          soils.push_back(soil);
      }

    boundaries.clear();
    for (unsigned int b = 1; b <= max_boundaries; ++b)
      {
        prm.enter_subsection("Boundary " + std::to_string(b));
        BoundaryParameters bc;
        const std::string  slot = "Boundary " + std::to_string(b);
        bc.physical_groups      = split_names(prm.get("Physical groups"));
        bc.type                 = prm.get("Type");
        bc.hydrograph =
          TimeSeries::parse(prm.get("Hydrograph"), slot + "/Hydrograph");
        bc.flux_history = TimeSeries::parse(prm.get("Flux"), slot + "/Flux");
        prm.leave_subsection();
        if (!bc.physical_groups.empty())
          boundaries.push_back(bc);
      }

    prm.enter_subsection("Time");
    time.mode         = prm.get("Mode");
    time.end_time     = prm.get_double("End time");
    time.initial_step = prm.get_double("Initial time step");
    time.min_step     = prm.get_double("Minimum time step");
    time.max_step     = prm.get_double("Maximum time step");
    time.growth       = prm.get_double("Growth factor");
    time.shrink       = prm.get_double("Shrink factor");
    time.easy_iters   = prm.get_integer("Easy iterations");
    time.output_every = prm.get_double("Output interval");
    time.steady_tol   = prm.get_double("Steady tolerance");
    time.initial      = prm.get("Initial condition");
    time.water_table  = prm.get_double("Initial water table");
    time.initial_psi  = prm.get_double("Initial pressure head");
    prm.leave_subsection();

    prm.enter_subsection("Nonlinear solver");
    solver.max_iterations   = prm.get_integer("Maximum iterations");
    solver.tolerance        = prm.get_double("Tolerance");
    solver.relaxation       = prm.get_double("Relaxation");
    solver.max_update       = prm.get_double("Maximum update");
    solver.min_capacity     = prm.get_double("Minimum moisture capacity");
    solver.steady_method    = prm.get("Steady method");
    solver.transient_method = prm.get("Transient method");
    solver.newton_forcing   = prm.get_double("Newton forcing");
    solver.newton_linear_iterations =
      prm.get_integer("Newton linear iterations");
    prm.leave_subsection();
    prm.enter_subsection("Linear solver");
    solver.linear_solver         = prm.get("Solver");
    solver.linear_tolerance      = prm.get_double("Tolerance");
    solver.linear_max_iterations = prm.get_integer("Maximum iterations");
    solver.amg.strong_threshold  = prm.get_double("AMG strong threshold");
    solver.amg.coarsening        = prm.get("AMG coarsening");
    solver.amg.interpolation     = prm.get("AMG interpolation");
    solver.amg.aggressive_levels = prm.get_integer("AMG aggressive levels");
    solver.amg.max_interp_entries =
      prm.get_integer("AMG interpolation entries");
    solver.amg.reuse    = prm.get_bool("AMG reuse");
    solver.amg.smoother = prm.get("AMG smoother");
    prm.leave_subsection();

    refinement.parse_parameters(prm);

    prm.enter_subsection("Postprocessing");
    post.vtu                 = prm.get_bool("VTU output");
    post.fields              = split_names(prm.get("Fields"));
    post.phreatic_line       = prm.get_bool("Phreatic line");
    post.boundary_flux       = prm.get_bool("Boundary fluxes");
    post.water_balance       = prm.get_bool("Water balance");
    post.point_probes        = parse_rows(prm.get("Point probes"));
    post.line_probes         = parse_rows(prm.get("Line probes"));
    post.exit_gradient_group = prm.get("Exit gradient group");
    post.water_table_stations.clear();
    if (!prm.get("Water table stations").empty())
      post.water_table_stations =
        parse_doubles(prm.get("Water table stations"));
    prm.enter_subsection("Terzaghi prism");
    post.prism          = prm.get_bool("Enable");
    post.pile_x         = prm.get_double("Sheet pile x");
    post.ground_level   = prm.get_double("Ground level");
    post.penetration    = prm.get_double("Penetration depth");
    post.tailwater_head = prm.get_double("Tailwater head");
    post.prism_side     = prm.get_double("Downstream side") >= 0 ? 1 : -1;
    post.k0             = prm.get_double("Earth pressure coefficient");
    post.tan_phi        = prm.get_double("Friction coefficient");
    prm.leave_subsection();
    prm.leave_subsection();
    prm.leave_subsection(); // FEM

    // The physical names of the mesh, for validate() and the solver.
    mesh.cell_groups.clear();
    mesh.face_groups.clear();
    if (mesh.source == "gmsh")
      {
        if (!mesh.file.empty() && std::filesystem::exists(mesh.file))
          for (const auto &[d, tag, name] : read_physical_names(mesh.file))
            {
              if (d == static_cast<int>(dim))
                mesh.cell_groups[name] = tag;
              else if (d == static_cast<int>(dim) - 1)
                mesh.face_groups[name] = tag;
            }
      }
    else
      {
        mesh.cell_groups = {{"domain", 1}};
        mesh.face_groups = {{"left", 1}, {"right", 2}, {"bottom", 3}};
        if (mesh.source == "box with sheet pile")
          mesh.face_groups.insert({{"upstream surface", 7},
                                   {"downstream surface", 8},
                                   {"sheet pile", 9}});
        else
          mesh.face_groups["top"] = 4;
        if (mesh.source == "box" && mesh.top_strip > 0)
          mesh.face_groups["top strip"] = 10;
        if (dim == 3)
          mesh.face_groups.insert({{"front", 5}, {"back", 6}});
      }
  }

  // validate() and read_physical_names() are in parameters_validate.cc.

} // namespace seepfail::fem
