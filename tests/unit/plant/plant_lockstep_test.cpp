// PlantLockstep with a fake clock: every rule of the plant's side of the protocol, without DDS.
#include "plant/plant_lockstep.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"

namespace hfc::plant {
namespace {

using Outcome = PlantLockstep::Outcome;

Scenario paper(const std::string& extra = "") {
  return parse_scenario("extends: " + std::string(HFC_SOURCE_DIR) + "/config/paper.yaml\n"
                        "simulation: {duration: 0.01}\n" + extra, "test.yaml");
}

struct Recorder : PlantLockstep::Outputs {
  std::vector<std::pair<StateOut, bool>> states;
  std::vector<TelemetryOut> steps;
  std::vector<PlantReport> statuses;
  std::vector<std::string> logs;
  void state(const StateOut& s, bool repeat) override { states.emplace_back(s, repeat); }
  void telemetry(const TelemetryOut& t) override { steps.push_back(t); }
  void status(const PlantReport& r) override { statuses.push_back(r); }
  void log(LogLevel, const std::string& m) override { logs.push_back(m); }
  bool logged(const std::string& what) const {
    for (const auto& l : logs)
      if (l.find(what) != std::string::npos) return true;
    return false;
  }
  std::vector<StateOut> states_of_step(std::int64_t k) const {
    std::vector<StateOut> v;
    for (const auto& [s, repeat] : states)
      if (s.step == k) v.push_back(s);
    return v;
  }
};

ParticipantId who(int n) {
  ParticipantId id{};
  id[0] = static_cast<std::uint8_t>(n);
  return id;
}

class PlantLockstepTest : public testing::Test {
 protected:
  explicit PlantLockstepTest(const std::string& extra = "") : s(paper(extra)) {}

  PlantMatching all_matched() const {
    PlantMatching mt;
    mt.state_reader.assign(6, true);
    mt.command_writers = 6;
    mt.monitor = true;
    return mt;
  }
  /// Every agent READY from participant who(i), everything matched: the run starts.
  PlantLockstep& running() {
    m.emplace(s, PlantLockstep::Params{}, out, now);
    for (int i = 1; i <= 6; ++i) m->on_agent_status(i, who(i), AgentPhase::kReady, 1000 + i, now);
    m->on_matching(all_matched());
    m->poll(now);
    return *m;
  }
  void command(int uav, std::int64_t k, double f = 5.0, int from = 0) {
    m->on_command(uav, uav, k, Vec4::Constant(f), who(from ? from : uav), now);
  }
  void all_commands(std::int64_t k) {
    for (int i = 1; i <= 6; ++i) command(i, k);
  }
  std::uint64_t rejected(CommandReject r) const { return m->report(m->phase()).rejected[static_cast<int>(r)]; }
  /// Polls every 10 ms up to `to` (a real node polls every few ms; a longer gap means it was stopped).
  PlantLockstep::Result advance(Seconds to) {
    for (;; now = std::min(to, now + 0.01)) {
      const PlantLockstep::Result r = m->poll(now);
      if (r.outcome != Outcome::kContinue || now >= to) return r;
    }
  }

