#include "monitor/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfc::monitor {

RunSummary::RunSummary(const Params& params, int n_uavs)
    : p_(params),
      window_start_(std::max<std::int64_t>(0, params.total_steps - std::llround(params.bound_window / params.t_step))),
      early_end_(std::llround(params.early_window / params.t_step)),
      prev_thrust_(static_cast<size_t>(n_uavs), 0.0),
      prev_tau_(static_cast<size_t>(n_uavs), Vec3::Zero()) {
  r_.motor_force_min = std::numeric_limits<double>::infinity();
  r_.motor_force_max = -std::numeric_limits<double>::infinity();
}

void RunSummary::add(std::int64_t k, std::span<const UavRecord> uavs, const StackedNorms& norms) {
  constexpr double kRadToDeg = 180.0 / M_PI;
  const bool in_window = k >= window_start_;
  const auto v = norms.values();
  if (in_window)
    for (int j = 0; j < StackedNorms::kCount; ++j)
      r_.bounds[static_cast<size_t>(j)] = std::max(r_.bounds[static_cast<size_t>(j)], v[static_cast<size_t>(j)]);

  if (norms.formation_error >= 0.1) last_above_0_1_ = k;
  if (norms.formation_error >= 0.01) last_above_0_01_ = k;

  for (size_t i = 0; i < uavs.size(); ++i) {
    const UavRecord& u = uavs[i];
    r_.max_roll_deg = std::max(r_.max_roll_deg, std::abs(u.state.x(3)) * kRadToDeg);
    r_.max_pitch_deg = std::max(r_.max_pitch_deg, std::abs(u.state.x(4)) * kRadToDeg);
    r_.motor_force_min = std::min(r_.motor_force_min, u.motor_forces.minCoeff());
    r_.motor_force_max = std::max(r_.motor_force_max, u.motor_forces.maxCoeff());
    r_.status_steps[static_cast<size_t>(u.status)] += 1;
    if (!first_ && k == last_step_ + 1) {
      const double d_thrust = std::abs(u.thrust - prev_thrust_[i]);
      const double d_tau = (u.tau - prev_tau_[i]).cwiseAbs().sum();
      if (k <= early_end_) {  // pair (k-1, k) lies in [0, early_window]
        r_.tv_thrust_early += d_thrust;
        r_.tv_tau_early += d_tau;
      }
      if (k - 1 >= window_start_) {
        r_.tv_thrust_last_window += d_thrust;
        r_.tv_tau_last_window += d_tau;
      }
    }
    prev_thrust_[i] = u.thrust;
    prev_tau_[i] = u.tau;
  }
  first_ = false;
  last_step_ = k;
  r_.steps += 1;
  r_.missing_steps = k + 1 - r_.steps;
}

RunSummary::Result RunSummary::result() const {
  Result r = r_;
  auto settle = [&](const std::optional<std::int64_t>& last_above) -> std::optional<double> {
    if (last_step_ < 0) return std::nullopt;
    if (!last_above) return 0.0;
    if (*last_above >= last_step_) return std::nullopt;
    return static_cast<double>(*last_above + 1) * p_.t_step;
  };
  r.settle_time_0_1 = settle(last_above_0_1_);
  r.settle_time_0_01 = settle(last_above_0_01_);
  if (last_step_ < 0) r.motor_force_min = r.motor_force_max = 0.0;
  return r;
}

}  // namespace hfc::monitor
