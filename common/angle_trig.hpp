#pragma once
// Sines and cosines of the Euler angles [roll, pitch, yaw], computed once and shifted cheaply.
// shifted(delta) uses angle addition with a series for sin/cos(delta) when |delta| is small (RK4
// stages move the angles by h * rate, ~1e-4 rad), which is exact to rounding; larger shifts fall back
// to std::sin/std::cos.
#include <cmath>

#include "common/eigen_types.hpp"

namespace hfc {

struct AngleTrig {
  Vec3 c = Vec3::Ones();
  Vec3 s = Vec3::Zero();

  static AngleTrig of(const Vec3& angles) {
    AngleTrig t;
    for (int k = 0; k < 3; ++k) {
      t.s(k) = std::sin(angles(k));
      t.c(k) = std::cos(angles(k));
    }
    return t;
  }

  /// Trig of (angles + delta), from the trig of angles.
  AngleTrig shifted(const Vec3& delta) const {
    AngleTrig t;
    for (int k = 0; k < 3; ++k) {
      const double d = delta(k);
      double sd, cd;
      if (std::abs(d) < 1e-2) {
        // Series to d^7 and d^8: truncation below 1e-18 relative for |d| < 1e-2.
        const double d2 = d * d;
        sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
      } else {
        sd = std::sin(d);
        cd = std::cos(d);
      }
      t.s(k) = s(k) * cd + c(k) * sd;
      t.c(k) = c(k) * cd - s(k) * sd;
    }
    return t;
  }
};

}  // namespace hfc
