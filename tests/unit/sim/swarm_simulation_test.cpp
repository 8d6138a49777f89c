#include "sim/swarm_simulation.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/saturation.hpp"
#include "scenario/scenario_loader.hpp"

namespace hfc::sim {
namespace {

TEST(SwarmSimulation, StepZeroUsesTheInitialStateAndNeighbourErrors) {
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  SwarmSimulation sim(s);
  std::vector<monitor::UavRecord> r(6);
  std::string failure;
  ASSERT_TRUE(sim.step(r, failure)) << failure;
  EXPECT_EQ(sim.next_step(), 1);
  // UAV 1 starts at [4, 1, 0], x^d_1(0) = [3, 0, 0.5].
  EXPECT_EQ(r[0].state.position(), Vec3(4, 1, 0));
  EXPECT_LT((r[0].delta_x_bar - Vec3(1, 1, -0.5)).norm(), 1e-15);
  // s_bar_1 involves UAV 6's error (directed ring): e_x,1 = 2 delta_1 - delta_6.
  const Vec3 d6 = Vec3(0, -1, 0) - Vec3(3 * std::cos(5 * M_PI / 3), 3 * std::sin(5 * M_PI / 3), 0.5);
  const Vec3 e_x1 = 2 * Vec3(1, 1, -0.5) - d6;
  const Vec3 e_v1 = 2 * Vec3(0, -0.24, -0.15) - (Vec3::Zero() - Vec3(-0.24 * std::sin(5 * M_PI / 3),
                                                                    0.24 * std::cos(5 * M_PI / 3), 0.15));
  const Vec3 s_bar = e_v1 + 2.0 * smooth_projection(e_x1, 0.5, 0.05);
  EXPECT_LT((r[0].s_bar - s_bar).norm(), 1e-14);
  EXPECT_GT(r[0].thrust, 0.0);
}

TEST(SwarmSimulation, IsDeterministic) {
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  SwarmSimulation a(s), b(s);
  std::vector<monitor::UavRecord> ra(6), rb(6);
  std::string f;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_TRUE(a.step(ra, f));
    ASSERT_TRUE(b.step(rb, f));
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(ra[i].state.x, rb[i].state.x);
    EXPECT_EQ(ra[i].motor_forces, rb[i].motor_forces);
  }
}

}  // namespace
}  // namespace hfc::sim
