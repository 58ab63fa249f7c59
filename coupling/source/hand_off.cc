// The FEM -> SPH hand-off of the staged analysis (staged_analysis.h): which
// region fails, and the particles seeded in it from the FEM state.
#include <seepfail/coupling/particle_mesh_transfer.h>
#include <seepfail/coupling/staged_analysis.h>
#include <seepfail/sph/geometry.h>
#include <seepfail/sph/kernel.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/numerics/rtree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace seepfail::coupling
{
  namespace
  {
    constexpr double g_earth = 9.81; // the FEM's heads and the SPH's gravity

    std::string
    box_text(const double x0, const double z0, const double x1, const double z1)
    {
      std::ostringstream s;
      s << "[" << x0 << ", " << x1 << "] x [" << z0 << ", " << z1 << "] m";
      return s.str();
    }

    bool
    in_box2(const sph::Box &b, const double x, const double z)
    {
      return x >= b.lower[0] && x <= b.upper[0] && z >= b.lower[1] &&
             z <= b.upper[1];
    }

    /** Local FS = i_cr / i_up at each active cell's centre (infinity where
     *  the flow is not upward); the seed's and Terzaghi's criterion of a
     *  boiling ground, i_cr = (G_s - 1)/(1 + e). */
    std::vector<double>
    local_safety_factors(const fem::RichardsProblem<2> &problem)
    {
      const auto                       &dh = problem.get_dof_handler();
      const dealii::QGauss<2>           q(1);
      dealii::FEValues<2>               fv(problem.get_mapping(),
                             dh.get_fe(),
                             q,
                             dealii::update_gradients);
      std::vector<dealii::Tensor<1, 2>> grad(1);
      std::vector<double> fs(dh.get_triangulation().n_active_cells(),
                             std::numeric_limits<double>::infinity());
      for (const auto &cell : dh.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fv.reinit(cell);
            fv.get_function_gradients(problem.solution(), grad);
            const double i_up = -(grad[0][1] + 1.0); // -dh/dz, h = psi + z
            if (i_up > 1e-12)
              fs[cell->active_cell_index()] =
                problem.soil(cell->material_id()).critical_gradient() / i_up;
          }
      return fs;
    }

    struct Bounds
    {
      double x0, z0, x1, z1;
    };

    /** The mesh's bounding box; with Terzaghi's prism on, its top is the
     *  case's ground level (the flat ground the region is seeded to), not
     *  the highest vertex of a mesh moved with the SPH's ground (Staged /
     *  Move mesh: a heaved prism 1 mm above it shifted the lattice and the
     *  free-water levels of the next hand-off by 10-14 mm). */
    Bounds
    mesh_bounds(const fem::RichardsProblem<2>       &problem,
                const std::vector<dealii::Point<2>> *original = nullptr)
    {
      const auto bb = dealii::GridTools::compute_bounding_box(
        problem.get_dof_handler().get_triangulation());
      const auto &post = problem.parameters.post;
      Bounds      b{bb.get_boundary_points().first[0],
               bb.get_boundary_points().first[1],
               bb.get_boundary_points().second[0],
               bb.get_boundary_points().second[1]};
      // with the original vertices of a moved mesh: its original box
      const auto &used =
        problem.get_dof_handler().get_triangulation().get_used_vertices();
      if (original && original->size() == used.size())
        {
          const double inf = std::numeric_limits<double>::infinity();
          b                = {inf, inf, -inf, -inf};
          for (std::size_t k = 0; k < used.size(); ++k)
            if (used[k])
              {
                const auto &p = (*original)[k];
                b.x0          = std::min(b.x0, p[0]);
                b.z0          = std::min(b.z0, p[1]);
                b.x1          = std::max(b.x1, p[0]);
                b.z1          = std::max(b.z1, p[1]);
              }
        }
      if (post.prism)
        b.z1 = post.ground_level;
      return b;
    }

    /**
     * Where a point of the mesh's original geometry lies now, on a mesh
     * moved with the ground (Staged / Move mesh): the point's bilinear
     * coordinates in its cell with the original vertices, mapped with the
     * cell's vertices as they are (the Q1 mapping of the FEM).  A hand-off
     * seeds the original ground, so its particles take the FEM state of
     * the material points they stand for.  Without original vertices (the
     * mesh never moved) a point maps to itself.  Cells are found through
     * buckets of their original bounding boxes.
     */
    class MovedMesh
    {
    public:
      MovedMesh() = default; // the mesh as it is

      MovedMesh(const dealii::DoFHandler<2>         &dh,
                const std::vector<dealii::Point<2>> *original)
      {
        if (!original)
          return;
        const auto &tria = dh.get_triangulation();
        if (original->size() != tria.n_vertices())
          throw std::invalid_argument(
            "staged hand-off: one original vertex per mesh vertex is needed");
        for (const auto &cell : dh.active_cell_iterators())
          {
            Quad q;
            for (unsigned int v = 0; v < 4; ++v)
              {
                q.then[v] = (*original)[cell->vertex_index(v)];
                q.now[v]  = cell->vertex(v);
              }
            quads.push_back(q);
            cells.push_back(cell);
          }
        lo = hi = quads.front().then[0];
        for (const auto &q : quads)
          for (const auto &p : q.then)
            for (unsigned int d = 0; d < 2; ++d)
              {
                lo[d] = std::min(lo[d], p[d]);
                hi[d] = std::max(hi[d], p[d]);
              }
        nb = std::max<std::size_t>(1,
                                   std::size_t(
                                     std::sqrt(double(quads.size()) / 4.0)));
        buckets.assign(nb * nb, {});
        for (std::size_t c = 0; c < quads.size(); ++c)
          {
            dealii::Point<2> a = quads[c].then[0], b = a;
            for (const auto &p : quads[c].then)
              for (unsigned int d = 0; d < 2; ++d)
                {
                  a[d] = std::min(a[d], p[d]);
                  b[d] = std::max(b[d], p[d]);
                }
            const auto [i0, j0] = bucket(a);
            const auto [i1, j1] = bucket(b);
            for (std::size_t i = i0; i <= i1; ++i)
              for (std::size_t j = j0; j <= j1; ++j)
                buckets[i + nb * j].push_back(c);
          }
      }

      /** Whether the mesh moved (points map to other points). */
      bool
      moved() const
      {
        return !quads.empty();
      }

      /** @p X of the original geometry now (@p x); false if @p X lies
       *  outside the original mesh.  With @p cell and @p unit: the
       *  (active) cell and the point in its reference cell (the bilinear
       *  coordinates, those of MappingQ1). */
      bool
      locate(const dealii::Point<2>                      &X,
             dealii::Point<2>                            &x,
             dealii::DoFHandler<2>::active_cell_iterator *cell = nullptr,
             dealii::Point<2>                            *unit = nullptr) const
      {
        x = X;
        if (quads.empty())
          return false;
        for (unsigned int d = 0; d < 2; ++d)
          if (X[d] < lo[d] - 1e-12 || X[d] > hi[d] + 1e-12)
            return false;
        const auto [i, j] = bucket(X);
        for (const std::size_t c : buckets[i + nb * j])
          {
            double u, v;
            if (!unit_point(quads[c].then, X, u, v))
              continue;
            const auto &p = quads[c].now;
            x = dealii::Point<2>((1 - u) * (1 - v) * p[0] + u * (1 - v) * p[1] +
                                 (1 - u) * v * p[2] + u * v * p[3]);
            if (cell)
              *cell = cells[c];
            if (unit)
              *unit = dealii::Point<2>(std::clamp(u, 0.0, 1.0),
                                       std::clamp(v, 0.0, 1.0));
            return true;
          }
        return false;
      }

      /** The lattice x0 + (i + 1/2) d, z0 + (j + 1/2) d over [x0, x1] x
       *  [z0, z1] of the original geometry, each point with its cell and
       *  reference-cell point as the mesh is now (for
       *  evaluate_at_particles); position is the original point, volume
       *  d^2 (the material's), in runs per cell. */
      SeededParticles<2>
      lattice(const double x0,
              const double z0,
              const double x1,
              const double z1,
              const double d) const
      {
        struct Site
        {
          unsigned int                                c;
          dealii::Point<2>                            X, unit;
          dealii::DoFHandler<2>::active_cell_iterator cell;
        };
        std::vector<Site> sites;
        const long        ni = std::lround((x1 - x0) / d),
                   nj        = std::lround((z1 - z0) / d);
        for (long j = 0; j < nj; ++j)
          for (long i = 0; i < ni; ++i)
            {
              Site             s;
              dealii::Point<2> now;
              s.X = dealii::Point<2>(x0 + (i + 0.5) * d, z0 + (j + 0.5) * d);
              if (!locate(s.X, now, &s.cell, &s.unit))
                continue;
              s.c = s.cell->active_cell_index();
              sites.push_back(s);
            }
        std::stable_sort(sites.begin(),
                         sites.end(),
                         [](const Site &a, const Site &b) {
                           return a.c < b.c;
                         });
        SeededParticles<2> out;
        for (const auto &s : sites)
          {
            out.position.push_back(s.X);
            out.volume.push_back(d * d);
            out.cell.push_back(s.cell);
            out.unit_point.push_back(s.unit);
          }
        return out;
      }

    private:
      struct Quad
      {
        std::array<dealii::Point<2>, 4> then, now; // deal.II vertex order
      };
      std::vector<Quad>                                        quads;
      std::vector<dealii::DoFHandler<2>::active_cell_iterator> cells;
      std::vector<std::vector<std::size_t>>                    buckets;
      std::size_t                                              nb = 1;
      dealii::Point<2>                                         lo, hi;

      std::pair<std::size_t, std::size_t>
      bucket(const dealii::Point<2> &p) const
      {
        const auto index = [&](const unsigned int d) {
          const double s = (p[d] - lo[d]) / std::max(hi[d] - lo[d], 1e-300);
          return std::min(nb - 1, std::size_t(std::max(0.0, s * nb)));
        };
        return {index(0), index(1)};
      }

      /** The bilinear coordinates (u, v) of @p X in the quadrilateral @p q
       *  (Newton's method), true if they lie in [0, 1]^2. */
      static bool
      unit_point(const std::array<dealii::Point<2>, 4> &q,
                 const dealii::Point<2>                &X,
                 double                                &u,
                 double                                &v)
      {
        u = v = 0.5;
        for (int it = 0; it < 20; ++it)
          {
            const dealii::Tensor<1, 2> r =
              (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] +
              (1 - u) * v * q[2] + u * v * q[3] - X;
            const dealii::Tensor<1, 2> du =
              (1 - v) * (q[1] - q[0]) + v * (q[3] - q[2]);
            const dealii::Tensor<1, 2> dv =
              (1 - u) * (q[2] - q[0]) + u * (q[3] - q[1]);
            const double det = du[0] * dv[1] - du[1] * dv[0];
            if (!(std::abs(det) > 0))
              return false;
            const double su = (r[0] * dv[1] - r[1] * dv[0]) / det;
            const double sv = (du[0] * r[1] - du[1] * r[0]) / det;
            u -= su;
            v -= sv;
            if (std::abs(su) + std::abs(sv) < 1e-13)
              break;
          }
        const double tol = 1e-10;
        return u >= -tol && u <= 1 + tol && v >= -tol && v <= 1 + tol;
      }
    };

    /** psi [m] and grad h at the point (@p x, @p z) of the original
     *  geometry (@p mesh); false if it lies outside the mesh. */
    bool
    evaluate_original(const fem::RichardsProblem<2> &problem,
                      const MovedMesh               &mesh,
                      const double                   x,
                      const double                   z,
                      double                        &psi,
                      dealii::Tensor<1, 2>          &grad_h)
    {
      dealii::Point<2> now(x, z);
      if (mesh.moved() && !mesh.locate(dealii::Point<2>(x, z), now))
        return false; // outside the original mesh
      return problem.evaluate(now, psi, grad_h);
    }

    /** The same; throws naming @p what if outside. */
    void
    fem_state(const fem::RichardsProblem<2> &problem,
              const MovedMesh               &mesh,
              const double                   x,
              const double                   z,
              double                        &psi,
              dealii::Tensor<1, 2>          &grad_h,
              const char                    *what)
    {
      if (!evaluate_original(problem, mesh, x, z, psi, grad_h))
        {
          std::ostringstream s;
          s << "staged hand-off: the " << what << " point (" << x << ", " << z
            << ") m lies outside the mesh";
          throw std::runtime_error(s.str());
        }
    }
  } // namespace

  bool
  HandOffGas::any() const
  {
    return std::any_of(air_content.begin(), air_content.end(), [](double a) {
      return a > 0;
    });
  }

  CutFaceUpdate
  update_cut_face_heads(const fem::RichardsProblem<2> &problem,
                        const HandOffState            &state,
                        sph::Solver<2>                &solver,
                        const double                   ramp_time)
  {
    // The same layer pressure as the hand-off's (seed_hand_off): p(z) =
    // rho_w g (h_c - z_c) + rho_b g (z_c - z), rho_b = rho_w (1 - dh/dz),
    // at the segment's centre (x_s, z_s) on the face, from the FEM now.
    CutFaceUpdate u;
    const double  rw  = state.water_density;
    const double  t   = solver.time();
    double        sum = 0;
    for (std::size_t k = 0; k < state.segment_points.size(); ++k)
      {
        const auto &pt = state.segment_points[k];
        if (!std::isfinite(pt[0]))
          continue; // a free-water layer: p = 0 at its level
        double               psi;
        dealii::Tensor<1, 2> gh;
        // (the cut faces' points: the move tapers to zero there)
        fem_state(problem, MovedMesh(), pt[0], pt[1], psi, gh, "cut face");
        const auto  &b     = solver.parameters().pressure_boundaries.at(k);
        const double p_now = b.pressure_at(t);
        const double p_new = rw * g_earth * psi;
        if (ramp_time > 0)
          solver.set_pressure_table(k,
                                    {t, t + ramp_time},
                                    {p_now, p_new},
                                    rw * (1.0 - gh[1]));
        else
          solver.set_pressure_table(k, {t}, {p_new}, rw * (1.0 - gh[1]));
        const double dh   = (p_new - p_now) / (rw * g_earth);
        u.max_head_change = std::max(u.max_head_change, std::abs(dh));
        sum += dh;
        ++u.segments;
      }
    u.mean_head_change = u.segments ? sum / u.segments : 0.0;
    return u;
  }

  std::vector<dealii::Tensor<1, 2>>
  ground_displacement(const fem::RichardsProblem<2> &problem,
                      const std::vector<MappedCell> &cells,
                      const sph::Box                &region,
                      const double                   taper,
                      std::vector<bool>             *reached)
  {
    const auto &tria = problem.get_dof_handler().get_triangulation();
    std::vector<const MappedCell *> of_cell(tria.n_active_cells(), nullptr);
    for (const auto &m : cells)
      if (m.cell < of_cell.size())
        of_cell[m.cell] = &m;
    std::vector<dealii::Tensor<1, 2>> u(tria.n_vertices());
    std::vector<unsigned int>         count(tria.n_vertices(), 0);
    std::vector<bool>                 fixed(tria.n_vertices(), false);
    if (reached)
      reached->assign(tria.n_vertices(), false);
    for (const auto &cell : tria.active_cell_iterators())
      {
        const MappedCell *m = of_cell[cell->active_cell_index()];
        for (const auto v : cell->vertex_indices())
          {
            const unsigned int k = cell->vertex_index(v);
            ++count[k];
            if (m)
              {
                u[k][0] += m->ux;
                u[k][1] += m->uz;
                if (reached)
                  (*reached)[k] = true;
              }
          }
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f))
            {
              const auto           face = cell->face(f);
              const auto           t    = face->vertex(1) - face->vertex(0);
              dealii::Tensor<1, 2> n;
              n[0] = t[1];
              n[1] = -t[0];
              n /= n.norm();
              if (n * (face->center() - cell->center()) < 0)
                n = -n; // outward
              if (!(n[1] > 0.5))
                for (unsigned int v = 0; v < 2; ++v)
                  fixed[face->vertex_index(v)] = true;
            }
      }
    // The region's faces that cut the mesh.
    const auto   bb         = dealii::GridTools::compute_bounding_box(tria);
    const auto   lo         = bb.get_boundary_points().first;
    const auto   hi         = bb.get_boundary_points().second;
    const double tol        = 1e-9 * (1 + std::abs(lo[0]) + std::abs(hi[0]));
    const bool   cut_left   = region.lower[0] > lo[0] + tol;
    const bool   cut_right  = region.upper[0] < hi[0] - tol;
    const bool   cut_bottom = region.lower[1] > lo[1] + tol;
    const auto  &vertices   = tria.get_vertices();
    for (unsigned int k = 0; k < u.size(); ++k)
      {
        u[k] =
          fixed[k] || count[k] == 0 ? dealii::Tensor<1, 2>() : u[k] / count[k];
        if (!(taper > 0) || u[k].norm() == 0)
          continue;
        double d = std::numeric_limits<double>::infinity();
        if (cut_left)
          d = std::min(d, vertices[k][0] - region.lower[0]);
        if (cut_right)
          d = std::min(d, region.upper[0] - vertices[k][0]);
        if (cut_bottom)
          d = std::min(d, vertices[k][1] - region.lower[1]);
        u[k] *= std::clamp(d / taper, 0.0, 1.0);
      }
    return u;
  }

  std::vector<dealii::Tensor<1, 2>>
  mesh_move_step(const std::vector<dealii::Tensor<1, 2>> &target,
                 const std::vector<dealii::Tensor<1, 2>> &moved,
                 const std::vector<bool>                 &reached)
  {
    if (moved.size() != target.size() || reached.size() != target.size())
      throw std::invalid_argument(
        "mesh_move_step: one target, move and flag per vertex are needed");
    std::vector<dealii::Tensor<1, 2>> step(target.size());
    for (std::size_t k = 0; k < target.size(); ++k)
      if (reached[k])
        step[k] = target[k] - moved[k];
    return step;
  }

  double
  kozeny_carman_ratio(const double e, const double e0)
  {
    return (e * e * e / (1.0 + e)) / (e0 * e0 * e0 / (1.0 + e0));
  }

  bool
  find_hand_off_region(const fem::RichardsProblem<2> &problem,
                       const fem::SeepageParameters  &fem,
                       const StagedParameters        &staged,
                       const double                   prism_fs,
                       HandOffRegion                 &region,
                       const HandOffGas              *gas)
  {
    const auto &dh = problem.get_dof_handler();
    auto        fs = local_safety_factors(problem);
    // With bubbles: i_cr(e) = (G_s - 1) / (1 + e), e = (n0 + a) / (1 - n0 -
    // a) (P1 eq. 2.5.1), so FS scales by (1 + e0) / (1 + e) = 1 - n0 - a over
    // 1 - n0.
    if (gas && gas->any())
      for (const auto &cell : dh.active_cell_iterators())
        {
          const auto   k  = cell->active_cell_index();
          const double n0 = problem.soil(cell->material_id()).porosity;
          fs[k] *= std::max(1e-6, 1.0 - n0 - gas->air(k)) / (1.0 - n0);
        }

    // Cells below the threshold, grouped into connected areas (cells that
    // share a vertex).
    const unsigned int n_cells = dh.get_triangulation().n_active_cells();
    std::vector<int>   component(n_cells, -1);
    std::map<unsigned int, std::vector<unsigned int>> cells_of_vertex;
    std::vector<typename dealii::DoFHandler<2>::active_cell_iterator> cells(
      n_cells);
    for (const auto &cell : dh.active_cell_iterators())
      {
        cells[cell->active_cell_index()] = cell;
        if (fs[cell->active_cell_index()] < staged.threshold)
          for (const unsigned v : cell->vertex_indices())
            cells_of_vertex[cell->vertex_index(v)].push_back(
              cell->active_cell_index());
      }
    struct Area
    {
      double area = 0, min_fs = std::numeric_limits<double>::infinity();
      double x0 = 1e300, z0 = 1e300, x1 = -1e300, z1 = -1e300;
    };
    std::vector<Area> areas;
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        if (!(fs[c] < staged.threshold) || component[c] >= 0)
          continue;
        const int                 id = static_cast<int>(areas.size());
        Area                      a;
        std::vector<unsigned int> stack{c};
        component[c] = id;
        while (!stack.empty())
          {
            const unsigned int k = stack.back();
            stack.pop_back();
            const auto &cell = cells[k];
            a.area += cell->measure();
            a.min_fs = std::min(a.min_fs, fs[k]);
            for (const unsigned v : cell->vertex_indices())
              {
                const auto &p = cell->vertex(v);
                a.x0          = std::min(a.x0, p[0]);
                a.x1          = std::max(a.x1, p[0]);
                a.z0          = std::min(a.z0, p[1]);
                a.z1          = std::max(a.z1, p[1]);
                for (const unsigned int j :
                     cells_of_vertex[cell->vertex_index(v)])
                  if (component[j] < 0)
                    {
                      component[j] = id;
                      stack.push_back(j);
                    }
              }
          }
        areas.push_back(a);
      }
    const Area *largest = nullptr;
    for (const auto &a : areas)
      if (!largest || a.area > largest->area)
        largest = &a;

    const auto        &post = fem.post;
    bool               met  = false;
    std::ostringstream why;
    why.precision(4);
    Bounds r{0, 0, 0, 0};
    if (staged.criterion == "prism")
      {
        if (!post.prism)
          throw std::runtime_error(
            "Staged/Criterion = prism needs FEM/Postprocessing/Terzaghi "
            "prism/Enable = true");
        met = prism_fs <= staged.threshold;
        why << "Terzaghi prism FS " << prism_fs << " <= " << staged.threshold;
        const double D = post.penetration, w = post.prism_side * 0.5 * D;
        r = {post.pile_x + std::min(0.0, w),
             post.ground_level - D,
             post.pile_x + std::max(0.0, w),
             post.ground_level};
      }
    else if (staged.criterion == "local")
      {
        met = largest && largest->area >= staged.min_area && largest->area > 0;
        if (largest)
          {
            why << "local FS < " << staged.threshold << " over "
                << largest->area << " m^2 (min FS " << largest->min_fs << ")";
            r = {largest->x0, largest->z0, largest->x1, largest->z1};
          }
      }
    else
      {
        met = problem.time() >= staged.time - 1e-9;
        why << "scheduled at t = " << staged.time << " s";
      }
    if (!met)
      return false;
    if (!staged.region.empty())
      r = {staged.region[0],
           staged.region[1],
           staged.region[2],
           staged.region[3]};
    else if (staged.criterion == "time")
      throw std::runtime_error(
        "Staged/Criterion = time needs Staged/Region (x0,z0 ; x1,z1)");
    else
      {
        // Dilated by the buffer and extended up to the ground surface.
        r.x0 -= staged.buffer;
        r.x1 += staged.buffer;
        r.z0 -= staged.buffer;
      }
    const Bounds m = mesh_bounds(problem);
    region.x0      = std::max(r.x0, m.x0);
    region.x1      = std::min(r.x1, m.x1);
    region.z0      = std::max(r.z0, m.z0);
    region.z1      = m.z1;
    region.reason  = why.str();
    // Cut faces only where the seepage enters: a face across which the FEM
    // flux leaves anywhere (Darcy q.n > 0 outwards, sampled every 5 mm) is
    // moved out to the mesh boundary.  (The SPH's outlet layers let the
    // ground fail early: the loose sheet pile with all three faces cut
    // failed at 130 mm within 0.22 s, where the region reaching the floor
    // and the downstream wall stood; apps/cases/staged_sheet_pile_loose.prm.)
    if (staged.cut_faces == "inflow only")
      {
        const auto leaves = [&](const double                xa,
                                const double                za,
                                const double                xb,
                                const double                zb,
                                const dealii::Tensor<1, 2> &outward) {
          const double L = std::hypot(xb - xa, zb - za);
          const int    k = std::max(2, int(std::ceil(L / 0.005)));
          for (int q = 0; q < k; ++q)
            {
              const double         s_ = (q + 0.5) / k;
              double               psi;
              dealii::Tensor<1, 2> gh;
              const double         x = xa + s_ * (xb - xa) - 1e-7 * outward[0];
              const double         z = za + s_ * (zb - za) - 1e-7 * outward[1];
              // the sheet pile (a slit) and anything outside: no flux
              if (!problem.evaluate(dealii::Point<2>(x, z), psi, gh))
                continue;
              if (-(gh * outward) > 1e-3) // i.n < 0: water flows out
                return true;
            }
          return false;
        };
        const double tol = 1e-9 * (1 + std::abs(m.x1) + std::abs(m.z1));
        if (region.x0 > m.x0 + tol && leaves(region.x0,
                                             region.z0,
                                             region.x0,
                                             region.z1,
                                             dealii::Tensor<1, 2>({-1.0, 0.0})))
          region.x0 = m.x0;
        if (region.x1 < m.x1 - tol && leaves(region.x1,
                                             region.z0,
                                             region.x1,
                                             region.z1,
                                             dealii::Tensor<1, 2>({1.0, 0.0})))
          region.x1 = m.x1;
        if (region.z0 > m.z0 + tol && leaves(region.x0,
                                             region.z0,
                                             region.x1,
                                             region.z0,
                                             dealii::Tensor<1, 2>({0.0, -1.0})))
          region.z0 = m.z0;
      }
    // What the region holds, for the report.
    region.low_fs_area  = 0;
    region.min_local_fs = std::numeric_limits<double>::infinity();
    for (const auto &cell : dh.active_cell_iterators())
      {
        const auto c = cell->center();
        if (c[0] < region.x0 || c[0] > region.x1 || c[1] < region.z0 ||
            c[1] > region.z1)
          continue;
        const double f      = fs[cell->active_cell_index()];
        region.min_local_fs = std::min(region.min_local_fs, f);
        if (f < staged.threshold)
          region.low_fs_area += cell->measure();
      }
    return true;
  }

  HandOffState
  seed_hand_off(const fem::RichardsProblem<2>       &problem,
                const fem::SeepageParameters        &fem,
                const sph::CaseDescription          &sph_case,
                const StagedParameters              &staged,
                const HandOffRegion                 &region,
                const HandOffGas                    *gas,
                const std::vector<dealii::Point<2>> *original_vertices)
  {
    if (sph_case.dim != 2)
      throw std::runtime_error("staged hand-off: the SPH must be 2D");
    HandOffState s;
    auto        &c  = s.description;
    c               = sph_case;
    const double dp = c.dp;
    const Bounds m  = mesh_bounds(problem, original_vertices);
    const double zg = m.z1; // the ground surface (flat inside the region)
    // The region is seeded on the original ground; with a moved mesh each
    // seeded point takes the FEM state where its material point is now.
    const MovedMesh moved(problem.get_dof_handler(), original_vertices);

    // Region on the SPH lattice: x from the sheet pile (or the region's
    // left edge), z from the ground down, so that the pile's wall box and
    // the ground fall on lattice lines and the particles fill the region
    // exactly (mass).
    const double xref = fem.post.prism ? fem.post.pile_x : region.x0;
    double       x0   = xref + std::floor((region.x0 - xref) / dp + 1e-9) * dp;
    double       x1   = xref + std::ceil((region.x1 - xref) / dp - 1e-9) * dp;
    const double z0 =
      std::max(zg - std::ceil((zg - region.z0) / dp - 1e-9) * dp, m.z0);
    x0            = std::max(x0, m.x0);
    x1            = std::min(x1, m.x1);
    const long nx = std::lround((x1 - x0) / dp),
               nz = std::lround((zg - z0) / dp);
    if (nx < 4 || nz < 4)
      {
        const bool apart = region.x1 <= m.x0 || region.x0 >= m.x1 ||
                           region.z0 >= zg || region.z1 <= m.z0;
        std::ostringstream s;
        s << "staged hand-off: the region (with the buffer) ";
        if (apart)
          s << "lies outside the mesh's soil "
            << box_text(m.x0, m.z0, m.x1, zg);
        else
          s << "holds " << box_text(x0, z0, x1, zg)
            << " of the mesh's soil, less than 4 particle spacings (dp = " << dp
            << " m) across";
        s << " (entry 'Staged/Region', or the criterion's region and "
             "'Staged/Buffer')";
        throw std::runtime_error(s.str());
      }
    const double tol        = 1e-9 * (1 + std::abs(m.x1) + std::abs(m.z1));
    const bool   wall_left  = x0 <= m.x0 + tol;
    const bool   wall_right = x1 >= m.x1 - tol;
    const bool   wall_floor = z0 <= m.z0 + tol;

    // One soil per region (v1).
    const auto                &dh      = problem.get_dof_handler();
    dealii::types::material_id soil_id = dealii::numbers::invalid_material_id;
    for (const auto &cell : dh.active_cell_iterators())
      {
        const auto p = cell->center();
        if (p[0] < x0 || p[0] > x1 || p[1] < z0 || p[1] > zg)
          continue;
        if (soil_id == dealii::numbers::invalid_material_id)
          soil_id = cell->material_id();
        else if (cell->material_id() != soil_id)
          throw std::runtime_error(
            "staged hand-off: the region " + box_text(x0, z0, x1, zg) +
            " holds two soils ('" + problem.soil(soil_id).name + "', '" +
            problem.soil(cell->material_id()).name +
            "'); this version hands off regions of one soil");
      }
    if (soil_id == dealii::numbers::invalid_material_id)
      throw std::runtime_error("staged hand-off: no mesh cell in the region " +
                               box_text(x0, z0, x1, zg));
    const fem::Soil &soil = problem.soil(soil_id);

    int water = -1, soil_phase = -1;
    for (std::size_t k = 0; k < c.phases.size(); ++k)
      {
        if (c.phases[k].model == sph::PhaseModel::tait_water && water < 0)
          water = static_cast<int>(k);
        if (c.phases[k].is_soil() && soil_phase < 0)
          soil_phase = static_cast<int>(k);
      }
    if (water < 0 || soil_phase < 0)
      throw std::runtime_error(
        "staged hand-off: the SPH subsection needs a water and a soil phase");
    auto &wph = c.phases[water];
    auto &sph = c.phases[soil_phase];
    // The FEM's porosity and grain density (the mesh -> particles map).
    sph.porosity    = soil.porosity;
    sph.rho0        = soil.specific_gravity * wph.rho0;
    const double n  = soil.porosity;
    const double rw = wph.rho0;
    const double pb = c.numerics.background_pressure;

    // Ground and free water per lattice column (x_c = x0 + (i + 1/2) dp).
    std::vector<double> level(nx, zg);
    std::vector<long>   rows(nx, 0);
    std::vector<char>   in_wall(nx, 0);
    for (long i = 0; i < nx; ++i)
      {
        const double xc = x0 + (i + 0.5) * dp;
        for (const auto &w : staged.wall_boxes)
          if (in_box2(w, xc, zg - 0.5 * dp))
            in_wall[i] = 1;
        if (in_wall[i])
          continue;
        double               psi, psi_above;
        dealii::Tensor<1, 2> gh;
        if (!evaluate_original(problem, moved, xc, zg - 0.5 * dp, psi, gh) ||
            evaluate_original(problem, moved, xc, zg + 0.5 * dp, psi_above, gh))
          throw std::runtime_error(
            "staged hand-off: the ground surface in the region " +
            box_text(x0, z0, x1, zg) +
            " is not flat at z = " + std::to_string(zg) +
            " m (this version needs a flat ground in the region)");
        // The free-water level: the total head on the ground surface (the
        // reservoir's or the tailwater's), evaluated just below it.  It
        // need not lie on a lattice row (the seed's 5 mm steps at dp =
        // 10 mm): the columns hold their whole rows and the row the level
        // cuts is filled in part, evenly spread along the ground
        // (FillRegion::level_top), so that the mean level is the head.
        double psi_s;
        if (!evaluate_original(problem, moved, xc, zg - 1e-6 * dp, psi_s, gh))
          psi_s = psi - 0.5 * dp;    // hydrostatic from half a row down
        const double h = psi_s + zg; // total head at the surface
        if (h > zg + 0.25 * dp)
          {
            double n = (h - zg) / dp;
            if (std::abs(n - std::round(n)) < 1e-3) // on a row: exactly
              n = std::round(n);
            level[i] = zg + n * dp;
            rows[i]  = static_cast<long>(std::floor(n));
          }
      }
    // Under a wall (the pile) the column carries the free water of its
    // nearest neighbours on both sides (for the total vertical stress).
    std::vector<double> water_depth(nx, 0.0);
    for (long i = 0; i < nx; ++i)
      {
        if (!in_wall[i])
          {
            water_depth[i] = level[i] - zg;
            continue;
          }
        // the lower of the two neighbours' levels (the tailwater under a
        // sheet pile, as the full-domain case starts)
        double lowest = std::numeric_limits<double>::infinity();
        for (long j = i - 1; j >= 0; --j)
          if (!in_wall[j])
            {
              lowest = std::min(lowest, level[j]);
              break;
            }
        for (long j = i + 1; j < nx; ++j)
          if (!in_wall[j])
            {
              lowest = std::min(lowest, level[j]);
              break;
            }
        water_depth[i] = std::isfinite(lowest) ? lowest - zg : 0.0;
      }
    double max_level = zg;
    for (long i = 0; i < nx; ++i)
      if (!in_wall[i])
        max_level = std::max(max_level, level[i]);

    // Levels either side of the walls: the upstream and tailwater levels.
    const double xp     = fem.post.pile_x;
    const double side   = fem.post.prism_side; // +1: downstream towards +x
    double       up_sum = 0, tw_sum = 0;
    int          up_n = 0, tw_n = 0;
    for (long i = 0; i < nx; ++i)
      if (!in_wall[i])
        {
          const double xc = x0 + (i + 0.5) * dp;
          if ((xc - xp) * side > 0)
            tw_sum += level[i], ++tw_n;
          else
            up_sum += level[i], ++up_n;
        }
    s.upstream_level  = up_n ? up_sum / up_n : zg;
    s.tailwater_level = tw_n ? tw_sum / tw_n : zg;

    // The SPH case: domain, fills, walls, pressure boundaries.
    const double t    = c.wall_layers * dp + 1e-9;
    const double ztop = max_level + std::max(0.05, 5 * dp);
    c.domain          = sph::Box{{x0, z0, 0}, {x1, ztop, 0}};
    c.fills.clear();
    c.wall_boxes = staged.wall_boxes;
    c.wall_polylines.clear();
    c.pressure_boundaries.clear();
    c.rainfalls.clear();
    c.end_time = staged.hold_time;
    sph::FillRegion f;
    f.phase = wph.name;
    f.box   = sph::Box{{x0, z0, 0}, {x1, zg, 0}};
    c.fills.push_back(f);
    for (long i = 0; i < nx; ++i)
      if (!in_wall[i] && level[i] > zg)
        {
          const double xc = x0 + (i + 0.5) * dp;
          f.box =
            sph::Box{{xc - 0.5 * dp, zg, 0}, {xc + 0.5 * dp, level[i], 0}};
          f.level_top = true;
          c.fills.push_back(f);
        }
    f.level_top = false;
    f.phase     = sph.name;
    f.box       = sph::Box{{x0, z0, 0}, {x1, zg, 0}};
    c.fills.push_back(f);

    if (wall_left)
      c.wall_boxes.push_back(sph::Box{{x0 - t, z0 - t, 0}, {x0, ztop + t, 0}});
    if (wall_right)
      c.wall_boxes.push_back(sph::Box{{x1, z0 - t, 0}, {x1 + t, ztop + t, 0}});
    if (wall_floor)
      c.wall_boxes.push_back(sph::Box{{x0 - t, z0 - t, 0}, {x1 + t, z0, 0}});

    // Pressure boundaries of the cut faces.  A segment's layer carries the
    // FEM head h_c and its vertical gradient at the segment's centre on the
    // face: p(z) = rho_w g (h_c - z_c) + rho_b g (z_c - z) with
    // rho_b = rho_w (1 - dh/dz) (so p = rho_w g (h - z) to first order).
    std::vector<double> layer_density;
    const double        seg = std::max(1u, staged.segment_spacings) * dp;
    // With a hydrostatic start the layers begin at the hydrostatic head of
    // their side (the free-water level of the column at the segment, the
    // lower one under a wall) and reach the FEM heads after the ramp time,
    // a loading path like the full-domain SPH's, whose seepage develops
    // from hydrostatic reservoirs.
    const bool ramp =
      staged.initial_pore_pressure == "hydrostatic" && staged.ramp_time > 0;
    auto add_segment = [&](const sph::Box &box,
                           const double    xs,
                           const double    zs,
                           const char     *what) {
      double               psi;
      dealii::Tensor<1, 2> gh;
      fem_state(problem, moved, xs, zs, psi, gh, what);
      sph::PressureBoundaryDescription b;
      b.box             = box;
      b.reference_level = zs;
      b.pressures       = {rw * g_earth * psi};
      b.times           = {0.0};
      if (ramp)
        {
          const long col =
            std::clamp<long>(std::lround(std::floor((xs - x0) / dp)),
                             0,
                             nx - 1);
          b.pressures = {rw * g_earth * (zg + water_depth[col] - zs),
                         rw * g_earth * psi};
          b.times     = {0.0, staged.ramp_time};
        }
      b.phase    = wph.name;
      b.porosity = n;
      b.inflow   = true;
      b.outflow  = true; // the seepage leaves through a cut face too
      c.pressure_boundaries.push_back(b);
      layer_density.push_back(rw * (1.0 - gh[1]));
      s.segment_points.push_back({xs, zs});
    };
    const double eps = 1e-7;
    for (int s_side = 0; s_side < 2; ++s_side)
      {
        if (s_side == 0 ? wall_left : wall_right)
          continue;
        const double xf = s_side == 0 ? x0 : x1;
        const double xa = s_side == 0 ? x0 - t : x1, xb = xa + t;
        for (double za = z0; za < zg - 1e-9; za += seg)
          {
            const double zb = std::min(zg, za + seg);
            add_segment(sph::Box{{xa, za, 0}, {xb, zb, 0}},
                        s_side == 0 ? xf + eps : xf - eps,
                        0.5 * (za + zb),
                        "cut face");
          }
        // The free water above the ground at the cut face: a layer with
        // the FEM head on the ground (the reservoir or the tailwater),
        // closed by a wall above it.
        const long   i_edge = s_side == 0 ? 0 : nx - 1;
        const double top    = zg + rows[i_edge] * dp;
        if (!in_wall[i_edge] && rows[i_edge] > 0)
          {
            sph::PressureBoundaryDescription b;
            b.box             = sph::Box{{xa, zg, 0}, {xb, top, 0}};
            b.reference_level = level[i_edge]; // p = 0 at the free level
            b.pressures       = {0.0};
            b.times           = {0.0};
            b.phase           = wph.name;
            b.porosity        = 1.0;
            b.outflow         = true;
            c.pressure_boundaries.push_back(b);
            layer_density.push_back(rw);
            s.segment_points.push_back({std::nan(""), std::nan("")});
          }
        c.wall_boxes.push_back(
          sph::Box{{xa, in_wall[i_edge] ? zg : top, 0}, {xb, ztop + t, 0}});
      }
    // The bottom's layers span the region's width only: a layer's inflow
    // test looks across its whole lateral extent, so the corners below a
    // cut side are wall (a layer there would turn the side layer's
    // particles into fluid).
    if (!wall_floor)
      {
        for (double xa = x0; xa < x1 - 1e-9; xa += seg)
          {
            const double xb = std::min(x1, xa + seg);
            add_segment(sph::Box{{xa, z0 - t, 0}, {xb, z0, 0}},
                        0.5 * (xa + xb),
                        z0 + eps,
                        "cut face");
          }
        if (!wall_left)
          c.wall_boxes.push_back(sph::Box{{x0 - t, z0 - t, 0}, {x0, z0, 0}});
        if (!wall_right)
          c.wall_boxes.push_back(sph::Box{{x1, z0 - t, 0}, {x1 + t, z0, 0}});
      }
    s.n_pressure_segments = c.pressure_boundaries.size();
    s.water_density       = rw;

    // The failure watch: Terzaghi's prism next to the downstream face of
    // the wall at the pile, the water levels either side.
    s.monitor         = sph_case.failure_monitor;
    s.monitor.enabled = true;
    if (fem.post.prism)
      {
        const double D  = fem.post.penetration;
        double       xf = xp; // the downstream face of the pile's wall
        for (const auto &w : staged.wall_boxes)
          if (xp >= w.lower[0] && xp <= w.upper[0])
            xf = side > 0 ? w.upper[0] : w.lower[0];
        const double xa = xf, xb = xf + side * 0.5 * D;
        s.monitor.prism =
          sph::Box{{std::min(xa, xb), fem.post.ground_level - D, 0},
                   {std::max(xa, xb), fem.post.ground_level, 0}};
        s.monitor.tip = {xp, fem.post.ground_level - D, 0};
        double xu     = xp; // the upstream face
        for (const auto &w : staged.wall_boxes)
          if (xp >= w.lower[0] && xp <= w.upper[0])
            xu = side > 0 ? w.lower[0] : w.upper[0];
        const auto probe = [&](const double xa_, const double xb_) {
          return sph::Box{{std::min(xa_, xb_), zg, 0},
                          {std::max(xa_, xb_), ztop, 0}};
        };
        s.monitor.tailwater_probe = probe(xf + side * dp, side > 0 ? x1 : x0);
        s.monitor.upstream_probe  = probe(xu - side * dp, side > 0 ? x0 : x1);
        s.monitor.has_upstream_probe = true;
      }
    else
      s.monitor.enabled = false;

    c.numerics.hydrostatic_initialisation = false; // the FEM state below
    sph::validate(c);
    s.prm                   = sph::solver_parameters<2>(c);
    s.prm.rough_soil_layers = true; // the ground continues beyond a cut
    for (std::size_t k = 0; k < layer_density.size(); ++k)
      s.prm.pressure_boundaries[k].density = layer_density[k];
    s.phases    = c.phases;
    s.particles = sph::build_particles<2>(c);

    // Mesh cells whose bounding box meets the region's ground.
    const auto meets_region = [&](const auto &cell) {
      const auto bb = cell->bounding_box();
      return bb.upper_bound(0) >= x0 && bb.lower_bound(0) <= x1 &&
             bb.upper_bound(1) >= z0 && bb.lower_bound(1) <= zg;
    };
    // The FEM's gas on the particle lattice (x0 + (i + 1/2) dp, z0 + (j +
    // 1/2) dp): air content a and Young-Laplace excess per lattice site.
    const bool          with_gas = gas && gas->any();
    std::vector<double> a_site, excess_site;
    int                 air_phase = -1;
    const auto          site_of   = [&](const double x, const double z) {
      const long i = std::lround(std::floor((x - x0) / dp));
      const long j = std::lround(std::floor((z - z0) / dp));
      return i >= 0 && i < nx && j >= 0 && j < nz ? i + nx * j : -1L;
    };
    if (with_gas)
      {
        for (std::size_t k = 0; k < c.phases.size(); ++k)
          if (c.phases[k].model == sph::PhaseModel::ideal_gas)
            air_phase = static_cast<int>(k);
        if (air_phase < 0)
          throw std::runtime_error(
            "staged hand-off: the FEM's bubble field holds gas but the SPH "
            "has no gas phase (subsection SPH / Air)");
        a_site.assign(nx * nz, 0.0);
        excess_site.assign(nx * nz, 0.0);
        // (on a moved mesh the lattice of the original ground)
        const auto sites = moved.moved()
                             ? moved.lattice(x0, z0, x1, zg, dp)
                             : seed_lattice<2>(problem.get_mapping(),
                                               dh,
                                               meets_region,
                                               dp,
                                               dealii::Point<2>(x0, z0));
        for (std::size_t q = 0; q < sites.size(); ++q)
          {
            const long L = site_of(sites.position[q][0], sites.position[q][1]);
            if (L < 0)
              continue;
            const auto k = sites.cell[q]->active_cell_index();
            a_site[L]    = std::clamp(gas->air(k), 0.0, 0.9 * (1.0 - n));
            excess_site[L] =
              k < gas->excess_pressure.size() ? gas->excess_pressure[k] : 0.0;
          }
      }
    // Gas particles: a fraction S_a = a / (n0 + a) of the pore particles,
    // chosen by error diffusion in lattice order (the count is the gas
    // volume to within one particle, spread as a is; a cell smaller than
    // the spacing holds no whole particle, so the carry runs on); the
    // cell's soil and pore particles take the porosity n0 + a, the soil the
    // grain mass (1 - n0 - a) rho_s dp^2 (the gas took the place of soil,
    // P1 2.5).
    if (with_gas)
      {
        auto        &ps  = s.particles;
        const double vol = dp * dp;
        double       acc = 0; // error diffusion over the lattice order
        for (std::size_t i = 0; i < ps.size(); ++i)
          {
            if (ps.kind[i] != sph::ParticleKind::fluid || ps.x[i][1] > zg)
              continue;
            const long L = site_of(ps.x[i][0], ps.x[i][1]);
            if (L < 0 || !(a_site[L] > 0))
              continue;
            const double nc = n + a_site[L];
            if (ps.phase[i] == soil_phase)
              {
                ps.porosity[i] = nc;
                ps.rho[i]      = (1.0 - nc) * sph.rho0;
                ps.m[i]        = ps.rho[i] * vol;
                continue;
              }
            if (ps.phase[i] != water)
              continue;
            ps.porosity[i] = nc;
            ps.m[i]        = nc * wph.rho0 * vol;
            acc += a_site[L] / nc;
            if (acc >= 0.5)
              {
                acc -= 1.0;
                ps.phase[i] = static_cast<std::uint8_t>(air_phase);
              }
          }
      }

    // The state: pore water at rho_w g psi (FEM) or hydrostatic below each
    // column's level (Initial pore pressure), free water hydrostatic below
    // its level, the soil at the geostatic effective stress sigma'_v =
    // gamma' (z_g - z), sigma'_h = K0 sigma'_v (Jaky's K0 = 1 - sin phi);
    // the layers at their boundary pressure.  (sigma'_v = sigma_v - u from
    // the FEM pore pressure gave sigma' = 0 in the prism at the critical
    // head, where the SPH's seepage force then acts a second time.)
    auto        &ps = s.particles;
    const double K0 = 1.0 - std::sin(std::atan(sph.soil.tan_phi));
    const double gamma_b =
      (1.0 - n) * (soil.specific_gravity - 1.0) * rw * g_earth;
    std::vector<double> sv_site;
    if (with_gas)
      {
        sv_site.assign(nx * nz, 0.0);
        const double gw = rw * g_earth;
        for (long i = 0; i < nx; ++i)
          {
            double above = 0; // the rows above row j
            for (long j = nz - 1; j >= 0; --j)
              {
                const double a = a_site[i + nx * j];
                const double gb =
                  ((1.0 - n - a) * (soil.specific_gravity - 1.0) - a) * gw;
                sv_site[i + nx * j] = std::max(0.0, above + 0.5 * gb * dp);
                above += gb * dp;
              }
          }
      }
    auto column_of = [&](const double x) {
      return std::clamp<long>(std::lround(std::floor((x - x0) / dp)),
                              0,
                              nx - 1);
    };
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        const double x = ps.x[i][0], z = ps.x[i][1];
        if (ps.kind[i] == sph::ParticleKind::wall)
          continue;
        if (ps.kind[i] == sph::ParticleKind::pressure)
          {
            for (std::size_t k = 0; k < s.prm.pressure_boundaries.size(); ++k)
              {
                const auto &b = s.prm.pressure_boundaries[k];
                if ((ps.x[i].array() >= b.lower.array()).all() &&
                    (ps.x[i].array() <= b.upper.array()).all())
                  {
                    const double p = b.pressures[0] + b.density * g_earth *
                                                        (b.reference_level - z);
                    ps.p[i]   = p;
                    ps.rho[i] = b.porosity * wph.density(std::max(p, 0.0), pb);
                    break;
                  }
              }
            continue;
          }
        const bool soil_particle = ps.phase[i] == soil_phase;
        const bool gas_particle  = air_phase >= 0 && ps.phase[i] == air_phase &&
                                  z <= zg && site_of(x, z) >= 0;
        if (!soil_particle && ps.phase[i] != water && !gas_particle)
          continue;
        const long col = column_of(x);
        if (z > zg)
          {
            // free water
            const double p = rw * g_earth * (level[col] - z);
            ps.rho[i]      = wph.density(std::max(p, 0.0), pb);
            ps.p[i]        = std::max(p, 0.0);
            continue;
          }
        double               psi;
        dealii::Tensor<1, 2> gh;
        fem_state(problem, moved, x, z, psi, gh, "particle");
        const double u = staged.initial_pore_pressure == "fem"
                           ? rw * g_earth * std::max(psi, 0.0)
                           : rw * g_earth * (zg + water_depth[col] - z);
        if (gas_particle)
          {
            // The bubbles' gas pressure (Young-Laplace, P1 eq. 5.1.1); the
            // SPH resolves no interface inside a particle, so the excess
            // 2 S_t / R_b (0.16-1.1 kPa in the L-2 field after 12 h,
            // test_bubble_field.cc) relaxes by a volume change of excess /
            // B = 0.1-0.8 % (B = 1.4 p0).
            const double ua  = u + excess_site[site_of(x, z)];
            const auto  &aph = c.phases[air_phase];
            ps.rho[i]        = ps.porosity[i] * aph.density(ua, pb);
            ps.m[i]          = ps.rho[i] * dp * dp;
            ps.p[i]          = ua;
            continue;
          }
        if (!soil_particle)
          {
            ps.rho[i] = ps.porosity[i] * wph.density(u, pb);
            ps.p[i]   = u;
            continue;
          }
        // Geostatic: the buoyant weight of the soil above, without the
        // seepage force (see the comment above); with gas, the buoyant
        // weight of each row above, ((1 - n0 - a)(G_s - 1) - a) gamma_w.
        const double sv =
          with_gas ? sv_site[site_of(x, z)] : std::max(0.0, gamma_b * (zg - z));
        ps.stress[i]       = -K0 * sv * sph::Tensor3::Identity();
        ps.stress[i](1, 1) = -sv;
      }

    // Masses [kg per m of width]: particles by kind, the mesh's by a
    // midpoint rule at dp/8 over the region (the FEM water content θ(ψ)).
    auto &ms = s.mass;
    for (std::size_t i = 0; i < ps.size(); ++i)
      {
        if (ps.kind[i] != sph::ParticleKind::fluid)
          continue;
        if (ps.phase[i] == soil_phase)
          ms.soil_particles += ps.m[i];
        else if (ps.phase[i] == water)
          (ps.x[i][1] > zg ? ms.free_water_particles
                           : ms.pore_water_particles) += ps.m[i];
        else if (ps.phase[i] == air_phase)
          ms.gas_particles += ps.m[i] / ps.rho[i] * ps.porosity[i];
      }
    const double sub = dp / 8;
    // (on a moved mesh the sub-lattice of the original ground: the
    // material the particles stand for)
    const auto fine     = moved.moved() ? moved.lattice(x0, z0, x1, zg, sub)
                                        : seed_lattice<2>(problem.get_mapping(),
                                                      dh,
                                                      meets_region,
                                                      sub,
                                                      dealii::Point<2>(x0, z0));
    const auto psi_fine = evaluate_at_particles<2>(problem.get_mapping(),
                                                   dh,
                                                   problem.solution(),
                                                   fine);
    for (std::size_t k = 0; k < fine.size(); ++k)
      {
        const auto &p = fine.position[k];
        if (p[0] < x0 || p[0] > x1 || p[1] < z0 || p[1] > zg)
          continue;
        bool walled = false;
        for (const auto &w : staged.wall_boxes)
          walled = walled || in_box2(w, p[0], p[1]);
        if (walled)
          {
            ms.wall_volume += fine.volume[k];
            continue;
          }
        const auto  &sk = problem.soil(fine.cell[k]->material_id());
        const double ak =
          with_gas ? std::clamp(gas->air(fine.cell[k]->active_cell_index()),
                                0.0,
                                0.9 * (1.0 - sk.porosity))
                   : 0.0;
        ms.gas_mesh += ak * fine.volume[k];
        if (with_gas)
          {
            const auto idx = fine.cell[k]->active_cell_index();
            if (idx < gas->moles.size())
              ms.gas_moles_mesh += gas->moles[idx] * fine.volume[k];
          }
        ms.soil_mesh +=
          (1.0 - sk.porosity - ak) * sk.specific_gravity * rw * fine.volume[k];
        ms.pore_water_mesh +=
          sk.water_content(psi_fine[k]) * rw * fine.volume[k];
      }
    for (long i = 0; i < nx; ++i)
      if (!in_wall[i])
        ms.free_water_mesh += rw * (level[i] - zg) * dp;
    s.air_phase = air_phase;
    if (with_gas)
      {
        double m_gas = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
          if (ps.kind[i] == sph::ParticleKind::fluid &&
              ps.phase[i] == air_phase)
            m_gas += ps.m[i];
        s.gas_moles_per_kg = m_gas > 0 ? ms.gas_moles_mesh / m_gas : 0.0;
      }
    return s;
  }

  namespace
  {
    /** The active cell of the cache's mesh that contains @p p, or end():
     *  the cells whose bounding box holds @p p (the cache's R-tree), tested
     *  exactly (a search through all cells for a point outside the mesh
     *  cost 0.1 s a point on the tank's mesh). */
    dealii::Triangulation<2>::active_cell_iterator
    cell_containing(const dealii::GridTools::Cache<2> &cache,
                    const dealii::Point<2>            &p)
    {
      namespace bgi    = boost::geometry::index;
      const auto &tree = cache.get_cell_bounding_boxes_rtree();
      std::vector<std::pair<dealii::BoundingBox<2>,
                            dealii::Triangulation<2>::active_cell_iterator>>
        hits;
      tree.query(bgi::intersects(p), std::back_inserter(hits));
      for (const auto &h : hits)
        if (h.second->point_inside(p))
          return h.second;
      return cache.get_triangulation().end();
    }
  } // namespace

  std::map<std::uint32_t, GasParcel>
  gas_parcels(const sph::ParticleSet<2> &particles,
              const int                  air_phase,
              const double               moles_per_kg)
  {
    std::map<std::uint32_t, GasParcel> parcels;
    if (air_phase < 0 || !(moles_per_kg > 0))
      return parcels;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.kind[i] == sph::ParticleKind::fluid &&
          particles.phase[i] == air_phase)
        {
          GasParcel &p = parcels[particles.id[i]];
          p.x = p.x0 = particles.x[i];
          p.amount   = particles.m[i] * moles_per_kg;
        }
    return parcels;
  }

  GasMapBack
  map_gas_back(const fem::RichardsProblem<2>              &problem,
               const std::vector<double>                  &moles,
               std::map<std::uint32_t, GasParcel>         &parcels,
               const sph::ParticleSet<2>                  &particles,
               const int                                   air_phase,
               const int                                   soil_phase,
               const std::map<std::uint32_t, sph::Vec<2>> &x0,
               const double                                h,
               const double                                sph_conductivity)
  {
    const auto &tria = problem.get_dof_handler().get_triangulation();
    GasMapBack  out;
    out.change.assign(tria.n_active_cells(), 0.0);
    if (parcels.empty())
      return out;
    // The soil particles: position, displacement since the hand-off,
    // volume; binned in cells of 2 h for the kernel sums.
    using K = sph::CubicSplineKernel<2>;
    const double                                              cell2 = 2 * h;
    std::map<std::pair<long, long>, std::vector<std::size_t>> bins;
    const auto bin_of = [&](const sph::Vec<2> &x) {
      return std::make_pair(std::lround(std::floor(x[0] / cell2)),
                            std::lround(std::floor(x[1] / cell2)));
    };
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.kind[i] == sph::ParticleKind::fluid &&
          particles.phase[i] == soil_phase)
        bins[bin_of(particles.x[i])].push_back(i);
    // The air particles now by id: slip, and whether still in the ground.
    struct Now
    {
      sph::Vec<2> x, soil; ///< position, the soil's displacement there
      bool        in_ground;
    };
    std::map<std::uint32_t, Now> now;
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        if (particles.kind[i] != sph::ParticleKind::fluid ||
            particles.phase[i] != air_phase)
          continue;
        const sph::Vec<2> xi    = particles.x[i];
        const auto        b     = bin_of(xi);
        double            cover = 0;
        sph::Vec<2>       u     = sph::Vec<2>::Zero();
        for (long bx = b.first - 1; bx <= b.first + 1; ++bx)
          for (long bz = b.second - 1; bz <= b.second + 1; ++bz)
            {
              const auto it = bins.find({bx, bz});
              if (it == bins.end())
                continue;
              for (const auto j : it->second)
                {
                  const double r = (particles.x[j] - xi).norm();
                  if (r >= 2 * h)
                    continue;
                  const double w =
                    particles.m[j] / particles.rho[j] * K::value(r, h);
                  const auto x0j = x0.find(particles.id[j]);
                  if (x0j != x0.end())
                    u += w * (particles.x[j] - x0j->second);
                  cover += w;
                }
            }
        Now s;
        s.x                  = xi;
        s.in_ground          = cover >= 0.5;
        s.soil               = cover > 0 ? sph::Vec<2>(u / cover) : u;
        now[particles.id[i]] = s;
      }
    // The cells that hold gas: centre, and what is left to move [mol/m].
    struct GasCell
    {
      dealii::Triangulation<2>::active_cell_iterator cell;
      dealii::Point<2>                               centre;
      double                                         left;
    };
    std::vector<GasCell> cells;
    for (const auto &cell : tria.active_cell_iterators())
      {
        const auto k = cell->active_cell_index();
        if (k < moles.size() && moles[k] > 0)
          cells.push_back({cell, cell->center(), moles[k] * cell->measure()});
      }
    const dealii::GridTools::Cache<2> cache(tria, problem.get_mapping());
    std::vector<std::pair<std::size_t, double>> share;
    const double                                reach = 32 * h;
    for (auto &[id, parcel] : parcels)
      {
        const auto it   = now.find(id);
        const bool gone = it == now.end() || !it->second.in_ground;
        // The change of slip: own displacement less the soil's about it.
        const sph::Vec<2> slip =
          gone ? parcel.slip
               : sph::Vec<2>(it->second.x - parcel.x0 - it->second.soil);
        sph::Vec<2> d = slip - parcel.slip;
        if (!gone && d.squaredNorm() == 0.0)
          continue;
        // Its old position in the soil's frame, which the mesh stands for.
        const dealii::Point<2> y(parcel.x0[0] + parcel.slip[0],
                                 parcel.x0[1] + parcel.slip[1]);
        // The gas nearest to that position, whole cells by distance of
        // their centres (the last in part), up to the parcel's amount.
        share.clear();
        for (std::size_t k = 0; k < cells.size(); ++k)
          {
            const double r = cells[k].centre.distance(y);
            if (cells[k].left > 0 && r < reach)
              share.emplace_back(k, r);
          }
        std::sort(share.begin(), share.end(), [](const auto &u, const auto &v) {
          return u.second < v.second ||
                 (u.second == v.second && u.first < v.first);
        });
        double need = parcel.amount;
        for (auto &[k, amount] : share)
          {
            amount = std::min(need, cells[k].left);
            need -= amount;
          }
        out.short_of_gas += need;
        // A slip through the pores is drag-limited, k-proportional: the
        // mesh's soil takes it at its own conductivity, the SPH's soil may
        // have a raised one (the seed's scaling of time, P3 3.4).
        if (!share.empty() && sph_conductivity > 0)
          {
            const auto &soil =
              problem.soil(cells[share.front().first].cell->material_id());
            d *= soil.saturated_conductivity[1] / sph_conductivity;
          }
        for (const auto &[k, amount] : share)
          {
            if (!(amount > 0))
              break; // the rest is further and not needed
            auto &c    = cells[k];
            auto  dest = tria.end();
            if (!gone)
              {
                const dealii::Point<2> p(c.centre[0] + d[0],
                                         c.centre[1] + d[1]);
                dest =
                  c.cell->point_inside(p) ? c.cell : cell_containing(cache, p);
              }
            if (dest == c.cell)
              continue; // moved within its cell
            c.left -= amount;
            out.change[c.cell->active_cell_index()] -= amount;
            if (dest == tria.end())
              out.escaped += amount;
            else
              {
                out.change[dest->active_cell_index()] += amount;
                out.moved += amount;
              }
          }
        if (gone)
          {
            out.left_ground += parcel.amount;
            parcel.amount = 0;
          }
        else
          {
            parcel.x    = it->second.x;
            parcel.slip = slip;
          }
      }
    // Parcels that left the ground are done.
    for (auto p = parcels.begin(); p != parcels.end();)
      p = p->second.amount > 0 ? std::next(p) : parcels.erase(p);
    return out;
  }

  std::vector<MappedCell>
  map_back_to_mesh(const fem::RichardsProblem<2>              &problem,
                   const sph::ParticleSet<2>                  &after,
                   const int                                   soil_phase,
                   const std::map<std::uint32_t, sph::Vec<2>> &x0,
                   const double                                h,
                   const sph::Box                             &R)
  {
    // Fields at the soil particles: n, ux, uz and sigma' (xx, zz, xz),
    // compression positive (the SPH's stress is tension positive).
    constexpr unsigned                        n_fields = 6;
    std::vector<dealii::Point<2>>             pos;
    std::array<std::vector<double>, n_fields> values;
    std::vector<double>                       vol;
    for (std::size_t i = 0; i < after.size(); ++i)
      if (after.kind[i] == sph::ParticleKind::fluid &&
          after.phase[i] == soil_phase)
        {
          pos.emplace_back(after.x[i][0], after.x[i][1]);
          const auto        it = x0.find(after.id[i]);
          const sph::Vec<2> d  = it == x0.end()
                                   ? sph::Vec<2>::Zero()
                                   : sph::Vec<2>(after.x[i] - it->second);
          const auto       &S  = after.stress[i];
          values[0].push_back(after.porosity[i]);
          values[1].push_back(d[0]);
          values[2].push_back(d[1]);
          values[3].push_back(-S(0, 0));
          values[4].push_back(-S(1, 1));
          values[5].push_back(-S(0, 1));
          vol.push_back(after.m[i] / after.rho[i]);
        }
    const auto                               &dh = problem.get_dof_handler();
    std::array<std::vector<double>, n_fields> nodal;
    std::vector<bool>                         covered;
    for (unsigned f = 0; f < n_fields; ++f)
      shepard_to_mesh<2>(pos,
                         values[f],
                         vol,
                         h,
                         problem.get_mapping(),
                         dh,
                         nodal[f],
                         covered);
    std::vector<MappedCell>                      cells;
    std::vector<dealii::types::global_dof_index> dofs(
      dh.get_fe().n_dofs_per_cell());
    for (const auto &cell : dh.active_cell_iterators())
      {
        const auto c = cell->center();
        if (c[0] < R.lower[0] || c[0] > R.upper[0] || c[1] < R.lower[1])
          continue;
        cell->get_dof_indices(dofs);
        std::array<double, n_fields> sum{};
        int                          k = 0;
        for (const auto d : dofs)
          if (covered[d])
            {
              for (unsigned f = 0; f < n_fields; ++f)
                sum[f] += nodal[f][d];
              ++k;
            }
        if (k == 0)
          continue;
        MappedCell m;
        m.cell        = cell->active_cell_index();
        m.material_id = cell->material_id();
        m.porosity    = std::clamp(sum[0] / k, 0.05, 0.95);
        m.ux          = sum[1] / k;
        m.uz          = sum[2] / k;
        m.stress_xx   = sum[3] / k;
        m.stress_zz   = sum[4] / k;
        m.stress_xz   = sum[5] / k;
        cells.push_back(m);
      }
    return cells;
  }
} // namespace seepfail::coupling
