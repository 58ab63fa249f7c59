// The cell-linked list finds exactly the pairs of a brute-force search.
#include "sph_test_cases.h"

#include <seepfail/sph/neighbour_search.h>

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace seepfail::sph;

namespace
{
  /** Checks that @p grid (sorted) finds the brute-force pairs of every
   *  particle within @p radius, and that there are pairs to find; returns
   *  the brute-force pairs. */
  template <int dim>
  std::vector<std::vector<std::uint32_t>>
  expect_brute_force_pairs(const ParticleSet<dim> &ps,
                           const CellGrid<dim>    &grid,
                           const double            radius)
  {
    const auto  brute = brute_force_neighbours(ps, radius);
    const auto  fast  = grid_neighbours(ps, grid, radius);
    std::size_t pairs = 0, wrong = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        if (brute[i] != fast[i] && wrong++ < 5)
          ADD_FAILURE() << "particle " << i << ": " << fast[i].size()
                        << " pairs found, " << brute[i].size() << " exist";
        pairs += brute[i].size();
      }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(pairs, ps.size()); // the test has neighbours to find
    return brute;
  }

  template <int dim>
  void
  check_random_cloud(std::size_t  n,
                     double       radius,
                     unsigned     seed,
                     unsigned int cells_per_support)
  {
    ParticleSet<dim>                       ps;
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i)
      {
        Vec<dim> x;
        for (int d = 0; d < dim; ++d)
          x[d] = u(rng) * (d == 0 ? 1.0 : 0.6);
        ps.add(x, ParticleKind::fluid, 0, 1.0, 1.0, 0.5 * radius);
      }
    CellGrid<dim> grid;
    Vec<dim>      lo = Vec<dim>::Zero(), hi = Vec<dim>::Ones();
    hi[1] = 0.6;
    grid.setup(lo, hi, radius, cells_per_support);
    grid.sort(ps);
    // Sorting keeps every particle (ids are a permutation).
    std::vector<bool> seen(n, false);
    for (const auto id : ps.id)
      seen[id] = true;
    EXPECT_EQ(std::count(seen.begin(), seen.end(), true), long(n));
    expect_brute_force_pairs(ps, grid, radius);
  }
} // namespace

TEST(CellGrid, FindsTheSamePairsAsBruteForce2D)
{
  check_random_cloud<2>(3000, 0.04, 1, 1);
  check_random_cloud<2>(3000, 0.04, 3, 2);
}

TEST(CellGrid, FindsTheSamePairsAsBruteForce3D)
{
  check_random_cloud<3>(3000, 0.12, 2, 1);
  check_random_cloud<3>(3000, 0.12, 4, 2);
}

