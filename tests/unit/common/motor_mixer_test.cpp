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

TEST(MotorMixer, Eq2RoundTripsMotorForces) {
  // Given motor forces, When split into (T, tau) by Eq (2) and back, Then they are unchanged.
  for (const Vec4& u : {Vec4(1, 2, 3, 4), Vec4(5.1, 4.9, 5.2, 4.8), Vec4(-1, 0, 7, 0.5)}) {
    const Wrench w = wrench_from_motors(u);
    EXPECT_NEAR(w.thrust, u.sum(), 1e-14);
    EXPECT_NEAR(w.tau(0), -u(1) + u(3), 1e-14);
    EXPECT_NEAR(w.tau(1), -u(0) + u(2), 1e-14);
    EXPECT_NEAR(w.tau(2), -u(0) + u(1) - u(2) + u(3), 1e-14);
    EXPECT_LT((motors_from_wrench(w.thrust, w.tau) - u).norm(), 1e-13);
  }
}

}  // namespace
}  // namespace hfc