  Scenario s;
  Recorder out;
  std::optional<PlantLockstep> m;
  Seconds now = 50.0;
};

TEST_F(PlantLockstepTest, WaitsForEveryAgentAndNamesTheMissingOnes) {
  m.emplace(s, PlantLockstep::Params{}, out, now);
  for (int i = 1; i <= 5; ++i) m->on_agent_status(i, who(i), AgentPhase::kReady, i, now);
  m->on_matching(all_matched());
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  EXPECT_TRUE(out.states.empty());
  const auto r = advance(now + s.dds.ready_timeout + 0.1);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_TRUE(out.logged("not ready after 30 s: UAV 6 (no agent);"));
  EXPECT_EQ(out.statuses.back().phase, PlantPhase::kFailed);
  EXPECT_EQ(out.statuses.back().message, "not ready: UAV 6 (no agent);");
}

TEST_F(PlantLockstepTest, AnAgentWhoseControllerDivergedEndsTheRunAsDiverged) {
  // Given a run at step 3, When UAV 2's agent says DIVERGED (its controller's command was not finite),
  // Then the plant ends at once with exit 3 and a FAILED status whose message names it as hfc_sim does;
  // the steps already integrated stay recorded.
  running();
  for (std::int64_t k = 0; k < 3; ++k) {
    all_commands(k);
    m->poll(now);
  }
  ASSERT_EQ(m->steps(), 3);
  m->on_agent_status(2, who(2), AgentPhase::kDiverged, 1002, now);
  const auto r = m->poll(now);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(out.statuses.back().phase, PlantPhase::kFailed);
  EXPECT_EQ(out.statuses.back().message, "diverged: UAV 2: no valid command at step 3 (t = 0.003000 s): non-finite command");
  EXPECT_EQ(out.steps.size(), 3u);
}

TEST_F(PlantLockstepTest, ADivergedStatusFromAnImpostorEndsNothing) {
  running();
  m->on_agent_status(2, who(9), AgentPhase::kDiverged, 999, now);  // not UAV 2's agent
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  all_commands(0);
  m->poll(now);
  EXPECT_EQ(m->steps(), 1);
}

TEST_F(PlantLockstepTest, NotReadyNamesAgentsNotReadyUnmatchedReadersAndTheMonitor) {
  m.emplace(s, PlantLockstep::Params{}, out, now);
  for (int i = 1; i <= 6; ++i) m->on_agent_status(i, who(i), i == 2 ? AgentPhase::kStarting : AgentPhase::kReady, i, now);
  PlantMatching mt = all_matched();
  mt.state_reader[3] = false;
  mt.command_writers = 5;
  mt.monitor = false;
  m->on_matching(mt);
  advance(now + s.dds.ready_timeout + 0.1);
  EXPECT_TRUE(out.logged("UAV 2 (agent not ready); UAV 4 (state reader not matched); command writers matched 5/6; monitor;"));
}

TEST_F(PlantLockstepTest, BatchedMatchingWaitsForAReaderAndAWriterPerAgentParticipant) {
  // Given dds.batched_lockstep with the 6 agents in 2 participants (UAVs 1-3 in who(1), 4-6 in who(2)),
  // When the state batch has 1 reader and the command batch 2 writers, Then the run does not start and
  // the plant names every UAV's state reader; When both have 2, Then it starts.
  m.emplace(s, PlantLockstep::Params{}, out, now);
  for (int i = 1; i <= 6; ++i) m->on_agent_status(i, who(i <= 3 ? 1 : 2), AgentPhase::kReady, 1000 + i, now);
  PlantMatching mt;
  mt.batched = true;
  mt.state_batch_readers = 1;
  mt.command_batch_writers = 2;
  m->on_matching(mt);
  advance(now + 1.0);
  EXPECT_TRUE(out.states.empty());
  mt.state_batch_readers = 2;
  m->on_matching(mt);
  m->poll(now);
  EXPECT_EQ(out.states_of_step(0).size(), 6u);
}

TEST_F(PlantLockstepTest, BatchedMatchingCountsOnlyUavsWhoseAgentIsKnown) {
  // Given batches matched by 2 readers and 2 writers, When UAV 6's agent has sent no status, Then UAV 6 is
  // named, as without batches: "no agent" (its links cannot be matched to a participant not heard of).
  m.emplace(s, PlantLockstep::Params{}, out, now);
  for (int i = 1; i <= 5; ++i) m->on_agent_status(i, who(i <= 3 ? 1 : 2), AgentPhase::kReady, 1000 + i, now);
  PlantMatching mt;
  mt.batched = true;
  mt.state_batch_readers = 2;
  mt.command_batch_writers = 1;  // one of the two participants' command writers is not matched yet
  m->on_matching(mt);
  advance(now + s.dds.ready_timeout + 0.1);
  EXPECT_TRUE(out.logged("UAV 6 (no agent); command writers matched 0/6;")) << out.logs.back();
}

TEST_F(PlantLockstepTest, AStepPublishesEveryStateCollectsEveryCommandAndIntegrates) {
  running();
  ASSERT_EQ(out.states_of_step(0).size(), 6u);
  EXPECT_EQ(out.statuses.back().phase, PlantPhase::kRunning);
  for (int i = 1; i <= 5; ++i) command(i, 0);
  m->poll(now);
  EXPECT_EQ(m->steps(), 0);  // UAV 6's command is missing
  EXPECT_EQ(m->awaited(), 1);
  command(6, 0);
  m->poll(now);
  EXPECT_EQ(m->steps(), 1);
  ASSERT_EQ(out.steps.size(), 1u);
  EXPECT_EQ(out.steps[0].step, 0);
  EXPECT_EQ(out.steps[0].uavs[2].applied, Vec4::Constant(5.0));
  EXPECT_EQ(out.steps[0].uavs[2].mode, CommandMode::kFresh);
  EXPECT_EQ(out.states_of_step(1).size(), 6u);
  EXPECT_TRUE(out.states_of_step(1)[0].command_applied);
}

TEST_F(PlantLockstepTest, CommandsFromAnotherParticipantAreImpostors) {
  running();
  command(3, 0, 5.0, /*from=*/9);
  m->on_command(2, 4, 0, Vec4::Constant(5.0), who(2), now);  // on UAV 2's topic, for UAV 4
  all_commands(0);
  m->poll(now);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 2u);
  EXPECT_EQ(m->steps(), 1);
}

TEST_F(PlantLockstepTest, ValidatesEveryCommand) {
  running();
  m->on_command(1, 1, 0, Vec4(std::numeric_limits<double>::quiet_NaN(), 1, 1, 1), who(1), now);
  m->on_command(1, 99, 0, Vec4::Constant(5.0), who(1), now);
  command(2, 100000);
  command(3, 0, 10.0 * s.faults.max_motor_force);
  all_commands(0);
  m->poll(now);
  EXPECT_EQ(rejected(CommandReject::kNonFinite), 1u);
  EXPECT_EQ(rejected(CommandReject::kUnknownUav), 1u);
  EXPECT_EQ(rejected(CommandReject::kFutureStep), 1u);
  EXPECT_EQ(rejected(CommandReject::kForceLimit), 1u);
}

TEST_F(PlantLockstepTest, APastCommandFromItsAgentIsADuplicateAndFromAnotherIsCounted) {
  running();
  all_commands(0);
  m->poll(now);
  command(4, 0);           // a repeat: nothing happens
  command(4, 0, 5.0, 8);   // a past step from somebody else
  all_commands(1);
  m->poll(now);
  EXPECT_EQ(rejected(CommandReject::kPastStep), 1u);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 0u);
}

