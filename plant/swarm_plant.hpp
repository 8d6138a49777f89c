#pragma once
// Every airframe of the swarm (Eq 1 per UAV) advanced together, one control step at a time, with
// each UAV's motor forces held over the step.  Pure: no clock, no I/O; the step index is the time.
#include <cstdint>
#include <span>
#include <vector>

#include "common/airframe_params.hpp"
#include "common/uav_state.hpp"
#include "plant/airframe.hpp"
#include "plant/disturbance.hpp"

namespace hfc::plant {

class SwarmPlant {
 public:
  struct Uav {
    int id = 1;                  ///< 1-based; seeds its disturbance (Section 4)
    AirframeParams airframe;     ///< Table 2
    UavState initial;            ///< its state at step 0
  };
  struct Params {
    double t_step = 1e-3;        ///< control period [s]; motor forces are held over it
    int substeps = 1;            ///< RK4 sub-steps per control step
    Disturbance::Params disturbance;
    std::vector<Uav> uavs;
  };

  explicit SwarmPlant(const Params& p);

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

  /// step() in two parts, for a caller that shares the airframes out over threads: integrate(b, e, f) for
  /// every share [b, e) of [0, size()), then commit().  Each airframe's step depends on its own state and
  /// forces only, so the shares are independent.  integrate returns false if a state of its share is not
  /// finite; the caller then does not commit, and the state stays at t_k.
  bool integrate(int begin, int end, std::span<const Vec4> motor_forces);
  void commit();

 private:
  std::vector<Airframe> airframes_;
  std::vector<UavState> states_;
  std::vector<UavState> next_;
  double t_step_;
  std::int64_t k_ = 0;
};

}  // namespace hfc::plant
