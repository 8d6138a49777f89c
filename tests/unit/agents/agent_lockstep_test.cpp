// AgentLockstep with a fake clock: every rule of the agent's side of the protocol, without DDS.
// UAV 2 of config/paper.yaml (the directed ring: it hears UAV 1, and UAV 3 hears it).
#include "agents/agent_lockstep.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"

namespace hfc::agents {
namespace {

using testing::HasSubstr;
using Outcome = AgentLockstep::Outcome;

Scenario paper(const std::string& extra = "") {
  return parse_scenario("extends: " + std::string(HFC_SOURCE_DIR) + "/config/paper.yaml\n" + extra, "test.yaml");
}

/// Records every decision.
struct Recorder : AgentLockstep::Outputs {
  struct Command {
    std::int64_t k;
    Vec4 forces;
    bool repeat;
  };
  std::vector<Command> commands;
  std::vector<std::pair<ErrorSample, bool>> errors;
  std::vector<AgentReport> statuses;
  std::vector<std::string> logs;
  std::vector<size_t> records_ended;  ///< statuses.size() at each end_of_records()
  void end_of_records() override { records_ended.push_back(statuses.size()); }
  void command(std::int64_t k, const UavController::Output& out, bool repeat) override {
    commands.push_back({k, out.motor_forces, repeat});
  }
  void error(const ErrorSample& e, bool repeat) override { errors.emplace_back(e, repeat); }
  void status(const AgentReport& r) override { statuses.push_back(r); }
  void log(LogLevel, const std::string& m) override { logs.push_back(m); }
  bool logged(const std::string& what) const {
    for (const auto& l : logs)
      if (l.find(what) != std::string::npos) return true;
    return false;
  }
};

class AgentLockstepTest : public testing::Test {
 protected:
  explicit AgentLockstepTest(const std::string& extra = "") : s(paper(extra)) {}

  /// A machine for UAV 2 at t = now, matched and past the settling time with the plant waiting.
  AgentLockstep& ready(bool rebuilt = false) {
    AgentLockstep::Params p;
    p.uav_id = 2;
    p.rebuilt = rebuilt;
    m.emplace(s, p, out, now);
    m->on_matching(all_matched());
    m->on_plant_phase(PlantPhase::kWaiting, now);  // its TRANSIENT_LOCAL status comes with the match
    m->poll(now);
    now += 0.25;  // the settling time (0.2 s) passes with the plant still waiting
    m->poll(now);
    return *m;
  }

  /// Every peer of UAV 2 in the paper's ring matched: the plant, UAV 3 reading, UAV 1 writing, a monitor.
  static AgentMatching all_matched() { return {true, true, 1, {true}, true}; }

  StateSample state(std::int64_t k, bool lost = false) const {
    StateSample st;
    st.uav_id = 2;
    st.step = k;
    st.t = 0.001 * static_cast<double>(k);
    st.state = s.initial_state(1);
    st.agent_lost = lost;
    return st;
  }
  ErrorSample error_of_1(std::int64_t k, bool with_previous = true) const {
    ErrorSample e;
    e.uav_id = 1;
    e.step = k;
    e.error.delta_x_bar = Vec3(0.1, 0.2, 0.3) * static_cast<double>(k + 1);
    if (with_previous && k > 0) e.previous = VirtualError{Vec3(0.1, 0.2, 0.3) * static_cast<double>(k), Vec3::Zero()};
    return e;
  }
  /// Step k, with UAV 1's error for it: one command of step k comes out.
  void fly(std::int64_t k) {
    m->on_error(0, error_of_1(k), now);
    m->on_state(state(k), now);
    m->poll(now);
    now += 0.001;
  }

