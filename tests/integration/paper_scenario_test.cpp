// The paper's Section 4 claims, checked on the in-process closed loop at the paper's 1 ms step.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"
#include "monitor/run_summary.hpp"
#include "sim/swarm_simulation.hpp"

namespace hfc {
namespace {

struct Outcome {
  monitor::RunSummary::Result summary;
  bool diverged = false;
  double end_time = 0.0;
  monitor::FaultReport faults;  ///< injected events of the run (all zero without a faults section)
};

Outcome run(const std::string& config, const ScenarioOverrides& o = {},
            void (*edit)(Scenario&) = nullptr) {
  Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/" + config, o);
  if (edit) edit(s);
  sim::SwarmSimulation sim(s);
  monitor::RunSummary summary({s.t_step, s.total_steps(), s.bound_window, 4.0}, s.size());
  std::vector<monitor::UavRecord> r(static_cast<size_t>(s.size()));
  Outcome out;
  std::string failure;
  for (std::int64_t k = 0; k < s.total_steps(); ++k) {
    if (!sim.step(r, failure)) {
      out.diverged = true;
      break;
    }
    summary.add(k, r, monitor::stacked_norms(r));
    out.end_time = static_cast<double>(k) * s.t_step;
  }
  out.summary = summary.result();
  out.faults = sim.fault_report();
  return out;
}

// Index into RunSummary::Result::bounds, by StackedNorms::kNames.
double bound(const Outcome& o, const char* name) {
  for (int j = 0; j < monitor::StackedNorms::kCount; ++j)
    if (std::string(monitor::StackedNorms::kNames[static_cast<size_t>(j)]) == name)
      return o.summary.bounds[static_cast<size_t>(j)];
  ADD_FAILURE() << name;
  return 0.0;
}

void expect_paper_bounds(const Outcome& o) {
  // Section 4: Fig 5 (2e-3), Fig 6 (4e-4, 7e-4, 3e-4, 1.5e-3), Fig 11 (+-30 deg).
  EXPECT_FALSE(o.diverged);
  EXPECT_LT(o.summary.max_roll_deg, 30.0);
  EXPECT_LT(o.summary.max_pitch_deg, 30.0);
  EXPECT_LT(bound(o, "x_tilde"), 2e-3);
  EXPECT_LT(bound(o, "s_tilde"), 2e-3);
  EXPECT_LT(bound(o, "w_tilde"), 2e-3);
  EXPECT_LT(bound(o, "delta_x_a"), 4e-4);
  EXPECT_LT(bound(o, "delta_x_p"), 7e-4);
  EXPECT_LT(bound(o, "s_a"), 3e-4);
  EXPECT_LT(bound(o, "s_p"), 1.5e-3);
}

TEST(PaperScenario, Tsc120sMeetsEveryBoundOfSection4) {
  const Outcome o = run("paper.yaml");
  expect_paper_bounds(o);
  ASSERT_TRUE(o.summary.settle_time_0_01.has_value());
  EXPECT_LE(*o.summary.settle_time_0_01, 60.0);  // formation error < 0.01 m from some t <= 60 s
  // The +-50 N actuator limit is ours (faults.max_motor_force; the paper states none): the paper's run
  // must never meet it, or the reproduction would fly a clipped law.
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  EXPECT_DOUBLE_EQ(s.controller_params(0).max_motor_force, 50.0);
  EXPECT_LT(o.summary.motor_force_max, 0.5 * s.faults.max_motor_force);
  EXPECT_GT(o.summary.motor_force_min, -0.5 * s.faults.max_motor_force);
}

TEST(PaperScenario, TocChattersAtLeastFiveTimesMoreThanTscInTheFirst4s) {
  // Figs 7-8: without Algorithm 1 and Eq (40) the torques chatter during the first 4 s.
  ScenarioOverrides toc, tsc;
  toc.variant = agents::Variant::kToc;
  toc.duration = tsc.duration = 5.0;
  const Outcome a = run("paper.yaml", toc), b = run("paper.yaml", tsc);
  EXPECT_GE(a.summary.tv_tau_early, 5.0 * b.summary.tv_tau_early)
      << "TOC " << a.summary.tv_tau_early << " TSC " << b.summary.tv_tau_early;
  // TOC's chattering stays inside the actuator limit too (it is not what bounds the chattering).
  EXPECT_LT(a.summary.motor_force_max, 25.0);
  EXPECT_GT(a.summary.motor_force_min, -25.0);
}

TEST(PaperScenario, LiteralAlgorithm1LeavesTheThirtyDegreeEnvelope) {
  // Algorithm 1 as printed differentiates to a tenth of the slope.  Without the tilt limit (89 deg) the
  // loop leaves +-30 deg; with it (the default 20 deg) it stays finite but never converges: a limit cycle
  // of metres, a thousand times the paper's bound.
  for (const double tilt_deg : {89.0, 20.0}) {
    static double tilt;
    tilt = tilt_deg;
    const Outcome o = run("paper.yaml", {}, [](Scenario& s) {
      s.differentiator.tsc_mode = agents::SmoothedDifferentiator::Mode::kLiteral;
      s.guidance.max_tilt = tilt * M_PI / 180.0;
    });
    if (tilt_deg > 30.0) {
      EXPECT_TRUE(o.diverged || o.summary.max_roll_deg > 30.0 || o.summary.max_pitch_deg > 30.0);
      EXPECT_GT(std::max(o.summary.max_roll_deg, o.summary.max_pitch_deg), 30.0);
    } else {
      EXPECT_FALSE(o.diverged);
      EXPECT_GT(bound(o, "formation_error"), 0.5);
      EXPECT_GT(bound(o, "delta_x_a"), 0.1);
    }
  }
}

TEST(PaperScenario, LongRunOptionStaysBoundedFor300s) {
  const Outcome o = run("paper_long.yaml");
  expect_paper_bounds(o);
  EXPECT_NEAR(o.end_time, 300.0 - 0.001, 1e-9);
}

TEST(PaperScenario, IdentityActivationHasAnAltitudeLimit) {
  // Documents the limit of the faithful default: past z ~ 18 m the NN adaptation mode oscillates.
  // Without the tilt limit (89 deg) the loop turns non-finite well before 300 s (measured 167.9 s); with
  // it (20 deg) it stays finite, but the formation error grows past 1 m from about 160 s.
  ScenarioOverrides o;
  o.duration = 300.0;
  const Outcome none = run("paper.yaml", o, [](Scenario& s) { s.guidance.max_tilt = 89.0 * M_PI / 180.0; });
  EXPECT_TRUE(none.diverged);
  EXPECT_GT(none.end_time, 120.0);
  EXPECT_LT(none.end_time, 250.0);
  const Outcome limited = run("paper.yaml", o);
  EXPECT_FALSE(limited.diverged);
  EXPECT_GT(bound(limited, "formation_error"), 1.0);
  EXPECT_GT(bound(limited, "w_tilde"), 1.0);
}

TEST(PaperScenario, BidirectionalRingAlsoMeetsTheBounds) {
  const Outcome o = run("paper_bidirectional.yaml");
  expect_paper_bounds(o);
}

// --- Injected communication faults (config/faults/*.yaml) ---------------------------------------------

TEST(PaperScenario, Loss20OnEveryEdgeStaysWithinTwiceTheLosslessBound) {
  // Given 20 % i.i.d. loss of virtual errors on every edge for 120 s, Then the formation-error bound
  // (max over the last bound window) is at most twice the lossless run's, and the injected loss is 20 %.
  const Outcome lossy = run("faults/loss20.yaml"), lossless = run("paper.yaml");
  ASSERT_FALSE(lossy.diverged);
  ASSERT_FALSE(lossless.diverged);
  const double lossy_bound = bound(lossy, "formation_error"), lossless_bound = bound(lossless, "formation_error");
  EXPECT_GT(lossless_bound, 0.0);
  EXPECT_LE(lossy_bound, 2.0 * lossless_bound) << "lossy " << lossy_bound << " lossless " << lossless_bound;
  // 6 edges x 120000 steps, each lost with p = 0.2: per edge Binomial(120000, 0.2), mean 24000, sd 139.
  ASSERT_EQ(lossy.faults.edges.size(), 6u);
  std::uint64_t dropped = 0;
  for (const auto& [edge, e] : lossy.faults.edges) {
    EXPECT_NEAR(static_cast<double>(e.dropped_iid), 24000.0, 5 * 139.0) << edge.first << "->" << edge.second;
    EXPECT_EQ(e.dropped_burst + e.dropped_blackout, 0u);
    // A neighbour goes stale only after 500 consecutive losses (probability 0.2^500): never.
    EXPECT_EQ(e.stale_steps, 0u) << edge.first << "->" << edge.second;
    dropped += e.dropped_iid;
  }
  EXPECT_NEAR(static_cast<double>(dropped) / (6.0 * 120000.0), 0.2, 0.0025);
  for (const auto& [id, e] : lossless.faults.edges) EXPECT_EQ(e.dropped_iid + e.stale_steps, 0u);
}

TEST(PaperScenario, BlackoutOfUav3InputsIsSurvivedAndTheBoundIsMetAtTheEnd) {
  // Given every input of UAV 3 (only 2 -> 3 on the directed ring) blacked out over [10, 20) s, Then UAV 2
  // is out of UAV 3's Eq (14) from 10.5 s (stale_after = 0.5 s) to 20 s, 9500 steps, and the run still
  // meets every Section 4 bound over its last 20 s.
  const Outcome o = run("faults/blackout_uav3.yaml");
  expect_paper_bounds(o);
  ASSERT_TRUE(o.summary.settle_time_0_01.has_value());
  EXPECT_LE(*o.summary.settle_time_0_01, 60.0);
  EXPECT_LT(bound(o, "formation_error"), 1e-2);
  ASSERT_EQ(o.faults.edges.count({2, 3}), 1u);
  const auto& e = o.faults.edges.at({2, 3});
  EXPECT_EQ(e.dropped_blackout, 10000u);  // steps 10000..19999
  EXPECT_EQ(e.dropped_iid + e.dropped_burst, 0u);
  // Last delivery at step 9999, held to age 500 (step 10499), out for steps 10500..19999.
  EXPECT_EQ(e.stale_steps, 9500u);
  for (const auto& [edge, other] : o.faults.edges)
    if (edge != std::pair{2, 3}) {
      EXPECT_EQ(other.dropped_blackout + other.stale_steps, 0u) << edge.first;
    }
}

TEST(PaperScenario, StateBlackoutOfTwoSecondsIsSurvived) {
  // Given UAV 3's measurements lost over [10, 12) s, Then it flies 2000 steps on its observer's
  // prediction, restarts its controller once (the gap exceeds resync_after = 1 s), and the formation
  // error bound at the end is within twice the lossless run's.
  const Outcome o = run("faults/state_blackout_uav3.yaml"), lossless = run("paper.yaml");
  ASSERT_FALSE(o.diverged);
  EXPECT_NEAR(o.end_time, 120.0 - 0.001, 1e-9);
  EXPECT_LT(o.summary.max_roll_deg, 30.0);
  EXPECT_LT(o.summary.max_pitch_deg, 30.0);
  const double b = bound(o, "formation_error"), b0 = bound(lossless, "formation_error");
  EXPECT_LE(b, 2.0 * b0) << "state blackout " << b << " lossless " << b0;
  ASSERT_EQ(o.faults.state.count(3), 1u);
  const auto& s3 = o.faults.state.at(3);
  EXPECT_EQ(s3.dropped_blackout, 2000u);
  EXPECT_EQ(s3.predicted_steps, 2000u);
  EXPECT_EQ(s3.resyncs, 1u);
  for (const auto& [id, s] : o.faults.state)
    if (id != 3) {
      EXPECT_EQ(s.predicted_steps + s.resyncs, 0u) << id;
    }
}

TEST(PaperScenario, MixedFaultsAreSurvived) {
  // Given every fault kind at once (config/faults/mixed.yaml), Then the run does not diverge and the
  // formation error over the last 20 s stays below 1 cm.
  const Outcome o = run("faults/mixed.yaml");
  ASSERT_FALSE(o.diverged);
  EXPECT_NEAR(o.end_time, 120.0 - 0.001, 1e-9);
  EXPECT_LT(bound(o, "formation_error"), 1e-2);
  // Each configured fault fired.
  const auto& f = o.faults;
  EXPECT_GT(f.edges.at({3, 4}).dropped_burst, 0u);
  EXPECT_EQ(f.edges.at({1, 2}).dropped_blackout, 1500u);  // [2.0, 3.5) s
  EXPECT_GT(f.edges.at({6, 1}).dropped_iid, 0u);
  EXPECT_GT(f.command.at(2).dropped_iid, 0u);
  EXPECT_EQ(f.command.at(4).dropped_blackout, 1000u);  // [5, 6) s
  EXPECT_GT(f.command.at(4).failsafe, 0u);              // 1 s gap > command_timeout = 0.5 s
  EXPECT_EQ(f.state.at(5).dropped_blackout, 500u);      // [4.0, 4.5) s
  EXPECT_GT(f.state.at(5).dropped_iid, 0u);
}

TEST(PaperScenario, ControllerRestartsMidFlightReConverge) {
  // Given UAV 3's controller restarted mid-flight (a 33-step state blackout, resync_after 20 ms), at
  // t = 5.17 s and at 20.03 s, Then it re-converges.  With the plan restarted at rest and no tilt limit,
  // both diverged (at 45 s and 54 s): netns_test.py netfaults found it.
  for (const double t0 : {5.14, 20.0}) {
    static double start;
    start = t0;
    ScenarioOverrides o;
    o.duration = 80.0;
    const Outcome r = run("paper.yaml", o, [](Scenario& s) {
      s.faults.resync_after = 0.02;
      s.faults.state_links[3].blackouts = {{start, start + 0.033}};
    });
    ASSERT_FALSE(r.diverged) << "restart at " << t0 + 0.033 << " s";
    EXPECT_EQ(r.faults.state.at(3).resyncs, 1u) << t0;
    EXPECT_LT(bound(r, "formation_error"), 2e-4) << "restart at " << t0 + 0.033 << " s";
  }
}

TEST(PaperScenario, DropoutDemoShowsEveryFaultAndRecoversFromEach) {
  // Given config/dropout_demo.yaml (100 s: converge, then an edge blackout, a command blackout and a
  // state blackout), Then each fault fires and shows, and the formation error over 90-100 s is back
  // within twice the lossless bound of the paper scenario.
  const Outcome o = run("dropout_demo.yaml"), lossless = run("paper.yaml");
  ASSERT_FALSE(o.diverged);
  EXPECT_NEAR(o.end_time, 100.0 - 0.001, 1e-9);
  EXPECT_LT(o.summary.max_roll_deg, 30.0);
  EXPECT_LT(o.summary.max_pitch_deg, 30.0);
  const double b = bound(o, "formation_error"), b0 = bound(lossless, "formation_error");
  EXPECT_LE(b, 2.0 * b0) << "dropout demo " << b << " lossless " << b0;
  const auto& f = o.faults;
  EXPECT_EQ(f.edges.at({2, 3}).dropped_blackout, 7000u);  // [58, 65) s
  EXPECT_GE(f.edges.at({2, 3}).stale_steps, 6400u);       // out of Eq (14) once older than 0.5 s
  EXPECT_GT(f.edges.at({5, 6}).dropped_burst, 0u);
  EXPECT_GT(f.edges.at({1, 2}).dropped_iid, 0u);
  EXPECT_EQ(f.command.at(4).dropped_blackout, 1500u);     // [68, 69.5) s
  EXPECT_GT(f.command.at(4).held, 0u);
  EXPECT_GT(f.command.at(4).failsafe, 0u);
  EXPECT_EQ(f.state.at(1).dropped_blackout, 1500u);       // [74, 75.5) s
  EXPECT_EQ(f.state.at(1).resyncs, 1u);
}

// Found 2026-12-21 (dds_netns_netfaults hung on it, dds_kill_restart failed on it): a UAV knocked off
// level during the transient, by a command the plant held or by a restart, entered a growing x-pitch
// oscillation and diverged 20-30 s later (9 of 81 command blackouts of 0.3-0.95 s in an hfc_sim sweep),
// or its restarted plan overshot by metres.  Fixed by GuidanceLaw's tilt limit and the plan restarting at
// rest (uav_controller.hpp); after the fix, 0 of 210 blackouts and restarts diverge.
struct CommandBlackout {
  int uav;
  double from, to;
  std::uint64_t held, failsafe;  ///< steps the plant held the last command / applied the failsafe
  std::uint64_t resyncs;
};

Outcome fly_blackout(const CommandBlackout& c, double max_tilt_deg = 20.0) {
  static CommandBlackout cut;
  static double tilt;
  cut = c;
  tilt = max_tilt_deg;
  ScenarioOverrides o;
  o.duration = 100.0;
  return run("paper.yaml", o, [](Scenario& s) {
    s.faults.command_links[cut.uav].blackouts = {{cut.from, cut.to}};
    s.guidance.max_tilt = tilt * M_PI / 180.0;
  });
}

TEST(PaperScenario, HeldCommandsAndFailsafesDuringTheTransientAreSurvived) {
  // Given a command blackout during the transient, short (the plant holds the last command, under
  // command_timeout = 1 s) or long (held for 1 s, then the level failsafe, then a controller restart),
  // Then no UAV diverges and the formation error over 80-100 s is below 2 cm.
  const CommandBlackout cases[] = {
      {1, 13.53, 14.32, 790, 0, 0},    // diverged at 44.6 s without the tilt limit
      {3, 20.0, 20.6, 600, 0, 0},      // diverged without the tilt limit
      {1, 13.53, 15.03, 1000, 500, 1}, // the plan restarted at 2.3 m/s: 8.2 m at 100 s
  };
  for (const CommandBlackout& c : cases) {
    const Outcome o = fly_blackout(c);
    const std::string what = "UAV " + std::to_string(c.uav) + " cut over [" + std::to_string(c.from) + ", " +
                             std::to_string(c.to) + ") s";
    ASSERT_FALSE(o.diverged) << what << ": diverged at t = " << o.end_time << " s";
    EXPECT_EQ(o.faults.command.at(c.uav).held, c.held) << what;
    EXPECT_EQ(o.faults.command.at(c.uav).failsafe, c.failsafe) << what;
    EXPECT_EQ(o.faults.state.at(c.uav).resyncs, c.resyncs) << what;
    EXPECT_LT(bound(o, "formation_error"), 2e-2) << what;
    EXPECT_LT(o.summary.max_pitch_deg, 30.0) << what;
  }
}

TEST(PaperScenario, WithoutTheTiltLimitAShortHeldCommandDiverges) {
  // The same 790 held steps with the tilt limit at 89 deg (in effect none): the growing x-pitch
  // oscillation, non-finite at 44.6 s.  This is what the limit is for.
  const Outcome o = fly_blackout({1, 13.53, 14.32, 790, 0, 0}, 89.0);
  EXPECT_TRUE(o.diverged);
  EXPECT_GT(o.end_time, 30.0);
  EXPECT_LT(o.end_time, 60.0);
}

}  // namespace
}  // namespace hfc
