#pragma once
// Motor split of Fei, Sun & Shi, Eq (2), and its inverse.
//
//   T     = u1 + u2 + u3 + u4          tau_1 = -u2 + u4
//   tau_2 = -u1 + u3                   tau_3 = -u1 + u2 - u3 + u4
//
// T and tau are in newtons (tau is a force difference; the roll and pitch moments are R tau_1 and
// R tau_2, and the yaw moment is v tau_3, as in Eq 1).  The inverse is exact:
//   u1 = ((T - tau_3)/2 - tau_2)/2    u3 = ((T - tau_3)/2 + tau_2)/2
//   u2 = ((T + tau_3)/2 - tau_1)/2    u4 = ((T + tau_3)/2 + tau_1)/2
#include "common/eigen_types.hpp"

namespace hfc {

struct Wrench {
  double thrust = 0.0;         ///< T [N]
  Vec3 tau = Vec3::Zero();     ///< [tau_1, tau_2, tau_3] [N]
};

/// Eq (2): motor forces u_{1..4} [N] -> (T, tau).
inline Wrench wrench_from_motors(const Vec4& u) {
  return {u.sum(), Vec3(-u(1) + u(3), -u(0) + u(2), -u(0) + u(1) - u(2) + u(3))};
}

/// Inverse of Eq (2): (T, tau) -> motor forces u_{1..4} [N].
inline Vec4 motors_from_wrench(double thrust, const Vec3& tau) {
  const double odd = 0.5 * (thrust - tau(2));   // u1 + u3
  const double even = 0.5 * (thrust + tau(2));  // u2 + u4
  return {0.5 * (odd - tau(1)), 0.5 * (even - tau(0)), 0.5 * (odd + tau(1)), 0.5 * (even + tau(0))};
}

}  // namespace hfc
