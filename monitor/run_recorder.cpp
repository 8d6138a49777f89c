#include "monitor/run_recorder.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "monitor/run_directory.hpp"

namespace hfc::monitor {
namespace {

void append(std::string& s, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip representation
  s.append(buf, res.ptr);
}

// The per-UAV columns, in order: one table gives both the header and every row, so that they cannot
// disagree (schema 1 wrote the state as UavState stacks it, under names in another order).
struct UavColumn {
  const char* name;
  double (*value)(const UavRecord&);
};

constexpr UavColumn kUavColumns[] = {
    {"x", [](const UavRecord& u) { return u.state.x(0); }},
    {"y", [](const UavRecord& u) { return u.state.x(1); }},
    {"z", [](const UavRecord& u) { return u.state.x(2); }},
    {"vx", [](const UavRecord& u) { return u.state.v(0); }},
    {"vy", [](const UavRecord& u) { return u.state.v(1); }},
    {"vz", [](const UavRecord& u) { return u.state.v(2); }},
    {"roll", [](const UavRecord& u) { return u.state.x(3); }},
    {"pitch", [](const UavRecord& u) { return u.state.x(4); }},
    {"yaw", [](const UavRecord& u) { return u.state.x(5); }},
    {"roll_rate", [](const UavRecord& u) { return u.state.v(3); }},
    {"pitch_rate", [](const UavRecord& u) { return u.state.v(4); }},
    {"yaw_rate", [](const UavRecord& u) { return u.state.v(5); }},
    {"xd", [](const UavRecord& u) { return u.reference(0); }},
    {"yd", [](const UavRecord& u) { return u.reference(1); }},
    {"zd", [](const UavRecord& u) { return u.reference(2); }},
    {"thrust", [](const UavRecord& u) { return u.thrust; }},
    {"tau1", [](const UavRecord& u) { return u.tau(0); }},
    {"tau2", [](const UavRecord& u) { return u.tau(1); }},
    {"tau3", [](const UavRecord& u) { return u.tau(2); }},
    {"f1", [](const UavRecord& u) { return u.motor_forces(0); }},
    {"f2", [](const UavRecord& u) { return u.motor_forces(1); }},
    {"f3", [](const UavRecord& u) { return u.motor_forces(2); }},
    {"f4", [](const UavRecord& u) { return u.motor_forces(3); }},
    {"what_x", [](const UavRecord& u) { return u.w_hat(0); }},
    {"what_y", [](const UavRecord& u) { return u.w_hat(1); }},
    {"what_z", [](const UavRecord& u) { return u.w_hat(2); }},
    {"what_roll", [](const UavRecord& u) { return u.w_hat(3); }},
    {"what_pitch", [](const UavRecord& u) { return u.w_hat(4); }},
    {"what_yaw", [](const UavRecord& u) { return u.w_hat(5); }},
    {"w_tilde", [](const UavRecord& u) { return (u.w_true - u.w_hat).norm(); }},
    {"pos_err", [](const UavRecord& u) { return position_error(u); }},
    {"delta_x_bar", [](const UavRecord& u) { return u.delta_x_bar.norm(); }},
    {"s_bar", [](const UavRecord& u) { return u.s_bar.norm(); }},
    {"status", [](const UavRecord& u) { return static_cast<double>(u.status); }},
};

}  // namespace

std::vector<std::string> RunRecorder::columns(int n_uavs) {
  std::vector<std::string> cols{"t"};
  for (int i = 1; i <= n_uavs; ++i)
    for (const UavColumn& c : kUavColumns) cols.push_back("uav" + std::to_string(i) + "_" + c.name);
  for (const char* c : StackedNorms::kNames) cols.emplace_back(c);
  return cols;
}

std::vector<std::string> RunRecorder::early_columns(int n_uavs) {
  std::vector<std::string> cols{"t"};
  for (int i = 1; i <= n_uavs; ++i)
    for (const char* c : {"thrust", "tau1", "tau2", "tau3"}) cols.push_back("uav" + std::to_string(i) + "_" + c);
  return cols;
}

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::kCompleted: return "completed";
    case StopReason::kInterrupted: return "interrupted";
    case StopReason::kDiverged: return "diverged";
    case StopReason::kIncomplete: return "incomplete";
  }
  return "incomplete";
}

namespace {

std::string header_line(const std::vector<std::string>& cols) {
  std::string h;
  for (size_t i = 0; i < cols.size(); ++i) h += (i ? "," : "") + cols[i];
  return h + "\n";
}

void open_partial(std::ofstream& out, const std::filesystem::path& path) {
  const auto tmp = partial_path(path);
  out.open(tmp, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out) throw std::runtime_error(tmp.string() + ": cannot open for writing: " + std::strerror(errno));
}

nlohmann::ordered_json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunMetadata& meta,
                         const RunSummary::Params& summary, std::int64_t record_every_steps)
    : dir_(dir),
      meta_(meta),
      summary_(summary, meta.n_uavs),
      record_every_(record_every_steps),
      early_last_step_(std::min<std::int64_t>(std::llround(summary.early_window / summary.t_step),
                                              summary.total_steps - 1)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_.string() + ": cannot create the output directory: " + ec.message());
  open_partial(csv_, dir_ / "timeseries.csv");
  open_partial(early_, dir_ / "early_inputs.csv");
  write_line(csv_, dir_ / "timeseries.csv", header_line(columns(meta_.n_uavs)));
  write_line(early_, dir_ / "early_inputs.csv", header_line(early_columns(meta_.n_uavs)));
  line_.reserve(8192);
}

void RunRecorder::write_config(const std::string& resolved_yaml) const {
  write_file_atomically(dir_ / "config.yaml", resolved_yaml);
}

