// Standalone SPH cases: input checks, output files, failure handling, 3D.
#include "sph_test_cases.h"

#include <seepfail/sph/output.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace seepfail;
using namespace seepfail::sph;
using namespace seepfail::sph::testing;

namespace
{
  std::string
  message_of(const CaseDescription &c)
  {
    try
      {
        validate(c);
      }
    catch (const std::runtime_error &e)
      {
        return e.what();
      }
    return "";
  }

  /** An air bubble of radius 10 mm at (0.03, 0.03) m, in the dam break's
   *  column. */
  FillRegion
  air_bubble()
  {
    FillRegion b;
    b.phase  = "air";
    b.shape  = FillRegion::Shape::sphere;
    b.centre = {0.03, 0.03, 0};
    b.radius = 0.01;
    return b;
  }
} // namespace

TEST(CaseDescription, RejectsAFillBoxOutsideTheDomainNamingTheEntry)
{
  auto c                  = dam_break_2d(0.05715, 0.05715 / 10);
  c.fills[0].box.upper[0] = 10.0;
  const auto m            = message_of(c);
  EXPECT_NE(m.find("Fill boxes"), std::string::npos) << m;
  EXPECT_NE(m.find("not inside the domain"), std::string::npos) << m;
}

TEST(CaseDescription, RejectsUnknownPhaseAndModelNames)
{
  auto c           = dam_break_2d(0.05715, 0.05715 / 10);
  c.fills[0].phase = "mud";
  EXPECT_NE(message_of(c).find(
              "'Fill boxes': unknown phase 'mud' (the phases: water"),
            std::string::npos)
    << message_of(c);
  c                         = dam_break_2d(0.05715, 0.05715 / 10);
  c.numerics.wall_condition = "sticky";
  const auto m              = message_of(c);
  EXPECT_NE(m.find("Wall condition"), std::string::npos) << m;
  EXPECT_NE(m.find("no slip, free slip"), std::string::npos) << m;
}

TEST(CaseDescription, RejectsTooFewWallLayersForTheKernelSupport)
{
  auto c        = dam_break_2d(0.05715, 0.05715 / 10);
  c.wall_layers = 2; // 2 dp < 2h = 2.6 dp
  EXPECT_NE(message_of(c).find("Wall layers"), std::string::npos);
}

// A spacing whose lattice no machine holds is refused before the particles
// are placed (dp = 1e-7 m in the 0.29 x 0.17 m tank: 5e12 sites; the run had
// hung placing them).
TEST(CaseDescription, RejectsASpacingWithTooManyLatticeSites)
{
  auto       c = dam_break_2d(0.05715, 1e-7);
  const auto m = message_of(c);
  EXPECT_NE(m.find("Particle spacing"), std::string::npos) << m;
  EXPECT_NE(m.find("lattice sites"), std::string::npos) << m;
  c = dam_break_2d(0.05715, 0.05715 / 10);
  EXPECT_EQ(message_of(c), "");
}

// A fill that holds no lattice site (here the column a = 57 mm wide at
// dp = 0.2 m) is refused by the check and by the particle builder, instead
// of a run that finishes without its water.
TEST(CaseDescription, RejectsAFillThatHoldsNoLatticeSite)
{
  auto c = dam_break_2d(0.05715, 0.05715 / 10);
  // 2 mm thick, between the rows at 1/2 and 3/2 dp = 2.9 and 8.6 mm.
  c.fills[0].box.lower[1] = 3.0e-3;
  c.fills[0].box.upper[1] = 5.0e-3;
  const auto m            = message_of(c);
  EXPECT_NE(m.find("Fill boxes"), std::string::npos) << m;
  EXPECT_NE(m.find("holds no lattice site"), std::string::npos) << m;
  try
    {
      build_particles<2>(c);
      ADD_FAILURE() << "build_particles accepted an empty fill";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("holds no lattice site"),
                std::string::npos)
        << e.what();
    }
  // Reaching the second row, it holds that row.
  c.fills[0].box.upper[1] = 9.0e-3;
  EXPECT_EQ(message_of(c), "");
  EXPECT_GT(build_particles<2>(c).size(), 0u);
}

