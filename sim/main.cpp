// hfc_sim: the in-process closed loop of Section 4, written to DIR/timeseries.csv and DIR/summary.json.
// Exit codes: 0 success, 1 runtime error (I/O), 2 bad configuration or arguments, 3 the loop diverged.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/scenario_loader.hpp"
#include "monitor/run_recorder.hpp"
#include "sim/swarm_simulation.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_sim: in-process hierarchical formation control simulation (no DDS)"};
  std::string config_path;
  std::string variant;
  std::string out_dir = "runs/sim";
  std::optional<double> duration, t_step;
  bool quiet = false;
  app.add_option("--config", config_path, "scenario YAML file")->required();
  app.add_option("--variant", variant, "controller variant, overrides the config")->check(CLI::IsMember({"tsc", "toc"}));
  app.add_option("--duration", duration, "simulated time [s], overrides the config");
  app.add_option("--t-step", t_step, "control step [s], overrides the config");
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress display");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : hfc::ConfigError::kExitCode;
  }

  auto log = spdlog::stderr_color_mt("sim");
  log->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");

  hfc::ScenarioOverrides overrides;
  if (!variant.empty()) overrides.variant = hfc::parse_variant(variant);
  overrides.duration = duration;
  overrides.t_step = t_step;
  std::optional<hfc::Scenario> scenario;
  try {
    scenario.emplace(hfc::load_scenario(config_path, overrides));
  } catch (const hfc::ConfigError& e) {
    for (const auto& m : e.messages()) log->error("{}", m);
    return hfc::ConfigError::kExitCode;
  }
  const hfc::Scenario& s = *scenario;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    hfc::monitor::RunMetadata meta{s.name, config_path, hfc::variant_name(s.variant), "in-process",
                                   s.t_step,  s.duration,  s.size()};
    hfc::monitor::RunSummary::Params sp{s.t_step, s.total_steps(), s.bound_window, 4.0};
    hfc::monitor::RunRecorder recorder(out_dir, meta, sp, s.record_every_steps);
    {
      std::ofstream cfg(std::filesystem::path(out_dir) / "config.yaml");
      cfg << s.resolved_yaml;
    }

    hfc::sim::SwarmSimulation sim(s);
    std::vector<hfc::monitor::UavRecord> records(static_cast<size_t>(s.size()));
    const bool tty = !quiet && isatty(STDOUT_FILENO);
    const auto start = std::chrono::steady_clock::now();
    auto last_draw = start;
    const std::int64_t steps = s.total_steps();
    std::string failure;
    bool diverged = false, interrupted = false;
    for (std::int64_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * s.t_step;
      if (!sim.step(records, failure)) {
        diverged = true;
        break;
      }
      const auto& norms = recorder.record(k, t, records);
      if (!std::isfinite(norms.formation_error)) {
        diverged = true;
        failure = "formation error is not finite at t = " + std::to_string(t) + " s";
        break;
      }
      if (g_stop) {
        interrupted = true;
        failure = "interrupted";
        break;
      }
      if (tty && (k & 255) == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_draw > std::chrono::milliseconds(200)) {
          last_draw = now;
          std::printf("\r  t = %7.2f / %.0f s   formation error %.3e m   ", t, s.duration, norms.formation_error);
          std::fflush(stdout);
        }
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (tty) std::printf("\r%*s\r", 70, "");
    recorder.finish(wall, diverged, failure, {{"faults", sim.fault_report().to_json()}});
    const auto r = recorder.summary().result();
    const double sim_time = static_cast<double>(r.steps) * s.t_step;
    if (diverged) {
      log->error("diverged: {}", failure);
    } else if (interrupted) {
      log->warn("interrupted at t = {:.3f} s", sim_time);
    }
    std::printf("%s %s: %.1f s simulated in %.2f s (%.0fx real time); final formation error %.3e m; wrote %s\n",
                s.name.c_str(), hfc::variant_name(s.variant), sim_time, wall, sim_time / wall,
                recorder.last_norms().formation_error, out_dir.c_str());
    if (diverged) return 3;
    return interrupted ? 130 : 0;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
