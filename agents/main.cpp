// hfc_agent --uav N: one UAV's hierarchical formation controller as a DDS process.
// Exit codes: see app/process_main.hpp and docs/configuration.md.
#include <CLI/CLI.hpp>

#include <cstdint>

#include "agents/agent_node.hpp"
#include "agents/rebuild_policy.hpp"
#include "app/process_main.hpp"
#include "app/realtime_scheduling.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hfc_agent: one UAV's controller (virtual agent, neural observer, sliding-mode loops) over DDS"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  hfc::agents::AgentNode::Options opt;
  bool no_monitor = false;
  app.add_option("--uav", opt.uav_id, "this agent's UAV id (1-based)")->required();
  app.add_flag("--no-monitor", no_monitor, "do not wait for a monitor and publish no diagnostics");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    opt.expect_monitor = !no_monitor;
    auto [log, scenario, exit_code] = hfc::app::start(common, "agent-" + std::to_string(opt.uav_id));
    if (!scenario) return exit_code;
    if (opt.uav_id < 1 || opt.uav_id > scenario->size()) {
      log->error("--uav {}: the scenario has UAVs 1..{}", opt.uav_id, scenario->size());
      return hfc::app::kBadConfig;
    }
    const auto& stop = hfc::app::stop_flag();
    try {
      const auto rt = hfc::app::apply_realtime_scheduling(scenario->dds.rt_priority);  // before any DDS thread
      if (rt.priority) log->info("real-time scheduling: {}", rt.describe());
      // A node cut off from the plant asks for a new one (agents/rebuild_policy.hpp says when to stop).
      hfc::agents::RebuildPolicy policy(scenario->dds.ready_timeout);
      for (;;) {
        std::uint64_t steps = 0;
        try {
          hfc::agents::AgentNode node(*scenario, opt, log);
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
        if (!hfc::agents::AgentNode::wait_for_interface(*scenario, policy, stop, *log))
          return stop ? hfc::app::kInterrupted : hfc::app::kTimeout;
      }
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::app::kFailure;
    }
  });
}
