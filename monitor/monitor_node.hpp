#pragma once
// DDS adapter of the monitor (hfc_monitor).  It assembles, for every step, the plant's telemetry and
// every agent's diagnostics into UavRecords, and hands them to the same RunRecorder as hfc_sim, so the
// DDS run writes the same timeseries.csv and summary.json.  It prints a progress line about once a
// second.  It never publishes anything the loop depends on.
#include <atomic>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "scenario/scenario.hpp"

namespace hfc::monitor {

class MonitorNode {
 public:
  enum class View { kTui, kLine, kQuiet };

  struct Options {
    std::filesystem::path out_dir = "runs/dds";
    View view = View::kLine;     ///< kTui: full-screen (a TTY); kLine: a line per period; kQuiet: the summary only
    double print_period = 1.0;   ///< [s] line period (the TUI redraws 4 times a second)
    nlohmann::ordered_json provenance;  ///< for summary.json
  };

  MonitorNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log);
  ~MonitorNode();

  /// 0 the run completed and was recorded, 1 incomplete, 3 the plant reported divergence, 130 stopped.
  int run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfc::monitor
