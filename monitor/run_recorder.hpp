#pragma once
// Writes a run's files, identically for the in-process and the DDS runner:
//   DIR/timeseries.csv    one row every record_every_steps control steps (schema in docs/outputs.md)
//   DIR/early_inputs.csv  thrust and torques at every step of the first early_window (Figs 7-8 zoom)
//   DIR/summary.json      RunSummary's figures plus the run's metadata (schema in docs/outputs.md)
//   DIR/config.yaml       the resolved configuration (write_config)
// Every step goes through record(), so the summary is computed at the control rate.  Each file is
// written as NAME.partial and renamed when complete (finish()); every write is checked, and a failed
// one (a full disk) throws std::runtime_error naming the file.  DIR is made ready by the caller
// (prepare_run_directory).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "monitor/formation_metrics.hpp"
#include "monitor/run_summary.hpp"

namespace hfc::monitor {

struct RunMetadata {
  std::string scenario;       ///< scenario name
  std::string config_file;    ///< path it was loaded from
  std::string variant;        ///< "tsc" / "toc"
  std::string runner;         ///< "in-process", "dds-lockstep", "dds-realtime"
  double t_step = 1e-3;       ///< [s]
  double duration = 0.0;      ///< planned [s]
  int n_uavs = 0;
  /// Who ran it: {"version", "git_commit", "command_line", "started_at", "host"}; null if unknown.
  nlohmann::ordered_json provenance;
};

/// Why a run ended, for summary.json's "stop_reason".
enum class StopReason { kCompleted, kInterrupted, kDiverged, kIncomplete };
const char* stop_reason_name(StopReason r);

struct RunEnd {
  double wall_time_s = 0.0;
  StopReason reason = StopReason::kCompleted;
  std::string detail;  ///< the divergence or the failure, for "divergence" / "stop_detail"
};

class RunRecorder {
 public:
  /// 2: the CSV's columns hold what their names say.  Schema 1 wrote, under the names vx vy vz, roll
  /// pitch yaw, and under roll pitch yaw, vx vy vz (hfc_plot reads both).
  static constexpr int kSchema = 2;

  /// Opens DIR/timeseries.csv.partial and DIR/early_inputs.csv.partial.  Throws std::runtime_error
  /// naming the path on failure.
  RunRecorder(const std::filesystem::path& dir, const RunMetadata& meta, const RunSummary::Params& summary,
              std::int64_t record_every_steps);

  /// Calls fn(chunk, begin, end) once for each of a fixed number of contiguous chunks of [0, n), in any
  /// order and on any thread, and returns when all are done (hfc_sim's StepPool::run).
  using ParallelFor = std::function<void(int n, const std::function<void(int chunk, int begin, int end)>& fn)>;

  /// From now on the rows' UAV columns are formatted in `chunks` pieces by `parallel_for`, which cuts the
  /// UAVs into that many.  The files are the same.
  void format_in_parallel(ParallelFor parallel_for, int chunks);

  /// DIR/config.yaml (atomically).
  void write_config(const std::string& resolved_yaml) const;

  /// Step k (increasing from 0; see RunSummary::add for gaps) at time t [s].  Returns its stacked norms.
  const StackedNorms& record(std::int64_t k, double t, std::span<const UavRecord> uavs);

  /// Completes the CSVs and writes summary.json.  `extra` (an object) is appended at the top level.
  /// A run that ends kCompleted but flew fewer steps than planned is written as kIncomplete.
  void finish(const RunEnd& end, const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());

  const StackedNorms& last_norms() const { return last_; }
  const RunSummary& summary() const { return summary_; }
  const std::filesystem::path& dir() const { return dir_; }

  /// CSV header for n UAVs, in column order.
  static std::vector<std::string> columns(int n_uavs);
  /// early_inputs.csv header.
  static std::vector<std::string> early_columns(int n_uavs);

 private:
  void write_line(std::ofstream& out, const std::filesystem::path& path, const std::string& line);
  /// Appends, for every UAV of `uavs` in order, ',' and each value `columns` gives, to line_.
  template <typename Columns>
  void append_uavs(std::span<const UavRecord> uavs, const Columns& columns);

  std::filesystem::path dir_;
  RunMetadata meta_;
  RunSummary summary_;
  std::int64_t record_every_;
  std::int64_t early_last_step_;  ///< early_inputs.csv holds steps 0..early_last_step_
  std::ofstream csv_, early_;
  std::string line_;
  ParallelFor parallel_for_;
  std::vector<std::string> pieces_;  ///< per chunk, with parallel_for_
  StackedNorms last_;
  bool finished_ = false;
};

}  // namespace hfc::monitor