TEST_F(PlantLockstepTest, ASecondClaimantTakesOverOnlyOnceTheFirstIsSilent) {
  running();
  m->on_agent_status(3, who(30), AgentPhase::kRunning, 777, now);
  EXPECT_TRUE(out.logged("ignored a status claiming UAV 3 from a second participant (pid 777)"));
  command(3, 0, 5.0, 30);
  all_commands(0);
  m->poll(now);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 1u);
  // The first is silent for edge_lost_after: the new one takes over.
  now += s.dds.edge_lost_after + 0.1;
  m->on_agent_status(3, who(30), AgentPhase::kRunning, 777, now);
  EXPECT_TRUE(out.logged("UAV 3: a new agent process (pid 777) takes over"));
  for (int i = 1; i <= 6; ++i) command(i, 1, 5.0, i == 3 ? 30 : i);
  m->poll(now);
  EXPECT_EQ(m->steps(), 2);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 1u);
}

TEST_F(PlantLockstepTest, AStatusClaimingAnotherUavOnAUavsStatusTopicCountsForNeither) {
  // Given a run at step 1, When UAV 3's status topic carries a DIVERGED status claiming UAV 2, from UAV 3's
  // own participant, Then it ends nothing and UAV 2 keeps its agent; the same status on UAV 2's topic would.
  running();
  all_commands(0);
  m->poll(now);
  PlantDrain d;
  d.statuses.push_back({3, 2, who(3), AgentPhase::kDiverged, 1003});
  m->on_drain(d, now);
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  all_commands(1);
  m->poll(now);
  EXPECT_EQ(m->steps(), 2);
  d.statuses = {{2, 2, who(2), AgentPhase::kDiverged, 1002}};
  m->on_drain(d, now);
  EXPECT_EQ(m->poll(now).exit_code, 3);
}

