#pragma once
// What the monitor knows about one UAV at one control step, whichever runner produced it: the plant's
// state and truth, the agent's command and diagnostics.  The in-process runner fills it from the
// core's structs; the DDS monitor fills it from samples.  Frames and units as in common/uav_state.hpp.
#include <cstdint>

#include "common/eigen_types.hpp"
#include "common/uav_state.hpp"

namespace hfc::monitor {

/// How the plant drove the UAV during the step.
enum class UavStatus : std::uint8_t {
  kFlying = 0,    ///< the agent's command for this step was applied
  kHeld = 1,      ///< the last command was held (late or missing)
  kFailsafe = 2,  ///< failsafe after the command timeout
};

struct UavRecord {
  UavState state;                     ///< measured at t_k
  Vec3 reference = Vec3::Zero();      ///< x^d_{i,p}(t_k) [m]
  double thrust = 0.0;                ///< T applied over [t_k, t_{k+1}) [N]
  Vec3 tau = Vec3::Zero();            ///< [N]
  Vec4 motor_forces = Vec4::Zero();   ///< [N]
  Vec6 w_hat = Vec6::Zero();          ///< observer estimate (Eq 22)
  Vec6 w_true = Vec6::Zero();         ///< plant's w_i = f_i + w_bar_i
  Vec6 x_tilde = Vec6::Zero();
  Vec6 s_tilde = Vec6::Zero();
  Vec3 delta_x_bar = Vec3::Zero();
  Vec3 s_bar = Vec3::Zero();
  Vec3 delta_x_a = Vec3::Zero();
  Vec3 delta_x_p = Vec3::Zero();
  Vec3 s_a = Vec3::Zero();            ///< s_hat_a, the one the controller uses (Eq 36)
  Vec3 s_p = Vec3::Zero();
  UavStatus status = UavStatus::kFlying;
};

}  // namespace hfc::monitor
