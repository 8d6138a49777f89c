// The paper's Section 4 claims, checked on the in-process closed loop at the paper's 1 ms step.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/scenario_loader.hpp"
#include "monitor/run_summary.hpp"
#include "sim/swarm_simulation.hpp"

namespace hfc {
namespace {

struct Outcome {
  monitor::RunSummary::Result summary;
  bool diverged = false;
  double end_time = 0.0;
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
}

TEST(PaperScenario, TocChattersAtLeastFiveTimesMoreThanTscInTheFirst4s) {
  // Figs 7-8: without Algorithm 1 and Eq (40) the torques chatter during the first 4 s.
  ScenarioOverrides toc, tsc;
  toc.variant = agents::Variant::kToc;
  toc.duration = tsc.duration = 5.0;
  const Outcome a = run("paper.yaml", toc), b = run("paper.yaml", tsc);
  EXPECT_GE(a.summary.tv_tau_early, 5.0 * b.summary.tv_tau_early)
      << "TOC " << a.summary.tv_tau_early << " TSC " << b.summary.tv_tau_early;
}

TEST(PaperScenario, LiteralAlgorithm1LeavesTheThirtyDegreeEnvelope) {
  // Algorithm 1 as printed differentiates to a tenth of the slope; the loop leaves +-30 deg.
  const Outcome o = run("paper.yaml", {}, [](Scenario& s) {
    s.differentiator.tsc_mode = agents::SmoothedDifferentiator::Mode::kLiteral;
  });
  EXPECT_TRUE(o.diverged || o.summary.max_roll_deg > 30.0 || o.summary.max_pitch_deg > 30.0);
  EXPECT_GT(std::max(o.summary.max_roll_deg, o.summary.max_pitch_deg), 30.0);
}

TEST(PaperScenario, LongRunOptionStaysBoundedFor300s) {
  const Outcome o = run("paper_long.yaml");
  expect_paper_bounds(o);
  EXPECT_NEAR(o.end_time, 300.0 - 0.001, 1e-9);
}

TEST(PaperScenario, IdentityActivationHasAnAltitudeLimit) {
  // Documents the limit of the faithful default: past z ~ 18 m the NN adaptation mode oscillates and,
  // with the extrapolated-RK4 discretisation, the loop diverges well before 300 s (measured ~182 s).
  ScenarioOverrides o;
  o.duration = 300.0;
  const Outcome out = run("paper.yaml", o);
  EXPECT_TRUE(out.diverged);
  EXPECT_GT(out.end_time, 120.0);
  EXPECT_LT(out.end_time, 250.0);
}

TEST(PaperScenario, BidirectionalRingAlsoMeetsTheBounds) {
  const Outcome o = run("paper_bidirectional.yaml");
  expect_paper_bounds(o);
}

}  // namespace
}  // namespace hfc
