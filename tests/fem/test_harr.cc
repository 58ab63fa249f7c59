// Harr (1962), Groundwater and Seepage, ch. 5: a sheet pile of penetration D
// in a semi-infinite homogeneous layer with head loss dH has the exit
// gradient i(x) = dH / (pi sqrt(x^2 + D^2)) along the downstream surface
// (x measured from the pile).  Checked within 2 % for 0.5 D <= x <= 3 D.
#include "fem_test_utils.h"

#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_output.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace seepfail::fem;

namespace
{
  // D = 1 m, dH = 1 m; box 40 D wide and 20 D deep stands in for the
  // semi-infinite layer.
  const char *harr_case = R"(
    subsection Mesh
      set Source = box with sheet pile
      set Lower corner = -20, -20
      set Upper corner = 20, 0
      set Subdivisions = 80, 40
      set Sheet pile x = 0
      set Sheet pile penetration = 1
      set Global refinements = 1
      set Degree = 2
    end
    subsection Soil 1
      set Physical groups = domain
      set Saturated conductivity = 1e-4
      set Specific storage = 0
    end
    subsection Boundary 1
      set Physical groups = upstream surface
      set Type = total head
      set Hydrograph = 0:1
    end
    subsection Boundary 2
      set Physical groups = downstream surface
      set Type = total head
      set Hydrograph = 0:0
    end
    subsection Time
      set Mode = steady
      set Initial time step = 1e10
      set Maximum time step = 1e10
      set Initial water table = 2
    end
  )";
} // namespace

TEST(Harr1962SheetPile, ExitGradientMatchesClosedFormWithinTwoPercent)
{
  const auto         p = test_support::parse_case(harr_case);
  RichardsProblem<2> problem(p, MPI_COMM_SELF);
  problem.setup();
  problem.run([] {});
  seepfail::RunDirectory run(test_support::scratch("harr"),
                             "harr",
                             "test",
                             false);
  SeepageOutput<2>       out(problem, run);
  const auto             rows = out.exit_gradient("downstream surface");
  ASSERT_FALSE(rows.empty());
  double worst = 0;
  for (const auto &r : rows)
    if (r[0] >= 0.5 && r[0] <= 3.0)
      {
        const double exact = 1.0 / (M_PI * std::sqrt(r[0] * r[0] + 1.0));
        worst              = std::max(worst, std::abs(r[2] - exact) / exact);
      }
  std::cout << "Harr exit gradient: max relative error " << worst
            << " for 0.5 <= x/D <= 3\n";
  EXPECT_LT(worst, 0.02);
}
