#include "common/app/process_main.hpp"

#include <csignal>
#include <cstdlib>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace hfc::app {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--config", o.config, "scenario YAML file")->required();
  app.add_option("--domain", o.domain, "DDS domain id (overrides dds.domain)");
  app.add_option("--transport", o.transport, "shm | udp (loopback); overrides dds.transport")
      ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--duration", o.duration, "simulated time [s] (overrides simulation.duration)");
  app.add_flag("--realtime", o.realtime, "pace steps to wall time instead of lockstep");
  app.add_option("--rate-factor", o.rate_factor, "real-time speed-up, with --realtime");
}

std::optional<Scenario> load(const CommonOptions& o, spdlog::logger& log) {
  ScenarioOverrides ov;
  ov.domain = o.domain;
  ov.transport = o.transport;
  ov.duration = o.duration;
  if (o.realtime) ov.realtime = true;
  ov.rate_factor = o.rate_factor;
  try {
    return load_scenario(o.config, ov);
  } catch (const ConfigError& e) {
    for (const auto& m : e.messages()) log.error("{}", m);
    return std::nullopt;
  }
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  auto log = spdlog::stderr_color_mt(name);
  // Under hfc_launch every line already starts with the process name.
  const char* launched = std::getenv("HFC_LAUNCHED");
  log->set_pattern(launched && *launched ? "[%H:%M:%S.%e] [%^%l%$] %v" : "[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  return log;
}

std::shared_ptr<spdlog::logger> make_file_logger(const std::string& name, const std::string& path) {
  auto log = spdlog::basic_logger_mt(name, path, true);
  log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  log->flush_on(spdlog::level::info);
  return log;
}

const std::atomic<bool>& stop_flag() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_stop;
}

}  // namespace hfc::app
