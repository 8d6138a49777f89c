#include "agents/uav_agent.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"

namespace hfc::agents {
namespace {

constexpr int kUav3 = 2;  // 0-based index of UAV 3

Scenario paper() { return load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml"); }

/// A measurement away from the prediction, as after metres of dead-reckoning drift.
UavState displaced(const UavState& s) {
  UavState m = s;
  m.x.head<3>() += Vec3(0.7, -0.3, 0.2);
  m.v.head<3>() = Vec3(0.1, 0.05, -0.02);
  return m;
}

void expect_same_output(const UavController::Output& a, const UavController::Output& b) {
  ASSERT_TRUE(a.valid);
  ASSERT_TRUE(b.valid);
  EXPECT_EQ(a.motor_forces, b.motor_forces);
  EXPECT_EQ(a.diag.x_bar, b.diag.x_bar);
  EXPECT_EQ(a.diag.w_hat, b.diag.w_hat);
  EXPECT_EQ(a.diag.intro, b.diag.intro);
}

/// Given an agent and a shadow controller that were fed alike, steps both: the agent with `measured`
/// (null: lost), the shadow with what the agent should fly on (the measurement, else the prediction).
UavController::Output step_both(UavAgent& agent, UavController& shadow, std::int64_t k, const UavState* measured) {
  const UavState used = measured ? *measured : shadow.predicted_state();
  const auto out = agent.step(k, measured);
  const auto ref = shadow.step(k, used, {});
  expect_same_output(out, ref);
  return out;
}

TEST(UavAgent, StartsAsItsControllerWithTheScenarioParameters) {
  const Scenario s = paper();
  const UavAgent agent(s.agent_params(kUav3), s.initial_state(kUav3));
  EXPECT_EQ(agent.id(), 3);
  EXPECT_EQ(agent.next_step(), 0);
  EXPECT_EQ(agent.controller().params().uav_id, 3);
  EXPECT_EQ(agent.controller().params().airframe.mass, 2.11);
  ASSERT_EQ(agent.neighbours().size(), 1u);  // directed ring: UAV 3 hears UAV 2
  EXPECT_EQ(agent.neighbours().neighbour_id(0), 2);
  // Eq (13) at t = 0: UAV 3 starts at [-2, -4, 0], x^d_3(0) = [3 cos(120 deg), 3 sin(120 deg), 0.5].
  const Vec3 xd(3 * std::cos(2 * M_PI / 3), 3 * std::sin(2 * M_PI / 3), 0.5);
  EXPECT_LT((agent.virtual_error().delta_x_bar - (Vec3(-2, -4, 0) - xd)).norm(), 1e-14);
}

TEST(UavAgent, LostMeasurementIsReplacedByTheObserverPrediction) {
  // Given an agent and a plain controller run alike, When the state of step 1 is lost, Then the agent
  // flies exactly as the controller does on predicted_state(), and counts one predicted step.
  const Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  UavController shadow(s.controller_params(kUav3), x0);
  step_both(agent, shadow, 0, &x0);
  const UavState predicted = agent.controller().predicted_state();
  EXPECT_EQ(predicted.x, shadow.predicted_state().x);
  EXPECT_NE(predicted.x, x0.x);  // the observer has moved on
  step_both(agent, shadow, 1, nullptr);
  EXPECT_EQ(agent.next_step(), 2);
  const auto c = agent.counts();
  EXPECT_EQ(c.predicted_steps, 1u);
  EXPECT_EQ(c.resyncs, 0u);
  EXPECT_EQ(c.unapplied_steps, 0u);
}

TEST(UavAgent, GapOfResyncAfterRestartsTheControllerFromTheMeasurement) {
  // Given resync_after = 1 s (1000 steps), When steps 10..1009 are lost and step 1010 is measured, Then
  // the controller restarts at step 1010 from that measurement: it equals a controller constructed
  // there (virtual agent at the measured position, observer at the measurement, W_hat = 0, Eq (40)
  // counted from the restart), and the step count goes on.
  const Scenario s = paper();
  ASSERT_EQ(s.faults.resync_after, 1.0);
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  UavController shadow(s.controller_params(kUav3), x0);
  for (std::int64_t k = 0; k < 10; ++k) step_both(agent, shadow, k, &x0);
  for (std::int64_t k = 10; k < 1010; ++k) step_both(agent, shadow, k, nullptr);
  EXPECT_EQ(agent.counts().predicted_steps, 1000u);
  EXPECT_EQ(agent.counts().resyncs, 0u);

  const UavState m = displaced(x0);
  UavController restarted(s.controller_params(kUav3), m, 1010);
  const auto out = agent.step(1010, &m);
  const auto ref = restarted.step(1010, m, {});
  expect_same_output(out, ref);
  EXPECT_EQ(out.diag.x_bar, m.position());       // virtual agent re-initialised at the measurement
  EXPECT_EQ(out.diag.x_tilde, Vec6::Zero());     // observer re-initialised at the measurement
  EXPECT_EQ(out.diag.delta_x_p, Vec3::Zero());   // the low level starts on its virtual agent
  EXPECT_EQ(out.diag.intro, s.introduction(0.0));  // Eq (40) restarts
  EXPECT_EQ(agent.counts().resyncs, 1u);
  EXPECT_EQ(agent.next_step(), 1011);
  EXPECT_EQ(agent.virtual_error().delta_x_bar, restarted.virtual_error().delta_x_bar);
  // The shadow, which was not restarted, flies differently.
  EXPECT_NE(shadow.step(1010, m, {}).motor_forces, out.motor_forces);

  // Measured steps afterwards: no further restart.
  for (std::int64_t k = 1011; k < 1100; ++k) expect_same_output(agent.step(k, &m), restarted.step(k, m, {}));
  EXPECT_EQ(agent.counts().resyncs, 1u);
}

TEST(UavAgent, ShortGapIsBridgedWithoutRestart) {
  // Given a gap one step shorter than resync_after (999 steps), Then the measurement is used by the
  // running controller, which is not restarted.
  const Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  UavController shadow(s.controller_params(kUav3), x0);
  for (std::int64_t k = 0; k < 10; ++k) step_both(agent, shadow, k, &x0);
  for (std::int64_t k = 10; k < 1009; ++k) step_both(agent, shadow, k, nullptr);
  const UavState m = displaced(x0);
  const auto out = step_both(agent, shadow, 1009, &m);
  EXPECT_NE(out.diag.x_bar, m.position());
  EXPECT_EQ(agent.counts().resyncs, 0u);
  EXPECT_EQ(agent.counts().predicted_steps, 999u);
  EXPECT_EQ(agent.next_step(), 1010);
  // Gaps do not add up across measurements: a second short gap is bridged too.
  for (std::int64_t k = 1010; k < 2009; ++k) step_both(agent, shadow, k, nullptr);
  step_both(agent, shadow, 2009, &m);
  EXPECT_EQ(agent.counts().resyncs, 0u);
  EXPECT_EQ(agent.counts().predicted_steps, 1998u);
}

TEST(UavAgent, NonFiniteMeasurementAfterAGapNeitherRestartsNorAdvances) {
  const Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  for (std::int64_t k = 0; k < 1000; ++k) ASSERT_TRUE(agent.step(k, nullptr).valid);
  UavState bad = x0;
  bad.x(0) = std::numeric_limits<double>::quiet_NaN();
  const auto out = agent.step(1000, &bad);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.fault, UavController::Fault::kNonFiniteMeasurement);
  EXPECT_EQ(agent.counts().resyncs, 0u);
  EXPECT_EQ(agent.next_step(), 1000);
  // The next good measurement restarts it.
  const UavState m = displaced(x0);
  const auto good = agent.step(1000, &m);
  ASSERT_TRUE(good.valid);
  EXPECT_EQ(good.diag.x_bar, m.position());
  EXPECT_EQ(agent.counts().resyncs, 1u);
}

TEST(UavAgent, CommandGapOfResyncAfterRestartsAtTheFirstAppliedCommand) {
  // Given the plant did not apply 1000 consecutive commands (held / failsafe), When the next state says
  // the last command was applied, Then the controller restarts from that measurement.
  const Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  for (std::int64_t k = 0; k < 10; ++k) ASSERT_TRUE(agent.step(k, &x0).valid);
  for (std::int64_t k = 10; k < 1010; ++k) ASSERT_TRUE(agent.step(k, &x0, false).valid);
  EXPECT_EQ(agent.counts().unapplied_steps, 1000u);
  EXPECT_EQ(agent.counts().resyncs, 0u);
  const UavState m = displaced(x0);
  const auto out = agent.step(1010, &m, true);
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(out.diag.x_bar, m.position());
  EXPECT_EQ(agent.counts().resyncs, 1u);
  EXPECT_EQ(agent.counts().predicted_steps, 0u);
}

TEST(UavAgent, ShortCommandGapDoesNotRestart) {
  const Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent agent(s.agent_params(kUav3), x0);
  UavController shadow(s.controller_params(kUav3), x0);
  for (std::int64_t k = 0; k < 10; ++k) step_both(agent, shadow, k, &x0);
  for (std::int64_t k = 10; k < 1009; ++k) {
    const auto out = agent.step(k, &x0, false);
    expect_same_output(out, shadow.step(k, x0, {}));
  }
  const UavState m = displaced(x0);
  expect_same_output(agent.step(1009, &m, true), shadow.step(1009, m, {}));
  EXPECT_EQ(agent.counts().unapplied_steps, 999u);
  EXPECT_EQ(agent.counts().resyncs, 0u);
}

TEST(UavAgent, DecidesStateLossFromTheScenarioFaults) {
  // Given UAV 3's state link blacked out over [10, 12) s, Then exactly steps 10000..11999 are lost.
  Scenario s = paper();
  s.faults.state_links[3].blackouts = {{10.0, 12.0}};
  UavAgent agent3(s.agent_params(kUav3), s.initial_state(kUav3));
  UavAgent agent4(s.agent_params(3), s.initial_state(3));
  std::int64_t lost = 0;
  for (std::int64_t k = 0; k < 13000; ++k) {
    const bool d = agent3.state_dropped(k);
    ASSERT_EQ(d, k >= 10000 && k < 12000) << k;
    lost += d ? 1 : 0;
    ASSERT_FALSE(agent4.state_dropped(k));
  }
  EXPECT_EQ(lost, 2000);
  EXPECT_EQ(agent3.counts().state_injected.dropped_blackout, 2000u);
  EXPECT_EQ(agent4.counts().state_injected.dropped(), 0u);
}

TEST(UavAgent, ClipsMotorForcesAtTheScenarioActuatorLimit) {
  // Given max_motor_force = 4 N, below UAV 3's hover share m g / 4 = 5.17 N, Then every motor force is
  // clipped to 4 N, flagged, and thrust and torques are those of the clipped forces (Eq 2).
  Scenario s = paper();
  const UavState x0 = s.initial_state(kUav3);
  UavAgent free(s.agent_params(kUav3), x0);
  const auto unclipped = free.step(0, &x0);
  ASSERT_TRUE(unclipped.valid);
  EXPECT_FALSE(unclipped.diag.motor_clipped);
  ASSERT_GT(unclipped.motor_forces.minCoeff(), 4.0);
  s.faults.max_motor_force = 4.0;
  UavAgent limited(s.agent_params(kUav3), x0);
  const auto out = limited.step(0, &x0);
  ASSERT_TRUE(out.valid);
  EXPECT_TRUE(out.diag.motor_clipped);
  EXPECT_EQ(out.motor_forces, Vec4::Constant(4.0));
  EXPECT_DOUBLE_EQ(out.thrust, 16.0);
  EXPECT_EQ(out.tau, Vec3::Zero());
}

}  // namespace
}  // namespace hfc::agents
