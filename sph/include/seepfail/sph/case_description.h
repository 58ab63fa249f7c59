/**
 * @file case_description.h
 * @brief Plain description of a standalone SPH case (no deal.II types): the
 *        case file's SPH subsection is read into it by the coupling
 *        library, which owns the ParameterHandler
 *        (coupling/sph_case_parameters.h documents the entries).
 */
#ifndef SEEPFAIL_SPH_CASE_DESCRIPTION_H
#define SEEPFAIL_SPH_CASE_DESCRIPTION_H

#include <seepfail/common/run_directory.h>
#include <seepfail/sph/materials.h>

#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace seepfail::sph
{
  /** @brief A point in up to three dimensions [m] (z unused in 2D). */
  using Point3 = std::array<double, 3>;

  /** @brief An axis-aligned box [m]. */
  struct Box
  {
    Point3 lower{0, 0, 0}; ///< lower corner [m]
    Point3 upper{0, 0, 0}; ///< upper corner [m]
  };

  /** @brief A region filled with particles of one phase at spacing dp. */
  struct FillRegion
  {
    /** @brief Shape of the region. */
    enum class Shape
    {
      box,     ///< axis-aligned box
      polygon, ///< closed polygon (2D)
      sphere   ///< circle in 2D, sphere in 3D
    };
    std::string         phase = "water";    ///< phase name
    Shape               shape = Shape::box; ///< shape
    Box                 box{};              ///< the box (shape box)
    std::vector<Point3> vertices;           ///< the polygon (shape polygon)
    Point3              centre{0, 0, 0};    ///< centre (shape sphere) [m]
    double              radius = 0;         ///< radius (shape sphere) [m]
    /** @brief Box only: its top is a free-water level that need not lie on
     *  the lattice.  The lattice row that the top cuts at a fraction f of
     *  its height (0 < f < 1) is filled in a fraction f of its columns,
     *  spread evenly along x (each column's count floor((i + 1) f + 1/2) -
     *  floor(i f + 1/2) of its lattice index i), so that the mean level of
     *  the particles is the top; hydrostatic initialisation then starts
     *  each column's pressure from this level.  A reservoir held between
     *  two rows (the seed's 5 mm raising steps at dp = 10 mm, P1 2.1) needs
     *  it. */
    bool level_top = false;
  };

  /** @brief An open pressure boundary (see PressureBoundary). */
  struct PressureBoundaryDescription
  {
    Box                 box{};          ///< region of the fixed particles
    std::vector<double> times{0.0};     ///< table times [s]
    std::vector<double> pressures{0.0}; ///< pressure at reference level [Pa]
    double              reference_level = 0.0; ///< height of the table [m]
    std::string         phase = "water"; ///< phase whose density gives the head
    /** @brief Whether fluid may enter through the layer (false: a closed
     *         layer of fixed particles that only imposes the pressure). */
    bool inflow = true;
    /** @brief Whether fluid may also leave through the layer (see
     *  PressureBoundary::outflow). */
    bool outflow = false;
    /** @brief Whether the layer holds its pressure at the face itself (see
     *  PressureBoundary::mirrored). */
    bool mirrored = false;
    /** @brief Pore fraction of the layer [-]: the porosity of the soil it
     *  feeds (1: free fluid). */
    double porosity = 1.0;
    /** @brief Whether the layer feeds a soil (its porosity is then the soil
     *  phase's n0, set by the case-file reader). */
    bool feeds_soil = false;
    /** @brief Explicit inflow direction (unit vector along an axis, into
     *  the domain) for a layer inside the domain, e.g. a reservoir layer on
     *  a ground surface; zero: the face that lies on the domain. */
    Point3 inflow_direction{0, 0, 0};
  };

  /** @brief Rainfall of the case file (see Rainfall in solver.h). */
  struct RainfallDescription
  {
    Box         box{};             ///< horizontal extent; top = release height
    double      intensity = 0;     ///< [m/s] of water depth
    double      start     = 0;     ///< [s]
    double      end       = 1e300; ///< [s]
    std::string phase     = "water";
  };

  /** @brief Numerical options (see SolverParameters for the meaning). */
  struct NumericsDescription
  {
    std::string  density_model          = "continuity with phase normalisation";
    unsigned int normalisation_interval = 20;           ///< steps
    std::string  pressure_gradient      = "multiphase"; ///< or "symmetric"
    std::string  wall_condition         = "no slip";    ///< or "free slip"
    double       beta_max               = 2.0;          ///< P3 eq. 2.7.2 [-]
    double       av_alpha               = 0.02;         ///< Monaghan alpha [-]
    double       av_beta                = 0.0;          ///< Monaghan beta [-]
    bool         wall_artificial_viscosity  = true;     ///< also fluid-wall
    double       xsph_epsilon               = 0.0;      ///< [-]
    bool         variable_smoothing_length  = false;
    bool         laminar_viscosity          = true;
    double       cfl                        = 0.25; ///< [-]
    double       force_coefficient          = 0.25; ///< [-]
    double       min_time_step              = 1e-9; ///< [s]
    double       max_time_step              = 1e-2; ///< [s]
    double       background_pressure        = 0.0;  ///< [Pa]
    bool         hydrostatic_initialisation = true;
    /** Level of the water table [m]: the hydrostatic initialisation gives
     *  each water particle at least rho_w g (level - z), also below
     *  obstacles (a pile, a pressure layer) where its column starts; NaN:
     *  from the top of each particle column only. */
    double initial_water_level = std::numeric_limits<double>::quiet_NaN();
    /** Ground level [m] from which the geostatic effective stress of the
     *  soil is measured (a "wished-in-place" pile: the soil below its tip
     *  carries the full overburden); NaN: from the top of each column. */
    double initial_ground_level = std::numeric_limits<double>::quiet_NaN();
    /** Monaghan alpha between soil particles (SolverParameters::
     *  soil_artificial_viscosity) [-]. */
    double soil_av_alpha = 0.1;
    /** Steps between linear MLS filters of the soil stress, 0 = never
     *  (SolverParameters::stress_filter_interval). */
    unsigned int soil_stress_filter_interval = 0;
    /** Steps between linear MLS filters of the pore water's true density,
     *  0 = never (SolverParameters::pore_water_filter_interval). */
    unsigned int pore_water_filter_interval = 0;
    /** delta of the pore water's density diffusion, 0 = off
     *  (SolverParameters::pore_water_density_diffusion). */
    double pore_water_density_diffusion = 0.0;
    /** Tank walls rough for the soil (SolverParameters::
     *  rough_soil_walls). */
    bool rough_soil_walls = false;
    /** Coulomb friction coefficient tan delta of the walls for the soil
     *  (SolverParameters::soil_wall_friction). */
    double soil_wall_friction = 0.0;
    /** Walls above the soil carry its stress continued linearly
     *  (SolverParameters::soil_stress_into_ceilings). */
    bool soil_stress_into_ceilings = true;
  };

  /**
   * @brief Watch for the seepage failure of the ground next to a sheet pile
   *        (FailureMonitor): the soil of a prism downstream of the pile, the
   *        soil speed at the pile tip, the water-level difference.
   */
  struct FailureMonitorDescription
  {
    bool enabled = false; ///< whether the run is watched
    /** Soil region watched: Terzaghi's prism D x D/2 downstream of the pile
     *  (Terzaghi 1943; P1 2.4: failure within D/2 of the pile) [m]. */
    Box    prism{};
    Point3 tip{0, 0, 0};   ///< pile tip [m]
    double tip_radius = 0; ///< soil within this distance of the tip [m]
    /** Failure when the mean upward displacement of the prism's soil
     *  exceeds this [m]. */
    double uplift_threshold = 2e-3;
    /** Pressure boundary (0-based, in case-file order) whose table is the
     *  upstream reservoir: level = z_ref + p(t) / (rho_w g). */
    unsigned int head_boundary = 0;
    /** The water in this box, from the ground at its bottom, gives the
     *  tailwater level: bottom + count dp^dim / horizontal area [m]. */
    Box tailwater_probe{};
    /** If set, the water in this box gives the upstream level the same
     *  way, instead of the head table [m]. */
    Box  upstream_probe{};
    bool has_upstream_probe = false; ///< whether upstream_probe is used
    /** Simulated time the run goes on after the failure [s]. */
    double stop_after = 0.1;
  };

  /**
   * @brief Watch the crest of a dike (CrestMonitor): the height of the soil
   *        surface above the ground over the dike's footprint, over time;
   *        its last value is the residual height against overflow of the
   *        seed's dike experiments (P2 2.2, P4 Table 3.2.1).
   */
  struct CrestMonitorDescription
  {
    bool   enabled      = false; ///< whether the crest is watched
    double ground_level = 0;     ///< top of the foundation [m]
    /** Horizontal range (first axis) of the dike's footprint [m]: the
     *  columns in which the remaining soil is measured. */
    double footprint_lower = 0, footprint_upper = 0;
    /** Horizontal range of the crest [m]: the mean height there. */
    double crest_lower = 0, crest_upper = 0;
  };

  /** @brief Everything a standalone SPH run needs. */
  struct CaseDescription
  {
    /** @brief Spatial dimension (2 or 3). */
    unsigned int dim = 2;
    /** @brief Simulated end time [s]. */
    double end_time = 1.0;
    /** @brief Initial particle spacing dp [m]. */
    double dp = 0.01;
    /** @brief Smoothing length h = factor dp [-]. */
    double h_factor = 1.3;
    /** @brief Box the fluid must stay in; walls lie outside or inside. */
    Box domain{{0, 0, 0}, {1, 1, 1}};
    /** @brief Gravity [m/s^2]. */
    Point3 gravity{0, -9.81, 0};
    /** @brief Phase table; fills refer to it by name. */
    std::vector<PhaseProperties> phases;
    /** @brief Regions filled with fluid; a later region overrides an
     *         earlier one where they overlap. */
    std::vector<FillRegion> fills;
    /** @brief Solid boxes; dummy particles fill their skin facing the
     *         domain. */
    std::vector<Box> wall_boxes;
    /** @brief Wall polylines (2D): layers on the right of the direction of
     *         travel, the fluid on the left. */
    std::vector<std::vector<Point3>> wall_polylines;
    /** @brief Layers of dummy particles (>= support 2h / dp). */
    unsigned int wall_layers = 3;
    /** @brief Open pressure boundaries. */
    std::vector<PressureBoundaryDescription> pressure_boundaries;
    std::vector<RainfallDescription>         rainfalls; ///< rain
    /** @brief Numerical options. */
    NumericsDescription numerics{};
    /** @brief Seepage-failure watch (off unless enabled). */
    FailureMonitorDescription failure_monitor{};
    /** @brief Crest watch of a dike (off unless enabled). */
    CrestMonitorDescription crest_monitor{};
    /** @brief Simulated time between snapshots and diagnostics [s]. */
    double output_interval = 0.01;
    /** @brief Simulated time between checkpoints [s] (0: only at the end). */
    double checkpoint_interval = 0.0;
    /** @brief Whether to write HDF5 snapshots (diagnostics always). */
    bool write_snapshots = true;
    /** @brief Checkpoint to continue from (empty: start fresh). */
    std::filesystem::path restart_file;
  };

  /** @brief The most lattice sites a case's spacing may put over its
   *         domain and walls (validate()): 2e8 sites, about 50 GB of
   *         particles. */
  inline constexpr double max_lattice_sites = 2e8;

  /**
   * @brief Check a description; throws std::runtime_error naming the entry
   *        and what is allowed.
   */
  void
  validate(const CaseDescription &description);

  /** @brief Run a standalone SPH case, writing into @p run. */
  void
  run_case(const CaseDescription &description, RunDirectory &run);
} // namespace seepfail::sph

#endif
