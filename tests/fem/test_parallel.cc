// Serial vs mpirun -np 2: the same transient case with a rainfall ponding
// switch and a reservoir/seepage face gives the same heads to solver
// tolerance on one and on two ranks.
#include "fem_test_utils.h"

#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace seepfail::fem;

namespace
{
  const std::string recharge_case = R"(
    subsection Mesh
      set Upper corner = 3, 2
      set Subdivisions = 15, 10
    end
)" + test_support::recharge_soil_and_boundaries +
                                    R"(
    subsection Time
      set Mode = transient
      set End time = 600
      set Initial time step = 300
      set Maximum time step = 600
      set Initial water table = 0.65
    end
    subsection Nonlinear solver
      set Tolerance = 1e-10
    end
    subsection Linear solver
      set Tolerance = 1e-13
    end
  )";
} // namespace

TEST(ParallelRichards, TwoRanksGiveTheSerialHeads)
{
  const auto         p = test_support::parse_case(recharge_case);
  RichardsProblem<2> parallel(p, MPI_COMM_WORLD);
  parallel.setup();
  parallel.run([] {});
  RichardsProblem<2> serial(p, MPI_COMM_SELF);
  serial.setup();
  serial.run([] {});
  EXPECT_EQ(parallel.n_steps, serial.n_steps);
  double worst = 0;
  for (double x : {0.05, 0.7, 1.5, 2.2, 2.95})
    for (double z : {0.1, 0.6, 1.2, 1.9})
      {
        double               a = 0, b = 0;
        dealii::Tensor<1, 2> g;
        ASSERT_TRUE(parallel.evaluate(dealii::Point<2>(x, z), a, g));
        ASSERT_TRUE(serial.evaluate(dealii::Point<2>(x, z), b, g));
        worst = std::max(worst, std::abs(a - b));
      }
  std::cout << "serial vs 2 ranks: max |psi difference| = " << worst << " m\n";
  EXPECT_LT(worst, 1e-7);
  for (std::size_t b = 0; b < serial.boundary_inflow().size(); ++b)
    EXPECT_NEAR(parallel.boundary_inflow()[b],
                serial.boundary_inflow()[b],
                1e-9 * (1 + std::abs(serial.boundary_inflow()[b])));
}
