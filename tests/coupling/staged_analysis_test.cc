// The staged analysis: the hand-off criterion and region, the seeding of the
// region from the FEM state (mass, pore pressure, boundary heads), the
// Kozeny-Carman map back, and the staged sheet-pile run against the seed's
// experiment and the full-domain SPH (issue: staged seepage-to-failure).
#include <seepfail/coupling/case_file.h>
#include <seepfail/coupling/comparison.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/fem/richards_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

namespace
{
  namespace fs = std::filesystem;
  using namespace seepfail;

  const fs::path cases = fs::path(SEEPFAIL_SOURCE_DIR) / "apps" / "cases";

  /** This test program's folder in the temporary directory. */
  fs::path
  scratch_root()
  {
    return fs::temp_directory_path() /
           ("seepfail_staged_" + std::to_string(::getpid()));
  }

  fs::path
  scratch(const std::string &name)
  {
    const fs::path d = scratch_root() / name;
    fs::create_directories(d);
    return d;
  }

  /** Removes scratch_root() when the tests end, unless
   *  SEEPFAIL_KEEP_TEST_OUTPUT is set: each run of this program wrote up to
   *  116 MB there (the staged runs' VTU, HDF5 and figures) and left it, a
   *  folder per process id (442 of them, 6.5 GB with the other tests'
   *  folders, on the development machine by 25 December). */
  class RemoveScratch : public ::testing::Environment
  {
  public:
    void
    TearDown() override
    {
      if (std::getenv("SEEPFAIL_KEEP_TEST_OUTPUT") != nullptr)
        return;
      std::error_code ec;
      fs::remove_all(scratch_root(), ec);
    }
  };
  [[maybe_unused]] ::testing::Environment *const remove_scratch =
    ::testing::AddGlobalTestEnvironment(new RemoveScratch);

  /** The comma-separated fields of a CSV line. */
  std::vector<std::string>
  csv_fields(const std::string &line)
  {
    std::vector<std::string> v;
    std::stringstream        ls(line);
    std::string              item;
    while (std::getline(ls, item, ','))
      v.push_back(item);
    return v;
  }

  /** The shipped staged case with @p edit applied to its text (the mesh
   *  path made absolute), parsed. */
  coupling::Case
  staged_case(const std::function<std::string(std::string)> &edit = {},
              const std::string &name = "staged_sheet_pile_loose.prm")
  {
    std::ifstream     in(cases / name);
    std::stringstream s;
    s << in.rdbuf();
    std::string text =
      std::regex_replace(s.str(),
                         std::regex("\\.\\./\\.\\./meshes"),
                         (fs::path(SEEPFAIL_SOURCE_DIR) / "meshes").string());
    if (edit)
      text = edit(text);
    const fs::path file = scratch("cases") / "staged.prm";
    std::ofstream(file) << text;
    return coupling::Case(file);
  }

  /** The FEM steady state of the tank at the upstream head 0.03 + dH. */
  // The staged entries of the hand-off tests: every face of the region may
  // cut the ground, the pore water starts at the FEM's pressure.
  coupling::StagedParameters
  any_face_fem_start(const coupling::Case &c)
  {
    auto staged                  = c.staged();
    staged.cut_faces             = "any";
    staged.initial_pore_pressure = "fem";
    return staged;
  }

  struct SteadyTank
  {
    fem::SeepageParameters  p;
    fem::RichardsProblem<2> problem;

    SteadyTank(const coupling::Case &c,
               const double          dH,
               const std::function<double(const dealii::Point<2> &)>
                 &conductivity_factor = {})
        : p(with_head(c.fem(), dH))
        , problem(p, MPI_COMM_SELF)
    {
      problem.setup();
      if (conductivity_factor)
        for (const auto &cell :
             problem.get_dof_handler().active_cell_iterators())
          {
            problem.conductivity_factor.resize(
              problem.get_dof_handler().get_triangulation().n_active_cells(),
              1.0);
            problem.conductivity_factor[cell->active_cell_index()] =
              conductivity_factor(cell->center());
          }
      problem.run([] {});
    }

    static fem::SeepageParameters
    with_head(fem::SeepageParameters p, const double dH)
    {
      p.time.mode = "steady";
      std::ostringstream h;
      h << "0:" << 0.03 + dH;
      p.boundaries[0].hydrograph = fem::TimeSeries::parse(h.str(), "test");
      return p;
    }
  };
  /** The region the criterion picks on @p tank at a prism FS of 0.93,
   *  seeded from its FEM state into @p s. */
  void
  seed_region(SteadyTank                       &tank,
              const coupling::Case             &c,
              const coupling::StagedParameters &staged,
              coupling::HandOffState           &s)
  {
    coupling::HandOffRegion r;
    ASSERT_TRUE(
      coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
    s = coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r);
  }

  /** The largest |p - rho_w g psi| over the water particles (phase 0) at
   *  (x, z) that @p select accepts, psi the FEM's at (x, z + @p lift);
   *  @p count gets how many were compared (a point outside the mesh is a
   *  failure). */
  double
  worst_pore_pressure_error(
    SteadyTank                                            &tank,
    const sph::ParticleSet<2>                             &ps,
    const std::function<bool(const double, const double)> &select,
    const double                                           lift,
    std::size_t                                           &count)
  {
    double worst = 0;
    count        = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == sph::ParticleKind::fluid && ps.phase[i] == 0 &&
          select(ps.x[i][0], ps.x[i][1]))
        {
          double                 psi;
          dealii::Tensor<1, 2>   g;
          const dealii::Point<2> at(ps.x[i][0], ps.x[i][1] + lift);
          EXPECT_TRUE(tank.problem.evaluate(at, psi, g)) << at;
          worst = std::max(worst, std::abs(ps.p[i] - 1000 * 9.81 * psi));
          ++count;
        }
    return worst;
  }
} // namespace

TEST(StagedHandOff, KozenyCarmanRatio)
{
  // k ~ e^3 / (1 + e) (Carrier 2003): 1 at the initial void ratio; e = 1
  // against e0 = 0.5: (1/2) / (0.125/1.5) = 6.
  EXPECT_DOUBLE_EQ(coupling::kozeny_carman_ratio(0.7, 0.7), 1.0);
  EXPECT_NEAR(coupling::kozeny_carman_ratio(1.0, 0.5), 6.0, 1e-12);
  EXPECT_LT(coupling::kozeny_carman_ratio(0.6, 0.7), 1.0);
}

TEST(StagedHandOff, RegionDilatesThePrismAndKeepsOnlyInflowCutFaces)
{
  const auto              c = staged_case();
  SteadyTank              tank(c, 0.13);
  auto                    staged = c.staged();
  coupling::HandOffRegion r;
  // Terzaghi's prism FS above the threshold: no hand-off.
  EXPECT_FALSE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 1.1, r));
  // At or below it: the prism [0, D/2] x [-D, 0] dilated by the 0.1 m
  // buffer, up to the ground.  Downstream and below, the seepage leaves
  // that box, so with cut faces only where it enters the region reaches
  // the tank's right wall and floor; upstream it enters (a cut face).
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  EXPECT_NEAR(r.x0, -0.1, 1e-9);
  EXPECT_NEAR(r.x1, 0.4, 1e-9);
  EXPECT_NEAR(r.z0, -0.3, 1e-9);
  EXPECT_NEAR(r.z1, 0.0, 1e-9);
  // The local FS (i_cr / i_up) falls below 1 next to the pile at this head
  // (the plain prism FS is 0.93).
  EXPECT_LT(r.min_local_fs, 1.0);
  EXPECT_GT(r.low_fs_area, 0.0);
  staged.cut_faces = "any";
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  EXPECT_NEAR(r.x0, -0.1, 1e-9);
  EXPECT_NEAR(r.x1, 0.125, 1e-9);
  EXPECT_NEAR(r.z0, -0.15, 1e-9);
}