  Scenario s;
  Recorder out;
  std::optional<AgentLockstep> m;
  Seconds now = 100.0;
};

TEST_F(AgentLockstepTest, StartsReadyWithTheErrorOfStep0OnceMatched) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  AgentMatching no_plant = all_matched();
  no_plant.plant_state = false;
  m->on_matching(no_plant);
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  EXPECT_TRUE(out.errors.empty());
  ASSERT_EQ(out.statuses.size(), 1u);
  EXPECT_EQ(out.statuses[0].phase, AgentPhase::kStarting);
  m->on_matching(all_matched());
  m->poll(now + 0.1);  // matched: 0.2 s for the plant's status to say whether it runs already
  m->poll(now + 0.25);
  EXPECT_TRUE(out.errors.empty());
  m->poll(now + 0.31);
  ASSERT_EQ(out.errors.size(), 1u);
  EXPECT_EQ(out.errors[0].first.step, 0);
  EXPECT_FALSE(out.errors[0].first.previous.has_value());
  EXPECT_EQ(out.statuses.back().phase, AgentPhase::kReady);
}

TEST_F(AgentLockstepTest, NotMatchedWithinTheReadyTimeoutFailsWith4NamingWhatIsMissing) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  AgentMatching no_edge = all_matched();
  no_edge.in_edges = {false};
  m->on_matching(no_edge);
  EXPECT_EQ(m->poll(now + s.dds.ready_timeout - 0.1).outcome, Outcome::kContinue);
  const auto r = m->poll(now + s.dds.ready_timeout + 0.1);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_TRUE(out.logged("still unmatched: virtual error of UAV 1;"));
  EXPECT_EQ(out.statuses.back().phase, AgentPhase::kFailed);
}

TEST_F(AgentLockstepTest, ARebuiltNodeNotReadyAsksForAnotherRebuild) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  p.rebuilt = true;
  m.emplace(s, p, out, now);
  m->on_matching({true, false, 0, {false}, false});
  EXPECT_EQ(m->poll(now + s.dds.ready_timeout + 0.1).outcome, Outcome::kRebuild);
  EXPECT_TRUE(out.logged("still unmatched: plant command reader;"));
}

// The start-up check follows the graph: UAV 2 here receives from UAVs 1 and 3 and sends to 1, 3 and 4.
class AgentMatchingTest : public AgentLockstepTest {
 protected:
  AgentMatchingTest()
      : AgentLockstepTest("graph:\n  adjacency:\n    - [0, 1, 0, 0, 0, 1]\n    - [1, 0, 1, 0, 0, 0]\n"
                          "    - [0, 1, 0, 0, 0, 0]\n    - [0, 1, 1, 0, 0, 0]\n    - [0, 0, 0, 1, 0, 0]\n"
                          "    - [0, 0, 0, 0, 1, 0]\n") {}
  std::string unmatched(const AgentMatching& mt, bool rebuilt = false, bool monitor = true) {
    AgentLockstep::Params p;
    p.uav_id = 2;
    p.rebuilt = rebuilt;
    p.expect_monitor = monitor;
    return AgentLockstep(s, p, out, now).unmatched(mt);
  }
};

TEST_F(AgentMatchingTest, NamesEveryPeerTheGraphSaysIsMissing) {
  EXPECT_EQ(unmatched({true, true, 3, {true, true}, true}), "");
  EXPECT_EQ(unmatched({false, false, 0, {false, false}, false}),
            " plant state writer; plant command reader; out-neighbours 0/3; virtual error of UAV 1; virtual error of "
            "UAV 3; monitor;");
  EXPECT_EQ(unmatched({true, true, 2, {true, false}, true}), " out-neighbours 2/3; virtual error of UAV 3;");
  EXPECT_EQ(unmatched({true, true, 4, {true, true}, true}), "");  // a topic tool reading counts too
  EXPECT_EQ(unmatched({true, true, 3, {true}, true}), " virtual error of UAV 3;");  // an edge not reported
}

TEST_F(AgentMatchingTest, WithoutAMonitorExpectedNoneIsWaitedFor) {
  EXPECT_EQ(unmatched({true, true, 3, {true, true}, false}, false, false), "");
  EXPECT_EQ(unmatched({true, true, 3, {true, true}, false}, false, true), " monitor;");
}

TEST_F(AgentMatchingTest, ARebuiltNodeWaitsForThePlantOnly) {
  EXPECT_EQ(unmatched({true, true, 0, {false, false}, false}, true), "");
  EXPECT_EQ(unmatched({false, true, 0, {false, false}, false}, true), " plant state writer;");
}

