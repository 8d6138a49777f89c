#include "monitor/fault_report.hpp"

#include <gtest/gtest.h>

#include "tests/unit/monitor/ring3_graph.hpp"

namespace hfc::monitor {
namespace {

TEST(FaultReport, TwoGenerationsOfOneAgentAddUp) {
  // Given UAV 2's agent killed and restarted, each process counting from zero, Then the run's report is
  // the sum of both: 10 + 4 stale steps on edge 1->2, 3 + 2 resyncs; the other UAVs stay at zero.
  FaultReport rep = FaultReport::for_graph(7, ring3());
  rep.add_agent(2, {{1, {{1, 2, 3}, 10}}}, {{4, 5, 6}, 100, 3});
  rep.add_agent(2, {{1, {{0, 0, 1}, 4}}}, {{1, 0, 0}, 20, 2});
  const auto& e = rep.edges.at({1, 2});
  EXPECT_EQ(e.dropped_iid, 1u);
  EXPECT_EQ(e.dropped_burst, 2u);
  EXPECT_EQ(e.dropped_blackout, 4u);
  EXPECT_EQ(e.stale_steps, 14u);
  const auto& s = rep.state.at(2);
  EXPECT_EQ(s.dropped_iid, 5u);
  EXPECT_EQ(s.predicted_steps, 120u);
  EXPECT_EQ(s.resyncs, 5u);
  EXPECT_EQ(rep.edges.at({3, 1}).stale_steps, 0u);
  EXPECT_EQ(rep.state.at(3).resyncs, 0u);
  EXPECT_EQ(rep.edges.size(), 3u);  // no edge invented
}

TEST(FaultReport, TheJsonNamesEdgesFromTo) {
  FaultReport rep = FaultReport::for_graph(7, ring3());
  rep.add_agent(2, {{1, {{0, 0, 0}, 9}}}, {});
  const auto j = rep.to_json();
  EXPECT_EQ(j["seed"], 7u);
  EXPECT_EQ(j["edges"]["1->2"]["stale_steps"], 9u);
  EXPECT_EQ(j["edges"]["2->3"]["stale_steps"], 0u);
}

}  // namespace
}  // namespace hfc::monitor
