// StepAssembler with a fake clock: the monitor's rules for complete, partial and missing steps, pauses,
// and the end of a run.
#include "monitor/step_assembler.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "monitor/record_builder.hpp"

namespace hfc::monitor {
namespace {

using Outcome = StepAssembler::Outcome;

constexpr int kN = 3;

TelemetryStep telemetry(std::int64_t k, std::vector<char> lost = {}) {
  TelemetryStep t;
  t.step = k;
  t.t = 0.001 * static_cast<double>(k);
  t.uavs.resize(kN);
  for (int i = 0; i < kN; ++i) t.uavs[static_cast<size_t>(i)].state.x(0) = static_cast<double>(k);
  t.agent_lost = lost.empty() ? std::vector<char>(kN, 0) : lost;
  return t;
}

ControllerSide diag(std::int64_t k, int uav) {
  ControllerSide c;
  c.thrust = static_cast<double>(100 * uav + k);
  return c;
}

class StepAssemblerTest : public testing::Test {
 protected:
  StepAssemblerTest() : a({kN, 1000, 10.0, 30.0}, now) {}
  void whole(std::int64_t k) {
    a.on_telemetry(telemetry(k));
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  }
  /// Polls every 5 ms up to `to`; returns every step handed out, and the last result.
  std::vector<std::int64_t> advance(Seconds to, StepAssembler::Result* last = nullptr) {
    std::vector<std::int64_t> got;
    for (;; now = std::min(to, now + 0.005)) {
      StepAssembler::Result r = a.poll(now);
      for (const auto& s : r.steps) got.push_back(s.telemetry.step);
      if (last) *last = r;
      if (r.outcome != Outcome::kContinue || now >= to) return got;
    }
  }
  Seconds now = 10.0;
  StepAssembler a;
};

TEST_F(StepAssemblerTest, HandsOutCompleteStepsInOrderWhateverOrderTheyCameIn) {
  // Each writer's samples come in order (RELIABLE), the writers' in any order: UAV 1's agent a batch
  // ahead of the plant's telemetry, UAVs 2 and 3 behind it.
  for (std::int64_t k = 0; k <= 2; ++k) a.on_diagnostics(1, k, diag(k, 1));
  EXPECT_TRUE(a.poll(now).steps.empty());  // no telemetry yet
  for (std::int64_t k = 0; k <= 2; ++k) a.on_telemetry(telemetry(k));
  EXPECT_TRUE(a.poll(now).steps.empty());  // UAVs 2 and 3 have sent nothing yet
  for (int i = kN; i >= 2; --i)
    for (std::int64_t k = 0; k <= 1; ++k) a.on_diagnostics(i, k, diag(k, i));
  const auto r = a.poll(now);
  ASSERT_EQ(r.steps.size(), 2u);  // step 2 lacks two agents' diagnostics
  EXPECT_EQ(r.steps[0].telemetry.step, 0);
  EXPECT_EQ(r.steps[1].telemetry.step, 1);
  EXPECT_DOUBLE_EQ(r.steps[1].diag[2]->thrust, 301.0);
  EXPECT_FALSE(r.steps[1].partial);
  EXPECT_EQ(a.next_step(), 2);
}

TEST_F(StepAssemblerTest, DiagnosticsClaimingAnotherUavThanTheirTopicsCompleteNothing) {
  a.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) {
    if (i != 2) {
      EXPECT_TRUE(a.on_diagnostics(i, i, 0, diag(0, i)));
    }
  }
  EXPECT_FALSE(a.on_diagnostics(3, 2, 0, diag(0, 2)));  // UAV 2's, on UAV 3's topic
  EXPECT_EQ(a.foreign_diagnostics(), 1u);
  EXPECT_TRUE(a.poll(now).steps.empty());  // step 0 still lacks UAV 2's own diagnostics
  EXPECT_TRUE(a.on_diagnostics(2, 2, 0, diag(0, 2)));
  const auto r = a.poll(now);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_DOUBLE_EQ(r.steps[0].diag[1]->thrust, 200.0);
}

TEST_F(StepAssemblerTest, AStepIsCompleteWithoutTheDiagnosticsOfALostAgent) {
  a.on_telemetry(telemetry(0, {0, 1, 0}));
  a.on_diagnostics(1, 0, diag(0, 1));
  a.on_diagnostics(3, 0, diag(0, 3));
  const auto r = a.poll(now);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_FALSE(r.steps[0].diag[1].has_value());
  EXPECT_FALSE(r.steps[0].partial);  // nothing was given up: the plant did not wait for UAV 2 either
}

TEST_F(StepAssemblerTest, StuckForAStepTimeoutItRecordsWithoutDiagnosticsThatNeverCame) {
  // Step 1's diagnostics of UAVs 2 and 3 never come, and those agents send nothing later: they may still
  // come until the monitor is stuck.
  whole(0);
  a.on_telemetry(telemetry(1));
  a.on_diagnostics(1, 1, diag(1, 1));
  a.on_telemetry(telemetry(2));
  a.on_diagnostics(1, 2, diag(2, 1));
  EXPECT_EQ(advance(now + 9.9), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(advance(now + 0.2), (std::vector<std::int64_t>{1}));  // step 2 has no later telemetry yet
  EXPECT_EQ(a.partial_steps(), 1u);
  EXPECT_EQ(a.partial_ranges(), (std::vector<std::pair<std::int64_t, std::int64_t>>{{1, 2}}));
  EXPECT_TRUE(a.gaps().empty());
}

TEST_F(StepAssemblerTest, DiagnosticsAWriterHasPassedAreGivenUpAtOnce) {
  // Each agent's diagnostics arrive in order (RELIABLE): once UAVs 2 and 3 have sent step 2's, their
  // step 1's never come, and step 1 is recorded without them at once.
  whole(0);
  a.on_telemetry(telemetry(1));
  a.on_diagnostics(1, 1, diag(1, 1));
  EXPECT_EQ(a.poll(now).steps.size(), 1u);  // step 0; step 1's may still come
  whole(2);
  StepAssembler::Result r = a.poll(now);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_TRUE(r.steps[0].partial);
  EXPECT_FALSE(r.steps[0].diag[1].has_value());
  EXPECT_DOUBLE_EQ(r.steps[0].diag[0]->thrust, 101.0);
  EXPECT_FALSE(r.steps[1].partial);
  EXPECT_EQ(r.partial, 1u);
  // Step 3 lacks UAV 3's, and UAV 3 has sent nothing later: it is waited for, although UAVs 1 and 2 have
  // moved on, until UAV 3 sends step 4's.
  for (std::int64_t k = 3; k <= 4; ++k) {
    a.on_telemetry(telemetry(k));
    a.on_diagnostics(1, k, diag(k, 1));
    a.on_diagnostics(2, k, diag(k, 2));
  }
  EXPECT_TRUE(a.poll(now + 1.0).steps.empty());
  a.on_diagnostics(3, 4, diag(4, 3));
  r = a.poll(now + 1.0);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_TRUE(r.steps[0].partial);
  EXPECT_FALSE(r.steps[1].partial);
  EXPECT_EQ(a.partial_ranges(), (std::vector<std::pair<std::int64_t, std::int64_t>>{{1, 2}, {3, 4}}));
  EXPECT_TRUE(a.gaps().empty());
  // Diagnostics from before the next step count as the writer's progress, and are not kept.
  a.on_diagnostics(1, 2, diag(2, 1));
  EXPECT_EQ(a.pending(), 0u);
}

TEST_F(StepAssemblerTest, StepsWithoutTelemetryBeforeALaterStepsTelemetryAreAGapAtOnce) {
  // The telemetry arrives in order (RELIABLE, one writer): with step 5's here, steps 1..4 never come (the
  // monitor was paused past the lease, or rebuilt): a gap at once, not after a step timeout.
  whole(0);
  for (std::int64_t k = 5; k < 8; ++k) whole(k);
  a.on_diagnostics(1, 3, diag(3, 1));  // a stray diagnostics sample inside the gap
  StepAssembler::Result r = a.poll(now);
  std::vector<std::int64_t> got;
  for (const auto& st : r.steps) got.push_back(st.telemetry.step);
  EXPECT_EQ(got, (std::vector<std::int64_t>{0, 5, 6, 7}));
  EXPECT_EQ(r.gaps, (std::vector<std::pair<std::int64_t, std::int64_t>>{{1, 5}}));
  EXPECT_EQ(a.gaps(), r.gaps);
  EXPECT_EQ(a.recorded(), 4u);
  EXPECT_EQ(a.pending(), 0u);  // nothing of the gap is kept
  EXPECT_EQ(a.partial_steps(), 0u);
}

TEST_F(StepAssemblerTest, ASecondTelemetryWritersLaterStepMakesNoGap) {
  // The plant's writer (1) has sent step 0.  A second writer on the topic (2: a forged sample, or a stray
  // second plant, without DDS Security) sends step 500: the plant's steps 1..499 are not given up for it.
  auto from = [](std::int64_t k, std::uint64_t writer) {
    TelemetryStep t = telemetry(k);
    t.writer = writer;
    return t;
  };
  auto diags = [this](std::int64_t k) {
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  };
  a.on_telemetry(from(0, 1));
  diags(0);
  a.on_telemetry(from(500, 2));
  EXPECT_EQ(a.poll(now).steps.size(), 1u);
  for (std::int64_t k = 1; k <= 2; ++k) {
    a.on_telemetry(from(k, 1));
    diags(k);
  }
  EXPECT_EQ(advance(now + 1.0), (std::vector<std::int64_t>{1, 2}));
  EXPECT_TRUE(a.gaps().empty());
  // The plant's own step 4, its step 3 lost: that is a gap at once.
  a.on_telemetry(from(4, 1));
  diags(4);
  StepAssembler::Result r = a.poll(now + 1.0);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].telemetry.step, 4);
  EXPECT_EQ(r.gaps, (std::vector<std::pair<std::int64_t, std::int64_t>>{{3, 4}}));
}