TEST(StagedHandOff, SeedsTheRegionWithItsMassTheFemPorePressureAndHeads)
{
  const auto             c = staged_case();
  SteadyTank             tank(c, 0.13);
  const auto             staged = any_face_fem_start(c);
  coupling::HandOffState s;
  ASSERT_NO_FATAL_FAILURE(seed_region(tank, c, staged, s));
  // On the lattice of the region (x from the pile, z from the ground) the
  // soil fills it exactly; the pile's wall box (4 dp x D) is the slit the
  // mesh has without thickness, left out of the mesh side.
  EXPECT_NEAR(s.mass.soil_error(), 0.0, 1e-9);
  EXPECT_NEAR(s.mass.wall_volume, 0.04 * 0.05, 1e-9);
  // Water: the FEM's theta(psi) over the region and the free water to the
  // FEM heads on the ground; the free-water levels fall on lattice rows at
  // this head (0.16 and 0.03 m), so the difference is the quadrature's.
  EXPECT_LT(std::abs(s.mass.water_error()), 0.01)
    << "pore water " << s.mass.pore_water_particles << " / "
    << s.mass.pore_water_mesh << ", free water " << s.mass.free_water_particles
    << " / " << s.mass.free_water_mesh;
  EXPECT_NEAR(s.upstream_level, 0.16, 1e-9);
  EXPECT_NEAR(s.tailwater_level, 0.03, 1e-9);
  // Pore water at rho_w g psi of the FEM, particle by particle.
  std::size_t  n_pore = 0;
  const double worst  = worst_pore_pressure_error(
    tank,
    s.particles,
    [](const double, const double z) { return z < 0; },
    0.0,
    n_pore);
  EXPECT_GT(n_pore, 300u);
  EXPECT_LT(worst, 1e-6);
  // Each cut-face segment carries the FEM head at its centre:
  // h = z_ref + p_ref / (rho_w g).
  const auto &d = s.description;
  ASSERT_EQ(d.pressure_boundaries.size(), s.n_pressure_segments);
  unsigned checked = 0;
  for (const auto &b : d.pressure_boundaries)
    if (b.porosity < 1)
      {
        const double xc = 0.5 * (b.box.lower[0] + b.box.upper[0]);
        const double zc = b.reference_level;
        // on the face, just inside the region (on the lattice: x1 = 0.13)
        const double xs =
          std::clamp(xc, d.domain.lower[0] + 1e-7, d.domain.upper[0] - 1e-7);
        double               psi;
        dealii::Tensor<1, 2> g;
        ASSERT_TRUE(tank.problem.evaluate(dealii::Point<2>(xs, zc), psi, g));
        EXPECT_NEAR(b.pressures.back(), 1000 * 9.81 * psi, 1e-6);
        ++checked;
      }
  EXPECT_GE(checked, 10u);
}

// A hand-off on a mesh moved with the ground (Staged / Move mesh) seeds the
// original ground, each particle with the FEM state where its material
// point is now.  The ground beside the pile (x in [0.02, 0.1] m, down to
// 60 mm) raised by 6 mm, more than dp/2 = 5 mm: the flat-ground check on
// the moved mesh would find the heaved ground above the lattice's top row
// and refuse the region; with the original vertices it passes, and a pore
// particle inside the block (whose cells all rose by 6 mm) carries rho_w g
// psi at its lattice point + 6 mm.
TEST(StagedHandOff, SeedsTheOriginalGroundOfAMovedMesh)
{
  const auto              c = staged_case();
  SteadyTank              tank(c, 0.13);
  const auto              staged = any_face_fem_start(c);
  coupling::HandOffRegion r;
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r));
  const auto &tria = tank.problem.get_dof_handler().get_triangulation();
  const std::vector<dealii::Point<2>> original = tria.get_vertices();
  std::vector<coupling::MappedCell>   cells;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[0] > 0.02 && cell->center()[0] < 0.1 &&
        cell->center()[1] > -0.06)
      {
        coupling::MappedCell m;
        m.cell = cell->active_cell_index();
        m.uz   = 0.006;
        cells.push_back(m);
      }
  const sph::Box whole{{-0.4, -0.3, 0}, {0.4, 0.2, 0}};
  ASSERT_EQ(tank.problem.move_vertices(
              coupling::ground_displacement(tank.problem, cells, whole, 0.1)),
            1.0);
  // the heaved ground now reaches above the flat ground + dp/2
  double               psi;
  dealii::Tensor<1, 2> g;
  ASSERT_TRUE(tank.problem.evaluate(dealii::Point<2>(0.06, 0.0055), psi, g));
  EXPECT_THROW(
    coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r),
    std::runtime_error);
  const auto s = coupling::seed_hand_off(tank.problem,
                                         tank.p,
                                         c.sph(),
                                         staged,
                                         r,
                                         nullptr,
                                         &original);
  EXPECT_NEAR(s.mass.soil_error(), 0.0, 1e-9);
  std::size_t  checked = 0;
  const double worst   = worst_pore_pressure_error(
    tank,
    s.particles,
    [](const double x, const double z) {
      return x > 0.035 && x < 0.085 && z > -0.045 && z < -0.015;
    },
    0.006,
    checked);
  EXPECT_GT(checked, 3u);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(std::abs(s.mass.water_error()), 0.01);
  std::cout << "moved ground: " << checked << " pore particles checked, "
            << "worst |p - rho_w g psi| " << worst << " Pa, soil mass error "
            << s.mass.soil_error() << ", water " << s.mass.water_error()
            << "\n";
  // a size mismatch of the original vertices is refused
  const std::vector<dealii::Point<2>> short_list(3);
  EXPECT_THROW(coupling::seed_hand_off(tank.problem,
                                       tank.p,
                                       c.sph(),
                                       staged,
                                       r,
                                       nullptr,
                                       &short_list),
               std::invalid_argument);
}

// Particles -> mesh on the seeded state: the region's particles as they are
// handed off mapped straight back.  The soil's porosity is uniform (Shepard's
// normalised sum returns a constant exactly), its displacement zero, and its
// effective stress the geostatic state of the seeding, sigma'_v = gamma' d
// and sigma'_h = K0 sigma'_v with K0 = 1 - sin phi (Jaky), no shear.
// Loose Toyoura sand of the case: e = 0.97 - 0.14 (0.97 - 0.60) = 0.9182,
// n = e / (1 + e) = 0.4787, gamma' = (1 - n)(G_s - 1) rho_w g = 8438 N/m^3;
// tan phi = 0.5: K0 = 1 - sin(atan 0.5) = 0.5528.
TEST(StagedHandOff, MapsPorosityDisplacementAndStressBackToTheMesh)
{
  const auto c = staged_case();
  SteadyTank tank(c, 0.13);
  auto       staged = c.staged();
  staged.cut_faces  = "any";
  coupling::HandOffState s;
  ASSERT_NO_FATAL_FAILURE(seed_region(tank, c, staged, s));
  int soil_phase = -1;
  for (std::size_t k = 0; k < s.phases.size(); ++k)
    if (s.phases[k].is_soil())
      soil_phase = static_cast<int>(k);
  ASSERT_GE(soil_phase, 0);
  std::map<std::uint32_t, sph::Vec<2>> x0;
  const auto                          &ps = s.particles;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == sph::ParticleKind::fluid && ps.phase[i] == soil_phase)
      x0[ps.id[i]] = ps.x[i];
  const double dp      = c.sph().dp;
  const double h       = c.sph().h_factor * dp;
  const auto   cells   = coupling::map_back_to_mesh(tank.problem,
                                                ps,
                                                soil_phase,
                                                x0,
                                                h,
                                                s.description.domain);
  const double e       = 0.97 - 0.14 * (0.97 - 0.60);
  const double n       = e / (1 + e);
  const double gamma   = (1 - n) * (2.65 - 1) * 1000 * 9.81;
  const double K0      = 1 - std::sin(std::atan(0.5));
  const auto  &R       = s.description.domain;
  unsigned     inner   = 0;
  double       worst_v = 0, worst_h = 0;
  ASSERT_GT(cells.size(), 50u);
  for (const auto &m : cells)
    {
      EXPECT_NEAR(m.porosity, n, 1e-9);
      EXPECT_EQ(m.ux, 0.0);
      EXPECT_EQ(m.uz, 0.0);
      EXPECT_NEAR(m.stress_xz, 0.0, 1e-9);
      // Away from the ground, the region's sides and bottom and the pile's
      // slit (a kernel support and a lattice row more), where the
      // particles' neighbourhood is complete.
      dealii::Point<2> centre;
      for (const auto &cell :
           tank.problem.get_dof_handler().active_cell_iterators())
        if (cell->active_cell_index() == m.cell)
          centre = cell->center();
      const double x = centre[0], z = centre[1], margin = 2 * h + dp;
      const bool near_pile = std::abs(x) < 0.02 + margin && z > -0.05 - margin;
      if (z > -margin || z < R.lower[1] + margin || x < R.lower[0] + margin ||
          x > R.upper[0] - margin || near_pile)
        continue;
      const double sv = gamma * -z;
      worst_v         = std::max(worst_v, std::abs(m.stress_zz - sv) / sv);
      worst_h = std::max(worst_h, std::abs(m.stress_xx - K0 * sv) / (K0 * sv));
      ++inner;
    }
  EXPECT_GT(inner, 20u);
  EXPECT_LT(worst_v, 0.02);
  EXPECT_LT(worst_h, 0.02);
  std::cout << cells.size() << " cells mapped back, " << inner
            << " inner: worst sigma'_v " << 100 * worst_v << " %, sigma'_h "
            << 100 * worst_h << " % off the geostatic state\n";
}

