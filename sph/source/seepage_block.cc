// The saturated soil block with steady upward seepage (seepage_block.h).
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/seepage_block.h>

#include <cmath>

namespace seepfail::sph
{
  SeepageBlock
  upward_seepage_block(const SeepageBlockOptions &o,
                       const PhaseProperties     &water,
                       const PhaseProperties     &soil)
  {
    const double    g = 9.81, rho_w = water.rho0;
    CaseDescription c;
    c.dp              = o.dp;
    c.gravity         = {0, -g, 0};
    c.phases          = {water, soil};
    const double n0   = soil.porosity;
    const double i_cr = (1 - n0) * (soil.rho0 / rho_w - 1);
    const double i    = o.i_over_icr * i_cr;
    const double t    = c.wall_layers * c.dp + 1e-9;
    const double top  = o.H + o.Hw;
    c.domain          = Box{{0, 0, 0}, {o.L, top + 0.05, 0}};
    c.wall_boxes      = {Box{{-t, -t, 0}, {0, top + t, 0}},
                         Box{{o.L, -t, 0}, {o.L + t, top + t, 0}}};
    // Bottom: the soil's pressure field continued below the soil (density
    // (1 + i) rho_w about the soil surface, set below); top: free water.
    PressureBoundaryDescription bottom;
    bottom.box             = Box{{0, -t, 0}, {o.L, 0, 0}};
    bottom.reference_level = o.H;
    bottom.pressures       = {rho_w * g * o.Hw};
    bottom.porosity        = n0;
    // Both ways: a heaving column draws water in fast, and the surges of
    // a heave push some back (at 1.2 i_cr an inflow-only layer packed, 70
    // particles against 30, and stopped the run).
    bottom.outflow = true;
    PressureBoundaryDescription upper;
    upper.box             = Box{{0, top, 0}, {o.L, top + t, 0}};
    upper.reference_level = top;
    upper.pressures       = {0.0};
    // An outlet buffer: the layer lies inside the domain (which extends
    // above it), so it names its face's direction; without it the layer was
    // closed, the water that the seepage carries up was held under it, and
    // its head rose (1.3 dp above hydrostatic in 0.3 s at 1.05 i_cr, enough
    // to bring the gradient across the soil back to i_cr).
    upper.inflow_direction = {0, -1, 0};
    upper.outflow          = true;
    c.pressure_boundaries  = {bottom, upper};
    FillRegion w;
    w.phase = water.name;
    w.box   = Box{{0, 0, 0}, {o.L, top, 0}};
    FillRegion s;
    s.phase                               = soil.name;
    s.box                                 = Box{{0, 0, 0}, {o.L, o.H, 0}};
    c.fills                               = {w, s};
    c.numerics.av_alpha                   = o.av_alpha;
    c.numerics.wall_condition             = "free slip";
    c.numerics.hydrostatic_initialisation = false; // steady field below
    SeepageBlock b{solver_parameters<2>(c),
                   c.phases,
                   build_particles<2>(c),
                   i_cr};
    b.prm.pressure_boundaries[0].density = (1.0 + i) * rho_w;
    const auto steady_p                  = [&](const double y) {
      return rho_w * g * (top - y) + (y < o.H ? i * rho_w * g * (o.H - y) : 0);
    };
    const double gamma_ = (1 - n0) * (soil.rho0 - rho_w) * g;
    const double K0     = 1.0 - std::sin(std::atan(soil.soil.tan_phi));
    auto        &ps     = b.particles;
    for (std::size_t a = 0; a < ps.size(); ++a)
      {
        if (ps.kind[a] != ParticleKind::fluid)
          continue;
        const double y = ps.x[a][1];
        if (ps.phase[a] == 0)
          ps.rho[a] = ps.porosity[a] * water.density(steady_p(y), 0.0);
        else
          {
            const double sv =
              std::max(0.0, (gamma_ - i * rho_w * g) * (o.H - y));
            ps.stress[a]       = -K0 * sv * Tensor3::Identity();
            ps.stress[a](1, 1) = -sv;
          }
      }
    return b;
  }
} // namespace seepfail::sph
