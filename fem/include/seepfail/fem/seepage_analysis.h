/**
 * @file seepage_analysis.h
 * @brief Entry points of the FEM seepage analysis used by the case file and
 *        the staged analysis (the contract between fem/ and coupling/).
 *
 * Case-file layout (everything inside `subsection FEM`):
 * @code
 * subsection FEM
 *   subsection Mesh          # Source = gmsh | box | box with sheet pile
 *   subsection Soil 1 .. Soil 8      # set Physical groups = sand, ...
 *   subsection Boundary 1 .. Boundary 12   # set Physical groups = left
 *   subsection Time          # Mode = steady | transient
 *   subsection Nonlinear solver
 *   subsection Linear solver
 *   subsection Adaptive refinement   # steady: Kelly estimator, p4est
 *   subsection Postprocessing
 * end
 * @endcode
 * A soil or boundary slot whose `Physical groups` is empty is unused.
 */
#ifndef SEEPFAIL_FEM_SEEPAGE_ANALYSIS_H
#define SEEPFAIL_FEM_SEEPAGE_ANALYSIS_H

#include <seepfail/common/run_directory.h>
#include <seepfail/fem/air_bubble_model.h>
#include <seepfail/fem/amg_krylov_solver.h>
#include <seepfail/fem/bubble_field_settings.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace seepfail::fem
{
  /** @brief Number of `Soil N` slots declared in the case file. */
  constexpr unsigned int max_soils = 8;
  /** @brief Number of `Boundary N` slots declared in the case file. */
  constexpr unsigned int max_boundaries = 12;

  /**
   * @brief A piecewise-linear time series (time [s], value) such as a
   *        hydrograph.  Two rows with the same time make a step; between
   *        rows the value is interpolated linearly, after the last row it is
   *        held.  value() is left-continuous at a step, so that a backward
   *        Euler step ending at the step time still sees the old level.
   */
  struct TimeSeries
  {
    std::vector<std::pair<double, double>> rows; ///< (t [s], value)

    /** @brief Parse "t1:v1, t2:v2, ..."; throws on bad syntax. */
    static TimeSeries
    parse(const std::string &text, const std::string &entry);
    /** @brief Value at time @p t (left limit at steps). */
    double
    value(double t) const;
    /** @brief Row times strictly after @p t (for time-step clipping). */
    double
    next_break_after(double t) const;
    /** @brief Whether times are non-decreasing. */
    bool
    is_sorted() const;
  };

  /** @brief One `Soil N` slot of the case file. */
  struct SoilParameters
  {
    std::vector<std::string> physical_groups;
    std::string              model = "van genuchten";
    std::vector<double>      saturated_conductivity; ///< 1..3 values [m/s]
    double                   anisotropy_angle_deg = 0;
    double                   theta_r              = 0.05;
    double                   theta_s              = -1; ///< -1: = porosity
    std::string              porosity_from        = "porosity";
    double                   porosity             = 0.4;
    double                   void_ratio           = 0.667;
    double                   e_max = 0.97, e_min = 0.60, relative_density = 0.5;
    double                   specific_storage = 1e-5; ///< [1/m]
    double                   specific_gravity = 2.65;
    double                   vg_alpha = 3.0, vg_n = 2.0, mualem_L = 0.5;
    double                   bc_air_entry = 0.1, bc_lambda = 2.0;
    std::vector<std::array<double, 3>> table; ///< ψ, θ, k_r

    /** @brief Porosity implied by the chosen source [-]. */
    double
    effective_porosity() const;
    /** @brief Void ratio implied by the chosen source [-]. */
    double
    effective_void_ratio() const;
  };

  /** @brief One `Boundary N` slot of the case file. */
  struct BoundaryParameters
  {
    std::vector<std::string> physical_groups;
    /** no flow | total head | reservoir | seepage face | flux | rainfall */
    std::string type = "no flow";
    TimeSeries  hydrograph;   ///< total head or reservoir level [m] vs t [s]
    TimeSeries  flux_history; ///< inflow flux [m/s] vs t [s]
  };

  /** @brief `subsection Mesh`. */
  struct MeshParameters
  {
    std::string               source = "box";
    std::filesystem::path     file;
    std::vector<double>       lower{0, 0, 0}, upper{1, 1, 1};
    std::vector<unsigned int> subdivisions{10, 10, 10};
    double                    pile_x = 0.5, pile_depth = 0.25;
    /** box: top faces with x < lower x + this form 'top strip' [m] (0:
     *  none) */
    double       top_strip          = 0;
    unsigned int global_refinements = 0;
    unsigned int degree             = 1;
    /** Physical names of the mesh (name → tag, cells and faces apart). */
    std::map<std::string, unsigned int> cell_groups, face_groups;
  };

  /** @brief `subsection Time`. */
  struct TimeParameters
  {
    std::string mode         = "steady";
    double      end_time     = 3600;
    double      initial_step = 1;
    double      min_step     = 1e-6;
    double      max_step     = 3600;
    double      growth       = 1.5;
    double      shrink       = 0.5;
    unsigned    easy_iters   = 4;
    double      output_every = 0; ///< 0: every step
    double      steady_tol   = 1e-8;
    std::string initial      = "hydrostatic";
    double      water_table  = 0;  ///< [m], for a hydrostatic start
    double      initial_psi  = -1; ///< [m], for a uniform start
  };

  /** @brief `subsection Nonlinear solver` and `Linear solver`. */
  struct SolverParameters
  {
    unsigned int max_iterations = 50;
    double       tolerance      = 1e-7; ///< max |Δψ| [m]
    double       relaxation     = 1.0;
    double       max_update     = 0; ///< clip of |Δψ| per iteration [m]
    double min_capacity = 1e-4; ///< floor of dθ/dψ in the Picard matrix [1/m]
    std::string  linear_solver         = "cg";
    double       linear_tolerance      = 1e-12;
    unsigned int linear_max_iterations = 1000;
    AMGSettings  amg; ///< BoomerAMG settings
    /** steady mode: "newton" (from the saturated solution, line search) or
     *  "pseudo time" (marching with growing steps) */
    std::string steady_method = "newton";
    /** transient mode: "picard" (modified Picard, Celia et al. 1990) or
     *  "newton" (exact Jacobian, line search) for each time step */
    std::string transient_method = "picard";
    /** largest relative tolerance of an inexact Newton solve [-] */
    double newton_forcing = 1e-2;
    /** most GMRES iterations of one Newton linear solve [-] */
    unsigned int newton_linear_iterations = 100;
  };

  /** @brief `subsection Postprocessing`. */
  struct PostprocessingParameters
  {
    bool                             vtu           = true;
    bool                             phreatic_line = true;
    bool                             boundary_flux = true;
    bool                             water_balance = true;
    std::vector<std::string>         fields;
    std::vector<std::vector<double>> point_probes;
    std::vector<std::vector<double>> line_probes; ///< x1..,x2..,n
    std::string                      exit_gradient_group;
    std::vector<double>              water_table_stations;
    bool                             prism          = false;
    double                           pile_x         = 0;
    double                           ground_level   = 0;
    double                           penetration    = 0.05;
    double                           tailwater_head = 0;
    double                           prism_side     = 1;
    double                           k0             = 0.5;
    double                           tan_phi        = 0.5;
  };

  /**
   * @brief `subsection Adaptive refinement` (adaptive_refinement.cc):
   *        steady mode, solve - estimate (Kelly) - refine - re-solve.
   */
  struct AdaptiveRefinementParameters
  {
    unsigned int cycles           = 0;   ///< refine-and-re-solve cycles
    unsigned int max_level        = 10;  ///< no cell finer than this level
    double       refine_fraction  = 0.3; ///< of the cells, largest error
    double       coarsen_fraction = 0;   ///< of the cells, smallest error

    /** @brief Declare the entries (inside `subsection FEM`). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /** @brief Read them (inside `subsection FEM`). */
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /**
   * @brief All parameters of an FEM seepage analysis, read from the case
   *        file's `subsection FEM`.
   */
  struct SeepageParameters
  {
    /** @brief Declare `subsection FEM` with every entry (with units). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * @brief Read the entries.
     * @param case_directory folder of the case file; relative paths (mesh,
     *        tables) are resolved against it.
     */
    void
    parse_parameters(dealii::ParameterHandler    &prm,
                     const std::filesystem::path &case_directory);

    /**
     * @brief Checks that need more than one entry or a file (the mesh exists
     *        and has the physical groups the case names, soils are
     *        consistent...).  Throws std::runtime_error with a message that
     *        names the entry and what is allowed.  No computation.
     */
    void
    validate() const;

    /** @brief Spatial dimension of the analysis (2 or 3). */
    unsigned int dim = 2;

    MeshParameters                  mesh;
    std::vector<SoilParameters>     soils;      ///< used slots only
    std::vector<BoundaryParameters> boundaries; ///< used slots only
    TimeParameters                  time;
    SolverParameters                solver;
    AdaptiveRefinementParameters    refinement;
    PostprocessingParameters        post;
  };

  /**
   * @brief Physical names of a Gmsh file (version 2 or 4, ASCII), as
   *        (dimension, tag, name) rows of its `$PhysicalNames` section.
   */
  std::vector<std::tuple<int, int, std::string>>
  read_physical_names(const std::filesystem::path &msh_file);

  /**
   * @brief Run the FEM seepage analysis described by @p parameters, writing
   *        results into @p run and key results into its summary.
   */
  void
  run_seepage_analysis(const SeepageParameters &parameters,
                       RunDirectory            &run,
                       MPI_Comm                 communicator);

  /**
   * @brief The same with the air-bubble model on the cells
   *        (bubble_field.h) when @p settings.enabled: the gas advances after
   *        every accepted step, the VTU gets the air-volume field and
   *        bubbles.csv the D x D square over time.
   */
  void
  run_seepage_analysis(const SeepageParameters   &parameters,
                       const AirBubbleParameters &bubbles,
                       const BubbleFieldSettings &settings,
                       RunDirectory              &run,
                       MPI_Comm                   communicator);
} // namespace seepfail::fem

#endif
