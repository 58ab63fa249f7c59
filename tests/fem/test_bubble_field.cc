// The air-bubble model on the FEM cells (bubble_field.h), run on the seed's
// holding test L-2 (apps/cases/fem_holding_bubbles_L-2.prm: loose Toyoura
// sand, D = 50 mm, dH = 120 mm held; P1 Table 2.1.2).
#include "bubble_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace seepfail::fem;

using namespace seepfail::fem::test_support;

// DESIGN.md §6 / issue: with no dissolved excess air (I_ss = 0, water
// saturated at 1 atm) and no agitation, the bubble pressure (pore pressure
// + Young-Laplace) exceeds the dissolved-gas tension everywhere below the
// water table, so no gas comes out: no bubbles, and FS constant once the
// head is held.
TEST(BubbleField, NoExcessAirAndNoAgitationGivesNoBubblesAndConstantFS)
{
  auto c                       = read_holding_case();
  c.bubbles.iss_percent        = 0;
  c.bubbles.agitation_pressure = 0;
  c.fem.time.end_time          = 10 * 3600.0;
  const BubbleRun r            = run_bubble_case(c, MPI_COMM_SELF, "none");
  EXPECT_EQ(r.max_air, 0.0);
  EXPECT_EQ(r.gas[0], 0.0);
  ASSERT_GE(r.square.size(), 5u);
  // after the 600 s ramp the head is held: FS must not move
  double fs_held = -1;
  for (std::size_t k = 0; k < r.square.size(); ++k)
    if (r.time[k] >= 3600)
      {
        ASSERT_TRUE(r.square[k].found);
        EXPECT_EQ(r.square[k].air_volume, 0.0);
        if (fs_held < 0)
          fs_held = r.square[k].safety_factor;
        EXPECT_NEAR(r.square[k].safety_factor, fs_held, 1e-9 * fs_held);
      }
  // i_cr of the loose ground, (G_s - 1)/(1 + e), e = 0.97 - 0.14 x 0.37
  // (P1 eq. 2.5.1, DESIGN.md)
  EXPECT_NEAR(r.square.back().i_cr, 1.65 / (1 + 0.97 - 0.14 * 0.37), 1e-9);
}

// Air mass balance of the bubble field over the FEM cells: generated (net
// of dissolution) = stored + escaped, to 1e-6 relative (issue check).  The
// L-2 case (DO saturated, agitation by the upward flow) makes gas, part of
// which escapes near the surface.
TEST(BubbleField, GasBalanceClosesToOneInAMillion)
{
  auto c              = read_holding_case();
  c.fem.time.end_time = 12 * 3600.0;
  const BubbleRun r   = run_bubble_case(c, MPI_COMM_SELF, "balance");
  ASSERT_GT(r.gas[0], 0);
  EXPECT_GT(r.gas[2], 0) << "some gas escapes at the surface (P1 5.2)";
  EXPECT_LT(std::abs(r.gas[0] - r.gas[1] - r.gas[2]) / r.gas[0], 1e-6);
  // What a staged hand-off reads (BubbleField::gas_by_cell): the cells' air
  // contents add up to the square's gas volume, and the bubbles' gas
  // pressure exceeds the water's by 2 S_t / R_b (Young-Laplace, P1 eq.
  // 5.1.1): positive, and at most that of the nucleus, R_b >= r_v = 0.5 x
  // 0.25 D50 = 0.025 mm, S_t = 0.0728 N/m at 20 degC: 5.8 kPa.
  ASSERT_GT(r.square.back().air_volume, 0);
  EXPECT_NEAR(r.square_air_from_cells,
              r.square.back().air_volume,
              1e-12 * r.square.back().air_volume);
  EXPECT_GT(r.min_excess, 0);
  EXPECT_LE(r.max_excess, 2 * 0.0728 / (0.5 * 0.25 * 0.2e-3) * 1.01);
  std::cout << "Young-Laplace excess of the cells with gas: " << r.min_excess
            << " - " << r.max_excess << " Pa\n";
  // A base conductivity factor (the staged map-back's Kozeny-Carman)
  // multiplies the bubbles' S_w^3.
  EXPECT_LT(r.base_factor_error, 1e-12);
}

// The seed's mechanism (P1 2.5, 4.1, 6.1): bubbles gather in the square
// downstream of the pile, its void ratio rises and i_cr falls, the
// trapped air lowers the permeability there (S_w^3) so the gradient
// rises, and FS = i_cr / i falls over the hours of holding.
TEST(BubbleField, BubblesRaiseTheVoidRatioAndLowerFSOverTime)
{
  auto c               = read_holding_case();
  c.fem.time.end_time  = 24 * 3600.0;
  const BubbleRun with = run_bubble_case(c, MPI_COMM_SELF, "feedback");
  c.settings.permeability_feedback = false;
  const BubbleRun without = run_bubble_case(c, MPI_COMM_SELF, "nofeedback");
  ASSERT_GE(with.square.size(), 20u);
  const auto &first = with.square[1]; // 1 h: head held
  const auto &last  = with.square.back();
  EXPECT_GT(last.air_volume, 0);
  EXPECT_GT(last.void_ratio, first.void_ratio);
  EXPECT_LT(last.i_cr, first.i_cr);
  EXPECT_GT(last.heave, 0);
  EXPECT_GT(last.i, first.i) << "trapped air lowers k, the gradient rises";
  EXPECT_LT(last.safety_factor, first.safety_factor);
  // FS falls monotonically while the head is held
  for (std::size_t k = 2; k < with.square.size(); ++k)
    EXPECT_LE(with.square[k].safety_factor,
              with.square[k - 1].safety_factor * (1 + 1e-12));
  // without the permeability feedback the gradient stays where the flow
  // field put it, so FS falls less
  EXPECT_GT(without.square.back().safety_factor, last.safety_factor);
  EXPECT_NEAR(without.square.back().i,
              without.square[1].i,
              1e-6 * without.square[1].i);
  std::cout << "L-2 on the FEM, 24 h: square e " << first.void_ratio << " -> "
            << last.void_ratio << ", i_cr " << first.i_cr << " -> " << last.i_cr
            << ", i " << first.i << " -> " << last.i << ", FS "
            << first.safety_factor << " -> " << last.safety_factor
            << " (without k feedback " << without.square.back().safety_factor
            << ")\n";
}
