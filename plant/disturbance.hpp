#pragma once
// External disturbance w_bar_i(t) of Section 4 (Fei, Sun & Shi):
//   w_bar_{i,p} = [0.6 sin(0.3t + i pi/6), 0.8 sin(0.2t + i pi/5), 0.9 sin(0.2t + i pi/4)]^T
//   w_bar_{i,a} = [0.1 sin(0.5t - i pi/6), 0.08 sin(0.6t - i pi/5), 0.06 sin(0.4t - i pi/4)]^T
// i.e. per axis k: a_k sin(w_k t + i dphi_k), with the per-axis amplitude a_k (m/s^2 for the
// position axes, rad/s^2 for the attitude axes), rate w_k [rad/s] and phase step dphi_k [rad].
// UAV index i is the 1-based UAV id.
#include <cmath>

#include "common/eigen_types.hpp"

namespace hfc::plant {

class Disturbance {
 public:
  struct Params {
    Vec6 amplitude = (Vec6() << 0.6, 0.8, 0.9, 0.1, 0.08, 0.06).finished();
    Vec6 omega = (Vec6() << 0.3, 0.2, 0.2, 0.5, 0.6, 0.4).finished();
    Vec6 phase_step = (Vec6() << M_PI / 6, M_PI / 5, M_PI / 4, -M_PI / 6, -M_PI / 5, -M_PI / 4).finished();
  };

  /// w_bar at the three RK4 sample times of one step: t, t + h/2, t + h.
  struct StepSamples {
    Vec6 start, mid, end;
  };

  Disturbance() = default;
  Disturbance(const Params& params, int uav_id)
      : amplitude_(params.amplitude), omega_(params.omega), phase_(params.phase_step * static_cast<double>(uav_id)) {}

  /// w_bar_i(t), stacked [position axes; attitude axes].
  Vec6 at(double t) const {
    Vec6 w;
    for (int k = 0; k < 6; ++k) w(k) = amplitude_(k) * std::sin(omega_(k) * t + phase_(k));
    return w;
  }

  /// Precomputed angle-addition factors for one sub-step length h [s].
  struct Stepper {
    Vec6 sin_half = Vec6::Zero(), cos_half = Vec6::Ones();  ///< sin, cos(w h / 2)
    Vec6 sin_full = Vec6::Zero(), cos_full = Vec6::Ones();  ///< sin, cos(w h)
  };
  Stepper stepper(double h) const {
    Stepper s;
    for (int k = 0; k < 6; ++k) {
      s.sin_half(k) = std::sin(0.5 * omega_(k) * h);
      s.cos_half(k) = std::cos(0.5 * omega_(k) * h);
      s.sin_full(k) = std::sin(omega_(k) * h);
      s.cos_full(k) = std::cos(omega_(k) * h);
    }
    return s;
  }

  /// at(t), at(t + h/2) and at(t + h) from one sine and cosine per axis (angle addition), with the
  /// factors of stepper(h).  Equal to at() up to rounding.
  StepSamples over_step(double t, const Stepper& st) const {
    StepSamples s;
    for (int k = 0; k < 6; ++k) {
      const double a = omega_(k) * t + phase_(k);
      const double sa = std::sin(a), ca = std::cos(a);
      s.start(k) = amplitude_(k) * sa;
      s.mid(k) = amplitude_(k) * (sa * st.cos_half(k) + ca * st.sin_half(k));
      s.end(k) = amplitude_(k) * (sa * st.cos_full(k) + ca * st.sin_full(k));
    }
    return s;
  }

 private:
  Vec6 amplitude_ = Vec6::Zero();
  Vec6 omega_ = Vec6::Zero();
  Vec6 phase_ = Vec6::Zero();
};

}  // namespace hfc::plant
