#include "agents/uav_agent.hpp"

#include <cmath>

namespace hfc::agents {

namespace {
LinkFaults state_link(const FaultsConfig& f, int id, double t_step) {
  const auto it = f.state_links.find(id);
  return it == f.state_links.end() ? LinkFaults() : LinkFaults(it->second, f.seed, state_stream(id), t_step);
}
}  // namespace

UavAgent::UavAgent(const Params& p, const UavState& initial, std::int64_t start_step)
    : id_(p.controller.uav_id),
      controller_(p.controller, initial, start_step),
      filter_(id_, p.in_neighbours, p.faults, p.controller.t_step),
      state_link_(state_link(p.faults, id_, p.controller.t_step)),
      resync_steps_(static_cast<std::int64_t>(std::floor(p.faults.resync_after / p.controller.t_step + 1e-9))) {}

UavController::Output UavAgent::step(std::int64_t k, const UavState* measured, bool previous_applied) {
  if (!previous_applied) {
    ++command_gap_;
    ++unapplied_steps_;
  }
  UavState state;
  if (measured == nullptr) {
    state = controller_.predicted_state();
  } else {
    state = *measured;
    const bool gap_over = state_gap_ >= resync_steps_ || (previous_applied && command_gap_ >= resync_steps_);
    if (gap_over && measured->x.allFinite() && measured->v.allFinite()) {
      controller_ = UavController(controller_.params(), *measured, k);
      ++resyncs_;
      state_gap_ = 0;
      command_gap_ = 0;
    }
  }
  UavController::Output out = controller_.step(k, state, filter_.inputs(k));
  if (out.valid) {
    if (measured == nullptr) {
      ++state_gap_;
      ++predicted_steps_;
    } else {
      state_gap_ = 0;
    }
    if (previous_applied && measured != nullptr) command_gap_ = 0;  // a lost state sample says nothing
  }
  return out;
}

}  // namespace hfc::agents
