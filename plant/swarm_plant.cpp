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
  if (!integrate(0, size(), motor_forces)) return false;
  commit();
  return true;
}

bool SwarmPlant::integrate(int begin, int end, std::span<const Vec4> motor_forces) {
  const double t = time();
  for (auto i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
    next_[i] = airframes_[i].step(states_[i], motor_forces[i], t);
    if (!next_[i].all_finite()) return false;
  }
  return true;
}

void SwarmPlant::commit() {
  states_.swap(next_);
  ++k_;
}

}  // namespace hfc::plant
