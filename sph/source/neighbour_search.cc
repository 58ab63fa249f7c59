// Cell-linked list and counting sort by cell.
#include <seepfail/sph/neighbour_search.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seepfail::sph
{
  template <int dim>
  void
  CellGrid<dim>::setup(const Vec<dim> &lower,
                       const Vec<dim> &upper,
                       const double    support,
                       const unsigned  cells_per_support)
  {
    if (!(support > 0))
      throw std::invalid_argument("kernel support must be positive");
    if (cells_per_support < 1 || cells_per_support > 2)
      throw std::invalid_argument("cells per support must be 1 or 2");
    R                      = cells_per_support;
    const double cell_size = support / R;
    inv_cell               = 1.0 / cell_size;
    // R ghost layers on each side so that rows +- R stay inside.
    origin            = lower - Vec<dim>::Constant(R * cell_size);
    std::size_t total = 1;
    for (int d = 0; d < dim; ++d)
      {
        n[d] = static_cast<std::uint32_t>(
                 std::ceil((upper[d] - lower[d]) * inv_cell)) +
               2 * R + 1;
        total *= n[d];
      }
    if (total > 400000000u)
      throw std::runtime_error("neighbour grid of " + std::to_string(total) +
                               " cells is too large: check the domain");
    cells_per_layer = total;
    layers          = 1;
    start.assign(total + 1, 0);
    count.assign(total, 0);
  }

  template <int dim>
  void
  CellGrid<dim>::set_layers(const unsigned int n_layers)
  {
    if (n_layers < 1 || n_layers > max_layers)
      throw std::invalid_argument("neighbour grid: 1 to " +
                                  std::to_string(max_layers) + " layers, not " +
                                  std::to_string(n_layers));
    layers = n_layers;
    start.assign(layers * cells_per_layer + 1, 0);
    count.assign(layers * cells_per_layer, 0);
  }

  template <int dim>
  template <typename T>
  std::vector<T> &
  CellGrid<dim>::scratch_for()
  {
    if constexpr (std::is_same_v<T, Vec<dim>>)
      return scratch_vec;
    else if constexpr (std::is_same_v<T, double>)
      return scratch_double;
    else if constexpr (std::is_same_v<T, std::uint32_t>)
      return scratch_u32;
    else if constexpr (std::is_same_v<T, std::uint8_t>)
      return scratch_u8;
    else if constexpr (std::is_same_v<T, Tensor3>)
      return scratch_tensor;
    else
      return scratch_kind;
  }

  template <int dim>
  void
  CellGrid<dim>::sort(ParticleSet<dim> &particles, const std::uint8_t *layer)
  {
    const std::size_t n_particles = particles.size();
    cell.resize(n_particles);
    scratch_cell.resize(n_particles);
    order.resize(n_particles);
    const Vec<dim> *x = particles.x.data();
    // The key (layer, cell), layer-major; cell[] keeps the cell alone.
    if (layers > 1 && layer == nullptr)
      throw std::invalid_argument("neighbour grid of " +
                                  std::to_string(layers) +
                                  " layers sorted without the particles' "
                                  "layers");
    const bool           layered = layers > 1;
    const std::uint32_t *key     = scratch_cell.data();
    if (layered)
      {
        scratch_key.resize(n_particles);
        key = scratch_key.data();
      }
    std::uint8_t bad_layer = 0;
#pragma omp parallel for schedule(static) \
  reduction(max                           \
            : bad_layer) if (n_particles > 8192)
    for (std::size_t i = 0; i < n_particles; ++i)
      {
        scratch_cell[i] = cell_of(x[i]);
        if (layered)
          {
            const std::uint8_t l = layer[i] < layers ? layer[i] : 0;
            if (layer[i] >= layers)
              bad_layer = std::max(bad_layer, layer[i]);
            scratch_key[i] =
              scratch_cell[i] + std::uint32_t(l * cells_per_layer);
          }
      }
    if (bad_layer != 0)
      throw std::invalid_argument(
        "neighbour grid: a particle is in layer " + std::to_string(bad_layer) +
        "; the grid has layers 0 to " + std::to_string(layers - 1));

    // Stable counting sort: serial, O(N + cells), deterministic.
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t i = 0; i < n_particles; ++i)
      ++count[key[i]];
    std::uint32_t sum = 0;
    for (std::size_t c = 0; c < count.size(); ++c)
      {
        start[c] = sum;
        sum += count[c];
        count[c] = start[c];
      }
    start[count.size()] = sum;
    for (std::size_t i = 0; i < n_particles; ++i)
      {
        const std::uint32_t dst = count[key[i]]++;
        order[dst]              = static_cast<std::uint32_t>(i);
        cell[dst]               = scratch_cell[i];
      }

    particles.for_each_array([&](auto &array) {
      using T = typename std::decay_t<decltype(array)>::value_type;
      if (array.empty())
        return; // soil arrays of a run without soil
      auto &tmp = scratch_for<T>();
      tmp.resize(n_particles);
      const T             *src = array.data();
      T                   *dst = tmp.data();
      const std::uint32_t *o   = order.data();
#pragma omp parallel for schedule(static) if (n_particles > 8192)
      for (std::size_t i = 0; i < n_particles; ++i)
        dst[i] = src[o[i]];
      array.swap(tmp);
    });
  }

  template <int dim>
  double
  CellGrid<dim>::bytes_per_particle(const std::size_t n_particles) const
  {
    if (n_particles == 0)
      return 0;
    const double b = (start.capacity() + count.capacity() + cell.capacity() +
                      order.capacity() + scratch_cell.capacity() +
                      scratch_key.capacity() + scratch_u32.capacity()) *
                       4.0 +
                     scratch_vec.capacity() * sizeof(Vec<dim>) +
                     scratch_double.capacity() * 8.0 + scratch_u8.capacity() +
                     scratch_kind.capacity() +
                     scratch_tensor.capacity() * sizeof(Tensor3);
    return b / double(n_particles);
  }

  template <int dim>
  std::vector<std::vector<std::uint32_t>>
  brute_force_neighbours(const ParticleSet<dim> &particles, const double radius)
  {
    const std::size_t                       n = particles.size();
    std::vector<std::vector<std::uint32_t>> result(n);
    const double                            r2 = radius * radius;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j && (particles.x[i] - particles.x[j]).squaredNorm() < r2)
          result[i].push_back(static_cast<std::uint32_t>(j));
    return result;
  }

  template <int dim>
  std::vector<std::vector<std::uint32_t>>
  grid_neighbours(const ParticleSet<dim> &particles,
                  const CellGrid<dim>    &grid,
                  const double            radius)
  {
    const std::size_t                       n = particles.size();
    std::vector<std::vector<std::uint32_t>> result(n);
    const double                            r2 = radius * radius;
    typename CellGrid<dim>::Ranges          ranges;
    for (std::size_t i = 0; i < n; ++i)
      {
        grid.neighbour_ranges(grid.particle_cell(i), ranges);
        for (std::size_t k = 0; k < ranges.size(); k += 2)
          for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j)
            if (j != i && (particles.x[i] - particles.x[j]).squaredNorm() < r2)
              result[i].push_back(j);
        std::sort(result[i].begin(), result[i].end());
      }
    return result;
  }

  template std::vector<ParticleKind> &
  CellGrid<2>::scratch_for<ParticleKind>();
  template class CellGrid<2>;
  template class CellGrid<3>;
  template std::vector<std::vector<std::uint32_t>>
  brute_force_neighbours(const ParticleSet<2> &, double);
  template std::vector<std::vector<std::uint32_t>>
  brute_force_neighbours(const ParticleSet<3> &, double);
  template std::vector<std::vector<std::uint32_t>>
  grid_neighbours(const ParticleSet<2> &, const CellGrid<2> &, double);
  template std::vector<std::vector<std::uint32_t>>
  grid_neighbours(const ParticleSet<3> &, const CellGrid<3> &, double);
} // namespace seepfail::sph
