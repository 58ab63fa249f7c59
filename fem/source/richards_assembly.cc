// The assemblies of the Richards solver: the Newton residual, Jacobian and
// boundary inflow in one pass over the cells (see richards_problem.h and,
// for the equations, steady_solver.cc):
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
// - the geometric part of the stiffness, S^q_ij = JxW_q K grad(phi_j) .
//   grad(phi_i) at each Gauss point, is kept from the previous cell when
//   FEValues finds the cell a translation of it (structured meshes), so the
//   matrix is sum_q k_r(psi_q) S^q plus the slope terms; which cells are
//   is tabulated with the rest (FEValues::reinit and its translation test
//   were 3 % of a box3d run), and their FEValues are not reinitialised;
// - a cell without constrained DoFs adds its whole matrix straight into
//   the value arrays of the PETSc matrix's diagonal and off-diagonal
//   blocks, at positions tabulated once per sparsity pattern (MatSetValues
//   searched each entry's row and was 17 % of a box3d run, more than the
//   cell integration itself); a cell with a row owned elsewhere uses one
//   MatSetValues call, and only cells with a constraint go through
//   AffineConstraints::distribute_local_to_global;
// - residual and load are summed into local arrays and sent to the owners
//   once, and the right-hand side is -R on the free rows (what the
//   constraint-aware assembly of -R gave, its constrained rows zero).
// The modified Picard system of assemble_system() is built the same way,
// its lumped storage term nodal too (Celia et al. 1990, eq. 16).
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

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

    /// One locally owned cell as build_assembly_cache() tabulated it.
    struct CachedCell
    {
      template <typename Cache>
      CachedCell(Cache &c, const unsigned int index, const unsigned int n)
          : soil(c.soil_index[index])
          , loc(&c.local_dofs[index * n])
          , rows(&c.rows[index * n])
          , lumped_weights(&c.lumped_weights[index * n])
          , has_hanging(c.flags[index] & 1)
          , has_flux_face(c.flags[index] & 2)
      {}
      const unsigned int  soil; ///< index into the soils
      const unsigned int *loc;  ///< its DoFs' positions in the local arrays
      PetscInt           *rows; ///< its DoFs' global rows
      const double       *lumped_weights; ///< int phi_i [m^3 or m^2]
      const bool          has_hanging;    ///< a DoF is a hanging node
      const bool          has_flux_face;  ///< a face carries flux/rainfall
    };

    /// Add a vector @p v (n entries, cell order) of @p cell into the local
    /// array @p target, through the hanging-node constraints if it has
    /// hanging DoFs.
    template <typename LocalIndex>
    void
    add_cell_to_local(const AffineConstraints<double> &hanging,
                      const CachedCell                &cell,
                      const unsigned int               n,
                      const LocalIndex                &local_index,
                      const double                    *v,
                      std::vector<double>             &target)
    {
      for (unsigned int i = 0; i < n; ++i)
        {
          const auto g = static_cast<types::global_dof_index>(cell.rows[i]);
          if (!cell.has_hanging || !hanging.is_constrained(g))
            target[cell.loc[i]] += v[i];
          else
            for (const auto &[m, weight] : *hanging.get_constraint_entries(g))
              target[local_index(m)] += weight * v[i];
        }
    }

    /// S_e and dS_e/dpsi [1/m] of soil @p s at its local @p nodes, where
    /// psi is @p psi_local [m], in one call (vectorised for van Genuchten);
    /// @p psi is the gathered heads' buffer.
    template <typename SoilType, typename Nodes>
    void
    nodal_saturations(const SoilType      &s,
                      const Nodes         &nodes,
                      const double        *psi_local,
                      std::vector<double> &psi,
                      std::vector<double> &se,
                      std::vector<double> &dse)
    {
      psi.resize(nodes.size());
      se.resize(nodes.size());
      dse.resize(nodes.size());
      for (std::size_t r = 0; r < nodes.size(); ++r)
        psi[r] = psi_local[nodes[r]];
      s.model->effective_saturations(psi.data(),
                                     se.data(),
                                     dse.data(),
                                     nodes.size());
    }

    /// theta(psi^n) [-] of soil @p k (@p s) at the local node @p l, where
    /// psi^n is @p psi_n [m]; evaluated again only when psi^n changed.
    template <typename Cache, typename SoilType>
    double
    old_water_content(Cache             &c,
                      const unsigned int k,
                      const unsigned int l,
                      const SoilType    &s,
                      const double       psi_n)
    {
      if (!(psi_n == c.psi_old_seen[k][l]))
        {
          c.theta_old[k][l]    = s.water_content(psi_n);
          c.psi_old_seen[k][l] = psi_n;
        }
      return c.theta_old[k][l];
    }

    /// The value arrays of a PETSc AIJ matrix's diagonal and off-diagonal
    /// blocks (the latter null on one process), held while a cell loop
    /// adds to them directly at the slots of build_matrix_slots().
    class MatrixValues
    {
    public:
      explicit MatrixValues(Mat m)
      {
        split(m, diagonal_block, off_block, garray);
        MatSeqAIJGetArray(diagonal_block, &diagonal);
        if (off_block)
          MatSeqAIJGetArray(off_block, &off);
      }
      ~MatrixValues()
      {
        MatSeqAIJRestoreArray(diagonal_block, &diagonal);
        if (off_block)
          MatSeqAIJRestoreArray(off_block, &off);
      }
      MatrixValues(const MatrixValues &) = delete;
      MatrixValues &
      operator=(const MatrixValues &) = delete;
      /// @p A (n x n, row-major) at the cell's @p slots
      void
      add(const int *slots, const double *A, const unsigned int nn) const
      {
        for (unsigned int k = 0; k < nn; ++k)
          {
            const int s = slots[k];
            if (s >= 0)
              diagonal[s] += A[k];
            else
              off[-1 - s] += A[k];
          }
      }
      /// the diagonal and off-diagonal SeqAIJ blocks of @p m (and the
      /// global columns of the latter's local ones)
      static void
      split(Mat m, Mat &diagonal, Mat &off, const PetscInt *&columns)
      {
        MatType type;
        MatGetType(m, &type);
        off     = nullptr;
        columns = nullptr;
        if (std::string(type) == MATSEQAIJ)
          diagonal = m;
        else
          {
            AssertThrow(std::string(type) == MATMPIAIJ,
                        ExcMessage("the Richards assembly needs an AIJ "
                                   "matrix, not " +
                                   std::string(type)));
            MatMPIAIJGetSeqAIJ(m, &diagonal, &off, &columns);
          }
      }

    private:
      Mat             diagonal_block = nullptr, off_block = nullptr;
      const PetscInt *garray   = nullptr;
      PetscScalar    *diagonal = nullptr, *off = nullptr;
    };

    /// The compressed row structure (row starts, local columns) of a
    /// SeqAIJ matrix while it is held; none for a null matrix.
    struct RowStructure
    {
      explicit RowStructure(Mat m)
          : m(m)
      {
        if (!m)
          return;
        PetscBool done = PETSC_FALSE;
        MatGetRowIJ(m, 0, PETSC_FALSE, PETSC_FALSE, &n_rows, &ia, &ja, &done);
        AssertThrow(done,
                    ExcMessage("PETSc gave no row structure of the matrix"));
      }
      ~RowStructure()
      {
        if (!m)
          return;
        PetscBool done;
        MatRestoreRowIJ(m,
                        0,
                        PETSC_FALSE,
                        PETSC_FALSE,
                        &n_rows,
                        &ia,
                        &ja,
                        &done);
      }
      RowStructure(const RowStructure &) = delete;
      RowStructure                 &
      operator=(const RowStructure &) = delete;
      Mat             m;
      PetscInt        n_rows = 0;
      const PetscInt *ia = nullptr, *ja = nullptr;
    };

    /// Tabulate, for each locally owned cell whose rows are all owned,
    /// where its matrix entries are in the value arrays of @p m's blocks
    /// (the sparsity of an assembled matrix is fixed); mark such cells by
    /// bit 2 of their flags.
    template <typename Cache>
    void
    build_matrix_slots(Mat m, Cache &c, const unsigned int n)
    {
      Mat             diagonal, off;
      const PetscInt *columns;
      MatrixValues::split(m, diagonal, off, columns);
      PetscInt r0, r1, c0, c1;
      MatGetOwnershipRange(m, &r0, &r1);
      MatGetOwnershipRangeColumn(m, &c0, &c1);
      const RowStructure d(diagonal);
      const RowStructure o(off);
      AssertThrow(d.ia[d.n_rows] < std::numeric_limits<int>::max() &&
                    (!off || o.ia[o.n_rows] < std::numeric_limits<int>::max()),
                  ExcMessage("too many matrix entries on one process for "
                             "the assembly's slots"));
      const PetscInt   *ia = d.ia, *ja = d.ja, *ib = o.ia, *jb = o.ja;
      const std::size_t n_cells = c.flags.size();
      c.matrix_slots.assign(n_cells * n * n, 0);
      for (std::size_t cell = 0; cell < n_cells; ++cell)
        {
          const PetscInt *rows = &c.rows[cell * n];
          int            *slot = &c.matrix_slots[cell * n * n];
          bool            all  = true;
          for (unsigned int i = 0; i < n && all; ++i)
            {
              if (rows[i] < r0 || rows[i] >= r1)
                {
                  all = false;
                  break;
                }
              const PetscInt r = rows[i] - r0;
              for (unsigned int j = 0; j < n && all; ++j)
                {
                  const PetscInt col   = rows[j];
                  bool           found = false;
                  const bool     local = col >= c0 && col < c1;
                  if (local)
                    for (PetscInt k = ia[r]; k < ia[r + 1] && !found; ++k)
                      if (ja[k] == col - c0)
                        {
                          slot[i * n + j] = static_cast<int>(k);
                          found           = true;
                        }
                  if (!local && off)
                    for (PetscInt k = ib[r]; k < ib[r + 1] && !found; ++k)
                      if (columns[jb[k]] == col)
                        {
                          slot[i * n + j] = -1 - static_cast<int>(k);
                          found           = true;
                        }
                  all = found;
                }
            }
          if (all)
            c.flags[cell] |= 4;
          else
            c.flags[cell] &= static_cast<unsigned char>(~4u);
        }
    }

    /// The matrix's value arrays for direct adds, after tabulating the
    /// slots if needed; none while the matrix was never assembled (its
    /// sparsity not yet fixed).
    template <typename Cache>
    std::unique_ptr<MatrixValues>
    direct_values(Mat m, Cache &c, const unsigned int n)
    {
      PetscBool assembled = PETSC_FALSE;
      MatAssembled(m, &assembled);
      if (!assembled)
        return nullptr;
      if (c.matrix_slots.empty())
        build_matrix_slots(m, c, n);
      return std::make_unique<MatrixValues>(m);
    }

    /// One Gauss point's flux terms for @p N DoFs known at compile time:
    /// grad psi = sum_j psi_j grad phi_j, the flux K grad(psi + z) / k_r,
    /// g_i = grad phi_i . K grad(psi + z) into @p g_flux, and the residual
    /// b_i += (k_r g_i - src phi_i) JxW.  The sums are held in registers
    /// (the general loop's grad_q[d] += ... went through memory, a
    /// store-to-load chain that was a quarter of the 3D assembly's time);
    /// the same arithmetic, in the same order.
    template <int dim, unsigned int N>
    inline void
    add_gauss_point_flux(const double *__restrict grads, // N x dim at q
                         const double *__restrict psi_c,
                         const double *__restrict phi,
                         const double *__restrict K, // dim x dim, row-major
                         const double kr,
                         const double src,
                         const double JxW,
                         double *__restrict g_flux,
                         double *__restrict b)
    {
      double grad_q[dim] = {};
#pragma GCC unroll 8
      for (unsigned int j = 0; j < N; ++j)
#pragma GCC unroll 3
        for (int d = 0; d < dim; ++d)
          grad_q[d] += psi_c[j] * grads[j * dim + d];
      double flux[dim];
#pragma GCC unroll 3
      for (int d = 0; d < dim; ++d)
        {
          flux[d] = K[d * dim + dim - 1];
#pragma GCC unroll 3
          for (int e = 0; e < dim; ++e)
            flux[d] += K[d * dim + e] * grad_q[e];
        }
#pragma GCC unroll 8
      for (unsigned int i = 0; i < N; ++i)
        {
          double v = 0;
#pragma GCC unroll 3
          for (int d = 0; d < dim; ++d)
            v += grads[i * dim + d] * flux[d];
          g_flux[i] = v;
          b[i] += (kr * v - src * phi[i]) * JxW;
        }
    }

    /// One Gauss point's Newton terms, A_ij += k_r S_ij + c g_i phi_j
    /// (c = dk_r/dpsi JxW, g_i = grad phi_i . K grad(psi + z)), for
    /// @p N DoFs known at compile time (Q1: 4 in 2D, 8 in 3D), so that the
    /// compiler unrolls and vectorises the rows; the same arithmetic as
    /// the general loop.
    template <unsigned int N>
    inline void
    add_gauss_point_jacobian(double *__restrict A,
                             const double *__restrict S,
                             const double *__restrict phi,
                             const double *__restrict g,
                             const double kr,
                             const double c)
    {
      for (unsigned int i = 0; i < N; ++i)
        {
          const double gd = c * g[i];
          for (unsigned int j = 0; j < N; ++j)
            A[i * N + j] += kr * S[i * N + j] + gd * phi[j];
        }
    }

    /// A += k_r S for @p NN entries known at compile time (the Picard
    /// matrix of a Q1 cell at a Gauss point).
    template <unsigned int NN>
    inline void
    add_scaled(double *__restrict A,
               const double *__restrict S,
               const double kr)
    {
      for (unsigned int k = 0; k < NN; ++k)
        A[k] += kr * S[k];
    }

    /// The matrix of an unconstrained cell (@p ci.A) into @p matrix: at its
    /// tabulated slots where @p values holds the arrays and the cell has
    /// them, else by MatSetValues.
    template <typename Integration, typename Cache>
    void
    add_unconstrained(const Integration  &ci,
                      Mat                 matrix,
                      const MatrixValues *values,
                      const Cache        &c,
                      const unsigned int  cell_index,
                      const PetscInt     *rows)
    {
      const unsigned int nn = ci.n * ci.n;
      if (values && (c.flags[cell_index] & 4))
        values->add(&c.matrix_slots[cell_index * nn], ci.A.data(), nn);
      else
        ci.add_matrix(matrix, rows);
    }

    /// Whether one of the @p n rows is constrained.
    bool
    any_constrained(const AffineConstraints<double> &constraints,
                    const PetscInt                  *rows,
                    const unsigned int               n)
    {
      for (unsigned int i = 0; i < n; ++i)
        if (constraints.is_constrained(
              static_cast<types::global_dof_index>(rows[i])))
          return true;
      return false;
    }

    /// The shape gradients and JxW at the Gauss points of the current cell
    /// in plain arrays, and S^q_ij = JxW_q (K grad phi_j) . grad phi_i; both
    /// are kept when FEValues found the cell a translation of the previous
    /// one (and S while K is the same).
    template <int dim>
    class CellGeometry
    {
    public:
      CellGeometry(const unsigned int n, const unsigned int n_q)
          : n(n)
          , n_q(n_q)
          , grads(n_q * n * dim)
          , JxW(n_q)
          , S(n_q * n * n)
      {}
      void
      reinit(const FEValues<dim> &fv)
      {
        if (have_geometry &&
            fv.get_cell_similarity() == CellSimilarity::translation)
          return;
        have_geometry = true;
        have_S        = false;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            JxW[q] = fv.JxW(q);
            for (unsigned int j = 0; j < n; ++j)
              for (unsigned int d = 0; d < dim; ++d)
                grads[(q * n + j) * dim + d] = fv.shape_grad(j, q)[d];
          }
      }
      /// grad phi_j at Gauss point q (dim entries)
      const double *
      grad(const unsigned int q, const unsigned int j) const
      {
        return &grads[(q * n + j) * dim];
      }
      double
      jxw(const unsigned int q) const
      {
        return JxW[q];
      }
      /// make S^q of the conductivity @p K_cell [m/s] current
      void
      prepare_stiffness(const Tensor<2, dim> &K_cell)
      {
        if (have_S && K_cell == K)
          return;
        K      = K_cell;
        have_S = true;
        std::vector<double> K_grad(n * dim);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            for (unsigned int j = 0; j < n; ++j)
              for (unsigned int d = 0; d < dim; ++d)
                {
                  double v = 0;
                  for (unsigned int e = 0; e < dim; ++e)
                    v += K[d][e] * grad(q, j)[e];
                  K_grad[j * dim + d] = v;
                }
            double *Sq = &S[q * n * n];
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = i; j < n; ++j)
                {
                  double v = 0;
                  for (unsigned int d = 0; d < dim; ++d)
                    v += K_grad[j * dim + d] * grad(q, i)[d];
                  Sq[i * n + j] = Sq[j * n + i] = JxW[q] * v;
                }
          }
      }
      /// S^q, row-major n x n
      const double *
      stiffness(const unsigned int q) const
      {
        return &S[q * n * n];
      }

    private:
      unsigned int        n, n_q;
      std::vector<double> grads, JxW, S;
      Tensor<2, dim>      K;
      bool                have_geometry = false, have_S = false;
    };

    /// What the Newton and the Picard cell loops both set up: the Gauss
    /// rules (degree + 1 points), the values on a cell (gradients and JxW,
    /// the points too if a source term needs them) and on its boundary
    /// faces (the inflow), the kept geometry, and one cell's work arrays.
    template <int dim>
    struct CellIntegration
    {
      CellIntegration(const Mapping<dim>       &mapping,
                      const FiniteElement<dim> &fe,
                      const bool                with_points)
          : n(fe.n_dofs_per_cell())
          , quadrature(fe.degree + 1)
          , n_q(quadrature.size())
          , q_face(fe.degree + 1)
          , fv(mapping,
               fe,
               quadrature,
               update_gradients | update_JxW_values |
                 (with_points ? update_quadrature_points : update_default))
          , ff(mapping, fe, q_face, update_values | update_JxW_values)
          , geometry(n, n_q)
          , A(n * n)
          , psi_c(n)
          , A_full(n, n)
          , dofs(n)
          , bn(n)
      {}
      /// A into @p matrix at the global @p rows, none of them constrained
      void
      add_matrix(Mat matrix, const PetscInt *rows) const
      {
        MatSetValues(matrix, n, rows, n, rows, A.data(), ADD_VALUES);
      }
      /// A into A_full and the global @p rows into dofs, the form in which
      /// AffineConstraints::distribute_local_to_global takes them
      void
      copy_for_constraints(const PetscInt *rows)
      {
        for (unsigned int i = 0; i < n; ++i)
          {
            dofs[i] = static_cast<types::global_dof_index>(rows[i]);
            for (unsigned int j = 0; j < n; ++j)
              A_full(i, j) = A[i * n + j];
          }
      }
      const unsigned int                   n;
      const QGauss<dim>                    quadrature;
      const unsigned int                   n_q;
      const QGauss<dim - 1>                q_face;
      FEValues<dim>                        fv;
      FEFaceValues<dim>                    ff;
      CellGeometry<dim>                    geometry;
      std::vector<double>                  A;     ///< cell matrix, row-major
      std::vector<double>                  psi_c; ///< psi at the cell's DoFs
      FullMatrix<double>                   A_full;
      std::vector<types::global_dof_index> dofs;
      Vector<double>                       bn; ///< the cell's boundary load
    };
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

    // which cells FEValues finds translations of the cell before them in
    // the assembly's order (their Gauss-point geometry is the kept one)
    FEValues<dim> fg(mapping,
                     fe,
                     quadrature,
                     update_gradients | update_JxW_values);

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
          fg.reinit(cell);
          if (fg.get_cell_similarity() == CellSimilarity::translation)
            flags |= 8;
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
    const auto           started   = std::chrono::steady_clock::now();
    const bool           transient = std::isfinite(dt);
    AssemblyCache       &c         = cache;
    CellIntegration<dim> ci(mapping, fe, static_cast<bool>(source_term));
    const unsigned int   n = ci.n, n_q = ci.n_q;
    std::fill(c.local_r.begin(), c.local_r.end(), 0.0);
    std::unique_ptr<MatrixValues> values;
    if (with_jacobian)
      {
        matrix = 0;
        std::fill(c.local_load.begin(), c.local_load.end(), 0.0);
        values = direct_values(matrix, c, n);
      }
    const auto local_index = [&c](const types::global_dof_index g) {
      return c.local_index(g);
    };
    const LocalValues psi_values(psi), psi_old_values(psi_old);
    const double     *psi_a = psi_values.data, *psi_n = psi_old_values.data;

    // nodal storage terms (theta(psi^n) only when psi^n changed)
    std::vector<double> node_psi, node_se, node_dse;
    if (transient)
      for (unsigned int k = 0; k < soils.size(); ++k)
        {
          const Soil  &s     = soils[k];
          const double Ss    = s.specific_storage;
          const auto  &nodes = c.soil_nodes[k];
          nodal_saturations(s, nodes, psi_a, node_psi, node_se, node_dse);
          for (std::size_t r = 0; r < nodes.size(); ++r)
            {
              const unsigned int l    = nodes[r];
              const double       th_n = old_water_content(c, k, l, s, psi_n[l]);
              const double       th =
                s.theta_r + (s.theta_s - s.theta_r) * node_se[r];
              const double C =
                with_jacobian ? (s.theta_s - s.theta_r) * node_dse[r] : 0.0;
              const double Sw       = th / s.theta_s;
              const double dpsi     = psi_a[l] - psi_n[l];
              c.storage[k][l]       = th - th_n + Ss * Sw * dpsi;
              c.storage_slope[k][l] = C + Ss * (Sw + C / s.theta_s * dpsi);
            }
        }

    std::vector<double>  b(n), gi_flux(n);
    std::vector<double>  psi_at_q(n_q), kr_at_q(n_q), dkr_at_q(n_q);
    const double         beta = capillary_scale;
    std::vector<double> &A = ci.A, &psi_c = ci.psi_c;
    CellGeometry<dim>   &geometry = ci.geometry;

    unsigned int cell_index = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const CachedCell     cc(c, cell_index, n);
          const Soil          &s = soils[cc.soil];
          const Tensor<2, dim> K =
            conductivity_factor_of(cell) * c.conductivity[cc.soil];
          const auto add_local = [&](const double *v, std::vector<double> &to) {
            add_cell_to_local(hanging, cc, n, local_index, v, to);
          };
          for (unsigned int j = 0; j < n; ++j)
            psi_c[j] = psi_a[cc.loc[j]];
          std::fill(b.begin(), b.end(), 0.0);
          if (!(c.flags[cell_index] & 8) || source_term)
            {
              ci.fv.reinit(cell);
              geometry.reinit(ci.fv);
            }
          if (with_jacobian)
            {
              std::fill(A.begin(), A.end(), 0.0);
              geometry.prepare_stiffness(K);
            }
          // k_r and dk_r/dpsi at all quadrature points in one call
          // (closed form for van Genuchten, vectorised; else a backward
          // difference)
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double *phi = &c.shape_values[q * n];
              double        v   = 0;
              for (unsigned int j = 0; j < n; ++j)
                v += phi[j] * psi_c[j];
              psi_at_q[q] = beta * v;
            }
          if (!saturated)
            s.model->relative_conductivities(psi_at_q.data(),
                                             kr_at_q.data(),
                                             dkr_at_q.data(),
                                             n_q);
          double K_flat[dim * dim];
          for (unsigned int d = 0; d < dim; ++d)
            for (unsigned int e = 0; e < dim; ++e)
              K_flat[d * dim + e] = K[d][e];
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double *phi = &c.shape_values[q * n];
              const double  kr  = saturated ? 1.0 : kr_at_q[q];
              const double  dkr = saturated ? 0.0 : beta * dkr_at_q[q];
              const double  src =
                source_term ? source_term(ci.fv.quadrature_point(q)) : 0.0;
              const double JxW = geometry.jxw(q);
              // g_i = grad phi_i . K grad(psi + z), with K grad(psi + z) =
              // q / k_r, and the residual's flux term
              if (n == GeometryInfo<dim>::vertices_per_cell)
                add_gauss_point_flux<dim, GeometryInfo<dim>::vertices_per_cell>(
                  geometry.grad(q, 0),
                  psi_c.data(),
                  phi,
                  K_flat,
                  kr,
                  src,
                  JxW,
                  gi_flux.data(),
                  b.data());
              else
                {
                  double grad_q[dim] = {};
                  for (unsigned int j = 0; j < n; ++j)
                    {
                      const double *g = geometry.grad(q, j);
                      for (unsigned int d = 0; d < dim; ++d)
                        grad_q[d] += psi_c[j] * g[d];
                    }
                  double flux[dim];
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      flux[d] = K[d][dim - 1];
                      for (unsigned int e = 0; e < dim; ++e)
                        flux[d] += K[d][e] * grad_q[e];
                    }
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      const double *g = geometry.grad(q, i);
                      double        v = 0;
                      for (unsigned int d = 0; d < dim; ++d)
                        v += g[d] * flux[d];
                      gi_flux[i] = v;
                      b[i] += (kr * v - src * phi[i]) * JxW;
                    }
                }
              if (with_jacobian)
                {
                  // k_r S^q_ij + dk_r/dpsi JxW (grad phi_i . flux) phi_j
                  const double *S = geometry.stiffness(q);
                  const double  c = dkr * JxW;
                  if (n == 4)
                    add_gauss_point_jacobian<4>(A.data(),
                                                S,
                                                phi,
                                                gi_flux.data(),
                                                kr,
                                                c);
                  else if (n == 8)
                    add_gauss_point_jacobian<8>(A.data(),
                                                S,
                                                phi,
                                                gi_flux.data(),
                                                kr,
                                                c);
                  else
                    for (unsigned int i = 0; i < n; ++i)
                      {
                        const double  gi_fluxd = c * gi_flux[i];
                        double       *Ai       = &A[i * n];
                        const double *Si       = &S[i * n];
                        for (unsigned int j = 0; j < n; ++j)
                          Ai[j] += kr * Si[j] + gi_fluxd * phi[j];
                      }
                }
            }
          if (transient)
            {
              const double *w       = cc.lumped_weights;
              const auto   &storage = c.storage[cc.soil];
              const auto   &slope   = c.storage_slope[cc.soil];
              for (unsigned int i = 0; i < n; ++i)
                {
                  b[i] += w[i] / dt * storage[cc.loc[i]];
                  if (with_jacobian)
                    A[i * n + i] += w[i] / dt * slope[cc.loc[i]];
                }
            }
          add_local(b.data(), c.local_r);
          if (with_jacobian)
            {
              if (cc.has_flux_face)
                {
                  ci.bn = 0;
                  add_boundary_inflow(cell, ci.ff, t, ci.bn);
                  add_local(ci.bn.begin(), c.local_load);
                }
              if (!any_constrained(constraints, cc.rows, n))
                {
                  add_unconstrained(ci,
                                    matrix,
                                    values.get(),
                                    c,
                                    cell_index,
                                    cc.rows);
                }
              else
                {
                  ci.copy_for_constraints(cc.rows);
                  constraints.distribute_local_to_global(ci.A_full,
                                                         ci.dofs,
                                                         matrix);
                }
            }
          ++cell_index;
        }

    values.reset(); // before the matrix is assembled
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
    ++(with_jacobian ? n_assemblies : n_residuals);
  }

  template <int dim>
  void
  RichardsProblem<dim>::assemble_system(const double dt, const double t)
  {
    // The modified Picard system (Celia et al. 1990, eq. 16, lumped):
    //   [int K k_r(psi^m) grad phi_j . grad phi_i + delta_ij w_i (C_i +
    //    S_s S_w,i)/dt] psi^{m+1}_j = -int K k_r grad z . grad phi_i
    //   + int f phi_i + int_Gamma q phi_i
    //   + w_i [C_i psi^m_i - (theta(psi^m_i) - theta(psi^n_i))
    //          + S_s S_w,i psi^n_i]/dt,
    // C_i = max(dtheta/dpsi, the minimum capacity), at the nodes.
    const auto           started = std::chrono::steady_clock::now();
    AssemblyCache       &c       = cache;
    CellIntegration<dim> ci(mapping, fe, static_cast<bool>(source_term));
    const unsigned int   n = ci.n, n_q = ci.n_q;
    matrix                               = 0;
    rhs                                  = 0;
    std::unique_ptr<MatrixValues> values = direct_values(matrix, c, n);
    std::fill(c.local_r.begin(), c.local_r.end(), 0.0); // (the rhs here)
    std::fill(c.local_load.begin(), c.local_load.end(), 0.0);
    const auto local_index = [&c](const types::global_dof_index g) {
      return c.local_index(g);
    };
    const LocalValues psi_values(psi), psi_old_values(psi_old);
    const double     *psi_a = psi_values.data, *psi_n = psi_old_values.data;
    // theta and C = dtheta/dpsi = (theta_s - theta_r) dS_e/dpsi at all of a
    // soil's nodes in one call (closed form, vectorised for van Genuchten;
    // it was a central difference, two more S_e evaluations per node).
    std::vector<double> node_psi, node_se, node_dse;
    for (unsigned int k = 0; k < soils.size(); ++k)
      {
        const Soil &s     = soils[k];
        const auto &nodes = c.soil_nodes[k];
        nodal_saturations(s, nodes, psi_a, node_psi, node_se, node_dse);
        for (std::size_t r = 0; r < nodes.size(); ++r)
          {
            const unsigned int l    = nodes[r];
            const double       th_n = old_water_content(c, k, l, s, psi_n[l]);
            // C only drives the iteration (the converged step balances
            // theta itself), so a floor is free: it stops dry nodes,
            // where C -> 0, from jumping by -(theta^m - theta^n)/C.  Not at
            // a node saturated at both psi^m and psi^n: there theta^m =
            // theta^n = theta_s, the storage S_s S_w is linear and exact,
            // and a floor far above S_s turns the step into a fixed-point
            // iteration that contracts by about C_min / (C_min + S_s) when
            // dt is small (the sheet-pile tank from a 1 ms first step: the
            // change fell by 0.89 per iteration, 50 iterations left 4e-6 m
            // and the step shrank to the minimum; 3 iterations without it).
            const bool   saturated = psi_a[l] >= 0 && psi_n[l] >= 0;
            const double C         = saturated
                                       ? (s.theta_s - s.theta_r) * node_dse[r]
                                       : std::max((s.theta_s - s.theta_r) * node_dse[r],
                                          parameters.solver.min_capacity);
            const double th = s.theta_r + (s.theta_s - s.theta_r) * node_se[r];
            const double SS = s.specific_storage * th / s.theta_s;
            c.storage_slope[k][l] = C + SS; // the diagonal
            c.storage[k][l]       = C * psi_a[l] - (th - th_n) + SS * psi_n[l];
          }
      }

    Vector<double>       b(n);
    std::vector<double>  psi_at_q(n_q), kr_at_q(n_q), dkr_at_q(n_q);
    std::vector<double> &A = ci.A, &psi_c = ci.psi_c;
    CellGeometry<dim>   &geometry = ci.geometry;
    Tensor<1, dim>       ez;
    ez[dim - 1] = 1;

    unsigned int cell_index = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const CachedCell     cc(c, cell_index, n);
          const Soil          &s = soils[cc.soil];
          const Tensor<2, dim> K =
            conductivity_factor_of(cell) * c.conductivity[cc.soil];
          const Tensor<1, dim> Kez = K * ez;
          const auto add_local = [&](const double *v, std::vector<double> &to) {
            add_cell_to_local(hanging, cc, n, local_index, v, to);
          };
          for (unsigned int j = 0; j < n; ++j)
            psi_c[j] = psi_a[cc.loc[j]];
          std::fill(A.begin(), A.end(), 0.0);
          b = 0;
          if (!(c.flags[cell_index] & 8) || source_term)
            {
              ci.fv.reinit(cell);
              geometry.reinit(ci.fv);
            }
          geometry.prepare_stiffness(K);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double *phi = &c.shape_values[q * n];
              double        v   = 0;
              for (unsigned int j = 0; j < n; ++j)
                v += phi[j] * psi_c[j];
              psi_at_q[q] = v;
            }
          s.model->relative_conductivities(psi_at_q.data(),
                                           kr_at_q.data(),
                                           dkr_at_q.data(),
                                           n_q);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double *phi = &c.shape_values[q * n];
              const double  kr  = kr_at_q[q];
              const double  src =
                source_term ? source_term(ci.fv.quadrature_point(q)) : 0.0;
              const double  JxW = geometry.jxw(q);
              const double *S   = geometry.stiffness(q);
              for (unsigned int i = 0; i < n; ++i)
                {
                  const double *g   = geometry.grad(q, i);
                  double        gKz = 0;
                  for (unsigned int d = 0; d < dim; ++d)
                    gKz += g[d] * Kez[d];
                  b(i) += (-kr * gKz + src * phi[i]) * JxW;
                }
              if (n == 4)
                add_scaled<16>(A.data(), S, kr);
              else if (n == 8)
                add_scaled<64>(A.data(), S, kr);
              else
                for (unsigned int k = 0; k < n * n; ++k)
                  A[k] += kr * S[k];
            }
          const double *w       = cc.lumped_weights;
          const auto   &storage = c.storage[cc.soil];
          const auto   &slope   = c.storage_slope[cc.soil];
          for (unsigned int i = 0; i < n; ++i)
            {
              A[i * n + i] += w[i] / dt * slope[cc.loc[i]];
              b(i) += w[i] / dt * storage[cc.loc[i]];
            }
          if (cc.has_flux_face)
            {
              ci.bn = 0;
              add_boundary_inflow(cell, ci.ff, t, ci.bn);
              b += ci.bn;
              add_local(ci.bn.begin(), c.local_load);
            }
          if (!any_constrained(constraints, cc.rows, n))
            {
              add_unconstrained(ci,
                                matrix,
                                values.get(),
                                c,
                                cell_index,
                                cc.rows);
              add_local(b.begin(), c.local_r);
            }
          else
            {
              ci.copy_for_constraints(cc.rows);
              constraints.distribute_local_to_global(ci.A_full,
                                                     b,
                                                     ci.dofs,
                                                     matrix,
                                                     rhs);
            }
          ++cell_index;
        }
    // the unconstrained cells' right-hand side, owned and ghost rows
    std::vector<PetscInt> local_rows(c.local_r.size());
    for (unsigned int l = 0; l < c.n_owned; ++l)
      local_rows[l] = static_cast<PetscInt>(c.first_owned + l);
    std::copy(c.ghost_rows.begin(),
              c.ghost_rows.end(),
              local_rows.begin() + c.n_owned);
    VecSetValues(rhs,
                 static_cast<PetscInt>(local_rows.size()),
                 local_rows.data(),
                 c.local_r.data(),
                 ADD_VALUES);
    values.reset(); // before the matrix is assembled
    matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
    PETScWrappers::MPI::Vector load(owned, comm);
    add_local_sums(load, c.local_load, c.n_owned, c.ghost_rows);
    neumann_load = load;
    assembly_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
        .count();
    ++n_assemblies;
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
  template void
  RichardsProblem<2>::assemble_system(double, double);
  template void
  RichardsProblem<3>::assemble_system(double, double);
} // namespace seepfail::fem