// The two-way exchange (Staged / Exchange interval) on the seeded state.
// Unchanged ground: the FEM heads are the cut faces' heads (no change).
// Loosened ground: Terzaghi's prism next to the pile (x in [0, D/2], z in
// [-D, 0], D = 50 mm) four times as permeable, as the map-back makes a
// loosened prism (Kozeny-Carman, e 0.92 -> 1.4).  The exchange's FEM steps
// (backward Euler, dt = 0.1 s, the hand-off's boundary heads) must reach the
// steady seepage of that ground: the saturated tank's diffusion time S_s
// L^2 / K = 1e-5 * 0.3^2 / 8.5e-5 = 0.01 s, so that each step leaves about
// 1/(1 + dt/tau) = 10 % of the change to come and five steps 1e-5 of it.
// The reference is an independent steady solve with the same conductivity.
// Series resistance: less resistance downstream lowers the heads between
// the reservoir and the prism, so the cut faces' heads fall.
TEST(StagedHandOff,
     TwoWayExchangeGivesTheCutFacesTheSteadyHeadsOfTheChangedGround)
{
  const auto c = staged_case();
  SteadyTank tank(c, 0.13);
  auto       staged            = c.staged();
  staged.initial_pore_pressure = "fem";
  coupling::HandOffState s;
  ASSERT_NO_FATAL_FAILURE(seed_region(tank, c, staged, s));
  sph::Solver<2> solver(s.prm, s.phases, s.particles);
  const auto u0 = coupling::update_cut_face_heads(tank.problem, s, solver, 0);
  EXPECT_GE(u0.segments, 5u);
  EXPECT_LT(u0.max_head_change, 1e-9);

  const auto prism = [](const dealii::Point<2> &x) {
    return x[0] > 0 && x[0] < 0.025 && x[1] > -0.05 && x[1] < 0 ? 4.0 : 1.0;
  };
  tank.problem.conductivity_factor.assign(
    tank.problem.get_dof_handler().get_triangulation().n_active_cells(),
    1.0);
  unsigned loosened = 0;
  for (const auto &cell :
       tank.problem.get_dof_handler().active_cell_iterators())
    if ((tank.problem.conductivity_factor[cell->active_cell_index()] =
           prism(cell->center())) > 1)
      ++loosened;
  ASSERT_GT(loosened, 2u);
  tank.problem.boundary_time = 0;
  coupling::CutFaceUpdate u;
  double                  first_change = 0;
  for (int k = 0; k < 5; ++k)
    {
      ASSERT_TRUE(tank.problem.step(0.1).converged);
      u = coupling::update_cut_face_heads(tank.problem, s, solver, 0);
      if (k == 0)
        first_change = u.mean_head_change;
    }
  SteadyTank   reference(c, 0.13, prism);
  const double rgw   = 1000 * 9.81;
  double       worst = 0, total_change = 0;
  unsigned     n  = 0;
  const auto  &pb = solver.parameters().pressure_boundaries;
  for (std::size_t k = 0; k < s.segment_points.size(); ++k)
    {
      const auto &pt = s.segment_points[k];
      if (!std::isfinite(pt[0]))
        continue;
      double               psi;
      dealii::Tensor<1, 2> g;
      ASSERT_TRUE(
        reference.problem.evaluate(dealii::Point<2>(pt[0], pt[1]), psi, g));
      worst = std::max(worst, std::abs(pb[k].pressures.back() / rgw - psi));
      total_change += pb[k].pressures.back() / rgw -
                      s.prm.pressure_boundaries[k].pressures.back() / rgw;
      ++n;
    }
  std::cout << "two-way exchange: " << n << " cut-face segments, mean head "
            << "change " << 1e3 * total_change / n << " mm (first step "
            << 1e3 * first_change << " mm), worst against the steady "
            << "heads of the loosened ground " << 1e3 * worst << " mm\n";
  EXPECT_LT(total_change / n, -1e-4); // the heads fall, by more than 0.1 mm
  EXPECT_LT(worst, 1e-3 * std::abs(total_change / n));
  EXPECT_LT(u.max_head_change, 1e-4 * std::abs(total_change / n));
}

// The staged analysis of the seed's sheet-pile test, loose sand (apps/cases/
// staged_sheet_pile_loose.prm; its header says how it is set up).  Seed P1
// Table 2.1.1: dH_cr = 142 mm.  The full-domain SPH of the same tank at the
// same dp and hold (0.8 s; tests/sph/sheet_pile_test.cc, `seepfail
// compare`) stands at 140 and 145 mm and fails at 150 mm; the issue's
// target is the staged failure head within 5 % of that.
// The FEM's bubble field at a hand-off (issue: gas particles where the
// air-volume field says, at Young-Laplace/Boyle pressures; soil porosity
// with the bubble volume).  Air content a = 0.05 in the cells whose centre
// lies within 0.1 m downstream of the pile and above z = -0.1 m, a
// Young-Laplace excess of 150 Pa there.  In the bubble model the gas takes
// the place of soil (P1 2.5): soil fraction 1 - n0 - a, water n0, e = (n0 +
// a) / (1 - n0 - a), i_cr = (G_s - 1) / (1 + e).
namespace
{
  // The zone of the two gas tests: within 0.1 m downstream of the pile,
  // above z = -0.1 m.
  bool
  in_gas_zone(const double x, const double z)
  {
    return x > 0 && x < 0.1 && z > -0.1 && z < 0;
  }

  // Air content a, Young-Laplace excess and gas amount [mol/m^3] in the
  // cells whose centre lies in the zone.
  coupling::HandOffGas
  zone_gas(const dealii::DoFHandler<2> &dh,
           const double                 a,
           const double                 excess,
           const double                 moles)
  {
    coupling::HandOffGas gas;
    gas.air_content.assign(dh.get_triangulation().n_active_cells(), 0.0);
    gas.excess_pressure = gas.air_content;
    gas.moles           = gas.air_content;
    for (const auto &cell : dh.active_cell_iterators())
      if (in_gas_zone(cell->center()[0], cell->center()[1]))
        {
          const auto k           = cell->active_cell_index();
          gas.air_content[k]     = a;
          gas.excess_pressure[k] = excess;
          gas.moles[k]           = moles;
        }
    return gas;
  }

  /** The region the criterion picks on @p tank at a prism FS of 0.93 with
   *  the bubble field's gas @p gas (its cells' FS lowered by the gas). */
  void
  region_with_gas(SteadyTank                       &tank,
                  const coupling::StagedParameters &staged,
                  const coupling::HandOffGas       &gas,
                  coupling::HandOffRegion          &r)
  {
    ASSERT_TRUE(coupling::find_hand_off_region(tank.problem,
                                               tank.p,
                                               staged,
                                               0.93,
                                               r,
                                               &gas));
  }
} // namespace

