#include "monitor/monitor_node.hpp"

#include <cstdio>
#include <optional>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/exit_code.hpp"
#include "app/heartbeat.hpp"
#include "common/dds/eigen_array.hpp"
#include "common/dds/node_loop.hpp"
#include "common/dds/protocol_enums.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/take.hpp"
#include "common/dds/topic_names.hpp"
#include "idl/hfcPubSubTypes.h"
#include "monitor/console_pacer.hpp"
#include "monitor/console_view.hpp"
#include "monitor/run_recorder.hpp"
#include "monitor/step_assembler.hpp"
#include "monitor/swarm_status.hpp"

namespace hfc::monitor {

namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr Seconds kTrendPeriod = 0.5;  ///< [s] of flight per trend sample on the console
constexpr Seconds kTuiRedraw = 0.25;   ///< the full-screen view redraws 4 times a second

ControllerSide controller_side(const msg::AgentDiagnostics& d) {
  ControllerSide c;
  c.reference = dds::get<3>(d.reference());
  c.thrust = d.thrust();
  c.tau = dds::get<3>(d.tau());
  c.motor_forces = dds::get<4>(d.motor_forces());
  c.w_hat = dds::get<6>(d.w_hat());
  c.x_tilde = dds::get<6>(d.x_tilde());
  c.s_tilde = dds::get<6>(d.s_tilde());
  c.delta_x_bar = dds::get<3>(d.delta_x_bar());
  c.s_bar = dds::get<3>(d.s_bar());
  c.delta_x_a = dds::get<3>(d.delta_x_a());
  c.delta_x_p = dds::get<3>(d.delta_x_p());
  c.s_a = dds::get<3>(d.s_a());
  c.s_p = dds::get<3>(d.s_p());
  return c;
}

TelemetryStep telemetry_step(const msg::PlantTelemetry& m, const msg::PlantTelemetryBatch& b) {
  TelemetryStep t;
  t.step = m.step();
  t.t = m.t();
  t.held_commands = b.held_commands();
  t.deadline_misses = b.deadline_misses();
  for (const msg::UavTruth& u : m.uavs()) {
    PlantSide p;
    p.state.x = dds::get<6>(u.x());
    p.state.v = dds::get<6>(u.v());
    p.w_true = dds::get<6>(u.w());
    p.applied = dds::get<4>(u.applied_motor_forces());
    p.status = static_cast<UavStatus>(u.mode());
    t.uavs.push_back(p);
    t.agent_lost.push_back(u.agent_lost() ? 1 : 0);
  }
  return t;
}

AgentStatusSample agent_status(const msg::AgentStatus& m) {
  AgentStatusSample a;
  a.uav_id = m.uav_id();
  a.pid = m.pid();
  a.start_step = m.start_step();
  a.phase = dds::from_msg(m.phase());
  for (const msg::EdgeHealth& h : m.edges())
    a.edges.push_back({h.from_uav(), h.rate_hz(), h.age_s(), h.drops(), static_cast<EdgeState>(h.state()),
                       {{h.injected_iid(), h.injected_burst(), h.injected_blackout()}, h.stale_steps()}});
  const msg::StateLinkCounts& l = m.state_link();
  a.state_link = {{l.injected_iid(), l.injected_burst(), l.injected_blackout()}, l.predicted_steps(), l.resyncs()};
  return a;
}

PlantStatusSample plant_status(const msg::PlantStatus& m) {
  PlantStatusSample p;
  p.phase = dds::from_msg(m.phase());
  p.step = m.step();
  p.message = m.message().c_str();
  for (const msg::CommandLinkCounts& c : m.commands())
    p.commands[c.uav_id()] = {{c.injected_iid(), c.injected_burst(), c.injected_blackout()}, c.held(), c.failsafe()};
  for (int r = 0; r < kCommandRejectReasons; ++r) p.rejected[r] = m.rejected()[static_cast<size_t>(r)];
  return p;
}

}  // namespace

/// The DDS side of the monitor: readers feed StepAssembler; complete steps go to the same RunRecorder as
/// hfc_sim's, and to the console.
struct MonitorNode::Impl {
  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        log(std::move(logger)),
        n(scenario.size()),
        status(*scenario.graph, scenario.faults.seed),
        records(static_cast<size_t>(n)) {
    listener.data = [this](fdds::DataReader*) { waker.wake(); };
    open();
  }

