#include "plant/command_arbiter.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"
#include "scenario/scenario_loader.hpp"

namespace hfc::plant {
namespace {

using Reject = CommandArbiter::Reject;

// The paper scenario's arbiter: Table 2's airframes, no faults.
CommandArbiter::Params paper() { return load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml").arbiter_params(); }

const Vec4 kCommand(5.0, 5.5, 4.5, 5.2);  // a plausible command [N]

/// m g / 4 of UAV `index` (0-based).
Vec4 hover_split(const CommandArbiter::Params& s, int index) {
  const auto& a = s.airframes[static_cast<size_t>(index)];
  return Vec4::Constant(a.mass * a.gravity / 4.0);
}

TEST(CommandArbiter, AcceptsAValidCommandForTheCurrentStep) {
  const CommandArbiter::Params s = paper();
  const CommandArbiter a(s);
  EXPECT_EQ(a.validate(1, 7, kCommand, 7), Reject::kNone);
  EXPECT_EQ(a.validate(6, 7, kCommand, 7), Reject::kNone);
  // The limit itself is allowed (default max_motor_force = 50 N), for either sign.
  EXPECT_EQ(a.validate(3, 7, Vec4(50.0, -50.0, 0.0, 1.0), 7), Reject::kNone);
}

TEST(CommandArbiter, RejectsEachInvalidCommandWithItsReason) {
  const CommandArbiter::Params s = paper();
  const CommandArbiter a(s);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(a.validate(2, 7, Vec4(5.0, nan, 5.0, 5.0), 7), Reject::kNonFinite);
  EXPECT_EQ(a.validate(2, 7, Vec4(5.0, 5.0, -inf, 5.0), 7), Reject::kNonFinite);
  EXPECT_EQ(a.validate(0, 7, kCommand, 7), Reject::kUnknownUav);
  EXPECT_EQ(a.validate(7, 7, kCommand, 7), Reject::kUnknownUav);
  EXPECT_EQ(a.validate(-1, 7, kCommand, 7), Reject::kUnknownUav);
  EXPECT_EQ(a.validate(2, 6, kCommand, 7), Reject::kPastStep);
  EXPECT_EQ(a.validate(2, 8, kCommand, 7), Reject::kFutureStep);
  EXPECT_EQ(a.validate(2, 7, Vec4(5.0, 5.0, 50.001, 5.0), 7), Reject::kForceLimit);
  EXPECT_EQ(a.validate(2, 7, Vec4(-50.001, 5.0, 5.0, 5.0), 7), Reject::kForceLimit);
}

TEST(CommandArbiter, ForceLimitFollowsTheScenario) {
  CommandArbiter::Params s = paper();
  s.faults.max_motor_force = 6.0;
  const CommandArbiter a(s);
  EXPECT_EQ(a.validate(1, 0, Vec4::Constant(6.0), 0), Reject::kNone);
  EXPECT_EQ(a.validate(1, 0, Vec4(6.01, 1.0, 1.0, 1.0), 0), Reject::kForceLimit);
}

TEST(CommandArbiter, CountsRejectionsByReasonAndNamesThem) {
  const CommandArbiter::Params s = paper();
  CommandArbiter a(s);
  a.count_reject(Reject::kPastStep);
  a.count_reject(Reject::kPastStep);
  a.count_reject(Reject::kImpostor);
  EXPECT_EQ(a.rejected(Reject::kPastStep), 2u);
  EXPECT_EQ(a.rejected(Reject::kImpostor), 1u);
  EXPECT_EQ(a.rejected(Reject::kForceLimit), 0u);
  EXPECT_EQ(a.rejected(Reject::kNonFinite), 0u);
  EXPECT_STREQ(CommandArbiter::name(Reject::kNonFinite), "non_finite");
  EXPECT_STREQ(CommandArbiter::name(Reject::kUnknownUav), "unknown_uav");
  EXPECT_STREQ(CommandArbiter::name(Reject::kPastStep), "past_step");
  EXPECT_STREQ(CommandArbiter::name(Reject::kFutureStep), "future_step");
  EXPECT_STREQ(CommandArbiter::name(Reject::kForceLimit), "force_limit");
  EXPECT_STREQ(CommandArbiter::name(Reject::kImpostor), "impostor");
}

TEST(CommandArbiter, AppliesAFreshCommandAsIs) {
  const CommandArbiter::Params s = paper();
  CommandArbiter a(s);
  const auto r = a.resolve(0, 0, &kCommand);
  EXPECT_EQ(r.mode, CommandMode::kFresh);
  EXPECT_EQ(r.motor_forces, kCommand);
  EXPECT_EQ(a.counts(0).held, 0u);
  EXPECT_EQ(a.counts(0).failsafe, 0u);
}

TEST(CommandArbiter, HoldsTheHoverSplitBeforeTheFirstCommand) {
  // Given no command yet, Then each motor carries m g / 4 of that UAV (Table 2: UAV 3 has m = 2.11 kg),
  // which is thrust m g and zero torque through Eq (2).
  const CommandArbiter::Params s = paper();
  CommandArbiter a(s);
  const auto r = a.resolve(2, 0, nullptr);
  EXPECT_EQ(r.mode, CommandMode::kHeld);
  EXPECT_EQ(r.motor_forces, Vec4::Constant(2.11 * 9.81 / 4.0));
  const Wrench w = wrench_from_motors(r.motor_forces);
  EXPECT_NEAR(w.thrust, 2.11 * 9.81, 1e-12);
  EXPECT_EQ(w.tau, Vec3::Zero());
  EXPECT_EQ(a.counts(2).held, 1u);
  EXPECT_EQ(a.resolve(5, 0, nullptr).motor_forces, hover_split(s, 5));  // UAV 6: its own mass
}

TEST(CommandArbiter, HoldsTheLastCommandUntilTheTimeoutThenHovers) {
  // Given command_timeout = 1 s (1000 steps) and a last command at step 100, Then it is held for steps
  // 101..1100 and the hover failsafe is applied from step 1101.
  CommandArbiter::Params s = paper();
  ASSERT_EQ(s.faults.command_timeout, 1.0);
  s.faults.failsafe = Failsafe::kHover;
  CommandArbiter a(s);
  for (std::int64_t k = 0; k <= 100; ++k) ASSERT_EQ(a.resolve(1, k, &kCommand).mode, CommandMode::kFresh);
  for (std::int64_t k = 101; k <= 1100; ++k) {
    const auto r = a.resolve(1, k, nullptr);
    ASSERT_EQ(r.mode, CommandMode::kHeld) << k;
    ASSERT_EQ(r.motor_forces, kCommand) << k;
  }
  for (std::int64_t k = 1101; k <= 1200; ++k) {
    const auto r = a.resolve(1, k, nullptr);
    ASSERT_EQ(r.mode, CommandMode::kFailsafe) << k;
    ASSERT_EQ(r.motor_forces, hover_split(s, 1)) << k;
  }
  EXPECT_EQ(a.counts(1).held, 1000u);
  EXPECT_EQ(a.counts(1).failsafe, 100u);
  // A new command ends the failsafe at once.
  EXPECT_EQ(a.resolve(1, 1201, &kCommand).mode, CommandMode::kFresh);
  EXPECT_EQ(a.resolve(1, 1202, nullptr).motor_forces, kCommand);
  // The other UAVs are untouched.
  EXPECT_EQ(a.counts(0).held, 0u);
  EXPECT_EQ(a.counts(0).failsafe, 0u);
}

TEST(CommandArbiter, CutFailsafeZeroesEveryMotorAfterTheTimeout) {
  // Given failsafe cut and command_timeout = 0.5 s (500 steps), Then with no command at all the hover split
  // is held for steps 0..500 and every motor is cut from step 501.
  CommandArbiter::Params s = paper();
  s.faults.failsafe = Failsafe::kCutMotors;
  s.faults.command_timeout = 0.5;
  CommandArbiter a(s);
  for (std::int64_t k = 0; k <= 500; ++k) {
    const auto r = a.resolve(3, k, nullptr);
    ASSERT_EQ(r.mode, CommandMode::kHeld) << k;
    ASSERT_EQ(r.motor_forces, hover_split(s, 3)) << k;
  }
  const auto r = a.resolve(3, 501, nullptr);
  EXPECT_EQ(r.mode, CommandMode::kFailsafe);
  EXPECT_EQ(r.motor_forces, Vec4::Zero());
  EXPECT_EQ(a.counts(3).held, 501u);
  EXPECT_EQ(a.counts(3).failsafe, 1u);
}

TEST(CommandArbiter, LevelFailsafeIsTheDefaultAndStabilisesTheAirframe) {
  // Given the default failsafe (kLevel) and no command for longer than command_timeout, Then the
  // forces come from a PD on the Euler angles and rates (4 rad/s, critically damped) and an altitude
  // hold m (g - v_z) / (cos phi cos theta), through the inverse of Eq (2).
  const CommandArbiter::Params s = paper();
  ASSERT_EQ(s.faults.failsafe, Failsafe::kLevel);
  const auto& af = s.airframes[1];
  CommandArbiter a(s);
  for (std::int64_t k = 0; k <= 1000; ++k) ASSERT_EQ(a.resolve(1, k, nullptr).mode, CommandMode::kHeld);
  // Level and at rest: exactly the hover split.
  const UavState rest;
  const auto r0 = a.resolve(1, 1001, nullptr, &rest);
  EXPECT_EQ(r0.mode, CommandMode::kFailsafe);
  EXPECT_LT((r0.motor_forces - hover_split(s, 1)).norm(), 1e-12);
  // Rolled by 0.1 rad, pitching at 0.2 rad/s and sinking at 0.5 m/s.
  UavState tilted;
  tilted.x(3) = 0.1;
  tilted.v(4) = 0.2;
  tilted.v(2) = -0.5;
  const Wrench w = wrench_from_motors(a.resolve(1, 1002, nullptr, &tilted).motor_forces);
  const Vec3 g_a = attitude_input_gain(af);
  EXPECT_NEAR(w.tau(0), -16.0 * 0.1 / g_a(0), 1e-9);  // restoring roll torque
  EXPECT_NEAR(w.tau(1), -8.0 * 0.2 / g_a(1), 1e-9);   // damping the pitch rate
  EXPECT_NEAR(w.tau(2), 0.0, 1e-12);
  EXPECT_NEAR(w.thrust, af.mass * (af.gravity + 0.5) / std::cos(0.1), 1e-9);
  // Without the airframe state it hovers.
  EXPECT_EQ(a.resolve(1, 1003, nullptr).motor_forces, hover_split(s, 1));
  EXPECT_EQ(a.counts(1).failsafe, 3u);
}

TEST(CommandArbiter, LevelFailsafeStaysWithinTheMotorLimit) {
  CommandArbiter::Params s = paper();
  s.faults.max_motor_force = 6.0;
  CommandArbiter a(s);
  for (std::int64_t k = 0; k <= 1000; ++k) a.resolve(0, k, nullptr);
  UavState falling;
  falling.x(4) = 0.4;
  falling.v(2) = -5.0;
  const auto r = a.resolve(0, 1001, nullptr, &falling);
  EXPECT_EQ(r.mode, CommandMode::kFailsafe);
  EXPECT_LE(r.motor_forces.cwiseAbs().maxCoeff(), 6.0);
  EXPECT_EQ(r.motor_forces.maxCoeff(), 6.0);  // it asks for more than the limit
}

TEST(CommandArbiter, DecidesInjectedCommandLossPerUav) {
  // Given a command blackout [5, 6) s on UAV 4 only, Then its commands of steps 5000..5999 are lost.
  CommandArbiter::Params s = paper();
  s.faults.command_links[4].blackouts = {{5.0, 6.0}};
  CommandArbiter a(s);
  std::int64_t lost = 0;
  for (std::int64_t k = 0; k < 7000; ++k) {
    const bool d = a.command_dropped(3, k);
    ASSERT_EQ(d, k >= 5000 && k < 6000) << k;
    lost += d ? 1 : 0;
    ASSERT_FALSE(a.command_dropped(2, k)) << k;
  }
  EXPECT_EQ(lost, 1000);
  EXPECT_EQ(a.counts(3).injected.dropped_blackout, 1000u);
  EXPECT_EQ(a.counts(3).injected.decided, 7000u);
  EXPECT_EQ(a.counts(2).injected.dropped(), 0u);
}

}  // namespace
}  // namespace hfc::plant
