#include "agents/agent_node.hpp"

#include <unistd.h>

#include <atomic>
#include <optional>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "agents/agent_lockstep.hpp"
#include "agents/agent_messages.hpp"
#include "agents/lockstep_batch_link.hpp"
#include "common/exit_code.hpp"
#include "common/owned_mutex.hpp"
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

namespace hfc::agents {

namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr Seconds kMaxWait = 0.01;  ///< the main thread polls at least this often (its timers are the machine's wake_at)
constexpr Seconds kDiagnosticsMaxAge = 0.05;  ///< diagnostics batches: a live console lags this at most

}  // namespace

/// The DDS side of one agent: readers feed AgentLockstep, its decisions become samples.
struct AgentNode::Impl : public AgentLockstep::Outputs, public LockstepBatchLink::Sink {
  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        logger_(std::move(logger)),
        batched(dds::batched_lockstep(scenario.dds)),  // before any participant: it refuses security
        own(options.shared ? std::nullopt
                           : std::make_optional<dds::Participant>(scenario.dds, scenario.size(),
                                                                  "agent-" + std::to_string(options.uav_id))),
        participant(options.shared ? *options.shared : *own),
        neighbours(scenario.graph->in_neighbours(options.uav_id - 1)),
        edge_flags(neighbours.size()),
        diag_batch(RecordBatch::steps_for(sizeof(msg::AgentDiagnostics)), kDiagnosticsMaxAge) {
    using namespace hfc::msg;
    if (batched) {
      link = opt.batch_link ? opt.batch_link : &own_link.emplace(participant, logger_);
    } else {
      state_reader = participant.reader<UavStatePubSubType>(dds::state_topic(opt.uav_id), dds::kLockstepProfile);
      command_writer =
          participant.writer<MotorCommandPubSubType>(dds::command_topic(opt.uav_id), dds::kLockstepProfile);
    }
    error_writer = participant.writer<VirtualErrorPubSubType>(dds::virtual_error_topic(opt.uav_id), dds::kErrorProfile);
    if (opt.expect_monitor)
      diag_writer = participant.writer<AgentDiagnosticsBatchPubSubType>(dds::diagnostics_topic(options.uav_id), dds::kRecordProfile);
    status_writer = participant.writer<AgentStatusPubSubType>(dds::agent_status_topic(options.uav_id), dds::kStatusProfile);
    plant_status_reader = participant.reader<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    // Readers only for in-neighbours: the graph decides who listens to whom.
    for (const InNeighbour& n : neighbours)
      error_readers.push_back(
          participant.reader<VirtualErrorPubSubType>(dds::virtual_error_topic(n.index + 1), dds::kErrorProfile));
    command_sample.uav_id(static_cast<uint16_t>(opt.uav_id));
    diag.uav_id(static_cast<uint16_t>(opt.uav_id));
    outgoing.uav_id(static_cast<uint16_t>(opt.uav_id));
    ending.uav_id(static_cast<uint16_t>(opt.uav_id));
    AgentLockstep::Params p;
    p.uav_id = opt.uav_id;
    p.expect_monitor = opt.expect_monitor;
    p.rebuilt = opt.rebuilt;
    machine.emplace(scenario, p, *this, dds::monotonic_now());
    // Samples are handled in the listener's own thread: the protocol runs there, under `mutex`, and a
    // state answered there costs no wake-up of the main thread (which keeps the timers).  Fast DDS
    // calls the listener with the reader's mutex held, so the main thread takes from its readers without
    // `mutex`, and the listener never waits for `mutex` (it takes its reader under it): the agents of a
    // container share one participant, so one receive thread serves them all, and the main thread may
    // hold `mutex` in a write that needs that thread to drain the participant's SHM port (100 agents of
    // one process deadlocked so after the first step).  When `mutex` is busy, the main thread is woken
    // and takes the samples itself, as it does on every pass.
    listener.data = [this](fdds::DataReader* r) {
      std::unique_lock<OwnedMutex> lock(mutex, std::try_to_lock);
      if (!lock.owns_lock()) {
        waker.wake();
        return;
      }
      // The listener holds this reader's mutex already, and waits for nothing else while taking.
      AgentDrain in;
      take(r, in);
      feed(in, dds::monotonic_now());
      step_machine(dds::monotonic_now());
      lock.unlock();
      if (link) link->flush();  // left to the dispatch when this runs inside one (intra-process delivery)
    };
    listener.matched = [this](fdds::DataReader* r, bool matched) {
      const int j = edge_of(r);
      if (j < 0) return;
      edge_flags[static_cast<size_t>(j)].matched.store(matched, std::memory_order_release);
      edge_flags[static_cast<size_t>(j)].changed.store(true, std::memory_order_release);
      waker.wake();  // the main thread files it (this callback must not take `mutex`: see above)
    };
    dds::listen(all_readers(), &listener);
    if (link) link->attach(opt.uav_id, this);
  }

