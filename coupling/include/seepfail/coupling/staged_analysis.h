/**
 * @file staged_analysis.h
 * @brief The staged seepage-to-failure analysis (DESIGN §1, §2, §5): the
 *        FEM marches the seepage over hours; when the hand-off criterion
 *        holds, the failing region is seeded with SPH particles from the FEM
 *        state, the SPH computes the failure with the FEM heads on the
 *        region's pressure boundary, and the result is mapped back to the
 *        mesh, where the FEM goes on with the changed ground.
 *
 * Version 1 (this file): two-dimensional, one MPI process (the SPH is
 * OpenMP), a rectangular region under a flat ground surface, one soil per
 * region, one-way heads (the FEM state at the hand-off, held during the
 * SPH run), porosity mapped back to the conductivity (Kozeny-Carman); the
 * mesh itself is not moved.
 */
#ifndef SEEPFAIL_COUPLING_STAGED_ANALYSIS_H
#define SEEPFAIL_COUPLING_STAGED_ANALYSIS_H

#include <seepfail/common/run_directory.h>
#include <seepfail/fem/air_bubble_model.h>
#include <seepfail/fem/bubble_field_settings.h>
#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_analysis.h>
#include <seepfail/sph/case_description.h>
#include <seepfail/sph/solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace seepfail::coupling
{
  /** @brief `subsection Staged` of a case file. */
  struct StagedParameters
  {
    /** @brief Declare the entries (at the top level). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /** @brief Read them; @throws std::runtime_error naming the entry. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** prism: Terzaghi's prism FS (FEM Postprocessing/Terzaghi prism) at or
     *  below the threshold; local: the local FS = i_cr / i_up below the
     *  threshold over a connected area of at least `Minimum area`; time:
     *  at `Hand-off time`. */
    std::string criterion    = "prism";
    double      threshold    = 1.0; ///< FS threshold [-]
    double      min_area     = 0.0; ///< [m^2] (local)
    double      time         = 0.0; ///< [s] (time)
    double      buffer       = 0.1; ///< dilation of the region [m]
    double      hold_time    = 0.8; ///< SPH time per hand-off [s]
    unsigned    max_handoffs = 10;
    /** A further hand-off only once the head difference has grown by this
     *  since the last one whose ground stood [m]. */
    double head_increment = 0.005;
    /** Or once the criterion's FS (the prism's, or the region's smallest
     *  local FS) has fallen by this since the last one whose ground stood
     *  (0: the head increment alone) [-]. */
    double fs_decrement = 0;
    /** Region override (empty: from the criterion), x0,z0 ; x1,z1 [m]. */
    std::vector<double> region;
    /** SPH walls inside the region that the mesh has as slits (a sheet
     *  pile), in the SPH's `Wall boxes` syntax. */
    std::vector<sph::Box> wall_boxes;
    /** Length of one segment of the pressure boundary along a cut face,
     *  in particle spacings [-]. */
    unsigned segment_spacings = 3;
    /** Pore pressure the SPH starts from: "hydrostatic" below each
     *  column's free-water level (the FEM heads then enter through the cut
     *  faces), or "fem" (rho_w g psi of the FEM at each particle). */
    std::string initial_pore_pressure = "hydrostatic";
    /** With the hydrostatic start: time over which the cut faces' heads go
     *  from hydrostatic to the FEM's [s]. */
    double ramp_time = 0.02;
    /** Two-way staggered exchange during a hold: every this much SPH time
     *  [s] the soil's porosity is mapped back to the mesh (Kozeny-Carman
     *  conductivity), the FEM re-solves the seepage at the hand-off's
     *  boundary heads and the cut faces take its new heads (over the ramp
     *  time).  0: one-way, the hand-off's heads held for the whole hold. */
    double exchange_interval = 0;
    /** Move the mesh with the ground the SPH deformed (at each mapping
     *  back: the exchanges and the end of a hold). */
    bool move_mesh = false;
    /** Move the bubble field's gas with the SPH air particles' slip at
     *  each mapping back (map_gas_back). */
    bool map_gas_back = true;
    /** "inflow only": a face of the region across which the FEM seepage
     *  leaves is moved out to the mesh boundary; "any": every face may cut
     *  the ground. */
    std::string cut_faces = "inflow only";
    /** The experiment's critical head difference for the report [m] (0:
     *  none). */
    double measured_critical_head = 0;
    /** Stop the FEM when the SPH reports the ground failed. */
    bool stop_at_failure = true;
  };

  /** @brief A rectangle [m] (2D) and why it was chosen. */
  struct HandOffRegion
  {
    double      x0 = 0, z0 = 0, x1 = 0, z1 = 0; ///< corners [m]
    double      min_local_fs = 0; ///< smallest local FS inside [-]
    double      low_fs_area  = 0; ///< area with FS < threshold [m^2]
    std::string reason;           ///< what triggered it
  };

  /**
   * @brief The FEM's trapped air at a hand-off (fem::BubbleField), by
   *        active_cell_index; empty vectors: no gas.
   */
  struct HandOffGas
  {
    /** Air content a: gas volume per bulk volume [-].  In the bubble model
     *  the gas takes the place of soil (P1 2.5): the cell's soil fraction
     *  is 1 - n0 - a, its water n0, its void ratio e = (n0 + a) / (1 - n0
     *  - a). */
    std::vector<double> air_content;
    /** Young-Laplace excess of the gas pressure over the pore water's,
     *  2 S_t / R_b [Pa] (P1 eq. 5.1.1). */
    std::vector<double> excess_pressure;
    /** Gas amount [mol/m^3 of bulk volume] (empty: not known; the gas is
     *  then not mapped back). */
    std::vector<double> moles;

    /** @brief Whether any cell holds gas. */
    bool
    any() const;
    /** @brief a of the cell @p k (0 without a field). */
    double
    air(unsigned int k) const
    {
      return k < air_content.size() ? air_content[k] : 0.0;
    }
  };

  /** @brief The masses of the hand-off, mesh side and particle side [kg/m]. */
  struct HandOffMass
  {
    double soil_mesh = 0, soil_particles = 0;
    double pore_water_mesh = 0, pore_water_particles = 0;
    double free_water_mesh = 0, free_water_particles = 0;
    /** Volume of the SPH walls inside the mesh region (the pile, which the
     *  mesh has as a slit of no thickness) [m^2]; left out of the mesh
     *  side. */
    double wall_volume = 0;
    /** Gas volume [m^2 per m]: the bubble field's a over the region and
     *  the gas particles' pore volume (m n / rho). */
    double gas_mesh = 0, gas_particles = 0;
    /** The bubble field's gas over the region [mol per m] (HandOffGas::
     *  moles; 0 without). */
    double gas_moles_mesh = 0;
    /** Relative differences (particles / mesh - 1) [-]. */
    double
    soil_error() const
    {
      return soil_particles / soil_mesh - 1.0;
    }
    double
    gas_error() const
    {
      return gas_mesh > 0 ? gas_particles / gas_mesh - 1.0 : 0.0;
    }
    double
    water_error() const
    {
      return (pore_water_particles + free_water_particles) /
               (pore_water_mesh + free_water_mesh) -
             1.0;
    }
  };

  /** @brief A region seeded from the FEM state, ready for sph::Solver. */
  struct HandOffState
  {
    sph::SolverParameters<2>          prm;
    std::vector<sph::PhaseProperties> phases;
    sph::ParticleSet<2>               particles;
    sph::FailureMonitorDescription    monitor;
    sph::CaseDescription              description; ///< what was built
    HandOffMass                       mass;
    double   upstream_level      = 0; ///< free-water level upstream [m]
    double   tailwater_level     = 0; ///< free-water level downstream [m]
    unsigned n_pressure_segments = 0;
    /** Per pressure boundary: the point (x, z) [m] of the FEM head it
     *  carries, NaN for the free-water layers (p = 0 at their level). */
    std::vector<std::array<double, 2>> segment_points;
    double water_density = 1000; ///< of the SPH's water [kg/m^3]
    /** The bubble field's gas per kilogram of the SPH's air particles
     *  [mol/kg], HandOffMass::gas_moles_mesh over the air particles' mass
     *  (0 without gas particles): the particles carry the region's gas
     *  amount exactly, whatever density the SPH's gas law gives them. */
    double gas_moles_per_kg = 0;
    /** Index of the SPH's gas phase in @p phases (-1: none). */
    int air_phase = -1;
  };

  /** @brief What one two-way exchange changed on the cut faces. */
  struct CutFaceUpdate
  {
    unsigned segments         = 0; ///< boundaries updated
    double   max_head_change  = 0; ///< max |h_new - h_old| over them [m]
    double   mean_head_change = 0; ///< mean of h_new - h_old [m]
  };

  /**
   * @brief Give the cut faces of a running hand-off SPH the current FEM
   *        heads of @p problem: each segment's pressure at its reference
   *        level goes linearly from its value now to rho_w g psi(x_s, z_s)
   *        over @p ramp_time [s], its head density to rho_w (1 - dh/dz)
   *        (as seed_hand_off sets them).
   */
  CutFaceUpdate
  update_cut_face_heads(const fem::RichardsProblem<2> &problem,
                        const HandOffState            &state,
                        sph::Solver<2>                &solver,
                        double                         ramp_time);

  /**
   * @brief The region the criterion of @p staged picks now, or none.
   *        With @p gas the local FS of a cell is that of its void ratio
   *        with the bubbles, i_cr(e) / i_up, e = (n0 + a) / (1 - n0 - a)
   *        (P1 eq. 2.5.1); @p prism_fs is the caller's (staged_analysis.cc
   *        scales the prism's by the D x D square's i_cr with bubbles).
   * @return true when the criterion holds (region filled in).
   */
  bool
  find_hand_off_region(const fem::RichardsProblem<2> &problem,
                       const fem::SeepageParameters  &fem,
                       const StagedParameters        &staged,
                       double                         prism_fs,
                       HandOffRegion                 &region,
                       const HandOffGas              *gas = nullptr);

  /**
   * @brief Seed @p region with SPH particles from the FEM state of
   *        @p problem (soil with the FEM porosity and the effective stress
   *        of the FEM pore pressure, pore water at rho_w g psi, free water
   *        up to the FEM head on the ground, the FEM heads on the pressure
   *        boundary of each cut face, walls where the region meets the
   *        mesh boundary and @p staged's wall boxes).
   * With @p gas (the FEM's bubble field) the pores of a cell with air
   * content a hold gas particles in the fraction a / (n0 + a) of its pore
   * particles (error diffusion in lattice order, so each cell's count is
   * its gas volume to one particle), at the bubbles' pressure u_w + 2 S_t
   * / R_b (Young-Laplace, P1 eq. 5.1.1; the gas law of the SPH's air phase
   * gives their density, Boyle); its soil particles carry the porosity
   * n0 + a and the grain mass 1 - n0 - a, and the geostatic stress the
   * buoyant weight with the gas, ((1 - n0 - a)(G_s - 1) - a) gamma_w.
   * @param sph the case file's SPH entries (phases, numerics, dp)
   * @param original_vertices with a mesh moved with the ground (Staged /
   *        Move mesh), its vertices before the first move: the region is
   *        seeded on the original ground, and each seeded point takes the
   *        FEM state at the place its material point has moved to (the
   *        same bilinear coordinates in its cell); the ground's flatness
   *        is checked on the original mesh
   * @throws std::runtime_error if the region cannot be seeded
   */
  HandOffState
  seed_hand_off(
    const fem::RichardsProblem<2>       &problem,
    const fem::SeepageParameters        &fem,
    const sph::CaseDescription          &sph,
    const StagedParameters              &staged,
    const HandOffRegion                 &region,
    const HandOffGas                    *gas               = nullptr,
    const std::vector<dealii::Point<2>> *original_vertices = nullptr);

  struct MappedCell;

  /**
   * @brief The ground's displacement at the mesh vertices from the cells
   *        the particles were mapped back to: per vertex the mean of its
   *        cells' displacement (a cell outside the mapping counts as at
   *        rest, so the move fades to zero at the region's edge), zero on
   *        every boundary face whose outward normal is not upward (n_z <=
   *        0.5: the walls, the pile's slit, the floor), free on the ground
   *        surface.  Inside the region @p region (the SPH's domain box)
   *        the move tapers linearly to zero over @p taper [m] towards each
   *        of its faces that cuts the mesh (not on the mesh's boundary):
   *        there the SPH's ground settles against its pressure layers
   *        (0.45 mm next to the loose case's upstream cut face), and the
   *        mesh outside stays.  Indexed by vertex index, for
   *        fem::RichardsProblem::move_vertices.  The displacement is the
   *        particles' from the hand-off's seeding, i.e. from the mesh's
   *        original ground (each hand-off seeds that ground afresh).
   * @param reached if given, set per vertex to whether a mapped cell has
   *        it as a vertex (the others' zero means "not seen", not "at
   *        rest"; see mesh_move_step)
   */
  std::vector<dealii::Tensor<1, 2>>
  ground_displacement(const fem::RichardsProblem<2> &problem,
                      const std::vector<MappedCell> &cells,
                      const sph::Box                &region,
                      double                         taper,
                      std::vector<bool>             *reached = nullptr);

  /**
   * @brief The vertex moves that bring the mesh from where it is to its
   *        original place plus @p target (ground_displacement): per vertex
   *        @p target less @p moved (the mesh's displacement from its
   *        original vertices so far) where @p reached, zero elsewhere.
   *        Every hand-off seeds the original ground afresh and its soil
   *        particles' displacement is measured from it, so the mesh takes
   *        the latest hand-off's ground, not the sum of all hand-offs'
   *        (summed, each hold's own elastic settling of the seeded ground,
   *        up to 2.5 mm next to the loose case's pile tip, was added again
   *        at every hold, and after four holds the FEM's step on the
   *        squeezed cells did not converge).
   */
  std::vector<dealii::Tensor<1, 2>>
  mesh_move_step(const std::vector<dealii::Tensor<1, 2>> &target,
                 const std::vector<dealii::Tensor<1, 2>> &moved,
                 const std::vector<bool>                 &reached);

  /** One mesh cell's soil state mapped back from the particles. */
  struct MappedCell
  {
    unsigned int cell        = 0; ///< active_cell_index
    unsigned int material_id = 0; ///< its soil
    double       porosity    = 0; ///< [-]
    double       ux = 0, uz = 0;  ///< displacement since the hand-off [m]
    /** Effective stress, compression positive (geotechnical sign) [Pa]. */
    double stress_xx = 0, stress_zz = 0, stress_xz = 0;
  };

  /**
   * Particles -> mesh: the soil particles' porosity, displacement (from
   * @p x0, their positions by id at the hand-off) and effective stress
   * interpolated to the mesh nodes by Shepard's normalised kernel sum
   * (support @p h, shepard_to_mesh()), averaged over each cell's covered
   * nodes, for the cells whose centre lies in @p region (above its bottom,
   * between its sides).  The porosity is clamped to [0.05, 0.95].
   */
  std::vector<MappedCell>
  map_back_to_mesh(const fem::RichardsProblem<2>              &problem,
                   const sph::ParticleSet<2>                  &particles,
                   int                                         soil_phase,
                   const std::map<std::uint32_t, sph::Vec<2>> &x0,
                   double                                      h,
                   const sph::Box                             &region);

  /** @brief An air particle of a hand-off as of the last mapping back. */
  struct GasParcel
  {
    sph::Vec<2> x0     = sph::Vec<2>::Zero(); ///< position at the hand-off [m]
    sph::Vec<2> x      = sph::Vec<2>::Zero(); ///< position then [m]
    double      amount = 0; ///< its gas [mol per m]: mass x gas_moles_per_kg
    /** Its displacement relative to the soil about it since the hand-off,
     *  then [m]. */
    sph::Vec<2> slip = sph::Vec<2>::Zero();
  };

  /** @brief The air particles (phase @p air_phase) of @p particles by id,
   *         each carrying its mass times @p moles_per_kg. */
  std::map<std::uint32_t, GasParcel>
  gas_parcels(const sph::ParticleSet<2> &particles,
              int                        air_phase,
              double                     moles_per_kg);

  /** @brief What map_gas_back() gives the bubble field. */
  struct GasMapBack
  {
    /** Change of each cell's gas [mol per m] by active_cell_index, for
     *  fem::BubbleField::add_gas; sums to -escaped. */
    std::vector<double> change;
    double moved   = 0; ///< gas moved from one cell to another [mol per m]
    double escaped = 0; ///< gas moved out of the mesh [mol per m]
    /** Amount of the parcels that left the ground [mol per m]. */
    double left_ground = 0;
    /** Gas of parcels that found less gas than they carry in the field
     *  around them (within 32 @p h), not moved [mol per m]. */
    double short_of_gas = 0;
  };

  /**
   * @brief Particles -> mesh for the gas: the bubble field's gas advected
   *        by the moves of the SPH's air particles since the last mapping.
   *
   * The field lives on the mesh, which stands for the soil skeleton (and
   * moves with it, Staged / Move mesh), so the field moves with the air
   * particles' displacement relative to the soil about them: the
   * particle's own displacement less the soil's there (Shepard average of
   * the soil particles' displacement from @p x0, their positions by id at
   * the hand-off, over the kernel support @p h).  Gas carried with the
   * skeleton stays in its cells.  An air particle with less than half a
   * kernel's cover of soil about it (in the free water or above) has left
   * the ground, as has one that left the particle set: its gas escapes.
   *
   * An air particle carries more gas than the field holds in the cell it
   * sits in (it was seeded from a / (n0 + a) of the pore particles), so its
   * amount cannot be taken from that cell alone.  Each parcel of @p
   * parcels (as of the last mapping) whose slip changed, or that left the
   * ground, moves its amount of the field's gas (@p moles, mol/m^3 by
   * active_cell_index, times the cell's area) from the cells nearest to its
   * old position (whole cells by the distance of their centres, the last
   * in part, none further than 32 @p h).  Each cell's share goes to the
   * cell that contains its centre moved by the change of slip, scaled by
   * the mesh soil's vertical saturated conductivity (of the nearest cell)
   * over the SPH soil's @p sph_conductivity (0: not scaled): a slip
   * through the pores against the drag n^2 rho_w g / k is proportional to
   * k, and the SPH's soil may have a raised one to shorten the seepage
   * time (the shipped sheet-pile cases: 1e-2 against 8.5e-5 m/s); a share
   * moved out of the mesh escaped, as does all of a parcel that left the
   * ground.  A move within a cell changes nothing; the total changes only
   * by what escaped; no cell goes below zero.
   * @p parcels is updated to the particles' positions now.
   */
  GasMapBack
  map_gas_back(const fem::RichardsProblem<2>              &problem,
               const std::vector<double>                  &moles,
               std::map<std::uint32_t, GasParcel>         &parcels,
               const sph::ParticleSet<2>                  &particles,
               int                                         air_phase,
               int                                         soil_phase,
               const std::map<std::uint32_t, sph::Vec<2>> &x0,
               double                                      h,
               double                                      sph_conductivity);



  /**
   * @brief Kozeny-Carman ratio k(e)/k(e0) = [e^3/(1+e)] / [e0^3/(1+e0)]
   *        (Carrier 2003, Geotechnique 53(11); Chapuis & Aubertin 2003).
   */
  double
  kozeny_carman_ratio(double e, double e0);

  /** @brief Throws std::runtime_error naming 'Staged/Region' when a
   *         given region lies outside the mesh of @p problem (after its
   *         setup()). */
  void
  check_staged_region(const fem::RichardsProblem<2> &problem,
                      const StagedParameters        &staged);

  /** @brief Run the staged analysis (2D, one MPI process).  With
   *         @p bubble_field enabled the FEM advances the air-bubble model
   *         (@p bubbles) on its cells after every step, the criterion sees
   *         the critical gradient with the bubbles, and each hand-off seeds
   *         the cells' gas as SPH air particles (seed_hand_off()). */
  void
  run_staged_analysis(const fem::SeepageParameters   &fem,
                      const sph::CaseDescription     &sph,
                      const StagedParameters         &staged,
                      RunDirectory                   &run,
                      MPI_Comm                        communicator,
                      const fem::AirBubbleParameters &bubbles      = {},
                      const fem::BubbleFieldSettings &bubble_field = {});
} // namespace seepfail::coupling

#endif
