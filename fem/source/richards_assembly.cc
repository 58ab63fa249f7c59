// The Newton assembly of the Richards solver: residual, Jacobian and boundary
// inflow in one pass over the cells (see richards_problem.h and, for the
// equations, steady_solver.cc):
//   R_i  = int grad(phi_i) . K k_r(psi) grad(psi + z) - int f phi_i
//          + w_i [theta(psi_i) - theta(psi_i^n)
//                 + S_s S_w(psi_i) (psi_i - psi_i^n)] / dt,
//   J_ij = int grad(phi_i) . K (k_r grad(phi_j)
//                               + dk_r/dpsi phi_j grad(psi + z))
//          + delta_ij w_i [C(psi_i) + S_s S_w(psi_i)
//                          + S_s C(psi_i)/theta_s (psi_i - psi_i^n)] / dt,
// w_i = int phi_i by the Gauss-Lobatto rule whose points are the nodes
// (Celia, Bouloutas & Zarba 1990, eq. 16, lumped).
//
// The discrete equations are those of the cell-by-cell formulas; what is
// reused is what does not change while the mesh is fixed:
// - the storage term is nodal (the lumped quadrature points are the nodes),
//   so theta, C and S_w are evaluated once per node and soil, not once per
//   cell touching the node (8 times in 3D), and theta(psi^n) once per step;
// - each cell's DoF positions in the ghosted local vectors, its global rows
//   and its lumped weights are tabulated once, so the nodal values are read
//   straight from the local arrays (no per-cell allocation);
// - a cell without constrained DoFs adds its whole matrix with one
//   MatSetValues call; only cells with a constraint go through
//   AffineConstraints::distribute_local_to_global;
// - residual and load are summed into local arrays and sent to the owners
//   once, and the right-hand side is -R on the free rows (what the
//   constraint-aware assembly of -R gave, its constrained rows zero).
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace seepfail::fem
{
  using namespace dealii;

  namespace
  {
    /// Read access to the owned and ghost entries of a ghosted PETSc
    /// vector, in PETSc's local order (owned, then ghosts).
    class LocalValues
    {
    public:
      explicit LocalValues(const PETScWrappers::MPI::Vector &v)
          : global(static_cast<const Vec &>(v))
      {
        VecGhostGetLocalForm(global, &local);
        VecGetArrayRead(local ? local : global, &data);
      }
      ~LocalValues()
      {
        VecRestoreArrayRead(local ? local : global, &data);
        if (local)
          VecGhostRestoreLocalForm(global, &local);
      }
      LocalValues(const LocalValues &) = delete;
      LocalValues &
      operator=(const LocalValues &) = delete;

      const PetscScalar *data = nullptr;

    private:
      Vec global;
      Vec local = nullptr;
    };

    /// Sum the local contributions @p values (owned, then ghost entries)
    /// into the owned vector @p v: the owned ones in place, the ghost ones
    /// sent to their owners.
    void
    add_local_sums(PETScWrappers::MPI::Vector  &v,
                   const std::vector<double>   &values,
                   const unsigned int           n_owned,
                   const std::vector<PetscInt> &ghost_rows)
    {
      PetscScalar *x;
      VecGetArray(v, &x);
      std::copy(values.begin(), values.begin() + n_owned, x);
      VecRestoreArray(v, &x);
      if (!ghost_rows.empty())
        VecSetValues(v,
                     static_cast<PetscInt>(ghost_rows.size()),
                     ghost_rows.data(),
                     values.data() + n_owned,
                     ADD_VALUES);
      VecAssemblyBegin(v);
      VecAssemblyEnd(v);
    }
  } // namespace

  template <int dim>
  void
  RichardsProblem<dim>::build_assembly_cache()
  {
    AssemblyCache &c     = cache;
    c                    = AssemblyCache();
    const unsigned int n = fe.n_dofs_per_cell();
    AssertThrow(owned.is_contiguous(),
                ExcMessage("the Newton assembly needs contiguous owned DoFs"));
    c.ghosts = relevant;
    c.ghosts.subtract_set(owned);
    c.first_owned = owned.n_elements() > 0 ? owned.nth_index_in_set(0) : 0;
    c.n_owned     = owned.n_elements();
    for (const auto g : c.ghosts)
      c.ghost_rows.push_back(static_cast<PetscInt>(g));
    const auto local_index = [&](const types::global_dof_index g) {
      return c.local_index(g);
    };
    // PETSc keeps the ghosts of a vector in the order of the index set
    // deal.II passed it (relevant minus owned); check that once
    {
      PETScWrappers::MPI::Vector v(owned, comm), w(owned, relevant, comm);
      {
        PetscScalar *x;
        VecGetArray(v, &x);
        for (unsigned int k = 0; k < c.n_owned; ++k)
          x[k] = static_cast<double>(c.first_owned + k);
        VecRestoreArray(v, &x);
      }
      w = v;
      const LocalValues local(w);
      bool              same = true;
      for (const auto g : relevant)
        same = same && local.data[local_index(g)] == static_cast<double>(g);
      AssertThrow(same,
                  ExcMessage("unexpected ghost layout of a PETSc vector"));
    }

    // the lumped weights need the Gauss-Lobatto points on the nodes
    const QGaussLobatto<dim> q_mass(fe.degree + 1);
    FEValues<dim> fm(mapping, fe, q_mass, update_values | update_JxW_values);
    const QGauss<dim>         quadrature(fe.degree + 1);
    std::vector<unsigned int> node_of_point(q_mass.size(), n);
    for (unsigned int q = 0; q < q_mass.size(); ++q)
      for (unsigned int i = 0; i < n; ++i)
        {
          const double v = fe.shape_value(i, q_mass.point(q));
          if (std::abs(v - 1) < 1e-12)
            node_of_point[q] = i;
          else
            AssertThrow(std::abs(v) < 1e-12,
                        ExcMessage("the lumped storage needs the support "
                                   "points on the Gauss-Lobatto points"));
        }
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int j = 0; j < n; ++j)
        c.shape_values.push_back(fe.shape_value(j, quadrature.point(q)));

    c.soil_nodes.resize(soils.size());
    std::vector<std::vector<bool>> touched(
      soils.size(),
      std::vector<bool>(relevant.n_elements(), false));
    std::vector<types::global_dof_index> dofs(n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto k = soil_of_material.find(cell->material_id());
          AssertThrow(k != soil_of_material.end(),
                      ExcMessage("cell material id " +
                                 std::to_string(cell->material_id()) +
                                 " has no soil"));
          c.soil_index.push_back(k->second);
          cell->get_dof_indices(dofs);
          unsigned char flags = 0;
          for (const auto g : dofs)
            {
              const unsigned int l = local_index(g);
              c.local_dofs.push_back(l);
              c.rows.push_back(static_cast<PetscInt>(g));
              if (hanging.is_constrained(g))
                flags |= 1;
              if (!touched[k->second][l])
                {
                  touched[k->second][l] = true;
                  c.soil_nodes[k->second].push_back(l);
                }
            }
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const int slot = boundary_slot(cell->face(f)->boundary_id());
                if (slot >= 0 &&
                    (parameters.boundaries[slot].type == "flux" ||
                     parameters.boundaries[slot].type == "rainfall"))
                  flags |= 2;
              }
          c.flags.push_back(flags);
          fm.reinit(cell);
          std::vector<double> w(n, 0.0);
          for (unsigned int q = 0; q < q_mass.size(); ++q)
            w[node_of_point[q]] += fm.JxW(q);
          c.lumped_weights.insert(c.lumped_weights.end(), w.begin(), w.end());
        }
    const std::size_t n_local = relevant.n_elements();
    const double      nan     = std::numeric_limits<double>::quiet_NaN();
    c.theta_old.assign(soils.size(), std::vector<double>(n_local, 0.0));
    c.psi_old_seen.assign(soils.size(), std::vector<double>(n_local, nan));
    c.storage.assign(soils.size(), std::vector<double>(n_local, 0.0));
    c.storage_slope.assign(soils.size(), std::vector<double>(n_local, 0.0));
    for (const auto &s : soils)
      c.conductivity.push_back(conductivity_tensor(s));
    c.local_r.assign(n_local, 0.0);
    c.local_load.assign(n_local, 0.0);
  }

  template <int dim>
  void
  RichardsProblem<dim>::assemble_residual(const double dt)
  {
    assemble_newton_system(false, current_time, dt, false);
  }

  template <int dim>
  void
  RichardsProblem<dim>::assemble_newton_system(const bool   saturated,
                                               const double t,
                                               const double dt,
                                               const bool   with_jacobian)
  {
    const auto            started   = std::chrono::steady_clock::now();
    const bool            transient = std::isfinite(dt);
    AssemblyCache        &c         = cache;
    const unsigned int    n         = fe.n_dofs_per_cell();
    const QGauss<dim>     quadrature(fe.degree + 1);
    const unsigned int    n_q = quadrature.size();
    const QGauss<dim - 1> q_face(fe.degree + 1);
    FEValues<dim>         fv(mapping,
                     fe,
                     quadrature,
                     update_gradients | update_JxW_values |
                       (source_term ? update_quadrature_points
                                            : update_default));
    FEFaceValues<dim>     ff(mapping,
                         fe,
                         q_face,
                         update_values | update_JxW_values);
    std::fill(c.local_r.begin(), c.local_r.end(), 0.0);
    if (with_jacobian)
      {
        matrix = 0;
        std::fill(c.local_load.begin(), c.local_load.end(), 0.0);
      }
    const LocalValues psi_values(psi), psi_old_values(psi_old);
    const double     *psi_a = psi_values.data, *psi_n = psi_old_values.data;

    // nodal storage terms (theta(psi^n) only when psi^n changed)
    if (transient)
      for (unsigned int k = 0; k < soils.size(); ++k)
        {
          const Soil  &s  = soils[k];
          const double Ss = s.specific_storage;
          for (const unsigned int l : c.soil_nodes[k])
            {
              if (!(psi_n[l] == c.psi_old_seen[k][l]))
                {
                  c.theta_old[k][l]    = s.water_content(psi_n[l]);
                  c.psi_old_seen[k][l] = psi_n[l];
                }
              double th, C = 0;
              if (with_jacobian)
                s.water_content_and_capacity(psi_a[l], th, C);
              else
                th = s.water_content(psi_a[l]);
              const double Sw       = th / s.theta_s;
              const double dpsi     = psi_a[l] - psi_n[l];
              c.storage[k][l]       = th - c.theta_old[k][l] + Ss * Sw * dpsi;
              c.storage_slope[k][l] = C + Ss * (Sw + C / s.theta_s * dpsi);
            }
        }

    std::vector<double>                  A(n * n), b(n), psi_c(n);
    FullMatrix<double>                   A_full(n, n);
    Vector<double>                       bn(n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<Tensor<1, dim>>          K_grad_phi(n);
    Tensor<1, dim>                       ez;
    ez[dim - 1]       = 1;
    const double beta = capillary_scale;
    // add v (cell order) into the local array, through the hanging-node
    // constraints where the cell has them
    const auto add_local = [&](const unsigned int   cell_index,
                               const unsigned char  flags,
                               const double        *v,
                               std::vector<double> &target) {
      const unsigned int *loc = &c.local_dofs[cell_index * n];
      if (!(flags & 1))
        {
          for (unsigned int i = 0; i < n; ++i)
            target[loc[i]] += v[i];
          return;
        }
      for (unsigned int i = 0; i < n; ++i)
        {
          const auto g =
            static_cast<types::global_dof_index>(c.rows[cell_index * n + i]);
          if (!hanging.is_constrained(g))
            target[loc[i]] += v[i];
          else
            for (const auto &[m, weight] : *hanging.get_constraint_entries(g))
              target[c.local_index(m)] += weight * v[i];
        }
    };

    unsigned int cell_index = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int   k     = c.soil_index[cell_index];
          const unsigned char  flags = c.flags[cell_index];
          const Soil          &s     = soils[k];
          const Tensor<2, dim> K =
            conductivity_factor_of(cell) * c.conductivity[k];
          const unsigned int *loc = &c.local_dofs[cell_index * n];
          for (unsigned int j = 0; j < n; ++j)
            psi_c[j] = psi_a[loc[j]];
          std::fill(b.begin(), b.end(), 0.0);
          if (with_jacobian)
            std::fill(A.begin(), A.end(), 0.0);
          fv.reinit(cell);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double  *phi   = &c.shape_values[q * n];
              double         psi_q = 0;
              Tensor<1, dim> grad_q;
              for (unsigned int j = 0; j < n; ++j)
                {
                  psi_q += phi[j] * psi_c[j];
                  grad_q += psi_c[j] * fv.shape_grad(j, q);
                }
              // (closed form for van Genuchten, else a backward difference)
              double kr = 1.0, dkr = 0.0;
              if (!saturated)
                {
                  if (with_jacobian)
                    {
                      s.model->relative_conductivity_and_slope(beta * psi_q,
                                                               kr,
                                                               dkr);
                      dkr *= beta;
                    }
                  else
                    kr = s.relative_conductivity(beta * psi_q);
                }
              const Tensor<1, dim> flux = K * (grad_q + ez); // / k_r
              const double         src =
                source_term ? source_term(fv.quadrature_point(q)) : 0.0;
              const double JxW = fv.JxW(q);
              if (with_jacobian)
                for (unsigned int j = 0; j < n; ++j)
                  K_grad_phi[j] = K * fv.shape_grad(j, q);
              for (unsigned int i = 0; i < n; ++i)
                {
                  const Tensor<1, dim> &gi      = fv.shape_grad(i, q);
                  const double          gi_flux = gi * flux;
                  b[i] += (kr * gi_flux - src * phi[i]) * JxW;
                  if (with_jacobian)
                    {
                      const double gi_fluxd = dkr * gi_flux * JxW;
                      const double krJxW    = kr * JxW;
                      double      *Ai       = &A[i * n];
                      for (unsigned int j = 0; j < n; ++j)
                        Ai[j] +=
                          krJxW * (K_grad_phi[j] * gi) + gi_fluxd * phi[j];
                    }
                }
            }
          if (transient)
            {
              const double *w = &c.lumped_weights[cell_index * n];
              for (unsigned int i = 0; i < n; ++i)
                {
                  b[i] += w[i] / dt * c.storage[k][loc[i]];
                  if (with_jacobian)
                    A[i * n + i] += w[i] / dt * c.storage_slope[k][loc[i]];
                }
            }
          add_local(cell_index, flags, b.data(), c.local_r);
          if (with_jacobian)
            {
              if (flags & 2)
                {
                  bn = 0;
                  add_boundary_inflow(cell, ff, t, bn);
                  add_local(cell_index, flags, bn.begin(), c.local_load);
                }
              bool constrained = false;
              for (unsigned int i = 0; i < n && !constrained; ++i)
                constrained = constraints.is_constrained(
                  static_cast<types::global_dof_index>(
                    c.rows[cell_index * n + i]));
              if (!constrained)
                MatSetValues(matrix,
                             n,
                             &c.rows[cell_index * n],
                             n,
                             &c.rows[cell_index * n],
                             A.data(),
                             ADD_VALUES);
              else
                {
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      dofs[i] = static_cast<types::global_dof_index>(
                        c.rows[cell_index * n + i]);
                      for (unsigned int j = 0; j < n; ++j)
                        A_full(i, j) = A[i * n + j];
                    }
                  constraints.distribute_local_to_global(A_full, dofs, matrix);
                }
            }
          ++cell_index;
        }

    PETScWrappers::MPI::Vector r(owned, comm);
    add_local_sums(r, c.local_r, c.n_owned, c.ghost_rows);
    residual = r;
    if (with_jacobian)
      {
        matrix.compress(VectorOperation::add);
        PETScWrappers::MPI::Vector load(owned, comm);
        add_local_sums(load, c.local_load, c.n_owned, c.ghost_rows);
        neumann_load = load;
        // -R on the free rows: the constrained rows of a Newton update are
        // zero (homogeneous constraints)
        VecWAXPY(rhs, -1.0, r, load);
        constraints.set_zero(rhs);
      }
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
        .count();
    (with_jacobian ? assembly_seconds : residual_seconds) += seconds;
  }

  template void
  RichardsProblem<2>::build_assembly_cache();
  template void
  RichardsProblem<3>::build_assembly_cache();
  template void
  RichardsProblem<2>::assemble_residual(double);
  template void
  RichardsProblem<3>::assemble_residual(double);
  template void
  RichardsProblem<2>::assemble_newton_system(bool, double, double, bool);
  template void
  RichardsProblem<3>::assemble_newton_system(bool, double, double, bool);
} // namespace seepfail::fem