TEST(StagedHandOff, SeedsTheBubbleFieldsGasAsAirParticles)
{
  const auto   c = staged_case();
  SteadyTank   tank(c, 0.13);
  const auto   staged = any_face_fem_start(c);
  const auto  &dh     = tank.problem.get_dof_handler();
  const double a = 0.05, excess = 150.0;
  const auto   gas     = zone_gas(dh, a, excess, 2.0);
  const auto   in_zone = in_gas_zone;
  ASSERT_TRUE(gas.any());

  // The criterion: without gas the local FS is i_cr0 / i_up; with it the
  // cells of the zone have (1 - n0 - a) / (1 - n0) of it, and the smallest
  // FS of the tank lies in the zone (next to the pile's downstream face).
  coupling::HandOffRegion r0, r;
  ASSERT_TRUE(
    coupling::find_hand_off_region(tank.problem, tank.p, staged, 0.93, r0));
  ASSERT_TRUE(coupling::find_hand_off_region(tank.problem,
                                             tank.p,
                                             staged,
                                             0.93,
                                             r,
                                             &gas));
  const double e0 = 0.97 - 0.14 * (0.97 - 0.60), n0 = e0 / (1 + e0);
  EXPECT_NEAR(r.min_local_fs / r0.min_local_fs, (1 - n0 - a) / (1 - n0), 1e-9);
  EXPECT_GT(r.low_fs_area, r0.low_fs_area);

  const auto s =
    coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r, &gas);
  int water = -1, air = -1, soil = -1;
  for (std::size_t k = 0; k < s.phases.size(); ++k)
    {
      if (s.phases[k].model == sph::PhaseModel::tait_water)
        water = int(k);
      if (s.phases[k].model == sph::PhaseModel::ideal_gas)
        air = int(k);
      if (s.phases[k].is_soil())
        soil = int(k);
    }
  ASSERT_GE(water, 0);
  ASSERT_GE(air, 0);
  ASSERT_GE(soil, 0);
  // Gas volume: a over the zone on the mesh; the gas particles' pore
  // volume, n m / rho = (n0 + a) dp^2 each, to within one particle.
  const double dp = c.sph().dp;
  EXPECT_GT(s.mass.gas_mesh, 0.0);
  EXPECT_NEAR(s.mass.gas_particles, s.mass.gas_mesh, (n0 + a) * dp * dp * 1.01);
  // Soil and water mass within 1 % of the mesh's (the soil's with 1 - n0 - a
  // in the zone).
  EXPECT_LT(std::abs(s.mass.soil_error()), 0.01);
  EXPECT_LT(std::abs(s.mass.water_error()), 0.01);
  const auto &ps      = s.particles;
  unsigned    n_gas   = 0;
  double      worst_p = 0;
  bool        gas_out = false;
  bool        soil_ok = true;
  for (std::size_t i = 0; i < ps.size(); ++i)
    {
      if (ps.kind[i] != sph::ParticleKind::fluid)
        continue;
      const double x = ps.x[i][0], z = ps.x[i][1];
      if (ps.phase[i] == air)
        {
          ++n_gas;
          gas_out = gas_out || !in_zone(x, z);
          double               psi;
          dealii::Tensor<1, 2> g;
          ASSERT_TRUE(tank.problem.evaluate(dealii::Point<2>(x, z), psi, g));
          // Young-Laplace: u_a = u_w + 2 S_t / R_b.
          worst_p =
            std::max(worst_p, std::abs(ps.p[i] - (1000 * 9.81 * psi + excess)));
          // Boyle (the SPH's gas law at that pressure): rho = n rho_a(u_a).
          EXPECT_NEAR(ps.rho[i],
                      (n0 + a) * s.phases[air].density(ps.p[i], 0.0),
                      1e-9);
        }
      if (ps.phase[i] == soil)
        {
          const bool   zone = in_zone(x, z);
          const double nc   = zone ? n0 + a : n0;
          // (cells and lattice sites: a site takes the cell of its centre)
          if (std::abs(ps.porosity[i] - nc) > 1e-9 && std::abs(x - 0.02) > dp &&
              std::abs(x - 0.1) > dp && std::abs(z + 0.1) > dp)
            soil_ok = false;
        }
    }
  EXPECT_GT(n_gas, 5u);
  EXPECT_FALSE(gas_out);
  EXPECT_TRUE(soil_ok);
  EXPECT_LT(worst_p, 1e-6);
  std::cout << n_gas << " gas particles, gas volume " << s.mass.gas_particles
            << " m^2 (mesh " << s.mass.gas_mesh << "), soil mass error "
            << s.mass.soil_error() << ", water " << s.mass.water_error()
            << "\n";
}

// The seeding of the original ground (a moved mesh's) on a mesh that did
// not move is the seeding of the mesh as it is: the same particles, phases,
// pressures and densities (the gas lattice of the bubble field's zone
// included) and the same masses, computed through the original geometry's
// lattices instead of the cells'.
TEST(StagedHandOff, OriginalGroundOfAnUnmovedMeshSeedsAsTheMesh)
{
  const auto              c = staged_case();
  SteadyTank              tank(c, 0.13);
  const auto              staged = any_face_fem_start(c);
  const auto             &dh     = tank.problem.get_dof_handler();
  const auto              gas    = zone_gas(dh, 0.05, 150.0, 2.0);
  coupling::HandOffRegion r;
  ASSERT_NO_FATAL_FAILURE(region_with_gas(tank, staged, gas, r));
  const std::vector<dealii::Point<2>> original =
    dh.get_triangulation().get_vertices();
  const auto a =
    coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r, &gas);
  const auto b = coupling::seed_hand_off(tank.problem,
                                         tank.p,
                                         c.sph(),
                                         staged,
                                         r,
                                         &gas,
                                         &original);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  unsigned n_gas = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    {
      ASSERT_EQ(a.particles.phase[i], b.particles.phase[i]) << i;
      EXPECT_NEAR(a.particles.p[i], b.particles.p[i], 1e-9) << i;
      EXPECT_NEAR(a.particles.rho[i], b.particles.rho[i], 1e-9) << i;
      EXPECT_NEAR(a.particles.porosity[i], b.particles.porosity[i], 1e-12);
      n_gas += a.air_phase >= 0 && a.particles.phase[i] == a.air_phase;
    }
  EXPECT_GT(n_gas, 0u);
  const auto near = [](const double x, const double y) {
    return std::abs(x - y) <= 1e-10 * std::max(1.0, std::abs(x));
  };
  EXPECT_TRUE(near(a.mass.soil_mesh, b.mass.soil_mesh));
  EXPECT_TRUE(near(a.mass.pore_water_mesh, b.mass.pore_water_mesh));
  EXPECT_TRUE(near(a.mass.gas_mesh, b.mass.gas_mesh));
  EXPECT_TRUE(near(a.mass.gas_moles_mesh, b.mass.gas_moles_mesh));
  EXPECT_TRUE(near(a.mass.wall_volume, b.mass.wall_volume));
}

// Particles -> mesh for the gas (map_gas_back): the bubble field's gas
// moves with the SPH's air particles relative to the soil.  The zone's gas
// as above, 2 mol/m^3 (about a = 0.05 at 1 atm and 20 degC, a p / (R T)).
// The air particles carry the region's gas amount exactly (each its mass
// times gas_moles_per_kg).  Moved with the soil, or by 0.1 mm (within their
// cells), nothing changes; lifted out of the ground their gas escapes;
// moved 20 mm down through the soil, the gas goes down by 20 mm and the
// total is kept; the slip is taken at the mesh soil's conductivity over the
// SPH soil's (the case's 1e-2 m/s against 8.5e-5: 20 mm -> 0.17 mm).
TEST(StagedHandOff, MapsTheAirParticlesMovesBackToTheBubbleField)
{
  const auto              c = staged_case();
  SteadyTank              tank(c, 0.13);
  const auto              staged = any_face_fem_start(c);
  const auto             &dh     = tank.problem.get_dof_handler();
  const double            moles  = 2.0;
  const auto              gas    = zone_gas(dh, 0.05, 150.0, moles);
  coupling::HandOffRegion r;
  ASSERT_NO_FATAL_FAILURE(region_with_gas(tank, staged, gas, r));
  const auto s =
    coupling::seed_hand_off(tank.problem, tank.p, c.sph(), staged, r, &gas);
  ASSERT_GE(s.air_phase, 0);
  ASSERT_GT(s.gas_moles_per_kg, 0);
  int soil = -1;
  for (std::size_t k = 0; k < s.phases.size(); ++k)
    if (s.phases[k].is_soil())
      soil = int(k);
  ASSERT_GE(soil, 0);
  std::map<std::uint32_t, sph::Vec<2>> x0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (s.particles.kind[i] == sph::ParticleKind::fluid &&
        s.particles.phase[i] == soil)
      x0[s.particles.id[i]] = s.particles.x[i];
  // The region's gas on the mesh: moles x the zone's area in the region,
  // the same lattice as the gas volume a x area.
  EXPECT_NEAR(s.mass.gas_moles_mesh / moles,
              s.mass.gas_mesh / 0.05,
              1e-12 * s.mass.gas_mesh / 0.05);
  const auto parcels0 =
    coupling::gas_parcels(s.particles, s.air_phase, s.gas_moles_per_kg);
  ASSERT_GT(parcels0.size(), 5u);
  double carried = 0;
  for (const auto &p : parcels0)
    carried += p.second.amount;
  EXPECT_NEAR(carried, s.mass.gas_moles_mesh, 1e-12 * carried);

  double field_total = 0;
  for (const auto &cell : dh.active_cell_iterators())
    field_total += gas.moles[cell->active_cell_index()] * cell->measure();
  const double h = c.sph().h_factor * c.sph().dp;
  // The slip is mapped at the mesh soil's conductivity over the SPH's:
  // geometry first (the same conductivity), then the case's SPH soil.
  const double k_mesh = tank.problem.soil(dh.begin_active()->material_id())
                          .saturated_conductivity[1];
  double     k_sph = k_mesh;
  const auto moved = [&](const double dx, const double dz, const bool all) {
    auto ps = s.particles;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == sph::ParticleKind::fluid &&
          (ps.phase[i] == s.air_phase || (all && ps.phase[i] == soil)))
        ps.x[i] += sph::Vec<2>(dx, dz);
    auto   parcels = parcels0;
    auto   g       = coupling::map_gas_back(tank.problem,
                                    gas.moles,
                                    parcels,
                                    ps,
                                    s.air_phase,
                                    soil,
                                    x0,
                                    h,
                                    k_sph);
    double sum = 0, lost = 0;
    for (const auto &cell : dh.active_cell_iterators())
      {
        const auto k = cell->active_cell_index();
        sum += g.change[k];
        lost = std::max(lost, -(gas.moles[k] * cell->measure() + g.change[k]));
      }
    EXPECT_NEAR(sum, -g.escaped, 1e-12 * carried);
    EXPECT_LE(lost, 1e-15); // no cell below zero gas
    EXPECT_EQ(g.short_of_gas, 0.0);
    return g;
  };
  // With the soil, 0.15 m downstream: the gas stays in its cells.
  {
    const auto g = moved(0.15, 0.0, true);
    EXPECT_EQ(g.moved, 0.0);
    EXPECT_EQ(g.escaped, 0.0);
  }
  // 0.1 mm through the soil: every cell centre stays in its cell.
  {
    const auto g = moved(1e-4, 0.0, false);
    EXPECT_EQ(g.moved, 0.0);
    EXPECT_EQ(g.escaped, 0.0);
  }
  // Lifted 0.3 m out of the ground: the particles' amount escapes.
  {
    const auto g = moved(0.0, 0.3, false);
    EXPECT_NEAR(g.left_ground, carried, 1e-12 * carried);
    EXPECT_NEAR(g.escaped, carried, 1e-9 * carried);
    EXPECT_EQ(g.moved, 0.0);
  }
  // 20 mm down through the soil: the gas it moves between cells goes down
  // by 20 mm (to within the size of its cells), the total stays.
  {
    const auto g = moved(0.0, -0.02, false);
    EXPECT_GT(g.moved, 0.5 * carried);
    EXPECT_EQ(g.escaped, 0.0);
    EXPECT_EQ(g.left_ground, 0.0);
    double shift = 0, size = 0;
    for (const auto &cell : dh.active_cell_iterators())
      {
        const auto k = cell->active_cell_index();
        shift += g.change[k] * cell->center()[1];
        if (g.change[k] != 0.0)
          size = std::max(size, cell->diameter());
      }
    EXPECT_NEAR(shift / g.moved, -0.02, size);
    std::cout << "20 mm down: moved " << g.moved << " mol/m, its centre by "
              << shift / g.moved << " m (cells up to " << size << " m)\n";
  }
  // The case's SPH soil, k = 1e-2 against the mesh's 8.5e-5 m/s: the same
  // 20 mm slip is 0.17 mm on the mesh, within the cells; lifted out of the
  // ground the gas still escapes.
  k_sph = s.phases[soil].permeability;
  ASSERT_NEAR(k_mesh / k_sph, 8.5e-5 / 1e-2, 1e-12);
  {
    const auto g = moved(0.0, -0.02, false);
    EXPECT_EQ(g.moved, 0.0);
    EXPECT_EQ(g.escaped, 0.0);
  }
  {
    const auto g = moved(0.0, 0.3, false);
    EXPECT_NEAR(g.escaped, carried, 1e-9 * carried);
  }
  std::cout << parcels0.size() << " air particles carry " << carried
            << " mol/m of the field's " << field_total << " mol/m\n";
}

