// hfc_agent --uav N: one UAV's hierarchical formation controller as a DDS process.
// hfc_agent --uavs 1-3,5: several agents in one process (an agent container), each still its own
// agent: its own participant, virtual-error topic, in-neighbour subscriptions, command and status, and
// its own thread; the process exits with the first failure's code in UAV order, 0 if none failed.
// Exit codes: see app/process_main.hpp and docs/configuration.md.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "agents/agent_node.hpp"
#include "agents/rebuild_policy.hpp"
#include "app/process_main.hpp"
#include "app/realtime_scheduling.hpp"
#include "common/uav_list.hpp"

namespace {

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
    log->info("{} agents in this process: UAV(s) {}", ids.size(), hfc::uav_list_text(ids));
    for (std::size_t i = 0; i < ids.size(); ++i) {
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
