/**
 * @file solver.h
 * @brief The weakly compressible multi-phase SPH solver (P3 ch. 2).
 */
#ifndef SEEPFAIL_SPH_SOLVER_H
#define SEEPFAIL_SPH_SOLVER_H

#include <algorithm>
#include <array>
#include <seepfail/sph/materials.h>
#include <seepfail/sph/neighbour_search.h>
#include <seepfail/sph/particles.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace seepfail::sph
{
  /** @brief How the density is obtained. */
  enum class DensityModel : std::uint8_t
  {
    /** Continuity (P3 eq. 2.3.6) integrated in time, re-initialised every
     *  few steps by the per-phase normalised summation (P3 eqs. 2.3.8-2.3.9):
     *  a Shepard filter that sums over the particle's own phase only. */
    continuity_with_phase_normalisation,
    /** Continuity (P3 eq. 2.3.6) alone. */
    continuity
  };

  /** @brief Form of the pressure term of the momentum equation. */
  enum class PressureGradient : std::uint8_t
  {
    /** \f$ -\sum_j m_j (p_i/\rho_i^2 + p_j/\rho_j^2)\nabla_i W_{ij} \f$,
     *  P3 eq. 2.3.14. */
    symmetric,
    /** \f$ -\sum_j m_j (p_i + p_j)/(\rho_i\rho_j)\nabla_i W_{ij} \f$
     *  (Colagrossi & Landrini 2003): the same continuum term, robust at a
     *  density ratio of 1000 because an air particle sees the water
     *  neighbour through its volume, not its mass. */
    multiphase
  };

  /** @brief Wall condition for the velocity (P3 2.7). */
  enum class WallCondition : std::uint8_t
  {
    no_slip,  ///< v_aB = beta v_a (P3 eq. 2.7.1)
    free_slip ///< only the normal part: v_aB = beta (v_a . n) n
  };

  /**
   * @brief Open pressure boundary: the fixed particles of kind pressure in
   *        this box carry a prescribed pressure
   *        \f$ p(t) + \rho_0 g_\perp (z_{ref} - z) \f$ (a head), linear in
   *        time between the table points; the coupling feeds it from the FEM.
   */
  template <int dim>
  struct PressureBoundary
  {
    Vec<dim>            lower = Vec<dim>::Zero(); ///< box corner [m]
    Vec<dim>            upper = Vec<dim>::Zero(); ///< box corner [m]
    std::vector<double> times;     ///< table times [s], increasing
    std::vector<double> pressures; ///< pressure at the reference level [Pa]
    double       reference_level = 0.0; ///< height of the table pressure [m]
    double       density = 1000.0;      ///< fluid density for the head [kg/m^3]
    std::uint8_t phase   = 0;           ///< phase of the fluid let in
    /** Volume fraction of the layer open to the fluid [-]: the porosity of
     *  the soil it feeds (1: free fluid).  Layer particles carry the partial
     *  density n rho (P3 Fig. 2.5.1); soil sees the layer as a wall. */
    double porosity = 1.0;
    /** Unit normal of the face through which fluid enters the domain
     *  (zero: a closed layer of fixed particles).  The layer particles move
     *  with the normal part of the neighbouring fluid velocity (inflow only);
     *  one that crosses the face becomes a fluid particle and a new layer
     *  particle appears one layer thickness behind it. */
    Vec<dim> inflow_normal = Vec<dim>::Zero();
    /** Whether the layer also lets fluid out (an outlet buffer): its
     *  particles then move with the normal part of the neighbouring fluid
     *  velocity in both directions, a fluid particle that crosses the face
     *  outwards joins the layer, and a layer particle that has passed the
     *  layer's far side is removed.  (false: fluid pushed into the layer
     *  joins it and stays, so that a steady outflow packs the layer.) */
    bool outflow = false;
    /** @brief Whether the table's pressure holds at the inner face itself
     *  rather than at each layer particle's own place: a layer particle
     *  then carries the table's pressure less the fluid's excess over it
     *  at the particle's mirror image in the face (an antisymmetric ghost,
     *  so that the excess interpolates to zero on the face).  Without it
     *  the excess is zero on the layer's particles, whose centres lie
     *  dp/2 and more behind the face: a drained face acts about half a
     *  spacing into the layer (tests/sph/consolidation_test.cc).  Needs
     *  an open layer (its inflow normal gives the face). */
    bool mirrored = false;

    /** @brief Pressure at the reference level at time @p t [Pa]. */
    double
    pressure_at(double t) const;
    /** @brief The axis of the inflow normal (-1: a closed layer). */
    int
    inflow_axis() const
    {
      int axis = -1;
      for (int d = 0; d < dim; ++d)
        if (inflow_normal[d] != 0)
          axis = d;
      return axis;
    }
    /** @brief The coordinate of the inner face along inflow_axis() (the
     *  box's side the normal points through; needs an open layer). */
    double
    inner_face() const
    {
      const int axis = inflow_axis();
      return inflow_normal[axis] > 0 ? upper[axis] : lower[axis];
    }
  };

  /**
   * @brief Rainfall onto a free surface as an inflow of water particles
   *        (issue 5; the seed's dike with rainfall, P2).  Over the
   *        horizontal extent [lower, upper] (the vertical components are
   *        ignored) rain of @p intensity (depth per time) falls; each time
   *        the depth fallen since the last row reaches dp, one row (2D) or
   *        layer (3D) of particles, one per dp cell of the extent, mass rho0
   *        dp^dim each, joins the surface: one spacing above the highest
   *        fluid or soil particle of its cell, with that particle's
   *        velocity, or at @p release_height over an empty cell.  (Drops
   *        released at rest higher up landed as a loose foam that the
   *        continuity density kept: half the particles per height, the
   *        pool's centroid 10 % high, rainfall_test.cc.)  A drop whose place
   *        would lie above @p release_height (ponded water) is not released
   *        and counted as rejected mass.
   */
  template <int dim>
  struct Rainfall
  {
    Vec<dim>     lower          = Vec<dim>::Zero(); ///< extent corner [m]
    Vec<dim>     upper          = Vec<dim>::Zero(); ///< extent corner [m]
    double       release_height = 0;                ///< [m]
    double       intensity      = 0;                ///< [m/s] of water depth
    double       start          = 0;                ///< [s]
    double       end            = 1e300;            ///< [s]
    std::uint8_t phase          = 0;                ///< a water phase
  };

  /**
   * @brief Particles (all kinds, walls and pressure layers included) from
   *        which a step's loops run on OpenMP threads; below it they run on
   *        one.  Measured with 2 threads (the results are the same either
   *        way: each particle's sums are its own): the staged sheet pile's
   *        hand-off region (3 782 particles) held 0.15 s in 3.3 s instead
   *        of 5.9 s with threads, the `Cut faces = any` region (1 220) its
   *        0.17 s in 2.0 instead of 2.6 s; a soil column of a few hundred
   *        took the same 2.0 s with and without (the threads' start and
   *        barriers eat the gain).  It was 8 192, which left the staged
   *        regions and the full-domain sheet-pile tanks on one core.
   */
  inline constexpr std::size_t parallel_threshold = 1024;

  /** @brief Numerical parameters of the solver (immutable during a run). */
  template <int dim>
  struct SolverParameters
  {
    Vec<dim> domain_lower = Vec<dim>::Zero(); ///< fluid must stay inside [m]
    Vec<dim> domain_upper = Vec<dim>::Ones(); ///< [m]
    Vec<dim> gravity      = Vec<dim>::Zero(); ///< body force [m/s^2]
    double   dp           = 0.01;             ///< initial particle spacing [m]
    double   h_factor     = 1.3;              ///< h = h_factor dp [-]
    double   background_pressure = 0.0;       ///< p_b of all phases [Pa]
    DensityModel density_model =
      DensityModel::continuity_with_phase_normalisation;
    unsigned int     normalisation_interval = 20; ///< steps between filters
    PressureGradient pressure_gradient      = PressureGradient::multiphase;
    WallCondition    wall_condition         = WallCondition::no_slip;
    double           beta_max               = 2.0; ///< P3 eq. 2.7.2 [-]
    ArtificialViscosityMonaghan1983 artificial_viscosity{};
    /** Apply the artificial viscosity between fluid and wall particles too
     *  (with the extrapolated wall velocity).  Its kinematic viscosity
     *  \f$ \alpha c_0 h / (2(d+2)) \f$ is hundreds of times water's at the
     *  usual spacings; against a no-slip floor it acts as a friction that
     *  shrinks with dp (the Martin & Moyce dam break runs without it, so that
     *  the floor's friction is the Morris term's of the real viscosity). */
    bool wall_artificial_viscosity = true;
    /** Artificial viscosity between soil particles with the soil's P-wave
     *  speed (Bui et al. 2008 used alpha = 0.1, beta = 0 against the stress
     *  noise of SPH soil), and against walls. */
    ArtificialViscosityMonaghan1983 soil_artificial_viscosity{0.1, 0.0};
    /** Steps between linear MLS filters of the soil stress (0: never).
     *  A geostatic column at rest (soil_column_test.cc, submerged, t =
     *  0.5 s) improves from a worst |sigma'_v / (gamma' z) - 1| of 6.9 %
     *  to 1.7 % every 20 steps, but a flowing or loading soil does not:
     *  the Darcy column (k = 1e-7 m/s) goes from -1.7 % to -54 % off k i
     *  and the Terzaghi column from 4.5 % to 33 % of u0 at T_v = 0.1, as
     *  the filtered stress no longer matches the skeleton's strain.  Off
     *  by default. */
    unsigned int stress_filter_interval = 0;
    /** Steps between linear MLS filters of the pore water's true density
     *  rho / n (0: never; Solver::smooth_pore_water()). */
    unsigned int pore_water_filter_interval = 0;
    /** delta of a density diffusion of the pore water's true density rho /
     *  n in the continuity equation (delta-SPH: Molteni & Colagrossi 2009,
     *  Comput. Phys. Commun. 180, 861; with the renormalised density
     *  gradients of Antuono et al. 2010, Comput. Phys. Commun. 181, 532,
     *  eq. 10), 0: off; Solver::diffuse_pore_water().  It damps the
     *  row-to-row pressure saw-tooth, which the pressure gradient does not
     *  see, and leaves linear fields (hydrostatic, steady seepage)
     *  unchanged. */
    double pore_water_density_diffusion = 0.0;
    /** Walls rough for the soil: a wall particle carries the soil's stress
     *  with its shear (not mirrored) and the soil's full velocity in the
     *  Morris/Takeda extrapolation (no slip), so that the soil shears
     *  against the wall up to its own strength (a fully rough wall, wall
     *  friction angle = phi).  false: friction-free mirror walls.  The
     *  layers of pressure boundaries stay friction-free. */
    bool rough_soil_walls = false;
    /** Whether a wall particle above the soil (its normal into the soil
     *  pointing down: a sheet pile's bottom face) carries the soil's stress
     *  continued linearly to it, as floors and side walls do; false: the
     *  soil particle's own stress, mirrored.  At the bottom face of the
     *  sheet-pile cases' 40 mm pile the continuation extrapolates the
     *  gradient of the tip's singularity (tests/coupling/
     *  staged_analysis_test.cc, ShallowCutRegion...). */
    bool soil_stress_into_ceilings = true;
    /** Coulomb friction of the walls for the soil, tan delta [-] (0 =
     *  friction-free; rough_soil_walls overrides it): a wall particle
     *  carries the fraction lambda = min(1, tan delta |sigma_n| / |tau|) of
     *  the shear of the soil particle beside it (sigma_n, tau: the normal
     *  and shear traction of that particle's stress on the wall's plane),
     *  and lets the soil slip along it by 1 - lambda of its tangential
     *  speed (soil_coupling.cc). */
    double soil_wall_friction = 0.0;
    /** Whether the layers of pressure boundaries that feed a soil (pore
     *  fraction below 1) are rough for the soil: the cut faces of a staged
     *  hand-off region, beyond which the ground continues and carries
     *  shear (a friction-free cut lets the soil slide along it). */
    bool   rough_soil_layers         = false;
    double xsph_epsilon              = 0.0;   ///< XSPH epsilon [-], 0 = off
    bool   variable_smoothing_length = false; ///< P3 eq. 2.9.1
    bool   laminar_viscosity         = true;  ///< Morris term on/off
    double cfl                 = 0.25;  ///< P3 eq. 2.6.2 acoustic coefficient
    double force_coefficient   = 0.25;  ///< P3 eq. 2.6.2 acceleration coeff.
    double viscous_coefficient = 0.125; ///< viscous diffusion limit coeff.
    double max_time_step       = 1.0;   ///< [s]
    double min_time_step       = 1e-12; ///< smaller stops the run [s]
    bool   clamp_wall_pressure = true;  ///< wall p >= background
    /** Neighbour cells per kernel support (1: cells of 2h, 27 in 3D; 2:
     *  cells of h, 125 in 3D, fewer candidate pairs). */
    unsigned int                       cells_per_support = 2;
    std::vector<PressureBoundary<dim>> pressure_boundaries;
    std::vector<Rainfall<dim>>         rainfalls; ///< rain (rainfall.cc)
  };

  /** @brief Wall time of the parts of a step, accumulated [s]. */
  struct StepTimings
  {
    double        neighbour_search = 0; ///< sort by cell
    double        density          = 0; ///< EOS, filter, wall pressure
    double        forces           = 0; ///< pair loop
    double        integration      = 0; ///< kicks, drift, dt, checks
    unsigned long steps            = 0; ///< steps timed
    unsigned long pairs            = 0; ///< interacting pairs (i,j), i!=j
  };

  /** @brief Global quantities of the particle system at one instant. */
  template <int dim>
  struct Diagnostics
  {
    double                   time = 0;    ///< [s]
    unsigned long            step = 0;    ///< steps taken
    double                   dt   = 0;    ///< time step [s]
    std::vector<double>      phase_mass;  ///< mass per phase [kg]
    std::vector<std::size_t> phase_count; ///< particles per phase
    std::vector<double>      inflow_mass; ///< mass let in per phase [kg]
    double   rain_mass          = 0; ///< rain released (in inflow_mass) [kg]
    double   rain_rejected_mass = 0; ///< rain not released, site occupied [kg]
    Vec<dim> momentum           = Vec<dim>::Zero(); ///< [kg m/s]
    double   kinetic_energy     = 0;                ///< [J]
    double   max_speed          = 0;                ///< [m/s]
    double   max_density_error  = 0;                ///< max |rho/rho0 - 1| [-]
  };

  /**
   * @brief A run stopped by a physical or numerical failure; what() names
   *        the step, time, particle and cause.
   */
  class SphFailure : public std::runtime_error
  {
  public:
    /** @brief The failure with its message. */
    explicit SphFailure(const std::string &what)
        : std::runtime_error(what)
    {}
  };

  /**
   * @brief Weakly compressible SPH for several fluid phases with dummy
   *        walls, integrated with the kick-drift-kick form of the seed's
   *        leapfrog (P3 eq. 2.6.1) under the limits of P3 eq. 2.6.2.
   *
   * One step: half kick \f$ v^{n+1/2} = v^n + \Delta t/2\,a^n \f$;
   * drift \f$ x^{n+1} = x^n + \Delta t (v^{n+1/2} + \delta v_{XSPH}) \f$;
   * re-sort; \f$ \rho^{n+1} = \rho^n + \Delta t\,\dot\rho(x^{n+1},
   * v^{n+1/2}) \f$ (continuity pass); pressures;
   * pair loop for \f$ a^{n+1}, \dot\rho^{n+1} \f$; half kick; new
   * \f$ \Delta t \f$; checks.  Every pair sum is gathered per particle, so a
   * run is deterministic and a checkpointed run continues bitwise.
   */
  template <int dim>
  class Solver
  {
  public:
    /**
     * @param parameters numerics
     * @param phases     phase table (index = ParticleSet::phase)
     * @param particles  initial particles (walls included)
     */
    Solver(SolverParameters<dim>        parameters,
           std::vector<PhaseProperties> phases,
           ParticleSet<dim>             particles);

    /** @brief Take one time step. @throws SphFailure */
    void
    step();

    /** @brief Step until time() >= @p end_time (the last step is shortened
     *         to land on it); @p after_step is called after each step. */
    void
    advance_to(double end_time, const std::function<void()> &after_step = {});

    /** @brief Simulated time [s]. */
    double
    time() const
    {
      return t;
    }
    /** @brief Steps taken. */
    unsigned long
    n_steps() const
    {
      return steps;
    }
    /** @brief Next time step [s]. */
    double
    time_step() const
    {
      return dt;
    }
    /** @brief The particles (sorted by cell). */
    const ParticleSet<dim> &
    particles() const
    {
      return ps;
    }
    /** @brief The phase table. */
    const std::vector<PhaseProperties> &
    phases() const
    {
      return phase_table;
    }
    /** @brief Parameters. */
    const SolverParameters<dim> &
    parameters() const
    {
      return prm;
    }
    /** @brief Accumulated timings. */
    const StepTimings &
    timings() const
    {
      return timing;
    }
    /**
     * @brief Replace the pressure table and the head density of pressure
     *        boundary @p k (its box, phase and porosity stay): the staged
     *        analysis feeds the FEM's updated heads to a running SPH.
     * @throws std::out_of_range for an unknown @p k,
     *         std::invalid_argument for a table that is empty, of unequal
     *         lengths or not increasing in time.
     */
    void
    set_pressure_table(std::size_t         k,
                       std::vector<double> times,
                       std::vector<double> pressures,
                       double              density);

    /** @brief Reset the accumulated timings. */
    void
    reset_timings()
    {
      timing = StepTimings{};
    }
    /** @brief Global diagnostics now. */
    Diagnostics<dim>
    diagnostics() const;

    /** @brief Bytes per particle of all the solver holds per particle:
     *  the particle arrays, the grid, the pair list with its kernel values
     *  and the per-particle work arrays (allocated capacity). */
    double
    bytes_per_particle() const;

    /** @brief Write the complete state (binary, atomic). */
    void
    save_checkpoint(const std::filesystem::path &file) const;
    /** @brief Replace the state by a checkpoint written by the same case. */
    void
    load_checkpoint(const std::filesystem::path &file);

  private:
    void
    sort_particles();
    void
    update_pressure();
    void
    continuity(double step_dt);
    template <bool variable_h, bool with_soil>
    void
    continuity_pass(double step_dt);
    void
    normalise_density();
    void
    wall_pressure();
    void
    interactions();
    template <bool variable_h, bool with_soil>
    void
    fluid_interactions();
    /** The time step of P3 eq. 2.6.2; with @p check_stage, in the same
     *  pass, check_state(check_stage). */
    void
    compute_time_step(const char *check_stage = nullptr);
    /** Half kick.  @p closing: the step's second, whose drag terms the
     *  next step's first kick reuses (kick_with_drag()). */
    void
    kick(double half_dt, bool closing);

    /** @name Soil layer (soil_coupling.cc, P3 2.4-2.5)
     *  Run only when the phase table has a soil phase. */
    ///@{
    /** Porosity of the soil from its partial density; the pore fraction n
     *  that every fluid particle fills, interpolated from the soil.  With
     *  @p initial the fluid masses and densities are set to it. */
    void
    soil_porosity(bool initial);
    /** Velocity gradient, Drucker-Prager stress update over @p step_dt,
     *  pore pressure at the soil particles, soil wave speeds. */
    void
    soil_stress(double step_dt);
    /** Accelerations of the soil particles (effective stress, pore
     *  pressure, walls, artificial viscosity; the drag is in the kick). */
    void
    soil_interactions();
    /** Gradient of the soil stress at each soil particle from its soil
     *  neighbours, kernel gradient corrected (exact for a linear field);
     *  the walls' stress is extrapolated with it. */
    void
    soil_stress_gradients();
    /** Linear moving-least-squares filter of the soil stress (every
     *  stress_filter_interval steps) against the saw-tooth zero-energy
     *  mode. */
    void
    smooth_soil_stress();
    /** Linear MLS filter of the pore water's true density (every
     *  pore_water_filter_interval steps) against the pressure saw-tooth. */
    void
    smooth_pore_water();
    /** delta-SPH diffusion of the pore water's true density over @p
     *  step_dt (SolverParameters::pore_water_density_diffusion). */
    void
    diffuse_pore_water(double step_dt);
    /** Half kick with the soil-water drag relaxed exactly. */
    void
    kick_with_drag(double half_dt, bool closing);
    /** Capillary pressure at the edge of the pore water in a soil with
     *  suction, and its reaction on the soil (capillary_suction.cc, P3
     *  2.8); adds to the accelerations of soil_interactions(). */
    void
    capillary_suction();
    ///@}
    /** Surface tension between fluid phases as a surface stress (Hu &
     *  Adams 2006; surface_tension.cc); adds to the accelerations of
     *  fluid_interactions().  Run only when a phase has a surface
     *  tension. */
    void
    surface_tension();
    void
    check_state(const char *stage) const;
    /** The box a fluid particle must stay in: the domain and half a
     *  spacing. */
    void
    state_bounds(Vec<dim> &lo, Vec<dim> &hi) const;
    /** Particle @p i's position, velocity, density (> 0) and acceleration
     *  finite. */
    bool
    state_finite(std::size_t i) const;
    /** Particle @p i (a fluid one) finite, inside [@p lo, @p hi] and with
     *  h within the grid's cells. */
    bool
    state_ok(std::size_t i, const Vec<dim> &lo, const Vec<dim> &hi) const;
    /** Stops the run with what is wrong with particle @p bad. */
    [[noreturn]] void
    report_bad_state(std::size_t bad, const char *stage) const;
    void
    open_boundaries();
    /** For each (boundary, particle) of @p joined, a fluid particle that
     *  joined an outlet layer, the deepest layer particle of its column
     *  leaves (open_boundaries.cc). */
    void
    leave_through_outlets(
      const std::vector<std::pair<std::size_t, std::size_t>> &joined);
    /** Release the rows of rain due in this step (rainfall.cc). */
    void
    rainfall(double step_dt);
    const Vec<dim> *
    inflow_normal_of(std::size_t i) const;
    /** The open layer (inflow normal set) particle @p i belongs to. */
    const PressureBoundary<dim> *
    open_layer_of(std::size_t i) const;
    /** Remove the particles with @p keep[i] == 0 from every array. */
    void
    remove_particles(const std::vector<char> &keep);
    /** Whether particle @p j is a wall that is rough for the soil
     *  (SolverParameters::rough_soil_walls; soil-feeding pressure layers
     *  with SolverParameters::rough_soil_layers). */
    bool
    rough_wall(const std::size_t j) const
    {
      return (prm.rough_soil_walls && ps.kind[j] == ParticleKind::wall) ||
             (prm.rough_soil_layers && ps.kind[j] == ParticleKind::pressure &&
              ps.porosity[j] < 1.0);
    }
    /** Whether boundary particle @p j carries the soil's stress continued
     *  linearly to it (soil_interactions()): a wall, a ceiling only with
     *  SolverParameters::soil_stress_into_ceilings; a pressure layer with a
     *  horizontal normal (a side face, the cut face of a staged region).
     *  soil_stress_gradients() computes the gradient for every soil
     *  particle with such a neighbour. */
    bool
    continues_soil_stress(const std::size_t j) const
    {
      const Vec<dim> &nB      = ps.normal[j];
      const bool      ceiling = nB[dim - 1] < -0.5;
      return (ps.kind[j] == ParticleKind::wall &&
              (prm.soil_stress_into_ceilings || !ceiling)) ||
             (ps.kind[j] == ParticleKind::pressure && nB.squaredNorm() > 0 &&
              std::abs(nB[dim - 1]) < 0.5);
    }
    /** The fraction of the soil's shear that wall particle @p j with
     *  normal @p nB carries for a soil particle with stress @p s (1: rough,
     *  0: friction-free; between them Coulomb's tan delta,
     *  SolverParameters::soil_wall_friction). */
    template <class Stress>
    double
    wall_shear_fraction(const std::size_t j,
                        const Stress     &s,
                        const Vec<dim>   &nB) const
    {
      if (rough_wall(j))
        return 1.0;
      if (prm.soil_wall_friction <= 0 || ps.kind[j] != ParticleKind::wall ||
          nB.squaredNorm() == 0)
        return 0.0;
      const Vec<dim> t   = s * nB;    // traction on the wall's plane
      const double   sn  = nB.dot(t); // normal part, compression < 0
      const double   tau = (t - sn * nB).norm();
      if (sn >= 0)
        return 0.0; // no contact pressure: no friction
      const double limit = prm.soil_wall_friction * -sn;
      return tau <= limit ? 1.0 : limit / tau;
    }
    /** The velocity that soil particle @p i (velocity @p vi, at @p rij =
     *  x_i - x_j from boundary particle @p j with a normal) sees at @p j:
     *  the Morris / Takeda extrapolation beta (v_n + lambda v_t), beta = 1
     *  + d_B / d_a up to SolverParameters::beta_max (P3 eqs. 2.7.1-2.7.2),
     *  lambda the wall's share of the shear (wall_shear_fraction(): rough
     *  1, no slip; friction-free 0, only the normal part; Coulomb between).
     *  d_B is ps.depth[j]: set by the geometry for a wall, by
     *  wall_pressure() each step for an open layer's particle (its depth
     *  beyond the layer's inner face; until 25 December 0, so beta = 1 at
     *  a layer, and a staged region's soil rattled on its bottom cut face,
     *  tests/coupling/staged_analysis_test.cc).
     *  The soil's stress and its wall viscosity take it (soil_stress(),
     *  soil_interactions()); its density sees walls at rest (the
     *  continuity pass: with this velocity there, tried on 25 December, a
     *  filtered soil column at rest went further off,
     *  tests/sph/consolidation_test.cc). */
    Vec<dim>
    soil_wall_velocity(const std::size_t i,
                       const std::size_t j,
                       const Vec<dim>   &vi,
                       const Vec<dim>   &rij) const
    {
      return soil_wall_velocity(
        j,
        vi,
        rij,
        wall_shear_fraction(j,
                            Eigen::Matrix<double, dim, dim>(
                              ps.stress[i].template topLeftCorner<dim, dim>()),
                            ps.normal[j]));
    }
    /** The same with the wall's share of the shear @p lambda known. */
    Vec<dim>
    soil_wall_velocity(const std::size_t j,
                       const Vec<dim>   &vi,
                       const Vec<dim>   &rij,
                       const double      lambda) const
    {
      const Vec<dim> nB   = ps.normal[j];
      const double   d_a  = std::max(rij.dot(nB) - ps.depth[j], 0.05 * prm.dp);
      const double   beta = std::min(prm.beta_max, 1.0 + ps.depth[j] / d_a);
      const Vec<dim> vn   = vi.dot(nB) * nB;
      return beta * (vn + lambda * (vi - vn));
    }
    [[noreturn]] void
    fail(const std::string &what, std::size_t particle) const;

    SolverParameters<dim>        prm;
    std::vector<PhaseProperties> phase_table;
    ParticleSet<dim>             ps;
    CellGrid<dim>                grid;
    std::vector<double>          sound_speed; ///< per phase [m/s]
    std::vector<std::uint32_t>   nbr;       ///< pair list, nbr_cap per particle
    std::vector<std::uint32_t>   nbr_count; ///< pairs listed per particle
    std::uint32_t                nbr_cap = 0; ///< slots per particle
    /** In a soil run each particle's list holds its own layer in [0,
     *  nbr_layer_end), the other layer in [nbr_layer_end, nbr_fluid_end)
     *  and walls and pressure layers in [nbr_fluid_end, nbr_count). */
    std::vector<std::uint32_t> nbr_layer_end, nbr_fluid_end;
    /** Per particle before the sort of a soil run: its grid layer (0 a
     *  pore fluid, 1 a soil, 2 a wall or pressure layer). */
    std::vector<std::uint8_t> sort_layer;
    /** Per particle, for the grouping of a soil run's pair list: 0 a
     *  moving particle of a pore fluid, 1 of a soil, 2 a wall, 3 a
     *  pressure layer (set by continuity_pass()). */
    std::vector<std::uint8_t> layer_class;
    /** Kernel W_ij = W(r_ij, h0) and F_ij = W'(r_ij, h0) / r_ij (so that
     *  grad_i W_ij = F_ij (x_i - x_j)) of each listed pair, slot for slot
     *  with nbr, h0 = h_factor dp; both 0 beyond 2 h0, F = 0 for
     *  coincident particles (the layers start on one lattice).  Filled in a
     * soil run by the continuity pass that builds the list.  The positions stay
     * fixed from there to the next drift, so the soil passes (porosity, stress,
     * stress gradient, soil forces) and both half kicks of the drag read them
     * instead of evaluating the kernel again (`seepfail bench sph`, soil
     * block). */
    std::vector<float> pair_w, pair_f;
    /** V_j = m_j / rho_j of each particle: set by continuity_pass() (for
     *  its pair loop, then after its density update for soil_porosity()),
     *  normalise_density(), and soil_stress() once the densities of the
     *  step are final. */
    std::vector<double> volume;
    /** sigma / rho^2 (the leading dim x dim block) of each soil particle,
     *  for the stress term of soil_interactions(). */
    std::vector<Eigen::Matrix<double, dim, dim>> stress_over_rho2;
    std::uint32_t       next_id = 0; ///< id of the next new particle
    std::vector<double> inflow_mass; ///< mass let in per phase [kg]
    /** Particles in each inflow-only open layer at the first check (see
     *  check_layer_packing()). */
    std::vector<std::size_t> layer_count0;
    /** @brief Stop the run when fluid pushed back into an inflow-only
     *         layer has packed it (it joins the layer and stays, and the
     *         neighbour search slows to a crawl): more than twice the
     *         layer's first count.  @throws SphFailure */
    void
                        check_layer_packing();
    std::vector<double> rain_depth; ///< per rainfall: fallen, not released [m]
    double              rain_mass = 0, rain_rejected_mass = 0; ///< [kg]
    std::vector<std::uint32_t>     fluid_before; ///< fluid prefix count
    double                         t     = 0;
    double                         dt    = 0;
    unsigned long                  steps = 0;
    double                         h_max = 0;
    StepTimings                    timing;
    mutable std::vector<double>    thread_scratch;
    bool                           has_soil = false; ///< a soil phase exists
    std::vector<std::uint8_t>      soil_phase;       ///< per phase: 1 if soil
    std::vector<DruckerPragerSoil> soil_models; ///< per phase (soil only used)
    std::vector<double>            soil_wave_speed; ///< per particle [m/s]
    std::vector<Vec<dim>>          kick_scratch;    ///< new velocities [m/s]
    /** Per particle, what a step's closing drag kick found besides the
     *  other layer's velocity: the next step's opening kick, with the same
     *  pair list, volumes and accelerations, reuses it (kick_with_drag()).
     */
    struct DragTerms
    {
      Vec<dim> a_other   = Vec<dim>::Zero(); ///< other layer's Shepard a
      double   s_other   = 0;                ///< other layer's Shepard sum
      double   beta      = 0;     ///< drag coefficient, fades included
      double   rho_other = 0;     ///< other layer's Shepard partial density
      bool     active    = false; ///< false: no drag on the particle
    };
    std::vector<DragTerms> drag_terms;
    /** drag_terms holds the last closing kick's terms, and nothing that
     *  they depend on has changed since. */
    bool                 drag_terms_valid = false;
    std::vector<Tensor3> stress_scratch; ///< filtered stress [Pa]
    bool has_suction = false;            ///< a soil phase with suction exists
    /** A phase has a surface tension (surface_tension()). */
    bool has_surface_tension = false;
    /** Per particle: the surface stress Pi of surface_tension() [Pa]. */
    std::vector<Eigen::Matrix<double, dim, dim>> surface_stress;
    /** Tension the wall pressure may extrapolate (suction only) [Pa]. */
    double wall_tension = 0;
    /** Per pore-water particle: the capillary force on it over its pore
     *  fraction, and its soil neighbours' Shepard sum (capillary_suction).
     */
    std::vector<Vec<dim>> capillary_force;
    std::vector<double>   capillary_soil_sum;
    /** Per soil particle, d sigma / d x_k (k < dim) of the in-plane block
     *  [Pa/m]. */
    std::vector<std::array<Eigen::Matrix<double, dim, dim>, dim>>
      stress_gradient;
    /** What diffuse_pore_water() reads of a neighbour, packed so that a
     *  pair touches one place: position, the renormalised gradient of the
     *  true density [kg/m^4], volume m / rho, true density, and the water
     *  phase the particle counts for (-1: none). */
    struct PoreDatum
    {
      Vec<dim>     x;
      Vec<dim>     G;
      double       V;
      double       t;
      std::int32_t phase;
    };
    std::vector<PoreDatum> pore_data;
    std::vector<double>    diffusion_scratch; ///< the new densities
  };
} // namespace seepfail::sph

#endif