// The staged holding test L-2 with the FEM's bubble field
// (apps/cases/staged_holding_L-2_bubbles.prm), its SPH holds cut to 2 ms
// for the test's time: under the held head (dH = 120 mm) the bubbles lower
// Terzaghi's prism FS (i_cr with the bubbles, P1 eq. 2.5.1), the first
// hand-off comes when it reaches 1, a further one each time it has fallen
// by the decrement 0.01 more; each seeds the bubble field's gas, and a
// two-way exchange in each hold advances the field with the FEM's step and
// maps the air particles' moves back (map_gas_back).  Measured (holds of
// 2 ms): hand-offs at 6 h (FS 0.99987, gas 1.8e-5 m^2: no whole air
// particle), 18 h (FS 0.98969, 5.3e-5 m^2, one air particle) and 33 h (FS
// 0.97912, 9.7e-5 m^2, two).
TEST(StagedHolding, BubblesStartHandOffsAtTheHeldHeadAsTheFSFalls)
{
  const auto c = staged_case(
    [](std::string t) {
      return std::regex_replace(t,
                                std::regex("set Hold time               = 0.8"),
                                "set Hold time               = 0.002\n"
                                "  set Exchange interval = 0.001");
    },
    "staged_holding_L-2_bubbles.prm");
  ASSERT_TRUE(c.bubble_field().enabled);
  ASSERT_NEAR(c.staged().hold_time, 0.002, 1e-12);
  const fs::path dir = scratch("holding");
  RunDirectory   run(dir, "staged", "test");
  coupling::run_case(c, run, MPI_COMM_SELF);
  const auto &res = run.results();
  const auto &h   = res.at("staged_handoffs");
  ASSERT_GE(h.size(), 2u);
  // An SPH air particle holds the pore volume (n0 + a) dp^2 < 0.5 dp^2.
  const double dp = c.sph().dp, particle = 0.5 * dp * dp;
  double       fs_before = 1.0 + 1e-9, gas_before = 0;
  for (std::size_t k = 0; k < h.size(); ++k)
    {
      const auto &x = h[k];
      EXPECT_NEAR(x.at("delta_H_m").get<double>(), 0.12, 1e-9);
      const double fs = x.at("prism_safety_factor").get<double>();
      EXPECT_LE(fs, fs_before - (k > 0 ? 0.01 : 0.0));
      EXPECT_FALSE(x.at("sph_failed").get<bool>());
      const double gm = x.at("gas_volume_mesh_m2").get<double>();
      const double gp = x.at("gas_volume_particles_m2").get<double>();
      EXPECT_GT(gm, gas_before); // the gas grows over the hours
      EXPECT_NEAR(gp, gm, particle);
      EXPECT_LT(std::abs(x.at("soil_mass_error").get<double>()), 0.01);
      EXPECT_LT(std::abs(x.at("water_mass_error").get<double>()), 0.01);
      // The air particles carry the region's gas amount exactly; mapped
      // back (map_gas_back), the field loses at most what they carry, and
      // only what left the ground.
      const double nm = x.at("gas_mesh_mol").get<double>();
      const double np = x.at("gas_particles_mol").get<double>();
      const double nb = x.at("gas_mapped_back_mol").get<double>();
      EXPECT_GT(nm, 0.0);
      if (gp > 0)
        EXPECT_NEAR(np, nm, 1e-12 * nm);
      else
        EXPECT_EQ(np, 0.0);
      EXPECT_LE(nb, 1e-15);
      EXPECT_GE(nb, -np * (1 + 1e-12));
      EXPECT_EQ(x.at("gas_short_mol").get<double>(), 0.0);
      // The ground has hardly moved in 2 ms: the Kozeny-Carman factor,
      // from the SPH's change of its seeded porosity n0 + a, stays within
      // 3 % of 1 (measured 0.995-1.008, 0.989-1.014, 0.986-1.019: the
      // soil's porosity next to the air particles moves first); from the
      // bubble-free n0 it was KC(e(n0 + a)) / KC(e0) in the gas cells,
      // up to 1.044 at the first hand-off.
      const double kmin = x.at("conductivity_factor_min").get<double>();
      const double kmax = x.at("conductivity_factor_max").get<double>();
      EXPECT_GT(kmin, 0.97);
      EXPECT_LT(kmax, 1.03);
      // A two-way exchange at 0.001 s: a FEM step with the bubble field
      // advanced and the air particles' moves mapped back.
      EXPECT_EQ(x.at("exchanges").get<unsigned>(), 1u);
      EXPECT_EQ(x.at("failed_exchanges").get<unsigned>(), 0u);
      std::cout << "hand-off " << k + 1
                << " at t = " << x.at("fem_time_s").get<double>()
                << " s: prism FS " << fs << ", gas " << gm << " m^2 (particles "
                << gp << "), " << nm << " mol/m, on particles " << np
                << ", mapped back " << nb << ", out of the ground "
                << x.at("gas_out_of_ground_mol").get<double>() << ", moved "
                << x.at("gas_moved_mol").get<double>() << ", k factor " << kmin
                << " - " << kmax << "\n";
      fs_before  = fs;
      gas_before = gm;
    }
  // The bubble field's gas balance with the mapping back: generated =
  // stored + escaped (issue 6's 1e-6).
  const double g_gen = res.at("bubble_gas_generated_mol").get<double>();
  const double g_sto = res.at("bubble_gas_stored_mol").get<double>();
  const double g_esc = res.at("bubble_gas_escaped_mol").get<double>();
  ASSERT_GT(g_gen, 0);
  EXPECT_LT(std::abs(g_gen - g_sto - g_esc) / g_gen, 1e-6);
}

