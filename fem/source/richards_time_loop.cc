// The Richards solver's time stepping: one modified-Picard (or Newton) step
// with its active-set updates, the adaptive march to the end time or a steady
// state, and point evaluation (see richards_problem.h).  Mesh, soils, boundary
// nodes and assembly are in richards_problem.cc.
#include <seepfail/fem/richards_problem.h>

#include <seepfail/common/interrupt.h>

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

namespace seepfail::fem
{
  using namespace dealii;

  template <int dim>
  StepStatistics
  RichardsProblem<dim>::step(double dt)
  {
    StepStatistics stats;
    // the boundary data's time (boundary_time while it is set)
    const double t_new =
      std::isfinite(boundary_time) ? boundary_time : current_time + dt;
    const double omega = parameters.solver.relaxation;
    auto         saved = nodes;
    for (auto &n : nodes)
      n.second.switches = 0;
    update_boundary_nodes(t_new, false);
    PETScWrappers::MPI::Vector previous(owned, comm);
    int                        switchable = 0; // a node switches on R
    for (const auto &[i, node] : nodes)
      switchable |= node.kind == NodeKind::seepage ||
                    node.kind == NodeKind::rainfall ||
                    node.kind == NodeKind::reservoir;
    switchable    = Utilities::MPI::max(switchable, comm);
    bool picard   = parameters.solver.transient_method != "newton";
    bool fallback = false; // Picard takes a step Newton lost
    if (!picard) // steady_solver.cc, with the storage term of this step
      {
        stats.converged = newton_iterations(stats,
                                            parameters.solver.tolerance,
                                            t_new,
                                            dt,
                                            true);
        // Newton lost (no descent: typically the first step onto a dry
        // column, whose linearisation asks for metres of change): the same
        // step by modified Picard from the start, rather than a smaller
        // step, so that the step sequence is Picard's where Picard converges
        // (Paniconi & Putti 1994 found Picard more robust from poor starts
        // and Newton faster near the solution)
        if (!stats.converged)
          {
            ++n_newton_fallbacks;
            picard   = true;
            fallback = true;
            psi      = psi_old;
            nodes    = saved;
            for (auto &n : nodes)
              n.second.switches = 0;
            update_boundary_nodes(t_new, false);
          }
      }
    for (unsigned int it = 1; picard && it <= parameters.solver.max_iterations;
         ++it)
      {
        make_constraints();
        assemble_system(dt, t_new);
        previous  = psi;
        psi_owned = psi;
        try
          {
            // the AMG hierarchy may be kept while it converges well
            stats.linear_iterations += solve_linear(-1, true, true);
          }
        catch (const std::exception &)
          {
            break; // treated as a failed step
          }
        if (omega < 1)
          {
            psi_owned.sadd(omega, 1 - omega, previous);
            constraints.distribute(psi_owned);
          }
        const double limit = parameters.solver.max_update;
        if (limit > 0)
          {
            // clip the Picard update: dry nodes can otherwise jump by
            // orders of magnitude before the iteration settles
            PetscScalar *x, *y;
            PetscInt     n_local;
            VecGetLocalSize(psi_owned, &n_local);
            VecGetArray(psi_owned, &x);
            VecGetArray(previous, &y);
            for (PetscInt k = 0; k < n_local; ++k)
              x[k] = y[k] + std::clamp(x[k] - y[k], -limit, limit);
            VecRestoreArray(previous, &y);
            VecRestoreArray(psi_owned, &x);
            constraints.distribute(psi_owned);
          }
        previous -= psi_owned;
        stats.last_change = previous.linfty_norm();
        psi               = psi_owned;
        // The Newton residual at the new iterate: what seepage-face,
        // rainfall and reservoir nodes switch on, and the converged step's
        // boundary inflow (record_boundary_inflow).  Without such nodes only
        // an iterate that may be the last needs it (box3d, 13 182 cells:
        // the residuals were 30 % of a Picard run).
        const bool with_residual =
          switchable || stats.last_change < parameters.solver.tolerance;
        if (with_residual)
          assemble_residual(dt);
        const unsigned int switches =
          update_boundary_nodes(t_new, with_residual);
        ++stats.nonlinear_iterations;
        if (verbose && Utilities::MPI::this_mpi_process(comm) == 0)
          std::cerr << "    it " << it << ": change " << stats.last_change
                    << " m, " << switches << " switches\n";
        if (!std::isfinite(stats.last_change))
          break;
        if (stats.last_change < parameters.solver.tolerance && switches == 0)
          {
            stats.converged = true;
            break;
          }
        // Back to Newton, once, when Picard has brought the lost step near
        // its solution (changes below a tenth of the update clip): Picard
        // only converges linearly from there (box3d, 13 182 cells: 16 of
        // the 26 iterations of the first step went from 2.4e-2 m to the
        // 1e-6 m tolerance), Newton quadratically (Picard far from the
        // solution, Newton near it, as Paniconi & Putti 1994 compare them).
        // If Newton is lost again, Picard goes on from its own iterate.
        if (fallback && limit > 0 && switches == 0 &&
            stats.last_change < 0.1 * limit)
          {
            fallback = false;
            PETScWrappers::MPI::Vector picard_psi(owned, comm);
            picard_psi              = psi;
            const auto picard_nodes = nodes;
            if (newton_iterations(stats,
                                  parameters.solver.tolerance,
                                  t_new,
                                  dt,
                                  true))
              {
                stats.converged = true;
                break;
              }
            psi   = picard_psi;
            nodes = picard_nodes;
          }
      }
    if (verbose && Utilities::MPI::this_mpi_process(comm) == 0)
      std::cerr << "[fem] t = " << t_new << " dt = " << dt << ": "
                << (stats.converged ? "converged" : "FAILED") << " in "
                << stats.nonlinear_iterations << " its, last change "
                << stats.last_change << " m, " << stats.linear_iterations
                << " linear its\n";
    total_nonlinear += stats.nonlinear_iterations;
    total_linear += stats.linear_iterations;
    if (!stats.converged)
      {
        psi   = psi_old;
        nodes = saved;
        ++n_failed_steps;
        return stats;
      }
    record_boundary_inflow();
    double total_in = 0;
    for (double q : inflow_rate)
      total_in += q;
    balance.inflow += dt * total_in;
    const double stored = storage_change();
    balance.storage_change += stored;
    if (verbose && Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::cerr << "[fem] balance of the step: stored " << stored
                  << ", inflow " << dt * total_in << " (per boundary:";
        for (double q : inflow_rate)
          std::cerr << " " << dt * q;
        std::cerr << ")\n";
      }
    {
      PETScWrappers::MPI::Vector diff(owned, comm);
      diff = psi;
      PETScWrappers::MPI::Vector old(owned, comm);
      old = psi_old;
      diff -= old;
      stats.step_change = diff.linfty_norm();
    }
    psi_old = psi;
    current_time += dt;
    last_step_size = dt;
    ++n_steps;
    return stats;
  }

