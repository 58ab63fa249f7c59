// The bubble field on two ranks equals the serial one: each rank advances
// the gas of its own cells, the square and the gas balance are summed over
// the ranks (mpirun -np 2).
#include "bubble_case.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace seepfail::fem::test_support;

TEST(ParallelBubbleField, TwoRanksGiveTheSerialGasAndSquare)
{
  auto c                        = read_holding_case();
  c.fem.time.end_time           = 6 * 3600.0;
  c.fem.solver.tolerance        = 1e-10;
  c.fem.solver.linear_tolerance = 1e-13;
  const BubbleRun parallel = run_bubble_case(c, MPI_COMM_WORLD, "parallel");
  const BubbleRun serial   = run_bubble_case(c, MPI_COMM_SELF, "serial");
  ASSERT_GT(serial.gas[0], 0);
  for (unsigned int k = 0; k < 3; ++k)
    EXPECT_NEAR(parallel.gas[k], serial.gas[k], 1e-6 * serial.gas[0]);
  ASSERT_EQ(parallel.square.size(), serial.square.size());
  const auto &p = parallel.square.back(), &s = serial.square.back();
  EXPECT_NEAR(p.air_volume, s.air_volume, 1e-6 * s.air_volume);
  EXPECT_NEAR(p.safety_factor, s.safety_factor, 1e-8 * s.safety_factor);
}
