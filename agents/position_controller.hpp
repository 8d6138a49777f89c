#pragma once
// Low-level sliding-mode position loop of Fei, Sun & Shi, Section 3.3, for one UAV
// (world frame, z up):
//
//   Eq (25)  delta_{x,p} = x_p - x_bar,   delta_{v,p} = v_p - v_bar
//   Eq (28)  s_p = delta_{v,p} + lambda_p delta_{x,p}
//   Eq (29)  u_p = u_bar - w_hat_p - lambda_p delta_{v,p} - k_p delta_{x,p} - c_p s_p + g_bar_p
//   Eq (41)  u_p^s: Eq (29) with w_hat_p weighted by the introduction function f_bar(t) (Eq (40))
//
// The caller passes f_bar = 1 for Eq (29) (TOC) and f_bar(t) for Eq (41) (TSC).
#include <string>
#include <vector>

#include "common/eigen_types.hpp"

namespace hfc::agents {

class PositionController {
 public:
  struct Params {
    double lambda = 2.0;  ///< lambda_p [1/s], > 0
    double c = 2.0;       ///< c_p [1/s], > 0
    double k = 2.0;       ///< k_p [1/s^2], > 0
    std::vector<std::string> problems() const;
  };

  struct Input {
    Vec3 x_p = Vec3::Zero();     ///< measured position [m]
    Vec3 v_p = Vec3::Zero();     ///< measured velocity [m/s]
    Vec3 x_bar = Vec3::Zero();   ///< virtual agent position [m]
    Vec3 v_bar = Vec3::Zero();   ///< virtual agent velocity [m/s]
    Vec3 u_bar = Vec3::Zero();   ///< virtual agent acceleration [m/s^2]
    Vec3 w_hat_p = Vec3::Zero(); ///< observer estimate, position part [m/s^2]
    double intro = 1.0;          ///< f_bar(t) of Eq (40), 1 for Eq (29)
    double gravity = 9.81;       ///< g [m/s^2]
  };

  struct Output {
    Vec3 u_p = Vec3::Zero();      ///< commanded acceleration [m/s^2]
    Vec3 delta_x = Vec3::Zero();  ///< Eq (25)
    Vec3 delta_v = Vec3::Zero();  ///< Eq (25)
    Vec3 s_p = Vec3::Zero();      ///< Eq (28)
  };

  explicit PositionController(const Params& params) : p_(params) {}
  Output compute(const Input& in) const;

 private:
  Params p_;
};

}  // namespace hfc::agents