TEST_F(AgentMatchingTest, MatchedTheMachineSettlesAndIsReady) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  m->on_matching({true, true, 2, {true, true}, true});
  m->on_plant_phase(PlantPhase::kWaiting, now);
  m->poll(now + 0.5);
  EXPECT_EQ(m->phase(), AgentPhase::kStarting);
  m->on_matching({true, true, 3, {true, true}, true});
  m->poll(now + 0.6);
  m->poll(now + 0.9);
  EXPECT_EQ(m->phase(), AgentPhase::kReady);
}

TEST_F(AgentLockstepTest, AStepWaitsForTheNeighbourThenPublishesCommandAndNextError) {
  ready();
  m->on_state(state(0), now);
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  EXPECT_TRUE(out.commands.empty());  // UAV 1's error of step 0 is missing
  EXPECT_TRUE(m->waiting_for_errors());
  m->on_error(0, error_of_1(0), now);
  m->poll(now);
  ASSERT_EQ(out.commands.size(), 1u);
  EXPECT_EQ(out.commands[0].k, 0);
  EXPECT_FALSE(out.commands[0].repeat);
  ASSERT_EQ(out.errors.size(), 2u);
  EXPECT_EQ(out.errors[1].first.step, 1);
  // The error of step 1 repeats step 0's, so a lost sample is recovered from the next.
  ASSERT_TRUE(out.errors[1].first.previous.has_value());
  EXPECT_EQ(out.errors[1].first.previous->delta_x_bar, out.errors[0].first.error.delta_x_bar);
  EXPECT_EQ(m->steps(), 1u);
  EXPECT_EQ(m->next_step(), 1);
}

TEST_F(AgentLockstepTest, TheSameCommandsAsTheControllerRunAlone) {
  // The machine adds no math: UavAgent fed the same inputs gives the same motor forces.
  ready();
  UavAgent reference(s.agent_params(1), s.initial_state(1));
  for (std::int64_t k = 0; k < 5; ++k) {
    fly(k);
    auto& f = reference.neighbours();
    const auto w = f.want(0, k);
    f.deliver(0, w.step, error_of_1(k).error);
    const UavState measured = s.initial_state(1);
    const auto o = reference.step(k, &measured, true);
    ASSERT_EQ(out.commands.size(), static_cast<size_t>(k + 1));
    EXPECT_EQ(out.commands.back().forces, o.motor_forces) << "step " << k;
  }
}

TEST_F(AgentLockstepTest, ANeighbourSilentForHalfTheStepTimeoutIsMarkedLostAndNotWaitedFor) {
  ready();
  m->on_state(state(0), now);
  m->poll(now);
  EXPECT_TRUE(out.commands.empty());
  m->poll(now + 0.5 * s.dds.step_timeout - 0.01);
  EXPECT_TRUE(out.commands.empty());
  m->poll(now + 0.5 * s.dds.step_timeout + 0.01);
  ASSERT_EQ(out.commands.size(), 1u);
  EXPECT_TRUE(out.logged("no virtual error of step 0 from UAV 1"));
  EXPECT_EQ(m->report(now).edges[0].timeouts, 1u);
  // The next step does not wait for it: the command comes at once.
  now += 0.5 * s.dds.step_timeout + 0.02;
  m->on_state(state(1), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 2u);
  // Its next error brings it back: waited for again.
  m->on_error(0, error_of_1(2), now);
  EXPECT_TRUE(out.logged("UAV 1 is back"));
  m->on_state(state(2), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 3u);
  m->on_state(state(3), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 3u);  // waits for UAV 1's error of step 3
}

TEST_F(AgentLockstepTest, ANeighbourWhoseWriterIsNoLongerMatchedIsNotWaitedFor) {
  ready();  // start-up matching reported UAV 1's writer matched
  m->on_edge_writer(0, false);
  m->on_state(state(0), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 1u);
  EXPECT_EQ(m->report(now).edges[0].state, EdgeHealthState::kLost);
}

TEST_F(AgentLockstepTest, IdleAfterAnsweringItRepublishesCommandAndError) {
  ready();
  fly(0);
  ASSERT_EQ(out.commands.size(), 1u);
  const size_t errors = out.errors.size();
  // Nothing from the plant for longer than the repair time: the answer may have been lost.
  m->poll(now + 0.0005);
  EXPECT_EQ(out.commands.size(), 1u);
  m->poll(now + 0.01);
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_TRUE(out.commands[1].repeat);
  EXPECT_EQ(out.commands[1].k, 0);
  EXPECT_EQ(out.commands[1].forces, out.commands[0].forces);
  ASSERT_EQ(out.errors.size(), errors + 1);
  EXPECT_TRUE(out.errors.back().second);
  EXPECT_EQ(out.errors.back().first.step, 1);
  EXPECT_EQ(m->steps(), 1u);  // the controller did not run again
  EXPECT_EQ(m->repairs(), 1u);
}

