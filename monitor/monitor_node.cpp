#include "monitor/monitor_node.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "common/dds/eigen_array.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topic_names.hpp"
#include "common/motor_mixer.hpp"
#include "common/scenario_loader.hpp"
#include "idl/hfcPubSubTypes.h"
#include "monitor/run_recorder.hpp"

namespace hfc::monitor {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct MonitorNode::Impl : public fdds::DataReaderListener {
  struct Pending {
    std::optional<msg::PlantTelemetry> telemetry;
    std::vector<std::optional<msg::AgentDiagnostics>> diag;
    int diag_count = 0;
  };

  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        log(std::move(logger)),
        n(scenario.size()),
        participant(scenario.dds, scenario.size(), "monitor"),
        records(static_cast<size_t>(n)) {
    using namespace hfc::msg;
    telemetry_reader = participant.reader<PlantTelemetryPubSubType>(dds::kTelemetryTopic, dds::kRecordProfile);
    diag_reader = participant.reader<AgentDiagnosticsPubSubType>(dds::kDiagnosticsTopic, dds::kRecordProfile);
    plant_status_reader = participant.reader<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    for (fdds::DataReader* r : {telemetry_reader, diag_reader, plant_status_reader}) r->set_listener(this);
  }

  ~Impl() override {
    for (fdds::DataReader* r : {telemetry_reader, diag_reader, plant_status_reader}) r->set_listener(nullptr);
  }

  Pending& pending_for(std::int64_t k) {
    Pending& p = pending[k];
    if (p.diag.empty()) p.diag.resize(static_cast<size_t>(n));
    return p;
  }

