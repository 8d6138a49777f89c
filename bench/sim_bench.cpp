// hfc_bench_sim: speed of the in-process closed loop (no DDS), the baseline the DDS runs are
// compared with.  Prints simulated seconds per wall second and UAV-steps per second, best of
// --repeat runs, with and without recording.  A benchmark, not a test: it asserts nothing.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <filesystem>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/process_main.hpp"
#include "scenario/scenario_loader.hpp"
#include "monitor/run_directory.hpp"
#include "monitor/run_recorder.hpp"
#include "sim/swarm_simulation.hpp"

namespace {

double run(const hfc::Scenario& s, std::int64_t steps, int threads, hfc::monitor::RunRecorder* recorder) {
  hfc::sim::SwarmSimulation sim(s, threads);
  if (recorder && threads > 1)  // as hfc_sim does (sim/main.cpp)
    recorder->format_in_parallel([&sim](int n, const auto& fn) { sim.pool().run(n, fn); }, sim.pool().chunks(s.size()));
  std::vector<hfc::monitor::UavRecord> records(static_cast<size_t>(s.size()));
  std::string failure;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    if (!sim.step(records, failure)) {
      std::fprintf(stderr, "diverged: %s\n", failure.c_str());
      break;
    }
    if (recorder) recorder->record(k, static_cast<double>(k) * s.t_step, records);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_bench_sim: in-process closed-loop speed"};
  std::string config = "config/paper.yaml";
  double duration = 20.0;
  int repeat = 3;
  std::string thread_list = "1,2";
  app.add_option("--config", config)->capture_default_str();
  app.add_option("--duration", duration, "simulated seconds per run")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--repeat", repeat, "runs; the best is reported")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--threads", thread_list, "comma-separated thread counts to compare (SwarmSimulation's StepPool)")
      ->capture_default_str();
  return hfc::app::run(app, argc, argv, [&]() -> int {
    hfc::ScenarioOverrides o;
    o.duration = duration;
    const hfc::Scenario s = hfc::load_scenario(config, o);
    const std::int64_t steps = s.total_steps();
    std::vector<int> counts;
    for (std::size_t at = 0; at <= thread_list.size();) {
      const std::size_t comma = std::min(thread_list.find(',', at), thread_list.size());
      const int t = std::atoi(thread_list.substr(at, comma - at).c_str());
      if (t < 1 || t > 64) throw std::invalid_argument("--threads: '" + thread_list + "' is not a list of counts in 1..64");
      counts.push_back(t);
      at = comma + 1;
    }
    const auto dir = std::filesystem::temp_directory_path() / "hfc_bench_sim";
    const double sim_s = static_cast<double>(steps) * s.t_step;
    const double uav_steps = static_cast<double>(steps) * s.size();
    std::printf("in-process, %d UAVs, t_step %.4g s, %lld steps, best of %d, interleaved\n", s.size(), s.t_step,
                static_cast<long long>(steps), repeat);
    std::vector<double> best_core(counts.size(), 1e300), best_rec(counts.size(), 1e300);
    for (int r = 0; r < repeat; ++r)
      for (std::size_t c = 0; c < counts.size(); ++c) {
        best_core[c] = std::min(best_core[c], run(s, steps, counts[c], nullptr));
        hfc::monitor::prepare_run_directory(dir, true, s.sources);
        hfc::monitor::RunRecorder rec(dir, {s.name, config, "tsc", "bench", s.t_step, s.duration, s.size(), nullptr},
                                      {s.t_step, steps, s.bound_window, 4.0}, s.record_every_steps);
        best_rec[c] = std::min(best_rec[c], run(s, steps, counts[c], &rec));
        rec.finish({});
      }
    std::filesystem::remove_all(dir);
    for (std::size_t c = 0; c < counts.size(); ++c) {
      std::printf("  %d thread(s), control loop only : %8.1f x real time  %10.0f steps/s  %11.0f UAV-steps/s  %6.3f us/UAV-step\n",
                  counts[c], sim_s / best_core[c], steps / best_core[c], uav_steps / best_core[c], 1e6 * best_core[c] / uav_steps);
      std::printf("  %d thread(s), with recording    : %8.1f x real time  %10.0f steps/s  %11.0f UAV-steps/s  %6.3f us/UAV-step\n",
                  counts[c], sim_s / best_rec[c], steps / best_rec[c], uav_steps / best_rec[c], 1e6 * best_rec[c] / uav_steps);
    }
    return hfc::kExitOk;
  });
}
