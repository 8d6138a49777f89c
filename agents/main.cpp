// hfc_agent --uav N: one UAV's hierarchical formation controller as a DDS process.
// hfc_agent --uavs 1-3,5: several agents in one process (an agent container), each still its own
// agent: its own virtual-error topic, in-neighbour subscriptions, command and status, and its own
// thread; the process exits with the first failure's code in UAV order, 0 if none failed.
// The agents of a container share participants, "agents-<ids>", each for up to kAgentsPerParticipant
// consecutive agents: discovery then grows with the participants, not the UAVs (100 agents in one process,
// each with a participant of its own, were not all ready after 30 s), and one participant serialises its
// senders on one mutex (100 agents on one ran at 7 steps/s; docs/benchmarks.md).  The agents of one
// participant share one network too, so a cut-off is theirs: when one of them is cut off from the plant,
// every agent of that participant ends its node, the participant is rebuilt, and those still flying
// rejoin on it.  With DDS Security each agent keeps a participant of
// its own, with agent-<id>'s identity and grants: a shared one would hold every grant of the container.
// Exit codes: see app/process_main.hpp and docs/configuration.md.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "agents/agent_node.hpp"
#include "agents/rebuild_policy.hpp"
#include "app/process_main.hpp"
#include "app/realtime_scheduling.hpp"
#include "agents/lockstep_batch_link.hpp"
#include "common/dds/participant.hpp"
#include "common/uav_list.hpp"

