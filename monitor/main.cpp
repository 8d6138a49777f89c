// hfc_monitor: observes the swarm over DDS and writes timeseries.csv and summary.json (hfc_sim's schema).
// Exit codes: common/exit_code.hpp and docs/configuration.md.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "app/process_main.hpp"
#include "monitor/monitor_node.hpp"
#include "monitor/run_directory.hpp"

#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  CLI::App app{"hfc_monitor: shows and records the formation errors of a running swarm"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common, /*paces=*/false);
  hfc::monitor::MonitorNode::Options opt;
  std::string out = "runs/dds";
  std::string view = "auto";
  bool quiet = false, overwrite = false;
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_flag("--overwrite", overwrite, "replace the run already in --out (its files are removed first)");
  app.add_option("--view", view, "auto (full screen on a TTY, else lines), tui, line")
      ->check(CLI::IsMember({"auto", "tui", "line"}))
      ->capture_default_str();
  app.add_option("--line-period", opt.print_period, "seconds between lines in line view")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "print only the final summary");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    opt.out_dir = out;
    using View = hfc::monitor::MonitorNode::View;
    const bool tty = isatty(STDOUT_FILENO) && std::getenv("TERM") && std::string(std::getenv("TERM")) != "dumb";
    opt.view = quiet ? View::kQuiet : (view == "tui" || (view == "auto" && tty)) ? View::kTui : View::kLine;
    // Validate everything before the output tree is touched.
    auto [log, scenario, exit_code] = hfc::app::start(common, "monitor");
    if (!scenario) return exit_code;
    try {
      hfc::monitor::prepare_run_directory(opt.out_dir, overwrite, scenario->sources);
    } catch (const hfc::ConfigError& e) {
      for (const auto& m : e.messages()) log->error("{}", m);
      return hfc::kExitBadConfig;
    }
    // The full-screen view owns the terminal: a log that would land on it goes to a file instead.
    if (opt.view == View::kTui && isatty(STDERR_FILENO)) {
      spdlog::drop("monitor");
      log = hfc::app::make_file_logger("monitor", (opt.out_dir / "monitor.log").string());
    }
    opt.provenance = hfc::app::provenance_json();
    const auto& stop = hfc::app::stop_flag();
    try {
      hfc::monitor::MonitorNode node(*scenario, opt, log);
      return node.run(stop);
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::kExitFailure;
    }
  });
}
