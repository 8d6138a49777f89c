#pragma once
// Observation introduction function of Fei, Sun & Shi, Eq (40):
//   f_bar(t) = 1 - exp(-gamma_1 (t - gamma_2)) / (1 + exp(-gamma_1 (t - gamma_2)))
//            = 1 / (1 + exp(-gamma_1 (t - gamma_2)))
// It blends the observer's estimate into Eqs (41)-(42): f_bar(gamma_2) = 1/2 and f_bar -> 1.
// The second form is evaluated: it never overflows to inf/inf.
#include <cmath>

namespace hfc::agents {

struct IntroductionFunction {
  double gamma1 = 4.0;  ///< [1/s], > 0
  double gamma2 = 2.0;  ///< [s], > 0

  double operator()(double t) const { return 1.0 / (1.0 + std::exp(-gamma1 * (t - gamma2))); }
};

}  // namespace hfc::agents
