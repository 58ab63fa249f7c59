/**
 * @file neighbour_search.h
 * @brief Cell-linked list with cells of the kernel support, particles
 *        reordered by cell (counting sort) for memory locality.
 */
#ifndef SEEPFAIL_SPH_NEIGHBOUR_SEARCH_H
#define SEEPFAIL_SPH_NEIGHBOUR_SEARCH_H

#include <seepfail/sph/particles.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <tuple>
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
   *
   * With set_layers(L > 1) the sort key is (layer, cell): each layer (the
   * soil run's soil, pore fluid and boundaries, P3 Fig. 2.5.1) is a grid of
   * its own, contiguous in memory, and layer_ranges() gives one layer's
   * rows, so that a pair loop visits the layers one after another without
   * testing each candidate's layer.
   */
  template <int dim>
  class CellGrid
  {
  public:
    /** @brief Empty grid; call setup(). */
    CellGrid() = default;

    /**
     * @brief Cover [@p lower, @p upper] with cells of edge @p support /
     * @p cells_per_support (1 or 2): a neighbourhood is the
     * (2R+1)^dim block of cells around a particle's cell, R =
     * cells_per_support.  Ghost layers of cells on each side keep the
     * loops free of bound checks.
     */
    void
    setup(const Vec<dim> &lower,
          const Vec<dim> &upper,
          double          support,
          unsigned int    cells_per_support = 1);

    /** @brief Most layers of set_layers(). */
    static constexpr unsigned int max_layers = 3;

    /** @brief Index ranges of one layer's neighbourhood: pairs [first, last)
     *         of the rows of cells, unused pairs empty. */
    using LayerRanges = std::array<std::uint32_t, 2 * (dim == 2 ? 5 : 25)>;

    /** @brief Index ranges of one neighbourhood over all layers. */
    using Ranges =
      std::array<std::uint32_t, 2 * (dim == 2 ? 5 : 25) * max_layers>;

    /**
     * @brief Sort by (layer, cell) with @p n_layers layers (1 to max_layers;
     *        1, the default, is the plain cell order).  Call after setup().
     */
    void
    set_layers(unsigned int n_layers);

    /** @brief Number of layers (set_layers()). */
    unsigned int
    n_layers() const
    {
      return layers;
    }

    /** @brief Cell index of position @p x (clamped into the grid). */
    std::uint32_t
    cell_of(const Vec<dim> &x) const
    {
      std::uint32_t c      = 0;
      std::uint32_t stride = 1;
      for (int d = 0; d < dim; ++d)
        {
          long k = static_cast<long>((x[d] - origin[d]) * inv_cell);
          k      = k < long(R)
                     ? long(R)
                     : (k > long(n[d]) - long(R) - 1 ? long(n[d]) - long(R) - 1 : k);
          c += static_cast<std::uint32_t>(k) * stride;
          stride *= n[d];
        }
      return c;
    }

    /**
     * @brief Reorder all arrays of @p particles by cell (stable counting
     *        sort) and rebuild the cell ranges.  With several layers
     *        @p layer gives each particle's layer (below n_layers()) and is
     *        required; it is ignored with one.
     */
    void
    sort(ParticleSet<dim> &particles, const std::uint8_t *layer = nullptr);

    /**
     * @brief The contiguous index ranges [first, last) of the rows of
     *        cells of layer @p l around cell @p c (valid after sort()).
     */
    template <typename Array>
    void
    layer_ranges(const std::uint32_t c, const unsigned int l, Array &r) const
    {
      const long w      = long(R);
      const long offset = long(l) * long(cells_per_layer);
      int        k      = 0;
      if constexpr (dim == 2)
        for (long dy = -w; dy <= w; ++dy)
          {
            const long row = offset + long(c) + dy * long(n[0]);
            r[k++]         = start[row - w];
            r[k++]         = start[row + w + 1];
          }
      else
        for (long dz = -w; dz <= w; ++dz)
          for (long dy = -w; dy <= w; ++dy)
            {
              const long row = offset + long(c) + dy * long(n[0]) +
                               dz * long(n[0]) * long(n[1]);
              r[k++] = start[row - w];
              r[k++] = start[row + w + 1];
            }
      for (; k < int(r.size()); ++k)
        r[k] = 0;
    }

    /**
     * @brief The contiguous index ranges [first, last) of the 3^(dim-1)
     *        rows of cells around cell @p c in every layer (valid after
     *        sort()).
     */
    void
    neighbour_ranges(const std::uint32_t c, Ranges &r) const
    {
      constexpr std::size_t per_layer = std::tuple_size_v<LayerRanges>;
      LayerRanges           one;
      for (unsigned int l = 0; l < max_layers; ++l)
        {
          if (l < layers)
            layer_ranges(c, l, one);
          else
            one.fill(0);
          std::copy(one.begin(), one.end(), r.begin() + l * per_layer);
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

    /** @brief Number of cells (of one layer). */
    std::size_t
    n_cells() const
    {
      return cells_per_layer;
    }

    /** @brief Bytes held by the grid per particle (for the benchmark). */
    double
    bytes_per_particle(std::size_t n_particles) const;

  private:
    Vec<dim>                       origin   = Vec<dim>::Zero();
    double                         inv_cell = 1.0;
    unsigned int                   R        = 1; ///< cells per kernel support
    unsigned int                   layers   = 1; ///< set_layers()
    std::size_t                    cells_per_layer = 0;
    std::array<std::uint32_t, dim> n{};
    /// First particle of each (layer, cell), layer-major (+1 at the end).
    std::vector<std::uint32_t> start;
    std::vector<std::uint32_t> cell;  ///< cell of each particle (no layer)
    std::vector<std::uint32_t> order; ///< new position -> old index
    std::vector<std::uint32_t> scratch_cell;
    std::vector<std::uint32_t> scratch_key; ///< (layer, cell) of the sort
    std::vector<std::uint32_t> count;       ///< per-cell counter of the sort
    // Swap buffers of the permutation, one per element type.
    std::vector<Vec<dim>>      scratch_vec;
    std::vector<double>        scratch_double;
    std::vector<std::uint32_t> scratch_u32;
    std::vector<std::uint8_t>  scratch_u8;
    std::vector<ParticleKind>  scratch_kind;
    std::vector<Tensor3>       scratch_tensor;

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