// A surface tension acts between fluid phases wherever they meet, also in
// the pores, where the soil's suction models capillarity instead: refused
// in a case with a soil, naming the entry; accepted without one.
TEST(CaseDescription, RejectsASurfaceTensionInACaseWithASoil)
{
  auto c                      = dam_break_2d(0.05715, 0.05715 / 10);
  c.phases[0].surface_tension = 0.0728;
  EXPECT_EQ(message_of(c), "");
  c.phases.push_back(soil(1e-4));
  const auto m = message_of(c);
  EXPECT_NE(m.find("Water/Surface tension"), std::string::npos) << m;
  EXPECT_NE(m.find("Soil/Suction"), std::string::npos) << m;
}

// A sound speed below the free fall over the domain's height (a Mach number
// above 1) is refused, naming the entry; the air's follows from its
// reference pressure.
// Two fluid phases with a surface tension need a background pressure of at
// least sigma / dp (case_description.cc: the tension along the interface).
TEST(CaseDescription, RejectsABackgroundPressureBelowTheSurfaceTension)
{
  auto c = dam_break_2d(0.05715, 0.005); // sigma / dp = 200 Pa
  c.phases.push_back(air(1e5));
  c.fills.push_back(air_bubble());
  c.phases[0].surface_tension    = 1.0;
  c.numerics.background_pressure = 100;
  const auto m                   = message_of(c);
  EXPECT_NE(m.find("Numerics/Background pressure"), std::string::npos) << m;
  EXPECT_NE(m.find("sigma / dp = 200"), std::string::npos) << m;
  c.numerics.background_pressure = 200;
  EXPECT_EQ(message_of(c), "");
  c.fills.pop_back(); // water alone: no interface to hold
  c.numerics.background_pressure = 0;
  EXPECT_EQ(message_of(c), "");
}

TEST(CaseDescription, RejectsASoundSpeedBelowTheFreeFallSpeed)
{
  auto c = dam_break_2d(0.05715, 0.05715 / 10); // H = 3a: 1.83 m/s
  EXPECT_EQ(message_of(c), "");
  c.phases[0].c0 = 1.5;
  auto m         = message_of(c);
  EXPECT_NE(m.find("Water/Speed of sound"), std::string::npos) << m;
  EXPECT_NE(m.find("free-fall speed"), std::string::npos) << m;
  c.gravity = {0, 0, 0}; // nothing falls
  EXPECT_EQ(message_of(c), "");
  c = dam_break_2d(0.05715, 0.05715 / 10);
  c.phases.push_back(air(1.0)); // c = sqrt(1.403 / 1.207) = 1.08 m/s
  c.fills.push_back(air_bubble());
  m = message_of(c);
  EXPECT_NE(m.find("Air/Reference pressure"), std::string::npos) << m;
}

TEST(Geometry, WallNormalsPointIntoTheTankAndDepthsAreHalfSpacings)
{
  const auto c  = dam_break_2d(0.05715, 0.05715 / 10);
  const auto ps = build_particles<2>(c);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::wall && ps.x[i][1] < 0 &&
        ps.x[i][0] > 0.01 && ps.x[i][0] < 0.27)
      {
        // Floor: normal +y, depth (k + 1/2) dp for layer k.
        EXPECT_NEAR(ps.normal[i][1], 1.0, 1e-12);
        EXPECT_NEAR(ps.depth[i], -ps.x[i][1], 1e-9);
      }
}

