#pragma once
// Known input gains of the position and attitude loops, Eqs (3) and (5) of Fei, Sun & Shi:
//   g_{i,p} = [cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi),
//              cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi),
//              cos(phi) cos(theta)]^T / m_i
//   g_{i,a} = diag(R_i/J_{i,x}, R_i/J_{i,y}, v_i/J_{i,z})
// so that Eq (6): dv_i/dt = u_i + w_i - g_bar, with u_i = [g_{i,p} T_i; g_{i,a} tau_i].
#include <cmath>

#include "common/airframe_params.hpp"
#include "common/eigen_types.hpp"

namespace hfc {

/// g_{i,p}(angles) [1/kg]; angles = [roll, pitch, yaw] [rad].
inline Vec3 position_input_gain(const Vec3& angles, double mass) {
  const double cf = std::cos(angles(0)), sf = std::sin(angles(0));
  const double ct = std::cos(angles(1)), st = std::sin(angles(1));
  const double cp = std::cos(angles(2)), sp = std::sin(angles(2));
  return Vec3(cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct) / mass;
}

/// Diagonal of g_{i,a}.
inline Vec3 attitude_input_gain(const AirframeParams& p) {
  return Vec3(p.arm_length / p.inertia(0), p.arm_length / p.inertia(1), p.yaw_coefficient / p.inertia(2));
}

/// u_i of Eq (6) for thrust T [N] and tau [N] at the given angles: [g_p T; g_a tau].
inline Vec6 applied_input(const AirframeParams& p, const Vec3& angles, double thrust, const Vec3& tau) {
  Vec6 u;
  u.head<3>() = position_input_gain(angles, p.mass) * thrust;
  u.tail<3>() = attitude_input_gain(p).cwiseProduct(tau);
  return u;
}

}  // namespace hfc