TEST_F(StepAssemblerTest, ASecondDiagnosticsWritersLaterStepGivesUpNothing) {
  // UAV 2's agent (writer 0, as every writer of whole()) is behind; another writer on UAV 2's topic (2)
  // sends step 5: step 1 still waits for UAV 2's own diagnostics, which then come.
  whole(0);
  a.on_telemetry(telemetry(1));
  a.on_diagnostics(1, 1, diag(1, 1));
  a.on_diagnostics(3, 1, diag(1, 3));
  a.on_diagnostics(2, 2, 5, diag(5, 2), 2);
  EXPECT_EQ(advance(now + 1.0), (std::vector<std::int64_t>{0}));
  a.on_diagnostics(2, 1, diag(1, 2));
  StepAssembler::Result r = a.poll(now + 1.0);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_FALSE(r.steps[0].partial);
  EXPECT_DOUBLE_EQ(r.steps[0].diag[1]->thrust, 201.0);
  // Once a step is recorded with the second writer's diagnostics (a restarted agent's), it is followed:
  // its later steps show what it has passed.
  a.on_telemetry(telemetry(2));
  for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, 2, diag(2, i), i == 2 ? 2 : 0);
  a.on_telemetry(telemetry(3));
  a.on_diagnostics(1, 3, diag(3, 1));
  a.on_diagnostics(3, 3, diag(3, 3));
  a.on_diagnostics(2, 4, diag(4, 2), 2);
  r = a.poll(now + 1.0);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_FALSE(r.steps[0].partial);
  EXPECT_TRUE(r.steps[1].partial);
}

