#include "agents/attitude_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

TEST(AttitudeController, ComputesEqs34_36_42_43ByHand) {
  // delta_x = 0.05, delta_v_hat = 0.2 - 0.1 = 0.1, s_hat = 0.1 + 2 * 0.05 = 0.2,
  // u_a = 0.05 - 0.3 - 2 * 0.1 - 4 * 0.05 - 4 * 0.2 = -1.45,  tau = u_a / g_a.
  AttitudeController::Input in;
  in.x_a = Vec3(0.1, 0.0, 0.0);
  in.v_a = Vec3(0.2, 0.0, 0.0);
  in.x_a_ref = Vec3(0.05, 0.0, 0.0);
  in.zeta1 = Vec3(0.1, 0.0, 0.0);
  in.zeta2 = Vec3(0.05, 0.0, 0.0);
  in.w_hat_a = Vec3(0.3, 0.0, 0.0);
  in.g_a = Vec3(0.29 / 1.25, 0.29 / 1.24, 0.051 / 2.5);
  const auto out = AttitudeController(AttitudeController::Params{}).compute(in);
  EXPECT_NEAR(out.delta_x(0), 0.05, 1e-15);
  EXPECT_NEAR(out.delta_v_hat(0), 0.1, 1e-15);
  EXPECT_NEAR(out.s_hat(0), 0.2, 1e-15);
  EXPECT_NEAR(out.u_a(0), -1.45, 1e-15);
  EXPECT_NEAR(out.tau(0), -1.45 * 1.25 / 0.29, 1e-13);
  EXPECT_NEAR(out.tau(1), 0.0, 1e-15);
}

TEST(AttitudeController, WrapsTheYawErrorTheShortWay) {
  AttitudeController::Input in;
  in.x_a = Vec3(0.0, 0.0, 3.1);
  in.x_a_ref = Vec3(0.0, 0.0, -3.1);
  const auto out = AttitudeController(AttitudeController::Params{}).compute(in);
  EXPECT_NEAR(out.delta_x(2), 6.2 - 2 * M_PI, 1e-14);
}

}  // namespace
}  // namespace hfc::agents