void RunRecorder::write_line(std::ofstream& out, const std::filesystem::path& path, const std::string& line) {
  out << line;
  if (!out) throw std::runtime_error(partial_path(path).string() + ": write failed: " + std::strerror(errno));
}

void RunRecorder::format_in_parallel(ParallelFor parallel_for, int chunks) {
  parallel_for_ = std::move(parallel_for);
  pieces_.assign(static_cast<size_t>(std::max(chunks, 1)), std::string());
}

template <typename Columns>
void RunRecorder::append_uavs(std::span<const UavRecord> uavs, const Columns& columns) {
  const auto put_all = [&](std::string& out, int begin, int end) {
    for (auto i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) columns(out, uavs[i]);
  };
  if (!parallel_for_) {
    put_all(line_, 0, static_cast<int>(uavs.size()));
    return;
  }
  parallel_for_(static_cast<int>(uavs.size()), [&](int chunk, int begin, int end) {
    std::string& piece = pieces_.at(static_cast<size_t>(chunk));
    piece.clear();
    put_all(piece, begin, end);
  });
  for (const std::string& piece : pieces_) line_ += piece;
}

const StackedNorms& RunRecorder::record(std::int64_t k, double t, std::span<const UavRecord> uavs) {
  last_ = stacked_norms(uavs);
  summary_.add(k, uavs, last_);
  const auto put = [](std::string& out, double v) {
    out += ',';
    append(out, v);
  };
  if (k <= early_last_step_) {
    line_.clear();
    append(line_, t);
    append_uavs(uavs, [&](std::string& out, const UavRecord& u) {
      put(out, u.thrust);
      for (int j = 0; j < 3; ++j) put(out, u.tau(j));
    });
    line_ += '\n';
    write_line(early_, dir_ / "early_inputs.csv", line_);
  }
  if (k % record_every_ != 0) return last_;

  line_.clear();
  append(line_, t);
  append_uavs(uavs, [&](std::string& out, const UavRecord& u) {
    for (const UavColumn& c : kUavColumns) put(out, c.value(u));
  });
  for (double v : last_.values()) put(line_, v);
  line_ += '\n';
  write_line(csv_, dir_ / "timeseries.csv", line_);
  return last_;
}

void RunRecorder::finish(const RunEnd& end, const nlohmann::ordered_json& extra) {
  if (finished_) return;
  finished_ = true;
  for (auto* out : {&csv_, &early_}) {
    out->flush();
    const bool ok = static_cast<bool>(*out);
    out->close();
    if (!ok || out->fail())
      throw std::runtime_error(partial_path(dir_ / (out == &csv_ ? "timeseries.csv" : "early_inputs.csv")).string() +
                               ": write failed: " + std::strerror(errno));
  }
  commit_partial(dir_ / "timeseries.csv");
  commit_partial(dir_ / "early_inputs.csv");

  const RunSummary::Result r = summary_.result();
  StopReason reason = end.reason;
  if (reason == StopReason::kCompleted && r.steps_flown < r.planned_steps) reason = StopReason::kIncomplete;
  const bool diverged = reason == StopReason::kDiverged;
  nlohmann::ordered_json js;
  js["schema"] = kSchema;
  js["scenario"] = meta_.scenario;
  js["config_file"] = meta_.config_file;
  js["variant"] = meta_.variant;
  js["runner"] = meta_.runner;
  js["n_uavs"] = meta_.n_uavs;
  js["t_step"] = meta_.t_step;
  js["duration"] = meta_.duration;
  js["completed"] = reason == StopReason::kCompleted;
  js["stop_reason"] = stop_reason_name(reason);
  js["stop_detail"] = end.detail.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(end.detail);
  js["planned_steps"] = r.planned_steps;
  js["steps_flown"] = r.steps_flown;
  js["flown_s"] = static_cast<double>(r.steps_flown) * meta_.t_step;
  js["bound_window_s"] = summary_.params().bound_window;
  js["bound_window_flown_s"] = r.bound_window_flown;
  js["bound_window_complete"] = r.bound_window_complete;
  js["steps"] = r.steps;
  js["missing_steps"] = r.missing_steps;
  js["diverged"] = diverged;
  js["divergence"] = diverged ? nlohmann::ordered_json(end.detail) : nlohmann::ordered_json(nullptr);
  js["wall_time_s"] = end.wall_time_s;
  js["max_roll_deg"] = r.max_roll_deg;
  js["max_pitch_deg"] = r.max_pitch_deg;
  auto& bounds = js["bounds"] = nlohmann::ordered_json::object();
  for (int j = 0; j < StackedNorms::kCount; ++j)
    bounds[StackedNorms::kNames[static_cast<size_t>(j)]] = r.bounds[static_cast<size_t>(j)];
  js["settle_time_s"] = {{"0.1", number_or_null(r.settle_time_0_1)}, {"0.01", number_or_null(r.settle_time_0_01)}};
  js["tv_tau_0_4s"] = r.tv_tau_early;
  js["tv_thrust_0_4s"] = r.tv_thrust_early;
  js["tv_tau_last_window"] = r.tv_tau_last_window;
  js["tv_thrust_last_window"] = r.tv_thrust_last_window;
  js["motor_force_min"] = r.motor_force_min;
  js["motor_force_max"] = r.motor_force_max;
  js["uav_steps"] = {{"flying", r.status_steps[0]}, {"held", r.status_steps[1]}, {"failsafe", r.status_steps[2]}};
  js["provenance"] = meta_.provenance;
  for (const auto& [key, value] : extra.items()) js[key] = value;
  // Non-finite numbers become null (nlohmann's dump); "replace" keeps odd bytes in names from throwing.
  write_file_atomically(dir_ / "summary.json", js.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
}

}  // namespace hfc::monitor
