// hfc_plant: every airframe of the scenario (Eq 1) as one DDS process.
// Exit codes: see app/process_main.hpp and docs/configuration.md.
#include <CLI/CLI.hpp>

#include "app/process_main.hpp"
#include "app/realtime_scheduling.hpp"
#include "plant/plant_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hfc_plant: simulates every airframe and drives the lockstep (or real-time) loop over DDS"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  bool no_monitor = false;
  std::string stats;
  app.add_flag("--no-monitor", no_monitor, "do not wait for a monitor and publish no telemetry");
  app.add_option("--stats", stats, "write steps/s and the round trip's p50/p99 to this JSON file");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    auto [log, scenario, exit_code] = hfc::app::start(common, "plant");
    if (!scenario) return exit_code;
    const auto& stop = hfc::app::stop_flag();
    try {
      const auto rt = hfc::app::apply_realtime_scheduling(scenario->dds.rt_priority);  // before any DDS thread
      if (rt.priority) log->info("real-time scheduling: {}", rt.describe());
      hfc::plant::PlantNode node(*scenario, {.expect_monitor = !no_monitor, .stats_file = stats}, log);
      return node.run(stop);
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::app::kFailure;
    }
  });
}