// A soil run's grid sorts by (layer, cell) (Solver::sort_particles()): the
// neighbourhood over all layers still holds exactly the brute-force pairs,
// each layer's ranges hold only that layer's particles and all of its
// pairs, and the sort stays stable within a (layer, cell).
template <int dim>
void
check_layered_cloud(const std::size_t  n,
                    const double       radius,
                    const unsigned     seed,
                    const unsigned int cells_per_support)
{
  ParticleSet<dim>                       ps;
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::uint8_t>              layer;
  for (std::size_t i = 0; i < n; ++i)
    {
      Vec<dim> x;
      for (int d = 0; d < dim; ++d)
        x[d] = u(rng);
      ps.add(x, ParticleKind::fluid, 0, 1.0, 1.0, 0.5 * radius);
      layer.push_back(std::uint8_t(rng() % 3));
    }
  // The layer travels with the particle: kept in its phase here.
  for (std::size_t i = 0; i < n; ++i)
    ps.phase[i] = layer[i];
  CellGrid<dim> grid;
  grid.setup(Vec<dim>::Zero(), Vec<dim>::Ones(), radius, cells_per_support);
  grid.set_layers(3);
  EXPECT_EQ(grid.n_layers(), 3u);
  grid.sort(ps, layer.data());
  // Sorted: layer-major, then by cell, the previous order (id) kept.
  for (std::size_t i = 1; i < n; ++i)
    {
      const auto l0 = ps.phase[i - 1], l1 = ps.phase[i];
      ASSERT_LE(l0, l1) << "position " << i;
      if (l0 == l1)
        {
          ASSERT_LE(grid.particle_cell(i - 1), grid.particle_cell(i)) << i;
          if (grid.particle_cell(i - 1) == grid.particle_cell(i))
            {
              ASSERT_LT(ps.id[i - 1], ps.id[i]) << i;
            }
        }
      ASSERT_EQ(grid.particle_cell(i), grid.cell_of(ps.x[i]));
    }
  const auto brute = expect_brute_force_pairs(ps, grid, radius);
  for (std::size_t i = 0; i < n; ++i)
    {
      for (unsigned int l = 0; l < 3; ++l)
        {
          typename CellGrid<dim>::LayerRanges ranges;
          grid.layer_ranges(grid.particle_cell(i), l, ranges);
          std::vector<std::uint32_t> found;
          for (std::size_t k = 0; k < ranges.size(); k += 2)
            for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
              {
                ASSERT_EQ(ps.phase[j], l) << "particle " << j;
                if (j != i && (ps.x[i] - ps.x[j]).norm() < radius)
                  found.push_back(j);
              }
          std::sort(found.begin(), found.end());
          std::vector<std::uint32_t> expected;
          for (const auto j : brute[i])
            if (ps.phase[j] == l)
              expected.push_back(j);
          ASSERT_EQ(found, expected) << "particle " << i << ", layer " << l;
        }
    }
}

TEST(CellGrid, LayeredSortFindsEachLayersPairs)
{
  check_layered_cloud<2>(3000, 0.04, 5, 1);
  check_layered_cloud<2>(3000, 0.04, 6, 2);
  check_layered_cloud<3>(3000, 0.12, 7, 1);
}

TEST(CellGrid, LayersOutsideTheGridAreRefused)
{
  ParticleSet<2> ps;
  ps.add(Vec<2>(0.5, 0.5), ParticleKind::fluid, 0, 1.0, 1.0, 0.01);
  CellGrid<2> grid;
  grid.setup(Vec<2>::Zero(), Vec<2>::Ones(), 0.04, 1);
  EXPECT_THROW(grid.set_layers(0), std::invalid_argument);
  EXPECT_THROW(grid.set_layers(4), std::invalid_argument);
  grid.set_layers(2);
  const std::uint8_t layer = 2;
  EXPECT_THROW(grid.sort(ps, &layer), std::invalid_argument);
  EXPECT_THROW(grid.sort(ps), std::invalid_argument); // layers required
}

TEST(CellGrid, FindsTheSamePairsOnTheDamBreakLattice)
{
  using namespace seepfail::sph::testing;
  auto         c  = dam_break_2d(0.05715, 0.05715 / 20);
  auto         ps = build_particles<2>(c);
  CellGrid<2>  grid;
  Vec<2>       lo(-0.02, -0.02), hi(0.31, 0.2);
  const double radius = 2 * c.h_factor * c.dp;
  grid.setup(lo, hi, radius, 2);
  grid.sort(ps);
  expect_brute_force_pairs(ps, grid, radius);
}