  template <int dim>
  void
  RichardsProblem<dim>::record_boundary_inflow()
  {
    // reaction at prescribed nodes, given flux elsewhere: also at a free
    // node of a seepage face or reservoir that borders a flux face (the
    // edge of a rain strip), whose row carries that face's load
    std::fill(inflow_rate.begin(), inflow_rate.end(), 0.0);
    for (const auto &[i, node] : nodes)
      if (owned.is_element(i))
        inflow_rate[node.slot] += node.fixed ? residual[i] : neumann_load[i];
    for (auto &q : inflow_rate)
      q = Utilities::MPI::sum(q, comm);
  }

  template <int dim>
  void
  RichardsProblem<dim>::run(const std::function<void()> &output)
  {
    const auto  &tp          = parameters.time;
    const bool   steady      = tp.mode == "steady";
    double       dt          = tp.initial_step;
    double       next_output = tp.output_every;
    unsigned int quiet_steps = 0;
    output();
    // Newton on the steady equation; pseudo time if it fails, or if the
    // steps themselves matter (a model advanced after every step)
    if (steady && parameters.solver.steady_method == "newton" && !after_step)
      {
        if (solve_steady_adaptive())
          {
            output();
            return;
          }
        if (verbose && Utilities::MPI::this_mpi_process(comm) == 0)
          std::cerr << "[fem] Newton failed; steady state by pseudo time\n";
        set_initial_condition();
      }
    while (true)
      {
        if (!steady)
          {
            if (current_time >= tp.end_time * (1 - 1e-12))
              break;
            double limit = tp.end_time;
            for (const auto &bc : parameters.boundaries)
              limit =
                std::min({limit,
                          bc.hydrograph.next_break_after(current_time),
                          bc.flux_history.next_break_after(current_time)});
            if (tp.output_every > 0)
              limit = std::min(limit, next_output);
            dt = std::min(dt, limit - current_time);
            // avoid a sliver step just before a break
            if (limit - current_time - dt < 1e-3 * dt)
              dt = limit - current_time;
          }
        const StepStatistics s = step(dt);
        if (!s.converged)
          {
            dt *= tp.shrink;
            if (dt < tp.min_step)
              throw std::runtime_error(
                "FEM: the time step fell below the minimum (" +
                std::to_string(tp.min_step) +
                " s) at t = " + std::to_string(current_time) + " s; the " +
                parameters.solver.transient_method +
                " iteration does not converge (last change " +
                std::to_string(s.last_change) + " m)");
            continue;
          }
        if (after_step)
          after_step(dt);
        // Every rank stops at the same step (the signal may reach them at
        // different times).
        if (Utilities::MPI::max(int(interrupt_requested()), comm) > 0)
          throw Interrupted(
            "in the FEM at t = " + std::to_string(current_time) + " s, step " +
            std::to_string(n_steps));
        if (steady)
          {
            // steady when the largest pseudo-step no longer moves psi
            const bool at_max = dt >= tp.max_step * (1 - 1e-12);
            // (never below what the Picard tolerance can resolve)
            const double tol =
              std::max(tp.steady_tol, 2 * parameters.solver.tolerance);
            quiet_steps = at_max && s.step_change < tol ? quiet_steps + 1 : 0;
            if (quiet_steps >= 1 && n_steps >= 2)
              break;
            if (n_steps > 100000)
              throw std::runtime_error("FEM: no steady state reached");
          }
        else if (tp.output_every == 0 ||
                 current_time >= next_output * (1 - 1e-12))
          {
            output();
            while (tp.output_every > 0 &&
                   next_output <= current_time * (1 + 1e-12))
              next_output += tp.output_every;
          }
        if (s.nonlinear_iterations <= tp.easy_iters)
          dt = std::min(dt * tp.growth, tp.max_step);
        else if (s.nonlinear_iterations >
                 0.7 * parameters.solver.max_iterations)
          dt = std::max(dt * 0.7, tp.min_step);
      }
    if (steady || tp.output_every > 0)
      output();
  }