TEST_F(StepAssemblerTest, NothingIsGivenUpWhileNoLaterTelemetryHasCome) {
  whole(0);
  a.on_telemetry(telemetry(1));  // diagnostics of step 1 late, nothing later yet
  EXPECT_EQ(advance(now + 20.0), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(a.partial_steps(), 0u);
  for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, 1, diag(1, i));
  EXPECT_EQ(advance(now + 0.01), (std::vector<std::int64_t>{1}));
}

TEST_F(StepAssemblerTest, AMonitorStoppedLongerThanTheTimeoutsIsNotAStalledSwarm) {
  whole(0);
  a.poll(now);
  now += 40.0;  // SIGSTOP: longer than 3 step timeouts
  const auto r = a.poll(now);
  ASSERT_TRUE(r.stopped_for.has_value());
  EXPECT_NEAR(*r.stopped_for, 40.0, 1e-9);
  EXPECT_EQ(r.outcome, Outcome::kContinue);
}

TEST_F(StepAssemblerTest, NoNewStepFor3StepTimeoutsEndsWith4) {
  whole(0);
  a.on_plant(PlantPhase::kRunning, 1, "", now);
  StepAssembler::Result r;
  advance(now + 29.9, &r);
  EXPECT_EQ(r.outcome, Outcome::kContinue);
  advance(now + 0.2, &r);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_THAT(r.failure, testing::HasSubstr("no new step for 30 s"));
}