// The sort is a stable counting sort: cells ascending, the previous order
// kept within a cell, the same on one thread and on several (a cloud large
// enough for the threaded cell computation and reordering), also on a
// re-sort after the particles moved.
TEST(CellGrid, SortIsStableAndTheSameOnAnyThreadCount)
{
  const std::size_t                      n = 40000;
  ParticleSet<2>                         ps;
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i)
    ps.add(Vec<2>(u(rng), u(rng)), ParticleKind::fluid, 0, 1.0, 1.0, 0.01);
  const auto check = [&](const ParticleSet<2>             &sorted,
                         const CellGrid<2>                &grid,
                         const std::vector<std::uint32_t> &rank) {
    for (std::size_t i = 1; i < n; ++i)
      {
        const auto c0 = grid.particle_cell(i - 1), c1 = grid.particle_cell(i);
        ASSERT_LE(c0, c1) << "position " << i;
        if (c0 == c1) // stable: the order before the sort
          {
            ASSERT_LT(rank[sorted.id[i - 1]], rank[sorted.id[i]]) << i;
          }
        ASSERT_EQ(c1, grid.cell_of(sorted.x[i]));
      }
  };
  const int                  previous = omp_get_max_threads();
  std::vector<std::uint32_t> first_ids, second_ids;
  for (const int threads : {1, 2, 3})
    {
      omp_set_num_threads(threads);
      auto        copy = ps;
      CellGrid<2> grid;
      grid.setup(Vec<2>::Zero(), Vec<2>::Ones(), 0.02, 2);
      std::vector<std::uint32_t> rank(n);
      for (std::size_t i = 0; i < n; ++i)
        rank[copy.id[i]] = std::uint32_t(i);
      grid.sort(copy);
      check(copy, grid, rank);
      if (first_ids.empty())
        first_ids = copy.id;
      EXPECT_EQ(copy.id, first_ids) << threads << " threads";
      // Move the particles by about a cell and sort again.
      for (std::size_t i = 0; i < n; ++i)
        {
          rank[copy.id[i]] = std::uint32_t(i);
          copy.x[i][0] =
            std::min(0.999,
                     copy.x[i][0] + 0.01 * std::fmod(0.618 * copy.id[i], 1.0));
        }
      grid.sort(copy);
      check(copy, grid, rank);
      if (second_ids.empty())
        second_ids = copy.id;
      EXPECT_EQ(copy.id, second_ids) << threads << " threads";
    }
  omp_set_num_threads(previous);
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

// A dam break large enough for the threaded sort: 20 steps on one thread
// and on two give bitwise the same particles, and a run resumed from a
// checkpoint after 10 steps on two threads reaches bitwise the same state.
TEST(CellGrid, ThreadedRunIsDeterministicAndRestartsBitwise)
{
  using namespace seepfail::sph::testing;
  const auto c = dam_break_2d(0.05715, 0.05715 / 70); // 9800 water particles
  const int  previous = omp_get_max_threads();
  auto       run      = [&](int threads) {
    omp_set_num_threads(threads);
    Solver<2> s(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    for (int k = 0; k < 20; ++k)
      s.step();
    return s.particles();
  };
  const auto one = run(1), two = run(2);
  EXPECT_GT(one.size(), 8192u);
  EXPECT_TRUE(same_bits(one.id, two.id));
  EXPECT_TRUE(same_bits(one.x, two.x));
  EXPECT_TRUE(same_bits(one.v, two.v));
  EXPECT_TRUE(same_bits(one.rho, two.rho));

  omp_set_num_threads(2);
  const auto file = scratch_folder("threaded_restart") / "state.bin";
  {
    Solver<2> first(solver_parameters<2>(c), c.phases, build_particles<2>(c));
    for (int k = 0; k < 10; ++k)
      first.step();
    first.save_checkpoint(file);
  }
  Solver<2> resumed(solver_parameters<2>(c), c.phases, build_particles<2>(c));
  resumed.load_checkpoint(file);
  for (int k = 0; k < 10; ++k)
    resumed.step();
  const auto &b = resumed.particles();
  EXPECT_TRUE(same_bits(two.id, b.id));
  EXPECT_TRUE(same_bits(two.x, b.x));
  EXPECT_TRUE(same_bits(two.v, b.v));
  EXPECT_TRUE(same_bits(two.rho, b.rho));
  EXPECT_TRUE(same_bits(two.p, b.p));
  omp_set_num_threads(previous);
}
