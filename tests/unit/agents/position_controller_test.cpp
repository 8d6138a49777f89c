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
