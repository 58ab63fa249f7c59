// The soil phase of the case file (subsection SPH/Soil, P3 2.4-2.5).
#include "sph_soil_parameters.h"

#include <seepfail/sph/permeability.h>
#include <seepfail/sph/soil_model.h>

#include <sstream>
#include <stdexcept>

namespace seepfail::coupling
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;

  /** The soil phase's entries (P3 2.4, the seed's defaults). */
  void
  declare_soil(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Specific gravity",
                      "2.65",
                      Double(1.0, 10.0),
                      "Grain specific gravity G_s; the grain density is "
                      "G_s times the water density [-] (Toyoura sand "
                      "2.65).");
    prm.declare_entry("Porosity from",
                      "porosity",
                      Selection("porosity|relative density"),
                      "Initial porosity n0: the entry 'Porosity', or from "
                      "'Relative density' with e = e_max - D_r (e_max - "
                      "e_min), n0 = e / (1 + e).");
    prm.declare_entry("Porosity",
                      "0.4",
                      Double(0.0, 1.0),
                      "Initial porosity n0 (P3 2.4: 0.4) [-], in (0, 1).");
    prm.declare_entry("Relative density",
                      "0.5",
                      Double(0.0, 1.0),
                      "Relative density D_r [-] (used with 'Porosity from "
                      "= relative density').");
    prm.declare_entry("Maximum void ratio",
                      "0.97",
                      Double(0.0),
                      "e_max [-] (Toyoura sand 0.97).");
    prm.declare_entry("Minimum void ratio",
                      "0.60",
                      Double(0.0),
                      "e_min [-] (Toyoura sand 0.60), below e_max.");
    prm.declare_entry("Hydraulic conductivity",
                      "8.5e-5",
                      Double(0.0),
                      "Hydraulic conductivity k of the mixture-theory "
                      "drag f = n^2 rho_w g / k (v_s - v_w) (P3 eqs. "
                      "2.5.1-2.5.2) [m/s], positive (Toyoura sand 8.5e-5 "
                      "m/s = 8.5e-3 cm/s).");
    prm.declare_entry("Permeability model",
                      "constant",
                      Selection("constant|kozeny carman|seed water content"),
                      "How k follows the particle's state: 'constant'; "
                      "'kozeny carman', k = k_ref (n^3/(1-n)^2) / "
                      "(n_ref^3/(1-n_ref)^2) with k_ref the 'Hydraulic "
                      "conductivity' at 'Permeability reference porosity' "
                      "(Kozeny 1927, Carman 1939); 'seed water content', "
                      "k(theta) of P3 eq. 2.8.2 for the seed's sand "
                      "(1e-5 to 1e-2 cm/s), theta the water layer's "
                      "volume fraction at the particle.");
    prm.declare_entry("Permeability reference porosity",
                      "0",
                      Double(0.0, 1.0),
                      "n_ref of the Kozeny-Carman law [-], in (0, 1); 0: "
                      "the initial porosity n0.");
    prm.declare_entry("Suction",
                      "false",
                      Bool(),
                      "Capillary suction of the seed (P3 2.8): the pore "
                      "water at the edge of the wetted zone is at the "
                      "capillary pressure -rho_w g h_c, h_c = 0.38 / (D50 "
                      "sqrt(e)) cm with D50 in cm (P3 eq. 2.8.1), so that "
                      "water rises toward h_c above its free-water level "
                      "at Darcy's rate (Terzaghi 1943).  false: the water's "
                      "surface in the soil is at zero pressure.");
    prm.declare_entry("Mean grain size D50",
                      "0.2e-3",
                      Double(0.0),
                      "Mean grain size D = D50 of the capillary height "
                      "(P3 2.8: 0.2 mm) [m], in (0, 0.1] (metres: 0.2 mm "
                      "is 0.2e-3).");
    prm.declare_entry("Young's modulus",
                      "150e6",
                      Double(0.0),
                      "E0, Young's modulus at the reference pressure, E = "
                      "E0 (p/p0)^m (P3 eq. 2.4.4) [Pa], positive.");
    prm.declare_entry("Reference pressure",
                      "100e3",
                      Double(0.0),
                      "p0 of the stiffness law [Pa], positive.");
    prm.declare_entry("Stiffness exponent",
                      "0.5",
                      Double(0.0, 1.0),
                      "m of the stiffness law E = E0 (p/p0)^m [-].");
    prm.declare_entry("Minimum stiffness pressure",
                      "1e3",
                      Double(0.0),
                      "Mean effective pressure below which the stiffness "
                      "law is not lowered further [Pa], positive.");
    prm.declare_entry("Poisson's ratio",
                      "0.3",
                      Double(0.0, 0.5),
                      "nu (P3 2.4: 0.3) [-], below 0.5.");
    prm.declare_entry("Friction coefficient",
                      "0.5",
                      Double(0.0),
                      "tan(phi) of the Mohr-Coulomb strength tau_f = "
                      "sigma'_n tan(phi), zero cohesion (P3 2.4: 0.5) [-], "
                      "positive.");
    prm.declare_entry("Yield surface matching",
                      "plane strain",
                      Selection("plane strain|triaxial compression|"
                                "seed literal"),
                      "How the Drucker-Prager cone is fitted to "
                      "Mohr-Coulomb: 'plane strain' (alpha = sin phi, "
                      "Davis 1968), 'triaxial compression', or 'seed "
                      "literal' (alpha = tan phi).");
  }

  namespace
  {
    [[noreturn]] void
    bad_soil(const std::string &entry,
             const double       value,
             const std::string &why)
    {
      std::ostringstream v;
      v << value;
      throw std::runtime_error("SPH entry 'Soil/" + entry + "' = '" + v.str() +
                               "': " + why);
    }

  } // namespace

  sph::PhaseProperties
  parse_soil(dealii::ParameterHandler &prm, const double rho_water)
  {
    sph::PhaseProperties p;
    p.name      = "soil";
    p.model     = sph::PhaseModel::soil;
    p.viscosity = 0.0;
    p.rho0      = prm.get_double("Specific gravity") * rho_water;
    if (prm.get("Porosity from") == "relative density")
      {
        const double e_max = prm.get_double("Maximum void ratio");
        const double e_min = prm.get_double("Minimum void ratio");
        const double D_r   = prm.get_double("Relative density");
        if (!(e_min < e_max))
          bad_soil("Minimum void ratio",
                   e_min,
                   "must lie below 'Maximum void ratio' = " +
                     std::to_string(e_max));
        const double e = e_max - D_r * (e_max - e_min);
        p.porosity     = e / (1.0 + e);
      }
    else
      p.porosity = prm.get_double("Porosity");
    if (!(p.porosity > 0 && p.porosity < 1))
      bad_soil("Porosity", p.porosity, "must lie in (0, 1)");
    p.permeability = prm.get_double("Hydraulic conductivity");
    if (!(p.permeability > 0))
      bad_soil("Hydraulic conductivity",
               p.permeability,
               "must be positive [m/s]");
    p.permeability_model =
      sph::permeability_model_from_string(prm.get("Permeability model"));
    p.permeability_porosity = prm.get_double("Permeability reference porosity");
    if (!(p.permeability_porosity < 1))
      bad_soil("Permeability reference porosity",
               p.permeability_porosity,
               "must lie in (0, 1), or 0 for the initial porosity");
    if (p.permeability_porosity <= 0)
      p.permeability_porosity = -1.0; // the initial porosity
    p.suction    = prm.get_bool("Suction");
    p.grain_size = prm.get_double("Mean grain size D50");
    if (!(p.grain_size > 0 && p.grain_size <= 0.1))
      bad_soil("Mean grain size D50",
               p.grain_size,
               "must lie in (0, 0.1] [m] (0.2 mm is 0.2e-3)");
    auto &s           = p.soil;
    s.E0              = prm.get_double("Young's modulus");
    s.p0              = prm.get_double("Reference pressure");
    s.m               = prm.get_double("Stiffness exponent");
    s.p_min_stiffness = prm.get_double("Minimum stiffness pressure");
    s.nu              = prm.get_double("Poisson's ratio");
    s.tan_phi         = prm.get_double("Friction coefficient");
    s.matching =
      sph::yield_matching_from_string(prm.get("Yield surface matching"));
    if (!(s.E0 > 0))
      bad_soil("Young's modulus", s.E0, "must be positive [Pa]");
    if (!(s.p0 > 0))
      bad_soil("Reference pressure", s.p0, "must be positive [Pa]");
    if (!(s.p_min_stiffness > 0))
      bad_soil("Minimum stiffness pressure",
               s.p_min_stiffness,
               "must be positive [Pa]");
    if (!(s.nu < 0.5))
      bad_soil("Poisson's ratio", s.nu, "must lie in [0, 0.5)");
    if (!(s.tan_phi > 0))
      bad_soil("Friction coefficient", s.tan_phi, "must be positive");
    return p;
  }
} // namespace seepfail::coupling