TEST_F(StepAssemblerTest, APlantThatSaysItRunsIsWaitedFor) {
  whole(0);
  StepAssembler::Result r;
  for (int i = 0; i < 50; ++i) {  // the plant waits 50 s for a dead agent, saying it runs every second
    a.on_plant(PlantPhase::kRunning, 1, "", now);
    advance(now + 1.0, &r);
    ASSERT_EQ(r.outcome, Outcome::kContinue) << i;
  }
}

TEST_F(StepAssemblerTest, CutOffFromThePlantForRebuildAfterItAsksForANewParticipantOncePerPeriod) {
  // Defaults: step_timeout 10 s, rebuild_after 20 s; the give-up comes at 3 step timeouts (30 s).
  StepAssembler b({kN, 1000, 4.0, 30.0, 8.0}, now);
  b.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) b.on_diagnostics(i, 0, diag(0, i));
  int rebuilds = 0;
  StepAssembler::Result r;
  for (Seconds t = now; t < now + 11.9; t += 0.01) {
    r = b.poll(t);
    rebuilds += r.rebuild ? 1 : 0;
    if (r.rebuild) {
      EXPECT_GT(t, now + 8.0);
      EXPECT_EQ(r.rebuild_reason, "no step for 8.0 s while the run goes on: rebuilding this monitor's participant");
    }
  }
  EXPECT_EQ(rebuilds, 1);
  EXPECT_EQ(r.outcome, Outcome::kContinue);
  // A plant that says it runs (waiting for a dead agent) is heard: no rebuild for that.
  StepAssembler c({kN, 1000, 4.0, 30.0, 8.0}, now);
  c.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) c.on_diagnostics(i, 0, diag(0, i));
  for (Seconds t = now; t < now + 11.0; t += 0.01) {
    if (std::fmod(t - now, 1.0) < 0.01) c.on_plant(PlantPhase::kRunning, 1, "", t);
    ASSERT_FALSE(c.poll(t).rebuild);
  }
}

TEST_F(StepAssemblerTest, StoppedForTheLeaseOrLongerItAsksForANewParticipantAtOnce) {
  // rebuild_after_stop 4 s (the participant lease).  Stopped 3 s: the writers still know it, no rebuild.
  StepAssembler b({kN, 1000, 10.0, 30.0, 20.0, 4.0}, now);
  b.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) b.on_diagnostics(i, 0, diag(0, i));
  ASSERT_EQ(b.poll(now).steps.size(), 1u);
  StepAssembler::Result r = b.poll(now + 3.0);
  ASSERT_TRUE(r.stopped_for);
  EXPECT_FALSE(r.rebuild);
  // Stopped 8 s (the monitor_pause test): rebuilt on the first poll after, once.
  r = b.poll(now + 11.0);
  ASSERT_TRUE(r.stopped_for);
  EXPECT_NEAR(*r.stopped_for, 8.0, 1e-9);
  EXPECT_TRUE(r.rebuild);
  EXPECT_EQ(r.rebuild_reason, "this monitor was stopped past the participant lease (4.0 s): rebuilding its participant");
  EXPECT_FALSE(b.poll(now + 11.01).rebuild);
  EXPECT_EQ(r.outcome, Outcome::kContinue);
  // The plant done: nothing more to receive, so no rebuild for a stop then.
  b.on_plant(PlantPhase::kDone, 1000, "", now + 11.02);
  EXPECT_FALSE(b.poll(now + 20.0).rebuild);
  // rebuild_after_stop 0 (the default): never for a stop.
  StepAssembler c({kN, 1000, 10.0, 30.0, 20.0}, now);
  c.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) c.on_diagnostics(i, 0, diag(0, i));
  c.poll(now);
  EXPECT_FALSE(c.poll(now + 9.0).rebuild);
}