TEST_F(AgentLockstepTest, AStateRepeatedByThePlantIsAnsweredAgainWithoutRunningTheController) {
  ready();
  fly(0);
  m->on_state(state(0), now);  // the plant did not get the command, and asks again
  m->poll(now);
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_TRUE(out.commands[1].repeat);
  EXPECT_EQ(out.commands[1].forces, out.commands[0].forces);
  EXPECT_EQ(m->steps(), 1u);
  EXPECT_EQ(m->invalid_inputs(), 0u);
  // A repeat that comes while the step is computed needs no answer of its own.
  m->on_state(state(1), now);
  m->poll(now);  // waits for UAV 1's error of step 1
  m->on_state(state(1), now);
  m->on_error(0, error_of_1(1), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 3u);
  EXPECT_FALSE(out.commands[2].repeat);
}

TEST_F(AgentLockstepTest, AnErrorLostOnTheEdgeIsRecoveredFromTheNextSample) {
  ready();
  fly(0);
  // UAV 1's error of step 1 is lost; the one of step 2 repeats it.
  m->on_error(0, error_of_1(2), now);
  m->on_state(state(1), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(m->recovered_errors(), 1u);
}

TEST_F(AgentLockstepTest, RejectsNonFiniteAndForeignSamplesAndCountsThem) {
  ready();
  StateSample bad = state(0);
  bad.state.x(0) = std::numeric_limits<double>::quiet_NaN();
  m->on_state(bad, now);
  StateSample other = state(0);
  other.uav_id = 5;
  m->on_state(other, now);
  ErrorSample e = error_of_1(0);
  e.error.delta_v_bar(1) = std::numeric_limits<double>::infinity();
  m->on_error(0, e, now);
  ErrorSample impostor = error_of_1(0);
  impostor.uav_id = 4;
  m->on_error(0, impostor, now);
  m->poll(now);
  EXPECT_EQ(m->invalid_inputs(), 4u);
  EXPECT_TRUE(out.logged("rejected a state sample (uav 2, step 0"));
  EXPECT_TRUE(out.logged("rejected a state sample (uav 5, step 0"));
  EXPECT_TRUE(out.logged("rejected a virtual error on UAV 1's topic (uav_id 1"));
  EXPECT_TRUE(out.logged("rejected a virtual error on UAV 1's topic (uav_id 4"));
  EXPECT_TRUE(out.commands.empty());
  fly(0);  // the real ones still work
  EXPECT_EQ(out.commands.size(), 1u);
}

TEST_F(AgentLockstepTest, AStateAfterAGapRestartsTheControllerThere) {
  ready();
  fly(0);
  m->on_error(0, error_of_1(7), now);
  m->on_state(state(7), now);
  m->poll(now);
  EXPECT_TRUE(out.logged("states of steps 1..6 never arrived"));
  EXPECT_TRUE(out.logged("rejoined at step 7"));
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(out.commands[1].k, 7);
  EXPECT_EQ(m->next_step(), 8);
}

TEST_F(AgentLockstepTest, JoiningARunningPlantStartsAtTheNewestStateAndWaitsForNobody) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  m->on_matching(all_matched());
  m->on_plant_phase(PlantPhase::kRunning, now);
  m->poll(now);
  EXPECT_TRUE(out.logged("the plant is running: rejoining the swarm"));
  EXPECT_TRUE(out.errors.empty());  // no error of step 0 for a swarm far past it
  m->on_state(state(500), now);
  m->on_state(state(501), now);
  m->poll(now);
  EXPECT_TRUE(out.logged("rejoined at step 501"));
  ASSERT_EQ(out.commands.size(), 1u);  // no neighbour waited for
  EXPECT_EQ(out.commands[0].k, 501);
}

