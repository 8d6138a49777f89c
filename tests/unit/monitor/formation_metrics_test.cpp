#include "monitor/formation_metrics.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace hfc::monitor {
namespace {

TEST(FormationMetrics, StacksPerUavNormsAsSection4Defines) {
  std::vector<UavRecord> r(2);
  r[0].x_tilde(0) = 3.0;
  r[1].x_tilde(5) = 4.0;  // sqrt(9 + 16) = 5
  r[0].w_true(1) = 1.0;
  r[0].w_hat(1) = 0.5;
  r[1].w_true(2) = -1.2;  // sqrt(0.25 + 1.44) = 1.3
  r[0].state.x.head<3>() = Vec3(1, 2, 3);
  r[0].reference = Vec3(1, 2, 2);  // 1
  r[1].state.x.head<3>() = Vec3(0, 0, 0);
  r[1].reference = Vec3(0, 0, 0);
  r[1].s_p = Vec3(0.3, 0.4, 0.0);  // 0.5
  const StackedNorms n = stacked_norms(r);
  EXPECT_DOUBLE_EQ(n.x_tilde, 5.0);
  EXPECT_NEAR(n.w_tilde, 1.3, 1e-15);
  EXPECT_DOUBLE_EQ(n.formation_error, 1.0);
  EXPECT_NEAR(n.s_p, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(n.delta_x_bar, 0.0);
  EXPECT_DOUBLE_EQ(position_error(r[0]), 1.0);
  EXPECT_EQ(StackedNorms::kNames[9], std::string("formation_error"));
  EXPECT_DOUBLE_EQ(n.values()[9], 1.0);
}

}  // namespace
}  // namespace hfc::monitor
