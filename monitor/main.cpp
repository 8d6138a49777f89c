// hfc_monitor: observes the swarm over DDS and writes timeseries.csv and summary.json (hfc_sim's schema).
// Exit codes: see common/app/process_main.hpp and the README.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "common/app/process_main.hpp"
#include "monitor/monitor_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hfc_monitor: shows and records the formation errors of a running swarm"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  hfc::monitor::MonitorNode::Options opt;
  std::string out = "runs/dds";
  std::string view = "auto";
  bool quiet = false;
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_option("--view", view, "auto (full screen on a TTY, else lines), tui, line")
      ->check(CLI::IsMember({"auto", "tui", "line"}))
      ->capture_default_str();
  app.add_option("--line-period", opt.print_period, "seconds between lines in line view")->capture_default_str();
  app.add_flag("--quiet", quiet, "print only the final summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? hfc::app::kOk : hfc::app::kBadConfig;
  }
  opt.out_dir = out;
  using View = hfc::monitor::MonitorNode::View;
  const bool tty = isatty(STDOUT_FILENO) && std::getenv("TERM") && std::string(std::getenv("TERM")) != "dumb";
  opt.view = quiet ? View::kQuiet : (view == "tui" || (view == "auto" && tty)) ? View::kTui : View::kLine;
  // The full-screen view owns the terminal: a log that would land on it goes to a file instead.
  const bool log_to_file = opt.view == View::kTui && isatty(STDERR_FILENO);
  std::filesystem::create_directories(opt.out_dir);
  auto log = log_to_file ? hfc::app::make_file_logger("monitor", (opt.out_dir / "monitor.log").string())
                         : hfc::app::make_logger("monitor");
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
