// Placeholder of the FEM entry points: replaced by the Richards solver.
#include <seepfail/fem/seepage_analysis.h>

#include <stdexcept>

namespace seepfail::fem
{
  void
  SeepageParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry("Dimension",
                      "2",
                      dealii::Patterns::Integer(2, 3),
                      "Spatial dimension of the FEM analysis (2 = plane "
                      "strain cross-section, 3 = full 3D).");
    prm.leave_subsection();
  }

  void
  SeepageParameters::parse_parameters(dealii::ParameterHandler &prm,
                                      const std::filesystem::path &)
  {
    prm.enter_subsection("Mesh");
    dim = prm.get_integer("Dimension");
    prm.leave_subsection();
  }

  void
  SeepageParameters::validate() const
  {}

  void
  run_seepage_analysis(const SeepageParameters &, RunDirectory &, MPI_Comm)
  {
    throw std::runtime_error("the FEM seepage analysis is not built yet");
  }
} // namespace seepfail::fem
