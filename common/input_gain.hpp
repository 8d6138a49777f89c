#pragma once
// Known input gains of the position and attitude loops, Eqs (3) and (5) of Fei, Sun & Shi:
//   g_{i,p} = [cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi),
//              cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi),
//              cos(phi) cos(theta)]^T / m_i
//   g_{i,a} = diag(R_i/J_{i,x}, R_i/J_{i,y}, v_i/J_{i,z})
// so that Eq (6): dv_i/dt = u_i + w_i - g_bar, with u_i = [g_{i,p} T_i; g_{i,a} tau_i].
#include <cmath>

#include "common/airframe_params.hpp"
#include "common/angle_trig.hpp"
#include "common/eigen_types.hpp"

namespace hfc {

/// g_{i,p} [1/kg] from the trig of the angles [roll, pitch, yaw].
inline Vec3 position_input_gain(const AngleTrig& a, double mass) {
  const double cf = a.c(0), sf = a.s(0), ct = a.c(1), st = a.s(1), cp = a.c(2), sp = a.s(2);
  return Vec3(cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct) / mass;
}

/// g_{i,p}(angles) [1/kg]; angles = [roll, pitch, yaw] [rad].
inline Vec3 position_input_gain(const Vec3& angles, double mass) {
  return position_input_gain(AngleTrig::of(angles), mass);
}

/// Diagonal of g_{i,a}.
inline Vec3 attitude_input_gain(const AirframeParams& p) {
  return Vec3(p.arm_length / p.inertia(0), p.arm_length / p.inertia(1), p.yaw_coefficient / p.inertia(2));
}

/// u_i of Eq (6) and its time derivative while T and tau are held and the angles move at `rates`:
/// d/dt [g_p T] = (dg_p/d angles . rates) T; the attitude part is constant.
struct AppliedInput {
  Vec6 value = Vec6::Zero();
  Vec6 rate = Vec6::Zero();
};

inline AppliedInput applied_input_with_rate(const AirframeParams& p, const Vec3& angles, const Vec3& rates,
                                            double thrust, const Vec3& tau) {
  const double cf = std::cos(angles(0)), sf = std::sin(angles(0));
  const double ct = std::cos(angles(1)), st = std::sin(angles(1));
  const double cp = std::cos(angles(2)), sp = std::sin(angles(2));
  const double k = thrust / p.mass;
  AppliedInput u;
  u.value.head<3>() = k * Vec3(cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct);
  u.value.tail<3>() = attitude_input_gain(p).cwiseProduct(tau);
  const Vec3 d_roll(-sf * st * cp + cf * sp, -sf * st * sp - cf * cp, -sf * ct);
  const Vec3 d_pitch(cf * ct * cp, cf * ct * sp, -cf * st);
  const Vec3 d_yaw(-cf * st * sp + sf * cp, cf * st * cp + sf * sp, 0.0);
  u.rate.head<3>() = k * (d_roll * rates(0) + d_pitch * rates(1) + d_yaw * rates(2));
  return u;
}

/// u_i of Eq (6) for thrust T [N] and tau [N] at angles with the given trig: [g_p T; g_a tau].
inline Vec6 applied_input(const AirframeParams& p, const AngleTrig& a, double thrust, const Vec3& tau) {
  Vec6 u;
  u.head<3>() = position_input_gain(a, p.mass) * thrust;
  u.tail<3>() = attitude_input_gain(p).cwiseProduct(tau);
  return u;
}

inline Vec6 applied_input(const AirframeParams& p, const Vec3& angles, double thrust, const Vec3& tau) {
  return applied_input(p, AngleTrig::of(angles), thrust, tau);
}

}  // namespace hfc