  ~Impl() { close(); }

  /// A participant and its readers (again, after a rebuild: a new GUID, which every writer learns afresh).
  void open() {
    using namespace hfc::msg;
    participant = std::make_unique<dds::Participant>(s.dds, s.size(), "monitor");
    telemetry_reader = participant->reader<PlantTelemetryBatchPubSubType>(dds::kTelemetryTopic, dds::kRecordProfile);
    diag_readers.clear();
    agent_status_readers.clear();
    for (int i = 1; i <= n; ++i) {
      diag_readers.push_back(
          participant->reader<AgentDiagnosticsBatchPubSubType>(dds::diagnostics_topic(i), dds::kRecordProfile));
      agent_status_readers.push_back(participant->reader<AgentStatusPubSubType>(dds::agent_status_topic(i), dds::kStatusProfile));
    }
    plant_status_reader = participant->reader<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    dds::listen(readers(), &listener);
  }

  void close() {
    if (!participant) return;
    dds::stop_listening(readers());
    participant->close();
    participant.reset();
  }

  std::vector<fdds::DataReader*> readers() {
    std::vector<fdds::DataReader*> r{telemetry_reader, plant_status_reader};
    r.insert(r.end(), diag_readers.begin(), diag_readers.end());
    r.insert(r.end(), agent_status_readers.begin(), agent_status_readers.end());
    return r;
  }

  void drain(StepAssembler& a, Seconds now) {
    telemetry.clear();
    telemetry_writers.clear();
    dds::take_all(telemetry_reader, telemetry, &telemetry_writers);
    for (std::size_t j = 0; j < telemetry.size(); ++j) {
      const msg::PlantTelemetryBatch& b = telemetry[j];
      if (!b.steps().empty())
        log->debug("telemetry: steps {}..{}", b.steps().front().step(), b.steps().back().step());
      for (const msg::PlantTelemetry& m : b.steps()) {
        TelemetryStep t = telemetry_step(m, b);
        t.writer = telemetry_writers[j];
        a.on_telemetry(std::move(t));
      }
      step_rate = b.step_rate();
    }
    for (int i = 0; i < n; ++i) {
      diagnostics.clear();
      diagnostics_writers.clear();
      dds::take_all(diag_readers[static_cast<size_t>(i)], diagnostics, &diagnostics_writers);
      for (std::size_t j = 0; j < diagnostics.size(); ++j) {
        const msg::AgentDiagnosticsBatch& b = diagnostics[j];
        if (!b.steps().empty())
          log->debug("diagnostics of UAV {}: steps {}..{}", b.uav_id(), b.steps().front().step(),
                     b.steps().back().step());
        for (const msg::AgentDiagnostics& d : b.steps())
          if (!a.on_diagnostics(i + 1, b.uav_id(), d.step(), controller_side(d), diagnostics_writers[j]) &&
              a.foreign_diagnostics() <= 10)
            log->warn("ignored diagnostics claiming UAV {} on UAV {}'s diagnostics topic", b.uav_id(), i + 1);
      }
    }
    plant_statuses.clear();
    dds::take_all(plant_status_reader, plant_statuses);
    for (const msg::PlantStatus& m : plant_statuses) {
      const PlantStatusSample p = plant_status(m);
      status.on_plant(p);
      a.on_plant(p.phase, p.step, p.message, now);
    }
    for (int i = 0; i < n; ++i) {
      agent_statuses.clear();
      dds::take_all(agent_status_readers[static_cast<size_t>(i)], agent_statuses);
      for (const msg::AgentStatus& m : agent_statuses) {
        AgentStatusSample st = agent_status(m);
        st.topic_uav = i + 1;
        if (status.on_agent(st)) a.on_agent(st.uav_id, st.phase);
      }
    }
  }