TEST_F(StepAssemblerTest, ASlowRebuildIsNeitherAStopNorALackOfProgress) {
  // Given a monitor stopped 8 s past its 4 s lease, whose rebuild then takes 8 s (as under
  // ThreadSanitizer), When the adapter reports the rebuild done, Then the next poll is no stop and asks
  // for no second rebuild, and the step timeout (10 s) counts from the rebuild, not from before it.
  StepAssembler b({kN, 1000, 10.0, 30.0, 20.0, 4.0}, now);
  b.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) b.on_diagnostics(i, 0, diag(0, i));
  ASSERT_EQ(b.poll(now).steps.size(), 1u);
  b.on_plant(PlantPhase::kRunning, 1, "", now);
  StepAssembler::Result r = b.poll(now + 8.0);
  ASSERT_TRUE(r.rebuild);
  b.rebuilt(now + 16.0);
  r = b.poll(now + 16.01);
  EXPECT_FALSE(r.stopped_for);
  EXPECT_FALSE(r.rebuild);
  // Step 1's diagnostics of UAVs 2 and 3 never come, and those agents send nothing later: given up once
  // stuck, a step timeout after the rebuild.
  for (std::int64_t k = 1; k <= 2; ++k) {
    b.on_telemetry(telemetry(k));
    b.on_diagnostics(1, k, diag(k, 1));
  }
  std::uint64_t partial = 0;
  for (Seconds t = now + 16.02; t < now + 27.0; t += 0.5) {
    partial += b.poll(t).partial;
    if (t < now + 25.9) {
      ASSERT_EQ(partial, 0u) << t - now;
    }
  }
  EXPECT_EQ(partial, 1u);
  // Without the report, the 8 s the rebuild took read as a second stop past the lease.
  StepAssembler c({kN, 1000, 10.0, 30.0, 20.0, 4.0}, now);
  c.on_telemetry(telemetry(0));
  for (int i = 1; i <= kN; ++i) c.on_diagnostics(i, 0, diag(0, i));
  c.poll(now);
  c.on_plant(PlantPhase::kRunning, 1, "", now);
  ASSERT_TRUE(c.poll(now + 8.0).rebuild);
  EXPECT_TRUE(c.poll(now + 16.01).rebuild);
}
TEST_F(StepAssemblerTest, NoRunWithinTwiceTheReadyTimeoutEndsWith4) {
  StepAssembler::Result r;
  advance(now + 60.1, &r);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_THAT(r.failure, testing::HasSubstr("no run started within"));
}

TEST_F(StepAssemblerTest, APlantThatFailedEndsWith3WhenItDiverged) {
  whole(0);
  a.on_plant(PlantPhase::kFailed, 1, "diverged", now);
  StepAssembler::Result r;
  advance(now + 4.1, &r);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.failure, "plant failed: diverged");
}

TEST_F(StepAssemblerTest, ThePlantsDivergenceMessageBecomesTheRunsDivergence) {
  // As hfc_sim words it, so that the DDS run's summary.json "divergence" equals hfc_sim's.
  whole(0);
  a.on_plant(PlantPhase::kFailed, 1, "diverged: UAV 5: no valid command at step 1 (t = 0.001000 s): non-finite command",
             now);
  StepAssembler::Result r;
  advance(now + 4.1, &r);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.failure, "UAV 5: no valid command at step 1 (t = 0.001000 s): non-finite command");
}

TEST_F(StepAssemblerTest, ThePlantDoneWithStepsMissingEndsWith1AfterRecordingTheTail) {
  for (std::int64_t k = 0; k < 10; ++k) whole(k);
  a.on_telemetry(telemetry(10));  // its diagnostics never come
  const Seconds end = now;
  a.on_plant(PlantPhase::kDone, 1000, "", now);
  StepAssembler::Result r;
  EXPECT_EQ(advance(end + 1.9, &r).size(), 10u);  // their diagnostics may still come
  const auto got = advance(end + 2.5, &r);
  EXPECT_EQ(got.size(), 1u);  // the last one recorded without them, once the plant had ended 2 s ago
  EXPECT_EQ(r.outcome, Outcome::kContinue);
  advance(end + 4.1, &r);
  EXPECT_EQ(a.partial_steps(), 1u);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.failure, "plant finished but only 11 of 1000 steps arrived");
  EXPECT_EQ(a.recorded(), 11u);
}

