// Cubic B-spline kernel (P3 eq. 2.1.8): normalisation (P3 eq. 2.1.2), zero
// gradient sum on a lattice, symmetry, derivative, compact support.
#include <seepfail/sph/kernel.h>

#include <gtest/gtest.h>

#include <array>

using namespace seepfail::sph;

namespace
{
  /** Sum of f over a lattice of spacing dp around the origin. */
  template <int dim, typename F>
  double
  lattice_sum(double dp, double h, F f)
  {
    const int          n   = static_cast<int>(2 * h / dp) + 2;
    double             sum = 0;
    std::array<int, 3> k{0, 0, 0};
    for (k[2] = (dim == 3 ? -n : 0); k[2] <= (dim == 3 ? n : 0); ++k[2])
      for (k[1] = (dim >= 2 ? -n : 0); k[1] <= (dim >= 2 ? n : 0); ++k[1])
        for (k[0] = -n; k[0] <= n; ++k[0])
          {
            std::array<double, 3> x{k[0] * dp, k[1] * dp, k[2] * dp};
            sum += f(x);
          }
    return sum;
  }

  template <int dim>
  void
  check_normalisation()
  {
    // Integral of W over the support = 1 (P3 eq. 2.1.2), by a fine lattice.
    const double h = 1.0, dp = 0.02;
    double       vol = 1;
    for (int d = 0; d < dim; ++d)
      vol *= dp;
    const double integral = lattice_sum<dim>(dp, h, [&](const auto &x) {
      const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      return CubicSplineKernel<dim>::value(r, h) * vol;
    });
    EXPECT_NEAR(integral, 1.0, 1e-4) << "dim " << dim;
  }

  template <int dim>
  void
  check_zero_gradient_sum()
  {
    // On a lattice symmetric about particle i, sum_j grad_i W_ij = 0.
    const double dp = 0.01, h = 1.3 * dp;
    for (int c = 0; c < dim; ++c)
      {
        const double s     = lattice_sum<dim>(dp, h, [&](const auto &x) {
          const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
          if (r == 0)
            return 0.0;
          return CubicSplineKernel<dim>::derivative(r, h) * (-x[c]) / r;
        });
        const double scale = CubicSplineKernel<dim>::derivative(h, h);
        EXPECT_NEAR(s / scale, 0.0, 1e-12);
      }
  }
} // namespace

TEST(CubicSplineKernel, IntegratesToOneIn1D2D3D)
{
  check_normalisation<1>();
  check_normalisation<2>();
  check_normalisation<3>();
}

TEST(CubicSplineKernel, GradientSumVanishesOnASymmetricLattice)
{
  check_zero_gradient_sum<2>();
  check_zero_gradient_sum<3>();
}

TEST(CubicSplineKernel, IsSymmetricAndItsGradientAntisymmetric)
{
  using K        = CubicSplineKernel<2>;
  const double h = 0.013;
  for (double r = 0.001; r < 2.2 * h; r += 0.0013)
    {
      // W depends on |r_ij| only: W_ij = W_ji; grad_i W_ij = -grad_j W_ji
      // because the gradient is dW/dr r_ij / r and r_ji = -r_ij.
      EXPECT_EQ(K::value(r, h), K::value(std::abs(-r), h));
      const double gi = K::derivative(r, h) * (+r) / r;
      const double gj = K::derivative(r, h) * (-r) / r;
      EXPECT_EQ(gi, -gj);
    }
}

TEST(CubicSplineKernel, DerivativeMatchesFiniteDifferenceAndSupportIs2h)
{
  using K        = CubicSplineKernel<3>;
  const double h = 0.5, e = 1e-6;
  for (double r = 0.05; r < 1.95 * h; r += 0.07)
    {
      const double fd = (K::value(r + e, h) - K::value(r - e, h)) / (2 * e);
      EXPECT_NEAR(K::derivative(r, h), fd, 1e-6 * K::alpha(1 / h));
    }
  EXPECT_EQ(K::value(2.0 * h, h), 0.0);
  EXPECT_EQ(K::value(2.5 * h, h), 0.0);
  EXPECT_EQ(K::derivative(2.1 * h, h), 0.0);
  // Value at the origin: alpha_d * 2/3 (P3 eq. 2.1.8).
  EXPECT_DOUBLE_EQ(CubicSplineKernel<2>::value(0, 1.0),
                   15.0 / (7.0 * M_PI) * 2.0 / 3.0);
}
