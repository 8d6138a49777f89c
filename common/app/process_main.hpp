#pragma once
// What every hfc process main shares: the common command-line options, loading the scenario with
// them (exit code 2 on a bad configuration, every problem logged), a named logger, and SIGINT/SIGTERM
// turned into a stop flag.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/logger.h>

#include "common/scenario_loader.hpp"

namespace hfc::app {

/// Exit codes shared by hfc_plant, hfc_agent, hfc_monitor and hfc_launch (documented in the README).
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,        ///< runtime failure (DDS entity, I/O, incomplete run)
  kBadConfig = 2,      ///< bad configuration or arguments
  kDiverged = 3,       ///< the loop diverged (non-finite state)
  kTimeout = 4,        ///< peers not ready in time, or lost in lockstep
  kInterrupted = 130,  ///< SIGINT / SIGTERM
};

struct CommonOptions {
  std::string config;
  std::optional<int> domain;
  std::optional<std::string> transport;
  std::optional<double> duration;
  bool realtime = false;
  std::optional<double> rate_factor;
};

void add_common_options(CLI::App& app, CommonOptions& o);

/// Loads the scenario with the command-line overrides; logs every problem and returns nullopt on error.
std::optional<Scenario> load(const CommonOptions& o, spdlog::logger& log);

/// Logger named after the process ("plant", "agent-3", "monitor"), to stderr.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name);

/// The same, into a file (a process whose terminal is a full-screen view).
std::shared_ptr<spdlog::logger> make_file_logger(const std::string& name, const std::string& path);

/// Installs SIGINT/SIGTERM handlers that set the returned flag.
const std::atomic<bool>& stop_flag();

}  // namespace hfc::app