TEST_F(AgentLockstepTest, ABacklogEndingInAgentLostIsSkipped) {
  ready();
  fly(0);
  for (std::int64_t k = 1; k <= 4; ++k) m->on_state(state(k, k == 4), now);
  m->on_error(0, error_of_1(4), now);
  m->poll(now);
  EXPECT_TRUE(out.logged("skipping 3 queued states (steps 1..3)"));
  EXPECT_EQ(out.commands.back().k, 4);
}

TEST_F(AgentLockstepTest, UnheardByThePlantForRebuildAfterItRebuilds) {
  ready();
  fly(0);
  std::int64_t k = 1;
  for (; now < 100.25 + s.dds.rebuild_after + 1.0; now += 0.5, ++k) {
    m->on_error(0, error_of_1(k), now);
    m->on_state(state(k, /*lost=*/true), now);
    const auto r = m->poll(now);
    if (r.outcome == Outcome::kRebuild) break;
  }
  EXPECT_TRUE(out.logged("the plant has not heard this agent's commands for"));
  EXPECT_EQ(out.statuses.back().phase, AgentPhase::kFailed);
}

TEST_F(AgentLockstepTest, NoStateForRebuildAfterRebuildsButTheFirstStateMayTakeTheReadyTimeout) {
  ready();
  const Seconds first_wait = std::max(s.dds.ready_timeout, 2.0 * s.dds.step_timeout);
  EXPECT_EQ(m->poll(now + first_wait - 0.1).outcome, Outcome::kContinue);
  const auto r = m->poll(now + first_wait + 0.1);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 4);
  // Once flying, rebuild_after without a state asks for a rebuild.
  out = Recorder();
  now = 100.0;
  ready();
  fly(0);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after - 0.1).outcome, Outcome::kContinue);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after + 0.1).outcome, Outcome::kRebuild);
  EXPECT_TRUE(out.logged("no state for step 1 from the plant for"));
}

TEST_F(AgentLockstepTest, JoiningAFlyingSwarmWithNoStateForRebuildAfterRebuilds) {
  // Given a fresh agent that hears nothing of the plant but its neighbour's error of step 500
  ready();
  m->on_error(0, error_of_1(500), now);
  // Then it does not wait the ready timeout: rebuild_after without a state asks for a rebuild
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after - 0.1).outcome, Outcome::kContinue);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after + 0.1).outcome, Outcome::kRebuild);
  EXPECT_TRUE(out.logged("no state for step 0 from the plant for"));
  // And one that hears the plant running likewise
  out = Recorder();
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  m->on_matching(all_matched());
  m->on_plant_phase(PlantPhase::kRunning, now);
  m->poll(now);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after + 0.1).outcome, Outcome::kRebuild);
  // And one matched that has not even had the plant's status (TRANSIENT_LOCAL: it comes with the match)
  out = Recorder();
  m.emplace(s, p, out, now);
  m->on_matching(all_matched());
  m->poll(now);
  now += 0.25;  // past the settling time
  m->poll(now);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after - 0.1).outcome, Outcome::kContinue);
  EXPECT_EQ(m->poll(now + s.dds.rebuild_after + 0.1).outcome, Outcome::kRebuild);
}

TEST_F(AgentLockstepTest, TheFinalStateEndsTheRunWith0) {
  ready();
  fly(0);
  StateSample last = state(1);
  last.final_step = true;
  m->on_state(last, now);
  const auto r = m->poll(now);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(out.statuses.back().phase, AgentPhase::kDone);
  // The diagnostics are sent once, just before the DONE status, not before the others.
  EXPECT_EQ(out.records_ended, std::vector<size_t>{out.statuses.size() - 1});
}

TEST_F(AgentLockstepTest, ThePlantDoneWithoutAFinalStateEndsAfterTwoSeconds) {
  ready();
  fly(0);
  m->on_plant_phase(PlantPhase::kDone, now);
  EXPECT_EQ(m->poll(now + 1.0).outcome, Outcome::kContinue);
  const auto r = m->poll(now + 3.1);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(out.logged("its final state never reached this agent"));
}

TEST_F(AgentLockstepTest, ThePlantFailedEndsWith1) {
  ready();
  fly(0);
  m->on_plant_phase(PlantPhase::kFailed, now);
  const auto r = m->poll(now);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 1);
}

