// hfc_sim: the in-process closed loop of Section 4, written to DIR/timeseries.csv and DIR/summary.json.
// Exit codes (common/exit_code.hpp): 0 success, 1 runtime error (I/O, a full disk), 2 bad configuration
// or arguments, 3 the loop diverged, 130 interrupted (the files then say so: completed false).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/process_main.hpp"
#include "monitor/run_directory.hpp"
#include "monitor/run_recorder.hpp"
#include "sim/swarm_simulation.hpp"

namespace {

int simulate(const hfc::Scenario& s, const std::string& config_path, const std::string& out_dir, bool overwrite,
             bool quiet, int threads, spdlog::logger& log) {
  hfc::monitor::prepare_run_directory(out_dir, overwrite, s.sources);
  hfc::monitor::RunMetadata meta{s.name,     config_path, hfc::variant_name(s.variant), "in-process",
                                 s.t_step,   s.duration,  s.size(),                     hfc::app::provenance_json()};
  hfc::monitor::RunSummary::Params sp{s.t_step, s.total_steps(), s.bound_window, 4.0};
  hfc::monitor::RunRecorder recorder(out_dir, meta, sp, s.record_every_steps);
  recorder.write_config(s.resolved_yaml);

  const auto& stop = hfc::app::stop_flag();
  hfc::sim::SwarmSimulation sim(s, hfc::sim::simulation_threads(threads, s.size(), std::thread::hardware_concurrency()));
  if (sim.threads() > 1)
    recorder.format_in_parallel([&sim](int n, const auto& fn) { sim.pool().run(n, fn); }, sim.pool().chunks(s.size()));
  std::vector<hfc::monitor::UavRecord> records(static_cast<size_t>(s.size()));
  const bool tty = !quiet && isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto last_draw = start;
  const std::int64_t steps = s.total_steps();
  hfc::monitor::RunEnd end;
  for (std::int64_t k = 0; k < steps; ++k) {
    if (stop) {
      end.reason = hfc::monitor::StopReason::kInterrupted;
      end.detail = "interrupted by a signal at t = " + hfc::app::number_text(static_cast<double>(k) * s.t_step) + " s";
      break;
    }
    const double t = static_cast<double>(k) * s.t_step;
    if (!sim.step(records, end.detail)) {
      end.reason = hfc::monitor::StopReason::kDiverged;
      break;
    }
    const auto& norms = recorder.record(k, t, records);
    if (!std::isfinite(norms.formation_error)) {
      end.reason = hfc::monitor::StopReason::kDiverged;
      end.detail = "formation error is not finite at t = " + hfc::app::number_text(t) + " s";
      break;
    }
    if (tty && (k & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_draw > std::chrono::milliseconds(200)) {
        last_draw = now;
        std::fprintf(stderr, "\r  t = %7.2f / %.0f s   formation error %.3e m   ", t, s.duration, norms.formation_error);
        std::fflush(stderr);
      }
    }
  }
  end.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (tty) std::fprintf(stderr, "\r%*s\r", 70, "");
  recorder.finish(end, {{"faults", sim.fault_report().to_json()}});
  const auto r = recorder.summary().result();
  const double sim_time = static_cast<double>(r.steps_flown) * s.t_step;
  if (end.reason == hfc::monitor::StopReason::kDiverged) log.error("diverged: {}", end.detail);
  if (end.reason == hfc::monitor::StopReason::kInterrupted) log.warn("interrupted at t = {:.3f} s", sim_time);
  if (r.steps_flown == 0) {
    std::printf("%s %s: no step flown; wrote %s\n", s.name.c_str(), hfc::variant_name(s.variant), out_dir.c_str());
  } else {
    std::printf("%s %s: %.1f s simulated in %.2f s (%.0fx real time); final formation error %.3e m; wrote %s\n",
                s.name.c_str(), hfc::variant_name(s.variant), sim_time, end.wall_time_s,
                sim_time / std::max(end.wall_time_s, 1e-9), recorder.last_norms().formation_error, out_dir.c_str());
  }
  switch (end.reason) {
    case hfc::monitor::StopReason::kDiverged: return hfc::kExitDiverged;
    case hfc::monitor::StopReason::kInterrupted: return hfc::kExitInterrupted;
    default: return hfc::kExitOk;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_sim: in-process hierarchical formation control simulation (no DDS)"};
  hfc::app::CommonOptions common;
  hfc::app::add_config_options(app, common);
  std::optional<std::string> variant, t_step;
  std::string out_dir = "runs/sim";
  bool quiet = false, overwrite = false;
  int threads = 0;
  app.add_option("--variant", variant, "controller variant tsc | toc (overrides simulation.variant)")
      ->check(CLI::IsMember({"tsc", "toc"}));
  app.add_option("--t-step", t_step, "control step [s] (overrides simulation.t_step)");
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_flag("--overwrite", overwrite, "replace the run already in --out (its files are removed first)");
  app.add_flag("--quiet", quiet, "no progress display");
  app.add_option("--threads", threads,
                 "threads for the agents' and the airframes' steps, 0 = automatic: 2 from 24 UAVs on 2 or more "
                 "cores, else 1. The files are the same for any number")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  return hfc::app::run(app, argc, argv, [&]() -> int {
    std::vector<hfc::SetOverride> extra;
    if (variant) extra.push_back({"--variant", "simulation.variant", *variant});
    if (t_step) extra.push_back({"--t-step", "simulation.t_step", *t_step});
    auto [log, scenario, exit_code] = hfc::app::start(common, "sim", extra);
    if (!scenario) return exit_code;
    try {
      return simulate(*scenario, common.config, out_dir, overwrite, quiet, threads, *log);
    } catch (const hfc::ConfigError& e) {
      for (const auto& m : e.messages()) log->error("{}", m);
      return hfc::kExitBadConfig;
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::kExitFailure;
    }
  });
}