  ConsoleSnapshot snapshot(double t, const StackedNorms& norms, double rate) const {
    constexpr double kRadToDeg = 180.0 / M_PI;
    ConsoleSnapshot v;
    v.scenario = s.name;
    char rt[32];
    std::snprintf(rt, sizeof rt, "real time x%g", s.dds.rate_factor);
    v.mode = (s.dds.realtime ? std::string(rt) : std::string("lockstep")) + " " + s.dds.transport + ", domain " +
             std::to_string(s.dds.domain);
    static const char* phases[] = {"waiting", "running", "done", "failed"};
    v.plant_phase = status.plant() ? phases[static_cast<int>(status.plant()->phase)] : "not seen";
    v.t = t;
    v.duration = s.duration;
    v.step_rate = rate;
    v.realtime_factor = rate * s.t_step;
    v.deadline_misses = misses;
    v.held_commands = held;
    v.formation_error = norms.formation_error;
    v.w_tilde = norms.w_tilde;
    v.rejected = status.rejected();
    v.injected = status.injected();
    for (int i = 0; i < n; ++i) {
      const UavRecord& r = records[static_cast<size_t>(i)];
      v.uavs.push_back({i + 1, position_error(r), r.delta_x_bar.norm(), (r.w_true - r.w_hat).norm(),
                        r.state.x(3) * kRadToDeg, r.state.x(4) * kRadToDeg, r.thrust, r.status});
    }
    v.edges = status.edges();
    v.trend = trend;
    v.trend_period = kTrendPeriod;
    return v;
  }

  nlohmann::ordered_json ranges_json(const std::vector<std::pair<std::int64_t, std::int64_t>>& ranges) const {
    auto j = nlohmann::ordered_json::array();
    for (const auto& [from, to] : ranges)
      j.push_back({static_cast<double>(from) * s.t_step, static_cast<double>(to) * s.t_step});
    return j;
  }

