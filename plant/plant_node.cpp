#include "plant/plant_node.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fstream>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/exit_code.hpp"
#include "common/poll_latch.hpp"
#include "app/heartbeat.hpp"
#include "common/dds/eigen_array.hpp"
#include "common/dds/node_loop.hpp"
#include "common/dds/protocol_enums.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/take.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "common/end_of_run.hpp"
#include "idl/hfcPubSubTypes.h"
#include "plant/plant_lockstep.hpp"

namespace hfc::plant {

namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr Seconds kMaxWait = 0.01;  ///< the main thread polls at least this often (its timers are the machine's wake_at)
constexpr Seconds kTelemetryMaxAge = 0.05;   ///< telemetry batches: a live console lags this at most

msg::UavMode to_msg(CommandMode m) {
  return m == CommandMode::kFresh ? msg::UavMode::UAV_FLYING
         : m == CommandMode::kHeld ? msg::UavMode::UAV_HELD
                                   : msg::UavMode::UAV_FAILSAFE;
}

ParticipantId id_of(const fdds::SampleInfo& info) {
  ParticipantId id{};
  const auto& prefix = info.sample_identity.writer_guid().guidPrefix;
  std::memcpy(id.data(), prefix.value, id.size());
  return id;
}

}  // namespace

/// The DDS side of the plant: command readers feed PlantLockstep, its decisions become samples.
struct PlantNode::Impl : public PlantLockstep::Outputs {
  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        logger_(std::move(logger)),
        n(scenario.size()),
        batched(dds::batched_lockstep(scenario.dds)),
        participant(scenario.dds, scenario.size(), "plant"),
        telemetry_batch(RecordBatch::steps_for(static_cast<size_t>(n) * sizeof(msg::UavTruth) + 32), kTelemetryMaxAge) {
    using namespace hfc::msg;
    if (batched) {
      state_batch_writer = participant.writer<UavStateBatchPubSubType>(dds::kStateBatchTopic, dds::kLockstepBatchProfile);
      command_batch_reader =
          participant.reader<MotorCommandBatchPubSubType>(dds::kCommandBatchTopic, dds::kLockstepBatchProfile);
    } else {
      for (int i = 0; i < n; ++i) {
        state_writers.push_back(participant.writer<UavStatePubSubType>(dds::state_topic(i + 1), dds::kLockstepProfile));
        command_readers.push_back(
            participant.reader<MotorCommandPubSubType>(dds::command_topic(i + 1), dds::kLockstepProfile));
      }
    }
    if (opt.expect_monitor)
      telemetry_writer = participant.writer<PlantTelemetryBatchPubSubType>(dds::kTelemetryTopic, dds::kRecordProfile);
    status_writer = participant.writer<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    for (int i = 0; i < n; ++i)
      agent_status_readers.push_back(
          participant.reader<AgentStatusPubSubType>(dds::agent_status_topic(i + 1), dds::kStatusProfile));
    machine.emplace(scenario, PlantLockstep::Params{opt.expect_monitor}, *this, dds::monotonic_now());
    // Samples are handled in the listener's own thread: the protocol runs there, under `mutex`, so the
    // command that completes a step also publishes the next states, with no wake-up of the main thread
    // (which keeps the timers and writes the telemetry).  Fast DDS calls the listener with the reader's
    // mutex held: the reader is taken before `mutex`, and nothing holding `mutex` takes from a reader.
    listener.data = [this](fdds::DataReader* r) {
      PlantDrain in;
      take(r, in);
      std::lock_guard<std::mutex> lock(mutex);
      machine->on_drain(in, dds::monotonic_now());
      step_machine(dds::monotonic_now());
      flush_states();
    };
    dds::listen(all_readers(), &listener);
  }

  ~Impl() override {
    dds::stop_listening(all_readers());
    participant.close();
  }

  std::vector<fdds::DataReader*> all_readers() {
    std::vector<fdds::DataReader*> r = command_readers;
    if (command_batch_reader) r.push_back(command_batch_reader);
    r.insert(r.end(), agent_status_readers.begin(), agent_status_readers.end());
    return r;
  }

  int command_index(const fdds::DataReader* r) const { return dds::index_of(command_readers, r); }

