#include "plant/command_arbiter.hpp"

#include <algorithm>
#include <cmath>

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"

namespace hfc::plant {

CommandArbiter::CommandArbiter(const Params& p)
    : f_(p.faults),
      t_step_(p.t_step),
      timeout_steps_(static_cast<std::int64_t>(std::floor(p.faults.command_timeout / p.t_step + 1e-9))),
      n_(static_cast<int>(p.airframes.size())) {
  for (int i = 0; i < n_; ++i) {
    const int id = i + 1;
    auto it = f_.command_links.find(id);
    links_.push_back(it == f_.command_links.end() ? LinkFaults()
                                                  : LinkFaults(it->second, f_.seed, command_stream(id), p.t_step));
    const AirframeParams& a = p.airframes[static_cast<size_t>(i)];
    const Vec4 hover = Vec4::Constant(a.mass * a.gravity / 4.0);
    last_.push_back(hover);  // before any command: hold the hover split
    last_step_.push_back(0);
    failsafe_.push_back(f_.failsafe == Failsafe::kCutMotors ? Vec4::Zero() : hover);
    airframes_.push_back(a);
  }
  held_.assign(static_cast<size_t>(n_), 0);
  failsafe_count_.assign(static_cast<size_t>(n_), 0);
}

CommandArbiter::Reject CommandArbiter::validate(int uav_id, std::int64_t step, const Vec4& u,
                                                std::int64_t current_step) const {
  // What a sample says is checked before when it was sent: a broken command is broken whenever it lands.
  if (uav_id < 1 || uav_id > n_) return Reject::kUnknownUav;
  if (!u.allFinite()) return Reject::kNonFinite;
  if (u.cwiseAbs().maxCoeff() > f_.max_motor_force) return Reject::kForceLimit;
  if (step < current_step) return Reject::kPastStep;
  if (step > current_step) return Reject::kFutureStep;  // no state for it has been sent yet
  return Reject::kNone;
}

namespace {
// kLevel: the airframe's own stabiliser.  It brakes the horizontal velocity (desired acceleration
// -k_h v, at most 0.2 g, through a small tilt: with yaw near 0, Eq (1) gives a_x = g theta, a_y = -g phi),
// holds attitude with a PD loop on the Euler angles (yaw to 0) and holds altitude.
Vec4 level_failsafe(const AirframeParams& a, const UavState& x, double max_force) {
  constexpr double kOmega = 4.0;      // [rad/s] attitude loop bandwidth, critically damped
  constexpr double kVertical = 1.0;   // [1/s] vertical velocity damping
  constexpr double kHorizontal = 1.0; // [1/s] horizontal velocity damping
  const Vec3 angles = x.angles(), rates = x.rates(), v = x.velocity();
  const double a_max = 0.2 * a.gravity;
  const double ax = std::clamp(-kHorizontal * v(0), -a_max, a_max), ay = std::clamp(-kHorizontal * v(1), -a_max, a_max);
  const Vec3 target(-ay / a.gravity, ax / a.gravity, 0.0);
  const Vec3 g_a = attitude_input_gain(a);  // angular acceleration per unit torque input (Eq 1)
  Vec3 tau;
  for (int j = 0; j < 3; ++j)
    tau(j) = -(kOmega * kOmega * (angles(j) - target(j)) + 2.0 * kOmega * rates(j)) / g_a(j);
  const double tilt = std::max(0.5, std::cos(angles(0)) * std::cos(angles(1)));
  const double thrust = a.mass * (a.gravity - kVertical * v(2)) / tilt;
  return motors_from_wrench(std::max(0.0, thrust), tau).cwiseMax(-max_force).cwiseMin(max_force);
}
}  // namespace

CommandArbiter::Applied CommandArbiter::resolve(int index, std::int64_t k, const Vec4* received,
                                                const UavState* state) {
  const auto i = static_cast<size_t>(index);
  Applied a;
  if (received) {
    last_[i] = *received;
    last_step_[i] = k;
    a.motor_forces = *received;
    a.mode = CommandMode::kFresh;
  } else if (k - last_step_[i] <= timeout_steps_) {
    a.motor_forces = last_[i];
    a.mode = CommandMode::kHeld;
    ++held_[i];
  } else {
    a.motor_forces = f_.failsafe == Failsafe::kLevel && state ? level_failsafe(airframes_[i], *state, f_.max_motor_force)
                                                             : failsafe_[i];
    a.mode = CommandMode::kFailsafe;
    ++failsafe_count_[i];
  }
  return a;
}

CommandArbiter::UavCounts CommandArbiter::counts(int index) const {
  const auto i = static_cast<size_t>(index);
  return {links_[i].counts(), held_[i], failsafe_count_[i]};
}

}  // namespace hfc::plant
