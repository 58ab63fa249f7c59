#include <seepfail/fem/dissolved_air.h>
#include <seepfail/fem/holding_test.h>

#include <seepfail/common/interrupt.h>

#include <cmath>
#include <stdexcept>

namespace seepfail::fem
{
  namespace
  {
    /** The seepage state of the layers of the square at gradient @p i. */
    std::vector<AirBubbleCell>
    layer_states(const SheetPileGround &g,
                 const AirBubbleModel  &model,
                 const double           n0,
                 const double           i,
                 const double           gamma_w)
    {
      const double               D  = g.penetration;
      const double               dz = D / g.n_layers;
      std::vector<AirBubbleCell> cells(g.n_layers);
      double                     sigma_above = 0; // at the top of the layer
      for (unsigned int k = 0; k < g.n_layers; ++k)
        {
          AirBubbleCell &c   = cells[k];
          c.volume           = D * dz; // per metre of width
          c.depth            = (k + 0.5) * dz;
          c.porosity         = n0;
          c.relative_density = g.relative_density;
          c.upward_gradient  = i;
          // Upward seepage: excess pore pressure grows with depth like i z.
          c.water_pressure =
            gamma_w * (g.downstream_water_depth + c.depth * (1.0 + i));
          // 1D effective stress: submerged weight less seepage force,
          // gamma_w (i_cr - i) per metre, with each layer's own i_cr.
          const double unit = gamma_w * (model.critical_gradient(k, n0) - i);
          c.vertical_effective_stress = sigma_above + 0.5 * dz * unit;
          sigma_above += dz * unit;
        }
      return cells;
    }
  } // namespace

  HoldingTestResult
  run_holding_test(const SheetPileGround     &g,
                   const AirBubbleParameters &bubbles,
                   const double               head,
                   const double               duration_s,
                   const double               output_interval_s)
  {
    if (!(head > 0) || !(g.critical_head > 0) || !(g.penetration > 0))
      throw std::invalid_argument(
        "holding test: head, critical head and penetration must be positive");
    const double e0  = g.void_ratio();
    const double n0  = e0 / (1.0 + e0);
    const double D   = g.penetration;
    const double W   = 0.5 * D;
    const double L0  = 2.0 * D + M_PI * W; // P1 4.5
    const double L_d = g.loosened_depth_fraction * D;
    const double gamma_w =
      dissolved_air::water_density(bubbles.temperature_C) * 9.80665;
    const double   i_cr0 = (bubbles.specific_gravity - 1.0) / (1.0 + e0);
    AirBubbleModel model(bubbles, g.n_layers);

    HoldingTestResult result;
    result.fs_critical = i_cr0 * L0 / g.critical_head;

    const double dz = D / g.n_layers;
    double       L  = L0;
    for (double t = 0;; t += output_interval_s)
      {
        if (interrupt_requested())
          throw Interrupted(
            "in the holding test at t = " + std::to_string(t / 3600.0) + " h");
        // State at time t.
        double air = 0, e_sum = 0;
        for (unsigned int k = 0; k < g.n_layers; ++k)
          {
            air += model.air_content(k) * D * dz;
            e_sum += model.void_ratio(k, n0);
          }
        const double e_mean = e_sum / g.n_layers;
        const double i_cr   = (bubbles.specific_gravity - 1.0) / (1.0 + e_mean);
        const double heave  = air / D; // gas volume lifts the square
        // Escaped gas at 1 atm per unit plan area of the square.
        const double v_escaped = model.escaped() * dissolved_air::gas_constant *
                                 dissolved_air::kelvin(bubbles.temperature_C) /
                                 dissolved_air::atmosphere / D;
        L =
          L0 + heave - L_d * (1.0 - std::exp(-v_escaped / g.loosening_volume));
        const double i  = head / L;
        const double fs = i_cr / i;
        result.history.push_back(
          {t / 3600.0, air, e_mean, i_cr, i, fs, L, heave});
        if (fs <= result.fs_critical)
          {
            result.failed         = true;
            result.failure_time_h = t / 3600.0;
            break;
          }
        if (t >= duration_s)
          break;
        model.advance(output_interval_s,
                      layer_states(g, model, n0, i, gamma_w));
      }
    const auto &last = result.history.back();
    result.reraise_ratio =
      last.i_cr * last.seepage_length / result.fs_critical / g.critical_head;
    const auto cells = layer_states(g, model, n0, last.i, gamma_w);
    result.generated = model.generated();
    result.escaped   = model.escaped();
    result.stored    = model.stored(cells);
    return result;
  }

  std::vector<SeedHoldingCase>
  seed_holding_cases()
  {
    // P1 Table 2.1.2 (Sakai 2009): case, density, Delta H, DO, failure,
    // holding time up to failure.
    return {{"L-1", false, 0.120, "supersaturation", false, 0},
            {"L-2", false, 0.120, "saturated", true, 38},
            {"L-3", false, 0.120, "unsaturated", true, 94},
            {"L-4", false, 0.100, "unsaturated", false, 0},
            {"D-1", true, 0.170, "supersaturation", true, 95},
            {"D-2", true, 0.170, "saturated", true, 114},
            {"D-3", true, 0.170, "unsaturated", true, 18},
            {"D-4", true, 0.140, "supersaturation", false, 0}};
  }

  double
  iss_of_do_state(const std::string &do_state)
  {
    if (do_state == "supersaturation")
      return 8.0;
    if (do_state == "saturated")
      return 0.0;
    if (do_state == "unsaturated")
      return -8.0;
    throw std::invalid_argument("unknown DO state '" + do_state +
                                "'; allowed: supersaturation, saturated, "
                                "unsaturated");
  }

  HoldingTestResult
  run_seed_holding_case(const SeedHoldingCase &c,
                        AirBubbleParameters    bubbles,
                        const double           duration_s)
  {
    SheetPileGround g;
    g.relative_density  = c.dense ? 0.81 : 0.14;
    g.critical_head     = c.dense ? 0.194 : 0.142;
    bubbles.iss_percent = iss_of_do_state(c.do_state);
    return run_holding_test(g, bubbles, c.head, duration_s);
  }
} // namespace seepfail::fem
