#include "sim/swarm_simulation.hpp"

#include <algorithm>


namespace hfc::sim {

monitor::ControllerSide controller_side(const agents::UavController::Output& out) {
  const auto& d = out.diag;
  monitor::ControllerSide c;
  c.reference = d.reference;
  c.thrust = out.thrust;
  c.tau = out.tau;
  c.motor_forces = out.motor_forces;
  c.w_hat = d.w_hat;
  c.x_tilde = d.x_tilde;
  c.s_tilde = d.s_tilde;
  c.delta_x_bar = d.virtual_error.delta_x_bar;
  c.s_bar = d.s_bar;
  c.delta_x_a = d.delta_x_a;
  c.delta_x_p = d.delta_x_p;
  c.s_a = d.s_a_hat;
  c.s_p = d.s_p;
  return c;
}

monitor::UavStatus status_of(plant::CommandMode m) {
  switch (m) {
    case plant::CommandMode::kFresh: return monitor::UavStatus::kFlying;
    case plant::CommandMode::kHeld: return monitor::UavStatus::kHeld;
    case plant::CommandMode::kFailsafe: return monitor::UavStatus::kFailsafe;
  }
  return monitor::UavStatus::kFlying;
}

SwarmSimulation::SwarmSimulation(const Scenario& scenario, int threads)
    : scenario_(scenario), plant_(scenario.plant_params()), arbiter_(scenario.arbiter_params()), pool_(threads) {
  for (const auto& [edge, spec] : scenario.faults.edges)
    history_depth_ = std::max(history_depth_, spec.delay_steps + 1);
  for (int i = 0; i < scenario.size(); ++i) agents_.emplace_back(scenario.agent_params(i), scenario.initial_state(i));
  history_.resize(agents_.size());
  applied_.resize(agents_.size(), Vec4::Zero());
  fresh_.resize(agents_.size(), 1);
  outputs_.resize(agents_.size());
  w_true_.resize(agents_.size());
  finite_.resize(static_cast<size_t>(pool_.chunks(scenario.size())), 1);
}

bool SwarmSimulation::step(std::span<monitor::UavRecord> records, std::string& failure) {
  const std::int64_t k = plant_.step_index();
  // 1. Virtual errors for step k, kept for the delays of the edges.
  for (size_t i = 0; i < agents_.size(); ++i) {
    history_[i].push_back(agents_[i].virtual_error());
    if (static_cast<std::int64_t>(history_[i].size()) > history_depth_) history_[i].pop_front();
  }
  // 2. Each agent's step k, on the pool: each reads the plant's states and the errors of step 1, and
  //    writes only its own agent and output.
  const int n = size();
  pool_.run(n, [&](int, int begin, int end) {
    for (auto i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
      agents::NeighbourFilter& f = agents_[i].neighbours();
      for (size_t j = 0; j < f.size(); ++j) {
        const auto w = f.want(j, k);
        if (w.step < 0 || w.dropped) continue;
        const auto& h = history_[static_cast<size_t>(f.neighbour_id(j) - 1)];
        const std::int64_t back = k - w.step;  // 0 = this step
        f.deliver(j, w.step, h[h.size() - 1 - static_cast<size_t>(back)]);
      }
      const UavState& measured = plant_.state(static_cast<int>(i));
      // A lost state sample also loses its word on whether the last command was applied.
      const bool state_lost = agents_[i].state_dropped(k);
      outputs_[i] = agents_[i].step(k, state_lost ? nullptr : &measured, state_lost || fresh_[i] != 0);
      w_true_[i] = plant_.uncertainty(static_cast<int>(i));
    }
  });
  for (size_t i = 0; i < agents_.size(); ++i) {
    const agents::UavController::Output& out = outputs_[i];
    if (!out.valid) {
      failure = "UAV " + std::to_string(i + 1) + ": no valid command at step " + std::to_string(k) +
                " (t = " + std::to_string(plant_.time()) + " s): non-finite " +
                (out.fault == agents::UavController::Fault::kNonFiniteMeasurement ? "state" : "command");
      return false;
    }
    monitor::PlantSide p;
    p.state = plant_.state(static_cast<int>(i));
    p.w_true = w_true_[i];
    // 3. What the plant applies: a validated, delivered command, else held or failsafe.
    const bool delivered = !arbiter_.command_dropped(static_cast<int>(i), k);
    const auto verdict = arbiter_.validate(static_cast<int>(i) + 1, k, out.motor_forces, k);
    if (delivered && verdict != plant::CommandArbiter::Reject::kNone) arbiter_.count_reject(verdict);
    const bool usable = delivered && verdict == plant::CommandArbiter::Reject::kNone;
    const auto applied = arbiter_.resolve(static_cast<int>(i), k, usable ? &out.motor_forces : nullptr, &p.state);
    applied_[i] = applied.motor_forces;
    fresh_[i] = applied.mode == plant::CommandMode::kFresh;
    p.applied = applied.motor_forces;
    p.status = status_of(applied.mode);
    const monitor::ControllerSide c = controller_side(out);
    monitor::build_record(p, &c, records[i]);
  }
  // 4. The airframes, on the pool; committed only if every chunk's states are finite.
  pool_.run(n, [&](int chunk, int begin, int end) {
    finite_[static_cast<size_t>(chunk)] = plant_.integrate(begin, end, applied_);
  });
  if (std::find(finite_.begin(), finite_.end(), 0) != finite_.end()) {
    failure = "plant state became non-finite after step " + std::to_string(k);
    return false;
  }
  plant_.commit();
  return true;
}

monitor::FaultReport SwarmSimulation::fault_report() const {
  monitor::FaultReport rep = monitor::FaultReport::for_graph(scenario_.faults.seed, *scenario_.graph);
  for (size_t i = 0; i < agents_.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const agents::NeighbourFilter& f = agents_[i].neighbours();
    std::vector<std::pair<int, monitor::FaultReport::Edge>> in_edges;
    for (size_t j = 0; j < f.size(); ++j) {
      const auto c = f.counts(j);
      in_edges.push_back({f.neighbour_id(j), {{c.injected.dropped_iid, c.injected.dropped_burst, c.injected.dropped_blackout},
                                              c.stale_steps}});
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
    rep.add_agent(id, in_edges, {{s.dropped_iid, s.dropped_burst, s.dropped_blackout}, a.predicted_steps, a.resyncs});
  }
  std::uint64_t rejected[kCommandRejectReasons] = {};
  for (int r = 0; r < kCommandRejectReasons; ++r) rejected[r] = arbiter_.rejected(static_cast<CommandReject>(r));
  rep.set_rejected(rejected);
  return rep;
}

}  // namespace hfc::sim
