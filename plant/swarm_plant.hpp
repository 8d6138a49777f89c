#pragma once
// Every airframe of the swarm (Eq 1 per UAV) advanced together, one control step at a time, with
// each UAV's motor forces held over the step.  Pure: no clock, no I/O; the step index is the time.
#include <cstdint>
#include <span>
#include <vector>

#include "common/scenario.hpp"
#include "plant/airframe.hpp"

namespace hfc::plant {

class SwarmPlant {
 public:
  explicit SwarmPlant(const Scenario& scenario);

  int size() const { return static_cast<int>(airframes_.size()); }
  std::int64_t step_index() const { return k_; }
  double time() const { return static_cast<double>(k_) * t_step_; }
  const UavState& state(int i) const { return states_[static_cast<size_t>(i)]; }
  const Airframe& airframe(int i) const { return airframes_[static_cast<size_t>(i)]; }

  /// True uncertainty w_i(t_k) = f_i + w_bar_i of UAV i at the current step.
  Vec6 uncertainty(int i) const { return airframes_[static_cast<size_t>(i)].uncertainty(state(i), time()); }

  /// Integrates [t_k, t_{k+1}] with motor_forces[i] held for UAV i.  Returns false, leaving the state
  /// at t_k, if any resulting state is not finite.
  bool step(std::span<const Vec4> motor_forces);

 private:
  std::vector<Airframe> airframes_;
  std::vector<UavState> states_;
  std::vector<UavState> next_;
  double t_step_;
  std::int64_t k_ = 0;
};

}  // namespace hfc::plant
