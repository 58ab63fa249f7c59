/**
 * @file drag.h
 * @brief Soil-fluid drag of mixture theory (P3 2.5.1-2.5.2) integrated
 *        exactly over a time step (exponential relaxation), so that the
 *        stiff drag of low permeabilities needs no time-step limit and does
 *        not over-damp.
 */
#ifndef SEEPFAIL_SPH_DRAG_H
#define SEEPFAIL_SPH_DRAG_H

#include <Eigen/Core>

#include <cmath>

namespace seepfail::sph
{
  /** @brief Standard gravity [m/s^2]. */
  inline constexpr double standard_gravity = 9.80665;

  /**
   * @brief Drag coefficient per unit mixture volume [kg/(m^3 s)] of the
   *        seed's interaction force
   *        \f$ \mathbf f^{sf} = n^2 \rho_f g / k\, (\mathbf v^s - \mathbf
   *        v^f) \f$ (P3 2.5.1).
   * @param porosity  n [-]
   * @param rho_fluid fluid density [kg/m^3]
   * @param k         permeability (hydraulic conductivity) [m/s]
   */
  inline double
  drag_coefficient(const double porosity,
                   const double rho_fluid,
                   const double k)
  {
    return porosity * porosity * rho_fluid * standard_gravity / k;
  }

  /**
   * @brief Exact integration of the two-phase drag exchange over one step.
   *
   * Per unit mixture volume the solid (partial density
   * \f$ \bar\rho_s = (1-n)\rho_s \f$) and the fluid
   * (\f$ \bar\rho_f = n \rho_f \f$) obey
   * \f$ \bar\rho_s \dot{\mathbf v}_s = \bar\rho_s \mathbf a_s - \beta
   *     (\mathbf v_s - \mathbf v_f) \f$,
   * \f$ \bar\rho_f \dot{\mathbf v}_f = \bar\rho_f \mathbf a_f + \beta
   *     (\mathbf v_s - \mathbf v_f) \f$ (P3 2.5.1-2.5.2: equal and
   * opposite), where \f$ \mathbf a \f$ are all other accelerations (stress
   * or pressure gradient, gravity), frozen over the step.  The momentum
   * of the pair, \f$ \bar\rho_s \mathbf v_s + \bar\rho_f \mathbf v_f \f$,
   * changes only by the external forces; the slip
   * \f$ \mathbf w = \mathbf v_s - \mathbf v_f \f$ relaxes exactly:
   * \f$ \mathbf w(\Delta t) = \mathbf w_\infty + (\mathbf w_0 - \mathbf
   * w_\infty) e^{-\lambda \Delta t} \f$, \f$ \lambda = \beta (1/\bar\rho_s
   * + 1/\bar\rho_f) \f$, \f$ \mathbf w_\infty = (\mathbf a_s - \mathbf
   * a_f)/\lambda \f$.  For \f$ \lambda \Delta t \gg 1 \f$ the slip is the
   * steady Darcy slip (no over-damping, no stability limit); for
   * \f$ \lambda \Delta t \ll 1 \f$ it is the explicit update.
   *
   * @param rho_s_bar, rho_f_bar partial densities [kg/m^3]
   * @param beta     drag coefficient [kg/(m^3 s)], drag_coefficient()
   * @param v_s, v_f velocities at the start of the step [m/s] (updated)
   * @param a_s, a_f non-drag accelerations over the step [m/s^2]
   * @param dt       step [s]
   */
  template <int dim>
  void
  relax_drag_exactly(const double                         rho_s_bar,
                     const double                         rho_f_bar,
                     const double                         beta,
                     Eigen::Matrix<double, dim, 1>       &v_s,
                     Eigen::Matrix<double, dim, 1>       &v_f,
                     const Eigen::Matrix<double, dim, 1> &a_s,
                     const Eigen::Matrix<double, dim, 1> &a_f,
                     const double                         dt)
  {
    using V             = Eigen::Matrix<double, dim, 1>;
    const double total  = rho_s_bar + rho_f_bar;
    const double lambda = beta * (1.0 / rho_s_bar + 1.0 / rho_f_bar);
    const V      momentum =
      rho_s_bar * (v_s + dt * a_s) + rho_f_bar * (v_f + dt * a_f);
    const V      w0    = v_s - v_f;
    const V      w_inf = (a_s - a_f) / lambda;
    const double x     = lambda * dt;
    const double decay = std::exp(-x);
    // Slip at the end of the step; the mixture velocity gets the external
    // impulse, the slip the exact relaxation.
    const V w_end = w_inf + (w0 - w_inf) * decay;
    v_s           = (momentum + rho_f_bar * w_end) / total;
    v_f           = (momentum - rho_s_bar * w_end) / total;
  }
} // namespace seepfail::sph

#endif