TEST_F(AgentLockstepTest, AControllerThatDivergesEndsTheAgentWith3AndSaysSo) {
  // Given a finite state the controller cannot answer finitely (1e308 m/s: its command overflows), Then
  // the agent ends at once with exit 3 and a DIVERGED status (the plant then ends the run), instead of
  // answering every repeat of that state with another invalid command.
  ready();
  fly(0);
  StateSample st = state(1);
  st.state.v(0) = 1e308;
  m->on_error(0, error_of_1(1), now);
  m->on_state(st, now);
  const auto r = m->poll(now);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(out.statuses.back().phase, AgentPhase::kDiverged);
  EXPECT_EQ(out.records_ended, std::vector<size_t>{out.statuses.size() - 1});
  EXPECT_TRUE(out.logged("diverged: UAV 2: no valid command at step 1 (t = 0.001000 s): non-finite command"));
  EXPECT_EQ(out.commands.size(), 1u);  // step 0's only
}

TEST_F(AgentLockstepTest, AWriterNeverMatchedIsWaitedForAndOneUnmatchedInADrainIsLost) {
  AgentLockstep::Params p;
  p.uav_id = 2;
  m.emplace(s, p, out, now);
  // An unmatch without a match before it is not taken as gone: its sample leaves the edge ALIVE.
  m->on_edge_writer(0, false);
  m->on_matching({true, true, 1, {false}, true});
  m->on_error(0, error_of_1(0), now);
  EXPECT_EQ(m->report(now).edges[0].state, EdgeHealthState::kAlive);
  // Matched once (here by the start-up check, as a writer matched before the node listened would be),
  // then unmatched in a drain that also brings its last error: LOST, and not waited for.
  m->on_matching(all_matched());
  AgentDrain d;
  d.errors.emplace_back(0, error_of_1(0));
  d.edge_events.push_back({0, false});
  m->on_drain(d, now);
  EXPECT_EQ(m->report(now).edges[0].state, EdgeHealthState::kLost);
  // Matched again (a restarted neighbour): ALIVE once its errors come.
  AgentDrain back;
  back.edge_events.push_back({0, true});
  back.errors.emplace_back(0, error_of_1(1));
  m->on_drain(back, now);
  EXPECT_EQ(m->report(now).edges[0].state, EdgeHealthState::kAlive);
}

TEST_F(AgentLockstepTest, WithNothingFromANeighbourItsEdgeGoesStaleThenLostByAge) {
  ready();
  m->on_error(0, error_of_1(0), now);
  EXPECT_EQ(m->report(now + s.dds.edge_stale_after - 0.01).edges[0].state, EdgeHealthState::kAlive);
  EXPECT_EQ(m->report(now + s.dds.edge_stale_after + 0.01).edges[0].state, EdgeHealthState::kStale);
  EXPECT_EQ(m->report(now + s.dds.edge_lost_after + 0.01).edges[0].state, EdgeHealthState::kLost);
}

TEST_F(AgentLockstepTest, ADrainFilesStatesAndThePlantPhaseBeforeErrors) {
  ready();
  AgentDrain d;
  d.errors.emplace_back(0, error_of_1(0));
  d.states.push_back(state(0));
  d.plant.push_back(PlantPhase::kRunning);
  m->on_drain(d, now);
  m->poll(now);
  ASSERT_EQ(out.commands.size(), 1u);  // the whole step came in one drain
  EXPECT_EQ(out.commands[0].k, 0);
}

TEST_F(AgentLockstepTest, StatusTwiceASecondWithEdgeHealth) {
  ready();
  fly(0);
  const size_t before = out.statuses.size();
  m->poll(now + 0.6);
  ASSERT_GT(out.statuses.size(), before);
  const AgentReport& r = out.statuses.back();
  EXPECT_EQ(r.phase, AgentPhase::kRunning);
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_EQ(r.edges[0].from_uav, 1);
  EXPECT_EQ(r.edges[0].received, 1u);
  EXPECT_EQ(r.steps, 1u);
  EXPECT_EQ(r.next_step, 1);
}

// Real time: never waits for a neighbour; takes the newest error of a step <= the wanted one.
class AgentLockstepRealTime : public AgentLockstepTest {
 protected:
  AgentLockstepRealTime() : AgentLockstepTest("dds: {realtime: true}\n") {}
};

