#include "common/motor_mixer.hpp"

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(MotorMixer, InverseOfEq2MatchesHandValues) {
  // T = 20, tau = (0.1, -0.2, 0.05): u1 + u3 = 9.975, u2 + u4 = 10.025.
  const Vec4 u = motors_from_wrench(20.0, Vec3(0.1, -0.2, 0.05));
  EXPECT_NEAR(u(0), 5.0875, 1e-14);
  EXPECT_NEAR(u(1), 4.9625, 1e-14);
  EXPECT_NEAR(u(2), 4.8875, 1e-14);
  EXPECT_NEAR(u(3), 5.0625, 1e-14);
}

TEST(MotorMixer, HoverSplitsMgEquallyOverTheFourMotors) {
  // Given UAV 1 of Table 2 at hover, T = m g = 2.08 * 9.81 = 20.4048 N and tau = 0,
  // Then each motor carries 20.4048 / 4 = 5.1012 N, and Eq (2) gives back T = 20.4048, tau = 0.
  const Vec4 u = motors_from_wrench(20.4048, Vec3::Zero());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u(i), 5.1012, 1e-14) << "u" << i + 1;
  const Wrench w = wrench_from_motors(Vec4::Constant(5.1012));
  EXPECT_NEAR(w.thrust, 20.4048, 1e-14);
  EXPECT_EQ(w.tau, Vec3::Zero());
}

TEST(MotorMixer, Eq2MatchesHandValuesOnAsymmetricMotorForces) {
  // Eq (2): T = u1 + u2 + u3 + u4, tau_1 = -u2 + u4, tau_2 = -u1 + u3, tau_3 = -u1 + u2 - u3 + u4.
  struct Case {
    Vec4 u;
    double thrust;
    Vec3 tau;
  };
  const Case cases[] = {
      // 1 + 2 + 3 + 4 = 10;  -2 + 4 = 2;  -1 + 3 = 2;  -1 + 2 - 3 + 4 = 2
      {Vec4(1, 2, 3, 4), 10.0, Vec3(2.0, 2.0, 2.0)},
      // 5.1 + 4.9 + 5.2 + 4.8 = 20;  -4.9 + 4.8 = -0.1;  -5.1 + 5.2 = 0.1;  -5.1 + 4.9 - 5.2 + 4.8 = -0.6
      {Vec4(5.1, 4.9, 5.2, 4.8), 20.0, Vec3(-0.1, 0.1, -0.6)},
      // -1 + 0 + 7 + 0.5 = 6.5;  -0 + 0.5 = 0.5;  1 + 7 = 8;  1 + 0 - 7 + 0.5 = -5.5
      {Vec4(-1, 0, 7, 0.5), 6.5, Vec3(0.5, 8.0, -5.5)},
  };
  for (const Case& c : cases) {
    // When split into (T, tau) by Eq (2), Then the hand values come out,
    const Wrench w = wrench_from_motors(c.u);
    EXPECT_NEAR(w.thrust, c.thrust, 1e-14);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w.tau(i), c.tau(i), 1e-14) << "tau_" << i + 1 << " of " << c.u.transpose();
    // and the inverse of Eq (2) recovers the motor forces from the hand-written wrench.
    const Vec4 back = motors_from_wrench(c.thrust, c.tau);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(back(i), c.u(i), 1e-14) << "u" << i + 1 << " of " << c.u.transpose();
  }
}

}  // namespace
}  // namespace hfc
