#pragma once
// Saturated and smoothed differentiator, Algorithm 1 of Fei, Sun & Shi, D(t_delay, t_diff, zeta_in, t, zeta_M),
// and the backward differences of Eqs (32)-(33), which are the same algorithm with t_diff = t_step:
//
//   if t <= t_delay:                 zeta_out = 0
//   else if t >= l t_diff (refresh): zeta_out = (zeta_in - zeta_in^-) / (elapsed time), l <- l + 1
//   else:                            zeta_out = previous zeta_out (held)
//   return S(zeta_out, zeta_M)                                                   (S: Eq (11))
//
// Time is the integer control step k (t = k t_step); every test is on integers, never on floating-point
// times.  Steps are counted from the differentiator's start (k = 0 at start-up or restart).
//
// Deviations from the paper:
//  - Mode::kIntent (default): zeta_in^- is the input stored at the previous refresh, and the difference is
//    divided by the time elapsed since then.  Algorithm 1 as printed runs zeta_in^- = zeta_in^+ on every
//    call, so its output is one step's difference divided by t_diff: a tenth of the derivative for
//    t_diff = 10 t_step.  The closed loop then diverges.  Mode::kLiteral keeps that reading, documented
//    as unstable.  Both modes coincide when t_diff = t_step (Eqs (32)-(33)).
//  - During the delay the input is stored on every call (as the printed algorithm does), so the first
//    refresh after the delay is a one-step difference.
//  - The refresh counter l jumps to the next window boundary after the current step instead of adding 1,
//    which is the same whenever t_delay < t_diff (always, in the paper) and avoids a burst of
//    one-step refreshes when t_delay is longer than t_diff.
#include <cstdint>

#include "common/eigen_types.hpp"

namespace hfc::agents {

class SmoothedDifferentiator {
 public:
  enum class Mode { kIntent, kLiteral };

  struct Params {
    std::int64_t delay_steps = 1;   ///< t_delay / t_step, >= 0
    std::int64_t window_steps = 10; ///< t_diff / t_step, >= 1
    double limit = 0.2;             ///< zeta_M (per element) [input unit per second], > 0
    double t_step = 1e-3;           ///< [s], > 0
    Mode mode = Mode::kIntent;
  };

  explicit SmoothedDifferentiator(const Params& params) : p_(params) {}

  /// Output at step k (k = 0, 1, 2, ... consecutively).
  Vec3 update(std::int64_t k, const Vec3& input);

  /// True when the last output was clipped by zeta_M on some element.
  bool saturated() const { return saturated_; }

 private:
  Params p_;
  std::int64_t next_refresh_ = 0;  ///< l t_diff, in steps
  Vec3 stored_input_ = Vec3::Zero();
  std::int64_t stored_step_ = 0;
  Vec3 held_ = Vec3::Zero();
  bool saturated_ = false;
};

}  // namespace hfc::agents
