#pragma once
// What the plant applies to each airframe at each step: the agent's command, the last one held, or
// the failsafe (the same in the in-process and the DDS runner).
//
//   - A received command is validated first; a rejected one is counted by reason and never applied
//     (non-finite, unknown UAV, a step from the past or the future, a motor force beyond
//     +-max_motor_force, or sent by a writer that is not that UAV's agent).
//   - An injected command-link drop (FaultModel) is a decision: the DDS plant does not wait for it.
//   - Without a command for a step the last one is held (before the first: the hover split m g / 4).
//   - Once the last applied command is older than command_timeout [s], the failsafe (Failsafe): kHover
//     holds the altitude-level thrust m g with zero torque, kLevel levels and holds altitude (the
//     airframe's own stabiliser), kCutMotors sets every motor force to 0.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/eigen_types.hpp"
#include "common/fault_model.hpp"
#include "common/airframe_params.hpp"
#include "common/uav_state.hpp"

namespace hfc::plant {

enum class CommandMode { kFresh, kHeld, kFailsafe };

class CommandArbiter {
 public:
  using Reject = CommandReject;
  static constexpr int kRejectReasons = kCommandRejectReasons;
  static const char* name(Reject r) { return reject_name(r); }

  struct Params {
    double t_step = 1e-3;                  ///< control period [s]
    FaultsConfig faults;                   ///< command links, command_timeout, failsafe, max_motor_force
    std::vector<AirframeParams> airframes; ///< UAV i + 1's: its hover split and the kLevel failsafe
  };

  explicit CommandArbiter(const Params& p);

  /// Validates a command sample (uav_id 1-based) against the step the plant is at.
  Reject validate(int uav_id, std::int64_t step, const Vec4& motor_forces, std::int64_t current_step) const;
  /// Counts a rejection (the adapter may reject for reasons only it can see, e.g. kImpostor).
  void count_reject(Reject r) { ++rejected_[static_cast<size_t>(r)]; }

  /// Injected loss of UAV `index`'s (0-based) command for step k.
  bool command_dropped(int index, std::int64_t k) { return links_[static_cast<size_t>(index)].dropped(k); }

  struct Applied {
    Vec4 motor_forces = Vec4::Zero();
    CommandMode mode = CommandMode::kFresh;
  };
  /// The motor forces for UAV `index` over [t_k, t_{k+1}); `received` is null when no valid command came.
  /// `state` (the airframe at t_k) is what the kLevel failsafe stabilises; without it, kLevel hovers.
  Applied resolve(int index, std::int64_t k, const Vec4* received, const UavState* state = nullptr);

  struct UavCounts {
    LinkFaults::Counts injected;
    std::uint64_t held = 0, failsafe = 0;
  };
  UavCounts counts(int index) const;
  std::uint64_t rejected(Reject r) const { return rejected_[static_cast<size_t>(r)]; }

 private:
  FaultsConfig f_;
  double t_step_;
  std::int64_t timeout_steps_;
  std::vector<LinkFaults> links_;
  std::vector<Vec4> last_;
  std::vector<std::int64_t> last_step_;
  std::vector<Vec4> failsafe_;
  std::vector<AirframeParams> airframes_;
  std::vector<std::uint64_t> held_, failsafe_count_;
  std::uint64_t rejected_[kRejectReasons] = {};
  int n_;
};

}  // namespace hfc::plant
