#include "agents/introduction_function.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

TEST(IntroductionFunction, MatchesEq40AtHandPoints) {
  const IntroductionFunction f{4.0, 2.0};
  EXPECT_DOUBLE_EQ(f(2.0), 0.5);
  // exp(-gamma_1 (t - gamma_2)) = 1/3 at t = 2 + ln(3)/4: f = 1 - (1/3)/(4/3) = 0.75.
  EXPECT_NEAR(f(2.0 + std::log(3.0) / 4.0), 0.75, 1e-15);
  // t = 0: 1 - e^8 / (1 + e^8).
  EXPECT_NEAR(f(0.0), 1.0 - std::exp(8.0) / (1.0 + std::exp(8.0)), 1e-15);
  EXPECT_DOUBLE_EQ(f(100.0), 1.0);
  EXPECT_NEAR(f(12.0), 1.0 - std::exp(-40.0) / (1.0 + std::exp(-40.0)), 1e-16);
}

TEST(IntroductionFunction, IsMonotoneAndNeverOverflows) {
  const IntroductionFunction f{4.0, 2.0};
  double prev = -1.0;
  for (double t = -500.0; t < 20.0; t += 0.25) {
    const double v = f(t);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, prev);
    prev = v;
  }
}

}  // namespace
}  // namespace hfc::agents
