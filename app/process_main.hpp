#pragma once
// What every hfc program's main shares:
//   - the common options (--config, --set, --print-config, --duration; the DDS ones for the DDS
//     programs), with numbers passed on as the user typed them, so that the loader validates them
//     and names the flag;
//   - run(): parsing and every error turned into an exit code and a message, never an abort, plus
//     --version and --log-level (and spdlog's SPDLOG_LEVEL) for every program;
//   - loading the scenario with those overrides; a named logger; SIGINT/SIGTERM as a stop flag;
//   - provenance for summary.json.
// Exit codes: common/exit_code.hpp.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "common/exit_code.hpp"
#include "scenario/scenario_loader.hpp"

namespace hfc::app {

// The DDS programs' historical names for the exit codes.
inline constexpr int kOk = kExitOk;
inline constexpr int kFailure = kExitFailure;
inline constexpr int kBadConfig = kExitBadConfig;
inline constexpr int kDiverged = kExitDiverged;
inline constexpr int kTimeout = kExitTimeout;
inline constexpr int kInterrupted = kExitInterrupted;

struct CommonOptions {
  std::string config;
  std::vector<std::string> sets;  ///< --set key.path=value, in order
  bool print_config = false;
  // As typed: the loader parses and checks them like the file (a number that is not, an empty one).
  std::optional<std::string> duration, domain, transport, rate_factor, rt_priority;
  bool realtime = false;

  /// These, as command-line arguments again, exactly as given (for the launcher's children).
  std::vector<std::string> forwarded() const;
};

/// --config, --set, --print-config, --duration.
void add_config_options(CLI::App& app, CommonOptions& o);
/// add_config_options, plus --domain, --transport, --realtime, --rate-factor, --rt-priority.  `paces`: this program
/// paces the loop (the plant, the agents); the others only read whether the run is paced.
void add_common_options(CLI::App& app, CommonOptions& o, bool paces = true);

/// The overrides of o, after `extra` (a program's own: --variant, --t-step).  Throws ConfigError.
ScenarioOverrides overrides(const CommonOptions& o, std::vector<SetOverride> extra = {});

/// Loads the scenario with the command-line overrides; logs every problem and returns nullopt on error.
std::optional<Scenario> load(const CommonOptions& o, spdlog::logger& log, std::vector<SetOverride> extra = {});

/// --print-config: the resolved configuration on stdout.  Returns the exit code.
int print_config(const Scenario& s);

/// How every program's body starts: its logger, then its scenario, or the exit code that ends it now.
struct Start {
  std::shared_ptr<spdlog::logger> log;
  std::optional<Scenario> scenario;  ///< empty: return exit_code
  int exit_code = kExitOk;           ///< a bad configuration (2, logged), or --print-config done (0)
};
/// make_logger(logger_name), load(o, ..., extra), and --print-config (printed: no scenario, its exit code).
Start start(const CommonOptions& o, const std::string& logger_name, std::vector<SetOverride> extra = {});

/// Adds --version and --log-level to `app`, parses, and runs `body`.  A parse error prints
/// "NAME: message" and returns 2; --help and --version print and return 0.  A ConfigError escaping
/// body is logged line by line (exit 2), any other exception by its message (exit 1).
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// Logger named after the process ("plant", "agent-3", "monitor"), to stderr.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name);

/// The same, into a file (a process whose terminal is a full-screen view).
std::shared_ptr<spdlog::logger> make_file_logger(const std::string& name, const std::string& path);

/// Installs SIGINT/SIGTERM handlers that set the returned flag.
const std::atomic<bool>& stop_flag();

/// Who made a run: for summary.json's "provenance".
struct Provenance {
  std::string version, git_commit, started_at, host;
  std::vector<std::string> command_line;
};
/// Filled by run() from its argv and the start time.
const Provenance& provenance();
/// The same as summary.json's "provenance" object.
nlohmann::ordered_json provenance_json();

/// `v` in the shortest text that reads back to the same double ("0.0000001" -> "1e-07").
std::string number_text(double v);

}  // namespace hfc::app