// The mesh moved with the ground (Staged / Move mesh): Terzaghi's prism
// (x in [0, D/2], z in [-D, 0], D = 50 mm) raised by 2 mm, as a prism
// heaves before it fails, given as the mapped-back cells' displacement.  A
// vertex whose cells all lie in the prism rises by 2 mm, one on the pile's
// slit, the tank's walls or floor stays, the ground surface outside the
// prism stays, no cell loses area beyond the move.  The FEM goes on on the
// moved mesh: a step converges, and the ground's nodes take the tailwater's
// head at their new height, psi = h_tail - z (the total-head condition).
// Towards a face of the region that cuts the mesh the move tapers linearly
// to zero.
TEST(StagedHandOff, MovesTheMeshWithTheGround)
{
  const auto  c = staged_case();
  SteadyTank  tank(c, 0.13);
  const auto &tria     = tank.problem.get_dof_handler().get_triangulation();
  const auto  in_prism = [](const dealii::Point<2> &x) {
    return x[0] > 0 && x[0] < 0.025 && x[1] > -0.05 && x[1] < 0;
  };
  std::vector<coupling::MappedCell> cells;
  for (const auto &cell : tria.active_cell_iterators())
    if (in_prism(cell->center()))
      {
        coupling::MappedCell m;
        m.cell = cell->active_cell_index();
        m.uz   = 0.002;
        cells.push_back(m);
      }
  ASSERT_GT(cells.size(), 2u);
  // the region reaching the mesh's sides and floor: no cut face, no taper
  const sph::Box whole{{-0.4, -0.3, 0}, {0.4, 0.2, 0}};
  const auto u = coupling::ground_displacement(tank.problem, cells, whole, 0.1);
  ASSERT_EQ(u.size(), tria.n_vertices());
  // a region cut at x = -0.02 m: the move tapers over 0.05 m towards it
  const sph::Box cut{{-0.02, -0.3, 0}, {0.4, 0.2, 0}};
  const auto     tapered =
    coupling::ground_displacement(tank.problem, cells, cut, 0.05);
  for (unsigned int k = 0; k < u.size(); ++k)
    EXPECT_NEAR(tapered[k][1],
                u[k][1] * std::clamp((tria.get_vertices()[k][0] + 0.02) / 0.05,
                                     0.0,
                                     1.0),
                1e-15);
  // which vertices have all their cells in the prism / touch it
  std::vector<int>  n_all(tria.n_vertices(), 0), n_in(tria.n_vertices(), 0);
  std::vector<bool> on_boundary(tria.n_vertices(), false);
  for (const auto &cell : tria.active_cell_iterators())
    {
      for (const auto v : cell->vertex_indices())
        {
          ++n_all[cell->vertex_index(v)];
          n_in[cell->vertex_index(v)] += in_prism(cell->center());
        }
      for (const auto f : cell->face_indices())
        if (cell->at_boundary(f))
          for (unsigned int v = 0; v < 2; ++v)
            on_boundary[cell->face(f)->vertex_index(v)] = true;
    }
  const std::vector<dealii::Point<2>> x0     = tria.get_vertices(); // a copy
  unsigned                            raised = 0, surface = 0;
  for (unsigned int k = 0; k < u.size(); ++k)
    {
      if (n_all[k] == 0)
        continue;
      const bool top  = std::abs(x0[k][1]) < 1e-9;
      const bool pile = std::abs(x0[k][0]) < 1e-9 && x0[k][1] > -0.05 - 1e-9;
      if (n_in[k] == 0 || pile || (on_boundary[k] && !top))
        {
          EXPECT_EQ(u[k].norm(), 0.0) << x0[k];
        }
      else if (n_in[k] == n_all[k])
        {
          EXPECT_NEAR(u[k][1], 0.002, 1e-15) << x0[k];
          ++raised;
          surface += top;
        }
      EXPECT_EQ(u[k][0], 0.0);
    }
  EXPECT_GT(raised, 2u);
  EXPECT_GT(surface, 0u);
  std::vector<double> area(tria.n_active_cells());
  for (const auto &cell : tria.active_cell_iterators())
    area[cell->active_cell_index()] = cell->measure();
  EXPECT_EQ(tank.problem.move_vertices(u), 1.0);
  for (unsigned int k = 0; k < u.size(); ++k)
    if (n_all[k] > 0)
      {
        EXPECT_NEAR(tria.get_vertices()[k][1], x0[k][1] + u[k][1], 1e-15);
      }
  double smallest = 1e9;
  for (const auto &cell : tria.active_cell_iterators())
    smallest =
      std::min(smallest, cell->measure() / area[cell->active_cell_index()]);
  EXPECT_GT(smallest, 0.9);
  // the FEM on the moved mesh: the downstream surface's total head is the
  // tailwater's, 0.03 m above the ground's original level z = 0
  ASSERT_TRUE(tank.problem.step(1.0).converged);
  unsigned checked = 0;
  for (unsigned int k = 0; k < u.size(); ++k)
    if (u[k][1] > 0 && std::abs(x0[k][1]) < 1e-9) // raised ground
      {
        double                 psi;
        dealii::Tensor<1, 2>   g;
        const dealii::Point<2> p = tria.get_vertices()[k];
        ASSERT_TRUE(tank.problem.evaluate(p, psi, g));
        EXPECT_NEAR(psi, 0.03 - p[1], 1e-9) << p;
        ++checked;
      }
  EXPECT_GT(checked, 0u);
  std::cout << cells.size() << " prism cells raised 2 mm: " << raised
            << " vertices moved (" << surface << " on the ground), smallest "
            << "area ratio " << smallest << "\n";

  // A later hand-off seeds the original ground again and measures its
  // particles' displacement from there: its mapping back puts the mesh at
  // the original vertices plus its own displacement, not on top of the
  // first one's.  The same 2 mm again moves nothing; 1 mm takes the prism
  // down to 1 mm above its original place; a mapping that reaches no
  // vertex moves none.
  std::vector<dealii::Tensor<1, 2>> moved = u;
  std::vector<bool>                 reached;
  const auto                        again =
    coupling::ground_displacement(tank.problem, cells, whole, 0.1, &reached);
  const auto none = coupling::mesh_move_step(again, moved, reached);
  for (const auto &s : none)
    EXPECT_EQ(s.norm(), 0.0);
  std::vector<coupling::MappedCell> half;
  for (auto m : cells)
    {
      m.uz = 0.001;
      half.push_back(m);
    }
  const auto target =
    coupling::ground_displacement(tank.problem, half, whole, 0.1, &reached);
  for (unsigned int k = 0; k < u.size(); ++k)
    EXPECT_EQ(reached[k], n_in[k] > 0) << x0[k];
  const auto step = coupling::mesh_move_step(target, moved, reached);
  EXPECT_EQ(tank.problem.move_vertices(step), 1.0);
  for (unsigned int k = 0; k < u.size(); ++k)
    {
      moved[k] += step[k];
      if (n_all[k] > 0)
        {
          EXPECT_NEAR(tria.get_vertices()[k][1],
                      x0[k][1] + target[k][1],
                      1e-15);
          EXPECT_NEAR(moved[k][1], target[k][1], 1e-15);
          if (n_in[k] == n_all[k] && u[k][1] > 0)
            {
              EXPECT_NEAR(moved[k][1], 0.001, 1e-15) << x0[k];
            }
        }
    }
  // vertices no mapped cell reaches keep their move
  std::vector<bool>                 not_reached(u.size(), false);
  std::vector<dealii::Tensor<1, 2>> zero(u.size());
  for (const auto &s : coupling::mesh_move_step(zero, moved, not_reached))
    EXPECT_EQ(s.norm(), 0.0);
  EXPECT_THROW(coupling::mesh_move_step(zero, moved, {}),
               std::invalid_argument);
}

