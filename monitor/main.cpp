// hfc_monitor: observes the swarm over DDS and writes timeseries.csv and summary.json (hfc_sim's schema).
// Exit codes: see common/app/process_main.hpp and the README.
#include <CLI/CLI.hpp>

#include "common/app/process_main.hpp"
#include "monitor/monitor_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hfc_monitor: shows and records the formation errors of a running swarm"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  hfc::monitor::MonitorNode::Options opt;
  std::string out = "runs/dds";
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_flag("--quiet", opt.quiet, "print only the final summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? hfc::app::kOk : hfc::app::kBadConfig;
  }
  opt.out_dir = out;
  auto log = hfc::app::make_logger("monitor");
  const auto scenario = hfc::app::load(common, *log);
  if (!scenario) return hfc::app::kBadConfig;
  const auto& stop = hfc::app::stop_flag();
  try {
    hfc::monitor::MonitorNode node(*scenario, opt, log);
    return node.run(stop);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return hfc::app::kFailure;
  }
}