TEST_F(PlantLockstepTest, ADrainFilesStatusesBeforeCommandsSoARestartedAgentsFirstCommandIsItsOwn) {
  running();
  all_commands(0);
  m->poll(now);
  for (int i = 1; i <= 5; ++i) command(i, 1);
  // UAV 6's agent was restarted (a new participant, its old one done): its status and its first command
  // come in one drain, the command taken first.
  m->on_agent_status(6, who(6), AgentPhase::kDone, 1006, now);
  PlantDrain d;
  d.commands.push_back({6, 6, 1, Vec4::Constant(5.0), who(16)});
  d.statuses.push_back({6, 6, who(16), AgentPhase::kRunning, 2006});
  m->on_drain(d, now);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 0u);
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  EXPECT_EQ(m->steps(), 2);  // step 1 complete: the command counted
  // Fed in the order taken, the same command would have been an impostor's.
  all_commands(2);
  m->poll(now);
  m->on_agent_status(6, who(16), AgentPhase::kDone, 2006, now);
  for (int i = 1; i <= 5; ++i) command(i, 3);
  m->on_command(6, 6, 3, Vec4::Constant(5.0), who(26), now);
  m->on_agent_status(6, who(26), AgentPhase::kRunning, 3006, now);
  EXPECT_EQ(rejected(CommandReject::kImpostor), 1u);
}

TEST_F(PlantLockstepTest, AnAgentThatSaysItIsDoneMayBeReplacedAtOnce) {
  running();
  m->on_agent_status(5, who(5), AgentPhase::kFailed, 5, now);
  m->on_agent_status(5, who(50), AgentPhase::kReady, 55, now);
  EXPECT_TRUE(out.logged("UAV 5: a new agent process (pid 55) takes over"));
}

TEST_F(PlantLockstepTest, ASilentAgentIsHeldAndThenNotWaitedForUntilItSendsAgain) {
  running();
  const Seconds start = now;
  for (int i = 1; i <= 5; ++i) command(i, 0);
  advance(start + s.dds.step_timeout - 0.1);
  EXPECT_EQ(m->steps(), 0);
  advance(start + s.dds.step_timeout + 0.1);
  EXPECT_EQ(m->steps(), 1);
  EXPECT_TRUE(out.logged("step 0: no command within 10.0 s from UAV(s) 6"));
  EXPECT_EQ(out.steps.back().uavs[5].mode, CommandMode::kHeld);
  EXPECT_TRUE(out.steps.back().uavs[5].agent_lost);
  EXPECT_TRUE(out.states_of_step(1)[5].agent_lost);
  for (int i = 1; i <= 5; ++i) command(i, 1);
  m->poll(now);
  EXPECT_EQ(m->steps(), 2);  // UAV 6 not waited for
  // It sends again (its command of an old step, from its own participant): it is waited for again, from
  // the step being collected on (it catches up by skipping its backlog).
  command(6, 0);
  for (int i = 1; i <= 5; ++i) command(i, 2);
  m->poll(now);
  EXPECT_EQ(m->steps(), 2);
  command(6, 2);
  m->poll(now);
  EXPECT_EQ(m->steps(), 3);
  EXPECT_TRUE(out.logged("step 2: a lost agent sends commands again"));
  EXPECT_FALSE(out.steps.back().uavs[5].agent_lost);
}

