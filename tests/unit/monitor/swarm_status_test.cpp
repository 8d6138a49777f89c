// SwarmStatus: the monitor's book of the status streams, without DDS.
#include "monitor/swarm_status.hpp"

#include <gtest/gtest.h>

#include "tests/unit/monitor/ring3_graph.hpp"

namespace hfc::monitor {
namespace {

/// UAV 2's agent (process `pid`, started at `start`), with `stale` stale steps and `iid` drops on 1->2.
AgentStatusSample uav2(std::int64_t pid, std::int64_t start, std::uint64_t stale, std::uint64_t iid,
                       AgentPhase phase = AgentPhase::kRunning) {
  AgentStatusSample a;
  a.uav_id = 2;
  a.pid = pid;
  a.start_step = start;
  a.phase = phase;
  a.edges.push_back({1, 998.0, 0.001, 3, EdgeState::kAlive, {{iid, 0, 0}, stale}});
  a.state_link = {{0, 0, 1}, 10 * stale, 1};
  return a;
}

class SwarmStatusTest : public testing::Test {
 protected:
  FormationGraph graph = ring3();
  SwarmStatus status{graph, 42};
};

TEST_F(SwarmStatusTest, ALaterStatusOfOneGenerationReplacesItsEarlierOne) {
  status.on_agent(uav2(100, 0, 5, 1));
  status.on_agent(uav2(100, 0, 8, 2));  // the counts are cumulative: 8 and 2, not 13 and 3
  const FaultReport f = status.fault_report();
  EXPECT_EQ(f.seed, 42u);
  EXPECT_EQ(f.edges.at({1, 2}).stale_steps, 8u);
  EXPECT_EQ(f.edges.at({1, 2}).dropped_iid, 2u);
  EXPECT_EQ(f.state.at(2).predicted_steps, 80u);
}

TEST_F(SwarmStatusTest, ARestartedProcessAndARebuiltParticipantEachCountFromZero) {
  status.on_agent(uav2(100, 0, 8, 2));       // the first process
  status.on_agent(uav2(200, 0, 3, 1));       // killed and restarted: a new pid
  status.on_agent(uav2(200, 5000, 4, 0));    // its participant rebuilt: a later start step
  const FaultReport f = status.fault_report();
  EXPECT_EQ(f.edges.at({1, 2}).stale_steps, 15u);
  EXPECT_EQ(f.edges.at({1, 2}).dropped_iid, 3u);
  EXPECT_EQ(f.state.at(2).dropped_blackout, 3u);
  EXPECT_EQ(f.state.at(2).resyncs, 3u);
  EXPECT_EQ(f.edges.at({2, 3}).stale_steps, 0u);  // the other edges are there, at zero
  EXPECT_EQ(f.edges.size(), 3u);
  // The console shows the generation that spoke last.
  ASSERT_NE(status.agent(2), nullptr);
  EXPECT_EQ(status.agent(2)->start_step, 5000);
  EXPECT_EQ(status.agent(1), nullptr);
}

TEST_F(SwarmStatusTest, AStatusForAUavOutsideTheGraphIsIgnored) {
  AgentStatusSample bad = uav2(1, 0, 99, 99);
  bad.uav_id = 4;
  EXPECT_FALSE(status.on_agent(bad));
  bad.uav_id = 0;
  EXPECT_FALSE(status.on_agent(bad));
  EXPECT_EQ(status.ignored(), 2u);
  EXPECT_EQ(status.fault_report().edges.size(), 3u);
  EXPECT_EQ(status.injected(), 0u);
}

TEST_F(SwarmStatusTest, AStatusClaimingAnotherUavThanItsTopicsIsIgnored) {
  AgentStatusSample s = uav2(1, 0, 99, 99);
  s.topic_uav = 3;  // on UAV 3's topic, claiming UAV 2
  EXPECT_FALSE(status.on_agent(s));
  EXPECT_EQ(status.agent(2), nullptr);
  EXPECT_EQ(status.ignored(), 1u);
  s.topic_uav = 2;
  EXPECT_TRUE(status.on_agent(s));
  ASSERT_NE(status.agent(2), nullptr);
}

TEST_F(SwarmStatusTest, EdgesAreListedFromTheGraphAndShownAsTheirReceiverReports) {
  auto edges = status.edges();
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_EQ(edges[0].from, 3);
  EXPECT_EQ(edges[0].to, 1);
  for (const auto& e : edges) EXPECT_EQ(e.state, EdgeState::kUnknown);
  status.on_agent(uav2(100, 0, 0, 0));
  edges = status.edges();
  EXPECT_EQ(edges[1].from, 1);
  EXPECT_EQ(edges[1].to, 2);
  EXPECT_EQ(edges[1].state, EdgeState::kAlive);
  EXPECT_DOUBLE_EQ(edges[1].rate_hz, 998.0);
  EXPECT_EQ(edges[1].drops, 3u);
  EXPECT_EQ(edges[2].state, EdgeState::kUnknown);  // UAV 3 has not reported
  // An edge the receiver does not report (not in the graph's view of it) stays unknown.
  AgentStatusSample odd = uav2(100, 0, 0, 0);
  odd.edges[0].from_uav = 3;
  status.on_agent(odd);
  EXPECT_EQ(status.edges()[1].state, EdgeState::kUnknown);
}

TEST_F(SwarmStatusTest, CountsRejectedCommandsAndInjectedDropsOnEveryLink) {
  PlantStatusSample p;
  p.phase = PlantPhase::kRunning;
  p.commands[1] = {{2, 3, 0}, 7, 1};
  p.rejected[static_cast<int>(CommandReject::kImpostor)] = 4;
  p.rejected[static_cast<int>(CommandReject::kNonFinite)] = 1;
  status.on_plant(p);
  status.on_agent(uav2(100, 0, 0, 6));
  EXPECT_EQ(status.rejected(), 5u);
  EXPECT_EQ(status.injected(), 2u + 3u + 6u + 1u);  // command link 1, edge 1->2, UAV 2's state link
  const FaultReport f = status.fault_report();
  EXPECT_EQ(f.command.at(1).held, 7u);
  EXPECT_EQ(f.command.at(1).failsafe, 1u);
  EXPECT_EQ(f.rejected.at("impostor"), 4u);
  ASSERT_TRUE(status.plant().has_value());
  EXPECT_EQ(status.plant()->phase, PlantPhase::kRunning);
}

}  // namespace
}  // namespace hfc::monitor
