#pragma once
// Airframe dynamics of Fei, Sun & Shi, Eq (1), for one UAV, in the world frame (z up):
//
//   p_ddot   = -K/m p_dot + g_{i,p}(phi, theta, psi) T - [0, 0, g] + w_bar_p(t)
//   phi_ddot   = -K/Jx phi_dot   + (Jy - Jz)/Jx theta_dot psi_dot + R/Jx tau_1 + w_bar_phi(t)
//   theta_ddot = -K/Jy theta_dot + (Jz - Jx)/Jy phi_dot psi_dot   + R/Jy tau_2 + w_bar_theta(t)
//   psi_ddot   = -K/Jz psi_dot   + (Jx - Jy)/Jz phi_dot theta_dot + v/Jz  tau_3 + w_bar_psi(t)
//
// with (T, tau) from the motor forces by Eq (2).  The true uncertainty of Eq (6) is
// w_i = f_i(v_i) + w_bar_i(t), with f_i the drag and gyroscopic terms; diagnostics compare the
// observer's estimate against it.
//
// Integration: classical RK4 with the motor forces held over the control step (zero-order hold),
// split into `substeps` equal sub-steps.  Angles are Euler angles and their rates are the
// Euler-angle rates, exactly as Eq (1) writes them.
#include "common/airframe_params.hpp"
#include "common/angle_trig.hpp"
#include "common/eigen_types.hpp"
#include "common/uav_state.hpp"
#include "plant/disturbance.hpp"

namespace hfc::plant {

class Airframe {
 public:
  /// dt [s] is the control step, split into substeps >= 1 RK4 steps.
  Airframe(const AirframeParams& params, const Disturbance& disturbance, double dt, int substeps);

  const AirframeParams& params() const { return p_; }
  const Disturbance& disturbance() const { return disturbance_; }

  /// f_i of Eqs (3) and (5): drag and gyroscopic terms.
  Vec6 drift(const Vec6& v) const;

  /// w_i = f_i + w_bar_i(t), the uncertainty of Eq (6).
  Vec6 uncertainty(const UavState& s, double t) const { return drift(s.v) + disturbance_.at(t); }

  /// Eq (1): dv/dt for motor forces u [N] at time t [s].
  Vec6 acceleration(const UavState& s, const Vec4& motor_forces, double t) const;

  /// RK4 over [t, t + dt] with the motor forces held.
  UavState step(const UavState& s, const Vec4& motor_forces, double t) const;

 private:
  Vec6 acceleration(const UavState& s, const AngleTrig& trig, double thrust, const Vec3& tau,
                    const Vec6& w_bar) const;

  AirframeParams p_;
  Disturbance disturbance_;
  double dt_;
  int substeps_;
  Disturbance::Stepper stepper_;
};

}  // namespace hfc::plant
