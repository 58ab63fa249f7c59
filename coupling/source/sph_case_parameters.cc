// Placeholder: the SPH subsections, replaced by the SPH solver's full set.
#include <seepfail/coupling/sph_case_parameters.h>

namespace seepfail::coupling
{
  void
  declare_sph_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("SPH");
    prm.declare_entry("End time",
                      "1.0",
                      dealii::Patterns::Double(0.0),
                      "Simulated end time of a standalone SPH run [s].");
    prm.leave_subsection();
  }

  sph::CaseDescription
  parse_sph_parameters(dealii::ParameterHandler &prm,
                       const std::filesystem::path &)
  {
    sph::CaseDescription d;
    prm.enter_subsection("SPH");
    d.end_time = prm.get_double("End time");
    prm.leave_subsection();
    return d;
  }
} // namespace seepfail::coupling