  // Listener (DDS threads): only wakes the main thread, which takes every sample itself.
  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      woken = true;
    }
    cv.notify_one();
  }

  void wait_and_drain() {
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait_for(lock, std::chrono::milliseconds(2), [this] { return woken; });
      woken = false;
    }
    fdds::SampleInfo info;
    for (msg::PlantTelemetry m; telemetry_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;) {
      if (!info.valid_data || static_cast<int>(m.uavs().size()) != n || m.step() < next_record) continue;
      pending_for(m.step()).telemetry = std::move(m);
    }
    for (msg::AgentDiagnostics m; diag_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;) {
      const int i = m.uav_id() - 1;
      if (!info.valid_data || i < 0 || i >= n || m.step() < next_record) continue;
      Pending& p = pending_for(m.step());
      if (!p.diag[static_cast<size_t>(i)]) ++p.diag_count;
      p.diag[static_cast<size_t>(i)] = m;
    }
    for (msg::PlantStatus m; plant_status_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
      if (info.valid_data) plant = m;
  }

  /// Fills records from one complete step: the same fields hfc_sim's fill_record sets.
  void assemble(const Pending& p) {
    const msg::PlantTelemetry& tel = *p.telemetry;
    for (int i = 0; i < n; ++i) {
      const msg::UavTruth& u = tel.uavs()[static_cast<size_t>(i)];
      const msg::AgentDiagnostics& d = *p.diag[static_cast<size_t>(i)];
      UavRecord& r = records[static_cast<size_t>(i)];
      r.state.x = dds::get<6>(u.x());
      r.state.v = dds::get<6>(u.v());
      r.w_true = dds::get<6>(u.w());
      r.status = static_cast<UavStatus>(u.mode());
      r.reference = dds::get<3>(d.reference());
      if (u.mode() == msg::UavMode::UAV_FLYING) {
        r.thrust = d.thrust();
        r.tau = dds::get<3>(d.tau());
        r.motor_forces = dds::get<4>(d.motor_forces());
      } else {  // what the plant applied instead
        r.motor_forces = dds::get<4>(u.applied_motor_forces());
        const Wrench w = wrench_from_motors(r.motor_forces);
        r.thrust = w.thrust;
        r.tau = w.tau;
      }
      r.w_hat = dds::get<6>(d.w_hat());
      r.x_tilde = dds::get<6>(d.x_tilde());
      r.s_tilde = dds::get<6>(d.s_tilde());
      r.delta_x_bar = dds::get<3>(d.delta_x_bar());
      r.s_bar = dds::get<3>(d.s_bar());
      r.delta_x_a = dds::get<3>(d.delta_x_a());
      r.delta_x_p = dds::get<3>(d.delta_x_p());
      r.s_a = dds::get<3>(d.s_a());
      r.s_p = dds::get<3>(d.s_p());
    }
  }

  void print_line(double t, const StackedNorms& norms, double rate) {
    int worst = 0;
    double worst_err = -1.0;
    for (int i = 0; i < n; ++i) {
      const double e = position_error(records[static_cast<size_t>(i)]);
      if (e > worst_err) worst_err = e, worst = i + 1;
    }
    std::printf("t %7.2f / %.0f s | %6.0f steps/s | %5.2fx real time | formation error %.3e m | worst UAV %d (%.2e m) | "
                "|w~| %.2e\n",
                t, s.duration, rate, rate * s.t_step, norms.formation_error, worst, worst_err, norms.w_tilde);
    std::fflush(stdout);
  }

  int run(const std::atomic<bool>& stop) {
    using namespace std::chrono;
    const std::int64_t total = s.total_steps();
    RunMetadata meta{s.name, s.source, variant_name(s.variant), s.dds.realtime ? "dds-realtime" : "dds-lockstep",
                     s.t_step, s.duration, n};
    RunRecorder recorder(opt.out_dir, meta, {s.t_step, total, s.bound_window, 4.0}, s.record_every_steps);
    {
      std::ofstream cfg(opt.out_dir / "config.yaml");
      cfg << s.resolved_yaml;
    }
    log->info("recording to {}", opt.out_dir.string());
    std::optional<Clock::time_point> first, ended_at;
    auto last_print = Clock::now();
    std::int64_t printed_at = 0;
    int code = 0;
    std::string failure;
    std::uint64_t held = 0, misses = 0;
    auto progress_at = Clock::now();
    std::int64_t progress_step = -1;
    while (true) {
      wait_and_drain();
      if (next_record != progress_step) {
        progress_step = next_record;
        progress_at = Clock::now();
      }
      // Record every complete step, in order.
      for (auto it = pending.find(next_record); it != pending.end() && it->second.telemetry && it->second.diag_count == n;
           it = pending.find(next_record)) {
        if (!first) first = Clock::now();
        assemble(it->second);
        held = it->second.telemetry->held_commands();
        misses = it->second.telemetry->deadline_misses();
        pending.erase(it);
        const double t = static_cast<double>(next_record) * s.t_step;
        const StackedNorms& norms = recorder.record(next_record, t, records);
        ++next_record;
        const auto now = Clock::now();
        if (!opt.quiet && now - last_print > duration<double>(opt.print_period)) {
          const double rate = static_cast<double>(next_record - printed_at) / duration<double>(now - last_print).count();
          last_print = now;
          printed_at = next_record;
          print_line(t, norms, rate);
        }
      }
      if (next_record >= total) break;
      // Never wait forever: no plant and no step for 2 x ready_timeout, or a stalled run for 2 x step_timeout.
      const double idle = duration<double>(Clock::now() - progress_at).count();
      const bool plant_waiting = plant && plant->phase() == msg::PlantPhase::PLANT_WAITING;
      const double limit = first ? 2.0 * s.dds.step_timeout : (plant_waiting ? 4.0 : 2.0) * s.dds.ready_timeout;
      if (idle > limit) {
        code = 4;
        failure = first ? "no new step for " + std::to_string(static_cast<int>(idle)) + " s"
                        : "no run started within " + std::to_string(static_cast<int>(idle)) + " s";
        break;
      }
      if (stop) {
        code = 130;
        failure = "interrupted";
        break;
      }
      // The plant's last status can overtake the last step's samples (other topics): allow a grace time.
      const bool ended = plant && (plant->phase() == msg::PlantPhase::PLANT_FAILED ||
                                   plant->phase() == msg::PlantPhase::PLANT_DONE);
      if (ended && !ended_at) ended_at = Clock::now();
      if (ended && Clock::now() - *ended_at > seconds(2)) {
        if (plant->phase() == msg::PlantPhase::PLANT_FAILED) {
          code = std::string(plant->message()) == "diverged" ? 3 : 1;
          failure = "plant failed: " + std::string(plant->message());
        } else {
          code = 1;
          failure = "plant finished but only " + std::to_string(next_record) + " of " + std::to_string(total) +
                    " steps were complete";
        }
        break;
      }
    }
    const double wall = first ? duration<double>(Clock::now() - *first).count() : 0.0;
    recorder.finish(wall, code == 3, failure,
                    {{"dds", "{\"transport\": \"" + s.dds.transport + "\", \"domain\": " + std::to_string(s.dds.domain) +
                                 ", \"held_commands\": " + std::to_string(held) +
                                 ", \"deadline_misses\": " + std::to_string(misses) + "}"}});
    const auto& norms = recorder.last_norms();
    std::printf("%s %s over DDS (%s): %lld steps in %.2f s (%.0f steps/s); final formation error %.3e m; wrote %s\n",
                s.name.c_str(), variant_name(s.variant), s.dds.transport.c_str(), static_cast<long long>(next_record),
                wall, wall > 0 ? static_cast<double>(next_record) / wall : 0.0, norms.formation_error,
                opt.out_dir.c_str());
    if (code != 0) log->error("{}", failure);
    return code;
  }

  const Scenario& s;
  Options opt;
  std::shared_ptr<spdlog::logger> log;
  int n;
  dds::Participant participant;
  fdds::DataReader* telemetry_reader = nullptr;
  fdds::DataReader* diag_reader = nullptr;
  fdds::DataReader* plant_status_reader = nullptr;

  std::mutex mutex;  // guards `woken` only; everything else belongs to the main thread
  std::condition_variable cv;
  bool woken = false;
  std::map<std::int64_t, Pending> pending;
  std::int64_t next_record = 0;
  std::optional<msg::PlantStatus> plant;
  std::vector<UavRecord> records;
};

MonitorNode::MonitorNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
MonitorNode::~MonitorNode() = default;
int MonitorNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace hfc::monitor
