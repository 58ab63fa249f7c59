/**
 * @file neighbour_search.h
 * @brief Cell-linked list with cells of the kernel support, particles
 *        reordered by cell (counting sort) for memory locality.
 */
#ifndef SEEPFAIL_SPH_NEIGHBOUR_SEARCH_H
#define SEEPFAIL_SPH_NEIGHBOUR_SEARCH_H

#include <seepfail/sph/particles.h>

#include <array>
#include <cstdint>
#include <vector>

namespace seepfail::sph
{
  /**
   * @brief Uniform grid of cells of edge >= the kernel support over a fixed
   *        box (Hockney & Eastwood 1988 linked cells, P3 2.9).
   *
   * After sort() the particles of a cell are contiguous and the cells are in
   * x-fastest order, so the three cells of one row of a neighbourhood form a
   * single contiguous index range: a neighbourhood is 3 ranges in 2D and 9 in
   * 3D.  All buffers are sized once; sort() allocates nothing after the
   * first call with a given particle count.
   */
  template <int dim>
  class CellGrid
  {
  public:
    /** @brief Empty grid; call setup(). */
    CellGrid() = default;

    /**
     * @brief Cover [@p lower, @p upper] with cells of edge >= @p cell_size.
     * One extra ghost layer of cells on each side keeps the neighbourhood
     * loops free of bound checks.
     */
    void
    setup(const Vec<dim> &lower, const Vec<dim> &upper, double cell_size);

    /** @brief Cell index of position @p x (clamped into the grid). */
    std::uint32_t
    cell_of(const Vec<dim> &x) const
    {
      std::uint32_t c      = 0;
      std::uint32_t stride = 1;
      for (int d = 0; d < dim; ++d)
        {
          long k = static_cast<long>((x[d] - origin[d]) * inv_cell);
          k      = k < 1 ? 1 : (k > long(n[d]) - 2 ? long(n[d]) - 2 : k);
          c += static_cast<std::uint32_t>(k) * stride;
          stride *= n[d];
        }
      return c;
    }

    /**
     * @brief Reorder all arrays of @p particles by cell (stable counting
     *        sort) and rebuild the cell ranges.
     */
    void
    sort(ParticleSet<dim> &particles);

    /**
     * @brief The contiguous index ranges [first, last) of the 3^(dim-1)
     *        rows of cells around cell @p c (valid after sort()).
     */
    void
    neighbour_ranges(const std::uint32_t                                c,
                     std::array<std::uint32_t, 2 * (dim == 2 ? 3 : 9)> &r) const
    {
      int k = 0;
      if constexpr (dim == 2)
        for (int dy = -1; dy <= 1; ++dy)
          {
            const std::uint32_t row = c + dy * n[0];
            r[k++]                  = start[row - 1];
            r[k++]                  = start[row + 2];
          }
      else
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            {
              const std::uint32_t row = c + dy * n[0] + dz * n[0] * n[1];
              r[k++]                  = start[row - 1];
              r[k++]                  = start[row + 2];
            }
    }

    /** @brief Cell of particle @p i as of the last sort(). */
    std::uint32_t
    particle_cell(const std::size_t i) const
    {
      return cell[i];
    }

    /** @brief Cell edge [m]. */
    double
    cell_size() const
    {
      return 1.0 / inv_cell;
    }

    /** @brief Number of cells. */
    std::size_t
    n_cells() const
    {
      return start.size() - 1;
    }

    /** @brief Bytes held by the grid per particle (for the benchmark). */
    double
    bytes_per_particle(std::size_t n_particles) const;

  private:
    Vec<dim>                       origin   = Vec<dim>::Zero();
    double                         inv_cell = 1.0;
    std::array<std::uint32_t, dim> n{};
    std::vector<std::uint32_t>     start; ///< first particle of each cell (+1)
    std::vector<std::uint32_t>     cell;  ///< cell of each particle
    std::vector<std::uint32_t>     order; ///< new position -> old index
    std::vector<std::uint32_t>     scratch_cell;
    std::vector<std::uint32_t>     count; ///< per-cell counter of the sort
    // Swap buffers of the permutation, one per element type.
    std::vector<Vec<dim>>      scratch_vec;
    std::vector<double>        scratch_double;
    std::vector<std::uint32_t> scratch_u32;
    std::vector<std::uint8_t>  scratch_u8;
    std::vector<ParticleKind>  scratch_kind;

    template <typename T>
    std::vector<T> &
    scratch_for();
  };

  /**
   * @brief All pairs (i, j), i != j, closer than @p radius, by brute force
   *        over all pairs: the reference of the neighbour-search test.
   */
  template <int dim>
  std::vector<std::vector<std::uint32_t>>
  brute_force_neighbours(const ParticleSet<dim> &particles, double radius);

  /**
   * @brief The same pairs found through @p grid (after grid.sort()).
   */
  template <int dim>
  std::vector<std::vector<std::uint32_t>>
  grid_neighbours(const ParticleSet<dim> &particles,
                  const CellGrid<dim>    &grid,
                  double                  radius);
} // namespace seepfail::sph

#endif
