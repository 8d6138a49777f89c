#pragma once
// Observation introduction function of Fei, Sun & Shi, Eq (40):
//   f_bar(t) = 1 - exp(-gamma_1 (t - gamma_2)) / (1 + exp(-gamma_1 (t - gamma_2)))
//            = 1 / (1 + exp(-gamma_1 (t - gamma_2)))
// It blends the observer's estimate into Eqs (41)-(42): f_bar(gamma_2) = 1/2 and f_bar -> 1.
// The second form is evaluated: it never overflows to inf/inf.  Past gamma_1 (t - gamma_2) = 40 it is
// exactly 1.0 in double precision and is returned without evaluating exp.
#include <cmath>

namespace hfc::agents {

struct IntroductionFunction {
  double gamma1 = 4.0;  ///< [1/s], > 0
  double gamma2 = 2.0;  ///< [s], > 0

  double operator()(double t) const {
    const double z = gamma1 * (t - gamma2);
    if (z > 40.0) return 1.0;  // exp(-40) < 2^-53: the value is exactly 1 in double precision
    return 1.0 / (1.0 + std::exp(-z));
  }
};

}  // namespace hfc::agents