  /// Takes every available sample of one reader into `in` (without `mutex`), decoded.
  void take(fdds::DataReader* r, PlantDrain& in) {
    fdds::SampleInfo info;
    const int i = command_index(r);
    if (i >= 0) {
      for (msg::MotorCommand m; r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) in.commands.push_back({i + 1, m.uav_id(), m.step(), dds::get<4>(m.motor_forces()), id_of(info)});
    } else if (r == command_batch_reader) {
      // One topic for every UAV: each command is checked as if on its own UAV's topic, and the owner
      // rule (its writer is the participant of that UAV's agent) still applies.
      for (msg::MotorCommandBatch b; r->take_next_sample(&b, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data)
          for (const msg::MotorCommand& m : b.commands())
            in.commands.push_back({m.uav_id(), m.uav_id(), m.step(), dds::get<4>(m.motor_forces()), id_of(info)});
    } else if (const int j = dds::index_of(agent_status_readers, r); j >= 0) {
      for (msg::AgentStatus m; r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) in.statuses.push_back({j + 1, m.uav_id(), id_of(info), dds::from_msg(m.phase()), m.pid()});
    }
  }

  /// Polls the machine and files its result (under `mutex`); wakes the main thread when it must act.
  void step_machine(Seconds now) {
    if (!latch.ended() && latch.file(machine->poll(now), telemetry_writer && telemetry_batch.due(now))) waker.wake();
  }


  // ---- PlantLockstep::Outputs ----
  void state(const StateOut& st, bool) override {
    state_sample.uav_id(static_cast<uint16_t>(st.uav_id));
    state_sample.step(st.step);
    state_sample.t(st.t);
    state_sample.final_step(st.final_step);
    state_sample.command_applied(st.command_applied);
    state_sample.agent_lost(st.agent_lost);
    dds::put<6>(state_sample.x(), st.state.x);
    dds::put<6>(state_sample.v(), st.state.v);
    if (batched)
      state_batch.states().push_back(state_sample);  // sent by flush_states() once the machine returns
    else
      dds::write(state_writers[static_cast<size_t>(st.uav_id - 1)], state_sample, *logger_);
  }

  /// dds.batched_lockstep (under `mutex`, after each call into the machine): the states it published in
  /// that call, as one sample.
  void flush_states() {
    if (!batched || state_batch.states().empty()) return;
    dds::write(state_batch_writer, state_batch, *logger_);
    state_batch.states().clear();
  }

  void telemetry(const TelemetryOut& t) override {
    if (!telemetry_writer) return;
    msg::PlantTelemetry m;
    m.step(t.step);
    m.t(t.t);
    m.uavs().resize(t.uavs.size());
    for (size_t i = 0; i < t.uavs.size(); ++i) {
      msg::UavTruth& u = m.uavs()[i];
      const TelemetryOut::Uav& x = t.uavs[i];
      u.uav_id(static_cast<uint16_t>(i + 1));
      dds::put<6>(u.x(), x.state.x);
      dds::put<6>(u.v(), x.state.v);
      dds::put<6>(u.w(), x.w);
      dds::put<4>(u.applied_motor_forces(), x.applied);
      u.mode(to_msg(x.mode));
      u.agent_lost(x.agent_lost);
    }
    batch.steps().push_back(std::move(m));
    batch.held_commands(t.held_commands);
    batch.deadline_misses(t.deadline_misses);
    batch.step_rate(t.step_rate);
    telemetry_batch.added(dds::monotonic_now());
  }

  void status(const PlantReport& r) override {
    msg::PlantStatus st;
    st.phase(dds::to_msg(r.phase));
    st.step(r.step);
    st.total_steps(r.total_steps);
    st.realtime(r.realtime);
    st.rate_factor(r.rate_factor);
    st.message(r.message.substr(0, 255));
    for (size_t i = 0; i < r.commands.size(); ++i) {
      const PlantReport::Link& c = r.commands[i];
      msg::CommandLinkCounts l;
      l.uav_id(static_cast<uint16_t>(i + 1));
      l.injected_iid(c.injected.dropped_iid);
      l.injected_burst(c.injected.dropped_burst);
      l.injected_blackout(c.injected.dropped_blackout);
      l.held(c.held);
      l.failsafe(c.failsafe);
      l.lost(c.lost);
      st.commands().push_back(l);
    }
    for (int j = 0; j < kCommandRejectReasons; ++j) st.rejected()[static_cast<size_t>(j)] = r.rejected[j];
    dds::write(status_writer, st, *logger_);
  }

  void log(LogLevel l, const std::string& m) override { logger_->log(dds::spdlog_level(l), "{}", m); }

  // ---- the loop ----
  static int matched(fdds::DataWriter* w) {
    fdds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count;
  }
  static int matched(fdds::DataReader* r) {
    fdds::SubscriptionMatchedStatus st;
    r->get_subscription_matched_status(st);
    return st.current_count;
  }

  /// Writes the gathered telemetry when due (main thread, without `mutex`: a RELIABLE KEEP_ALL write can
  /// block until the monitor acknowledges, which the listener thread may have to process).
  void flush_telemetry(bool force) {
    if (!telemetry_writer) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (telemetry_batch.empty() || (!force && !telemetry_batch.due(dds::monotonic_now()))) return;
      outgoing.steps().swap(batch.steps());
      batch.steps().clear();
      outgoing.held_commands(batch.held_commands());
      outgoing.deadline_misses(batch.deadline_misses());
      outgoing.step_rate(batch.step_rate());
      telemetry_batch.flushed();
    }
    dds::write(telemetry_writer, outgoing, *logger_);
    if (logger_->should_log(spdlog::level::debug) && ++flushes % 100 == 0)
      logger_->debug("telemetry batch {} (steps {}..{}), {} reader(s) matched", flushes,
                     outgoing.steps().front().step(), outgoing.steps().back().step(), matched(telemetry_writer));
  }