// The two-way exchange in a staged run: the loose case's first hand-off
// (125 mm) held 0.1 s with an exchange every 0.03 s.  Three exchanges, each
// a converged FEM step of 0.03 s at the hand-off's heads (the FEM's time
// goes on by the hold), each changing the cut faces' heads by less than a
// millimetre (the ground at rest: 0.78 mm of uplift in 0.8 s), and the
// hold still stands; with Move mesh the mesh follows the ground (each vertex
// by less than 2 mm, the whole move applied).
TEST(StagedSheetPile, TwoWayExchangesDuringAHold)
{
  const auto c = staged_case([](std::string t) {
    return std::regex_replace(t,
                              std::regex("set Hold time               = 0.8"),
                              "set Hold time = 0.1\n  set Exchange interval = "
                              "0.03\n  set Maximum hand-offs = 1\n  set "
                              "Move mesh = true");
  });
  ASSERT_NEAR(c.staged().exchange_interval, 0.03, 1e-12);
  ASSERT_TRUE(c.staged().move_mesh);
  const fs::path dir = scratch("exchange");
  RunDirectory   run(dir, "staged", "test");
  coupling::run_case(c, run, MPI_COMM_SELF);
  const auto &res = run.results();
  const auto &h   = res.at("staged_handoffs");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].at("exchanges").get<unsigned>(), 3u);
  EXPECT_EQ(h[0].at("failed_exchanges").get<unsigned>(), 0u);
  EXPECT_FALSE(h[0].at("sph_failed").get<bool>());
  // the mesh moved with the ground, by less than its uplift allows
  const double move = h[0].at("max_mesh_move_m").get<double>();
  EXPECT_GT(move, 0.0);
  EXPECT_LT(move, 2e-3);
  EXPECT_EQ(h[0].at("mesh_move_fraction").get<double>(), 1.0);
  const double  t0 = h[0].at("fem_time_s").get<double>();
  std::ifstream in(dir / "handoff_01_exchanges.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  int         rows = 0;
  while (std::getline(in, line))
    {
      if (line.empty() || line[0] == '#' || line[0] == 's')
        continue; // comment, header
      std::vector<double> v;
      std::stringstream   ls(line);
      std::string         item;
      while (std::getline(ls, item, ','))
        v.push_back(std::stod(item));
      ASSERT_EQ(v.size(), 8u) << line;
      ++rows;
      EXPECT_NEAR(v[0], 0.03 * rows, 1e-9);      // SPH time
      EXPECT_NEAR(v[1], t0 + 0.03 * rows, 1e-6); // FEM time
      EXPECT_EQ(v[2], 1.0);                      // converged
      EXPECT_GE(v[4], 5.0);                      // segments updated
      EXPECT_LT(v[5], 1e-3);                     // max head change [m]
      EXPECT_GT(v[5], 0.0);
    }
  EXPECT_EQ(rows, 3);

  // The last state's CSV: the pore water's heads p / (rho_w g) + z lie
  // between the tailwater's and the upstream level (steady seepage takes
  // its extremes on the boundary; 5 mm for the SPH's pressure noise), and
  // the soil's effective stress is compressive (the cohesionless cone).
  std::ifstream fin(dir / "handoff_01_particles_final.csv");
  ASSERT_TRUE(fin.good());
  std::vector<std::string> header;
  const double             up = h[0].at("sph_upstream_level_m").get<double>(),
               tail           = h[0].at("sph_tailwater_level_m").get<double>();
  int soil = 0, pore = 0;
  while (std::getline(fin, line))
    {
      if (line.empty() || line[0] == '#')
        continue;
      const std::vector<std::string> v = csv_fields(line);
      if (header.empty())
        {
          header = v;
          continue;
        }
      ASSERT_EQ(v.size(), header.size()) << line;
      if (v[5] != "fluid")
        continue;
      const double z = std::stod(v[1]), p = std::stod(v[6]);
      if (v[4] == "soil")
        {
          ++soil;
          EXPECT_LE(std::stod(v[10]), 1e-9) << line;
          EXPECT_LE(std::stod(v[9]), 1e-9) << line;
        }
      else if (v[4] == "water" && z < -0.02)
        {
          ++pore;
          const double head = p / (1000.0 * 9.81) + z;
          EXPECT_GT(head, tail - 5e-3) << line;
          EXPECT_LT(head, up + 5e-3) << line;
        }
    }
  EXPECT_EQ(header,
            (std::vector<std::string>{"x_m",
                                      "z_m",
                                      "vx_m_per_s",
                                      "vz_m_per_s",
                                      "phase",
                                      "kind",
                                      "pressure_Pa",
                                      "density_kg_per_m3",
                                      "porosity",
                                      "stress_xx_Pa",
                                      "stress_zz_Pa",
                                      "stress_xz_Pa"}));
  EXPECT_GT(soil, 1000);
  EXPECT_GT(pore, 1000);
}

namespace
{
  /** One scheduled hand-off of the loose tank at FEM time 10 s (dH = 50
   *  mm, Terzaghi's prism FS far above 1), held 0.4 s, with the region
   *  [-0.1, 0.4] x [z0, 0] m: its bottom a cut face z0 below the ground. */
  nlohmann::json
  low_head_hand_off(const double       z0,
                    const std::string &name,
                    const bool         ceiling_continuation = true)
  {
    const auto     c   = staged_case([z0, ceiling_continuation](std::string t) {
      if (!ceiling_continuation)
        t = std::regex_replace(
          t,
          std::regex("set Pore water filter interval = 20"),
          "set Pore water filter interval = 20\n    set Soil stress "
                "continued into ceilings = false");
      t = std::regex_replace(t,
                             std::regex("set Criterion               = prism"),
                             "set Criterion = time\n  set Hand-off time = 10");
      t = std::regex_replace(
        t,
        std::regex("set Hold time               = 0.8"),
        "set Hold time = 0.4\n  set Cut faces = any\n  set Region = -0.1," +
          std::to_string(z0) + " ; 0.4,0\n  set Maximum hand-offs = 1");
      return std::regex_replace(t,
                                std::regex("set End time = 7200"),
                                "set End time = 20");
    });
    const fs::path dir = scratch(name);
    RunDirectory   run(dir, "staged", "test");
    coupling::run_case(c, run, MPI_COMM_SELF);
    const auto &res = run.results();
    const auto &h   = res.at("staged_handoffs");
    EXPECT_EQ(h.size(), 1u);
    return h.empty() ? nlohmann::json() : h[0];
  }
} // namespace

namespace
{
  /** The largest speed of a soil particle in a hand-off's last state
   *  (handoff_NN_particles_final.csv in @p dir) [m/s]. */
  double
  final_soil_speed(const fs::path &dir)
  {
    std::ifstream in(dir / "handoff_01_particles_final.csv");
    EXPECT_TRUE(in.good()) << dir;
    std::string line;
    double      vmax   = 0;
    bool        header = true;
    while (std::getline(in, line))
      {
        if (line.empty() || line[0] == '#')
          continue;
        if (header)
          {
            header = false; // x_m,z_m,vx,vz,phase,kind,...
            continue;
          }
        const std::vector<std::string> v = csv_fields(line);
        if (v.size() > 5 && v[4] == "soil" && v[5] == "fluid")
          vmax = std::max(vmax, std::hypot(std::stod(v[2]), std::stod(v[3])));
      }
    return vmax;
  }
} // namespace

