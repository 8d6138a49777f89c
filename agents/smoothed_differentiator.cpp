#include "agents/smoothed_differentiator.hpp"

#include "common/saturation.hpp"

namespace hfc::agents {

Vec3 SmoothedDifferentiator::update(std::int64_t k, const Vec3& input) {
  bool store = true;
  if (k <= p_.delay_steps) {
    held_.setZero();  // Algorithm 1: t <= t_delay
  } else if (k >= next_refresh_) {
    // Algorithm 1, refresh: slope against the stored input over the elapsed time (kIntent),
    // or over t_diff with the previous call's input (kLiteral).
    const double elapsed = p_.mode == Mode::kIntent ? static_cast<double>(k - stored_step_) * p_.t_step
                                                    : static_cast<double>(p_.window_steps) * p_.t_step;
    held_ = (input - stored_input_) / elapsed;
    next_refresh_ = (k / p_.window_steps + 1) * p_.window_steps;
  } else {
    store = p_.mode == Mode::kLiteral;  // the printed algorithm overwrites zeta_in^- on every call
  }
  if (store) {
    stored_input_ = input;
    stored_step_ = k;
  }
  const Vec3 out = saturate(held_, p_.limit);
  saturated_ = (out - held_).cwiseAbs().maxCoeff() > 0.0;
  return out;
}

}  // namespace hfc::agents
