#include "sim/swarm_simulation.hpp"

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

SwarmSimulation::SwarmSimulation(const Scenario& scenario) : scenario_(scenario), plant_(scenario) {
  for (int i = 0; i < scenario.size(); ++i)
    controllers_.emplace_back(scenario.controller_params(i), scenario.initial_state(i));
  errors_.resize(controllers_.size());
  commands_.resize(controllers_.size(), Vec4::Zero());
}

bool SwarmSimulation::step(std::span<monitor::UavRecord> records, std::string& failure) {
  const std::int64_t k = plant_.step_index();
  // 1. Virtual errors for step k.
  for (size_t i = 0; i < controllers_.size(); ++i) errors_[i] = controllers_[i].virtual_error();
  // 2. Each agent's step k.
  for (size_t i = 0; i < controllers_.size(); ++i) {
    neighbours_.clear();
    for (const InNeighbour& n : scenario_.graph->in_neighbours(static_cast<int>(i)))
      neighbours_.push_back({n.weight, errors_[static_cast<size_t>(n.index)]});
    const UavState& measured = plant_.state(static_cast<int>(i));
    const auto out = controllers_[i].step(k, measured, neighbours_);
    if (!out.valid) {
      failure = "UAV " + std::to_string(i + 1) + ": no valid command at step " + std::to_string(k) +
                " (t = " + std::to_string(plant_.time()) + " s): non-finite " +
                (out.fault == agents::UavController::Fault::kNonFiniteMeasurement ? "state" : "command");
      return false;
    }
    commands_[i] = out.motor_forces;
    monitor::UavRecord& r = records[i];
    r.state = measured;
    r.w_true = plant_.uncertainty(static_cast<int>(i));
    r.status = monitor::UavStatus::kFlying;
    fill_record(out, r);
  }
  // 3. Plant over [t_k, t_{k+1}].
  if (!plant_.step(commands_)) {
    failure = "plant state became non-finite after step " + std::to_string(k);
    return false;
  }
  return true;
}

}  // namespace hfc::sim
