#include <seepfail/common/csv.h>
#include <seepfail/fem/air_bubble_parameters.h>
#include <seepfail/fem/dissolved_air.h>

#include <cmath>
#include <stdexcept>

namespace seepfail::fem
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  void
  declare_air_bubble_parameters(dealii::ParameterHandler &prm)
  {
    const AirBubbleParameters d;
    prm.enter_subsection("Air bubbles");
    prm.declare_entry("Water temperature",
                      std::to_string(d.temperature_C),
                      Double(0.1, 39.9),
                      "Pore-water temperature [degC]; sets DO saturation "
                      "(seed P1 Eq. 2.2.1), surface tension and vapour "
                      "pressure.");
    prm.declare_entry(
      "DO input",
      "index of supersaturation",
      Selection("index of supersaturation|dissolved oxygen|DO state"),
      "How the inflow's dissolved oxygen is given: 'index of "
      "supersaturation' (entry I_ss), 'dissolved oxygen' (entry DO, mg/L, "
      "converted with P1 Eq. 2.2.2), or 'DO state' (the seed's words: "
      "supersaturation = +8 %, saturated = 0 %, unsaturated = -8 %).");
    prm.declare_entry("I_ss",
                      "0",
                      Double(-99, 199),
                      "Index of supersaturation of the inflow [%] (P1 Eq. "
                      "2.2.2); natural waters lie within -20 to +20 %.");
    prm.declare_entry("DO",
                      "9.09",
                      Double(0, 100),
                      "Dissolved oxygen of the inflow [mg/L], used when DO "
                      "input = dissolved oxygen.");
    prm.declare_entry("DO state",
                      "saturated",
                      Selection("supersaturation|saturated|unsaturated"),
                      "The seed's DO state (P1 Table 2.1.2), used when DO "
                      "input = DO state.");
    prm.declare_entry("D50",
                      std::to_string(d.d50),
                      Double(1e-6, 0.1),
                      "Mean grain size D50 [m] (Toyoura sand 0.2e-3).");
    prm.declare_entry("Void diameter fraction",
                      std::to_string(d.void_fraction_of_d50),
                      Double(0.01, 0.99),
                      "Void diameter over D50 [-] (Kamiya et al. 1996: "
                      "0.2-0.3): the nucleus radius of Young-Laplace.");
    prm.declare_entry("Bubbles per grain",
                      "1.5e-5",
                      Double(1e-12, 1),
                      "Bubble sites per soil grain [-]; sets bubble size for "
                      "a given air content (~2 mm before escape, P1 4.1).");
    prm.declare_entry("Transfer rate",
                      "4e-5",
                      Double(0),
                      "Gas-transfer rate constant kappa [1/s] (calibrated "
                      "on P1 Table 2.1.2).");
    prm.declare_entry("Density factor",
                      std::to_string(d.density_factor),
                      Double(0),
                      "c_rho [-]: transfer rate x (1 + c_rho D_r), faster in "
                      "denser ground (P1 3.3; calibrated).");
    prm.declare_entry("Agitation pressure",
                      "40000",
                      Double(0),
                      "Agitation tension P_a [Pa] at i_up = i_cr: seepage "
                      "through particle contacts brings gas out even from "
                      "undersaturated water (P1 3.3; calibrated).");
    prm.declare_entry("Escape time",
                      std::to_string(d.escape_time),
                      Double(1e-3),
                      "Venting time constant of escaping gas [s].");
    prm.declare_entry("Specific gravity",
                      std::to_string(d.specific_gravity),
                      Double(1.01, 10),
                      "Specific gravity of the grains G_s [-].");
    prm.declare_entry("Enabled",
                      "false",
                      Bool(),
                      "Analysis = fem: run the air-bubble model on the FEM "
                      "cells with the seepage solution (air-volume field in "
                      "the VTU, the D x D square of the Terzaghi-prism "
                      "entries in bubbles.csv).  The holding test always "
                      "uses it.");
    prm.declare_entry("Permeability feedback",
                      "true",
                      Bool(),
                      "Analysis = fem: multiply each cell's conductivity by "
                      "S_w^3 of its trapped air (Irmay 1954).");
    prm.declare_entry("Failure safety factor",
                      "1.0",
                      Double(0),
                      "Analysis = fem: the D x D square is reported failed "
                      "when its FS = i_cr / i falls to this value [-] (the "
                      "seed: i_cr / i near 1.0-1.1 at failure, P1 6.1).");
    prm.leave_subsection();
  }

  BubbleFieldSettings
  parse_bubble_field_settings(dealii::ParameterHandler &prm)
  {
    BubbleFieldSettings s;
    prm.enter_subsection("Air bubbles");
    s.enabled               = prm.get_bool("Enabled");
    s.permeability_feedback = prm.get_bool("Permeability feedback");
    s.failure_safety_factor = prm.get_double("Failure safety factor");
    prm.leave_subsection();
    return s;
  }

  AirBubbleParameters
  parse_air_bubble_parameters(dealii::ParameterHandler &prm)
  {
    AirBubbleParameters p;
    prm.enter_subsection("Air bubbles");
    p.temperature_C  = prm.get_double("Water temperature");
    const auto input = prm.get("DO input");
    if (input == "index of supersaturation")
      p.iss_percent = prm.get_double("I_ss");
    else if (input == "dissolved oxygen")
      p.iss_percent =
        dissolved_air::index_of_supersaturation(prm.get_double("DO"),
                                                dissolved_air::do_saturation(
                                                  p.temperature_C));
    else
      p.iss_percent = iss_of_do_state(prm.get("DO state"));
    p.d50                  = prm.get_double("D50");
    p.void_fraction_of_d50 = prm.get_double("Void diameter fraction");
    p.bubbles_per_grain    = prm.get_double("Bubbles per grain");
    p.transfer_rate        = prm.get_double("Transfer rate");
    p.density_factor       = prm.get_double("Density factor");
    p.agitation_pressure   = prm.get_double("Agitation pressure");
    p.escape_time          = prm.get_double("Escape time");
    p.specific_gravity     = prm.get_double("Specific gravity");
    prm.leave_subsection();
    p.check();
    return p;
  }

  void
  HoldingTestParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    const SheetPileGround g;
    prm.enter_subsection("Holding test");
    prm.declare_entry("Case name",
                      "",
                      dealii::Patterns::Anything(),
                      "Label of the case, e.g. L-2 (P1 Table 2.1.2).");
    prm.declare_entry("Held head",
                      "0.12",
                      Double(1e-6),
                      "Water-level difference held across the sheet pile "
                      "[m].");
    prm.declare_entry("Duration",
                      "114",
                      Double(0),
                      "Holding time [h] (the seed held up to 114 h).");
    prm.declare_entry("Output interval",
                      "900",
                      Double(1),
                      "Output and coupling interval [s] (the seed "
                      "photographed every 15 min).");
    prm.declare_entry("Observed failure",
                      "false",
                      Bool(),
                      "The seed's observation (for the report only).");
    prm.declare_entry("Observed failure time",
                      "0",
                      Double(0),
                      "The seed's holding time to failure [h] (report "
                      "only).");
    prm.enter_subsection("Ground");
    prm.declare_entry("Penetration depth",
                      "0.05",
                      Double(1e-4),
                      "Sheet-pile penetration D [m].");
    prm.declare_entry("Relative density",
                      "0.14",
                      Double(0, 1),
                      "Relative density D_r [-] (loose 0.14, dense 0.81).");
    prm.declare_entry("Maximum void ratio",
                      "0.97",
                      Double(0.01),
                      "e_max [-] (Toyoura sand 0.97).");
    prm.declare_entry("Minimum void ratio",
                      "0.60",
                      Double(0.01),
                      "e_min [-] (Toyoura sand 0.60).");
    prm.declare_entry("Critical head",
                      "0.142",
                      Double(1e-6),
                      "Critical head of the monotonic raising test [m] "
                      "(P1 Table 2.1.1: loose 0.142, dense 0.194); sets the "
                      "failure criterion FS_cr.");
    prm.declare_entry("Downstream water depth",
                      "0",
                      Double(0),
                      "Water depth above the downstream ground [m].");
    prm.declare_entry("Layers",
                      std::to_string(g.n_layers),
                      Integer(1, 1000),
                      "Layers of the D x D square [-].");
    prm.declare_entry("Loosened depth fraction",
                      std::to_string(g.loosened_depth_fraction),
                      Double(0, 2),
                      "Depth of the zone loosened by escaping gas over D "
                      "[-] (calibrated; the seed saw D/2 to D).");
    prm.declare_entry("Loosening volume",
                      "1e-3",
                      Double(1e-9),
                      "Escaped gas (at 1 atm) per unit plan area for 63 % "
                      "loosening [m] (calibrated).");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void
  HoldingTestParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Holding test");
    name                  = prm.get("Case name");
    head                  = prm.get_double("Held head");
    duration              = 3600.0 * prm.get_double("Duration");
    output_interval       = prm.get_double("Output interval");
    observed_failure      = prm.get_bool("Observed failure");
    observed_failure_time = prm.get_double("Observed failure time");
    prm.enter_subsection("Ground");
    ground.penetration             = prm.get_double("Penetration depth");
    ground.relative_density        = prm.get_double("Relative density");
    ground.e_max                   = prm.get_double("Maximum void ratio");
    ground.e_min                   = prm.get_double("Minimum void ratio");
    ground.critical_head           = prm.get_double("Critical head");
    ground.downstream_water_depth  = prm.get_double("Downstream water depth");
    ground.n_layers                = prm.get_integer("Layers");
    ground.loosened_depth_fraction = prm.get_double("Loosened depth fraction");
    ground.loosening_volume        = prm.get_double("Loosening volume");
    prm.leave_subsection();
    prm.leave_subsection();
    if (ground.e_min >= ground.e_max)
      throw std::invalid_argument(
        "Holding test/Ground: 'Minimum void ratio' must be below 'Maximum "
        "void ratio'");
  }

  void
  run_holding_test_case(const HoldingTestParameters &test,
                        const AirBubbleParameters   &bubbles,
                        RunDirectory                &run)
  {
    const auto r = run_holding_test(test.ground,
                                    bubbles,
                                    test.head,
                                    test.duration,
                                    test.output_interval);
    CsvTable   csv(run.file("holding_test.csv"),
                 {"time_h",
                    "air_volume_m3_per_m",
                    "void_ratio",
                    "i_cr",
                    "i",
                    "safety_factor",
                    "seepage_length_m",
                    "heave_m"},
                 {"holding test " + test.name +
                    ", FS_cr = " + std::to_string(r.fs_critical)});
    for (const auto &h : r.history)
      csv.add_row({h.time_h,
                   h.air_volume,
                   h.void_ratio,
                   h.i_cr,
                   h.i,
                   h.safety_factor,
                   h.seepage_length,
                   h.heave});
    if (run.is_writer())
      csv.flush();
    run.add_file("holding_test.csv",
                 "air volume, void ratio, i_cr, i, FS over time (P1 Fig. "
                 "6.1.1)");
    run.set_result("case", test.name);
    run.set_result("head_over_critical", test.head / test.ground.critical_head);
    run.set_result("iss_percent", bubbles.iss_percent);
    run.set_result("failed", r.failed);
    run.set_result("failure_time_h", r.failure_time_h);
    run.set_result("fs_initial", r.history.front().safety_factor);
    run.set_result("fs_critical", r.fs_critical);
    if (!r.failed)
      run.set_result("reraise_head_over_critical", r.reraise_ratio);
    run.set_result("seed_observed_failure", test.observed_failure);
    run.set_result("seed_observed_failure_time_h", test.observed_failure_time);
    run.set_result("gas_generated_mol_per_m", r.generated);
    run.set_result("gas_stored_mol_per_m", r.stored);
    run.set_result("gas_escaped_mol_per_m", r.escaped);
  }
} // namespace seepfail::fem
