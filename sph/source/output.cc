// HDF5 snapshots, XDMF index and the diagnostics CSV.
#include <seepfail/common/atomic_file.h>
#include <seepfail/sph/output.h>

#include <hdf5.h>

#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace seepfail::sph
{
  namespace
  {
    void
    write_dataset(const hid_t       file,
                  const char       *name,
                  const hid_t       type,
                  const void       *data,
                  const std::size_t rows,
                  const std::size_t cols)
    {
      hsize_t     dims[2] = {rows, cols};
      const hid_t space   = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
      const hid_t set     = H5Dcreate2(file,
                                   name,
                                   type,
                                   space,
                                   H5P_DEFAULT,
                                   H5P_DEFAULT,
                                   H5P_DEFAULT);
      herr_t      status  = -1;
      if (set >= 0)
        {
          status = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
          H5Dclose(set);
        }
      H5Sclose(space);
      if (status < 0)
        throw std::runtime_error(std::string("HDF5: cannot write dataset ") +
                                 name);
    }
  } // namespace

  template <int dim>
  ParticleSnapshots<dim>::ParticleSnapshots(RunDirectory &run,
                                            std::string   prefix)
      : run(run)
      , prefix(std::move(prefix))
  {}

  template <int dim>
  void
  ParticleSnapshots<dim>::write(const Solver<dim> &solver)
  {
    const auto        &ps = solver.particles();
    const std::size_t  n  = ps.size();
    std::ostringstream name;
    name << prefix << "_" << std::setw(5) << std::setfill('0') << entries.size()
         << ".h5";
    const auto target = run.file(name.str());
    const auto temp   = temporary_sibling(target);

    std::vector<double> x(3 * n, 0.0), v(3 * n, 0.0);
    std::vector<int>    phase(n), kind(n), id(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        for (int d = 0; d < dim; ++d)
          {
            x[3 * i + d] = ps.x[i][d];
            v[3 * i + d] = ps.v[i][d];
          }
        phase[i] = ps.kind[i] == ParticleKind::wall ? -1 : int(ps.phase[i]);
        kind[i]  = int(ps.kind[i]);
        id[i]    = int(ps.id[i]);
      }
    const hid_t file =
      H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
      throw std::runtime_error("HDF5: cannot create '" + temp.string() + "'");
    try
      {
        write_dataset(file, "position", H5T_NATIVE_DOUBLE, x.data(), n, 3);
        write_dataset(file, "velocity", H5T_NATIVE_DOUBLE, v.data(), n, 3);
        write_dataset(file, "density", H5T_NATIVE_DOUBLE, ps.rho.data(), n, 1);
        write_dataset(file, "pressure", H5T_NATIVE_DOUBLE, ps.p.data(), n, 1);
        write_dataset(file, "mass", H5T_NATIVE_DOUBLE, ps.m.data(), n, 1);
        write_dataset(file,
                      "smoothing_length",
                      H5T_NATIVE_DOUBLE,
                      ps.h.data(),
                      n,
                      1);
        write_dataset(file, "phase", H5T_NATIVE_INT, phase.data(), n, 1);
        write_dataset(file, "kind", H5T_NATIVE_INT, kind.data(), n, 1);
        write_dataset(file, "id", H5T_NATIVE_INT, id.data(), n, 1);
        const double t = solver.time();
        write_dataset(file, "time", H5T_NATIVE_DOUBLE, &t, 1, 1);
      }
    catch (...)
      {
        H5Fclose(file);
        std::remove(temp.c_str());
        throw;
      }
    if (H5Fclose(file) < 0)
      throw std::runtime_error("HDF5: cannot close '" + temp.string() + "'");
    commit_temporary(temp, target);
    entries.push_back({solver.time(), n, name.str()});

    // The XDMF index of all snapshots so far.
    std::ostringstream s;
    s << std::setprecision(17);
    s << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" "
         "CollectionType=\"Temporal\">\n";
    for (const auto &e : entries)
      {
        auto item = [&](const std::string &set, int cols, const char *type) {
          std::ostringstream d;
          d << "<DataItem Dimensions=\"" << e.n;
          if (cols > 1)
            d << " " << cols;
          d << "\" NumberType=\"" << type << "\" Precision=\""
            << (std::string(type) == "Int" ? 4 : 8) << "\" Format=\"HDF\">"
            << e.file << ":/" << set << "</DataItem>";
          return d.str();
        };
        s << "   <Grid Name=\"step\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << e.time << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\""
          << e.n << "\" NodesPerElement=\"1\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">"
          << item("position", 3, "Float") << "</Geometry>\n";
        s << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" "
             "Center=\"Node\">"
          << item("velocity", 3, "Float") << "</Attribute>\n";
        for (const char *a :
             {"density", "pressure", "mass", "smoothing_length"})
          s << "    <Attribute Name=\"" << a
            << "\" AttributeType=\"Scalar\" Center=\"Node\">"
            << item(a, 1, "Float") << "</Attribute>\n";
        for (const char *a : {"phase", "kind", "id"})
          s << "    <Attribute Name=\"" << a
            << "\" AttributeType=\"Scalar\" Center=\"Node\">"
            << item(a, 1, "Int") << "</Attribute>\n";
        s << "   </Grid>\n";
      }
    s << "  </Grid>\n </Domain>\n</Xdmf>\n";
    write_file_atomically(run.file(prefix + ".xdmf"), s.str());
    run.add_file(prefix + ".xdmf",
                 "particle snapshots (XDMF index of the HDF5 files; ParaView)");
  }

  std::vector<double>
  read_snapshot_dataset(const std::filesystem::path &path,
                        const std::string           &name)
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      throw std::runtime_error("HDF5: cannot open '" + path.string() + "'");
    const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (set < 0)
      {
        H5Fclose(file);
        throw std::runtime_error("HDF5: no dataset '" + name + "' in '" +
                                 path.string() + "'");
      }
    const hid_t         space = H5Dget_space(set);
    const auto          n     = H5Sget_simple_extent_npoints(space);
    std::vector<double> data(static_cast<std::size_t>(n));
    H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Sclose(space);
    H5Dclose(set);
    H5Fclose(file);
    return data;
  }

  namespace
  {
    template <int dim>
    std::vector<std::string>
    diagnostic_columns(const std::vector<PhaseProperties> &phases)
    {
      std::vector<std::string> c{"time_s", "step", "dt_s"};
      for (const auto &p : phases)
        c.push_back("mass_" + p.name + "_kg");
      for (const auto &p : phases)
        c.push_back("inflow_mass_" + p.name + "_kg");
      const char *axis[] = {"x", "y", "z"};
      for (int d = 0; d < dim; ++d)
        c.push_back(std::string("momentum_") + axis[d] + "_kg_m_per_s");
      c.push_back("kinetic_energy_J");
      c.push_back("max_speed_m_per_s");
      c.push_back("max_density_error");
      return c;
    }
  } // namespace

  template <int dim>
  DiagnosticsTable<dim>::DiagnosticsTable(
    const std::filesystem::path        &file,
    const std::vector<PhaseProperties> &phases)
      : table(
          file,
          diagnostic_columns<dim>(phases),
          {"SPH diagnostics: mass per phase, momentum, kinetic energy, time "
           "step, max speed, max |rho/rho0 - 1|"})
  {}

  template <int dim>
  void
  DiagnosticsTable<dim>::add(const Diagnostics<dim> &d)
  {
    std::vector<double> row{d.time, double(d.step), d.dt};
    for (const double m : d.phase_mass)
      row.push_back(m);
    for (std::size_t k = 0; k < d.phase_mass.size(); ++k)
      row.push_back(k < d.inflow_mass.size() ? d.inflow_mass[k] : 0.0);
    for (int k = 0; k < dim; ++k)
      row.push_back(d.momentum[k]);
    row.push_back(d.kinetic_energy);
    row.push_back(d.max_speed);
    row.push_back(d.max_density_error);
    table.add_row(row);
    table.flush();
  }

  template class ParticleSnapshots<2>;
  template class ParticleSnapshots<3>;
  template class DiagnosticsTable<2>;
  template class DiagnosticsTable<3>;
} // namespace seepfail::sph