TEST_F(PlantLockstepTest, IdleWaitingItRepublishesTheStatesOfTheMissingUavsOnly) {
  running();
  for (int i = 1; i <= 4; ++i) command(i, 0);
  m->poll(now + 0.001);
  EXPECT_EQ(out.states_of_step(0).size(), 6u);
  m->poll(now + 0.02);
  const auto st = out.states_of_step(0);
  ASSERT_EQ(st.size(), 8u);
  EXPECT_EQ(st[6].uav_id, 5);
  EXPECT_EQ(st[7].uav_id, 6);
  EXPECT_TRUE(out.states.back().second);  // marked as a repeat
  EXPECT_EQ(m->repairs(), 1u);
}

TEST_F(PlantLockstepTest, TimeThePlantDidNotRunIsNotTheAgentsTime) {
  running();
  const Seconds start = now;
  for (int i = 1; i <= 5; ++i) command(i, 0);
  advance(start + 1.0);
  // Stopped for 20 s (longer than the 10 s step timeout): the deadline moves by that time.
  now = start + 21.0;
  m->poll(now);
  EXPECT_EQ(m->steps(), 0);
  advance(start + s.dds.step_timeout + 20.0 - 0.1);
  EXPECT_EQ(m->steps(), 0);
  advance(start + s.dds.step_timeout + 20.0 + 0.1);
  EXPECT_EQ(m->steps(), 1);
}

TEST_F(PlantLockstepTest, TheEndPublishesFinalStatesAndDoneAndLingersUntilEveryAgentIsDone) {
  running();
  PlantLockstep::Result r;
  for (std::int64_t k = 0; k < 10; ++k) {
    all_commands(k);
    r = m->poll(now);
    EXPECT_EQ(r.outcome, Outcome::kContinue) << "step " << k;
  }
  const auto finals = out.states_of_step(10);
  ASSERT_EQ(finals.size(), 6u);
  for (const StateOut& f : finals) EXPECT_TRUE(f.final_step);
  EXPECT_EQ(out.statuses.back().phase, PlantPhase::kDone);
  EXPECT_EQ(m->phase(), PlantPhase::kDone);
  EXPECT_TRUE(out.logged("done: 10 steps"));
  EXPECT_EQ(out.steps.size(), 10u);
  EXPECT_NEAR(r.wake_at, now + 0.02, 1e-12);  // the final state is best effort: it is sent again

  // Agents 1-5 end; only UAV 6's final state is repeated, every 20 ms, flagged as a repeat.
  for (int i = 1; i <= 5; ++i) m->on_agent_status(i, who(i), AgentPhase::kDone, 1000 + i, now);
  out.states.clear();
  const Seconds until = now + 0.105;
  while (r.wake_at <= until) r = m->poll(now = r.wake_at);  // a node wakes when it is told to
  EXPECT_EQ(r.outcome, Outcome::kContinue);
  ASSERT_EQ(out.states.size(), 5u);  // at +20, +40, +60, +80, +100 ms
  for (const auto& [st, repeat] : out.states) {
    EXPECT_EQ(st.uav_id, 6);
    EXPECT_EQ(st.step, 10);
    EXPECT_TRUE(st.final_step);
    EXPECT_TRUE(repeat);
    EXPECT_EQ(st.state.x, finals[5].state.x);
  }
  // A status that is not UAV 6's owner's ends nothing; its owner's DONE ends the run at once.
  m->on_agent_status(6, who(9), AgentPhase::kDone, 99, now);
  EXPECT_EQ(m->poll(now).outcome, Outcome::kContinue);
  m->on_agent_status(6, who(6), AgentPhase::kDone, 1006, now);
  r = m->poll(now);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(m->poll(now + 1.0).exit_code, 0);
  EXPECT_FALSE(out.logged("no DONE"));
}

