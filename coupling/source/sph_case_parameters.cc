// The case file's SPH subsection, read into a plain sph::CaseDescription.
#include <seepfail/coupling/sph_case_parameters.h>

#include "sph_soil_parameters.h"
#include <seepfail/sph/geometry.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace seepfail::coupling
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t");
      return s.substr(b, e - b + 1);
    }

    std::vector<std::string>
    split(const std::string &s, const char sep)
    {
      std::vector<std::string> parts;
      std::string              item;
      std::istringstream       in(s);
      while (std::getline(in, item, sep))
        if (!trim(item).empty())
          parts.push_back(trim(item));
      return parts;
    }

    [[noreturn]] void
    bad(const std::string &entry,
        const std::string &text,
        const std::string &why)
    {
      throw std::runtime_error("SPH entry '" + entry + "' = '" + text +
                               "': " + why);
    }

    double
    number(const std::string &entry, const std::string &text)
    {
      try
        {
          std::size_t  used = 0;
          const double v    = std::stod(text, &used);
          if (trim(text.substr(used)).empty())
            return v;
        }
      catch (const std::exception &)
        {}
      bad(entry, text, "'" + text + "' is not a number");
    }

    sph::Point3
    point(const std::string &entry, const std::string &text, unsigned dim)
    {
      const auto  c = split(text, ',');
      sph::Point3 p{0, 0, 0};
      if (c.size() != dim)
        bad(entry,
            text,
            "a point needs " + std::to_string(dim) +
              " comma-separated coordinates");
      for (unsigned d = 0; d < dim; ++d)
        p[d] = number(entry, c[d]);
      return p;
    }

    /** "x,y ; x,y" -> lower, upper. */
    sph::Box
    box(const std::string &entry, const std::string &text, unsigned dim)
    {
      const auto c = split(text, ';');
      if (c.size() != 2)
        bad(entry, text, "a box is 'lower corner ; upper corner'");
      sph::Box b{point(entry, c[0], dim), point(entry, c[1], dim)};
      for (unsigned d = 0; d < dim; ++d)
        if (!(b.upper[d] > b.lower[d]))
          bad(entry, text, "the upper corner must exceed the lower corner");
      return b;
    }

    /** "phase: rest" -> (phase, rest). */
    std::pair<std::string, std::string>
    tagged(const std::string &entry, const std::string &text)
    {
      const auto colon = text.find(':');
      if (colon == std::string::npos)
        bad(entry, text, "each item starts with a phase name and ':'");
      return {trim(text.substr(0, colon)), trim(text.substr(colon + 1))};
    }

    /** A fill's phase: water, air or soil (the soil layer is added only
     *  where a fill names it, so the solver's own check would not list
     *  it among the allowed names). */
    void
    check_fill_phase(const std::string &entry,
                     const std::string &item,
                     const std::string &phase)
    {
      if (phase != "water" && phase != "air" && phase != "soil")
        bad(entry,
            item,
            "unknown phase '" + phase + "'; allowed: water, air, soil");
    }

    void
    declare_phase(dealii::ParameterHandler &prm,
                  const std::string        &model,
                  const std::string        &density,
                  const std::string        &exponent,
                  const std::string        &viscosity,
                  const std::string        &soil_drag)
    {
      prm.declare_entry("Model",
                        model,
                        Selection("tait water|ideal gas"),
                        "Equation of state: 'tait water' (P3 eq. 2.4.3) or "
                        "'ideal gas' (P3 eqs. 2.4.1-2.4.2, B = gamma p0).");
      prm.declare_entry("Density",
                        density,
                        Double(1e-6),
                        "Rest density rho0 [kg/m^3].");
      prm.declare_entry("Speed of sound",
                        "20",
                        Double(1e-6),
                        "Artificial speed of sound c0 of the Tait equation "
                        "[m/s]; at least 10 times the largest flow speed.");
      prm.declare_entry("Exponent",
                        exponent,
                        Double(1.0),
                        "Exponent gamma: 7 for water (Tait), 1.403 for air "
                        "[-].");
      prm.declare_entry("Reference pressure",
                        "1e5",
                        Double(1e-6),
                        "Ideal gas: absolute pressure p0 at rho0; the "
                        "stiffness is B = gamma p0 [Pa].");
      prm.declare_entry("Viscosity",
                        viscosity,
                        Double(0.0),
                        "Dynamic viscosity mu (Morris et al. 1997) [Pa s].");
      prm.declare_entry("Cohesion",
                        "0",
                        Double(0.0),
                        "Nugent-Posch cohesion a (P3 eq. 3.2.1) between "
                        "particles of this phase [Pa m^6/kg^2]; the seed "
                        "uses a = 1 for air.  With the pressure's kernel "
                        "the fluid's pressure cancels it: it gives no "
                        "surface tension (use 'Surface tension').");
      prm.declare_entry("Surface tension",
                        "0",
                        Double(0.0),
                        "Tension sigma of this phase's interface with the "
                        "other fluid phase [N/m] (a surface stress, Hu & "
                        "Adams 2006; the interface's tension is the sum of "
                        "the two phases' entries): 0.0728 for water against "
                        "air at 20 C.  Not with a soil (its capillarity is "
                        "'Soil/Suction'); a free surface without air "
                        "particles gets none.");
      prm.declare_entry(
        "Soil drag factor",
        soil_drag,
        Double(0.0),
        "With a soil: this fluid's drag with the skeleton as a multiple of "
        "the water's n^2 rho_w g / k (P3 eqs. 2.5.1-2.5.2) [-].  1 for the "
        "water.  For air: 0 = no drag; mu_a/mu_w = 0.018 = air flowing "
        "freely through the pores (Darcy's law with the intrinsic "
        "permeability); 1 = bubbles trapped in the pores, moving with the "
        "skeleton (bubbles larger than the pore throats, whose buoyancy is "
        "far below the capillary entry pressure).");
    }

    sph::PhaseProperties
    parse_phase(dealii::ParameterHandler &prm, const std::string &name)
    {
      sph::PhaseProperties p;
      p.name  = name;
      p.model = prm.get("Model") == "ideal gas" ? sph::PhaseModel::ideal_gas
                                                : sph::PhaseModel::tait_water;
      p.rho0  = prm.get_double("Density");
      p.c0    = prm.get_double("Speed of sound");
      p.gamma = prm.get_double("Exponent");
      p.reference_pressure = prm.get_double("Reference pressure");
      p.viscosity          = prm.get_double("Viscosity");
      p.cohesion           = prm.get_double("Cohesion");
      p.surface_tension    = prm.get_double("Surface tension");
      p.soil_drag_factor   = prm.get_double("Soil drag factor");
      // The water's drag is the soil's conductivity (SPH/Soil); a factor
      // would rescale it behind the user's back.
      if (p.model == sph::PhaseModel::tait_water && p.soil_drag_factor != 1.0)
        bad(std::string(1, char(std::toupper(name[0]))) + name.substr(1) +
              "/Soil drag factor",
            prm.get("Soil drag factor"),
            "a 'tait water' phase drags with the soil as its conductivity "
            "says: the factor must be 1 (set the conductivity in "
            "subsection Soil)");
      return p;
    }
  } // namespace

  void
  declare_sph_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("SPH");
    prm.declare_entry("Dimension",
                      "2",
                      Integer(2, 3),
                      "Spatial dimension of the particle model (2 or 3).");
    prm.declare_entry("End time",
                      "1.0",
                      Double(0.0),
                      "Simulated end time of a standalone SPH run [s].");
    prm.declare_entry("Particle spacing",
                      "0.005",
                      Double(1e-9),
                      "Lattice spacing dp of the initial particles [m].");
    prm.declare_entry("Smoothing length factor",
                      "1.3",
                      Double(1.0, 2.5),
                      "Smoothing length h = factor * dp [-]; the cubic "
                      "B-spline (P3 eq. 2.1.8) reaches 2h.");
    prm.declare_entry("Domain",
                      "0,0 ; 1,1",
                      Anything(),
                      "Box the fluid must stay in, 'lower ; upper' corner, "
                      "coordinates separated by commas [m]; a fluid "
                      "particle leaving it stops the run.  Walls lie on its "
                      "faces or inside.");
    prm.declare_entry("Gravity",
                      "0,-9.81",
                      Anything(),
                      "Gravity vector, comma separated [m/s^2]; the last "
                      "axis is vertical.");
    prm.declare_entry("Fill boxes",
                      "",
                      Anything(),
                      "Boxes filled with a phase at spacing dp, separated "
                      "by '|': 'water: 0,0 ; 0.057,0.114 | air: ...' "
                      "(phase: lower ; upper) [m].  Later fills (boxes, then "
                      "polygons, then spheres) override earlier ones.  The "
                      "phase 'soil' (subsection Soil) lies on its own layer "
                      "(P3 Fig. 2.5.1): a water fill over the same region "
                      "saturates it (water in the pores, volume fraction "
                      "n0); soil without water is dry.");
    prm.declare_entry("Fill polygons",
                      "",
                      Anything(),
                      "2D polygons filled with a phase, separated by '|': "
                      "'water: x,y ; x,y ; x,y ; ...' [m].");
    prm.declare_entry("Fill spheres",
                      "",
                      Anything(),
                      "Circles (2D) or spheres (3D) filled with a phase, "
                      "separated by '|': 'air: centre ; radius' [m].");
    prm.declare_entry("Tank",
                      "",
                      Anything(),
                      "Optional open-top tank: 'lower ; upper' of its inside "
                      "[m]; adds a floor and side walls of 'Wall layers' "
                      "particles around it.");
    prm.declare_entry("Wall boxes",
                      "",
                      Anything(),
                      "Solid boxes, 'lower ; upper' separated by '|' [m]; "
                      "dummy particles fill their skin that faces the "
                      "domain, each with the normal and depth to the wall "
                      "surface (P3 2.7).");
    prm.declare_entry("Wall polylines",
                      "",
                      Anything(),
                      "2D wall polylines 'x,y ; x,y ; ...' separated by '|' "
                      "[m]; the fluid is on the left of the direction of "
                      "travel, the dummy layers on the right.");
    prm.declare_entry("Wall layers",
                      "3",
                      Integer(1, 10),
                      "Layers of dummy particles; they must cover the "
                      "kernel support 2h.");
    prm.declare_entry("Rainfall",
                      "",
                      Anything(),
                      "Rain onto the free surface as an inflow of water "
                      "particles, separated by '|': 'water: lower ; upper ; "
                      "intensity [mm/h] [; start [s] ; end [s]]'.  The box "
                      "gives the horizontal extent; its top is the release "
                      "height, above any level the water may reach.  Each dp "
                      "of rain adds one particle per dp cell of the extent, "
                      "on top of the water or ground there.");
    prm.declare_entry("Pressure boundaries",
                      "",
                      Anything(),
                      "Open pressure boundaries (fixed particles whose "
                      "pressure is prescribed), separated by '|': "
                      "'water: lower ; upper ; z_ref ; t0:p0, t1:p1, ...' "
                      "with the pressure p(t) [Pa] at height z_ref [m], "
                      "linear in time, plus the hydrostatic rho0 g (z_ref - "
                      "z) below it.  The box lies against one face of the "
                      "domain; water enters through that face (the layer "
                      "moves with the inflow and refills itself) unless the "
                      "item ends with '; closed'.  Options after the table, "
                      "each after a ';': 'closed'; 'outflow' (an outlet: "
                      "the fluid may also leave through the face, and layer "
                      "particles carried past the layer's far side are "
                      "removed); 'mirrored' (the table's pressure holds at "
                      "the face itself: each layer particle carries it less "
                      "the fluid's excess over it at the particle's mirror "
                      "image in the face; without it the pressure holds at "
                      "the layer particles, dp/2 and more behind the face); "
                      "'soil' (the layer feeds "
                      "the soil: its pore fraction is the soil's n0); "
                      "'inflow -y' (a layer inside the domain, e.g. a "
                      "reservoir on a ground surface, lets water in along "
                      "-y; also +x, -x, +y, +z, -z).");

    prm.enter_subsection("Water");
    declare_phase(prm, "tait water", "1000", "7", "1.0e-3", "1");
    prm.leave_subsection();
    prm.enter_subsection("Air");
    declare_phase(prm, "ideal gas", "1.207", "1.403", "1.81e-5", "0");
    prm.leave_subsection();
    prm.enter_subsection("Soil");
    declare_soil(prm);
    prm.leave_subsection();

    prm.enter_subsection("Numerics");
    prm.declare_entry("Density model",
                      "continuity with phase normalisation",
                      Selection("continuity with phase normalisation|"
                                "continuity"),
                      "Density: the continuity equation (P3 eq. 2.3.6), "
                      "optionally re-initialised every 'Normalisation "
                      "interval' steps by the per-phase normalised "
                      "summation (P3 eqs. 2.3.8-2.3.9).");
    prm.declare_entry("Normalisation interval",
                      "20",
                      Integer(1),
                      "Steps between per-phase normalisations [-].");
    prm.declare_entry("Pressure gradient",
                      "multiphase",
                      Selection("multiphase|symmetric"),
                      "Pressure term: 'symmetric' m_j (p_i/rho_i^2 + "
                      "p_j/rho_j^2) (P3 eq. 2.3.14) or 'multiphase' m_j "
                      "(p_i + p_j)/(rho_i rho_j) (Colagrossi & Landrini "
                      "2003), robust at density ratio 1000.");
    prm.declare_entry("Wall condition",
                      "no slip",
                      Selection("no slip|free slip"),
                      "Velocity condition of the walls (P3 eqs. "
                      "2.7.1-2.7.2).");
    prm.declare_entry("Beta max",
                      "2",
                      Double(1.0),
                      "Upper bound of beta = 1 + d_B/d_a (P3 eq. 2.7.2) [-].");
    prm.declare_entry("Artificial viscosity alpha",
                      "0.1",
                      Double(0.0),
                      "Monaghan alpha (P3 eq. 2.3.18) [-].");
    prm.declare_entry("Artificial viscosity beta",
                      "0",
                      Double(0.0),
                      "Monaghan beta (P3 eq. 2.3.18) [-].");
    prm.declare_entry("Wall artificial viscosity",
                      "true",
                      Bool(),
                      "Apply the artificial viscosity between fluid and "
                      "wall particles too; its viscosity alpha c0 h/8 (2D) "
                      "acts on a no-slip wall as a friction far above "
                      "water's.");
    prm.declare_entry("XSPH epsilon",
                      "0",
                      Double(0.0, 1.0),
                      "XSPH velocity correction (P3 eq. 2.9.2), 0 = off "
                      "[-].");
    prm.declare_entry("Variable smoothing length",
                      "false",
                      Bool(),
                      "Evolve h with the density (P3 eq. 2.9.1).");
    prm.declare_entry("Laminar viscosity",
                      "true",
                      Bool(),
                      "Include the Morris viscous term (P3 eq. 2.3.16).");
    prm.declare_entry("CFL number",
                      "0.25",
                      Double(1e-6, 1.0),
                      "Acoustic time-step coefficient (P3 eq. 2.6.2) [-].");
    prm.declare_entry("Force coefficient",
                      "0.25",
                      Double(1e-6, 1.0),
                      "Acceleration time-step coefficient (P3 eq. 2.6.2) "
                      "[-].");
    prm.declare_entry("Minimum time step",
                      "1e-9",
                      Double(0.0),
                      "A smaller time step stops the run as collapsed [s].");
    prm.declare_entry("Maximum time step",
                      "1e-2",
                      Double(1e-12),
                      "Upper bound of the time step [s].");
    prm.declare_entry("Background pressure",
                      "0",
                      Double(),
                      "Pressure of every phase at its rest density [Pa]; "
                      "positive values keep mixed water-air flows out of "
                      "tension.");
    prm.declare_entry("Hydrostatic initialisation",
                      "true",
                      Bool(),
                      "Start each fluid particle at the density of the "
                      "weight of the column above it, and each soil "
                      "particle at the geostatic effective stress "
                      "(sigma'_v from the buoyant weight, K0 = 1 - sin phi).");
    prm.declare_entry("Initial water level",
                      "",
                      Anything(),
                      "Water table [m] of the hydrostatic initialisation, "
                      "p = rho_w g (level - z) also below a pile or a "
                      "pressure layer; empty: from the top of each column.");
    prm.declare_entry("Initial ground level",
                      "",
                      Anything(),
                      "Ground level [m] of the geostatic soil stress "
                      "(sigma'_v = gamma' (level - z), the soil below a pile "
                      "tip included); empty: from the top of each column.");
    prm.declare_entry("Soil artificial viscosity alpha",
                      "0.1",
                      Double(0.0),
                      "Monaghan alpha between soil particles with the "
                      "soil's P-wave speed (Bui et al. 2008: 0.1) [-].");
    prm.declare_entry("Soil stress filter interval",
                      "0",
                      Integer(0),
                      "Steps between linear MLS filters of the soil stress "
                      "(against the saw-tooth zero-energy mode), 0 = never; "
                      "good for ground at rest, harmful for flowing or "
                      "consolidating soil (solver.h) [-].");
    prm.declare_entry("Pore water filter interval",
                      "0",
                      Integer(0),
                      "Steps between linear MLS filters of the pore water's "
                      "true density rho/n (against the row-to-row pressure "
                      "saw-tooth of the pore water; a linear pressure field, "
                      "hydrostatic or steady seepage, passes unchanged), 0 = "
                      "never [-].");
    prm.declare_entry("Pore water density diffusion",
                      "0",
                      Double(0.0, 1.0),
                      "delta of the delta-SPH diffusion of the pore water's "
                      "true density rho/n in the continuity equation, with "
                      "renormalised gradients (Antuono et al. 2010): damps "
                      "the row-to-row pressure saw-tooth and leaves linear "
                      "fields (hydrostatic, steady seepage) unchanged; 0.1 "
                      "is the usual value, 0 = off [-].");
    prm.declare_entry("Rough soil walls",
                      "false",
                      Bool(),
                      "true: the walls are rough for the soil (no slip; the "
                      "soil shears against them up to its own strength, a "
                      "wall friction angle equal to phi), e.g. a tank floor "
                      "that holds a slope's base; false: friction-free "
                      "mirror walls (the layers of pressure boundaries are "
                      "friction-free either way).");
    prm.declare_entry("Soil wall friction coefficient",
                      "0",
                      Double(0),
                      "tan delta of the walls for the soil (Coulomb: a wall "
                      "carries the soil's shear up to tan delta times the "
                      "soil's normal stress on it, and the soil slips along "
                      "it beyond), e.g. tan(2/3 phi) for a steel sheet pile; "
                      "0 = friction-free mirror walls.  Rough soil walls = "
                      "true overrides it (no slip) [-].");
    prm.declare_entry("Soil stress continued into ceilings",
                      "true",
                      Bool(),
                      "true: wall particles above the soil (a sheet pile's "
                      "bottom face) carry the soil's stress continued "
                      "linearly to them, as floors and side walls do; false: "
                      "the soil particle's own stress, mirrored.  Under the "
                      "40 mm pile of the sheet-pile cases the continuation "
                      "extrapolates the tip's stress gradient, and a staged "
                      "region cut 0.15 m deep bursts at the tip at a low "
                      "head; with false it stands.");
    prm.leave_subsection();

    prm.enter_subsection("Failure monitor");
    prm.declare_entry("Enable",
                      "false",
                      Bool(),
                      "Watch the ground next to a sheet pile for seepage "
                      "failure (results sph_delta_H_at_failure_m, "
                      "sph_tip_speed_at_failure_m_per_s in summary.json, "
                      "time series in sph_failure_monitor.csv).");
    prm.declare_entry("Prism",
                      "0,0 ; 1,1",
                      Anything(),
                      "Soil region watched, 'lower ; upper' [m]: Terzaghi's "
                      "prism D x D/2 next to the pile on the downstream "
                      "side.");
    prm.declare_entry("Pile tip",
                      "0,0",
                      Anything(),
                      "Tip of the sheet pile, comma separated [m].");
    prm.declare_entry("Tip radius",
                      "0.01",
                      Double(0.0),
                      "The tip speed is the largest soil speed within this "
                      "distance of the tip [m].");
    prm.declare_entry("Uplift threshold",
                      "2e-3",
                      Double(0.0),
                      "Failure when the mean upward displacement of the "
                      "prism's soil exceeds this [m].");
    prm.declare_entry("Head boundary",
                      "0",
                      Integer(0),
                      "Pressure boundary (0-based, in the order of "
                      "'Pressure boundaries') that is the upstream "
                      "reservoir: level = z_ref + p(t)/(rho_w g).");
    prm.declare_entry("Tailwater probe",
                      "0,0 ; 1,1",
                      Anything(),
                      "Box 'lower ; upper' [m], its bottom on the ground, "
                      "whose water volume gives the tailwater level "
                      "(bottom + count dp^2 / width); "
                      "Delta H = reservoir level - tailwater level.");
    prm.declare_entry("Upstream probe",
                      "",
                      Anything(),
                      "Box 'lower ; upper' [m], its bottom on the ground, "
                      "whose water volume gives the upstream level; "
                      "empty: the head "
                      "table of 'Head boundary'.");
    prm.declare_entry("Stop after failure",
                      "0.1",
                      Double(0.0),
                      "Simulated time the run goes on after the failure "
                      "[s].");
    prm.leave_subsection();

    prm.enter_subsection("Crest monitor");
    prm.declare_entry("Enable",
                      "false",
                      Bool(),
                      "Watch the crest of a dike: the soil surface over its "
                      "footprint, column by column, each output "
                      "(sph_crest_monitor.csv); the last is the residual "
                      "height against overflow of the seed's dike "
                      "experiments (P2 2.2, P4 Table 3.2.1; results "
                      "sph_residual_crest_height_m, "
                      "sph_crest_height_initial_m in summary.json).");
    prm.declare_entry("Ground level",
                      "0",
                      Double(),
                      "Height of the foundation's surface, from which the "
                      "crest height is measured [m].");
    prm.declare_entry("Footprint",
                      "0,1",
                      Anything(),
                      "Horizontal range 'x0, x1' of the dike's base: the "
                      "columns in which the remaining soil is measured "
                      "[m].");
    prm.declare_entry("Crest",
                      "0,1",
                      Anything(),
                      "Horizontal range 'x0, x1' of the crest: the mean "
                      "crest height over it [m].");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Output interval",
                      "0.01",
                      Double(1e-12),
                      "Simulated time between HDF5 snapshots and rows of "
                      "sph_diagnostics.csv [s].");
    prm.declare_entry("Checkpoint interval",
                      "0",
                      Double(0.0),
                      "Simulated time between checkpoints "
                      "(sph_checkpoint.bin) [s]; 0 = only at the end.");
    prm.declare_entry("Write snapshots",
                      "true",
                      Bool(),
                      "Write particle snapshots (HDF5 + particles.xdmf).");
    prm.declare_entry("Restart file",
                      "",
                      Anything(),
                      "Checkpoint to continue from, relative to the case "
                      "file's folder; empty = start fresh.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  sph::CaseDescription
  parse_sph_parameters(dealii::ParameterHandler    &prm,
                       const std::filesystem::path &case_directory,
                       const bool                   with_soil)
  {
    sph::CaseDescription d;
    prm.enter_subsection("SPH");
    d.dim         = static_cast<unsigned>(prm.get_integer("Dimension"));
    d.end_time    = prm.get_double("End time");
    d.dp          = prm.get_double("Particle spacing");
    d.h_factor    = prm.get_double("Smoothing length factor");
    d.domain      = box("Domain", prm.get("Domain"), d.dim);
    d.gravity     = point("Gravity", prm.get("Gravity"), d.dim);
    d.wall_layers = static_cast<unsigned>(prm.get_integer("Wall layers"));

    prm.enter_subsection("Water");
    d.phases.push_back(parse_phase(prm, "water"));
    prm.leave_subsection();
    prm.enter_subsection("Air");
    d.phases.push_back(parse_phase(prm, "air"));
    prm.leave_subsection();
    prm.enter_subsection("Soil");
    const sph::PhaseProperties soil = parse_soil(prm, d.phases.front().rho0);
    prm.leave_subsection();

    for (const auto &item : split(prm.get("Fill boxes"), '|'))
      {
        const auto [phase, rest] = tagged("Fill boxes", item);
        check_fill_phase("Fill boxes", item, phase);
        sph::FillRegion f;
        f.phase           = phase;
        const auto fields = split(rest, ';');
        if (fields.size() == 3)
          {
            if (trim(fields[2]) != "level")
              bad("Fill boxes",
                  item,
                  "the optional third field of a box is 'level' (its top "
                  "is a free-water level between lattice rows), not '" +
                    trim(fields[2]) + "'");
            f.level_top = true;
            f.box       = box("Fill boxes", fields[0] + ";" + fields[1], d.dim);
          }
        else
          f.box = box("Fill boxes", rest, d.dim);
        d.fills.push_back(f);
      }
    for (const auto &item : split(prm.get("Fill polygons"), '|'))
      {
        const auto [phase, rest] = tagged("Fill polygons", item);
        check_fill_phase("Fill polygons", item, phase);
        sph::FillRegion f;
        f.phase = phase;
        f.shape = sph::FillRegion::Shape::polygon;
        for (const auto &v : split(rest, ';'))
          f.vertices.push_back(point("Fill polygons", v, 2));
        d.fills.push_back(f);
      }
    for (const auto &item : split(prm.get("Fill spheres"), '|'))
      {
        const auto [phase, rest] = tagged("Fill spheres", item);
        check_fill_phase("Fill spheres", item, phase);
        const auto c = split(rest, ';');
        if (c.size() != 2)
          bad("Fill spheres", item, "a sphere is 'phase: centre ; radius'");
        sph::FillRegion f;
        f.phase  = phase;
        f.shape  = sph::FillRegion::Shape::sphere;
        f.centre = point("Fill spheres", c[0], d.dim);
        f.radius = number("Fill spheres", c[1]);
        d.fills.push_back(f);
      }
    // The soil layer (P3 2.5) is added only where a fill names it: its
    // presence switches the solver to the superposed soil-fluid layers.
    if (with_soil ||
        std::any_of(d.fills.begin(), d.fills.end(), [](const auto &f) {
          return f.phase == "soil";
        }))
      d.phases.push_back(soil);
    if (!trim(prm.get("Tank")).empty())
      for (const auto &w :
           sph::open_tank_walls(box("Tank", prm.get("Tank"), d.dim),
                                d.wall_layers * d.dp,
                                d.dim))
        d.wall_boxes.push_back(w);
    for (const auto &item : split(prm.get("Wall boxes"), '|'))
      d.wall_boxes.push_back(box("Wall boxes", item, d.dim));
    for (const auto &item : split(prm.get("Wall polylines"), '|'))
      {
        std::vector<sph::Point3> line;
        for (const auto &v : split(item, ';'))
          line.push_back(point("Wall polylines", v, 2));
        d.wall_polylines.push_back(line);
      }
    for (const auto &item : split(prm.get("Rainfall"), '|'))
      {
        const auto [phase, rest] = tagged("Rainfall", item);
        const auto c             = split(rest, ';');
        if (c.size() != 3 && c.size() != 5)
          bad("Rainfall",
              item,
              "expected 'phase: lower ; upper ; intensity [mm/h]' and "
              "optionally '; start [s] ; end [s]'");
        sph::RainfallDescription r;
        r.phase     = phase;
        r.box       = box("Rainfall", c[0] + ";" + c[1], d.dim);
        r.intensity = number("Rainfall", c[2]) * 1e-3 / 3600.0; // mm/h
        if (c.size() == 5)
          {
            r.start = number("Rainfall", c[3]);
            r.end   = number("Rainfall", c[4]);
          }
        d.rainfalls.push_back(r);
      }
    for (const auto &item : split(prm.get("Pressure boundaries"), '|'))
      {
        const auto [phase, rest] = tagged("Pressure boundaries", item);
        const auto c             = split(rest, ';');
        if (c.size() < 4)
          bad("Pressure boundaries",
              item,
              "expected 'phase: lower ; upper ; z_ref ; t0:p0, t1:p1, ...' "
              "and optionally '; closed', '; outflow', '; mirrored', "
              "'; soil', '; inflow -y'");
        sph::PressureBoundaryDescription b;
        b.phase  = phase;
        b.inflow = true;
        for (std::size_t o = 4; o < c.size(); ++o)
          {
            if (c[o] == "closed")
              b.inflow = false;
            else if (c[o] == "outflow")
              b.outflow = true;
            else if (c[o] == "mirrored")
              b.mirrored = true;
            else if (c[o] == "soil")
              {
                b.feeds_soil = true;
                if (d.phases.back().is_soil())
                  b.porosity = d.phases.back().porosity;
              }
            else if (c[o].rfind("inflow", 0) == 0)
              {
                const std::string dir  = trim(c[o].substr(6));
                const std::string axes = "xyz";
                if (dir.size() != 2 || (dir[0] != '+' && dir[0] != '-') ||
                    axes.find(dir[1]) == std::string::npos ||
                    axes.find(dir[1]) >= d.dim)
                  bad("Pressure boundaries",
                      item,
                      "the inflow direction is one of +x, -x, +y, -y (+z, "
                      "-z in 3D), not '" +
                        dir + "'");
                b.inflow_direction[axes.find(dir[1])] =
                  dir[0] == '+' ? 1.0 : -1.0;
              }
            else
              bad("Pressure boundaries",
                  item,
                  "unknown option '" + c[o] +
                    "' (allowed: closed, outflow, mirrored, soil, inflow "
                    "+x|-x|+y|-y|+z|-z)");
          }
        b.box = box("Pressure boundaries", c[0] + ";" + c[1], d.dim);
        b.reference_level = number("Pressure boundaries", c[2]);
        b.times.clear();
        b.pressures.clear();
        for (const auto &tp : split(c[3], ','))
          {
            const auto colon = tp.find(':');
            if (colon == std::string::npos)
              bad("Pressure boundaries",
                  item,
                  "the table is 'time:pressure' pairs separated by commas");
            b.times.push_back(
              number("Pressure boundaries", trim(tp.substr(0, colon))));
            b.pressures.push_back(
              number("Pressure boundaries", trim(tp.substr(colon + 1))));
          }
        d.pressure_boundaries.push_back(b);
      }

    prm.enter_subsection("Numerics");
    auto &n         = d.numerics;
    n.density_model = prm.get("Density model");
    n.normalisation_interval =
      static_cast<unsigned>(prm.get_integer("Normalisation interval"));
    n.pressure_gradient          = prm.get("Pressure gradient");
    n.wall_condition             = prm.get("Wall condition");
    n.beta_max                   = prm.get_double("Beta max");
    n.av_alpha                   = prm.get_double("Artificial viscosity alpha");
    n.av_beta                    = prm.get_double("Artificial viscosity beta");
    n.wall_artificial_viscosity  = prm.get_bool("Wall artificial viscosity");
    n.xsph_epsilon               = prm.get_double("XSPH epsilon");
    n.variable_smoothing_length  = prm.get_bool("Variable smoothing length");
    n.laminar_viscosity          = prm.get_bool("Laminar viscosity");
    n.cfl                        = prm.get_double("CFL number");
    n.force_coefficient          = prm.get_double("Force coefficient");
    n.min_time_step              = prm.get_double("Minimum time step");
    n.max_time_step              = prm.get_double("Maximum time step");
    n.background_pressure        = prm.get_double("Background pressure");
    n.hydrostatic_initialisation = prm.get_bool("Hydrostatic initialisation");
    if (!trim(prm.get("Initial water level")).empty())
      n.initial_water_level =
        number("Initial water level", trim(prm.get("Initial water level")));
    if (!trim(prm.get("Initial ground level")).empty())
      n.initial_ground_level =
        number("Initial ground level", trim(prm.get("Initial ground level")));
    n.soil_av_alpha = prm.get_double("Soil artificial viscosity alpha");
    n.soil_stress_filter_interval =
      static_cast<unsigned>(prm.get_integer("Soil stress filter interval"));
    n.pore_water_filter_interval =
      static_cast<unsigned>(prm.get_integer("Pore water filter interval"));
    n.pore_water_density_diffusion =
      prm.get_double("Pore water density diffusion");
    n.rough_soil_walls   = prm.get_bool("Rough soil walls");
    n.soil_wall_friction = prm.get_double("Soil wall friction coefficient");
    n.soil_stress_into_ceilings =
      prm.get_bool("Soil stress continued into ceilings");
    prm.leave_subsection();

    prm.enter_subsection("Failure monitor");
    auto &m   = d.failure_monitor;
    m.enabled = prm.get_bool("Enable");
    // The criterion's sizes also serve the staged analysis, which places
    // the prism and the probes itself.
    m.tip_radius       = prm.get_double("Tip radius");
    m.uplift_threshold = prm.get_double("Uplift threshold");
    m.stop_after       = prm.get_double("Stop after failure");
    if (m.enabled)
      {
        m.prism = box("Failure monitor/Prism", prm.get("Prism"), d.dim);
        m.tip   = point("Failure monitor/Pile tip", prm.get("Pile tip"), d.dim);
        m.head_boundary =
          static_cast<unsigned>(prm.get_integer("Head boundary"));
        m.tailwater_probe = box("Failure monitor/Tailwater probe",
                                prm.get("Tailwater probe"),
                                d.dim);
        if (!trim(prm.get("Upstream probe")).empty())
          {
            m.upstream_probe     = box("Failure monitor/Upstream probe",
                                   prm.get("Upstream probe"),
                                   d.dim);
            m.has_upstream_probe = true;
          }
      }
    prm.leave_subsection();

    prm.enter_subsection("Crest monitor");
    {
      auto &m   = d.crest_monitor;
      m.enabled = prm.get_bool("Enable");
      if (m.enabled)
        {
          m.ground_level   = prm.get_double("Ground level");
          const auto range = [&](const std::string &entry) {
            const auto parts = split(prm.get(entry), ',');
            if (parts.size() != 2)
              bad("Crest monitor/" + entry,
                  prm.get(entry),
                  "expected two x values 'x0, x1' [m]");
            return std::pair<double, double>{
              number("Crest monitor/" + entry, parts[0]),
              number("Crest monitor/" + entry, parts[1])};
          };
          std::tie(m.footprint_lower, m.footprint_upper) = range("Footprint");
          std::tie(m.crest_lower, m.crest_upper)         = range("Crest");
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    d.output_interval         = prm.get_double("Output interval");
    d.checkpoint_interval     = prm.get_double("Checkpoint interval");
    d.write_snapshots         = prm.get_bool("Write snapshots");
    const std::string restart = trim(prm.get("Restart file"));
    if (!restart.empty())
      {
        d.restart_file = std::filesystem::path(restart).is_absolute()
                           ? std::filesystem::path(restart)
                           : case_directory / restart;
        if (!std::filesystem::exists(d.restart_file))
          bad("Restart file",
              restart,
              "no such file (looked for '" + d.restart_file.string() + "')");
      }
    prm.leave_subsection();
    prm.leave_subsection();

    sph::validate(d);
    return d;
  }
} // namespace seepfail::coupling
