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

TEST(SwarmSimulation, EqualsItselfOnAnyNumberOfThreadsUnderFaults) {
  // The dropout demo's faults (state, command and edge loss, held commands, failsafes, restarts) over its
  // first 16 s: every record of every step is bitwise the same with 1, 2 and 3 threads.
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/dropout_demo.yaml");
  SwarmSimulation one(s, 1), two(s, 2), three(s, 3);
  EXPECT_EQ(two.threads(), 2);
  const auto n = static_cast<size_t>(s.size());
  std::vector<monitor::UavRecord> r1(n), r2(n), r3(n);
  std::string f1, f2, f3;
  for (int k = 0; k < 16000; ++k) {
    ASSERT_TRUE(one.step(r1, f1)) << f1;
    ASSERT_TRUE(two.step(r2, f2)) << f2;
    ASSERT_TRUE(three.step(r3, f3)) << f3;
    for (size_t i = 0; i < n; ++i)
      for (const auto* r : {&r2[i], &r3[i]}) {
        ASSERT_EQ(r->state.x, r1[i].state.x) << "step " << k << " UAV " << i + 1;
        ASSERT_EQ(r->motor_forces, r1[i].motor_forces) << "step " << k << " UAV " << i + 1;
        ASSERT_EQ(r->thrust, r1[i].thrust) << "step " << k << " UAV " << i + 1;
        ASSERT_EQ(r->w_hat, r1[i].w_hat) << "step " << k << " UAV " << i + 1;
        ASSERT_EQ(r->w_true, r1[i].w_true) << "step " << k << " UAV " << i + 1;
        ASSERT_TRUE(r->status == r1[i].status) << "step " << k << " UAV " << i + 1;
      }
  }
  EXPECT_EQ(one.fault_report().to_json(), two.fault_report().to_json());
  EXPECT_EQ(one.fault_report().to_json(), three.fault_report().to_json());
  EXPECT_GT(one.fault_report().to_json().dump().size(), 0u);
}

}  // namespace
}  // namespace hfc::sim
