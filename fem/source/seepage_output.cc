// Postprocessors of the seepage solution (see seepage_output.h).
#include <seepfail/common/atomic_file.h>
#include <seepfail/fem/seepage_output.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace seepfail::fem
{
  using namespace dealii;

  namespace
  {
    /// All ranks' values of @p local, concatenated in rank order.
    std::vector<double>
    all_gather(const std::vector<double> &local, MPI_Comm comm)
    {
      const int        n_ranks = Utilities::MPI::n_mpi_processes(comm);
      int              n       = local.size();
      std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
      MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
      for (int r = 1; r < n_ranks; ++r)
        offsets[r] = offsets[r - 1] + counts[r - 1];
      std::vector<double> all(offsets.back() + counts.back());
      MPI_Allgatherv(local.data(),
                     n,
                     MPI_DOUBLE,
                     all.data(),
                     counts.data(),
                     offsets.data(),
                     MPI_DOUBLE,
                     comm);
      return all;
    }

    /// Derived fields of ψ for DataOut (names follow the case file).
    template <int dim>
    class SeepageFields : public DataPostprocessor<dim>
    {
    public:
      SeepageFields(const RichardsProblem<dim>     &problem,
                    const std::vector<std::string> &fields)
          : problem(problem)
      {
        auto has = [&](const char *f) {
          return std::find(fields.begin(), fields.end(), f) != fields.end();
        };
        head   = has("total head");
        theta  = has("water content");
        sat    = has("saturation");
        flux   = has("darcy flux");
        grad   = has("gradient");
        icr    = has("critical gradient");
        safety = has("safety factor");
      }

      void
      evaluate_scalar_field(const DataPostprocessorInputs::Scalar<dim> &in,
                            std::vector<Vector<double>> &out) const override
      {
        const auto  cell = in.template get_cell<dim>();
        const Soil &s    = problem.soil(cell->material_id());
        const auto  K    = problem.conductivity_tensor(s);
        for (unsigned int q = 0; q < in.solution_values.size(); ++q)
          {
            const double   psi = in.solution_values[q];
            Tensor<1, dim> gh  = in.solution_gradients[q];
            gh[dim - 1] += 1.0;
            const Tensor<1, dim> qv = -s.relative_conductivity(psi) *
                                      problem.conductivity_factor_of(cell) *
                                      (K * gh);
            unsigned int c = 0;
            if (head)
              out[q](c++) = psi + in.evaluation_points[q][dim - 1];
            if (theta)
              out[q](c++) = s.water_content(psi);
            if (sat)
              out[q](c++) = s.saturation(psi);
            if (flux)
              for (unsigned int d = 0; d < dim; ++d)
                out[q](c++) = qv[d];
            if (grad)
              for (unsigned int d = 0; d < dim; ++d)
                out[q](c++) = -gh[d];
            if (icr)
              out[q](c++) = s.critical_gradient();
            if (safety)
              {
                const double iup = -gh[dim - 1];
                out[q](c++)      = iup > 1e-12
                                     ? std::min(s.critical_gradient() / iup, 1e3)
                                     : 1e3;
              }
          }
      }

      std::vector<std::string>
      get_names() const override
      {
        std::vector<std::string> n;
        if (head)
          n.push_back("total_head");
        if (theta)
          n.push_back("water_content");
        if (sat)
          n.push_back("saturation");
        if (flux)
          for (unsigned int d = 0; d < dim; ++d)
            n.push_back("darcy_flux");
        if (grad)
          for (unsigned int d = 0; d < dim; ++d)
            n.push_back("hydraulic_gradient");
        if (icr)
          n.push_back("critical_gradient");
        if (safety)
          n.push_back("safety_factor");
        return n;
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        using I = DataComponentInterpretation::DataComponentInterpretation;
        std::vector<I> v;
        for (const auto &n : get_names())
          v.push_back(
            n == "darcy_flux" || n == "hydraulic_gradient"
              ? DataComponentInterpretation::component_is_part_of_vector
              : DataComponentInterpretation::component_is_scalar);
        return v;
      }

      UpdateFlags
      get_needed_update_flags() const override
      {
        return update_values | update_gradients | update_quadrature_points;
      }

    private:
      const RichardsProblem<dim> &problem;
      bool                        head, theta, sat, flux, grad, icr, safety;
    };

    std::string
    slot_name(const BoundaryParameters &bc)
    {
      std::string n;
      for (const auto &g : bc.physical_groups)
        n += (n.empty() ? "" : "+") + g;
      std::replace(n.begin(), n.end(), ' ', '_');
      return n;
    }
  } // namespace

  template <int dim>
  SeepageOutput<dim>::SeepageOutput(const RichardsProblem<dim> &problem,
                                    RunDirectory               &run)
      : problem(problem)
      , run(run)
      , post(problem.parameters.post)
  {
    check_postprocessing_geometry(problem);
    std::vector<std::string> cols = {"time_s"};
    for (const auto &bc : problem.parameters.boundaries)
      cols.push_back("inflow_" + slot_name(bc) + "_m3_per_s");
    cols.insert(cols.end(),
                {"storage_change_m3",
                 "cumulative_inflow_m3",
                 "water_balance_relative_error"});
    fluxes = std::make_unique<CsvTable>(
      run.file("fem_boundary_fluxes.csv"),
      cols,
      std::vector<std::string>{"FEM boundary inflow per boundary slot "
                               "(positive into the soil; per m width in 2D)"});
    if (!post.point_probes.empty())
      {
        std::vector<std::string> c = {"time_s"};
        for (std::size_t k = 0; k < post.point_probes.size(); ++k)
          {
            c.push_back("psi_" + std::to_string(k + 1) + "_m");
            c.push_back("h_" + std::to_string(k + 1) + "_m");
          }
        probes = std::make_unique<CsvTable>(run.file("fem_probes.csv"), c);
      }
    if (post.prism)
      safety = std::make_unique<CsvTable>(
        run.file("fem_safety_factors.csv"),
        std::vector<std::string>{"time_s",
                                 "head_difference_m",
                                 "prism_mean_excess_head_m",
                                 "prism_safety_factor",
                                 "prism_safety_factor_side_friction",
                                 "min_local_safety_factor"},
        std::vector<std::string>{
          "Terzaghi (1943) prism D x D/2 downstream of the sheet pile: FS = "
          "i_cr D / h_a; side friction: FS (1 + K0 tan phi); local FS = "
          "i_cr / i_up (min over cells, singular at the pile tip)"});
    if (!post.water_table_stations.empty() && dim == 2)
      {
        std::vector<std::string> c = {"time_s"};
        for (double x : post.water_table_stations)
          {
            std::ostringstream s;
            s << "z_at_x=" << x << "_m";
            c.push_back(s.str());
          }
        water_table =
          std::make_unique<CsvTable>(run.file("fem_water_table.csv"),
                                     c,
                                     std::vector<std::string>{
                                       "water-table height (highest psi = 0 "
                                       "crossing) at each station; NaN: none"});
      }
  }

  template <int dim>
  std::string
  SeepageOutput<dim>::numbered(const std::string &stem,
                               const std::string &ext) const
  {
    std::ostringstream s;
    s << stem << "_" << std::setw(4) << std::setfill('0') << counter << ext;
    return s.str();
  }

  template <int dim>
  void
  SeepageOutput<dim>::write_vtu()
  {
    const auto  &dh = problem.get_dof_handler();
    DataOut<dim> data_out;
    data_out.attach_dof_handler(dh);
    data_out.add_data_vector(problem.solution(), "pressure_head");
    SeepageFields<dim> fields(problem, post.fields);
    if (!fields.get_names().empty())
      data_out.add_data_vector(problem.solution(), fields);
    Vector<float> subdomain(dh.get_triangulation().n_active_cells());
    for (const auto &cell : dh.active_cell_iterators())
      if (cell->is_locally_owned())
        subdomain(cell->active_cell_index()) = cell->subdomain_id();
    data_out.add_data_vector(subdomain, "subdomain");
    for (const auto &[name, field] : cell_fields)
      data_out.add_data_vector(*field, name);
    data_out.build_patches(problem.get_mapping(), dh.get_fe().degree);
    const std::string name = numbered("fem", ".vtu");
    const auto        temp = temporary_sibling(run.file(name));
    // all ranks write one file (MPI-IO) under a temporary name, rank 0
    // renames it when complete
    data_out.write_vtu_in_parallel(temp.string(), problem.comm);
    MPI_Barrier(problem.comm);
    if (run.is_writer())
      {
        commit_temporary(temp, run.file(name));
        pvd.emplace_back(problem.time(), name);
        write_file_atomically(run.file("fem.pvd"), [&](std::ostream &out) {
          DataOutBase::write_pvd_record(out, pvd);
        });
        run.add_file("fem.pvd", "FEM fields over time (ParaView)");
      }
  }

  template <int dim>
  std::vector<std::array<double, 4>>
  SeepageOutput<dim>::phreatic_segments() const
  {
    std::vector<double> local;
    if (dim == 2)
      {
        const auto &psi = problem.solution();
        for (const auto &cell :
             problem.get_dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              double     v[4];
              Point<dim> p[4];
              for (unsigned int k = 0; k < 4; ++k)
                {
                  v[k] = psi[cell->vertex_dof_index(k, 0)];
                  p[k] = cell->vertex(k);
                }
              const unsigned int edge[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};
              std::vector<Point<dim>> cut;
              for (const auto &e : edge)
                {
                  const double a = v[e[0]], b = v[e[1]];
                  if ((a >= 0) != (b >= 0))
                    cut.push_back(p[e[0]] +
                                  (p[e[1]] - p[e[0]]) * (a / (a - b)));
                }
              for (std::size_t k = 0; k + 1 < cut.size(); k += 2)
                local.insert(
                  local.end(),
                  {cut[k][0], cut[k][1], cut[k + 1][0], cut[k + 1][1]});
            }
      }
    const auto                         all = all_gather(local, problem.comm);
    std::vector<std::array<double, 4>> segs;
    for (std::size_t k = 0; k + 3 < all.size(); k += 4)
      segs.push_back({{all[k], all[k + 1], all[k + 2], all[k + 3]}});
    return segs;
  }

  template <int dim>
  double
  SeepageOutput<dim>::water_table_height(
    const std::vector<std::array<double, 4>> &segments,
    double                                    x)
  {
    double best = std::numeric_limits<double>::quiet_NaN();
    for (const auto &s : segments)
      {
        const double x0 = std::min(s[0], s[2]), x1 = std::max(s[0], s[2]);
        if (x < x0 || x > x1)
          continue;
        const double z = x1 - x0 < 1e-14
                           ? std::max(s[1], s[3])
                           : s[1] + (s[3] - s[1]) * (x - s[0]) / (s[2] - s[0]);
        if (std::isnan(best) || z > best)
          best = z;
      }
    return best;
  }

  template <int dim>
  std::vector<std::array<double, 4>>
  SeepageOutput<dim>::exit_gradient(const std::string &group) const
  {
    std::vector<double>         local;
    const auto                  ids = problem.face_ids(group);
    const auto                 &dh  = problem.get_dof_handler();
    const QGauss<dim - 1>       q(dh.get_fe().degree + 1);
    FEFaceValues<dim>           ff(problem.get_mapping(),
                         dh.get_fe(),
                         q,
                         update_gradients | update_quadrature_points);
    std::vector<Tensor<1, dim>> g(q.size());
    for (const auto &cell : dh.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              std::find(ids.begin(), ids.end(), cell->face(f)->boundary_id()) !=
                ids.end())
            {
              ff.reinit(cell, f);
              ff.get_function_gradients(problem.solution(), g);
              for (unsigned int k = 0; k < q.size(); ++k)
                {
                  Tensor<1, dim> gh = g[k];
                  gh[dim - 1] += 1;
                  local.insert(local.end(),
                               {ff.quadrature_point(k)[0],
                                ff.quadrature_point(k)[dim - 1],
                                -gh[dim - 1],
                                gh.norm()});
                }
            }
    const auto                         all = all_gather(local, problem.comm);
    std::vector<std::array<double, 4>> rows;
    for (std::size_t k = 0; k + 3 < all.size(); k += 4)
      rows.push_back({{all[k], all[k + 1], all[k + 2], all[k + 3]}});
    std::sort(rows.begin(), rows.end());
    return rows;
  }

  template <int dim>
  double
  SeepageOutput<dim>::min_local_safety_factor() const
  {
    const auto       &dh = problem.get_dof_handler();
    const QGauss<dim> q(1);
    FEValues<dim> fv(problem.get_mapping(), dh.get_fe(), q, update_gradients);
    std::vector<Tensor<1, dim>> g(1);
    double                      fs = std::numeric_limits<double>::infinity();
    for (const auto &cell : dh.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_gradients(problem.solution(), g);
          const double iup = -(g[0][dim - 1] + 1.0);
          if (iup > 1e-12)
            fs =
              std::min(fs,
                       problem.soil(cell->material_id()).critical_gradient() /
                         iup);
        }
    return Utilities::MPI::min(fs, problem.comm);
  }

  template <int dim>
  void
  check_postprocessing_geometry(const RichardsProblem<dim> &problem)
  {
    const auto &post = problem.parameters.post;
    // Before any file is written: a probe or a prism off the mesh would give
    // NaN columns, or a prism whose missing base points count as zero
    // excess head, and a run that looks complete.
    const auto fail = [](const std::string &entry, const std::string &what) {
      throw std::runtime_error("FEM case entry 'FEM/Postprocessing/" + entry +
                               "': " + what);
    };
    const auto inside = [&](const Point<dim> &p) {
      double         psi;
      Tensor<1, dim> gh;
      return problem.evaluate(p, psi, gh);
    };
    const auto text = [](const Point<dim> &p) {
      std::ostringstream s;
      for (unsigned int d = 0; d < dim; ++d)
        s << (d ? ", " : "(") << p[d];
      s << ")";
      return s.str();
    };
    for (std::size_t k = 0; k < post.point_probes.size(); ++k)
      {
        Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = post.point_probes[k][d];
        if (!inside(p))
          fail("Point probes",
               "point " + std::to_string(k + 1) + " " + text(p) +
                 " lies outside the mesh");
      }
    for (std::size_t l = 0; l < post.line_probes.size(); ++l)
      {
        const auto        &lp  = post.line_probes[l];
        const unsigned int n   = static_cast<unsigned int>(lp.back());
        bool               any = false;
        for (unsigned int k = 0; k < n && !any; ++k)
          {
            Point<dim> p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = lp[d] + (lp[dim + d] - lp[d]) * k / (n - 1.0);
            any = inside(p);
          }
        if (!any)
          fail("Line probes",
               "line " + std::to_string(l + 1) +
                 " has none of its points inside the mesh");
      }
    if (post.prism)
      {
        // The prism D x D/2 beside the pile (Terzaghi 1943): its base at
        // the pile's tip and its centre (the soil of i_cr) must lie in the
        // mesh.
        const double D = post.penetration, zb = post.ground_level - D;
        std::vector<Point<dim>> points;
        for (const double f : {0.02, 0.5, 0.98})
          {
            Point<dim> p;
            p[0]       = post.pile_x + post.prism_side * f * 0.5 * D;
            p[dim - 1] = zb;
            points.push_back(p);
          }
        Point<dim> centre;
        centre[0]       = post.pile_x + post.prism_side * 0.25 * D;
        centre[dim - 1] = post.ground_level - 0.5 * D;
        points.push_back(centre);
        for (const auto &p : points)
          if (!inside(p))
            {
              std::ostringstream s;
              s << "the prism of depth " << D << " m below the ground level "
                << post.ground_level << " m, from x = " << post.pile_x
                << " m to " << post.pile_x + post.prism_side * 0.5 * D
                << " m, leaves the mesh at " << text(p)
                << ": check Sheet pile x, Ground level, Penetration depth "
                   "and Downstream side";
              fail("Terzaghi prism", s.str());
            }
      }
  }

  template <int dim>
  PrismResult
  SeepageOutput<dim>::terzaghi_prism() const
  {
    PrismResult        r;
    const double       D = post.penetration, zb = post.ground_level - D;
    const unsigned int n   = 41;
    double             sum = 0;
    for (unsigned int k = 0; k < n; ++k)
      {
        // base of the prism, from just off the pile to D/2 downstream
        const double x =
          post.pile_x + post.prism_side * (1e-6 + 0.5 * D * k / (n - 1));
        Point<dim> p;
        p[0]       = x;
        p[dim - 1] = zb;
        double         psi;
        Tensor<1, dim> gh;
        if (problem.evaluate(p, psi, gh))
          {
            const double w = (k == 0 || k == n - 1) ? 0.5 : 1.0;
            sum += w * (psi + zb - post.tailwater_head);
          }
      }
    r.mean_excess_head = sum / (n - 1);
    // soil of the prism (its centre)
    Point<dim> c;
    c[0]       = post.pile_x + post.prism_side * 0.25 * D;
    c[dim - 1] = post.ground_level - 0.5 * D;
    double icr = -1;
    for (const auto &cell : problem.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned() && cell->point_inside(c))
        icr = problem.soil(cell->material_id()).critical_gradient();
    r.critical_gradient      = Utilities::MPI::max(icr, problem.comm);
    r.safety_factor          = r.mean_excess_head > 0
                                 ? r.critical_gradient * D / r.mean_excess_head
                                 : std::numeric_limits<double>::infinity();
    r.safety_factor_friction = r.safety_factor * (1 + post.k0 * post.tan_phi);
    return r;
  }

  template <int dim>
  double
  SeepageOutput<dim>::head_difference(const double t) const
  {
    double h = -std::numeric_limits<double>::infinity();
    for (const auto &bc : problem.parameters.boundaries)
      if ((bc.type == "total head" || bc.type == "reservoir") &&
          !bc.hydrograph.rows.empty())
        h = std::max(h, bc.hydrograph.value(t));
    return std::isfinite(h) ? h - post.tailwater_head
                            : std::numeric_limits<double>::quiet_NaN();
  }

  template <int dim>
  void
  SeepageOutput<dim>::write_field_samples()
  {
    // One row per cell centre: the maps of the report (FS map, head
    // contours) are drawn from these by apps/plot_report.py.
    const auto                 &dh = problem.get_dof_handler();
    FEValues<dim>               fv(problem.get_mapping(),
                     dh.get_fe(),
                     QMidpoint<dim>(),
                     update_values | update_gradients |
                       update_quadrature_points);
    std::vector<double>         v(1);
    std::vector<Tensor<1, dim>> g(1);
    std::vector<double>         mine;
    const std::size_t           width = 6 + cell_fields.size();
    for (const auto &cell : dh.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(problem.solution(), v);
          fv.get_function_gradients(problem.solution(), g);
          const Point<dim> &c    = fv.quadrature_point(0);
          const double      i_up = -(g[0][dim - 1] + 1.0);
          const double      icr =
            problem.soil(cell->material_id()).critical_gradient();
          mine.insert(mine.end(),
                      {c[0],
                       c[dim - 1],
                       v[0],
                       v[0] + c[dim - 1],
                       i_up,
                       i_up > 0 ? std::min(icr / i_up, 100.0) : 100.0});
          for (const auto &f : cell_fields)
            mine.push_back((*f.second)[cell->active_cell_index()]);
        }
    const auto all = Utilities::MPI::gather(problem.comm, mine, 0);
    if (!run.is_writer())
      return;
    std::vector<std::string> columns = {"x_m",
                                        "z_m",
                                        "pressure_head_m",
                                        "total_head_m",
                                        "upward_gradient",
                                        "local_safety_factor"};
    for (const auto &f : cell_fields)
      columns.push_back(f.first);
    CsvTable csv(run.file(numbered("fem_field", ".csv")),
                 columns,
                 {"cell-centre samples at t = " +
                  std::to_string(problem.time()) +
                  " s; local FS = i_cr / i_up (100 where the flow is not "
                  "upward)"});
    for (const auto &part : all)
      for (std::size_t k = 0; k + width <= part.size(); k += width)
        csv.add_row(
          std::vector<double>(part.begin() + k, part.begin() + k + width));
    csv.flush();
    run.add_file("fem_field_NNNN.csv",
                 "cell-centre samples of pressure head, total head, upward "
                 "gradient and local FS (and the bubble fields), per output");
  }

  template <int dim>
  void
  SeepageOutput<dim>::write()
  {
    const double t      = problem.time();
    const bool   writer = run.is_writer();
    if (post.vtu)
      write_vtu();
    if (post.vtu && dim == 2)
      write_field_samples();
    if (post.boundary_flux || post.water_balance)
      {
        std::vector<double> row = {t};
        for (double q : problem.boundary_inflow())
          row.push_back(q);
        const auto &wb = problem.water_balance();
        row.insert(row.end(),
                   {wb.storage_change, wb.inflow, wb.relative_error()});
        fluxes->add_row(row);
        if (writer)
          {
            fluxes->flush();
            run.add_file("fem_boundary_fluxes.csv",
                         "boundary inflow per slot and water balance");
          }
      }
    if (probes)
      {
        std::vector<double> row = {t};
        for (const auto &pp : post.point_probes)
          {
            Point<dim> p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = pp[d];
            double         psi = std::numeric_limits<double>::quiet_NaN();
            Tensor<1, dim> gh;
            problem.evaluate(p, psi, gh);
            row.push_back(psi);
            row.push_back(psi + p[dim - 1]);
          }
        probes->add_row(row);
        if (writer)
          {
            probes->flush();
            run.add_file("fem_probes.csv", "psi and h at the point probes");
          }
      }
    for (std::size_t l = 0; l < post.line_probes.size(); ++l)
      {
        const auto        &lp = post.line_probes[l];
        const unsigned int n  = static_cast<unsigned int>(lp.back());
        CsvTable           csv(
          run.file(numbered("fem_line_probe_" + std::to_string(l + 1), ".csv")),
          {"s_m", "x_m", "z_m", "psi_m", "h_m"},
          {"time_s = " + std::to_string(t)});
        Point<dim> a, b;
        for (unsigned int d = 0; d < dim; ++d)
          {
            a[d] = lp[d];
            b[d] = lp[dim + d];
          }
        for (unsigned int k = 0; k < n; ++k)
          {
            const Point<dim> p   = a + (b - a) * (double(k) / (n - 1));
            double           psi = std::numeric_limits<double>::quiet_NaN();
            Tensor<1, dim>   gh;
            problem.evaluate(p, psi, gh);
            csv.add_row(
              {p.distance(a), p[0], p[dim - 1], psi, psi + p[dim - 1]});
          }
        if (writer)
          csv.flush();
      }
    if (dim == 2 && (post.phreatic_line || water_table))
      {
        const auto segs = phreatic_segments();
        if (post.phreatic_line)
          {
            CsvTable csv(run.file(numbered("fem_phreatic_line", ".csv")),
                         {"x1_m", "z1_m", "x2_m", "z2_m"},
                         {"psi = 0 segments at time_s = " + std::to_string(t)});
            for (const auto &s : segs)
              csv.add_row({s[0], s[1], s[2], s[3]});
            if (writer)
              csv.flush();
          }
        if (water_table)
          {
            std::vector<double> row = {t};
            for (double x : post.water_table_stations)
              row.push_back(water_table_height(segs, x));
            water_table->add_row(row);
            if (writer)
              {
                water_table->flush();
                run.add_file("fem_water_table.csv",
                             "water-table height over time");
              }
          }
      }
    if (safety)
      {
        const auto   prism = terzaghi_prism();
        const double dh    = head_difference(t);
        const double local = min_local_safety_factor();
        safety->add_row({t,
                         dh,
                         prism.mean_excess_head,
                         prism.safety_factor,
                         prism.safety_factor_friction,
                         local});
        prism_history.push_back(
          {dh, prism.safety_factor, prism.safety_factor_friction});
        if (writer)
          {
            safety->flush();
            run.add_file("fem_safety_factors.csv",
                         "head difference, Terzaghi prism FS (plain and with "
                         "side friction), minimum local FS over time");
          }
      }
    if (!post.exit_gradient_group.empty())
      {
        const auto rows = exit_gradient(post.exit_gradient_group);
        CsvTable   csv(run.file(numbered("fem_exit_gradient", ".csv")),
                     {"x_m", "z_m", "i_up", "i_magnitude"},
                     {"exit gradient along '" + post.exit_gradient_group +
                        "' at time_s = " + std::to_string(t)});
        max_exit_gradient = 0;
        for (const auto &r : rows)
          {
            csv.add_row({r[0], r[1], r[2], r[3]});
            max_exit_gradient = std::max(max_exit_gradient, r[2]);
          }
        if (writer)
          csv.flush();
      }
    ++counter;
  }

  template <int dim>
  void
  SeepageOutput<dim>::finish()
  {
    const auto    &prm = problem.parameters;
    nlohmann::json q   = nlohmann::json::object();
    for (std::size_t b = 0; b < prm.boundaries.size(); ++b)
      q[slot_name(prm.boundaries[b])] = problem.boundary_inflow()[b];
    run.set_result("fem_boundary_inflow_m3_per_s", q);
    run.set_result("fem_water_balance_relative_error",
                   problem.water_balance().relative_error());
    run.set_result("fem_time_s", problem.time());
    run.set_result("fem_steps", problem.n_steps);
    run.set_result("fem_failed_steps", problem.n_failed_steps);
    run.set_result("fem_nonlinear_iterations", problem.total_nonlinear);
    run.set_result("fem_linear_iterations", problem.total_linear);
    run.set_result("fem_dofs", problem.get_dof_handler().n_dofs());
    const double fs = min_local_safety_factor();
    if (std::isfinite(fs))
      run.set_result("fem_min_local_safety_factor", fs);
    if (!post.exit_gradient_group.empty())
      run.set_result("fem_max_exit_gradient", max_exit_gradient);
    if (post.prism)
      {
        const auto p = terzaghi_prism();
        run.set_result("fem_prism_mean_excess_head_m", p.mean_excess_head);
        run.set_result("fem_prism_safety_factor", p.safety_factor);
        run.set_result("fem_prism_safety_factor_side_friction",
                       p.safety_factor_friction);
        // Critical head of a raising test: the head difference at which the
        // prism FS first reaches 1, interpolated between output times.  If
        // it never does, the saturated steady flow is linear in the head,
        // so FS scales as 1/dH and dH_cr = dH FS from the last output.
        for (const unsigned int which : {1u, 2u})
          {
            double dh_cr   = std::numeric_limits<double>::quiet_NaN();
            bool   crossed = false;
            for (std::size_t k = 0; k < prism_history.size(); ++k)
              {
                const auto &r = prism_history[k];
                // Rows without a driving head (the initial state) say
                // nothing about seepage failure.
                if (!(r[0] > 0))
                  continue;
                if (r[which] <= 1.0)
                  {
                    dh_cr = r[0];
                    if (k > 0 && prism_history[k - 1][0] > 0 &&
                        prism_history[k - 1][which] > 1.0)
                      {
                        const auto  &q = prism_history[k - 1];
                        const double w =
                          (q[which] - 1.0) / (q[which] - r[which]);
                        dh_cr = q[0] + w * (r[0] - q[0]);
                      }
                    crossed = true;
                    break;
                  }
              }
            if (!crossed && !prism_history.empty() &&
                std::isfinite(prism_history.back()[0]) &&
                std::isfinite(prism_history.back()[which]))
              dh_cr = prism_history.back()[0] * prism_history.back()[which];
            const std::string key =
              which == 1 ? "fem_prism_critical_head_m"
                         : "fem_prism_critical_head_side_friction_m";
            if (std::isfinite(dh_cr))
              {
                run.set_result(key, dh_cr);
                run.set_result(key + "_method",
                               crossed ? "FS = 1 reached in the run"
                                       : "scaled: dH FS at the last output");
              }
          }
      }
  }

  template class SeepageOutput<2>;
  template class SeepageOutput<3>;
  template void
  check_postprocessing_geometry(const RichardsProblem<2> &);
  template void
  check_postprocessing_geometry(const RichardsProblem<3> &);
} // namespace seepfail::fem
