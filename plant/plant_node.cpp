#include "plant/plant_node.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <condition_variable>
#include <map>
#include <set>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "common/dds/eigen_array.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "idl/hfcPubSubTypes.h"
#include "plant/command_arbiter.hpp"
#include "plant/swarm_plant.hpp"

namespace hfc::plant {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct PlantNode::Impl : public fdds::DataReaderListener {
  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        log(std::move(logger)),
        n(scenario.size()),
        participant(scenario.dds, scenario.size(), "plant"),
        plant(scenario),
        arbiter(scenario),
        commands(static_cast<size_t>(n)),
        agent_prefix(static_cast<size_t>(n)),
        agent_seen(static_cast<size_t>(n)),
        lost(static_cast<size_t>(n), 0),
        dropped_steps(static_cast<size_t>(n)),
        lockstep(!scenario.dds.realtime),
        modes(static_cast<size_t>(n), msg::UavMode::UAV_FLYING),
        agent_phase(static_cast<size_t>(n), -1),
        applied(static_cast<size_t>(n)) {
    using namespace hfc::msg;
    for (int i = 0; i < n; ++i)
      state_writers.push_back(participant.writer<UavStatePubSubType>(dds::state_topic(i + 1), dds::kLockstepProfile));
    if (opt.expect_monitor)
      telemetry_writer = participant.writer<PlantTelemetryPubSubType>(dds::kTelemetryTopic, dds::kRecordProfile);
    status_writer = participant.writer<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    command_reader = participant.reader<MotorCommandPubSubType>(dds::kCommandTopic, dds::kLockstepProfile);
    agent_status_reader = participant.reader<AgentStatusPubSubType>(dds::kAgentStatusTopic, dds::kStatusProfile);
    // Before any command: the hover split m g / 4 per motor (also the real-time hold value).
    telemetry.uavs().resize(static_cast<size_t>(n));
    for (fdds::DataReader* r : {command_reader, agent_status_reader}) r->set_listener(this);
  }

  ~Impl() override {
    // Stop callbacks into this object, and let one in progress finish, before its members go.
    command_reader->set_listener(nullptr);
    agent_status_reader->set_listener(nullptr);
    participant.close();
  }

  // Listener (DDS threads).  Commands are taken here, and the main thread is woken only when the
  // current step's set is complete (one wake-up per step instead of one per UAV); anything else just
  // wakes it.  The main thread's 1 ms drain is the safety net for a notification DDS never delivers.
  void on_data_available(fdds::DataReader* reader) override {
    if (reader == command_reader) {
      // Fast DDS calls this with the reader's own mutex held: take first, lock ours second, and never
      // call into DDS while holding ours (the main thread does the same), so the two never invert.
      auto taken = take_commands();
      std::lock_guard<std::mutex> lock(mutex);
      merge(taken);
      if (!commands_complete(current_step)) return;
      woken = true;
    } else {
      std::lock_guard<std::mutex> lock(mutex);
      woken = true;
    }
    cv.notify_one();
  }

