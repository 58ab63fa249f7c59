// van Genuchten-Mualem relative conductivity and its slope at a cell's
// quadrature points at once, vectorised.
//
// k_r is the assembly's one transcendental-heavy term (box3d, 105 456 cells:
// about a quarter of the Newton run in exp, log, log1p and expm1, 843 648
// evaluations per assembly).  The loop below is written without branches and
// marked `omp simd`, and the four functions are declared with SIMD clones,
// so that GCC calls glibc's vector math library (libmvec, glibc >= 2.35 for
// log1p and expm1; the same declarations glibc's <bits/math-vector.h> makes
// under -ffast-math) for 2, 4 or 8 heads per call, with the ordinary IEEE
// semantics otherwise kept.  This file is compiled with -fopenmp-simd,
// -fno-math-errno and -fno-trapping-math (fem/CMakeLists.txt), and with
// -march=native under SEEPFAIL_NATIVE.
#include <seepfail/fem/hydraulic_models.h>

#include <cmath>

extern "C" {
#pragma omp declare simd notinbranch
double
                         exp(double) noexcept;
#pragma omp declare simd notinbranch
double
                         log(double) noexcept;
#pragma omp declare simd notinbranch
double
                         log1p(double) noexcept;
#pragma omp declare simd notinbranch
double
expm1(double) noexcept;
}

namespace seepfail::fem
{
  void
  VanGenuchtenMualem::relative_conductivities(const double      *psi,
                                              double            *kr,
                                              double            *dkr,
                                              const unsigned int count) const
  {
    // With y = (alpha |psi|)^n (van Genuchten 1980, eqs. 3 and 8, m = 1 -
    // 1/n): S_e = (1 + y)^-m, S_e^{1/m} = 1/(1 + y), and
    //   E = (1 - S_e^{1/m})^m = (y/(1 + y))^m = exp(z),
    //   z = -m log1p(1/y)  (accurate for every y: the form m (log y -
    //   log1p y) cancels for dry soil, y >> 1),
    //   T = 1 - E = -expm1(z)  (accurate where E -> 1, dry),
    //   k_r = S_e^L T^2 = exp(-m L log1p y) T^2,
    //   dk_r/dpsi = k_r n m (-L y - 2 E / T) / (psi (1 + y))
    // (E itself rather than 1 - T, which loses the digits of E near
    // saturation: 1 - T was off by up to 100 % in dk_r at psi = -1e-8 m
    // for alpha = 3.3 1/m, n = 4.1; now within 1e-13 of a long-double
    // evaluation from psi = -1e-8 m to -10 m, tests/fem).  psi >= 0 is
    // saturated (k_r = 1, slope 0); below the floor k_r is the floor and
    // its slope 0.  Saturated heads are evaluated at |psi| = 1 m and the
    // result discarded, so that no lane takes the logarithm of zero.
    const double a_ = alpha, n_ = n, m_ = m, L_ = L;
    const double kr_floor = min_relative_conductivity;
#pragma omp simd
    for (unsigned int q = 0; q < count; ++q)
      {
        const double p     = psi[q];
        const bool   wet   = p >= 0;
        const double s     = wet ? 1.0 : -p; // |psi|
        const double log_y = n_ * log(a_ * s);
        const double y     = exp(log_y);
        const double z     = -m_ * log1p(1.0 / y);
        const double E     = exp(z);
        const double T     = -expm1(z);
        const double k     = exp(-m_ * L_ * log1p(y)) * T * T;
        const double d =
          k * n_ * m_ * (-L_ * y - 2.0 * E / T) / (-s * (1.0 + y));
        const bool above = k > kr_floor;
        kr[q]            = wet ? 1.0 : (above ? k : kr_floor);
        dkr[q]           = wet ? 0.0 : (above ? d : 0.0);
      }
  }

  void
  VanGenuchtenMualem::effective_saturations(const double      *psi,
                                            double            *se,
                                            double            *dse,
                                            const unsigned int count) const
  {
    // S_e = (1 + y)^-m = exp(-m log1p y), dS_e/dpsi = -m n S_e y / (psi (1
    // + y)) (van Genuchten 1980, eq. 3); psi >= 0 saturated.
    const double a_ = alpha, n_ = n, m_ = m;
#pragma omp simd
    for (unsigned int q = 0; q < count; ++q)
      {
        const double p   = psi[q];
        const bool   wet = p >= 0;
        const double s   = wet ? 1.0 : -p;
        const double y   = exp(n_ * log(a_ * s));
        const double S   = exp(-m_ * log1p(y));
        se[q]            = wet ? 1.0 : S;
        dse[q]           = wet ? 0.0 : m_ * n_ * S * y / (s * (1.0 + y));
      }
  }

  void
  VanGenuchtenMualem::effective_saturation_and_slope(double  psi,
                                                     double &se,
                                                     double &dse) const
  {
    effective_saturations(&psi, &se, &dse, 1);
  }

  void
  VanGenuchtenMualem::relative_conductivity_and_slope(double  psi,
                                                      double &kr,
                                                      double &dkr) const
  {
    relative_conductivities(&psi, &kr, &dkr, 1);
  }
} // namespace seepfail::fem
