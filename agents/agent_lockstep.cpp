#include "agents/agent_lockstep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/exit_code.hpp"

namespace hfc::agents {
namespace {

// Timers of the protocol [s] (named, not magic; see the class comment).
constexpr Seconds kSettle = 0.2;          ///< after matching: time for the plant's status to say if it runs
constexpr Seconds kStatusPeriod = 0.5;    ///< AgentStatus while running
constexpr Seconds kPlantDoneGrace = 2.0;  ///< the plant is done: its final state may still come
constexpr Seconds kMatchPoll = 0.005;     ///< matching is polled (it may complete before any callback)
constexpr Seconds kRateWindow = 0.2;      ///< edge receive rate window

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

bool finite(const VirtualError& e) { return e.delta_x_bar.allFinite() && e.delta_v_bar.allFinite(); }

}  // namespace

std::uint64_t AgentLockstep::Edge::drops() const {
  const std::int64_t span = newest < 0 ? 0 : newest - first + 1;
  return span > static_cast<std::int64_t>(obtained) ? static_cast<std::uint64_t>(span) - obtained : 0;
}

AgentLockstep::AgentLockstep(const Scenario& s, const Params& p, Outputs& out, Seconds now)
    : s_(s),
      p_(p),
      out_(out),
      index_(p.uav_id - 1),
      lockstep_(!s.dds.realtime),
      neighbours_(s.graph->in_neighbours(p.uav_id - 1)),
      created_(now),
      stage_since_(now),
      repair_(p.repair_min, p.repair_max) {
  agent_.emplace(s.agent_params(index_), s.initial_state(index_));
  for (const InNeighbour& nb : neighbours_) {
    const auto it = s.faults.edges.find({nb.index + 1, p.uav_id});
    if (it != s.faults.edges.end()) max_delay_ = std::max(max_delay_, it->second.delay_steps);
  }
  for (int j = 0; j < s.size(); ++j)
    for (const InNeighbour& nb : s.graph->in_neighbours(j))
      if (nb.index == index_) ++out_degree_;
  edges_.resize(neighbours_.size());
  for (Edge& e : edges_) e.window_start = now;
  wants_.resize(neighbours_.size());
  delivered_.resize(neighbours_.size());
  send_status(AgentPhase::kStarting, now);
}

// ---- events --------------------------------------------------------------------------------------

namespace {
/// A sample the plant may have sent again (the same step, well-formed): not a hostile one.
bool plausible_repeat(const StateSample& m, int uav_id, std::int64_t step) {
  return m.step == step && m.uav_id == uav_id && !m.final_step && m.state.all_finite();
}
}  // namespace

void AgentLockstep::on_state(const StateSample& m, Seconds) {
  // The plant asking again for the step being computed: it is answered when done.
  if (stage_ == Stage::kAwaitErrors && plausible_repeat(m, p_.uav_id, current_.step)) return;
  states_.push_back(m);
}

void AgentLockstep::on_error(size_t j, const ErrorSample& m, Seconds now) {
  const int id = neighbour_id(j);
  if (m.uav_id != id || !finite(m.error)) {
    ++invalid_inputs_;
    log(LogLevel::kWarn, "rejected a virtual error on UAV " + std::to_string(id) + "'s topic (uav_id " +
                             std::to_string(m.uav_id) + ", step " + std::to_string(m.step) + ", delta_x_bar[0] " +
                             fmt("%g", m.error.delta_x_bar(0)) + ")");
    return;
  }
  if (first_ && m.step > 0) swarm_flying_ = true;
  Edge& e = edges_[j];
  e.errors[m.step] = m.error;
  ++e.received;
  ++e.window_count;
  e.last_rx = now;
  if (e.first < 0) e.first = m.step;
  if (m.step > e.newest) {
    e.newest = m.step;
    ++e.obtained;
  }
  if (e.lost) {
    e.lost = false;
    log(LogLevel::kInfo, "UAV " + std::to_string(id) + " is back (virtual error of step " + std::to_string(m.step) + ")");
  }
  // The repeated previous step fills a gap left by a lost sample (and is identical otherwise).
  if (m.previous && finite(*m.previous) && !e.errors.count(m.step - 1) &&
      m.step - 1 >= agent_->next_step() - max_delay_) {
    e.errors[m.step - 1] = *m.previous;
    ++e.obtained;
    ++recovered_errors_;
  }
}

void AgentLockstep::on_plant_phase(PlantPhase p, Seconds) {
  plant_phase_ = p;
  plant_seen_ = true;
}

void AgentLockstep::on_edge_writer(size_t j, bool matched) {
  edges_[j].alive = matched;
  if (matched) edges_[j].ever_alive = true;
}

void AgentLockstep::on_drain(const AgentDrain& d, Seconds now) {
  for (const StateSample& m : d.states) on_state(m, now);
  for (PlantPhase p : d.plant) on_plant_phase(p, now);
  for (const AgentDrain::EdgeEvent& e : d.edge_events) on_edge_writer(e.edge, e.matched);
  for (const auto& [j, m] : d.errors) on_error(j, m, now);
}

void AgentLockstep::on_matching(const AgentMatching& m) {
  missing_ = unmatched(m);
  // A writer matched before the adapter listened for matches is matched all the same.
  for (size_t j = 0; j < m.in_edges.size() && j < edges_.size(); ++j)
    if (m.in_edges[j] && !edges_[j].ever_alive) on_edge_writer(j, true);
}

std::string AgentLockstep::unmatched(const AgentMatching& m) const {
  std::string os;
  if (!m.plant_state) os += " plant state writer;";
  if (!m.plant_commands) os += " plant command reader;";
  if (p_.rebuilt) return os;
  if (m.error_readers < out_degree_)
    os.append(" out-neighbours ").append(std::to_string(m.error_readers)).append("/").append(std::to_string(out_degree_)).append(";");
  for (size_t j = 0; j < neighbours_.size(); ++j)
    if (j >= m.in_edges.size() || !m.in_edges[j])
      os.append(" virtual error of UAV ").append(std::to_string(neighbours_[j].index + 1)).append(";");
  if (p_.expect_monitor && !m.monitor) os += " monitor;";
  return os;
}

// ---- helpers -------------------------------------------------------------------------------------

AgentLockstep::Result AgentLockstep::end(int code, AgentPhase phase, Seconds now) {
  stage_ = Stage::kEnded;
  waiting_errors_ = false;
  send_status(phase, now);
  return {Outcome::kExit, code, now};
}

AgentLockstep::Result AgentLockstep::rebuild(Seconds now) {
  stage_ = Stage::kEnded;
  waiting_errors_ = false;
  send_status(AgentPhase::kFailed, now);
  return {Outcome::kRebuild, 0, now};
}

void AgentLockstep::send_status(AgentPhase phase, Seconds now) {
  phase_ = phase;
  last_status_ = now;
  if (is_final(phase)) out_.end_of_records();
  out_.status(report(now));
}

AgentReport AgentLockstep::report(Seconds now) {
  AgentReport r;
  r.phase = phase_;
  r.next_step = agent_->next_step();
  r.start_step = start_step_;
  r.steps = steps_;
  r.invalid_inputs = invalid_inputs_;
  r.state_link = agent_->counts();
  for (size_t j = 0; j < edges_.size(); ++j) {
    Edge& e = edges_[j];
    const Seconds win = now - e.window_start;
    if (win > kRateWindow) {
      e.rate = static_cast<double>(e.window_count) / win;
      e.window_count = 0;
      e.window_start = now;
    }
    AgentReport::Edge h;
    h.from_uav = neighbour_id(j);
    h.rate_hz = e.rate;
    h.age_s = e.received ? now - e.last_rx : -1.0;
    h.received = e.received;
    h.injected = agent_->neighbours().counts(j);
    h.drops = e.drops() + h.injected.injected.dropped();
    h.state = edge_state(j, now);
    h.timeouts = e.timeouts;
    r.edges.push_back(h);
  }
  return r;
}

EdgeHealthState AgentLockstep::edge_state(size_t j, Seconds now) const {
  const Edge& e = edges_[j];
  const Seconds age = e.received ? now - e.last_rx : 1e9;
  if ((e.ever_alive && !e.alive) || age >= s_.dds.edge_lost_after) return EdgeHealthState::kLost;
  if (age >= s_.dds.edge_stale_after) return EdgeHealthState::kStale;
  return EdgeHealthState::kAlive;
}

bool AgentLockstep::gone(size_t j) const {
  const Edge& e = edges_[j];
  return e.lost || (e.ever_alive && !e.alive);
}

void AgentLockstep::publish_error(bool repeat) {
  if (repeat) {
    if (published_error_) out_.error(last_error_, true);
    return;
  }
  ErrorSample m;
  m.uav_id = p_.uav_id;
  m.step = agent_->next_step();
  m.error = agent_->virtual_error();
  if (published_error_ && last_error_.step + 1 == m.step) m.previous = last_error_.error;
  last_error_ = m;
  published_error_ = true;
  out_.error(m, false);
}

// Delivers the neighbour errors step k wants that are here.  Lockstep: false while one is missing that
// is neither an injected drop nor from a neighbour that is gone.  Real time takes the newest error <=
// the wanted step and never waits.
bool AgentLockstep::gather(std::int64_t k) {
  bool complete = true;
  NeighbourFilter& f = agent_->neighbours();
  for (size_t j = 0; j < edges_.size(); ++j) {
    const NeighbourFilter::Want& w = wants_[j];
    auto& m = edges_[j].errors;
    while (!m.empty() && m.begin()->first < k - max_delay_ - 1) m.erase(m.begin());  // never needed again
    if (w.step < 0 || w.dropped || delivered_[j]) continue;
    auto exact = m.find(w.step);
    if (exact != m.end()) {
      f.deliver(j, w.step, exact->second);
      delivered_[j] = 1;
      continue;
    }
    if (!lockstep_) {
      auto it = m.upper_bound(w.step);
      if (it != m.begin()) f.deliver(j, std::prev(it)->first, std::prev(it)->second);
      continue;
    }
    if (!gone(j)) complete = false;
  }
  return complete;
}

// The front state, taken: true when a step begins (stage kAwaitErrors), false when it was consumed
// otherwise; r is set when the machine ends.
bool AgentLockstep::begin_step(Seconds now, Result& r) {
  if (first_ && joining_)
    while (states_.size() > 1) states_.pop_front();  // rejoin at the newest state, not at a backlog
  // A backlog whose newest state says the plant stopped waiting for this agent (it lags, after a cut or
  // a stop): the plant would reject every command for those steps as past.  Rejoin at the newest.
  if (states_.size() > 1 && states_.back().agent_lost && !states_.back().final_step) {
    log(LogLevel::kWarn, "the plant no longer waits for this agent: skipping " + std::to_string(states_.size() - 1) +
                             " queued states (steps " + std::to_string(states_.front().step) + ".." +
                             std::to_string(states_[states_.size() - 2].step) + ")");
    while (states_.size() > 1) states_.pop_front();
  }
  const StateSample st = states_.front();
  states_.pop_front();
  if (st.final_step && st.uav_id == p_.uav_id) {
    log(LogLevel::kInfo, "done: " + std::to_string(steps_) + " steps, " + std::to_string(invalid_inputs_) +
                             " rejected input(s), " + std::to_string(recovered_errors_) +
                             " virtual error(s) recovered from the next sample, " + std::to_string(repairs_) +
                             " repair(s)");
    r = end(kExitOk, AgentPhase::kDone, now);
    return false;
  }
  const std::int64_t k = st.step;
  // The plant says it no longer hears this agent's commands: for rebuild_after, rebuild.
  if (!st.agent_lost) {
    unheard_since_.reset();
  } else if (!unheard_since_) {
    unheard_since_ = now;
  } else if (now - *unheard_since_ > s_.dds.rebuild_after) {
    log(LogLevel::kWarn, "step " + std::to_string(k) + ": the plant has not heard this agent's commands for " +
                             fmt("%.1f", s_.dds.rebuild_after) + " s: rebuilding this agent's participant");
    r = rebuild(now);
    return false;
  }
  if (st.uav_id != p_.uav_id || !st.state.all_finite()) {
    ++invalid_inputs_;
    log(LogLevel::kWarn, "rejected a state sample (uav " + std::to_string(st.uav_id) + ", step " + std::to_string(k) +
                             ", expected step " + std::to_string(agent_->next_step()) + ")");
    return false;
  }
  if (answered_step_ && k == *answered_step_) {  // the plant asks again: its sample or our answer was lost
    out_.command(k, last_output_, true);
    publish_error(true);
    last_publish_ = now;
    ++repairs_;
    return false;
  }
  if (!(first_ && joining_) && k < agent_->next_step()) {
    ++invalid_inputs_;
    log(LogLevel::kWarn, "rejected a state sample (uav " + std::to_string(st.uav_id) + ", step " + std::to_string(k) +
                             ", expected step " + std::to_string(agent_->next_step()) + ")");
    return false;
  }
  if (answered_step_ && k == *answered_step_ + 1 && last_publish_ == step_started_)
    repair_.sample(now - last_publish_);  // a round trip without a repair
  if (k > agent_->next_step() && !(first_ && joining_))
    log(LogLevel::kWarn, "states of steps " + std::to_string(agent_->next_step()) + ".." + std::to_string(k - 1) +
                             " never arrived (a cut link?); restarting at step " + std::to_string(k));
  if (k != agent_->next_step()) {
    // Re-initialise from the measured state at step k: the virtual agent at the measured position,
    // W_hat = 0 (UavAgent).  The injected decisions of earlier steps are replayed, not repeated.
    agent_.emplace(s_.agent_params(index_), st.state, k);
    start_step_ = k;
    publish_error(false);  // for step k, late for the neighbours (they no longer wait for this UAV)
    last_publish_ = now;
    char b[160];
    std::snprintf(b, sizeof b, "rejoined at step %lld (t = %.3f s) from x = [%.2f, %.2f, %.2f] m",
                  static_cast<long long>(k), st.t, st.state.x(0), st.state.x(1), st.state.x(2));
    log(LogLevel::kInfo, b);
  }
  first_ = false;
  current_ = st;
  for (size_t j = 0; j < edges_.size(); ++j) {
    wants_[j] = agent_->neighbours().want(j, k);
    delivered_[j] = 0;
  }
  // Wait for neighbours at most half the step timeout, so that the plant, which waits the whole step
  // timeout for this UAV's command, never gives up on a live agent that waited for a dead one.
  errors_deadline_ = now + 0.5 * s_.dds.step_timeout;
  stage_ = Stage::kAwaitErrors;
  waiting_errors_ = true;
  return true;
}

bool AgentLockstep::finish_step(Seconds now) {
  const std::int64_t k = current_.step;
  waiting_errors_ = false;
  stage_ = Stage::kAwaitState;
  stage_since_ = now;
  const bool state_lost = agent_->state_dropped(k);
  const UavController::Output o =
      agent_->step(k, state_lost ? nullptr : &current_.state, state_lost || k == start_step_ || current_.command_applied);
  if (!o.valid) {
    ++invalid_inputs_;
    if (o.fault == UavController::Fault::kNonFiniteOutput) {  // hfc_sim stops here too (SwarmSimulation)
      log(LogLevel::kError, "diverged: UAV " + std::to_string(p_.uav_id) + ": no valid command at step " +
                                std::to_string(k) + " (t = " + fmt("%.6f", static_cast<double>(k) * s_.t_step) +
                                " s): non-finite command");
      return false;
    }
    log(LogLevel::kError, "step " + std::to_string(k) + ": no valid command (fault " +
                              std::to_string(static_cast<int>(o.fault)) + ")");
    return true;
  }
  // The error for step k + 1 first: by the time the plant has every command of step k and sends the
  // states of step k + 1, every neighbour's error for it is already on its way, so no agent waits for one.
  publish_error(false);
  out_.command(k, o, false);
  last_output_ = o;
  answered_step_ = k;
  last_publish_ = step_started_ = now;
  ++steps_;
  // Samples of step k the plant repeated while this agent computed it need no answer of their own.
  while (!states_.empty() && plausible_repeat(states_.front(), p_.uav_id, k)) states_.pop_front();
  return true;
}

// ---- the protocol --------------------------------------------------------------------------------

AgentLockstep::Result AgentLockstep::poll(Seconds now) {
  Result r;
  for (;;) {
    switch (stage_) {
      case Stage::kEnded:
        return {Outcome::kExit, 0, now};

      case Stage::kMatching: {
        if (missing_.empty()) {
          stage_ = Stage::kSettling;
          stage_since_ = now;
          continue;
        }
        if (now - created_ > s_.dds.ready_timeout) {
          if (p_.rebuilt) {
            log(LogLevel::kWarn, "rebuilt participant not ready after " + fmt("%.0f", s_.dds.ready_timeout) +
                                     " s; still unmatched:" + missing_);
            stage_ = Stage::kEnded;
            return {Outcome::kRebuild, 0, now};
          }
          log(LogLevel::kError, "not ready after " + fmt("%.0f", s_.dds.ready_timeout) + " s; still unmatched:" + missing_);
          return end(kExitTimeout, AgentPhase::kFailed, now);
        }
        return {Outcome::kContinue, 0, now + kMatchPoll};
      }

      case Stage::kSettling: {
        // A plant that already runs means this agent (re)joins a flying swarm: it starts from the first
        // state it gets, and waits for no neighbour until that neighbour's errors arrive.
        if (plant_phase_ == PlantPhase::kWaiting && now - stage_since_ < kSettle)
          return {Outcome::kContinue, 0, stage_since_ + kSettle};
        joining_ = plant_phase_ == PlantPhase::kRunning;
        if (joining_) {
          for (Edge& e : edges_) e.lost = true;
          log(LogLevel::kInfo, "the plant is running: rejoining the swarm");
        } else {
          publish_error(false);  // step 0: every out-neighbour is matched, so none misses it
        }
        last_publish_ = step_started_ = now;
        send_status(AgentPhase::kReady, now);
        stage_ = Stage::kAwaitState;
        stage_since_ = now;
        continue;
      }

      case Stage::kAwaitState: {
        if (phase_ != AgentPhase::kStarting && now - last_status_ > kStatusPeriod)
          send_status(AgentPhase::kRunning, now);  // keeps edge health current while waiting
        if (!states_.empty()) {
          if (begin_step(now, r)) continue;
          if (r.outcome != Outcome::kContinue) return r;
          continue;
        }
        if (plant_phase_ == PlantPhase::kFailed) {
          log(LogLevel::kError, "the plant failed; stopping");
          return end(kExitFailure, AgentPhase::kFailed, now);
        }
        // The plant is done, and its final state (another topic) has not come: it never will.
        if (plant_phase_ == PlantPhase::kDone && !plant_done_at_) plant_done_at_ = now;
        if (plant_done_at_ && now - *plant_done_at_ > kPlantDoneGrace) {
          log(LogLevel::kWarn, "the plant is done, and its final state never reached this agent (step " +
                                   std::to_string(agent_->next_step()) + ")");
          return end(kExitOk, AgentPhase::kDone, now);
        }
        // The first state may take the ready timeout (the plant waits that long for the other agents),
        // and never less than twice the step timeout, which the plant may spend on a dead agent.  Once
        // flying, a cut link can outlast the plant's step timeout, after which the plant flies on
        // without this UAV and takes it back when its commands resume; one that outlasts rebuild_after
        // rebuilds the participant.  An agent that joins a flying swarm (the plant running, or a
        // neighbour's error past step 0) gets a state within milliseconds; none for rebuild_after means the
        // plant has not matched this participant (seen with Fast DDS 2.9 over SHM: an agent restarted after
        // a SIGKILL heard its neighbour but nothing of the plant for 30 s), so it rebuilds too.
        // Matched, yet not even the plant's last status (TRANSIENT_LOCAL, delivered on matching) has come:
        // nothing reaches this participant, and waiting longer does not help either.
        const bool late = first_ && (joining_ || swarm_flying_ || !plant_seen_);
        const Seconds wait =
            first_ && !late ? std::max(s_.dds.ready_timeout, 2.0 * s_.dds.step_timeout) : s_.dds.rebuild_after;
        if (now - stage_since_ > wait) {
          if (!first_ || p_.rebuilt || late) {
            log(LogLevel::kWarn, "no state for step " + std::to_string(agent_->next_step()) + " from the plant for " +
                                     fmt("%.1f", wait) + " s: rebuilding this agent's participant");
            return rebuild(now);
          }
          log(LogLevel::kError, "no state for step " + std::to_string(agent_->next_step()) + " from the plant within " +
                                    fmt("%.1f", wait) + " s");
          return end(kExitTimeout, AgentPhase::kFailed, now);
        }
        // Repair: nothing new for a while.  Our answer (or the plant's state) may have been lost, or a
        // neighbour may wait for our error.
        if (lockstep_ && now - last_publish_ >= repair_.after()) {
          if (answered_step_) out_.command(*answered_step_, last_output_, true);
          publish_error(true);
          last_publish_ = now;
          ++repairs_;
          repair_.repaired();
        }
        Seconds wake = std::min(stage_since_ + wait, last_status_ + kStatusPeriod);
        if (lockstep_) wake = std::min(wake, last_publish_ + repair_.after());
        if (plant_done_at_) wake = std::min(wake, *plant_done_at_ + kPlantDoneGrace);
        return {Outcome::kContinue, 0, wake};
      }

      case Stage::kAwaitErrors: {
        if (gather(current_.step)) {
          if (!finish_step(now)) return end(kExitDiverged, AgentPhase::kDiverged, now);
          if (phase_ == AgentPhase::kReady || now - last_status_ > kStatusPeriod) send_status(AgentPhase::kRunning, now);
          continue;
        }
        if (now > errors_deadline_) {
          for (size_t j = 0; j < edges_.size(); ++j) {
            if (delivered_[j] || wants_[j].dropped || wants_[j].step < 0 || gone(j)) continue;
            log(LogLevel::kWarn, "step " + std::to_string(current_.step) + ": no virtual error of step " +
                                     std::to_string(wants_[j].step) + " from UAV " + std::to_string(neighbour_id(j)) +
                                     " within " + fmt("%.1f", 0.5 * s_.dds.step_timeout) +
                                     " s; not waiting for it until it sends again");
            edges_[j].lost = true;
            ++edges_[j].timeouts;
          }
          continue;
        }
        if (now - last_status_ > kStatusPeriod) send_status(AgentPhase::kRunning, now);
        // Repair: a neighbour that waits for our error of this step (we wait for its) gets it again.
        if (now - last_publish_ >= repair_.after()) {
          publish_error(true);
          last_publish_ = now;
          ++repairs_;
          repair_.repaired();
        }
        return {Outcome::kContinue, 0,
                std::min({errors_deadline_, last_status_ + kStatusPeriod, last_publish_ + repair_.after()})};
      }
    }
  }
}

}  // namespace hfc::agents

