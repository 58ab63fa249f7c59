// Binary checkpoints of the complete solver state (bitwise restart).
#include <seepfail/common/atomic_file.h>
#include <seepfail/sph/solver.h>

#include <cstring>
#include <fstream>

namespace seepfail::sph
{
  namespace
  {
    constexpr char magic[16] = "SEEPFAIL-SPH-C3"; // C3: rain state

    template <typename T>
    void
    put(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }

    template <typename T>
    void
    get(std::istream &in, T &value, const std::filesystem::path &file)
    {
      in.read(reinterpret_cast<char *>(&value), sizeof(T));
      if (!in)
        throw std::runtime_error("checkpoint '" + file.string() +
                                 "' is truncated");
    }
  } // namespace

  template <int dim>
  void
  Solver<dim>::save_checkpoint(const std::filesystem::path &file) const
  {
    auto &particles = const_cast<ParticleSet<dim> &>(ps);
    write_file_atomically(file, [&](std::ostream &out) {
      out.write(magic, sizeof(magic));
      put(out, std::int32_t(dim));
      put(out, std::uint64_t(ps.size()));
      put(out, t);
      put(out, dt);
      put(out, std::uint64_t(steps));
      put(out, next_id);
      put(out, std::uint64_t(inflow_mass.size()));
      for (const double m : inflow_mass)
        put(out, m);
      // Rain fallen but not yet released, per rainfall, and its totals.
      put(out, std::uint64_t(rain_depth.size()));
      for (const double d : rain_depth)
        put(out, d);
      put(out, rain_mass);
      put(out, rain_rejected_mass);
      particles.for_each_array([&](auto &array) {
        using T = typename std::decay_t<decltype(array)>::value_type;
        put(out, std::uint64_t(array.size()));
        out.write(reinterpret_cast<const char *>(array.data()),
                  std::streamsize(array.size() * sizeof(T)));
      });
    });
  }

  template <int dim>
  void
  Solver<dim>::load_checkpoint(const std::filesystem::path &file)
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw std::runtime_error("cannot open checkpoint '" + file.string() +
                               "'");
    char head[sizeof(magic)];
    in.read(head, sizeof(head));
    if (!in || std::memcmp(head, magic, sizeof(magic)) != 0)
      throw std::runtime_error("'" + file.string() +
                               "' is not an SPH checkpoint");
    std::int32_t  d;
    std::uint64_t n, s;
    get(in, d, file);
    get(in, n, file);
    // Open boundaries change the particle count; otherwise it must match.
    if (d != dim || (n != ps.size() && prm.pressure_boundaries.empty()))
      throw std::runtime_error(
        "checkpoint '" + file.string() + "' holds " + std::to_string(n) +
        " particles in " + std::to_string(d) + "D, the case has " +
        std::to_string(ps.size()) + " in " + std::to_string(dim) + "D");
    get(in, t, file);
    get(in, dt, file);
    get(in, s, file);
    steps = s;
    get(in, next_id, file);
    std::uint64_t n_phases;
    get(in, n_phases, file);
    if (n_phases != inflow_mass.size())
      throw std::runtime_error("checkpoint '" + file.string() +
                               "' has another phase table");
    for (auto &m : inflow_mass)
      get(in, m, file);
    std::uint64_t n_rain;
    get(in, n_rain, file);
    if (n_rain > prm.rainfalls.size())
      throw std::runtime_error("checkpoint '" + file.string() +
                               "' has other rainfalls");
    rain_depth.assign(prm.rainfalls.size(), 0.0);
    for (std::uint64_t r = 0; r < n_rain; ++r)
      get(in, rain_depth[r], file);
    get(in, rain_mass, file);
    get(in, rain_rejected_mass, file);
    ps.for_each_array([&](auto &array) {
      using T = typename std::decay_t<decltype(array)>::value_type;
      std::uint64_t size;
      get(in, size, file);
      if (size != n && !(size == 0 && array.empty()))
        throw std::runtime_error("checkpoint '" + file.string() +
                                 "' is inconsistent");
      array.resize(size);
      in.read(reinterpret_cast<char *>(array.data()),
              std::streamsize(size * sizeof(T)));
      if (!in)
        throw std::runtime_error("checkpoint '" + file.string() +
                                 "' is truncated");
    });
    // The grid's cell table must match the stored order.
    sort_particles();
    if (has_soil)
      {
        // The drag's first half kick reads the pair list, its kernel
        // values, the volumes and the soil's wave speeds of the restored
        // state: rebuild them from it (pressures and porosities are stored).
        continuity(0.0);
        soil_stress(0.0);
        // The terms the last closing kick kept are not those of this state.
        drag_terms_valid = false;
      }
  }

  template void
  Solver<2>::save_checkpoint(const std::filesystem::path &) const;
  template void
  Solver<3>::save_checkpoint(const std::filesystem::path &) const;
  template void
  Solver<2>::load_checkpoint(const std::filesystem::path &);
  template void
  Solver<3>::load_checkpoint(const std::filesystem::path &);
} // namespace seepfail::sph