TEST_F(AgentLockstepRealTime, NeverWaitsForNeighbours) {
  ready();
  m->on_state(state(0), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 1u);
  m->on_error(0, error_of_1(0), now);
  m->on_state(state(1), now);
  m->poll(now);
  EXPECT_EQ(out.commands.size(), 2u);
}

TEST(RepairTimer, FollowsTheMeasuredStepTimeWithinItsBounds) {
  RepairTimer t(0.002, 0.05, 4.0);
  EXPECT_DOUBLE_EQ(t.after(), 0.008);  // starts at 4 x min
  for (int i = 0; i < 500; ++i) t.sample(0.0001);
  EXPECT_DOUBLE_EQ(t.after(), 0.002);  // never below min
  for (int i = 0; i < 500; ++i) t.sample(0.004);
  EXPECT_NEAR(t.after(), 0.016, 1e-4);
  t.sample(10.0);  // a stall is not a step time
  EXPECT_NEAR(t.after(), 0.016, 1e-4);
  for (int i = 0; i < 500; ++i) t.sample(0.04);
  EXPECT_DOUBLE_EQ(t.after(), 0.05);  // never above max
}

TEST(RepairTimer, RepairsSoonerWhileRepairsAreNeededAndCalmsDownAfter) {
  RepairTimer t(0.002, 0.05, 4.0);  // lossy: 2.5 x the mean, at least 1 ms
  for (int i = 0; i < 500; ++i) t.sample(0.0003);
  EXPECT_FALSE(t.lossy());
  EXPECT_DOUBLE_EQ(t.after(), 0.002);
  // A few late answers (a stall of the machine) are not a lossy link.
  for (int i = 0; i < 4; ++i) t.repaired();
  EXPECT_FALSE(t.lossy()) << t.loss_share();
  for (int i = 0; i < 300; ++i) t.sample(0.0003);
  EXPECT_LT(t.loss_share(), 0.003);
  // One step in five needs a repair (10 % loss on a link a step crosses twice): lossy within 60 events.
  int entered = -1;
  for (int i = 0; i < 500 && entered < 0; ++i) {
    if (i % 5 == 0)
      t.repaired();
    else
      t.sample(0.0003);
    if (t.lossy()) entered = i;
  }
  ASSERT_GE(entered, 0);
  EXPECT_LT(entered, 60);
  EXPECT_DOUBLE_EQ(t.after(), 0.001);  // 2.5 x 0.3 ms is under the lossy floor
  for (int i = 0; i < 500; ++i) t.sample(0.0008);
  EXPECT_FALSE(t.lossy());  // calm again once the share fell under 2 %
  EXPECT_NEAR(t.after(), 0.0032, 1e-4);
  // Hysteresis: lossy from above 5 % until below 2 %, so a share in between keeps the regime.
  for (int i = 0; i < 40; ++i) t.repaired();
  ASSERT_TRUE(t.lossy());
  int left = -1;
  for (int i = 0; i < 1000 && left < 0; ++i) {
    t.sample(0.0008);
    if (!t.lossy()) left = i;
  }
  EXPECT_GT(left, 0);
  EXPECT_LT(t.loss_share(), RepairTimer::kLeaveLossy);
  EXPECT_GT(t.loss_share(), (1.0 - RepairTimer::kLossWeight) * RepairTimer::kLeaveLossy - 1e-12);
}

TEST(RecordBatch, FlushesByCountOrAge) {
  RecordBatch b(3, 0.05);
  EXPECT_FALSE(b.due(0.0));
  b.added(1.0);
  b.added(1.01);
  EXPECT_FALSE(b.due(1.02));
  EXPECT_TRUE(b.due(1.051));  // the oldest is 50 ms old
  EXPECT_DOUBLE_EQ(b.deadline(), 1.05);
  b.added(1.02);
  EXPECT_TRUE(b.due(1.02));  // three steps
  b.flushed();
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(RecordBatch::steps_for(600), 27u);
  EXPECT_EQ(RecordBatch::steps_for(100000), 1u);
  EXPECT_EQ(RecordBatch::steps_for(10), 32u);
}

}  // namespace
}  // namespace hfc::agents
