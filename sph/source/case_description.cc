// Placeholder of the SPH entry point: replaced by the SPH solver.
#include <seepfail/sph/case_description.h>

#include <stdexcept>

namespace seepfail::sph
{
  void
  run_case(const CaseDescription &, RunDirectory &)
  {
    throw std::runtime_error("the SPH solver is not built yet");
  }
} // namespace seepfail::sph
