#include "app/process_main.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include <spdlog/cfg/env.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "app/version.hpp"

namespace hfc::app {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

Provenance& provenance_store() {
  static Provenance p;
  return p;
}

std::string iso8601_utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string program_name(const char* argv0) {
  const std::string s = argv0 ? argv0 : "hfc";
  const auto slash = s.rfind('/');
  return slash == std::string::npos ? s : s.substr(slash + 1);
}
}  // namespace

std::vector<std::string> CommonOptions::forwarded() const {
  std::vector<std::string> a{"--config", config};
  for (const auto& s : sets) a.insert(a.end(), {"--set", s});
  if (duration) a.insert(a.end(), {"--duration", *duration});
  if (domain) a.insert(a.end(), {"--domain", *domain});
  if (transport) a.insert(a.end(), {"--transport", *transport});
  if (realtime) a.push_back("--realtime");
  if (rate_factor) a.insert(a.end(), {"--rate-factor", *rate_factor});
  if (rt_priority) a.insert(a.end(), {"--rt-priority", *rt_priority});
  return a;
}

void add_config_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--config", o.config, "scenario YAML file")->required();
  app.add_option("--set", o.sets,
                 "override one key before validation, as key.path=value (YAML value; repeatable), e.g. "
                 "--set simulation.duration=20 --set 'uavs[0].mass=2.2'")
      ->take_all()
      ->allow_extra_args(false);
  app.add_flag("--print-config", o.print_config, "print the resolved configuration (bases merged, overrides applied) and exit");
  app.add_option("--duration", o.duration, "simulated time [s] (overrides simulation.duration)");
}

void add_common_options(CLI::App& app, CommonOptions& o, bool paces) {
  add_config_options(app, o);
  app.add_option("--domain", o.domain, "DDS domain id (overrides dds.domain)");
  app.add_option("--transport", o.transport, "shm | udp (loopback); overrides dds.transport")
      ->check(CLI::IsMember({"shm", "udp"}));
  if (paces) {
    app.add_flag("--realtime", o.realtime, "pace steps to wall time instead of lockstep");
    app.add_option("--rate-factor", o.rate_factor, "real-time speed-up, with --realtime");
    app.add_option("--rt-priority", o.rt_priority,
                   "SCHED_FIFO priority 1-99 for this process, its memory locked (overrides dds.rt_priority; "
                   "0: normal scheduling); refused, with the reason, where not permitted");
  } else {
    app.add_flag("--realtime", o.realtime, "the run is paced to wall time (as the plant was told); this program does not pace");
    app.add_option("--rate-factor", o.rate_factor, "the run's real-time speed-up (as the plant was told)");
    app.add_option("--rt-priority", o.rt_priority,
                   "the plant's and agents' SCHED_FIFO priority (checked; this program is not in the control "
                   "loop and keeps normal scheduling)");
  }
}

ScenarioOverrides overrides(const CommonOptions& o, std::vector<SetOverride> extra) {
  ScenarioOverrides ov;
  for (const auto& s : o.sets) ov.sets.push_back(parse_set_argument(s));
  for (auto& e : extra) ov.sets.push_back(std::move(e));
  if (o.duration) ov.sets.push_back({"--duration", "simulation.duration", *o.duration});
  if (o.domain) ov.sets.push_back({"--domain", "dds.domain", *o.domain});
  if (o.transport) ov.sets.push_back({"--transport", "dds.transport", *o.transport});
  if (o.realtime) ov.sets.push_back({"--realtime", "dds.realtime", "true"});
  if (o.rate_factor) ov.sets.push_back({"--rate-factor", "dds.rate_factor", *o.rate_factor});
  if (o.rt_priority) ov.sets.push_back({"--rt-priority", "dds.rt_priority", *o.rt_priority});
  return ov;
}

std::optional<Scenario> load(const CommonOptions& o, spdlog::logger& log, std::vector<SetOverride> extra) {
  try {
    return load_scenario(o.config, overrides(o, std::move(extra)));
  } catch (const ConfigError& e) {
    for (const auto& m : e.messages()) log.error("{}", m);
    return std::nullopt;
  }
}

int print_config(const Scenario& s) {
  std::fputs(s.resolved_yaml.c_str(), stdout);
  return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kExitOk : kExitFailure;
}

Start start(const CommonOptions& o, const std::string& logger_name, std::vector<SetOverride> extra) {
  Start st;
  st.log = make_logger(logger_name);
  st.scenario = load(o, *st.log, std::move(extra));
  if (!st.scenario) {
    st.exit_code = kExitBadConfig;
  } else if (o.print_config) {
    st.exit_code = print_config(*st.scenario);
    st.scenario.reset();
  }
  return st;
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string name = program_name(argc > 0 ? argv[0] : nullptr);
  app.set_version_flag("--version", name + " " + version() + " (" + git_commit() + ")");
  std::string level;
  app.add_option("--log-level", level, "trace, debug, info (default), warn, error, critical or off; else SPDLOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  Provenance& p = provenance_store();
  p.version = version();
  p.git_commit = git_commit();
  p.started_at = iso8601_utc_now();
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) p.host = host;
  p.command_line.assign(argv, argv + argc);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\nRun with --help for more information.\n", name.c_str(), e.what());
    return kExitBadConfig;
  }
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug, or per logger: SPDLOG_LEVEL=plant=debug
  if (!level.empty()) spdlog::set_level(spdlog::level::from_str(level));
  try {
    return body();
  } catch (const ConfigError& e) {
    for (const auto& m : e.messages()) std::fprintf(stderr, "%s: %s\n", name.c_str(), m.c_str());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return kExitFailure;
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

const Provenance& provenance() { return provenance_store(); }

nlohmann::ordered_json provenance_json() {
  const Provenance& p = provenance_store();
  return {{"version", p.version}, {"git_commit", p.git_commit}, {"command_line", p.command_line},
          {"started_at", p.started_at}, {"host", p.host}};
}

std::string number_text(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace hfc::app
