// The cell-linked list finds exactly the pairs of a brute-force search.
#include "sph_test_cases.h"

#include <seepfail/sph/neighbour_search.h>

#include <gtest/gtest.h>

#include <random>

using namespace seepfail::sph;

namespace
{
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
    const auto  brute = brute_force_neighbours(ps, radius);
    const auto  fast  = grid_neighbours(ps, grid, radius);
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        ASSERT_EQ(brute[i], fast[i]) << "particle " << i;
        pairs += brute[i].size();
      }
    EXPECT_GT(pairs, n); // the test has neighbours to find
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
  const auto brute = brute_force_neighbours(ps, radius);
  const auto fast  = grid_neighbours(ps, grid, radius);
  for (std::size_t i = 0; i < ps.size(); ++i)
    ASSERT_EQ(brute[i], fast[i]) << "particle " << i;
}