  /// Takes every available command.  Must not be called with `mutex` held.
  using Taken = std::vector<std::pair<msg::MotorCommand, eprosima::fastrtps::rtps::GuidPrefix_t>>;
  Taken take_commands() {
    Taken taken;
    fdds::SampleInfo info;
    for (msg::MotorCommand m; command_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
      if (info.valid_data) taken.emplace_back(m, info.sample_identity.writer_guid().guidPrefix);
    return taken;
  }

  /// Validates and files taken commands.  Caller holds the mutex.
  /// Validates each command (CommandArbiter, and the writer: a command for UAV i must come from the
  /// participant that announced itself as agent i); keeps the valid ones by step.  Under the mutex.
  void merge(const Taken& taken) {
    using R = CommandArbiter::Reject;
    for (const auto& [m, prefix] : taken) {
      const int id = m.uav_id();
      R r = arbiter.validate(id, m.step(), dds::get<4>(m.motor_forces()), current_step);
      // A late command is no hostile one when the plant did not wait for it: its injected loss was
      // decided (it never arrived), or it missed its real-time deadline (counted as such).
      if (r == R::kPastStep && (!lockstep || dropped_steps[static_cast<size_t>(id - 1)].count(m.step()))) continue;
      if (r == R::kPastStep && lost[static_cast<size_t>(id - 1)] && agent_prefix[static_cast<size_t>(id - 1)] == prefix) {
        // A lost agent that is back (restarted, or it was stalled) works through old states: wait for it
        // again from the next step on, so that it catches up instead of trailing the plant for ever.
        lost[static_cast<size_t>(id - 1)] = 0;
        rejoined = true;
        continue;
      }
      if (r == R::kNone && agent_prefix[static_cast<size_t>(id - 1)] != prefix) r = R::kImpostor;
      if (r != R::kNone) {
        arbiter.count_reject(r);
        ++rejected;
        if (rejected_logged++ < 20)
          log->warn("rejected a command for UAV {} step {} (plant at step {}): {}", id, m.step(), current_step,
                    CommandArbiter::name(r));
        continue;
      }
      if (dropped_steps[static_cast<size_t>(id - 1)].count(m.step())) continue;  // an injected loss: it never arrived
      commands[static_cast<size_t>(id - 1)][m.step()] = dds::get<4>(m.motor_forces());
    }
  }

  /// Caller holds the mutex.
  /// Every command step k waits for is in: not for an injected drop, nor for an agent marked lost.
  bool commands_complete(std::int64_t k) const {
    for (size_t i = 0; i < commands.size(); ++i)
      if (!dropped_steps[i].count(k) && !lost[i] && !commands[i].count(k)) return false;
    return true;
  }

  /// Waits at most until `until` and at most 1 ms for a wake-up, then drains every reader.
  void wait_and_drain(Clock::time_point until) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(1)), [this] { return woken; });
      woken = false;
    }
    drain();
  }

  void drain() {
    {
      auto taken = take_commands();
      std::lock_guard<std::mutex> lock(mutex);
      merge(taken);
    }
    fdds::SampleInfo info;
    for (msg::AgentStatus m; agent_status_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;) {
      if (!info.valid_data) continue;
      const int i = m.uav_id() - 1;
      if (i < 0 || i >= n) continue;
      const auto prefix = info.sample_identity.writer_guid().guidPrefix;
      const auto ui = static_cast<size_t>(i);
      const auto now = Clock::now();
      std::lock_guard<std::mutex> lock(mutex);
      if (agent_prefix[ui] != prefix) {
        // A second participant claiming UAV i: accepted only once the first one is silent (a restart).
        const bool first_gone = agent_phase[ui] < 0 || agent_phase[ui] == static_cast<int>(msg::AgentPhase::AGENT_DONE) ||
                                agent_phase[ui] == static_cast<int>(msg::AgentPhase::AGENT_FAILED) ||
                                now - agent_seen[ui] > std::chrono::duration<double>(s.dds.edge_lost_after);
        if (!first_gone) {
          if (rejected_logged++ < 20)
            log->warn("ignored a status claiming UAV {} from a second participant (pid {})", i + 1, m.pid());
          continue;
        }
        if (agent_phase[ui] >= 0) log->info("UAV {}: a new agent process (pid {}) takes over", i + 1, m.pid());
        agent_prefix[ui] = prefix;
      }
      agent_seen[ui] = now;
      agent_phase[ui] = static_cast<int>(m.phase());
    }
  }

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

  /// UAVs (1-based) not yet ready, with the reason; empty when everyone is.
  std::string not_ready() {
    std::ostringstream os;
    const std::vector<int>& phases = agent_phase;
    for (int i = 0; i < n; ++i) {
      const int p = phases[static_cast<size_t>(i)];
      if (p < 0)
        os << " UAV " << i + 1 << " (no agent);";
      else if (p != static_cast<int>(msg::AgentPhase::AGENT_READY) && p != static_cast<int>(msg::AgentPhase::AGENT_RUNNING))
        os << " UAV " << i + 1 << " (agent not ready);";
      else if (matched(state_writers[static_cast<size_t>(i)]) < 1)
        os << " UAV " << i + 1 << " (state reader not matched);";
    }
    if (matched(command_reader) < n) os << " command writers matched " << matched(command_reader) << "/" << n << ";";
    if (telemetry_writer && matched(telemetry_writer) < 1) os << " monitor;";
    return os.str();
  }

  void publish_status(msg::PlantPhase phase, const std::string& message = "") {
    status_at = Clock::now();
    msg::PlantStatus st;
    st.phase(phase);
    st.step(plant.step_index());
    st.total_steps(s.total_steps());
    st.realtime(s.dds.realtime);
    st.rate_factor(s.dds.rate_factor);
    st.message(message.substr(0, 255));
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (int i = 0; i < n; ++i) {
        const CommandArbiter::UavCounts c = arbiter.counts(i);
        msg::CommandLinkCounts l;
        l.uav_id(static_cast<uint16_t>(i + 1));
        l.injected_iid(c.injected.dropped_iid);
        l.injected_burst(c.injected.dropped_burst);
        l.injected_blackout(c.injected.dropped_blackout);
        l.held(c.held);
        l.failsafe(c.failsafe);
        l.lost(lost[static_cast<size_t>(i)] != 0);
        st.commands().push_back(l);
      }
      for (int r = 0; r < CommandArbiter::kRejectReasons; ++r)
        st.rejected()[static_cast<size_t>(r)] = arbiter.rejected(static_cast<CommandArbiter::Reject>(r));
    }
    dds::write(status_writer, st, *log);
  }

  void publish_states(bool final_step) {
    state.t(plant.time());
    state.step(plant.step_index());
    state.final_step(final_step);
    const std::vector<char> lost_now = lost_copy();
    for (int i = 0; i < n; ++i) {
      const UavState& x = plant.state(i);
      state.uav_id(static_cast<uint16_t>(i + 1));
      state.command_applied(modes[static_cast<size_t>(i)] == msg::UavMode::UAV_FLYING);
      state.agent_lost(lost_now[static_cast<size_t>(i)] != 0);
      dds::put<6>(state.x(), x.x);
      dds::put<6>(state.v(), x.v);
      dds::write(state_writers[static_cast<size_t>(i)], state, *log);
    }
  }

  /// `lost`, which the listener also writes (a command from a lost agent).
  std::vector<char> lost_copy() {
    std::lock_guard<std::mutex> lock(mutex);
    return lost;
  }

  void publish_telemetry() {
    if (!telemetry_writer) return;
    telemetry.step(plant.step_index());
    telemetry.t(plant.time());
    const std::vector<char> lost_now = lost_copy();
    for (int i = 0; i < n; ++i) {
      msg::UavTruth& u = telemetry.uavs()[static_cast<size_t>(i)];
      const UavState& x = plant.state(i);
      u.uav_id(static_cast<uint16_t>(i + 1));
      dds::put<6>(u.x(), x.x);
      dds::put<6>(u.v(), x.v);
      dds::put<6>(u.w(), plant.uncertainty(i));
      dds::put<4>(u.applied_motor_forces(), applied[static_cast<size_t>(i)]);
      u.mode(modes[static_cast<size_t>(i)]);
      u.agent_lost(lost_now[static_cast<size_t>(i)] != 0);
    }
    telemetry.held_commands(held_count);
    telemetry.deadline_misses(deadline_misses);
    telemetry.step_rate(step_rate);
    dds::write(telemetry_writer, telemetry, *log);
  }

  int run(const std::atomic<bool>& stop) {
    using namespace std::chrono;
    const std::int64_t total = s.total_steps();
    publish_status(msg::PlantPhase::PLANT_WAITING, "waiting for agents");
    const auto ready_deadline = Clock::now() + duration<double>(s.dds.ready_timeout);
    for (std::string why = not_ready(); !why.empty(); why = not_ready()) {
      if (stop) return 130;
      if (Clock::now() > ready_deadline) {
        log->error("not ready after {:.0f} s:{}", s.dds.ready_timeout, why);
        publish_status(msg::PlantPhase::PLANT_FAILED, "not ready:" + why);
        return 4;
      }
      wait_and_drain(Clock::now() + milliseconds(5));
    }
    publish_status(msg::PlantPhase::PLANT_RUNNING);
    log->info("all {} agents ready {:.3f} s after the plant's participant was created; {} for {} steps ({})", n,
              duration<double>(Clock::now() - created).count(), lockstep ? "lockstep" : "real time", total,
              participant.profile());

    const duration<double> period(s.t_step / s.dds.rate_factor);
    const auto t0 = Clock::now();
    auto rate_mark = t0;
    std::int64_t rate_steps = 0;
    round_trip_us.reserve(static_cast<size_t>(total));
    for (std::int64_t k = 0; k < total; ++k) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        current_step = k;
        // Injected command-link losses of step k are decisions: nobody waits for those commands.
        for (int i = 0; i < n; ++i) {
          auto& d = dropped_steps[static_cast<size_t>(i)];
          if (arbiter.command_dropped(i, k)) d.insert(k);
          while (!d.empty() && *d.begin() < k - 10000) d.erase(d.begin());
        }
      }
      const auto step_start = Clock::now();
      publish_states(false);
      // Lockstep waits for every live agent, at most step_timeout; real time until the step's end.
      Clock::time_point deadline = lockstep ? Clock::now() + duration_cast<Clock::duration>(duration<double>(s.dds.step_timeout))
                                     : t0 + duration_cast<Clock::duration>(period * static_cast<double>(k + 1));
      {
        auto all_in = [&] {
          std::lock_guard<std::mutex> lock(mutex);
          return commands_complete(k);
        };
        for (auto turn = step_start; !all_in() && !stop;) {
          // A turn takes at most a few ms: time this process did not run (stopped) is not the agents'.
          const auto now = Clock::now();
          if (lockstep && now - turn > seconds(1)) deadline += now - turn;
          if (now >= deadline) break;
          wait_and_drain(deadline);
          turn = Clock::now();
          if (lockstep && turn - status_at > seconds(1)) publish_status(msg::PlantPhase::PLANT_RUNNING);  // alive, waiting
        }
        if (stop) return 130;
        std::lock_guard<std::mutex> lock(mutex);
        std::ostringstream late;
        if (rejoined) {
          rejoined = false;
          log->info("step {}: a lost agent sends commands again; waiting for it from the next step", k);
        }
        for (int i = 0; i < n; ++i) {
          const auto ui = static_cast<size_t>(i);
          auto& c = commands[ui];
          auto it = c.find(k);
          const bool got = it != c.end();
          if (got && lost[ui]) {
            lost[ui] = 0;
            log->info("step {}: UAV {} sends commands again", k, i + 1);
          }
          if (!got && !dropped_steps[ui].count(k) && !lost[ui]) {
            late << " " << i + 1;
            if (lockstep) lost[ui] = 1;  // a dead or cut-off agent: stop waiting for it
          }
          const CommandArbiter::Applied a = arbiter.resolve(i, k, got ? &it->second : nullptr, &plant.state(i));
          applied[ui] = a.motor_forces;
          modes[ui] = a.mode == CommandMode::kFresh  ? msg::UavMode::UAV_FLYING
                      : a.mode == CommandMode::kHeld ? msg::UavMode::UAV_HELD
                                                     : msg::UavMode::UAV_FAILSAFE;
          if (a.mode != CommandMode::kFresh) ++held_count;
          c.erase(c.begin(), c.upper_bound(k));
        }
        if (!late.str().empty()) {
          if (lockstep)
            log->warn("step {}: no command within {:.1f} s from UAV(s){}; holding, then the failsafe after {:.1f} s, "
                      "and not waiting for them until they send again",
                      k, s.dds.step_timeout, late.str(), s.faults.command_timeout);
          else
            ++deadline_misses;
        }
      }
      round_trip_us.push_back(static_cast<float>(duration<double, std::micro>(Clock::now() - step_start).count()));
      publish_telemetry();
      if (!plant.step(applied)) {
        log->error("diverged: non-finite state after step {} (t = {:.3f} s)", k, plant.time());
        publish_status(msg::PlantPhase::PLANT_FAILED, "diverged");
        return 3;
      }
      ++rate_steps;
      const auto now = Clock::now();
      if (now - rate_mark > seconds(1)) {
        step_rate = static_cast<double>(rate_steps) / duration<double>(now - rate_mark).count();
        rate_mark = now;
        rate_steps = 0;
        publish_status(msg::PlantPhase::PLANT_RUNNING);
      }
      if (!lockstep) std::this_thread::sleep_until(t0 + duration_cast<Clock::duration>(period * static_cast<double>(k + 1)));
    }
    publish_states(true);
    publish_status(msg::PlantPhase::PLANT_DONE);
    const double wall = duration<double>(Clock::now() - t0).count();
    std::vector<float> sorted = round_trip_us;
    std::sort(sorted.begin(), sorted.end());
    auto pct = [&](double q) { return sorted.empty() ? 0.0 : sorted[static_cast<size_t>(q * (sorted.size() - 1))]; };
    log->info("done: {} steps in {:.2f} s ({:.0f} steps/s, {:.2f}x real time), round trip p50 {:.0f} us p99 {:.0f} us, "
              "{} held, {} deadline misses, {} rejected",
              total, wall, static_cast<double>(total) / wall, static_cast<double>(total) * s.t_step / wall, pct(0.5),
              pct(0.99), held_count, deadline_misses, rejected);
    if (!opt.stats_file.empty()) {
      std::ofstream f(opt.stats_file);
      f << "{\"steps\": " << total << ", \"wall_s\": " << wall << ", \"steps_per_s\": " << static_cast<double>(total) / wall
        << ", \"real_time_factor\": " << static_cast<double>(total) * s.t_step / wall << ", \"p50_us\": " << pct(0.5)
        << ", \"p99_us\": " << pct(0.99) << ", \"transport\": \"" << s.dds.transport << "\"}\n";
    }
    // Reliable delivery needs the writer alive until its samples are acknowledged: a monitor that lags
    // (real time, a loaded machine) would otherwise lose the last steps' telemetry.
    if (telemetry_writer &&
        telemetry_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) != ReturnCode_t::RETCODE_OK)
      log->warn("telemetry not acknowledged by the monitor within 10 s");
    for (fdds::DataWriter* w : state_writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    // Let the final samples reach every agent before the participant goes.
    const auto linger = Clock::now() + seconds(2);
    while (Clock::now() < linger && !stop) {
      bool all_done = true;
      for (int p : agent_phase)
        if (p != static_cast<int>(msg::AgentPhase::AGENT_DONE)) all_done = false;
      if (all_done) break;
      wait_and_drain(Clock::now() + milliseconds(5));
    }
    return 0;
  }

  const Scenario& s;
  Options opt;
  std::shared_ptr<spdlog::logger> log;
  int n;
  Clock::time_point created = Clock::now();  // before the participant: discovery time counts from here
  dds::Participant participant;
  SwarmPlant plant;
  CommandArbiter arbiter;  // guarded by `mutex` (validation runs in the listener)

  Clock::time_point status_at{};  // the last PlantStatus written
  std::vector<fdds::DataWriter*> state_writers;
  fdds::DataWriter* telemetry_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;
  fdds::DataReader* command_reader = nullptr;
  fdds::DataReader* agent_status_reader = nullptr;

  std::mutex mutex;  // guards `woken`, `commands`, `current_step`, `rejected` and `lost`; the rest is the main thread's
  std::condition_variable cv;
  bool woken = false;
  std::vector<std::map<std::int64_t, Vec4>> commands;  // per UAV, by step
  std::vector<eprosima::fastrtps::rtps::GuidPrefix_t> agent_prefix;  // the participant of each UAV's agent
  std::vector<Clock::time_point> agent_seen;            // its last status
  std::vector<char> lost;                               // lockstep: not waited for (timed out)
  std::vector<std::set<std::int64_t>> dropped_steps;    // recent steps whose command was an injected loss
  bool lockstep = true;
  std::vector<msg::UavMode> modes;                      // what the last step applied to each UAV
  bool rejoined = false;                                // a lost agent sent a command again
  std::uint64_t rejected_logged = 0;
  std::vector<int> agent_phase;                         // msg::AgentPhase, -1 before any status
  std::int64_t current_step = 0;
  std::vector<Vec4> applied;
  std::uint64_t held_count = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t rejected = 0;
  double step_rate = 0.0;
  std::vector<float> round_trip_us;  ///< per step: states out -> every command in

  msg::UavState state;
  msg::PlantTelemetry telemetry;
};

PlantNode::PlantNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
PlantNode::~PlantNode() = default;
int PlantNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace hfc::plant