  ~Impl() override {
    if (link) link->detach(opt.uav_id);  // a dispatch to this agent in progress finishes first
    dds::stop_listening(all_readers());
    own_link.reset();  // its endpoints go before the participant
    if (own) {
      own->close();
      return;
    }
    // A shared participant: only this agent's endpoints go (a callback in progress finishes first).
    for (fdds::DataReader* r : all_readers()) participant.remove(r);
    for (fdds::DataWriter* w : {command_writer, error_writer, diag_writer, status_writer}) participant.remove(w);
  }

  std::vector<fdds::DataReader*> all_readers() {
    std::vector<fdds::DataReader*> r = error_readers;
    if (state_reader) r.push_back(state_reader);
    r.push_back(plant_status_reader);
    return r;
  }

  // ---- LockstepBatchLink::Sink (dds.batched_lockstep) ----
  /// This agent's states of a batch, in the link's listener thread: applied at once when `mutex` is
  /// free, else handed to the main thread (the listener never waits for `mutex`).
  void on_states(std::vector<StateSample>&& states) override {
    std::unique_lock<OwnedMutex> lock(mutex, std::try_to_lock);
    if (!lock.owns_lock()) {
      {
        std::lock_guard<std::mutex> in(inbox_mutex);
        inbox.insert(inbox.end(), states.begin(), states.end());
      }
      waker.wake();
      return;
    }
    AgentDrain in;
    in.states = std::move(states);
    feed(in, dds::monotonic_now());
    step_machine(dds::monotonic_now());
  }

  int edge_of(const fdds::DataReader* reader) const { return dds::index_of(error_readers, reader); }

  // ---- AgentLockstep::Outputs ----
  void command(std::int64_t k, const UavController::Output& out, bool repeat) override {
    command_sample.step(k);
    dds::put<4>(command_sample.motor_forces(), out.motor_forces);
    if (link)
      link->put(command_sample);  // written with the batch when this pass or the link's dispatch ends
    else
      dds::write(command_writer, command_sample, *logger_);
    if (!diag_writer || repeat) return;
    diag.steps().push_back(diagnostics_msg(k, out));
    diag_batch.added(dds::monotonic_now());
  }

  void error(const ErrorSample& e, bool) override {
    put_error(e, error_sample);
    dds::write(error_writer, error_sample, *logger_);
  }

  void end_of_records() override {  // under `mutex`, from the machine: the run's last records
    if (take_diagnostics(ending)) dds::write(diag_writer, ending, *logger_);
  }

  void status(const AgentReport& r) override {
    msg::AgentStatus st = status_msg(r, opt.uav_id, static_cast<std::int64_t>(::getpid()));
    dds::write(status_writer, st, *logger_);
  }

  void log(LogLevel l, const std::string& m) override { logger_->log(dds::spdlog_level(l), "{}", m); }

  // ---- the loop ----
  /// Writes the gathered diagnostics when due (main thread, without `mutex`: a RELIABLE KEEP_ALL write
  /// can block until the monitor acknowledges, which the listener thread may have to process).
  void flush_diagnostics(bool force) {
    {
      std::lock_guard<OwnedMutex> lock(mutex);
      if (!force && !diag_batch.due(dds::monotonic_now())) return;
      if (!take_diagnostics(outgoing)) return;
    }
    dds::write(diag_writer, outgoing, *logger_);
  }

