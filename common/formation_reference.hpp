#pragma once
// Formation reference of Section 4, Eq (46), for UAV i (1-based):
//   x^d_{i,p}(t) = [r cos(w t + (i-1) dphi), r sin(w t + (i-1) dphi), z0 + c t]^T,   psi^d_i = yaw,
// with r = 3 m, w = 0.08 rad/s, dphi = pi/3, z0 = 0.5 m, c = 0.15 m/s in the paper.
// Deviations from the paper:
//   - a constant formation offset d_i (not in paper; zero by default, which is Eq (46) exactly):
//       x^d_{i,p}(t) = Eq (46) + d_i,
//     the displacement-based formation of Oh, Park & Ahn, "A survey of multi-agent formation control",
//     Automatica 53 (2015), Section 4: with dphi = 0 every UAV shares one point of the climbing circle and
//     the offsets d_i give the shape (a grid, a line), translated rigidly along it.  The derivatives are
//     those of Eq (46), since d_i is constant.
// The first and second time derivatives are analytic (Assumption 1: bounded and known to UAV i).
// World frame, z up.
#include <cmath>

#include "common/eigen_types.hpp"

namespace hfc {

struct ReferenceSample {
  Vec3 position = Vec3::Zero();      ///< x^d_{i,p} [m]
  Vec3 velocity = Vec3::Zero();      ///< dx^d/dt [m/s]
  Vec3 acceleration = Vec3::Zero();  ///< d2x^d/dt2 [m/s^2]
  double yaw = 0.0;                  ///< psi^d_i [rad]
};

class FormationReference {
 public:
  struct Params {
    double radius = 3.0;              ///< r [m], >= 0
    double omega = 0.08;              ///< angular rate [rad/s]
    double phase_step = M_PI / 3.0;   ///< phase between consecutive UAVs [rad]
    double z0 = 0.5;                  ///< initial altitude [m]
    double climb_rate = 0.15;         ///< [m/s]
    double yaw = 0.0;                 ///< psi^d [rad]
    Vec3 offset = Vec3::Zero();       ///< d_i [m], this UAV's constant formation offset (not in paper)
  };

  FormationReference(const Params& params, int uav_id)
      : p_(params), phase_(static_cast<double>(uav_id - 1) * params.phase_step) {}

  /// Eq (46) plus the offset d_i, and its derivatives, at time t [s].
  ReferenceSample at(double t) const {
    const double a = p_.omega * t + phase_;
    const double c = std::cos(a), s = std::sin(a);
    const double w = p_.omega, r = p_.radius;
    ReferenceSample ref;
    ref.position = Vec3{r * c, r * s, p_.z0 + p_.climb_rate * t} + p_.offset;
    ref.velocity = {-r * w * s, r * w * c, p_.climb_rate};
    ref.acceleration = {-r * w * w * c, -r * w * w * s, 0.0};
    ref.yaw = p_.yaw;
    return ref;
  }

 private:
  Params p_;
  double phase_;
};

}  // namespace hfc
