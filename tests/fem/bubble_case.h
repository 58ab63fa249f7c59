/**
 * @file bubble_case.h
 * @brief The FEM holding-test case with the bubble field
 *        (apps/cases/fem_holding_bubbles_L-2.prm) for the bubble tests.
 */
#ifndef SEEPFAIL_TESTS_FEM_BUBBLE_CASE_H
#define SEEPFAIL_TESTS_FEM_BUBBLE_CASE_H

#include <seepfail/fem/air_bubble_parameters.h>
#include <seepfail/fem/bubble_field.h>
#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_output.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace seepfail::fem::test_support
{

  inline const std::filesystem::path holding_case =
    std::filesystem::path(SEEPFAIL_SOURCE_DIR) / "apps" / "cases" /
    "fem_holding_bubbles_L-2.prm";

  /** The case's FEM and bubble entries. */
  struct BubbleCase
  {
    SeepageParameters   fem;
    AirBubbleParameters bubbles;
    BubbleFieldSettings settings;
  };

  inline BubbleCase
  read_holding_case()
  {
    dealii::ParameterHandler prm;
    SeepageParameters::declare_parameters(prm);
    declare_air_bubble_parameters(prm);
    prm.declare_entry("Analysis", "fem", dealii::Patterns::Anything());
    prm.declare_entry("Title", "", dealii::Patterns::Anything());
    prm.parse_input(holding_case.string(), "", true);
    BubbleCase c;
    c.fem.parse_parameters(prm, holding_case.parent_path());
    c.fem.validate();
    c.bubbles                = parse_air_bubble_parameters(prm);
    c.settings               = parse_bubble_field_settings(prm);
    c.fem.post.vtu           = false;
    c.fem.post.phreatic_line = false;
    return c;
  }

  /** What a run reports at every output time. */
  struct BubbleRun
  {
    std::vector<BubbleSquareState> square;
    std::vector<double>            time;
    std::array<double, 3>          gas{};
    double                         max_air = 0;
    /** From BubbleField::gas_by_cell at the end: sum of a |K| over the
     *  cells whose centre lies in the D x D square, the largest and
     *  smallest Young-Laplace excess of a cell with gas [Pa]. */
    double square_air_from_cells = 0;
    double max_excess = 0, min_excess = 0;
    /** conductivity_factor / (2 S_w^3) - 1 over the cells, after
     *  set_base_conductivity_factor(2 everywhere). */
    double base_factor_error = 0;
  };

  inline BubbleRun
  run_bubble_case(const BubbleCase &c, MPI_Comm comm, const std::string &name)
  {
    RichardsProblem<2> problem(c.fem, comm);
    problem.setup();
    const bool writer = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const auto dir    = std::filesystem::current_path() /
                     ("fem_test_bubbles_" + name + "_" +
                      std::to_string(dealii::Utilities::MPI::this_mpi_process(
                        MPI_COMM_WORLD)));
    std::filesystem::create_directories(dir);
    seepfail::RunDirectory run(dir, name, "test", writer);
    SeepageOutput<2>       output(problem, run);
    BubbleField<2>         field(problem, c.bubbles, c.settings, run, output);
    BubbleRun              r;
    problem.run([&] {
      field.write();
      r.square.push_back(field.square());
      r.time.push_back(problem.time());
    });
    r.gas     = field.gas_balance();
    r.max_air = field.max_air_content();
    std::vector<double> a, excess;
    field.gas_by_cell(a, excess);
    const auto  &post = c.fem.post;
    const double D = post.penetration, x1 = post.pile_x + post.prism_side * D;
    r.min_excess = std::numeric_limits<double>::infinity();
    for (const auto &cell : problem.get_dof_handler().active_cell_iterators())
      {
        const auto k = cell->active_cell_index();
        const auto p = cell->center();
        if (p[0] >= std::min(post.pile_x, x1) &&
            p[0] <= std::max(post.pile_x, x1) && p[1] <= post.ground_level &&
            p[1] >= post.ground_level - D)
          r.square_air_from_cells += a[k] * cell->measure();
        if (a[k] > 0)
          {
            r.max_excess = std::max(r.max_excess, excess[k]);
            r.min_excess = std::min(r.min_excess, excess[k]);
          }
      }
    // The S_w^3 of the last advance, then the same on a base factor of 2.
    const auto sw3 = problem.conductivity_factor;
    field.set_base_conductivity_factor(std::vector<double>(sw3.size(), 2.0));
    for (std::size_t k = 0; k < sw3.size(); ++k)
      r.base_factor_error =
        std::max(r.base_factor_error,
                 std::abs(problem.conductivity_factor[k] / (2 * sw3[k]) - 1));
    return r;
  }
} // namespace seepfail::fem::test_support

#endif
