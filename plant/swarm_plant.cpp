#include "plant/swarm_plant.hpp"

namespace hfc::plant {

SwarmPlant::SwarmPlant(const Scenario& scenario)
    : t_step_(scenario.t_step) {
  for (int i = 0; i < scenario.size(); ++i) {
    const UavConfig& u = scenario.uavs[static_cast<size_t>(i)];
    airframes_.emplace_back(u.airframe, Disturbance(scenario.disturbance, u.id), scenario.t_step, scenario.plant_substeps);
    states_.push_back(scenario.initial_state(i));
  }
  next_ = states_;
}

bool SwarmPlant::step(std::span<const Vec4> motor_forces) {
  const double t = time();
  for (size_t i = 0; i < airframes_.size(); ++i) {
    next_[i] = airframes_[i].step(states_[i], motor_forces[i], t);
    if (!next_[i].all_finite()) return false;
  }
  states_.swap(next_);
  ++k_;
  return true;
}

}  // namespace hfc::plant
