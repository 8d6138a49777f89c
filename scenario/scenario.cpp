#include "scenario/scenario.hpp"

#include <cmath>

namespace hfc {

std::int64_t Scenario::total_steps() const { return static_cast<std::int64_t>(std::llround(duration / t_step)); }

agents::UavController::Params Scenario::controller_params(int index) const {
  const UavConfig& u = uavs.at(static_cast<size_t>(index));
  agents::UavController::Params p;
  p.uav_id = u.id;
  p.t_step = t_step;
  p.variant = variant;
  p.pinning = graph->pinning()(index);
  p.airframe = u.airframe;
  p.reference = reference;
  p.reference.offset = u.formation_offset;
  p.virtual_agent = virtual_agent;
  p.observer = observer;
  p.position = position;
  p.attitude = attitude;
  p.guidance = guidance;
  p.differentiator = differentiator;
  p.differentiator.tsc_window_steps = t_diff_steps;
  p.introduction = introduction;
  p.max_motor_force = faults.max_motor_force;
  return p;
}

agents::UavAgent::Params Scenario::agent_params(int index) const {
  return {controller_params(index), graph->in_neighbours(index), faults};
}

plant::SwarmPlant::Params Scenario::plant_params() const {
  plant::SwarmPlant::Params p;
  p.t_step = t_step;
  p.substeps = plant_substeps;
  p.disturbance = disturbance;
  for (int i = 0; i < size(); ++i) p.uavs.push_back({uavs[static_cast<size_t>(i)].id, uavs[static_cast<size_t>(i)].airframe, initial_state(i)});
  return p;
}

plant::CommandArbiter::Params Scenario::arbiter_params() const {
  plant::CommandArbiter::Params p;
  p.t_step = t_step;
  p.faults = faults;
  for (const UavConfig& u : uavs) p.airframes.push_back(u.airframe);
  return p;
}

const char* variant_name(agents::Variant v) { return v == agents::Variant::kTsc ? "tsc" : "toc"; }

UavState Scenario::initial_state(int index) const {
  UavState s;
  s.x.head<3>() = uavs.at(static_cast<size_t>(index)).initial_position;
  return s;
}

}  // namespace hfc