  /// Under `mutex`: the gathered diagnostics moved into `into` (false: none, or no monitor).  The main
  /// thread writes `outgoing` without `mutex`, so the machine's end_of_records uses its own `ending`.
  bool take_diagnostics(msg::AgentDiagnosticsBatch& into) {
    if (!diag_writer || diag_batch.empty()) return false;
    into.steps().swap(diag.steps());
    diag.steps().clear();
    diag_batch.flushed();
    return true;
  }

  static int matched_count(fdds::DataReader* r) {
    fdds::SubscriptionMatchedStatus st;
    r->get_subscription_matched_status(st);
    return st.current_count;
  }
  static int matched_count(fdds::DataWriter* w) {
    fdds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count;
  }

  AgentMatching matching() const {
    AgentMatching m;
    m.plant_state = link ? link->state_matched() : matched_count(state_reader) >= 1;
    m.plant_commands = link ? link->command_matched() : matched_count(command_writer) >= 1;
    m.error_readers = matched_count(error_writer);
    for (fdds::DataReader* r : error_readers) m.in_edges.push_back(matched_count(r) >= 1);
    m.monitor = diag_writer && matched_count(diag_writer) >= 1;
    return m;
  }

  /// Takes every available sample of one reader into `in` (without `mutex`), decoded.
  void take(fdds::DataReader* r, AgentDrain& in) {
    fdds::SampleInfo info;
    if (r == state_reader) {
      for (msg::UavState m; r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) in.states.push_back(state_from_msg(m));
    } else if (r == plant_status_reader) {
      for (msg::PlantStatus m; r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) in.plant.push_back(dds::from_msg(m.phase()));
    } else if (const int j = edge_of(r); j >= 0) {
      for (msg::VirtualError m; r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) in.errors.emplace_back(static_cast<size_t>(j), error_from_msg(m));
    }
  }

  /// Under `mutex`: the drain, with the edge events the listener filed since the last one.
  void feed(AgentDrain& in, Seconds now) {
    for (size_t j = 0; j < edge_flags.size(); ++j) {
      EdgeFlags& f = edge_flags[j];
      if (f.changed.exchange(false, std::memory_order_acq_rel))
        in.edge_events.push_back({j, f.matched.load(std::memory_order_acquire)});
    }
    machine->on_drain(in, now);
  }

  /// Polls the machine and files its result (under `mutex`); wakes the main thread when it must act
  /// (the run ended, diagnostics are due) or its next deadline moved earlier.
  void step_machine(Seconds now) {
    if (!latch.ended() && latch.file(machine->poll(now), diag_writer && diag_batch.due(now))) waker.wake();
  }

  int run(const std::atomic<bool>& stop) {
    for (;;) {
      // The safety net for a notification DDS never delivered, and the timers.
      AgentDrain in;
      for (fdds::DataReader* r : all_readers()) take(r, in);
      if (link) {
        std::lock_guard<std::mutex> lock(inbox_mutex);
        in.states.insert(in.states.end(), inbox.begin(), inbox.end());
        inbox.clear();
      }
      // Discovery is asked before `mutex` is taken: the status calls take the readers' mutexes, which a
      // listener holds while it waits for `mutex`.
      std::optional<AgentMatching> matched;
      if (starting.load(std::memory_order_acquire)) matched = matching();
      AgentLockstep::Result r;
      Seconds wake_at = 0.0;
      {
        std::lock_guard<OwnedMutex> lock(mutex);
        const Seconds now = dds::monotonic_now();
        feed(in, now);
        if (matched && machine->phase() == AgentPhase::kStarting) machine->on_matching(*matched);
        step_machine(now);
        r = latch.result();
        starting.store(machine->phase() == AgentPhase::kStarting, std::memory_order_release);
        wake_at = latch.plan(now, kMaxWait, diag_batch.deadline());
        if (machine->phase() == AgentPhase::kReady || machine->phase() == AgentPhase::kRunning) {
          if (!ready_logged) {
            ready_logged = true;
            app::Heartbeat::instance().phase(app::Heartbeat::Phase::kRunning);
            logger_->info("ready: {} in-neighbour(s), transport {}{}", neighbours.size(), participant.profile(),
                          link ? ", state and command batches" : "");
          }
          if (machine->steps() != heartbeat_steps) {
            heartbeat_steps = machine->steps();
            app::Heartbeat::instance().progress(machine->next_step() - 1);
          }
        }
      }
      if (link) link->flush();
      flush_diagnostics(r.outcome != AgentLockstep::Outcome::kContinue);
      if (r.outcome == AgentLockstep::Outcome::kRebuild) return AgentNode::kRebuild;
      if (r.outcome == AgentLockstep::Outcome::kExit) return finish(r.exit_code);
      if (stop) return kExitInterrupted;
      if (opt.rebuild_all && opt.rebuild_all->load(std::memory_order_acquire)) return AgentNode::kRebuild;
      waker.wait_until(wake_at);
    }
  }

