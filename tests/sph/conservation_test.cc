// Mass and momentum conservation, bitwise restart, failure detection.
#include "sph_test_cases.h"

#include <seepfail/sph/drag.h>

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  /** Water square with an air disc in free space, no gravity, random
   *  velocities of zero mean: every force is a pair force. */
  CaseDescription
  free_blob()
  {
    CaseDescription c;
    c.dp                                  = 0.004;
    c.domain                              = Box{{0, 0, 0}, {0.3, 0.3, 0}};
    c.gravity                             = {0, 0, 0};
    c.phases                              = {water(20.0), air(300.0)};
    c.numerics.background_pressure        = 200.0;
    c.numerics.hydrostatic_initialisation = false;
    FillRegion w;
    w.box = Box{{0.1, 0.1, 0}, {0.2, 0.2, 0}};
    FillRegion a;
    a.phase                     = "air";
    a.shape                     = FillRegion::Shape::sphere;
    a.centre                    = {0.15, 0.15, 0};
    a.radius                    = 0.02;
    c.fills                     = {w, a};
    c.phases[0].cohesion        = 1e-6;
    c.phases[0].surface_tension = 0.0728; // the surface stress, pairwise
    c.numerics.xsph_epsilon     = 0.3;
    return c;
  }
} // namespace

