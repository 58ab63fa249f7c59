/**
 * @file kernel.h
 * @brief The cubic B-spline smoothing kernel (P3 eq. 2.1.8).
 */
#ifndef SEEPFAIL_SPH_KERNEL_H
#define SEEPFAIL_SPH_KERNEL_H

#include <cmath>

namespace seepfail::sph
{
  /**
   * @brief Cubic B-spline kernel with support 2h (P3 eq. 2.1.8,
   *        Monaghan & Lattanzio 1985):
   * \f$ W(r,h) = \alpha_d \{ 2/3 - S^2 + S^3/2,\ 0\le S<1;\
   *     (2-S)^3/6,\ 1\le S\le 2;\ 0 \} \f$, \f$ S = r/h \f$,
   * \f$ \alpha_d = 1/h,\ 15/(7\pi h^2),\ 3/(2\pi h^3) \f$ in 1, 2, 3 D.
   *
   * Units: r and h in m, W in m^-dim, dW/dr in m^-(dim+1).
   */
  template <int dim>
  class CubicSplineKernel
  {
  public:
    /** @brief Dimensionless normalisation constant \f$ \alpha_d h^d \f$. */
    static constexpr double
    normalisation()
    {
      return dim == 1   ? 1.0
             : dim == 2 ? 15.0 / (7.0 * M_PI)
                        : 3.0 / (2.0 * M_PI);
    }

    /** @brief \f$ \alpha_d \f$ for 1/h = @p inv_h [m^-dim]. */
    static double
    alpha(const double inv_h)
    {
      double a = normalisation();
      for (int d = 0; d < dim; ++d)
        a *= inv_h;
      return a;
    }

    /** @brief Kernel support radius [m] for smoothing length @p h. */
    static constexpr double
    support(const double h)
    {
      return 2.0 * h;
    }

    /** @brief Shape function of S = r/h without \f$ \alpha_d \f$. */
    static double
    shape(const double s)
    {
      if (s < 1.0)
        return 2.0 / 3.0 - s * s + 0.5 * s * s * s;
      if (s < 2.0)
        {
          const double t = 2.0 - s;
          return t * t * t / 6.0;
        }
      return 0.0;
    }

    /** @brief d(shape)/dS without \f$ \alpha_d \f$. */
    static double
    shape_derivative(const double s)
    {
      if (s < 1.0)
        return -2.0 * s + 1.5 * s * s;
      if (s < 2.0)
        {
          const double t = 2.0 - s;
          return -0.5 * t * t;
        }
      return 0.0;
    }

    /** @brief shape(S) and d(shape)/dS together (one branch), S < 2.
     *  Multiplies by 1/6 where shape() divides (a division less per pair
     *  in the soil run's pair search, -0.7 ms of the soil block's 35 ms
     *  step in `seepfail bench sph`; W differs in the last bit). */
    static void
    shape_and_derivative(const double s, double &w, double &dw)
    {
      if (s < 1.0)
        {
          w  = 2.0 / 3.0 - s * s + 0.5 * s * s * s;
          dw = -2.0 * s + 1.5 * s * s;
        }
      else
        {
          const double t = 2.0 - s;
          w              = t * t * t * (1.0 / 6.0);
          dw             = -0.5 * t * t;
        }
    }

    /** @brief W(r, h) [m^-dim]. */
    static double
    value(const double r, const double h)
    {
      const double inv_h = 1.0 / h;
      return alpha(inv_h) * shape(r * inv_h);
    }

    /** @brief dW/dr (r, h) [m^-(dim+1)]; \f$ \nabla_i W_{ij} = (dW/dr)\,
     *         \mathbf{r}_{ij}/r \f$. */
    static double
    derivative(const double r, const double h)
    {
      const double inv_h = 1.0 / h;
      return alpha(inv_h) * inv_h * shape_derivative(r * inv_h);
    }
  };
} // namespace seepfail::sph

#endif