TEST_F(StepAssemblerTest, DiagnosticsStillInFlightWhenThePlantEndsAreWaitedFor) {
  // The plant's DONE overtakes the agents' last diagnostics batch (different writers): every step's
  // telemetry is here, the last steps' diagnostics come 0.5 s later.  Nothing is recorded partial.
  for (std::int64_t k = 0; k < 20; ++k) a.on_telemetry(telemetry(k));
  for (std::int64_t k = 0; k < 10; ++k)
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  a.on_plant(PlantPhase::kDone, 1000, "", now);
  const Seconds end = now;
  EXPECT_EQ(advance(end + 0.5).size(), 10u);
  for (std::int64_t k = 10; k < 20; ++k)
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  EXPECT_EQ(advance(end + 0.6).size(), 10u);
  EXPECT_EQ(a.partial_steps(), 0u);
  // But a later complete step, once the plant has ended, gives up an earlier one at once.
  a.on_telemetry(telemetry(20));
  a.on_diagnostics(1, 20, diag(20, 1));
  whole(21);
  EXPECT_EQ(advance(end + 0.7), (std::vector<std::int64_t>{20, 21}));
  EXPECT_EQ(a.partial_steps(), 1u);
}

class StepAssemblerEnd : public testing::Test {
 protected:
  StepAssemblerEnd() : a({kN, 3, 10.0, 30.0}, now) {}
  Seconds now = 10.0;
  StepAssembler a;
};

TEST_F(StepAssemblerEnd, EveryStepRecordedItWaitsForTheFinalStatusesThenEndsWith0) {
  for (std::int64_t k = 0; k < 3; ++k) {
    a.on_telemetry(telemetry(k));
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  }
  auto r = a.poll(now);
  EXPECT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.outcome, Outcome::kContinue);  // the final counts come with the DONE statuses
  a.on_plant(PlantPhase::kDone, 3, "", now);
  for (int i = 1; i <= kN; ++i) a.on_agent(i, i == 2 ? AgentPhase::kFailed : AgentPhase::kDone);
  r = a.poll(now + 0.1);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 0);
}

TEST_F(StepAssemblerEnd, WithoutTheFinalStatusesItEndsAfterThreeSeconds) {
  for (std::int64_t k = 0; k < 3; ++k) {
    a.on_telemetry(telemetry(k));
    for (int i = 1; i <= kN; ++i) a.on_diagnostics(i, k, diag(k, i));
  }
  a.poll(now);
  EXPECT_EQ(a.poll(now + 2.9).outcome, Outcome::kContinue);
  const auto r = a.poll(now + 3.1);
  EXPECT_EQ(r.outcome, Outcome::kDone);
  EXPECT_EQ(r.exit_code, 0);
}

TEST_F(StepAssemblerEnd, SamplesOutsideTheRunAreIgnored) {
  a.on_telemetry(telemetry(7));           // beyond the planned steps
  a.on_diagnostics(9, 0, diag(0, 9));     // no such UAV
  TelemetryStep wrong = telemetry(0);
  wrong.uavs.resize(2);                   // not this swarm
  a.on_telemetry(wrong);
  EXPECT_EQ(a.pending(), 0u);
}

TEST(RecordBuilder, TheControllersCommandUnlessThePlantAppliedSomethingElse) {
  PlantSide p;
  p.state.x(2) = 3.0;
  p.w_true(0) = 1.0;
  p.applied = Vec4(1.0, 2.0, 3.0, 4.0);
  ControllerSide c;
  c.thrust = 20.0;
  c.tau = Vec3(0.1, 0.2, 0.3);
  c.motor_forces = Vec4::Constant(5.0);
  c.w_hat(0) = 0.5;
  c.reference = Vec3(1, 2, 3);
  UavRecord r;
  p.status = UavStatus::kFlying;
  build_record(p, &c, r);
  EXPECT_EQ(r.state.x(2), 3.0);
  EXPECT_EQ(r.thrust, 20.0);
  EXPECT_EQ(r.motor_forces, Vec4::Constant(5.0));
  EXPECT_EQ(r.reference, Vec3(1, 2, 3));
  // Held: the plant applied the old forces; thrust and torques follow from them (Eq 2), the rest of
  // the controller's side is this step's.
  p.status = UavStatus::kHeld;
  build_record(p, &c, r);
  EXPECT_EQ(r.motor_forces, p.applied);
  EXPECT_DOUBLE_EQ(r.thrust, 10.0);
  EXPECT_NE(r.tau, c.tau);
  EXPECT_EQ(r.w_hat(0), 0.5);
  EXPECT_EQ(r.status, UavStatus::kHeld);
  // Without the controller's side (a lost agent): its fields keep their last values.
  c.w_hat(0) = 9.0;
  build_record(p, nullptr, r);
  EXPECT_EQ(r.w_hat(0), 0.5);
  EXPECT_EQ(r.motor_forces, p.applied);
}

}  // namespace
}  // namespace hfc::monitor