// Pair forces are antisymmetric (P3 eqs. 2.3.14-2.3.19, 3.2.1, and the
// surface stress of surface_tension.cc), so in a box
// without gravity and walls the total momentum stays at its initial value to
// round-off; masses never change (Lagrangian particles, P3 2.3).
TEST(Conservation, MomentumToRoundOffAndMassExactPerPhaseWithoutWalls)
{
  const auto                       c  = free_blob();
  auto                             ps = build_particles<2>(c);
  std::mt19937                     rng(7);
  std::normal_distribution<double> u(0.0, 0.05);
  Vec<2>                           mean = Vec<2>::Zero();
  double                           mtot = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    {
      ps.v[i] = Vec<2>(u(rng), u(rng));
      mean += ps.m[i] * ps.v[i];
      mtot += ps.m[i];
    }
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.v[i] -= mean / mtot;
  Solver<2>  solver(solver_parameters<2>(c), c.phases, ps);
  const auto d0      = solver.diagnostics();
  double     p_scale = 0; // sum m |v|, the round-off reference
  for (std::size_t i = 0; i < ps.size(); ++i)
    p_scale += ps.m[i] * ps.v[i].norm();
  for (int k = 0; k < 300; ++k)
    solver.step();
  const auto   d1    = solver.diagnostics();
  const double drift = (d1.momentum - d0.momentum).norm() / p_scale;
  std::cout << "momentum drift / sum m|v| = " << drift << " after "
            << solver.n_steps() << " steps\n";
  EXPECT_LT(drift, 1e-12);
  ASSERT_EQ(d1.phase_mass.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    {
      EXPECT_EQ(d1.phase_mass[k], d0.phase_mass[k]);
      EXPECT_EQ(d1.phase_count[k], d0.phase_count[k]);
    }
}

namespace
{
  template <typename T>
  bool
  same_bits(const std::vector<T> &a, const std::vector<T> &b)
  {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
  }
} // namespace

// Issue 4: a checkpointed run continues to bitwise the same state as an
// uninterrupted run with the same thread count.
TEST(Checkpoint, RestartReachesBitwiseTheSameState)
{
  const auto c    = dam_break_2d(0.05715, 0.05715 / 16);
  const auto file = scratch_folder("restart") / "state.bin";
  Solver<2>  straight(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  for (int k = 0; k < 400; ++k)
    straight.step();

  {
    Solver<2> first(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    for (int k = 0; k < 150; ++k)
      first.step();
    first.save_checkpoint(file);
  }
  Solver<2> resumed(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  resumed.load_checkpoint(file);
  EXPECT_EQ(resumed.n_steps(), 150u);
  for (int k = 0; k < 250; ++k)
    resumed.step();

  const auto &a = straight.particles();
  const auto &b = resumed.particles();
  EXPECT_EQ(straight.time(), resumed.time());
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.v, b.v));
  EXPECT_TRUE(same_bits(a.rho, b.rho));
  EXPECT_TRUE(same_bits(a.p, b.p));
  EXPECT_TRUE(same_bits(a.id, b.id));
  EXPECT_GT(straight.diagnostics().max_speed, 0.1); // it did flow
}

// The same with a soil layer: the drag's first half kick after a restart
// reads the pair list and kernel values, which the checkpoint does not hold.
// A soil column 0.05 x 0.1 m under 0.02 m of water, started without its
// geostatic stress so that it settles and the water moves.
TEST(Checkpoint, SoilRestartReachesBitwiseTheSameState)
{
  CaseDescription c;
  c.dp      = 0.005;
  c.gravity = {0, -standard_gravity, 0};
  c.phases  = {water(20.0), soil(1e-4)};
  add_tank_2d(c, 0.05, 0.15);
  FillRegion w;
  w.box = Box{{0, 0, 0}, {0.05, 0.12, 0}};
  FillRegion s;
  s.phase         = "soil";
  s.box           = Box{{0, 0, 0}, {0.05, 0.1, 0}};
  c.fills         = {w, s};
  const auto file = scratch_folder("soil_restart") / "state.bin";
  Solver<2>  straight(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  for (int k = 0; k < 100; ++k)
    straight.step();
  {
    Solver<2> first(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    for (int k = 0; k < 40; ++k)
      first.step();
    first.save_checkpoint(file);
  }
  Solver<2> resumed(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  resumed.load_checkpoint(file);
  for (int k = 0; k < 60; ++k)
    resumed.step();
  const auto &a = straight.particles();
  const auto &b = resumed.particles();
  EXPECT_EQ(straight.time(), resumed.time());
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.v, b.v));
  EXPECT_TRUE(same_bits(a.rho, b.rho));
  EXPECT_TRUE(same_bits(a.stress, b.stress));
  EXPECT_GT(straight.diagnostics().max_speed, 1e-4); // it did settle
}

TEST(Checkpoint, RejectsAFileOfAnotherCase)
{
  const auto c    = dam_break_2d(0.05715, 0.05715 / 16);
  const auto file = scratch_folder("restart_bad") / "state.bin";
  Solver<2>  s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  s.save_checkpoint(file);
  const auto c2 = dam_break_2d(0.05715, 0.05715 / 10);
  Solver<2>  other(solver_parameters<2>(c2), c2.phases, build_particles<2>(c2));
  try
    {
      other.load_checkpoint(file);
      FAIL() << "no exception";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("particles"), std::string::npos)
        << e.what();
    }
}

namespace
{
  std::string
  failure_of(Solver<2> &s, int max_steps = 100000)
  {
    try
      {
        for (int k = 0; k < max_steps; ++k)
          s.step();
      }
    catch (const SphFailure &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(Failure, ParticleLeavingTheDomainStopsTheRunNamingStepTimeParticle)
{
  auto c  = dam_break_2d(0.05715, 0.05715 / 10);
  auto ps = build_particles<2>(c);
  // The topmost water particle.
  std::uint32_t target = 0;
  double        y_top  = -1;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid && ps.x[i][1] > y_top)
      {
        y_top  = ps.x[i][1];
        target = ps.id[i];
      }
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid && ps.id[i] == target)
      ps.v[i] = Vec<2>(0, 50.0); // shot upwards through the open top
  Solver<2>         s(solver_parameters<2>(c), c.phases, ps);
  const std::string m = failure_of(s);
  EXPECT_NE(m.find("left the domain"), std::string::npos) << m;
  EXPECT_NE(m.find("step "), std::string::npos) << m;
  EXPECT_NE(m.find("t = "), std::string::npos) << m;
  EXPECT_NE(m.find("particle id " + std::to_string(target)), std::string::npos)
    << m;
}

TEST(Failure, NonFiniteStateStopsTheRun)
{
  auto c  = dam_break_2d(0.05715, 0.05715 / 10);
  auto ps = build_particles<2>(c);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        ps.v[i][0] = std::nan("");
        break;
      }
  Solver<2>         s(solver_parameters<2>(c), c.phases, ps);
  const std::string m = failure_of(s);
  EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
}

TEST(Failure, CollapsingTimeStepStopsTheRun)
{
  auto c                   = dam_break_2d(0.05715, 0.05715 / 10);
  c.numerics.min_time_step = 1e-3; // far above the acoustic step
  Solver<2>         s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  const std::string m = failure_of(s, 5);
  EXPECT_NE(m.find("time step collapsed"), std::string::npos) << m;
}

// P3 eq. 2.9.1, integrated: h rho^(1/d) stays constant; the run with a
// variable h stays stable and keeps its mass.
TEST(VariableSmoothingLength, FollowsTheDensityAndKeepsTheMass)
{
  auto c                               = dam_break_2d(0.05715, 0.05715 / 12);
  c.numerics.variable_smoothing_length = true;
  Solver<2>  s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  const auto d0 = s.diagnostics();
  s.advance_to(0.1);
  const auto &ps    = s.particles();
  double      h_min = 1e9, h_max = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::fluid)
      {
        EXPECT_NEAR(ps.h[i],
                    ps.h0[i] * std::sqrt(1000.0 / ps.rho[i]),
                    1e-12 * ps.h0[i]);
        h_min = std::min(h_min, ps.h[i]);
        h_max = std::max(h_max, ps.h[i]);
      }
  EXPECT_LT(h_min, h_max); // h does vary
  EXPECT_EQ(s.diagnostics().phase_mass[0], d0.phase_mass[0]);
}
