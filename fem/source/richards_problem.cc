// The Richards solver: mesh, soils, boundary nodes, constraints, the
// linear solve (see richards_problem.h; the assemblies are in
// richards_assembly.cc, the time stepping in richards_time_loop.cc).
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace seepfail::fem
{
  using namespace dealii;

  double
  WaterBalance::relative_error() const
  {
    const double scale =
      std::max({std::abs(inflow), std::abs(storage_change), 1e-300});
    return std::abs(storage_change - inflow) / scale;
  }

  namespace
  {
    /// Active-set changes of one boundary node within a time step before
    /// it is held at psi = 0.
    constexpr unsigned int max_switches_per_step = 4;

    std::shared_ptr<HydraulicModel>
    make_model(const SoilParameters &p, double theta_s)
    {
      if (p.model == "brooks corey")
        return std::make_shared<BrooksCorey>(p.bc_air_entry, p.bc_lambda);
      if (p.model == "seed k theta")
        return std::make_shared<SeedConductivity>(p.vg_alpha,
                                                  p.vg_n,
                                                  p.theta_r,
                                                  theta_s);
      if (p.model == "tabulated")
        return std::make_shared<TabulatedModel>(p.table, p.theta_r, theta_s);
      return std::make_shared<VanGenuchtenMualem>(p.vg_alpha,
                                                  p.vg_n,
                                                  p.mualem_L);
    }
  } // namespace

  template <int dim>
  RichardsProblem<dim>::RichardsProblem(const SeepageParameters &prm,
                                        MPI_Comm                 comm)
      : parameters(prm)
      , comm(comm)
      , triangulation(comm)
      , fe(prm.mesh.degree)
      , mapping(1)
      , dof_handler(triangulation)
  {
    AssertThrow(prm.dim == dim, ExcMessage("dimension mismatch"));
    // Soils by material id (= Gmsh physical tag of the cell group).
    for (const auto &sp : prm.soils)
      {
        Soil soil;
        soil.name             = sp.physical_groups.front();
        soil.porosity         = sp.effective_porosity();
        soil.void_ratio       = sp.effective_void_ratio();
        soil.theta_r          = sp.theta_r;
        soil.theta_s          = sp.theta_s < 0 ? soil.porosity : sp.theta_s;
        soil.model            = make_model(sp, soil.theta_s);
        soil.specific_storage = sp.specific_storage;
        soil.specific_gravity = sp.specific_gravity;
        soil.relative_density =
          sp.e_max > sp.e_min
            ? std::clamp((sp.e_max - soil.void_ratio) / (sp.e_max - sp.e_min),
                         0.0,
                         1.0)
            : 0.5;
        soil.anisotropy_angle = sp.anisotropy_angle_deg * M_PI / 180.0;
        for (unsigned int d = 0; d < 3; ++d)
          soil.saturated_conductivity[d] =
            sp.saturated_conductivity
              [std::min<std::size_t>(d, sp.saturated_conductivity.size() - 1)];
        if (sp.saturated_conductivity.size() == 2 && dim == 3)
          { // (horizontal, vertical) in 3D
            soil.saturated_conductivity[2] = sp.saturated_conductivity[1];
            soil.saturated_conductivity[1] = sp.saturated_conductivity[0];
          }
        for (const auto &g : sp.physical_groups)
          soil_of_material[prm.mesh.cell_groups.at(g)] = soils.size();
        soils.push_back(soil);
      }
    for (unsigned int b = 0; b < prm.boundaries.size(); ++b)
      for (const auto &g : prm.boundaries[b].physical_groups)
        slot_of_boundary[prm.mesh.face_groups.at(g)] = b;
    inflow_rate.assign(prm.boundaries.size(), 0.0);
    if (const char *v = std::getenv("SEEPFAIL_FEM_VERBOSE"))
      verbose = std::string(v) == "1";
    make_mesh();
  }

  // --------------------------------------------------------------- the mesh
  template <int dim>
  void
  RichardsProblem<dim>::make_mesh()
  {
    const auto &m = parameters.mesh;
    if (m.source == "gmsh")
      {
        GridIn<dim> grid_in;
        grid_in.attach_triangulation(triangulation);
        std::ifstream in(m.file);
        AssertThrow(in, ExcMessage("cannot open mesh " + m.file.string()));
        grid_in.read_msh(in);
      }
    else if (m.source == "box")
      {
        Point<dim>                p0, p1;
        std::vector<unsigned int> reps(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            p0[d]   = m.lower[d];
            p1[d]   = m.upper[d];
            reps[d] = m.subdivisions[d];
          }
        GridGenerator::subdivided_hyper_rectangle(triangulation,
                                                  reps,
                                                  p0,
                                                  p1,
                                                  true);
        // colorize: x-=0, x+=1, y-=2, y+=3, z-=4, z+=5 -> our names' ids
        const std::vector<types::boundary_id> map2 = {1, 2, 3, 4};
        const std::vector<types::boundary_id> map3 = {1, 2, 5, 6, 3, 4};
        for (const auto &cell : triangulation.active_cell_iterators())
          {
            cell->set_material_id(1);
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  const auto b  = cell->face(f)->boundary_id();
                  auto       id = dim == 2 ? map2[b] : map3[b];
                  if (id == 4 && m.top_strip > 0 &&
                      cell->face(f)->center()[0] < m.lower[0] + m.top_strip)
                    id = 10; // 'top strip'
                  cell->face(f)->set_boundary_id(id);
                }
          }
      }
    else // box with sheet pile: an impermeable slit from the top down
      {
        AssertThrow(dim == 2, ExcMessage("sheet pile box is 2D"));
        const unsigned int nx = m.subdivisions[0], nz = m.subdivisions[1];
        const double       dx = (m.upper[0] - m.lower[0]) / nx;
        const double       dz = (m.upper[1] - m.lower[1]) / nz;
        const unsigned int ip =
          static_cast<unsigned int>(std::lround((m.pile_x - m.lower[0]) / dx));
        const unsigned int jb =
          nz - static_cast<unsigned int>(std::lround(m.pile_depth / dz));
        std::vector<Point<dim>> vertices;
        auto                    index = [&](unsigned int i, unsigned int j) {
          return j * (nx + 1) + i;
        };
        for (unsigned int j = 0; j <= nz; ++j)
          for (unsigned int i = 0; i <= nx; ++i)
            {
              Point<dim> p;
              p[0] = m.lower[0] + i * dx;
              p[1] = m.lower[1] + j * dz;
              vertices.push_back(p);
            }
        std::map<unsigned int, unsigned int> twin; // right side of the slit
        for (unsigned int j = jb + 1; j <= nz; ++j)
          {
            twin[index(ip, j)] = vertices.size();
            vertices.push_back(vertices[index(ip, j)]);
          }
        std::vector<CellData<dim>> cells;
        for (unsigned int j = 0; j < nz; ++j)
          for (unsigned int i = 0; i < nx; ++i)
            {
              CellData<dim>      c;
              const unsigned int v[4] = {index(i, j),
                                         index(i + 1, j),
                                         index(i, j + 1),
                                         index(i + 1, j + 1)};
              for (unsigned int k = 0; k < 4; ++k)
                {
                  c.vertices[k] = v[k];
                  if (i == ip && twin.count(v[k]))
                    c.vertices[k] = twin[v[k]];
                }
              c.material_id = 1;
              cells.push_back(c);
            }
        triangulation.create_triangulation(vertices, cells, SubCellData());
        const double eps = 1e-9 * (dx + dz);
        for (const auto &cell : triangulation.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const auto         c  = cell->face(f)->center();
                types::boundary_id id = 9; // the slit
                if (std::abs(c[0] - m.lower[0]) < eps)
                  id = 1;
                else if (std::abs(c[0] - m.upper[0]) < eps)
                  id = 2;
                else if (std::abs(c[1] - m.lower[1]) < eps)
                  id = 3;
                else if (std::abs(c[1] - m.upper[1]) < eps)
                  id = c[0] < m.pile_x ? 7 : 8;
                cell->face(f)->set_boundary_id(id);
              }
      }
    if (m.global_refinements > 0)
      triangulation.refine_global(m.global_refinements);
  }

  template <int dim>
  const Soil &
  RichardsProblem<dim>::soil(types::material_id id) const
  {
    const auto it = soil_of_material.find(id);
    AssertThrow(it != soil_of_material.end(),
                ExcMessage("cell material id " + std::to_string(id) +
                           " has no soil"));
    return soils[it->second];
  }

  template <int dim>
  Tensor<2, dim>
  RichardsProblem<dim>::conductivity_tensor(const Soil &s) const
  {
    Tensor<2, dim> K;
    for (unsigned int d = 0; d < dim; ++d)
      K[d][d] = s.saturated_conductivity[d];
    if (dim == 2 && s.anisotropy_angle != 0)
      {
        const double   c = std::cos(s.anisotropy_angle);
        const double   n = std::sin(s.anisotropy_angle);
        Tensor<2, dim> R;
        R[0][0] = c;
        R[0][1] = -n;
        R[1][0] = n;
        R[1][1] = c;
        K       = R * K * transpose(R);
      }
    return K;
  }

  template <int dim>
  int
  RichardsProblem<dim>::boundary_slot(types::boundary_id id) const
  {
    const auto it = slot_of_boundary.find(id);
    return it == slot_of_boundary.end() ? -1 : static_cast<int>(it->second);
  }

  template <int dim>
  std::vector<types::boundary_id>
  RichardsProblem<dim>::face_ids(const std::string &group) const
  {
    const auto it = parameters.mesh.face_groups.find(group);
    if (it == parameters.mesh.face_groups.end())
      return {};
    return {static_cast<types::boundary_id>(it->second)};
  }

  // ------------------------------------------------------------------ setup
  template <int dim>
  void
  RichardsProblem<dim>::setup()
  {
    setup_system();
    find_boundary_nodes();
    set_initial_condition();
  }

  template <int dim>
  void
  RichardsProblem<dim>::setup_system()
  {
    dof_handler.distribute_dofs(fe);
    owned = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    hanging.clear();
    hanging.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, hanging);
    hanging.close();

    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, hanging, true);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    matrix.reinit(owned, owned, dsp, comm);
    if (linear_solver)
      linear_solver->reset(); // a new matrix: no hierarchy to keep
    rhs.reinit(owned, comm);
    psi_owned.reinit(owned, comm);
    psi.reinit(owned, relevant, comm);
    psi_old.reinit(owned, relevant, comm);
    residual.reinit(owned, relevant, comm);
    neumann_load.reinit(owned, relevant, comm);
    build_assembly_cache();
  }

  template <int dim>
  void
  RichardsProblem<dim>::find_boundary_nodes()
  {
    nodes.clear();
    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(mapping, dof_handler, support);
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const int slot = boundary_slot(cell->face(f)->boundary_id());
              if (slot < 0)
                continue;
              const std::string &type = parameters.boundaries[slot].type;
              NodeKind           kind;
              if (type == "total head")
                kind = NodeKind::head;
              else if (type == "reservoir")
                kind = NodeKind::reservoir;
              else if (type == "seepage face")
                kind = NodeKind::seepage;
              else if (type == "rainfall")
                kind = NodeKind::rainfall;
              else if (type == "flux")
                kind = NodeKind::flux;
              else
                continue;
              cell->face(f)->get_dof_indices(face_dofs);
              for (const auto i : face_dofs)
                {
                  auto it = nodes.find(i);
                  if (it == nodes.end())
                    nodes[i] = BoundaryNode{static_cast<unsigned int>(slot),
                                            kind,
                                            support.at(i)};
                  else if (static_cast<int>(kind) >
                           static_cast<int>(it->second.kind))
                    {
                      it->second.kind = kind;
                      it->second.slot = slot;
                    }
                }
            }
  }

  template <int dim>
  void
  RichardsProblem<dim>::set_initial_condition()
  {
    const auto &tp = parameters.time;
    VectorTools::interpolate(mapping,
                             dof_handler,
                             ScalarFunctionFromFunctionObject<dim>(
                               [&](const Point<dim> &p) {
                                 return tp.initial == "uniform"
                                          ? tp.initial_psi
                                          : tp.water_table - p[dim - 1];
                               }),
                             psi_owned);
    psi          = psi_owned;
    psi_old      = psi;
    current_time = 0;
    update_boundary_nodes(0.0, false);
  }

  // --------------------------------------------------- boundary conditions
  template <int dim>
  unsigned int
  RichardsProblem<dim>::update_boundary_nodes(double t, bool with_residual)
  {
    unsigned int switches = 0;
    for (auto &[i, node] : nodes)
      {
        const auto  &bc        = parameters.boundaries[node.slot];
        const double z         = node.point[dim - 1];
        const bool   was_fixed = node.fixed;
        const double psi_i     = psi[i];
        const double r_i       = with_residual ? residual[i] : 0.0;
        NodeKind     kind      = node.kind;
        if (kind == NodeKind::reservoir)
          {
            const double level = bc.hydrograph.value(t);
            if (z < level)
              {
                node.fixed     = true;
                node.psi_fixed = level - z;
                continue;
              }
            kind = NodeKind::seepage;
            if (was_fixed && node.psi_fixed > 0) // emerged from the water
              {
                node.fixed     = psi_i > 0 || !with_residual;
                node.psi_fixed = 0;
                continue;
              }
          }
        switch (kind)
          {
            case NodeKind::head:
              node.fixed     = true;
              node.psi_fixed = (head_override ? head_override(node.point)
                                              : bc.hydrograph.value(t)) -
                               z;
              break;
            case NodeKind::seepage:
              // outflow only at psi = 0 (active set on psi and the reaction)
              if (!node.fixed && psi_i > 1e-12)
                node.fixed = true;
              else if (node.fixed && with_residual && r_i > 1e-14)
                node.fixed = false;
              node.psi_fixed = 0;
              break;
            case NodeKind::rainfall:
              // ponding: psi = 0 while the soil takes less than the rain
              if (!node.fixed && psi_i > 1e-12)
                node.fixed = true;
              else if (node.fixed && with_residual &&
                       r_i > neumann_load[i] + 1e-14)
                node.fixed = false;
              node.psi_fixed = 0;
              break;
            default:
              node.fixed = false;
          }
        if (node.fixed != was_fixed)
          {
            // a node that keeps flipping (the exit point of a seepage
            // face sits between two nodes) is held at psi = 0
            if (++node.switches > max_switches_per_step)
              {
                node.fixed     = true;
                node.psi_fixed = 0;
                if (was_fixed)
                  continue;
              }
            if (owned.is_element(i))
              ++switches;
          }
      }
    return Utilities::MPI::sum(switches, comm);
  }

  template <int dim>
  void
  RichardsProblem<dim>::make_constraints()
  {
    constraints.clear();
    constraints.reinit(relevant);
    constraints.merge(hanging);
    for (const auto &[i, node] : nodes)
      if (node.fixed && !constraints.is_constrained(i))
        {
          constraints.add_line(i);
          constraints.set_inhomogeneity(i, node.psi_fixed);
        }
    constraints.close();
  }

  // --------------------------------------------------------------- assembly
  template <int dim>
  void
  RichardsProblem<dim>::add_boundary_inflow(
    const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
    dealii::FEFaceValues<dim>                                    &ff,
    const double                                                  t,
    dealii::Vector<double>                                       &bn) const
  {
    // Prescribed inflow q(t) of the flux and rainfall boundaries on the
    // cell's boundary faces: the Neumann load of the Picard and Newton
    // assemblies, int q phi_i ds.
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        {
          const int slot = boundary_slot(cell->face(f)->boundary_id());
          if (slot < 0)
            continue;
          const auto &bc = parameters.boundaries[slot];
          if (bc.type != "flux" && bc.type != "rainfall")
            continue;
          const double qin = bc.flux_history.value(t);
          ff.reinit(cell, f);
          for (unsigned int q = 0; q < ff.n_quadrature_points; ++q)
            for (unsigned int i = 0; i < bn.size(); ++i)
              bn(i) += qin * ff.shape_value(i, q) * ff.JxW(q);
        }
  }

  template <int dim>
  double
  RichardsProblem<dim>::storage_change() const
  {
    const QGaussLobatto<dim> q_mass(fe.degree + 1);
    FEValues<dim> fm(mapping, fe, q_mass, update_values | update_JxW_values);
    std::vector<double> psi_m(q_mass.size()), psi_n(q_mass.size());
    double              total = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const Soil &s = soil(cell->material_id());
          fm.reinit(cell);
          fm.get_function_values(psi, psi_m);
          fm.get_function_values(psi_old, psi_n);
          for (unsigned int q = 0; q < q_mass.size(); ++q)
            total += fm.JxW(q) *
                     (s.water_content(psi_m[q]) - s.water_content(psi_n[q]) +
                      s.specific_storage * s.saturation(psi_m[q]) *
                        (psi_m[q] - psi_n[q]));
        }
    return Utilities::MPI::sum(total, comm);
  }

  template <int dim>
  unsigned int
  RichardsProblem<dim>::solve_linear(double       relative_tolerance,
                                     bool         symmetric,
                                     bool         may_reuse,
                                     unsigned int max_iterations,
                                     double       acceptable_ratio)
  {
    const auto &sp = parameters.solver;
    // Symmetric Jacobi scaling D^{-1/2} A D^{-1/2}: rows of dry soil (k_r
    // and C tiny) are many orders smaller than saturated ones, and an
    // unscaled relative tolerance would leave them unsolved.
    PETScWrappers::MPI::Vector scale(owned, comm);
    MatGetDiagonal(matrix, scale);
    {
      PetscScalar *x;
      PetscInt     n_local;
      VecGetLocalSize(scale, &n_local);
      VecGetArray(scale, &x);
      for (PetscInt k = 0; k < n_local; ++k)
        x[k] = 1.0 / std::sqrt(std::max(std::abs(x[k]), 1e-300));
      VecRestoreArray(scale, &x);
    }
    MatDiagonalScale(matrix, scale, scale);
    VecPointwiseMult(rhs, rhs, scale);
    VecPointwiseDivide(psi_owned, psi_owned, scale);
    if (!linear_solver)
      linear_solver = std::make_unique<AMGKrylovSolver>(comm, sp.amg);
    const unsigned int iterations = linear_solver->solve(
      matrix,
      psi_owned,
      rhs,
      relative_tolerance > 0 ? relative_tolerance : sp.linear_tolerance,
      max_iterations > 0 ? max_iterations : sp.linear_max_iterations,
      symmetric && sp.linear_solver != "gmres",
      may_reuse,
      acceptable_ratio);
    VecPointwiseMult(psi_owned, psi_owned, scale);
    constraints.distribute(psi_owned);
    ++n_linear_solves;
    return iterations;
  }

  // step(), run() and evaluate() are in richards_time_loop.cc.
  template class RichardsProblem<2>;
  template class RichardsProblem<3>;
} // namespace seepfail::fem
