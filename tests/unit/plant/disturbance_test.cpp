#include "plant/disturbance.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc::plant {
namespace {

TEST(Disturbance, MatchesSection4AtTimeZeroForUav1) {
  const Vec6 w = Disturbance(Disturbance::Params{}, 1).at(0.0);
  EXPECT_NEAR(w(0), 0.3, 1e-15);                                // 0.6 sin(pi/6)
  EXPECT_NEAR(w(1), 0.8 * 0.5877852522924731, 1e-15);           // 0.8 sin(pi/5)
  EXPECT_NEAR(w(2), 0.9 * 0.7071067811865476, 1e-15);           // 0.9 sin(pi/4)
  EXPECT_NEAR(w(3), -0.05, 1e-15);                              // 0.1 sin(-pi/6)
  EXPECT_NEAR(w(4), -0.08 * 0.5877852522924731, 1e-15);
  EXPECT_NEAR(w(5), -0.06 * 0.7071067811865476, 1e-15);
}

TEST(Disturbance, StepSamplesEqualDirectEvaluation) {
  const Disturbance d(Disturbance::Params{}, 5);
  const double h = 1e-3;
  const auto st = d.stepper(h);
  for (double t : {0.0, 1.234, 99.999, 250.0}) {
    const auto s = d.over_step(t, st);
    EXPECT_LT((s.start - d.at(t)).norm(), 1e-15);
    EXPECT_LT((s.mid - d.at(t + 0.5 * h)).norm(), 1e-14);
    EXPECT_LT((s.end - d.at(t + h)).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace hfc::plant