TEST_F(PlantLockstepTest, TheLingerEndsAfterTwoSecondsNamingTheAgentsThatNeverSaidDone) {
  running();
  for (std::int64_t k = 0; k < 10; ++k) {
    all_commands(k);
    m->poll(now);
  }
  for (int i : {1, 2, 4, 5}) m->on_agent_status(i, who(i), AgentPhase::kDone, 1000 + i, now);
  const Seconds done_at = now;
  // A DIVERGED agent after DONE is too late to change the run (its state was final).
  m->on_agent_status(3, who(3), AgentPhase::kDiverged, 1003, now);
  EXPECT_EQ(advance(done_at + 1.99).outcome, Outcome::kContinue);
  const auto r = advance(done_at + 2.5);
  EXPECT_EQ(r.outcome, Outcome::kExit);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NEAR(now, done_at + 2.0, 0.011);
  EXPECT_TRUE(out.logged("no DONE from the agent(s) of UAV(s) 3 6 within 2.0 s"));
  EXPECT_EQ(out.statuses.back().phase, PlantPhase::kDone);
}

TEST_F(PlantLockstepTest, AnEndedRunRepeatsItsExitCode) {
  running();
  m->on_agent_status(2, who(2), AgentPhase::kDiverged, 1002, now);
  EXPECT_EQ(m->poll(now).exit_code, 3);
  EXPECT_EQ(m->poll(now + 1.0).outcome, Outcome::kExit);
  EXPECT_EQ(m->poll(now + 1.0).exit_code, 3);
}

// Injected command-link losses are decisions: the plant never waits for those commands.
class PlantLockstepFaults : public PlantLockstepTest {
 protected:
  PlantLockstepFaults() : PlantLockstepTest("faults: {seed: 3, uavs: [{uav: 2, command: {drop: 1.0}}]}\n") {}
};

TEST_F(PlantLockstepFaults, AnInjectedDropIsNotWaitedFor) {
  running();
  for (int i = 1; i <= 6; ++i)
    if (i != 2) command(i, 0);
  m->poll(now);
  EXPECT_EQ(m->steps(), 1);
  EXPECT_EQ(out.steps[0].uavs[1].mode, CommandMode::kHeld);
  command(2, 0);  // it came after all: the decision stands, and it is no hostile one
  m->poll(now);
  EXPECT_EQ(out.statuses.back().rejected[static_cast<int>(CommandReject::kPastStep)], 0u);
}

class PlantLockstepRealTime : public PlantLockstepTest {
 protected:
  PlantLockstepRealTime() : PlantLockstepTest("dds: {realtime: true, rate_factor: 1.0}\n") {}
};

TEST_F(PlantLockstepRealTime, PacesStepsAndHoldsLateCommands) {
  running();
  all_commands(0);
  auto r = m->poll(now);
  EXPECT_EQ(m->steps(), 1);
  EXPECT_DOUBLE_EQ(r.wake_at, now + 0.001);  // step 1 starts at t0 + 1 ms
  r = m->poll(now + 0.0005);
  EXPECT_EQ(out.states_of_step(1).size(), 0u);
  m->poll(now + 0.001);
  EXPECT_EQ(out.states_of_step(1).size(), 6u);
  for (int i = 1; i <= 5; ++i) command(i, 1);
  m->poll(now + 0.0021);  // past step 1's deadline: UAV 6 is late
  EXPECT_EQ(m->steps(), 2);
  EXPECT_EQ(out.steps.back().uavs[5].mode, CommandMode::kHeld);
  EXPECT_EQ(out.steps.back().deadline_misses, 1u);
  EXPECT_FALSE(out.steps.back().uavs[5].agent_lost);  // real time never stops waiting for anyone
}

}  // namespace
}  // namespace hfc::plant
