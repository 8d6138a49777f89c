#include "sim/swarm_simulation.hpp"

#include <algorithm>

#include "common/motor_mixer.hpp"

namespace hfc::sim {

void fill_record(const agents::UavController::Output& out, monitor::UavRecord& r) {
  const auto& d = out.diag;
  r.reference = d.reference;
  r.thrust = out.thrust;
  r.tau = out.tau;
  r.motor_forces = out.motor_forces;
  r.w_hat = d.w_hat;
  r.x_tilde = d.x_tilde;
  r.s_tilde = d.s_tilde;
  r.delta_x_bar = d.virtual_error.delta_x_bar;
  r.s_bar = d.s_bar;
  r.delta_x_a = d.delta_x_a;
  r.delta_x_p = d.delta_x_p;
  r.s_a = d.s_a_hat;
  r.s_p = d.s_p;
}

void show_applied(const Vec4& applied, monitor::UavStatus status, monitor::UavRecord& r) {
  r.status = status;
  if (status == monitor::UavStatus::kFlying) return;
  r.motor_forces = applied;
  const Wrench w = wrench_from_motors(applied);
  r.thrust = w.thrust;
  r.tau = w.tau;
}

monitor::UavStatus status_of(plant::CommandMode m) {
  switch (m) {
    case plant::CommandMode::kFresh: return monitor::UavStatus::kFlying;
    case plant::CommandMode::kHeld: return monitor::UavStatus::kHeld;
    case plant::CommandMode::kFailsafe: return monitor::UavStatus::kFailsafe;
  }
  return monitor::UavStatus::kFlying;
}

SwarmSimulation::SwarmSimulation(const Scenario& scenario)
    : scenario_(scenario), plant_(scenario), arbiter_(scenario) {
  for (const auto& [edge, spec] : scenario.faults.edges)
    history_depth_ = std::max(history_depth_, spec.delay_steps + 1);
  for (int i = 0; i < scenario.size(); ++i) agents_.emplace_back(scenario, i, scenario.initial_state(i));
  history_.resize(agents_.size());
  applied_.resize(agents_.size(), Vec4::Zero());
  fresh_.resize(agents_.size(), 1);
}

bool SwarmSimulation::step(std::span<monitor::UavRecord> records, std::string& failure) {
  const std::int64_t k = plant_.step_index();
  // 1. Virtual errors for step k, kept for the delays of the edges.
  for (size_t i = 0; i < agents_.size(); ++i) {
    history_[i].push_back(agents_[i].virtual_error());
    if (static_cast<std::int64_t>(history_[i].size()) > history_depth_) history_[i].pop_front();
  }
  // 2. Each agent's step k.
  for (size_t i = 0; i < agents_.size(); ++i) {
    agents::NeighbourFilter& f = agents_[i].neighbours();
    for (size_t j = 0; j < f.size(); ++j) {
      const auto w = f.want(j, k);
      if (w.step < 0 || w.dropped) continue;
      const auto& h = history_[static_cast<size_t>(f.neighbour_id(j) - 1)];
      const std::int64_t back = k - w.step;  // 0 = this step
      f.deliver(j, w.step, h[h.size() - 1 - static_cast<size_t>(back)]);
    }
    const UavState measured = plant_.state(static_cast<int>(i));
    // A lost state sample also loses its word on whether the last command was applied.
    const bool state_lost = agents_[i].state_dropped(k);
    const auto out = agents_[i].step(k, state_lost ? nullptr : &measured, state_lost || fresh_[i] != 0);
    if (!out.valid) {
      failure = "UAV " + std::to_string(i + 1) + ": no valid command at step " + std::to_string(k) +
                " (t = " + std::to_string(plant_.time()) + " s): non-finite " +
                (out.fault == agents::UavController::Fault::kNonFiniteMeasurement ? "state" : "command");
      return false;
    }
    monitor::UavRecord& r = records[i];
    r.state = plant_.state(static_cast<int>(i));
    r.w_true = plant_.uncertainty(static_cast<int>(i));
    fill_record(out, r);
    // 3. What the plant applies: a validated, delivered command, else held or failsafe.
    const bool delivered = !arbiter_.command_dropped(static_cast<int>(i), k);
    const auto verdict = arbiter_.validate(static_cast<int>(i) + 1, k, out.motor_forces, k);
    if (delivered && verdict != plant::CommandArbiter::Reject::kNone) arbiter_.count_reject(verdict);
    const bool usable = delivered && verdict == plant::CommandArbiter::Reject::kNone;
    const auto applied = arbiter_.resolve(static_cast<int>(i), k, usable ? &out.motor_forces : nullptr, &r.state);
    applied_[i] = applied.motor_forces;
    fresh_[i] = applied.mode == plant::CommandMode::kFresh;
    show_applied(applied.motor_forces, status_of(applied.mode), r);
  }
  if (!plant_.step(applied_)) {
    failure = "plant state became non-finite after step " + std::to_string(k);
    return false;
  }
  return true;
}

monitor::FaultReport SwarmSimulation::fault_report() const {
  monitor::FaultReport rep;
  rep.seed = scenario_.faults.seed;
  for (size_t i = 0; i < agents_.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const agents::NeighbourFilter& f = agents_[i].neighbours();
    for (size_t j = 0; j < f.size(); ++j) {
      const auto c = f.counts(j);
      auto& e = rep.edges[{f.neighbour_id(j), id}];
      e.dropped_iid = c.injected.dropped_iid;
      e.dropped_burst = c.injected.dropped_burst;
      e.dropped_blackout = c.injected.dropped_blackout;
      e.stale_steps = c.stale_steps;
    }
    const auto c = arbiter_.counts(static_cast<int>(i));
    auto& cmd = rep.command[id];
    cmd.dropped_iid = c.injected.dropped_iid;
    cmd.dropped_burst = c.injected.dropped_burst;
    cmd.dropped_blackout = c.injected.dropped_blackout;
    cmd.held = c.held;
    cmd.failsafe = c.failsafe;
    const auto a = agents_[i].counts();
    const auto& s = a.state_injected;
    rep.state[id] = {s.dropped_iid, s.dropped_burst, s.dropped_blackout, a.predicted_steps, a.resyncs};
  }
  for (int r = 1; r < plant::CommandArbiter::kRejectReasons; ++r) {
    const auto reason = static_cast<plant::CommandArbiter::Reject>(r);
    rep.rejected[plant::CommandArbiter::name(reason)] = arbiter_.rejected(reason);
  }
  return rep;
}

}  // namespace hfc::sim
