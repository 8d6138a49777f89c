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

TEST(AttitudeController, PinsEachGainWithDistinctValuesByHand) {
  // Given lambda_a = 1.3, c_a = 2.7, k_a = 0.45 (all distinct) and per-axis distinct errors
  //   delta_x = x_a - x_a^d = (0.1, -0.05, 0.3) - (0.05, 0.05, 0.2) = (0.05, -0.1, 0.1),
  //   delta_hat_v = v_a - zeta_1 = (0.2, 0.1, -0.1) - (0.1, -0.1, 0.05) = (0.1, 0.2, -0.15),
  //   zeta_2 = (0.05, -0.02, 0.01), w_hat_a = (0.3, -0.2, 0.1), f_bar = 0.5, g_a = (0.25, 0.5, 0.04):
  // Eq (36): s_hat = delta_hat_v + 1.3 delta_x = (0.165, 0.07, -0.02).
  // Eq (42): u_a = zeta_2 - 0.5 w_hat_a - 1.3 delta_hat_v - 0.45 delta_x - 2.7 s_hat
  //   roll:  0.05 - 0.15 - 0.13 - 0.0225 - 0.4455 = -0.698
  //   pitch: -0.02 + 0.1 - 0.26 + 0.045 - 0.189   = -0.324
  //   yaw:   0.01 - 0.05 + 0.195 - 0.045 + 0.054  =  0.164
  // Eq (43): tau = u_a / g_a = (-0.698 * 4, -0.324 * 2, 0.164 * 25) = (-2.792, -0.648, 4.1).
  // As in the position loop, u_a is symmetric in lambda and c; s_hat tells them apart.  Swapping lambda and
  // k gives u_a = (-0.43925, 0.0585, -0.106), c and k gives (-0.54075, -0.2985, 0.181).
  AttitudeController::Params gains;
  gains.lambda = 1.3;
  gains.c = 2.7;
  gains.k = 0.45;
  AttitudeController::Input in;
  in.x_a = Vec3(0.1, -0.05, 0.3);
  in.x_a_ref = Vec3(0.05, 0.05, 0.2);
  in.v_a = Vec3(0.2, 0.1, -0.1);
  in.zeta1 = Vec3(0.1, -0.1, 0.05);
  in.zeta2 = Vec3(0.05, -0.02, 0.01);
  in.w_hat_a = Vec3(0.3, -0.2, 0.1);
  in.intro = 0.5;
  in.g_a = Vec3(0.25, 0.5, 0.04);
  const auto out = AttitudeController(gains).compute(in);
  const Vec3 s_hat(0.165, 0.07, -0.02), u_a(-0.698, -0.324, 0.164), tau(-2.792, -0.648, 4.1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.s_hat(i), s_hat(i), 1e-14) << "axis " << i;
    EXPECT_NEAR(out.u_a(i), u_a(i), 1e-14) << "axis " << i;
    EXPECT_NEAR(out.tau(i), tau(i), 1e-13) << "axis " << i;
  }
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
