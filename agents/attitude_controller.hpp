#pragma once
// Low-level sliding-mode attitude loop of Fei, Sun & Shi, Section 3.3, for one UAV:
//
//   Eq (34)  delta_{x,a} = x_a - x_a^d
//            delta_hat_{v,a} = v_a - zeta_1          (zeta_1 estimates dx_a^d/dt)
//   Eq (36)  s_hat_a = delta_hat_{v,a} + lambda_a delta_{x,a}
//   Eq (37)  u_a = zeta_2 - w_hat_a - lambda_a delta_hat_{v,a} - k_a delta_{x,a} - c_a s_hat_a
//   Eq (42)  u_a^s: Eq (37) with w_hat_a weighted by f_bar(t) (Eq (40))
//   Eq (43)  tau = g_a^{-1} u_a
//
// Deviation from the paper (not in paper): the yaw component of delta_{x,a} is wrapped to (-pi, pi], so a
// yaw reference across +-pi is tracked the short way.  It changes nothing for small yaw errors.
#include <string>
#include <vector>

#include "common/eigen_types.hpp"

namespace hfc::agents {

class AttitudeController {
 public:
  struct Params {
    double lambda = 2.0;  ///< lambda_a [1/s], > 0
    double c = 4.0;       ///< c_a [1/s], > 0
    double k = 4.0;       ///< k_a [1/s^2], > 0
    std::vector<std::string> problems() const;
  };

  struct Input {
    Vec3 x_a = Vec3::Zero();       ///< measured [roll, pitch, yaw] [rad]
    Vec3 v_a = Vec3::Zero();       ///< measured Euler-angle rates [rad/s]
    Vec3 x_a_ref = Vec3::Zero();   ///< [phi^d, theta^d, psi^d] [rad]
    Vec3 zeta1 = Vec3::Zero();     ///< estimate of dx_a^d/dt [rad/s]
    Vec3 zeta2 = Vec3::Zero();     ///< estimate of d2x_a^d/dt2 [rad/s^2]
    Vec3 w_hat_a = Vec3::Zero();   ///< observer estimate, attitude part [rad/s^2]
    double intro = 1.0;            ///< f_bar(t), 1 for Eq (37)
    Vec3 g_a = Vec3::Ones();       ///< diagonal of g_{i,a} [1/(kg m)]
  };

  struct Output {
    Vec3 u_a = Vec3::Zero();          ///< commanded angular acceleration [rad/s^2]
    Vec3 tau = Vec3::Zero();          ///< Eq (43) [N]
    Vec3 delta_x = Vec3::Zero();      ///< Eq (34)
    Vec3 delta_v_hat = Vec3::Zero();  ///< Eq (34) with zeta_1
    Vec3 s_hat = Vec3::Zero();        ///< Eq (36)
  };

  explicit AttitudeController(const Params& params) : p_(params) {}
  Output compute(const Input& in) const;

 private:
  Params p_;
};

}  // namespace hfc::agents