  int finish(int code) {
    const EndOfRunWaits waits = end_of_run_waits(NodeRole::kAgent, code == kExitOk);
    if (diag_writer && waits.records > 0.0 &&
        diag_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(waits.records)) != ReturnCode_t::RETCODE_OK)
      logger_->warn("diagnostics not acknowledged by the monitor within {:.0f} s", waits.records);
    app::Heartbeat::instance().phase(code == kExitOk ? app::Heartbeat::Phase::kDone : app::Heartbeat::Phase::kFailed);
    status_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(waits.status));
    return code;
  }

  const Scenario& s;
  Options opt;
  std::shared_ptr<spdlog::logger> logger_;
  bool batched;                         // dds.batched_lockstep
  std::optional<dds::Participant> own;  // a participant of its own, unless shared
  dds::Participant& participant;
  std::vector<InNeighbour> neighbours;
  std::optional<AgentLockstep> machine;

  std::optional<LockstepBatchLink> own_link;  // dds.batched_lockstep on a participant of its own
  LockstepBatchLink* link = nullptr;          // dds.batched_lockstep: the states and commands go by it
  std::mutex inbox_mutex;
  std::vector<StateSample> inbox;  // states the link's listener found `mutex` busy for
  fdds::DataReader* state_reader = nullptr;
  fdds::DataReader* plant_status_reader = nullptr;
  std::vector<fdds::DataReader*> error_readers;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* error_writer = nullptr;
  fdds::DataWriter* diag_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  dds::Waker waker;
  dds::ForwardingListener listener;
  // Guards the machine, its result and the diagnostics batch (listener and main thread).  An OwnedMutex:
  // with intra-process delivery, this agent's own error write can come back to its listener in the
  // thread that holds it, whose try_lock must then fail (see common/owned_mutex.hpp).
  OwnedMutex mutex;
  PollLatch<AgentLockstep::Result> latch;  // under mutex
  std::atomic<bool> starting{true};  // the machine still waits for discovery
  struct EdgeFlags {  // written by the listener
    std::atomic<bool> matched{false}, changed{false};
  };
  std::vector<EdgeFlags> edge_flags;  // per in-neighbour
  bool ready_logged = false;
  std::uint64_t heartbeat_steps = 0;

  msg::MotorCommand command_sample;
  msg::AgentDiagnosticsBatch diag, outgoing, ending;  // gathering; written by the main thread; the last
  RecordBatch diag_batch;
  msg::VirtualError error_sample;
};

AgentNode::AgentNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
AgentNode::~AgentNode() = default;
int AgentNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }
std::uint64_t AgentNode::steps() const { return impl_->machine->steps(); }

bool AgentNode::wait_for_interface(const Scenario& scenario, RebuildPolicy& policy, const std::atomic<bool>& stop,
                                   spdlog::logger& log) {
  for (;;) {
    const bool first_wait = !policy.waited();
    switch (policy.interface(dds::interface_up(scenario.dds), dds::monotonic_now())) {
      case RebuildPolicy::Interface::kUp:
        if (policy.waited()) log.info("{} is up again", dds::bound_address(scenario.dds));
        return true;
      case RebuildPolicy::Interface::kGiveUp:
        log.error("no interface came up with {} within {:.0f} s", dds::bound_address(scenario.dds),
                  scenario.dds.ready_timeout);
        return false;
      case RebuildPolicy::Interface::kWait:
        if (first_wait)
          log.warn("waiting for an interface that is up with {} before rebuilding", dds::bound_address(scenario.dds));
        break;
    }
    if (stop) return false;
    std::this_thread::sleep_for(std::chrono::duration<double>(RebuildPolicy::kInterfacePoll));
  }
}

}  // namespace hfc::agents
