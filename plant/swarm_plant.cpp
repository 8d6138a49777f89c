#include "plant/swarm_plant.hpp"

namespace hfc::plant {

SwarmPlant::SwarmPlant(const Params& p)
    : t_step_(p.t_step) {
  for (const Uav& u : p.uavs) {
    airframes_.emplace_back(u.airframe, Disturbance(p.disturbance, u.id), p.t_step, p.substeps);
    states_.push_back(u.initial);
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
