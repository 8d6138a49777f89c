#include "plant/command_arbiter.hpp"

#include <cmath>

namespace hfc::plant {

const char* CommandArbiter::name(Reject r) {
  switch (r) {
    case Reject::kNone: return "none";
    case Reject::kNonFinite: return "non_finite";
    case Reject::kUnknownUav: return "unknown_uav";
    case Reject::kPastStep: return "past_step";
    case Reject::kFutureStep: return "future_step";
    case Reject::kForceLimit: return "force_limit";
    case Reject::kImpostor: return "impostor";
  }
  return "?";
}

CommandArbiter::CommandArbiter(const Scenario& s)
    : f_(s.faults),
      t_step_(s.t_step),
      timeout_steps_(static_cast<std::int64_t>(std::floor(s.faults.command_timeout / s.t_step + 1e-9))),
      n_(s.size()) {
  for (int i = 0; i < n_; ++i) {
    const int id = i + 1;
    auto it = f_.command_links.find(id);
    links_.push_back(it == f_.command_links.end() ? LinkFaults()
                                                  : LinkFaults(it->second, f_.seed, command_stream(id), s.t_step));
    const auto& a = s.uavs[static_cast<size_t>(i)].airframe;
    const Vec4 hover = Vec4::Constant(a.mass * a.gravity / 4.0);
    last_.push_back(hover);  // before any command: hold the hover split
    last_step_.push_back(0);
    failsafe_.push_back(f_.failsafe == Failsafe::kHover ? hover : Vec4::Zero());
  }
  held_.assign(static_cast<size_t>(n_), 0);
  failsafe_count_.assign(static_cast<size_t>(n_), 0);
}

CommandArbiter::Reject CommandArbiter::validate(int uav_id, std::int64_t step, const Vec4& u,
                                                std::int64_t current_step) const {
  if (uav_id < 1 || uav_id > n_) return Reject::kUnknownUav;
  if (!u.allFinite()) return Reject::kNonFinite;
  if (step < current_step) return Reject::kPastStep;
  if (step > current_step) return Reject::kFutureStep;  // no state for it has been sent yet
  if (u.cwiseAbs().maxCoeff() > f_.max_motor_force) return Reject::kForceLimit;
  return Reject::kNone;
}

CommandArbiter::Applied CommandArbiter::resolve(int index, std::int64_t k, const Vec4* received) {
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
    a.motor_forces = failsafe_[i];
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
