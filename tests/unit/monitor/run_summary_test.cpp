#include "monitor/run_summary.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace hfc::monitor {
namespace {

TEST(RunSummary, SettleTimeIsTheFirstStepAfterTheLastViolation) {
  // formation error 1.0 for k < 300, 0.05 for k < 700, then 0.005: t_step 0.01, 1000 steps.
  RunSummary s({0.01, 1000, 2.0, 4.0}, 1);
  std::vector<UavRecord> r(1);
  for (std::int64_t k = 0; k < 1000; ++k) {
    StackedNorms n;
    n.formation_error = k < 300 ? 1.0 : (k < 700 ? 0.05 : 0.005);
    s.add(k, r, n);
  }
  const auto res = s.result();
  ASSERT_TRUE(res.settle_time_0_1.has_value());
  EXPECT_NEAR(*res.settle_time_0_1, 3.0, 1e-12);
  EXPECT_NEAR(*res.settle_time_0_01, 7.0, 1e-12);
  EXPECT_EQ(res.steps, 1000);
}

TEST(RunSummary, SettleTimeIsNullWhenTheLastSampleViolates) {
  RunSummary s({0.01, 10, 2.0, 4.0}, 1);
  std::vector<UavRecord> r(1);
  for (std::int64_t k = 0; k < 10; ++k) {
    StackedNorms n;
    n.formation_error = k == 9 ? 0.2 : 0.0;
    s.add(k, r, n);
  }
  EXPECT_FALSE(s.result().settle_time_0_1.has_value());
}

TEST(RunSummary, BoundsAreTheMaximumOverTheLastWindow) {
  // 1000 steps of 0.01 s, window 2 s: steps 800..999.
  RunSummary s({0.01, 1000, 2.0, 4.0}, 1);
  std::vector<UavRecord> r(1);
  for (std::int64_t k = 0; k < 1000; ++k) {
    StackedNorms n;
    n.s_p = k == 799 ? 9.0 : (k == 850 ? 0.7 : 0.1);
    s.add(k, r, n);
  }
  EXPECT_DOUBLE_EQ(s.result().bounds[8], 0.7);  // "s_p"
  EXPECT_EQ(s.window_start_step(), 800);
}

TEST(RunSummary, TotalVariationSumsAbsoluteStepChanges) {
  // Thrust alternates 10, 11, 10, 11, ... and tau_1 alternates 0, 1: each step changes each by 1.
  // Early window [0, 4 s] at t_step 0.01: pairs (k-1, k) for k = 1..400 -> 400.
  RunSummary s({0.01, 1000, 2.0, 4.0}, 2);
  std::vector<UavRecord> r(2);
  for (std::int64_t k = 0; k < 1000; ++k) {
    for (auto& u : r) {
      u.thrust = 10.0 + (k % 2);
      u.tau = Vec3(static_cast<double>(k % 2), 0.0, 0.0);
      u.motor_forces = Vec4(1, 2, 3, static_cast<double>(k % 5));
    }
    s.add(k, r, StackedNorms{});
  }
  const auto res = s.result();
  EXPECT_DOUBLE_EQ(res.tv_thrust_early, 2 * 400.0);
  EXPECT_DOUBLE_EQ(res.tv_tau_early, 2 * 400.0);
  EXPECT_DOUBLE_EQ(res.tv_thrust_last_window, 2 * 199.0);  // pairs with k-1 >= 800
  EXPECT_DOUBLE_EQ(res.motor_force_min, 0.0);
  EXPECT_DOUBLE_EQ(res.motor_force_max, 4.0);
}

TEST(RunSummary, AGapIsCountedAsMissingAndNoVariationIsTakenAcrossIt) {
  // Thrust alternates 10, 11 as above; steps 100..149 never arrive (a paused DDS monitor).  Pairs
  // (k-1, k) for k = 1..400 lose the 51 that touch the gap: 99->100 .. 149->150 do not exist.
  RunSummary s({0.01, 1000, 2.0, 4.0}, 1);
  std::vector<UavRecord> r(1);
  for (std::int64_t k = 0; k < 1000; ++k) {
    if (k >= 100 && k < 150) continue;
    r[0].thrust = 10.0 + static_cast<double>(k % 2);
    s.add(k, r, StackedNorms{});
  }
  const auto res = s.result();
  EXPECT_EQ(res.steps, 950);
  EXPECT_EQ(res.missing_steps, 50);
  EXPECT_DOUBLE_EQ(res.tv_thrust_early, 400.0 - 51.0);
  EXPECT_EQ(res.status_steps[0], 950);
}

TEST(RunSummary, TracksMaxRollAndPitchInDegrees) {
  RunSummary s({0.01, 3, 2.0, 4.0}, 1);
  std::vector<UavRecord> r(1);
  r[0].state.x(3) = -M_PI / 6;  // -30 deg
  r[0].state.x(4) = M_PI / 18;  // 10 deg
  s.add(0, r, StackedNorms{});
  EXPECT_NEAR(s.result().max_roll_deg, 30.0, 1e-12);
  EXPECT_NEAR(s.result().max_pitch_deg, 10.0, 1e-12);
}

}  // namespace
}  // namespace hfc::monitor