  int run(const std::atomic<bool>& stop) {
    const std::int64_t total = s.total_steps();
    RunMetadata meta{s.name,   s.source,   variant_name(s.variant), s.dds.realtime ? "dds-realtime" : "dds-lockstep",
                     s.t_step, s.duration, n,                       opt.provenance};
    RunRecorder recorder(opt.out_dir, meta, {s.t_step, total, s.bound_window, 4.0}, s.record_every_steps);
    recorder.write_config(s.resolved_yaml);
    log->info("recording to {}", opt.out_dir.string());
    std::unique_ptr<ConsoleView> view;
    if (opt.view == MonitorNode::View::kTui) view = std::make_unique<CursesView>();
    if (opt.view == MonitorNode::View::kLine) view = std::make_unique<LineView>(stdout);
    const Seconds redraw = opt.view == MonitorNode::View::kTui ? kTuiRedraw : opt.print_period;
    const std::int64_t trend_every = std::max<std::int64_t>(1, std::llround(kTrendPeriod / s.t_step));
    StepAssembler assembler({n, total, s.dds.step_timeout, s.dds.ready_timeout, s.dds.rebuild_after, participant->lease()},
                            dds::monotonic_now());
    std::optional<Seconds> first;
    ConsolePacer pacer({redraw, 1.0}, dds::monotonic_now());
    double last_t = 0.0;
    StackedNorms last;
    int code = kExitOk;
    std::string failure;
    for (;;) {
      const Seconds now = dds::monotonic_now();
      drain(assembler, now);
      StepAssembler::Result r = assembler.poll(now);
      if (r.stopped_for) log->warn("this monitor was stopped or busy for {:.1f} s", *r.stopped_for);
      if (r.rebuild) {
        log->warn("{}", r.rebuild_reason);
        close();
        open();
        assembler.rebuilt(dds::monotonic_now());
      }
      for (StepAssembler::Step& st : r.steps) {
        if (!first) first = now;
        const std::int64_t k = st.telemetry.step;
        for (int i = 0; i < n; ++i) {
          const auto& c = st.diag[static_cast<size_t>(i)];
          build_record(st.telemetry.uavs[static_cast<size_t>(i)], c ? &*c : nullptr, records[static_cast<size_t>(i)]);
        }
        held = st.telemetry.held_commands;
        misses = st.telemetry.deadline_misses;
        last_t = static_cast<double>(k) * s.t_step;
        last = recorder.record(k, last_t, records);
        app::Heartbeat::instance().progress(k);
        if (k % trend_every == 0) trend.push_back(last.formation_error);
      }
      for (const auto& [from, to] : r.gaps)
        log->warn("steps {} to {} (t = {:.3f} to {:.3f} s) never arrived, recording again from t = {:.3f} s: was "
                  "this monitor paused longer than the participant lease? (summary.json: missing_steps, dds.gaps)",
                  from, to - 1, static_cast<double>(from) * s.t_step, static_cast<double>(to - 1) * s.t_step,
                  static_cast<double>(to) * s.t_step);
      if (r.partial)
        log->warn("recorded {} step(s) without the diagnostics of some agent, which never arrived (an agent cut off "
                  "and rebuilt?); its controller fields keep their last values (summary.json: "
                  "dds.steps_without_diagnostics)", r.partial);
      if (view && pacer.due(now, assembler.recorded())) view->draw(snapshot(last_t, last, pacer.rate()));
      if (r.outcome == StepAssembler::Outcome::kDone) {
        code = r.exit_code;
        failure = r.failure;
        break;
      }
      if (stop) {
        code = kExitInterrupted;
        failure = "interrupted";
        break;
      }
      waker.wait_until(r.wake_at);
    }
    if (view && assembler.recorded() > 0) view->draw(snapshot(last_t, last, pacer.rate()));
    view.reset();  // leaves the full-screen view before the summary line
    const double wall = first ? dds::monotonic_now() - *first : 0.0;
    RunEnd end{wall,
               code == kExitOk ? StopReason::kCompleted
                         : code == kExitDiverged ? StopReason::kDiverged
                                     : code == kExitInterrupted ? StopReason::kInterrupted : StopReason::kIncomplete,
               code == kExitOk ? std::string() : failure};
    nlohmann::ordered_json dds_key = {{"transport", s.dds.transport},
                                      {"domain", s.dds.domain},
                                      {"held_commands", held},
                                      {"deadline_misses", misses},
                                      {"gaps", ranges_json(assembler.gaps())},
                                      {"steps_without_diagnostics", assembler.partial_steps()},
                                      {"without_diagnostics", ranges_json(assembler.partial_ranges())}};
    recorder.finish(end, {{"dds", dds_key}, {"faults", status.fault_report().to_json()}});
    app::Heartbeat::instance().phase(code == kExitOk ? app::Heartbeat::Phase::kDone : app::Heartbeat::Phase::kFailed);
    const std::uint64_t recorded = assembler.recorded();
    const std::int64_t missing = recorder.summary().result().missing_steps;
    if (recorded == 0) {
      std::printf("%s %s over DDS (%s): no step recorded; wrote %s\n", s.name.c_str(), variant_name(s.variant),
                  s.dds.transport.c_str(), opt.out_dir.c_str());
    } else {
      std::printf("%s %s over DDS (%s): %llu steps in %.2f s (%.0f steps/s)%s; final formation error %.3e m; wrote %s\n",
                  s.name.c_str(), variant_name(s.variant), s.dds.transport.c_str(),
                  static_cast<unsigned long long>(recorded), wall, wall > 0 ? static_cast<double>(recorded) / wall : 0.0,
                  missing ? (", " + std::to_string(missing) + " missing in " + std::to_string(assembler.gaps().size()) +
                             " gaps").c_str()
                          : "",
                  recorder.last_norms().formation_error, opt.out_dir.c_str());
    }
    if (code != 0) log->error("{}", failure);
    return code;
  }

  const Scenario& s;
  Options opt;
  std::shared_ptr<spdlog::logger> log;
  int n;
  std::unique_ptr<dds::Participant> participant;
  fdds::DataReader* telemetry_reader = nullptr;
  std::vector<fdds::DataReader*> diag_readers;          // per UAV
  fdds::DataReader* plant_status_reader = nullptr;
  std::vector<fdds::DataReader*> agent_status_readers;  // per UAV
  dds::Waker waker;
  dds::ForwardingListener listener;

  std::vector<msg::PlantTelemetryBatch> telemetry;
  std::vector<std::uint64_t> telemetry_writers;  ///< telemetry[j]'s writer (dds::writer_of)
  std::vector<msg::AgentDiagnosticsBatch> diagnostics;
  std::vector<std::uint64_t> diagnostics_writers;  ///< diagnostics[j]'s writer
  std::vector<msg::PlantStatus> plant_statuses;
  std::vector<msg::AgentStatus> agent_statuses;
  SwarmStatus status;
  std::vector<double> trend;               // formation error every kTrendPeriod of flight
  std::uint64_t held = 0, misses = 0;
  double step_rate = 0.0;
  std::vector<UavRecord> records;
};

MonitorNode::MonitorNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
MonitorNode::~MonitorNode() = default;
int MonitorNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace hfc::monitor
