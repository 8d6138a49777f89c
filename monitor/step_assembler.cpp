#include "monitor/step_assembler.hpp"

#include <algorithm>
#include <cstdio>

#include "common/exit_code.hpp"

namespace hfc::monitor {
namespace {

constexpr Seconds kStoppedGap = 1.0;  ///< longer between polls: this process did not run
constexpr Seconds kEndGrace = 2.0;    ///< the plant's last status may overtake the last steps' samples
constexpr Seconds kTailGrace = 2.0;   ///< after the plant's end: the last steps are recorded with what came
constexpr Seconds kFinalWait = 3.0;   ///< for the final status of the plant and every agent
constexpr Seconds kPoll = 0.005;      ///< polled this often at the least

std::string seconds(Seconds s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}

}  // namespace

StepAssembler::StepAssembler(const Params& p, Seconds now)
    : p_(p),
      last_poll_(now),
      progress_at_(now),
      diag_writer_(static_cast<size_t>(std::max(0, p.n_uavs))),
      diag_past_(static_cast<size_t>(std::max(0, p.n_uavs)), -1) {}

StepAssembler::Pending& StepAssembler::at(std::int64_t k) {
  Pending& p = pending_[k];
  if (p.diag.empty()) {
    p.diag.resize(static_cast<size_t>(p_.n_uavs));
    p.diag_writer.resize(static_cast<size_t>(p_.n_uavs));
  }
  return p;
}

void StepAssembler::on_telemetry(TelemetryStep t) {
  if (static_cast<int>(t.uavs.size()) != p_.n_uavs || t.step < 0 || t.step >= p_.total_steps) return;
  if (!plant_writer_) plant_writer_ = t.writer;
  if (t.writer == *plant_writer_) telemetry_past_ = std::max(telemetry_past_, t.step);
  if (t.step < next_) return;
  if (t.agent_lost.size() != t.uavs.size()) t.agent_lost.assign(t.uavs.size(), 0);
  const std::int64_t k = t.step;
  at(k).telemetry = std::move(t);
}

void StepAssembler::on_diagnostics(int uav_id, std::int64_t step, const ControllerSide& c, std::uint64_t writer) {
  const int i = uav_id - 1;
  if (i < 0 || i >= p_.n_uavs || step < 0 || step >= p_.total_steps) return;
  const auto u = static_cast<size_t>(i);
  if (!diag_writer_[u]) diag_writer_[u] = writer;
  if (writer == *diag_writer_[u]) diag_past_[u] = std::max(diag_past_[u], step);
  if (step < next_) return;
  Pending& p = at(step);
  if (!p.diag[u]) ++p.diag_count;
  p.diag[u] = c;
  p.diag_writer[u] = writer;
}

void StepAssembler::on_plant(PlantPhase phase, std::int64_t step, const std::string& message, Seconds now) {
  plant_phase_ = phase;
  plant_step_ = step;
  plant_message_ = message;
  plant_heard_ = now;
}

void StepAssembler::on_agent(int uav_id, AgentPhase phase) { agents_[uav_id] = phase; }

bool StepAssembler::complete(const Pending& p) const {
  if (!p.telemetry) return false;
  if (p.diag_count == p_.n_uavs) return true;
  for (int i = 0; i < p_.n_uavs; ++i)
    if (!p.diag[static_cast<size_t>(i)] && !p.telemetry->agent_lost[static_cast<size_t>(i)]) return false;
  return true;  // what is missing belongs to agents the plant no longer waits for
}

bool StepAssembler::settled(std::int64_t k, const Pending& p) const {
  if (!p.telemetry) return false;
  for (int i = 0; i < p_.n_uavs; ++i) {
    const auto u = static_cast<size_t>(i);
    if (!p.diag[u] && !p.telemetry->agent_lost[u] && diag_past_[u] <= k) return false;
  }
  return true;  // each missing one's writer has sent a later step: in order per writer, it never comes
}

bool StepAssembler::plant_ended() const {
  return plant_phase_ && (*plant_phase_ == PlantPhase::kFailed || *plant_phase_ == PlantPhase::kDone);
}

void StepAssembler::take(std::map<std::int64_t, Pending>::iterator it, bool partial, Result& r) {
  Step s;
  s.telemetry = std::move(*it->second.telemetry);
  // A step recorded from another writer than the one followed (a restarted plant or agent, whose first
  // steps were waited for until stuck): that writer is followed from now on, with what it has sent.
  if (plant_writer_ != s.telemetry.writer) {
    plant_writer_ = s.telemetry.writer;
    telemetry_past_ = s.telemetry.step;
    for (const auto& [k, q] : pending_)
      if (q.telemetry && q.telemetry->writer == *plant_writer_) telemetry_past_ = std::max(telemetry_past_, k);
  }
  s.diag = std::move(it->second.diag);
  for (size_t u = 0; u < s.diag.size(); ++u) {
    const std::uint64_t w = it->second.diag_writer[u];
    if (s.diag[u] && diag_writer_[u] != w) {
      diag_writer_[u] = w;
      diag_past_[u] = next_;
      for (const auto& [k, q] : pending_)
        if (u < q.diag.size() && q.diag[u] && q.diag_writer[u] == w) diag_past_[u] = std::max(diag_past_[u], k);
    }
  }
  s.partial = partial;
  if (partial) {
    ++partial_steps_;
    ++r.partial;
    if (!partial_ranges_.empty() && partial_ranges_.back().second == next_)
      partial_ranges_.back().second = next_ + 1;
    else
      partial_ranges_.emplace_back(next_, next_ + 1);
  }
  pending_.erase(it);
  r.steps.push_back(std::move(s));
  ++recorded_;
  ++next_;
}

StepAssembler::Result StepAssembler::finish(Result r, int code, const std::string& failure, Seconds now) {
  stage_ = Stage::kEnded;
  pending_.clear();
  r.outcome = Outcome::kDone;
  r.exit_code = code;
  r.failure = failure;
  r.wake_at = now;
  return r;
}

void StepAssembler::rebuilt(Seconds now) {
  if (now > last_poll_) {
    progress_at_ += now - last_poll_;
    last_poll_ = now;
  }
  rebuilt_at_ = now;
}

StepAssembler::Result StepAssembler::poll(Seconds now) {
  Result r;
  if (now - last_poll_ > kStoppedGap) {
    r.stopped_for = now - last_poll_;
    progress_at_ += now - last_poll_;
  }
  last_poll_ = now;
  if (stage_ == Stage::kEnded) return finish(std::move(r), kExitOk, "", now);
  if (r.stopped_for && p_.rebuild_after_stop > 0.0 && *r.stopped_for >= p_.rebuild_after_stop &&
      stage_ == Stage::kRecording && !plant_ended()) {
    rebuilt_at_ = now;
    r.rebuild = true;
    // The writers dropped this participant, and Fast DDS 2.9 can rediscover it but never match its
    // readers again: a new one is matched afresh.
    r.rebuild_reason = "this monitor was stopped past the participant lease (" + seconds(p_.rebuild_after_stop) +
                       "): rebuilding its participant";
  }

  if (stage_ == Stage::kRecording) {
    const std::uint64_t before = recorded_;
    // What will never come is given up:
    //  - at once when the plant has ended, if a later step is complete (every writer is past it);
    //  - stuck (no step for a step timeout, or the plant ended kTailGrace ago), if a later step's
    //    telemetry is here; the plant's last steps then need no later one.
    // Before the first step only once the plant has stepped (a monitor that missed step 0).
    if (plant_ended() && !ended_at_) ended_at_ = now;
    const bool started = first_at_ || plant_step_ > 0;
    const bool tail = ended_at_ && now - *ended_at_ > kTailGrace;
    const bool stuck = started && (tail || now - progress_at_ > p_.step_timeout);
    const bool quick = started && plant_ended();
    while (next_ < p_.total_steps) {
      auto it = pending_.find(next_);
      if (it != pending_.end() && complete(it->second)) {
        take(it, false, r);
        continue;
      }
      // What the writers have passed never comes (RELIABLE: in order per writer): a step whose missing
      // diagnostics are those of agents that have sent a later step is recorded partial, and steps
      // without telemetry before a later step's telemetry are a gap, without waiting to be stuck.
      if (it != pending_.end() && settled(next_, it->second)) {
        take(it, true, r);
        continue;
      }
      if ((it == pending_.end() || !it->second.telemetry) && telemetry_past_ > next_) {
        auto resume = pending_.upper_bound(next_);
        while (resume != pending_.end() && !resume->second.telemetry) ++resume;
        if (resume != pending_.end()) {
          gaps_.emplace_back(next_, resume->first);
          r.gaps.emplace_back(next_, resume->first);
          pending_.erase(pending_.begin(), resume);
          next_ = resume->first;
          continue;
        }
      }
      if (!stuck && !quick) break;
      auto later = pending_.upper_bound(next_);
      if (stuck) {
        while (later != pending_.end() && !later->second.telemetry) ++later;
        if (later == pending_.end() && !(tail && it != pending_.end() && it->second.telemetry)) break;
      } else {
        while (later != pending_.end() && !complete(later->second)) ++later;
        if (later == pending_.end()) break;
      }
      if (it != pending_.end() && it->second.telemetry) {
        take(it, true, r);
        continue;
      }
      auto resume = pending_.upper_bound(next_);  // the next step with telemetry (`later` has it)
      while (resume != pending_.end() && !resume->second.telemetry) ++resume;
      if (resume == pending_.end()) break;
      gaps_.emplace_back(next_, resume->first);
      r.gaps.emplace_back(next_, resume->first);
      pending_.erase(pending_.begin(), resume);
      next_ = resume->first;
    }
    if (recorded_ != before) {
      progress_at_ = now;
      if (!first_at_) first_at_ = now;
    }
    if (next_ >= p_.total_steps) {
      stage_ = Stage::kFinalWait;
      final_wait_since_ = now;
    } else {
      // Never wait forever: no plant and no step for 2 x ready_timeout, or a stalled run for 3 x
      // step_timeout (the plant may wait one step timeout for a dead agent, and its neighbours half of
      // one).  A plant that says it is running (its status, every second while it waits) is waited for.
      const Seconds alive_at = first_at_ && plant_phase_ == PlantPhase::kRunning ? std::max(progress_at_, plant_heard_)
                                                                               : progress_at_;
      const Seconds idle = now - alive_at;
      if (first_at_ && !plant_ended() && idle > p_.rebuild_after && now - rebuilt_at_ > p_.rebuild_after) {
        rebuilt_at_ = now;
        r.rebuild = true;
        r.rebuild_reason = "no step for " + seconds(p_.rebuild_after) +
                           " while the run goes on: rebuilding this monitor's participant";
      }
      const bool plant_waiting = plant_phase_ == PlantPhase::kWaiting;
      const Seconds limit = first_at_ ? 3.0 * p_.step_timeout : (plant_waiting ? 4.0 : 2.0) * p_.ready_timeout;
      if (idle > limit)
        return finish(std::move(r), kExitTimeout,
                      first_at_ ? "no new step for " + std::to_string(static_cast<int>(idle)) + " s"
                                : "no run started within " + std::to_string(static_cast<int>(idle)) + " s",
                      now);
      // The plant's last status can overtake the last steps' samples (other topics): a grace time,
      // counted from the later of the end and the last recorded step, so that a lagging tail still lands.
      if (ended_at_ && now - std::max(*ended_at_ + kTailGrace, progress_at_) > kEndGrace) {
        if (*plant_phase_ == PlantPhase::kFailed) {
          // "diverged: <what>" (the plant's message) becomes summary.json's divergence, as hfc_sim's.
          static const std::string kDiverged = "diverged";
          if (plant_message_.rfind(kDiverged, 0) != 0)
            return finish(std::move(r), kExitFailure, "plant failed: " + plant_message_, now);
          const std::string what = plant_message_.size() > kDiverged.size() + 2 ? plant_message_.substr(kDiverged.size() + 2)
                                                                                 : "plant failed: diverged";
          return finish(std::move(r), kExitDiverged, what, now);
        }
        return finish(std::move(r), kExitFailure,
                      "plant finished but only " + std::to_string(next_) + " of " + std::to_string(p_.total_steps) +
                          " steps arrived",
                      now);
      }
      Seconds wake = now + kPoll;
      if (!stuck) wake = std::min(wake, progress_at_ + p_.step_timeout);
      r.wake_at = wake;
      return r;
    }
  }

  // Every step is recorded: the final counts (summary.json `faults`) come with the plant's and the
  // agents' DONE status, which may trail the last step's samples.
  bool all_final = plant_phase_ == PlantPhase::kDone;
  for (int id = 1; id <= p_.n_uavs && all_final; ++id) {
    auto it = agents_.find(id);
    all_final = it != agents_.end() && is_final(it->second);
  }
  if (all_final || now - *final_wait_since_ > kFinalWait) return finish(std::move(r), kExitOk, "", now);
  r.wake_at = now + kPoll;
  return r;
}

}  // namespace hfc::monitor