namespace {

/// Agents per shared participant.  Measured with 100 generated UAVs over SHM with the monitor, 2 s:
/// 25 per participant 415 steps/s, 50 per participant 317, 100 on one 7 (its senders queue on one mutex).
constexpr int kAgentsPerParticipant = 25;

/// One agent, from its first participant to its end, rebuilding a node that was cut off from the plant
/// (agents/rebuild_policy.hpp says when to stop).  Returns its exit code.
int fly(const hfc::Scenario& scenario, hfc::agents::AgentNode::Options opt, const std::shared_ptr<spdlog::logger>& log,
        const std::atomic<bool>& stop) {
  try {
    hfc::agents::RebuildPolicy policy(scenario.dds.ready_timeout);
    for (;;) {
      std::uint64_t steps = 0;
      try {
        hfc::agents::AgentNode node(scenario, opt, log);
        const int code = node.run(stop);
        if (code != hfc::agents::AgentNode::kRebuild) return code;
        steps = node.steps();
      } catch (const std::exception& e) {  // the old participant is gone before the new one exists
        if (!opt.rebuilt) throw;
        log->warn("rebuilding failed: {}", e.what());  // a link that flapped again: try again
      }
      if (!policy.node_ended(steps)) {
        log->error("cut off from the plant: {} rebuilt participants in a row flew no step", policy.idle());
        return hfc::app::kTimeout;
      }
      opt.rebuilt = true;
      if (!hfc::agents::AgentNode::wait_for_interface(scenario, policy, stop, *log))
        return stop ? hfc::app::kInterrupted : hfc::app::kTimeout;
    }
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return hfc::app::kFailure;
  }
}

/// A container's agents on one shared participant, each in a thread of its own (see the top of this
/// file), rebuilt as a whole after a cut-off as RebuildPolicy says.  Returns every agent's exit code.
std::vector<int> fly_shared(const hfc::Scenario& scenario, const std::vector<int>& ids,
                            const hfc::agents::AgentNode::Options& base, const std::shared_ptr<spdlog::logger>& log,
                            const std::atomic<bool>& stop) {
  using hfc::agents::AgentNode;
  constexpr int kFlying = AgentNode::kRebuild;  // a code still to be decided: the agent flies (again)
  std::vector<int> codes(ids.size(), kFlying);
  std::vector<std::shared_ptr<spdlog::logger>> logs;
  for (int id : ids) {
    logs.push_back(hfc::app::make_logger("agent-" + std::to_string(id)));
    logs.back()->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");  // the launcher names the process, not the agent
  }
  const auto settle = [&](int code) {
    for (int& c : codes)
      if (c == kFlying) c = code;
    return codes;
  };
  const std::string name = "agents-" + hfc::uav_list_text(ids);
  hfc::agents::RebuildPolicy policy(scenario.dds.ready_timeout);
  for (bool rebuilt = false;; rebuilt = true) {
    std::atomic<bool> rebuild_all{false};
    std::atomic<std::uint64_t> steps{0};
    try {
      hfc::dds::Participant participant(scenario.dds, scenario.size(), name);
      // dds.batched_lockstep: one state and one command stream for the participant's agents.
      std::optional<hfc::agents::LockstepBatchLink> link;
      if (hfc::dds::batched_lockstep(scenario.dds)) link.emplace(participant, log);
      std::vector<std::thread> threads;
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (codes[i] != kFlying) continue;
        AgentNode::Options o = base;
        o.uav_id = ids[i];
        o.rebuilt = rebuilt;
        o.shared = &participant;
        o.batch_link = link ? &*link : nullptr;
        o.rebuild_all = &rebuild_all;
        threads.emplace_back([&, o, i] {
          int code = hfc::app::kFailure;
          try {
            AgentNode node(scenario, o, logs[i]);
            code = node.run(stop);
            steps += node.steps();
          } catch (const std::exception& e) {
            logs[i]->error("{}", e.what());
            if (rebuilt) code = AgentNode::kRebuild;  // a link that flapped again: the container tries again
          }
          if (code == AgentNode::kRebuild) rebuild_all = true;
          codes[i] = code;
        });
      }
      for (auto& t : threads) t.join();
    } catch (const std::exception& e) {  // the participant itself
      if (!rebuilt) {
        log->error("{}", e.what());
        return settle(hfc::app::kFailure);
      }
      log->warn("rebuilding the shared participant failed: {}", e.what());
    }
    if (std::find(codes.begin(), codes.end(), kFlying) == codes.end()) return codes;
    if (!policy.node_ended(steps)) {
      log->error("cut off from the plant: {} rebuilt participants in a row flew no step", policy.idle());
      return settle(hfc::app::kTimeout);
    }
    log->warn("rebuilding the participant of UAV(s) {}", hfc::uav_list_text(ids));
    if (!AgentNode::wait_for_interface(scenario, policy, stop, *log))
      return settle(stop ? hfc::app::kInterrupted : hfc::app::kTimeout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_agent: one UAV's controller (virtual agent, neural observer, sliding-mode loops) over DDS"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  hfc::agents::AgentNode::Options opt;
  bool no_monitor = false;
  int uav = 0;
  std::string uavs;
  auto* one = app.add_option("--uav", uav, "this agent's UAV id (1-based)");
  auto* many = app.add_option("--uavs", uavs,
                              "several agents in this process, each its own agent and thread: ids and ranges, "
                              "e.g. 1-25 or 1,3,5-9");
  one->excludes(many);
  many->excludes(one);
  app.add_flag("--no-monitor", no_monitor, "do not wait for a monitor and publish no diagnostics");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    if (uavs.empty() && uav == 0) {
      std::fprintf(stderr, "hfc_agent: --uav N or --uavs LIST is required\n");
      return hfc::app::kBadConfig;
    }
    opt.expect_monitor = !no_monitor;
    const std::string first_name = uavs.empty() ? "agent-" + std::to_string(uav) : "agents-" + uavs;
    auto [log, scenario, exit_code] = hfc::app::start(common, first_name);
    if (!scenario) return exit_code;
    std::vector<int> ids;
    if (!uavs.empty()) {
      try {
        ids = hfc::parse_uav_list(uavs, scenario->size());
      } catch (const std::invalid_argument& e) {
        log->error("--uavs {}", e.what());
        return hfc::app::kBadConfig;
      }
    } else if (uav < 1 || uav > scenario->size()) {
      log->error("--uav {}: the scenario has UAVs 1..{}", uav, scenario->size());
      return hfc::app::kBadConfig;
    } else {
      ids = {uav};
    }
    const auto& stop = hfc::app::stop_flag();
    try {
      const auto rt = hfc::app::apply_realtime_scheduling(scenario->dds.rt_priority);  // before any DDS thread
      if (rt.priority) log->info("real-time scheduling: {}", rt.describe());
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::app::kFailure;
    }
    if (ids.size() == 1 && uavs.empty()) {
      opt.uav_id = ids.front();
      return fly(*scenario, opt, log, stop);
    }
    // A container: every agent in a thread of its own, logging under its own name.
    std::vector<int> codes(ids.size(), 0);
    std::vector<std::thread> threads;
    const bool secure = !hfc::dds::security_dir(scenario->dds).empty();
    log->info("{} agents in this process: UAV(s) {}, {}", ids.size(), hfc::uav_list_text(ids),
              secure ? "each on a participant of its own (DDS Security: each its own identity)"
                     : "on " + std::to_string((ids.size() + kAgentsPerParticipant - 1) / kAgentsPerParticipant) +
                           " shared participant(s)");
    if (!secure) {
      // One thread per shared participant, each running its agents' threads.
      const auto groups = hfc::group_uavs(ids, kAgentsPerParticipant);
      std::vector<std::vector<int>> group_codes(groups.size());
      std::vector<std::thread> group_threads;
      for (std::size_t g = 0; g < groups.size(); ++g)
        group_threads.emplace_back([&, g] { group_codes[g] = fly_shared(*scenario, groups[g], opt, log, stop); });
      for (auto& t : group_threads) t.join();
      codes.clear();
      for (const auto& c : group_codes) codes.insert(codes.end(), c.begin(), c.end());
    }
    for (std::size_t i = 0; i < ids.size() && secure; ++i) {
      hfc::agents::AgentNode::Options o = opt;
      o.uav_id = ids[i];
      auto agent_log = hfc::app::make_logger("agent-" + std::to_string(ids[i]));
      agent_log->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");  // the launcher names the process, not the agent
      threads.emplace_back([&, o, agent_log, i] { codes[i] = fly(*scenario, o, agent_log, stop); });
    }
    for (auto& t : threads) t.join();
    int code = hfc::app::kOk;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (codes[i] != hfc::app::kOk) log->error("agent {} exited with code {} ({})", ids[i], codes[i], hfc::exit_meaning(codes[i]));
      if (code == hfc::app::kOk) code = codes[i];
    }
    return code;
  });
}
