// Manufactured solution for the steady nonlinear (unsaturated) Richards
// equation: psi = -1 - 0.5 sin(pi x) sin(pi z) on the unit square with van
// Genuchten-Mualem k_r (alpha = 1 1/m, n = 2); the source is
// f = -div(K k_r(psi) grad(psi + z)).  Q1 elements must converge with
// L2 order 2 (Ciarlet 1978, Thm 3.2.5 with the Aubin-Nitsche argument).
#include "fem_test_utils.h"

#include <seepfail/fem/hydraulic_models.h>
#include <seepfail/fem/richards_problem.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace seepfail::fem;

namespace
{
  double
  exact_psi(const dealii::Point<2> &p)
  {
    return -1 - 0.5 * std::sin(M_PI * p[0]) * std::sin(M_PI * p[1]);
  }

  double
  source(const dealii::Point<2> &p)
  {
    const VanGenuchtenMualem vg(1.0, 2.0);
    auto                     flux = [&](const dealii::Point<2> &x) {
      const double         psi = exact_psi(x);
      dealii::Tensor<1, 2> g;
      g[0] = -0.5 * M_PI * std::cos(M_PI * x[0]) * std::sin(M_PI * x[1]);
      g[1] = -0.5 * M_PI * std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]) + 1;
      return vg.relative_conductivity(psi) * g;
    };
    const double h   = 1e-5;
    double       div = 0;
    for (unsigned int d = 0; d < 2; ++d)
      {
        dealii::Point<2> a = p, b = p;
        a[d] += h;
        b[d] -= h;
        div += (flux(a)[d] - flux(b)[d]) / (2 * h);
      }
    return -div;
  }

  double
  l2_error(unsigned int n)
  {
    std::ostringstream s;
    s << R"(
      subsection Mesh
        set Subdivisions = )"
      << n << ", " << n << R"(
      end
      subsection Soil 1
        set Physical groups = domain
        set Saturated conductivity = 1
        set Alpha = 1
        set N = 2
        set Residual water content = 0.05
        set Porosity = 0.4
        set Specific storage = 0
      end
      subsection Boundary 1
        set Physical groups = left, right, bottom, top
        set Type = total head
      end
      subsection Time
        set Mode = steady
        set Initial time step = 1e10
        set Maximum time step = 1e10
        set Steady tolerance = 1e-11
        set Initial condition = uniform
        set Initial pressure head = -1.2
      end
      subsection Nonlinear solver
        set Tolerance = 1e-12
      end
      subsection Linear solver
        set Tolerance = 1e-14
      end
    )";
    const auto         p = test_support::parse_case(s.str());
    RichardsProblem<2> problem(p, MPI_COMM_SELF);
    problem.source_term   = source;
    problem.head_override = [](const dealii::Point<2> &x) {
      return exact_psi(x) + x[1];
    };
    problem.setup();
    problem.run([] {});
    dealii::Vector<float> cellwise(
      problem.get_dof_handler().get_triangulation().n_active_cells());
    const dealii::ScalarFunctionFromFunctionObject<2> exact(exact_psi);
    dealii::VectorTools::integrate_difference(problem.get_mapping(),
                                              problem.get_dof_handler(),
                                              problem.solution(),
                                              exact,
                                              cellwise,
                                              dealii::QGauss<2>(4),
                                              dealii::VectorTools::L2_norm);
    return dealii::VectorTools::compute_global_error(
      problem.get_dof_handler().get_triangulation(),
      cellwise,
      dealii::VectorTools::L2_norm);
  }
} // namespace

TEST(ManufacturedSolution, Q1ConvergesWithL2OrderTwo)
{
  std::vector<double> errors;
  for (unsigned int n : {8, 16, 32, 64})
    errors.push_back(l2_error(n));
  for (std::size_t k = 1; k < errors.size(); ++k)
    {
      const double order = std::log2(errors[k - 1] / errors[k]);
      std::cout << "MMS: h = 1/" << (8 << k) << ", L2 error " << errors[k]
                << ", order " << order << "\n";
      EXPECT_GT(order, 1.85);
      EXPECT_LT(order, 2.3);
    }
}