  template <int dim>
  bool
  RichardsProblem<dim>::evaluate(const Point<dim> &p,
                                 double           &psi_value,
                                 Tensor<1, dim>   &grad_h) const
  {
    double data[dim + 2] = {};
    try
      {
        const auto all =
          GridTools::find_all_active_cells_around_point(mapping,
                                                        dof_handler,
                                                        p,
                                                        1e-10);
        for (const auto &found : all)
          {
            const auto &cell = found.first;
            if (cell.state() != IteratorState::valid ||
                !cell->is_locally_owned())
              continue;
            const Quadrature<dim> q(
              GeometryInfo<dim>::project_to_unit_cell(found.second));
            FEValues<dim> fv(mapping, fe, q, update_values | update_gradients);
            fv.reinit(cell);
            std::vector<double>         v(1);
            std::vector<Tensor<1, dim>> g(1);
            fv.get_function_values(psi, v);
            fv.get_function_gradients(psi, g);
            data[0] = 1;
            data[1] = v[0];
            for (unsigned int d = 0; d < dim; ++d)
              data[2 + d] = g[0][d] + (d == dim - 1 ? 1.0 : 0.0);
            break;
          }
      }
    catch (...)
      {}
    double sum[dim + 2];
    MPI_Allreduce(data, sum, dim + 2, MPI_DOUBLE, MPI_SUM, comm);
    if (sum[0] < 0.5)
      return false;
    psi_value = sum[1] / sum[0];
    for (unsigned int d = 0; d < dim; ++d)
      grad_h[d] = sum[2 + d] / sum[0];
    return true;
  }

  // The members defined in this file, for the two dimensions.
  template StepStatistics
  RichardsProblem<2>::step(double);
  template StepStatistics
  RichardsProblem<3>::step(double);
  template void
  RichardsProblem<2>::record_boundary_inflow();
  template void
  RichardsProblem<3>::record_boundary_inflow();
  template void
  RichardsProblem<2>::run(const std::function<void()> &);
  template void
  RichardsProblem<3>::run(const std::function<void()> &);
  template bool
  RichardsProblem<2>::evaluate(const Point<2> &,
                               double &,
                               Tensor<1, 2> &) const;
  template bool
  RichardsProblem<3>::evaluate(const Point<3> &,
                               double &,
                               Tensor<1, 3> &) const;
} // namespace seepfail::fem
