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

TEST(InputGain, PositionGainMatchesEq3AtExactAngles) {
  // Eq (3), m = 2: g_p = [cf st cp + sf sp, cf st sp - sf cp, cf ct] / m.
  // Roll pi/6, pitch 0, yaw pi/2: [0 + 1/2 * 1, 0 - 1/2 * 0, sqrt(3)/2] / 2 = [0.25, 0, sqrt(3)/4].
  const Vec3 rolled = position_input_gain(Vec3(M_PI / 6, 0.0, M_PI / 2), 2.0);
  EXPECT_NEAR(rolled(0), 0.25, 1e-15);
  EXPECT_NEAR(rolled(1), 0.0, 1e-15);
  EXPECT_NEAR(rolled(2), std::sqrt(3.0) / 4.0, 1e-15);
  // Roll 0, pitch pi/6, yaw pi/2: [1/2 * 0 + 0, 1/2 * 1 - 0, sqrt(3)/2] / 2 = [0, 0.25, sqrt(3)/4].
  const Vec3 pitched = position_input_gain(Vec3(0.0, M_PI / 6, M_PI / 2), 2.0);
  EXPECT_NEAR(pitched(0), 0.0, 1e-15);
  EXPECT_NEAR(pitched(1), 0.25, 1e-15);
  EXPECT_NEAR(pitched(2), std::sqrt(3.0) / 4.0, 1e-15);
}

TEST(InputGain, PositionGainMatchesEq3ByHandAtAGeneralAttitude) {
  // Roll 0.1, pitch 0.2, yaw 0.3, m = 2; the values were evaluated once with Python's math module:
  //   (cos .1 sin .2 cos .3 + sin .1 sin .3) / 2 =  0.10917533157316721
  //   (cos .1 sin .2 sin .3 - sin .1 cos .3) / 2 = -0.018478506762312538
  //   (cos .1 cos .2) / 2                         =  0.487585163600908
  const Vec3 g = position_input_gain(Vec3(0.1, 0.2, 0.3), 2.0);
  EXPECT_NEAR(g(0), 0.10917533157316721, 1e-16);
  EXPECT_NEAR(g(1), -0.018478506762312538, 1e-16);
  EXPECT_NEAR(g(2), 0.487585163600908, 1e-16);
}

TEST(InputGain, AppliedInputAndItsRateMatchHandValues) {
  // Given UAV 1 of Table 2 (m = 2.08) with T = 20.8 N (T/m = 10) and tau = (0.5, -1, 2),
  AirframeParams p;
  const Vec3 tau(0.5, -1.0, 2.0);
  // When level and turning at rates (p, q, r) = (0.3, -0.2, 0.1), Then
  //   value = [0, 0, 10, 0.29/1.25 * 0.5, 0.29/1.24 * (-1), 0.051/2.5 * 2] = [0, 0, 10, 0.116, -0.29/1.24, 0.0408]
  //   rate  = (T/m) (d g_p m / d roll p + ... ) = 10 ([0, -1, 0] 0.3 + [1, 0, 0] (-0.2) + [0, 0, 0] 0.1)
  //         = [-2, -3, 0] (position part; the attitude part is constant).
  const AppliedInput level = applied_input_with_rate(p, Vec3::Zero(), Vec3(0.3, -0.2, 0.1), 20.8, tau);
  Vec6 value, rate;
  value << 0.0, 0.0, 10.0, 0.116, -0.29 / 1.24, 0.0408;
  rate << -2.0, -3.0, 0.0, 0.0, 0.0, 0.0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(level.value(i), value(i), 1e-14) << "value " << i;
    EXPECT_NEAR(level.rate(i), rate(i), 1e-14) << "rate " << i;
  }
  // When pitched by pi/6 and turning in yaw only at r = 0.1, Then d g_p m / d yaw = [-cf st sp + sf cp,
  // cf st cp + sf sp, 0] = [0, 1/2, 0] and rate = 10 * 0.1 * [0, 0.5, 0] = [0, 0.5, 0];
  // value = 10 [sin(pi/6), 0, cos(pi/6)] = [5, 0, 5 sqrt(3)].
  const AppliedInput pitched = applied_input_with_rate(p, Vec3(0.0, M_PI / 6, 0.0), Vec3(0.0, 0.0, 0.1), 20.8, tau);
  EXPECT_NEAR(pitched.value(0), 5.0, 1e-14);
  EXPECT_NEAR(pitched.value(1), 0.0, 1e-14);
  EXPECT_NEAR(pitched.value(2), 5.0 * std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(pitched.rate(0), 0.0, 1e-15);
  EXPECT_NEAR(pitched.rate(1), 0.5, 1e-15);
  EXPECT_NEAR(pitched.rate(2), 0.0, 1e-15);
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