// A region cut 0.2 m below the ground (0.15 m below the pile's tip) at dH
// = 50 mm stands: uplift 0.49 mm in 0.4 s, no failure, and the soil at rest
// everywhere: its fastest particle at 0.002 m/s at 0.4 s (measured 25
// December, dp = 10 mm).  Before the pressure layers' particles had their
// depth beyond the face (Solver::wall_pressure(), for the Morris / Takeda
// extrapolation that the soil's stress and viscosity apply to walls), the
// soil's row on the bottom cut face rattled: alternating vertical speeds
// from the upstream corner at 0.002 s, up to 0.083 m/s along the row by 0.4
// s (0.43 mm of uplift then).
TEST(StagedSheetPile, DeepCutRegionStandsAtALowHead)
{
  const auto h = low_head_hand_off(-0.2, "low_deep");
  ASSERT_FALSE(h.is_null());
  EXPECT_NEAR(h.at("delta_H_m").get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(h.at("region_m")[1].get<double>(), -0.2, 1e-9);
  EXPECT_FALSE(h.at("sph_failed").get<bool>());
  EXPECT_LT(h.at("sph_max_uplift_m").get<double>(), 1e-3);
  EXPECT_LT(final_soil_speed(scratch("low_deep")), 0.01);
}

// The same 0.15 m below the ground (0.1 m below the tip): it stands in its
// 0.4 s, uplift 0.44 mm (measured 25 December).  Before the layers' depth
// (above) the ground "failed" at 0.17 s by a burst of the soil under the
// pile's tip (tip speed 0.27 m/s at 0.01 s, 3.4 m/s at 0.16 s; uplift 2.7
// mm).  Not yet a region to use: held 0.8 s the tip bursts at 0.38-0.42 s
// (7 m/s; the prism's 2 mm uplift at 0.43 s) after speeds below 1 mm/s from
// 0.3 s, where without the soil's stress continued into the pile's bottom
// face (the test below) it stands the 0.8 s, speeds falling to 0.2-0.5
// mm/s.  Before the layers' depth, the burst under the tip had started with
// a soil particle there drifting up into the gap (2.2 mm below the face at
// 0.13 s, its lattice row 5 mm) while its neighbours reached the tension
// cut-off, and neither the cut face's type, its segments (1 or 3 dp), the
// start-up nor the time step changed it (22 December).
TEST(StagedSheetPile, ShallowCutRegionStandsAtALowHead)
{
  const auto h = low_head_hand_off(-0.15, "low_shallow");
  ASSERT_FALSE(h.is_null());
  EXPECT_FALSE(h.at("sph_failed").get<bool>());
  EXPECT_LT(h.at("sph_max_uplift_m").get<double>(), 1e-3);
}

// The same with the pile's bottom face carrying the soil particle's own
// (mirrored) stress instead of the continued one (`Soil stress continued
// into ceilings = false`): it stands, uplift 0.44 mm in 0.4 s, the tip at
// 0.5 mm/s at 0.4 s (measured 25 December; before the layers' depth 0.37
// mm and 0.003-0.015 m/s, 22 December), and held 0.8 s it stands too.  Not
// yet the default: the loose case's `Cut faces = any` region (the prism
// dilated, [-0.1, 0.125] x [-0.15, 0] m) fails at its first hand-off, 125
// mm, at 0.66 s (at 0.16 s with the continuation), where the full domain
// stands; its cut faces carry the heads of the FEM's slit pile, not of the
// SPH's 40 mm pile (README, "The FEM's pile and the SPH's"), and the
// shipped sheet-pile results were measured with the continuation.
TEST(StagedSheetPile,
     ShallowCutRegionStandsAtALowHeadWithoutCeilingContinuation)
{
  const auto h = low_head_hand_off(-0.15, "low_shallow_ceiling", false);
  ASSERT_FALSE(h.is_null());
  EXPECT_NEAR(h.at("region_m")[1].get<double>(), -0.15, 1e-9);
  EXPECT_FALSE(h.at("sph_failed").get<bool>());
  EXPECT_LT(h.at("sph_max_uplift_m").get<double>(), 1e-3);
}

TEST(StagedSheetPile, FailsWithinTenPercentOfTheExperiment)
{
  // The shipped case, its first hand-offs left out for the test's time:
  // hand-offs from FS 0.9 (135 mm) on, not 1 (125 mm; 125 and 130 mm stand
  // as 135 does, see the case's header); the mesh moved with the ground
  // (the shipped case's heads, README: Moving the mesh).
  const auto c = staged_case([](std::string t) {
    t = std::regex_replace(t,
                           std::regex("set Write snapshots = true"),
                           "set Write snapshots = false");
    t = std::regex_replace(t,
                           std::regex("set Buffer                  = 0.1"),
                           "set Buffer = 0.1\n  set Move mesh = true");
    return std::regex_replace(t,
                              std::regex("set Safety factor threshold = 1"),
                              "set Safety factor threshold = 0.9");
  });
  ASSERT_TRUE(c.staged().move_mesh);
  const fs::path dir = scratch("run");
  RunDirectory   run(dir, "staged", "test");
  coupling::run_case(c, run, MPI_COMM_SELF);
  const auto &res = run.results();
  ASSERT_TRUE(res.at("staged_ground_failed").get<bool>());
  const auto &h = res.at("staged_handoffs");
  ASSERT_GE(h.size(), 1u);
  // The first hand-off: the first 5 mm step at which the FEM's plain
  // Terzaghi prism FS has fallen below 0.9 (FS = 121 mm / dH).
  EXPECT_NEAR(h[0].at("delta_H_m").get<double>(), 0.135, 1e-9);
  EXPECT_LE(h[0].at("prism_safety_factor").get<double>(), 0.9);
  for (const auto &x : h)
    {
      EXPECT_LT(std::abs(x.at("soil_mass_error").get<double>()), 0.01);
      EXPECT_LT(std::abs(x.at("water_mass_error").get<double>()), 0.01);
    }
  const double dH = res.at("staged_delta_H_at_failure_m").get<double>();
  std::cout << "Staged sheet pile (loose): " << h.size()
            << " hand-offs, failed at dH = " << dH
            << " m (seed 0.142 m; full-domain SPH: stands 0.145, fails "
               "0.150), SPH "
            << res.at("staged_sph_wall_s").get<double>() << " s of "
            << res.at("staged_wall_s").get<double>() << " s\n";
  EXPECT_NEAR(dH, 0.142, 0.10 * 0.142);
  // Every hand-off before the failing one stood.  The mesh moves with the
  // ground: each time to the latest hold's ground (2.4-2.7 mm at most in
  // the case's run from 125 mm), not to the sum of the holds' moves, which
  // grew by each hold's own settling.
  for (std::size_t k = 0; k + 1 < h.size(); ++k)
    {
      EXPECT_FALSE(h[k].at("sph_failed").get<bool>());
      EXPECT_GT(h[k].at("max_mesh_move_m").get<double>(), 0.0);
      EXPECT_LT(h[k].at("max_mesh_move_m").get<double>(), 4e-3);
    }
  // Within 5 % of the full-domain SPH's failing head (issue target).
  EXPECT_LE(std::abs(dH / 0.150 - 1), 0.05);
}

TEST(StagedCaseFile, BadStagedEntriesAreNamed)
{
  const auto error = [](const std::string &from, const std::string &to) {
    try
      {
        staged_case([&](std::string t) {
          return std::regex_replace(t, std::regex(from), to);
        });
      }
    catch (const coupling::CaseError &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  auto m = error("set Hold time               = 0.8", "set Hold time = 0");
  EXPECT_NE(m.find("Staged/Hold time"), std::string::npos) << m;
  m = error("set Buffer                  = 0.1",
            "set Buffer = 0.1\n  set Region = 0.1,0 ; 0,1");
  EXPECT_NE(m.find("Staged/Region"), std::string::npos) << m;
  EXPECT_NE(m.find("x1 > x0"), std::string::npos) << m;
  m = error("-0.02,-0.05 ; 0.02,0.5", "-0.02,-0.05 ; 0.02");
  EXPECT_NE(m.find("Staged/Wall boxes"), std::string::npos) << m;
  m = error("set Criterion               = prism", "set Criterion = sometimes");
  EXPECT_NE(m.find("Criterion"), std::string::npos) << m;
}

// A given region off the mesh is refused once the mesh is read, before the
// FEM marches (it had failed only at its hand-off, with a message about a
// region "smaller than 4 particle spacings").
TEST(StagedCaseFile, ARegionOffTheMeshIsRefusedBeforeTheFemRuns)
{
  const auto     c   = staged_case([](std::string t) {
    return std::regex_replace(t,
                              std::regex("set Buffer                  = 0.1"),
                              "set Buffer = 0.1\n  set Region = 5,5 ; 6,6");
  });
  const fs::path dir = scratch("region_off_mesh");
  RunDirectory   run(dir, "staged", "test");
  try
    {
      coupling::run_case(c, run, MPI_COMM_SELF);
      ADD_FAILURE() << "a region off the mesh ran";
    }
  catch (const std::exception &e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("Staged/Region"), std::string::npos) << m;
      EXPECT_NE(m.find("lies outside the mesh"), std::string::npos) << m;
    }
  EXPECT_FALSE(fs::exists(dir / "fem_boundary_fluxes.csv"));
}

// `seepfail compare` holds the full-domain SPH's reservoir at tailwater + dH:
// the water box above the ground over the upstream probe.
TEST(Comparison, HoldsTheFullDomainReservoirAtTheHead)
{
  auto d = coupling::Case(cases / "sph_sheet_pile_loose.prm").sph();
  coupling::hold_reservoir_at(d, 0.15);
  unsigned n = 0;
  for (const auto &f : d.fills)
    if (f.phase == "water" && f.box.lower[1] >= 0 && f.box.upper[0] < 0)
      {
        EXPECT_NEAR(f.box.upper[1], 0.03 + 0.15, 1e-12);
        // a level between lattice rows is filled in part
        EXPECT_TRUE(f.level_top);
        ++n;
      }
  EXPECT_EQ(n, 1u);
  // the tailwater box is left as it is
  for (const auto &f : d.fills)
    if (f.phase == "water" && f.box.lower[0] > 0 && f.box.lower[1] >= 0)
      {
        EXPECT_NEAR(f.box.upper[1], 0.03, 1e-12);
      }
  EXPECT_THROW(coupling::hold_reservoir_at(d, 0.5), std::invalid_argument);
  EXPECT_THROW(coupling::hold_reservoir_at(d, -0.01), std::invalid_argument);
  auto dam = coupling::Case(cases / "sph_dam_break.prm").sph();
  EXPECT_THROW(coupling::hold_reservoir_at(dam, 0.1), std::invalid_argument);
}