TEST(RunCase, WritesSnapshotsXdmfDiagnosticsAndSummary)
{
  auto c            = dam_break_2d(0.05715, 0.05715 / 10);
  c.end_time        = 0.02;
  c.output_interval = 0.01;
  const auto   dir  = scratch_folder("run_case");
  RunDirectory run(dir, "test", "test");
  run_case(c, run);
  run.finish();
  for (const char *f : {"particles.xdmf",
                        "particles_00000.h5",
                        "particles_00002.h5",
                        "sph_diagnostics.csv",
                        "sph_checkpoint.bin",
                        "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto rho = read_snapshot_dataset(dir / "particles_00002.h5", "density");
  const auto x = read_snapshot_dataset(dir / "particles_00002.h5", "position");
  EXPECT_EQ(x.size(), 3 * rho.size());
  EXPECT_EQ(run.results()["sph_mass_relative_error"].get<double>(), 0.0);
  std::ifstream     xdmf(dir / "particles.xdmf");
  const std::string text((std::istreambuf_iterator<char>(xdmf)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("particles_00002.h5:/position"), std::string::npos);
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
}

// Issue 4: a failing run stops with a message and keeps the last good
// snapshot.
TEST(RunCase, FailureKeepsTheLastGoodSnapshotAndRecordsTheMessage)
{
  auto c = dam_break_2d(0.05715, 0.05715 / 10);
  // No right wall: the surge leaves the domain through x = 5a.
  c.wall_boxes.pop_back();
  c.end_time        = 1.0;
  c.output_interval = 0.02;
  const auto   dir  = scratch_folder("run_case_fail");
  RunDirectory run(dir, "test", "test");
  EXPECT_THROW(run_case(c, run), SphFailure);
  const auto r = run.results();
  ASSERT_TRUE(r.contains("sph_failure"));
  const std::string m = r["sph_failure"];
  EXPECT_NE(m.find("left the domain"), std::string::npos) << m;
  const auto kept = r["sph_snapshots_kept"].get<std::size_t>();
  EXPECT_GE(kept, 2u);
  char name[32];
  std::snprintf(name, sizeof(name), "particles_%05zu.h5", kept - 1);
  EXPECT_TRUE(std::filesystem::exists(dir / name));
  const auto t = read_snapshot_dataset(dir / name, "time");
  EXPECT_GT(t.at(0), 0.0);
}

// Issue 4: 3D is a template argument away; a coarse 3D dam break runs,
// keeps its mass and flows.
TEST(RunCase, ThreeDimensionalDamBreakSmokeTest)
{
  CaseDescription c;
  c.dim     = 3;
  c.dp      = 0.02;
  c.phases  = {water(20.0)};
  c.gravity = {0, 0, -9.81};
  const Box inside{{0, 0, 0}, {0.4, 0.2, 0.3}};
  c.domain     = inside;
  c.wall_boxes = open_tank_walls(inside, c.wall_layers * c.dp, 3);
  FillRegion f;
  f.box         = Box{{0, 0, 0}, {0.1, 0.2, 0.2}};
  c.fills       = {f};
  auto       ps = build_particles<3>(c);
  Solver<3>  s(solver_parameters<3>(c), c.phases, ps);
  const auto d0 = s.diagnostics();
  s.advance_to(0.1);
  const auto d1 = s.diagnostics();
  EXPECT_EQ(d1.phase_mass[0], d0.phase_mass[0]);
  EXPECT_GT(d1.max_speed, 0.5);
  double x_front = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    if (s.particles().kind[i] == ParticleKind::fluid)
      x_front = std::max(x_front, s.particles().x[i][0]);
  EXPECT_GT(x_front, 0.15);
}

namespace
{
  /** A water column 50 mm high on an open pressure boundary that carries
   *  p(t) = @p p_bottom at its face (an inflow layer, also an outlet when
   *  @p outflow); the side walls reach below the layer. */
  CaseDescription
  column_on_layer(const double p_bottom, const bool inflow, const bool outflow)
  {
    const double    L = 0.05, H = 0.05, dp = 0.0025;
    CaseDescription c;
    c.dp           = dp;
    c.phases       = {water(15.0)};
    const double t = c.wall_layers * dp + 1e-9;
    c.domain       = Box{{0, 0, 0}, {L, 3 * H, 0}};
    c.wall_boxes   = {Box{{-t, -4 * t, 0}, {0, 3 * H + t, 0}},
                      Box{{L, -4 * t, 0}, {L + t, 3 * H + t, 0}}};
    PressureBoundaryDescription b;
    b.box                 = Box{{0, -t, 0}, {L, 0, 0}};
    b.reference_level     = 0.0;
    b.times               = {0.0, 1.0};
    b.pressures           = {p_bottom, p_bottom};
    b.inflow              = inflow;
    b.outflow             = outflow;
    c.pressure_boundaries = {b};
    FillRegion f;
    f.box   = Box{{0, 0, 0}, {L, H, 0}};
    c.fills = {f};
    return c;
  }

  /** Water column on an open pressure boundary that carries p(t). */
  double
  mean_vertical_speed_on_pressure_boundary(double  p_bottom,
                                           double  t_end,
                                           bool    inflow       = false,
                                           double *inflow_ratio = nullptr)
  {
    const auto   c = column_on_layer(p_bottom, inflow, false);
    Solver<2>    s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    const double m0 = s.diagnostics().phase_mass[0];
    s.advance_to(t_end);
    if (inflow_ratio)
      *inflow_ratio = s.diagnostics().inflow_mass[0] / m0;
    EXPECT_NEAR(s.diagnostics().phase_mass[0] - s.diagnostics().inflow_mass[0],
                m0,
                1e-12 * m0);
    double m = 0, mv = 0;
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      if (s.particles().kind[i] == ParticleKind::fluid)
        {
          m += s.particles().m[i];
          mv += s.particles().m[i] * s.particles().v[i][1];
        }
    return mv / m;
  }
} // namespace

// The open pressure boundary imposes a head: with p = rho g H at its top the
// column above it stays at rest; with 1.5 rho g H it is pushed up (rigid
// column: dv/dt = 0.5 g).  The boundary does not create particles yet (no
// inflow), so the lifted column later detaches from it: the check is on the
// first 10 ms.
TEST(PressureBoundary, HydrostaticHeadHoldsTheColumnAndAHigherHeadLiftsIt)
{
  const double rho_g_H = 1000 * 9.81 * 0.05;
  const double rest    = mean_vertical_speed_on_pressure_boundary(rho_g_H, 0.1);
  const double lifted =
    mean_vertical_speed_on_pressure_boundary(1.5 * rho_g_H, 0.01);
  std::cout << "mean vertical speed: hydrostatic head " << rest
            << " m/s after 0.1 s; 1.5 x head " << lifted
            << " m/s after 0.01 s (rigid column " << 0.5 * 9.81 * 0.01
            << " m/s)\n";
  EXPECT_LT(std::abs(rest), 0.005);
  EXPECT_GT(lifted, 0.25 * 0.5 * 9.81 * 0.01);
}

// Walls from a polyline (fluid on the left of the direction of travel): a
// U-shaped tank holds water at rest like the box walls do.
TEST(Geometry, PolylineTankHoldsWaterAtRest)
{
  const double    L = 0.06, H = 0.06;
  CaseDescription c;
  c.dp             = 0.002;
  c.phases         = {water(15.0)};
  c.domain         = Box{{0, 0, 0}, {L, 1.5 * H, 0}};
  c.wall_polylines = {{{0, 1.5 * H, 0}, {0, 0, 0}, {L, 0, 0}, {L, 1.5 * H, 0}}};
  FillRegion f;
  f.box   = Box{{0, 0, 0}, {L, H, 0}};
  c.fills = {f};
  ASSERT_EQ(message_of(c), "");
  const auto ps = build_particles<2>(c);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == ParticleKind::wall && ps.x[i][1] < 0 && ps.x[i][0] > 0 &&
        ps.x[i][0] < L)
      {
        EXPECT_NEAR(ps.normal[i][1], 1.0, 1e-12); // floor normal points up
      }
  Solver<2> s(solver_parameters<2>(c), c.phases, ps);
  s.advance_to(0.2);
  const auto d = s.diagnostics();
  std::cout << "polyline tank: max speed after 0.2 s " << d.max_speed
            << " m/s\n";
  EXPECT_LT(d.max_speed, 0.05 * std::sqrt(9.81 * H));
}

// With inflow the layer feeds the column: a hydrostatic head lets almost
// nothing in, a 1.5 x head keeps pushing water in and the column keeps
// rising (mass balance: mass now = initial + inflow, exactly).
TEST(PressureBoundary, InflowLayerLetsWaterInUnderAHigherHead)
{
  const double rho_g_H = 1000 * 9.81 * 0.05;
  double       in_rest = 0, in_high = 0;
  const double v_rest =
    mean_vertical_speed_on_pressure_boundary(rho_g_H, 0.1, true, &in_rest);
  const double v_high = mean_vertical_speed_on_pressure_boundary(1.5 * rho_g_H,
                                                                 0.1,
                                                                 true,
                                                                 &in_high);
  std::cout << "inflow after 0.1 s: hydrostatic head " << 100 * in_rest
            << " % of the column mass (mean v " << v_rest << " m/s), 1.5 x "
            << "head " << 100 * in_high << " % (mean v " << v_high << " m/s)\n";
  EXPECT_LT(in_rest, 0.01);
  EXPECT_GT(in_high, 0.05);
  // Still rising at 0.1 s (a closed layer lets the column fall back: see
  // the test above); the rise is slower than a rigid column's 0.5 g t, the
  // quantitative check of the inflow against a head-driven flow is open.
  EXPECT_GT(v_high, 0.02);
}

// Water draining into an inflow-only layer joins it and stays: the layer
// packs (and the neighbour search with it).  Below a 50 mm column whose
// layer holds p = 0 at its face (the column's own head is rho g H), the
// layer's count passes twice its first within 0.2 s and the run stops
// naming the boundary and the remedy; the same layer as an outlet
// ('outflow') lets the water leave and the run goes on.
TEST(PressureBoundary, AnInflowOnlyLayerThatPacksStopsTheRunAnOutletDoesNot)
{
  auto run = [](const bool outflow) {
    const auto c = column_on_layer(0.0, true, outflow);
    Solver<2>  s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    try
      {
        s.advance_to(0.2);
      }
    catch (const SphFailure &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  const auto packed = run(false);
  EXPECT_NE(packed.find("pressure boundary 0"), std::string::npos) << packed;
  EXPECT_NE(packed.find("packs it"), std::string::npos) << packed;
  EXPECT_NE(packed.find("'; outflow'"), std::string::npos) << packed;
  EXPECT_EQ(run(true), "");
}

// An outlet keeps its layer's count: each fluid particle that joins the
// layer sends the deepest layer particle of its column out of the domain.
// The 50 mm column on a layer that holds p = 0 at its face falls freely
// (no pressure holds it up): after t = 0.05 s the water out is g t^2 / 2
// = 12.3 mm of the column's H = 50 mm (24.5 %).  Its mass balance is exact
// (the mass that left is taken from the inflow count), and the layer holds
// its first count of particles to within one row (20 particles).  Before,
// the layer's particles deeper than the kernel's reach, which see no fluid
// and stop, stayed, and the layer grew by one particle for each that went
// out (measured: 60 -> 158 particles, the same 24.5 % out).  The fluid's
// mean speed, printed, is -0.455 m/s against -g t = -0.49 (the no-slip
// side walls and the artificial viscosity hold it back), the same before and
// after.
TEST(PressureBoundary, AnOutletKeepsItsCountAndTheColumnFallsFreely)
{
  const auto   c = column_on_layer(0.0, true, true);
  Solver<2>    s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  const double m0    = s.diagnostics().phase_mass[0];
  auto         layer = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      n += s.particles().kind[i] == ParticleKind::pressure;
    return n;
  };
  const std::size_t n0 = layer();
  const double      t  = 0.05;
  s.advance_to(t);
  const auto d = s.diagnostics();
  double     m = 0, mv = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    if (s.particles().kind[i] == ParticleKind::fluid)
      {
        m += s.particles().m[i];
        mv += s.particles().m[i] * s.particles().v[i][1];
      }
  std::cout << "outlet: layer " << n0 << " -> " << layer() << " particles, "
            << 100 * (m0 - d.phase_mass[0]) / m0 << " % of the water out, "
            << "mean v " << mv / m << " m/s (free fall " << -9.81 * t << ")\n";
  EXPECT_NEAR(d.phase_mass[0] - d.inflow_mass[0], m0, 1e-12 * m0);
  const double out = (m0 - d.phase_mass[0]) / m0, H = 0.05;
  EXPECT_NEAR(out / (0.5 * 9.81 * t * t / H), 1.0, 0.05);
  EXPECT_LE(layer(), n0 + 20);
  EXPECT_GE(layer(), n0 - 20);
}

// An open pressure boundary whose box lies against no face of the domain and
// names no direction is refused, naming the entry and the ways out (it would
// otherwise be a closed layer: the seepage block's top layer was one, and
// the water its seepage carried up raised the head under it).
TEST(PressureBoundary, AnOpenLayerAgainstNoFaceOfTheDomainIsRefused)
{
  auto c = column_on_layer(0.0, true, false);
  c.domain.lower[1] -= 0.01; // the layer's box now lies inside the domain
  std::string message;
  try
    {
      solver_parameters<2>(c);
    }
  catch (const std::exception &e)
    {
      message = e.what();
    }
  EXPECT_NE(message.find("'Pressure boundaries'"), std::string::npos)
    << message;
  EXPECT_NE(message.find("lies against no face"), std::string::npos) << message;
  EXPECT_NE(message.find("'; closed'"), std::string::npos) << message;
  // Closed, the same box is accepted.
  c.pressure_boundaries[0].inflow = false;
  EXPECT_NO_THROW(solver_parameters<2>(c));
}
