#include "common/input_gain.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(InputGain, PositionGainAtLevelAttitudeIsVerticalOverMass) {
  const Vec3 g = position_input_gain(Vec3::Zero(), 2.0);
  EXPECT_NEAR(g(0), 0.0, 1e-16);
  EXPECT_NEAR(g(1), 0.0, 1e-16);
  EXPECT_NEAR(g(2), 0.5, 1e-16);
}

TEST(InputGain, PositionGainMatchesEq3ByHand) {
  // roll 0.1, pitch 0.2, yaw 0.3, m = 2.
  const double cf = std::cos(0.1), sf = std::sin(0.1), ct = std::cos(0.2), st = std::sin(0.2);
  const double cp = std::cos(0.3), sp = std::sin(0.3);
  const Vec3 g = position_input_gain(Vec3(0.1, 0.2, 0.3), 2.0);
  EXPECT_NEAR(g(0), (cf * st * cp + sf * sp) / 2.0, 1e-16);
  EXPECT_NEAR(g(1), (cf * st * sp - sf * cp) / 2.0, 1e-16);
  EXPECT_NEAR(g(2), cf * ct / 2.0, 1e-16);
}

TEST(InputGain, AttitudeGainIsDiagRoverJandVoverJz) {
  AirframeParams p;  // UAV 1 of Table 2
  const Vec3 g = attitude_input_gain(p);
  EXPECT_NEAR(g(0), 0.29 / 1.25, 1e-15);
  EXPECT_NEAR(g(1), 0.29 / 1.24, 1e-15);
  EXPECT_NEAR(g(2), 0.051 / 2.50, 1e-15);
}

TEST(InputGain, RateMatchesFiniteDifferenceOfTheTurningThrust) {
  AirframeParams p;
  const Vec3 angles(0.05, -0.08, 0.4), rates(0.3, -0.2, 0.1);
  const double T = 21.0, h = 1e-6;
  const AppliedInput u = applied_input_with_rate(p, angles, rates, T, Vec3(0.1, 0.2, 0.3));
  const Vec6 plus = applied_input(p, Vec3(angles + h * rates), T, Vec3(0.1, 0.2, 0.3));
  const Vec6 minus = applied_input(p, Vec3(angles - h * rates), T, Vec3(0.1, 0.2, 0.3));
  EXPECT_LT((u.rate - (plus - minus) / (2 * h)).norm(), 1e-7);
  EXPECT_LT((u.value - applied_input(p, angles, T, Vec3(0.1, 0.2, 0.3))).norm(), 1e-14);
  EXPECT_EQ(u.rate.tail<3>(), Vec3::Zero());
}

}  // namespace
}  // namespace hfc