  int run(const std::atomic<bool>& stop) {
    for (;;) {
      PlantDrain in;
      for (fdds::DataReader* r : all_readers()) take(r, in);
      // Discovery is asked before `mutex` is taken: the status calls take the readers' mutexes, which a
      // listener holds while it waits for `mutex`.
      std::optional<PlantMatching> matching;
      if (waiting.load(std::memory_order_acquire)) {
        PlantMatching m;
        for (fdds::DataWriter* w : state_writers) m.state_reader.push_back(matched(w) >= 1);
        for (fdds::DataReader* c : command_readers) m.command_writers += matched(c) >= 1 ? 1 : 0;
        if (batched) {
          m.batched = true;
          m.state_batch_readers = matched(state_batch_writer);
          m.command_batch_writers = matched(command_batch_reader);
        }
        m.monitor = !telemetry_writer || matched(telemetry_writer) >= 1;
        matching = m;
      }
      PlantLockstep::Result r;
      Seconds wake_at = 0.0;
      PlantPhase phase;
      {
        std::lock_guard<std::mutex> lock(mutex);
        const Seconds now = dds::monotonic_now();
        machine->on_drain(in, now);
        if (matching && machine->phase() == PlantPhase::kWaiting) machine->on_matching(*matching);
        step_machine(now);
        flush_states();
        r = latch.result();
        phase = machine->phase();
        waiting.store(machine->phase() == PlantPhase::kWaiting, std::memory_order_release);
        wake_at = latch.plan(now, kMaxWait, telemetry_batch.deadline());
        if (machine->phase() == PlantPhase::kRunning && !running_logged) {
          running_logged = true;
          app::Heartbeat::instance().phase(app::Heartbeat::Phase::kRunning);
          logger_->info("transport {}{}", participant.profile(), batched ? ", state and command batches" : "");
        }
        if (machine->steps() > 0) app::Heartbeat::instance().progress(machine->steps() - 1);
      }
      // Past the last step (DONE, lingering) every step's telemetry goes out at once.
      flush_telemetry(r.outcome != PlantLockstep::Outcome::kContinue || phase != PlantPhase::kRunning);
      if (r.outcome == PlantLockstep::Outcome::kExit) return finish(r.exit_code);
      if (stop) return phase == PlantPhase::kDone ? finish(kExitOk) : kExitInterrupted;
      waker.wait_until(wake_at);
    }
  }

  /// After the machine's exit (DONE and its linger, or FAILED): the statistics, and the acknowledgements
  /// (reliable delivery needs the writers alive until then: a monitor that lags would otherwise lose the
  /// last steps, and on failure the monitor and the agents end on the FAILED status).
  int finish(int code) {
    app::Heartbeat::instance().phase(code == kExitOk ? app::Heartbeat::Phase::kDone : app::Heartbeat::Phase::kFailed);
    if (code == kExitOk && !opt.stats_file.empty()) {
      std::lock_guard<std::mutex> lock(mutex);  // the listener may still file samples
      const PlantLockstep::RunStats rs = machine->run_stats();
      const double wall = rs.wall;
      const double steps = static_cast<double>(s.total_steps());
      const nlohmann::ordered_json j = {{"steps", s.total_steps()},          {"wall_s", wall},
                                        {"steps_per_s", steps / wall},        {"real_time_factor", steps * s.t_step / wall},
                                        {"p50_us", rs.p50_us},                {"p99_us", rs.p99_us},
                                        {"repairs", machine->repairs()},      {"transport", s.dds.transport}};
      std::ofstream(opt.stats_file) << j.dump() << "\n";
    }
    const EndOfRunWaits waits = end_of_run_waits(NodeRole::kPlant, code == kExitOk);
    if (telemetry_writer && waits.records > 0.0 &&
        telemetry_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(waits.records)) !=
            ReturnCode_t::RETCODE_OK)
      logger_->warn("telemetry not acknowledged by the monitor within {:.0f} s", waits.records);
    status_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(waits.status));
    return code;
  }

  const Scenario& s;
  Options opt;
  std::shared_ptr<spdlog::logger> logger_;
  int n;
  bool batched;
  dds::Participant participant;
  std::optional<PlantLockstep> machine;

  std::vector<fdds::DataWriter*> state_writers;  // per UAV, or none (batched)
  std::vector<fdds::DataReader*> command_readers;
  fdds::DataWriter* state_batch_writer = nullptr;  // dds.batched_lockstep
  fdds::DataReader* command_batch_reader = nullptr;
  fdds::DataWriter* telemetry_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;
  std::vector<fdds::DataReader*> agent_status_readers;  // per UAV

  dds::Waker waker;
  dds::ForwardingListener listener;
  std::mutex mutex;  // guards the machine, its result and the telemetry batch (listener and main thread)
  PollLatch<PlantLockstep::Result> latch;  // under mutex
  std::atomic<bool> waiting{true};  // the machine still waits for the agents
  bool running_logged = false;
  std::uint64_t flushes = 0;

  msg::UavState state_sample;
  msg::UavStateBatch state_batch;  // dds.batched_lockstep: the states of the machine's current call
  msg::PlantTelemetryBatch batch, outgoing;
  RecordBatch telemetry_batch;
};

PlantNode::PlantNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
PlantNode::~PlantNode() = default;
int PlantNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace hfc::plant
