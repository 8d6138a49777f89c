#include "plant/plant_lockstep.hpp"

#include <algorithm>
#include <cstdio>

#include "common/exit_code.hpp"

namespace hfc::plant {
namespace {

constexpr Seconds kStoppedGap = 1.0;      ///< longer between polls: this process did not run (SIGSTOP)
constexpr Seconds kStatusPeriod = 1.0;    ///< PlantStatus while running or waiting
constexpr Seconds kReadyPoll = 0.005;     ///< matching is polled
constexpr std::int64_t kDropMemory = 10000;  ///< injected-drop decisions kept [steps] (late duplicates)
constexpr std::uint64_t kRejectLogs = 20;    ///< rejections logged (all are counted)

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

PlantLockstep::PlantLockstep(const Scenario& s, const Params& p, Outputs& out, Seconds now)
    : s_(s),
      p_(p),
      out_(out),
      n_(s.size()),
      lockstep_(!s.dds.realtime),
      plant_(s.plant_params()),
      arbiter_(s.arbiter_params()),
      total_(s.total_steps()),
      period_(s.t_step / s.dds.rate_factor),
      created_(now),
      last_poll_(now),
      commands_(static_cast<size_t>(n_)),
      owner_(static_cast<size_t>(n_)),
      agent_seen_(static_cast<size_t>(n_), now),
      agent_phase_(static_cast<size_t>(n_), -1),
      lost_(static_cast<size_t>(n_), 0),
      dropped_(static_cast<size_t>(n_)),
      modes_(static_cast<size_t>(n_), CommandMode::kFresh),
      applied_(static_cast<size_t>(n_), Vec4::Zero()),
      repair_(p.repair_min, p.repair_max) {
  matching_.state_reader.assign(static_cast<size_t>(n_), false);
  matching_.monitor = !p.expect_monitor;
  round_trip_us_.reserve(static_cast<size_t>(std::min<std::int64_t>(total_, 1 << 24)));
  send_status(PlantPhase::kWaiting, now, "waiting for agents");
}

// ---- events --------------------------------------------------------------------------------------

void PlantLockstep::on_agent_status(int uav_id, const ParticipantId& who, AgentPhase phase, std::int64_t pid,
                                    Seconds now) {
  const int i = uav_id - 1;
  if (i < 0 || i >= n_) return;
  const auto ui = static_cast<size_t>(i);
  if (owner_[ui] != who) {
    // A second participant claiming UAV i: accepted only once the first one is silent (a restart).
    const int p = agent_phase_[ui];
    const bool first_gone = p < 0 || is_final(static_cast<AgentPhase>(p)) || now - agent_seen_[ui] > s_.dds.edge_lost_after;
    if (!first_gone) {
      if (rejected_logged_++ < kRejectLogs)
        log(LogLevel::kWarn, "ignored a status claiming UAV " + std::to_string(uav_id) +
                                 " from a second participant (pid " + std::to_string(pid) + ")");
      return;
    }
    if (p >= 0)
      log(LogLevel::kInfo, "UAV " + std::to_string(uav_id) + ": a new agent process (pid " + std::to_string(pid) +
                               ") takes over");
    owner_[ui] = who;
  }
  agent_seen_[ui] = now;
  agent_phase_[ui] = static_cast<int>(phase);
  if (phase == AgentPhase::kDiverged && diverged_uav_ == 0) diverged_uav_ = uav_id;
}

void PlantLockstep::on_command(int topic_uav, int uav_id, std::int64_t step, const Vec4& forces,
                               const ParticipantId& who, Seconds) {
  using R = CommandArbiter::Reject;
  R r = arbiter_.validate(uav_id, step, forces, current_);
  // A command on UAV i's topic for another UAV: not written by UAV i's agent.
  if (r == R::kNone && uav_id != topic_uav) r = R::kImpostor;
  const int i = uav_id - 1;
  const bool known = i >= 0 && i < n_;
  const auto ui = static_cast<size_t>(known ? i : 0);
  const bool owned = known && owner_[ui] && *owner_[ui] == who;
  if (r == R::kPastStep && known) {
    // Late, and decided: its injected loss was decided (it never arrived), or its real-time deadline passed.
    if (!lockstep_ || dropped_[ui].count(step)) return;
    if (owned) {
      // A lost agent that is back (restarted, or it was stalled) works through old states: wait for it
      // again from the next step on, so that it catches up instead of trailing the plant for ever.
      if (lost_[ui]) {
        lost_[ui] = 0;
        rejoined_ = true;
      }
      return;  // otherwise a duplicate (a repair) or a late answer: nothing to do
    }
  }
  if (r == R::kNone && !owned) r = R::kImpostor;
  if (r != R::kNone) {
    arbiter_.count_reject(r);
    ++rejected_;
    if (rejected_logged_++ < kRejectLogs)
      log(LogLevel::kWarn, "rejected a command for UAV " + std::to_string(uav_id) + " step " + std::to_string(step) +
                               " (plant at step " + std::to_string(current_) + "): " + CommandArbiter::name(r));
    return;
  }
  if (dropped_[ui].count(step)) return;  // an injected loss: it never arrived
  commands_[ui][step] = forces;
}

void PlantLockstep::on_drain(const PlantDrain& d, Seconds now) {
  for (const PlantDrain::Status& st : d.statuses) {
    // Each UAV's status has its own topic, which only its agent may write under DDS Security: a status
    // claiming another UAV is a buggy or hostile writer's, and counts for neither.
    if (st.topic_uav != 0 && st.topic_uav != st.uav_id) {
      if (rejected_logged_++ < kRejectLogs)
        log(LogLevel::kWarn, "ignored a status claiming UAV " + std::to_string(st.uav_id) + " on UAV " +
                                 std::to_string(st.topic_uav) + "'s status topic (pid " + std::to_string(st.pid) + ")");
      continue;
    }
    on_agent_status(st.uav_id, st.who, st.phase, st.pid, now);
  }
  for (const PlantDrain::Command& c : d.commands) on_command(c.topic_uav, c.uav_id, c.step, c.forces, c.who, now);
}

void PlantLockstep::on_matching(const PlantMatching& m) {
  matching_ = m;
  if (!m.batched) return;
  std::vector<ParticipantId> agents;  // the distinct participants of the agents heard of
  for (const std::optional<ParticipantId>& o : owner_)
    if (o && std::find(agents.begin(), agents.end(), *o) == agents.end()) agents.push_back(*o);
  const int need = static_cast<int>(agents.size());
  matching_.state_reader.assign(static_cast<size_t>(n_), false);
  matching_.command_writers = 0;
  for (int i = 0; i < n_; ++i) {
    const bool heard = owner_[static_cast<size_t>(i)].has_value();
    matching_.state_reader[static_cast<size_t>(i)] = heard && m.state_batch_readers >= need;
    if (heard && m.command_batch_writers >= need) ++matching_.command_writers;
  }
}

// ---- helpers -------------------------------------------------------------------------------------

int PlantLockstep::awaited() const {
  int a = 0;
  for (size_t i = 0; i < commands_.size(); ++i)
    if (!dropped_[i].count(current_) && !lost_[i] && !commands_[i].count(current_)) ++a;
  return a;
}

std::string PlantLockstep::not_ready() const {
  std::string why;
  for (int i = 0; i < n_; ++i) {
    const int p = agent_phase_[static_cast<size_t>(i)];
    const std::string uav = " UAV " + std::to_string(i + 1);
    if (p < 0)
      why += uav + " (no agent);";
    else if (p != static_cast<int>(AgentPhase::kReady) && p != static_cast<int>(AgentPhase::kRunning))
      why += uav + " (agent not ready);";
    else if (!matching_.state_reader[static_cast<size_t>(i)])
      why += uav + " (state reader not matched);";
  }
  if (matching_.command_writers < n_)
    why += " command writers matched " + std::to_string(matching_.command_writers) + "/" + std::to_string(n_) + ";";
  if (!matching_.monitor) why += " monitor;";
  return why;
}

bool PlantLockstep::complete(std::int64_t k) const {
  for (size_t i = 0; i < commands_.size(); ++i)
    if (!dropped_[i].count(k) && !lost_[i] && !commands_[i].count(k)) return false;
  return true;
}

void PlantLockstep::send_status(PlantPhase phase, Seconds now, const std::string& message) {
  phase_ = phase;
  status_at_ = now;
  out_.status(report(phase, message));
}

PlantReport PlantLockstep::report(PlantPhase phase, const std::string& message) const {
  PlantReport r;
  r.phase = phase;
  r.step = plant_.step_index();
  r.total_steps = total_;
  r.realtime = s_.dds.realtime;
  r.rate_factor = s_.dds.rate_factor;
  r.message = message;
  for (int i = 0; i < n_; ++i) {
    const CommandArbiter::UavCounts c = arbiter_.counts(i);
    r.commands.push_back({c.injected, c.held, c.failsafe, lost_[static_cast<size_t>(i)] != 0});
  }
  for (int j = 0; j < kCommandRejectReasons; ++j) r.rejected[j] = arbiter_.rejected(static_cast<CommandReject>(j));
  return r;
}

PlantLockstep::RunStats PlantLockstep::run_stats() const {
  std::vector<float> sorted = round_trip_us_;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double q) { return sorted.empty() ? 0.0 : sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  return {wall_, pct(0.5), pct(0.99)};
}

StateOut PlantLockstep::state_of(int i, bool final_step) const {
  const auto ui = static_cast<size_t>(i);
  StateOut st;
  st.uav_id = i + 1;
  st.step = plant_.step_index();
  st.t = plant_.time();
  st.final_step = final_step;
  st.state = plant_.state(i);
  st.command_applied = modes_[ui] == CommandMode::kFresh;
  st.agent_lost = lost_[ui] != 0;
  return st;
}

void PlantLockstep::publish_states(bool final_step, bool repeat_missing, Seconds now) {
  for (int i = 0; i < n_; ++i) {
    const auto ui = static_cast<size_t>(i);
    if (repeat_missing && (commands_[ui].count(current_) || dropped_[ui].count(current_) || lost_[ui])) continue;
    out_.state(state_of(i, final_step), repeat_missing);
  }
  last_states_ = now;
}

PlantLockstep::Result PlantLockstep::end(int code, PlantPhase phase, Seconds now, const std::string& message) {
  stage_ = Stage::kEnded;
  exit_code_ = code;
  wall_ = now - t0_;
  send_status(phase, now, message);
  return {Outcome::kExit, code, now};
}

void PlantLockstep::begin_step(Seconds now) {
  const std::int64_t k = plant_.step_index();
  current_ = k;
  // Injected command-link losses of step k are decisions: nobody waits for those commands.
  for (int i = 0; i < n_; ++i) {
    auto& d = dropped_[static_cast<size_t>(i)];
    if (arbiter_.command_dropped(i, k)) d.insert(k);
    while (!d.empty() && *d.begin() < k - kDropMemory) d.erase(d.begin());
  }
  step_start_ = now;
  repaired_this_step_ = false;
  publish_states(false, false, now);
  // Lockstep waits for every live agent, at most step_timeout; real time until the step's end.
  deadline_ = lockstep_ ? now + s_.dds.step_timeout : t0_ + period_ * static_cast<double>(k + 1);
  stage_ = Stage::kCollecting;
}

PlantLockstep::Result PlantLockstep::finish_step(Seconds now) {
  const std::int64_t k = current_;
  if (rejoined_) {
    rejoined_ = false;
    log(LogLevel::kInfo, "step " + std::to_string(k) + ": a lost agent sends commands again; waiting for it from the next step");
  }
  std::string late;
  for (int i = 0; i < n_; ++i) {
    const auto ui = static_cast<size_t>(i);
    auto& c = commands_[ui];
    auto it = c.find(k);
    const bool got = it != c.end();
    if (got && lost_[ui]) {
      lost_[ui] = 0;
      log(LogLevel::kInfo, "step " + std::to_string(k) + ": UAV " + std::to_string(i + 1) + " sends commands again");
    }
    if (!got && !dropped_[ui].count(k) && !lost_[ui]) {
      late += " " + std::to_string(i + 1);
      if (lockstep_) lost_[ui] = 1;  // a dead or cut-off agent: stop waiting for it
    }
    const CommandArbiter::Applied a = arbiter_.resolve(i, k, got ? &it->second : nullptr, &plant_.state(i));
    applied_[ui] = a.motor_forces;
    modes_[ui] = a.mode;
    if (a.mode != CommandMode::kFresh) ++held_;
    c.erase(c.begin(), c.upper_bound(k));
  }
  if (!late.empty()) {
    if (lockstep_)
      log(LogLevel::kWarn, "step " + std::to_string(k) + ": no command within " + fmt("%.1f", s_.dds.step_timeout) +
                               " s from UAV(s)" + late + "; holding, then the failsafe after " +
                               fmt("%.1f", s_.faults.command_timeout) +
                               " s, and not waiting for them until they send again");
    else
      ++deadline_misses_;
  }
  round_trip_us_.push_back(static_cast<float>((now - step_start_) * 1e6));
  if (!repaired_this_step_) repair_.sample(now - step_start_);
  TelemetryOut t;
  t.step = k;
  t.t = plant_.time();
  t.held_commands = held_;
  t.deadline_misses = deadline_misses_;
  t.step_rate = step_rate_;
  t.uavs.resize(static_cast<size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    auto& u = t.uavs[static_cast<size_t>(i)];
    u.state = plant_.state(i);
    u.w = plant_.uncertainty(i);
    u.applied = applied_[static_cast<size_t>(i)];
    u.mode = modes_[static_cast<size_t>(i)];
    u.agent_lost = lost_[static_cast<size_t>(i)] != 0;
  }
  out_.telemetry(t);
  if (!plant_.step(applied_)) {
    const std::string why = "diverged: non-finite state after step " + std::to_string(k) + " (t = " +
                            fmt("%.3f", plant_.time()) + " s)";
    log(LogLevel::kError, why);
    return end(kExitDiverged, PlantPhase::kFailed, now, why);
  }
  ++rate_steps_;
  if (now - rate_mark_ > kStatusPeriod) {
    step_rate_ = static_cast<double>(rate_steps_) / (now - rate_mark_);
    rate_mark_ = now;
    rate_steps_ = 0;
    send_status(PlantPhase::kRunning, now);
  }
  if (plant_.step_index() >= total_) {
    publish_states(true, false, now);
    wall_ = now - t0_;
    const RunStats rs = run_stats();
    char b[400];
    std::snprintf(b, sizeof b,
                  "done: %lld steps in %.2f s (%.0f steps/s, %.2fx real time), round trip p50 %.0f us p99 %.0f us, "
                  "%llu held, %llu deadline misses, %llu rejected, %llu repairs",
                  static_cast<long long>(total_), wall_, static_cast<double>(total_) / wall_,
                  static_cast<double>(total_) * s_.t_step / wall_, rs.p50_us, rs.p99_us,
                  static_cast<unsigned long long>(held_), static_cast<unsigned long long>(deadline_misses_),
                  static_cast<unsigned long long>(rejected_), static_cast<unsigned long long>(repairs_));
    log(LogLevel::kInfo, b);
    send_status(PlantPhase::kDone, now);
    stage_ = Stage::kLinger;
    linger_until_ = now + p_.linger;
    return linger(now);
  }
  if (!lockstep_) {
    stage_ = Stage::kPacing;
    return {Outcome::kContinue, 0, t0_ + period_ * static_cast<double>(plant_.step_index())};
  }
  begin_step(now);
  return {Outcome::kContinue, 0, now};
}

PlantLockstep::Result PlantLockstep::linger(Seconds now) {
  std::vector<int> waiting;
  for (int i = 0; i < n_; ++i)
    if (agent_phase_[static_cast<size_t>(i)] != static_cast<int>(AgentPhase::kDone)) waiting.push_back(i);
  if (waiting.empty() || now >= linger_until_) {
    if (!waiting.empty()) {
      std::string uavs;
      for (int i : waiting) uavs.append(" ").append(std::to_string(i + 1));  // (GCC 12 -Wrestrict: not " " + ...)
      log(LogLevel::kWarn, "no DONE from the agent(s) of UAV(s)" + uavs + " within " + fmt("%.1f", p_.linger) +
                               " s of the final state");
    }
    stage_ = Stage::kEnded;
    exit_code_ = kExitOk;
    return {Outcome::kExit, kExitOk, now};
  }
  if (now >= last_states_ + p_.final_repeat) {  // the same sum as the wake-up time below
    for (int i : waiting) out_.state(state_of(i, true), true);
    last_states_ = now;
  }
  return {Outcome::kContinue, 0, std::min(last_states_ + p_.final_repeat, linger_until_)};
}

// ---- the protocol --------------------------------------------------------------------------------

PlantLockstep::Result PlantLockstep::poll(Seconds now) {
  // Time this process did not run (stopped) is not the agents': the deadline moves by it.
  Seconds gap = now - last_poll_;
  last_poll_ = now;
  if (diverged_uav_ != 0 && stage_ != Stage::kEnded && stage_ != Stage::kLinger) {
    // The agent's controller produced a non-finite command: the run ends here, as hfc_sim's does.
    const std::string why = "diverged: UAV " + std::to_string(diverged_uav_) + ": no valid command at step " +
                            std::to_string(current_) + " (t = " + fmt("%.6f", plant_.time()) + " s): non-finite command";
    log(LogLevel::kError, why);
    return end(kExitDiverged, PlantPhase::kFailed, now, why);
  }
  for (;;) {
    switch (stage_) {
      case Stage::kEnded:
        return {Outcome::kExit, exit_code_, now};

      case Stage::kLinger:
        return linger(now);

      case Stage::kWaitingReady: {
        const std::string why = not_ready();
        if (why.empty()) {
          t0_ = rate_mark_ = now;
          char b[200];
          std::snprintf(b, sizeof b, "all %d agents ready %.3f s after the plant's participant was created; %s for %lld steps",
                        n_, now - created_, lockstep_ ? "lockstep" : "real time", static_cast<long long>(total_));
          log(LogLevel::kInfo, b);
          send_status(PlantPhase::kRunning, now);
          begin_step(now);
          continue;
        }
        if (now - created_ > s_.dds.ready_timeout) {
          log(LogLevel::kError, "not ready after " + fmt("%.0f", s_.dds.ready_timeout) + " s:" + why);
          return end(kExitTimeout, PlantPhase::kFailed, now, "not ready:" + why);
        }
        return {Outcome::kContinue, 0, now + kReadyPoll};
      }

      case Stage::kPacing: {
        const Seconds at = t0_ + period_ * static_cast<double>(plant_.step_index());
        if (now < at) return {Outcome::kContinue, 0, at};
        begin_step(now);
        continue;
      }

      case Stage::kCollecting: {
        if (lockstep_ && gap > kStoppedGap) deadline_ += gap;
        gap = 0.0;
        if (complete(current_) || now >= deadline_) {
          const Result r = finish_step(now);
          if (r.outcome != Outcome::kContinue || stage_ == Stage::kPacing) return r;
          continue;
        }
        if (lockstep_ && now - status_at_ > kStatusPeriod) send_status(PlantPhase::kRunning, now);  // alive, waiting
        if (lockstep_ && now - last_states_ >= repair_.after()) {
          publish_states(false, true, now);
          ++repairs_;
          repair_.repaired();
          repaired_this_step_ = true;
        }
        Seconds wake = deadline_;
        if (lockstep_) wake = std::min({wake, last_states_ + repair_.after(), status_at_ + kStatusPeriod});
        return {Outcome::kContinue, 0, wake};
      }
    }
  }
}

}  // namespace hfc::plant

