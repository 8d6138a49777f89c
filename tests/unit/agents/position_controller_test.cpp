#include "agents/position_controller.hpp"

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

TEST(PositionController, ComputesEqs25_28_41ByHand) {
  // delta_x = 0.1, delta_v = 0.1, s_p = 0.1 + 2 * 0.1 = 0.3;
  // u_x = 0.05 - 0.5 * 0.2 - 2 * 0.1 - 2 * 0.1 - 2 * 0.3 = -1.05;  u_z = -0.5 * 0.1 + 9.81 = 9.76.
  PositionController::Input in;
  in.x_p = Vec3(1.0, 0.0, 0.0);
  in.v_p = Vec3(0.1, 0.0, 0.0);
  in.x_bar = Vec3(0.9, 0.0, 0.0);
  in.u_bar = Vec3(0.05, 0.0, 0.0);
  in.w_hat_p = Vec3(0.2, 0.0, 0.1);
  in.intro = 0.5;
  const auto out = PositionController(PositionController::Params{}).compute(in);
  EXPECT_NEAR(out.delta_x(0), 0.1, 1e-15);
  EXPECT_NEAR(out.s_p(0), 0.3, 1e-15);
  EXPECT_NEAR(out.u_p(0), -1.05, 1e-15);
  EXPECT_NEAR(out.u_p(1), 0.0, 1e-15);
  EXPECT_NEAR(out.u_p(2), 9.76, 1e-15);
}

TEST(PositionController, PinsEachGainWithDistinctValuesByHand) {
  // Given lambda_p = 1.3, c_p = 2.7, k_p = 0.45 (all distinct) and per-axis distinct errors
  //   delta_x = x_p - x_bar = (1, -0.5, 2) - (0.8, -0.3, 2.1) = (0.2, -0.2, -0.1),
  //   delta_v = v_p - v_bar = (0.3, 0.1, -0.2) - (0.1, 0.2, 0) = (0.2, -0.1, -0.2),
  //   u_bar = (0.05, -0.02, 0.01), w_hat_p = (0.2, -0.4, 0.1), f_bar = 0.5, g = 9.81:
  // Eq (28): s_p = delta_v + 1.3 delta_x = (0.46, -0.36, -0.33).
  // Eq (41): u_p = u_bar - 0.5 w_hat_p - 1.3 delta_v - 0.45 delta_x - 2.7 s_p + [0, 0, g]
  //   x: 0.05 - 0.1 - 0.26 - 0.09 - 1.242          = -1.642
  //   y: -0.02 + 0.2 + 0.13 + 0.09 + 0.972         =  1.372
  //   z: 0.01 - 0.05 + 0.26 + 0.045 + 0.891 + 9.81 = 10.966
  // u_p expands to -(lambda + c) delta_v - (k + c lambda) delta_x + ..., which is symmetric in lambda and c:
  // s_p is what tells lambda from c.  Swapping lambda and k gives u_p = (-1.057, 1.012, 10.4485), c and k
  // gives (-1.183, 0.998, 10.6515).
  PositionController::Params gains;
  gains.lambda = 1.3;
  gains.c = 2.7;
  gains.k = 0.45;
  PositionController::Input in;
  in.x_p = Vec3(1.0, -0.5, 2.0);
  in.x_bar = Vec3(0.8, -0.3, 2.1);
  in.v_p = Vec3(0.3, 0.1, -0.2);
  in.v_bar = Vec3(0.1, 0.2, 0.0);
  in.u_bar = Vec3(0.05, -0.02, 0.01);
  in.w_hat_p = Vec3(0.2, -0.4, 0.1);
  in.intro = 0.5;
  const auto out = PositionController(gains).compute(in);
  const Vec3 s_p(0.46, -0.36, -0.33), u_p(-1.642, 1.372, 10.966);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.s_p(i), s_p(i), 1e-14) << "axis " << i;
    EXPECT_NEAR(out.u_p(i), u_p(i), 1e-14) << "axis " << i;
  }
}

TEST(PositionController, Eq29IsEq41WithFullIntroduction) {
  PositionController::Input in;
  in.w_hat_p = Vec3(0.3, -0.1, 0.2);
  in.intro = 1.0;
  const auto out = PositionController(PositionController::Params{}).compute(in);
  EXPECT_NEAR(out.u_p(0), -0.3, 1e-15);
  EXPECT_NEAR(out.u_p(2), 9.81 - 0.2, 1e-15);
}

}  // namespace
}  // namespace hfc::agents
