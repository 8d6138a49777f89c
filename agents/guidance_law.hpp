#pragma once
// Guidance law of Fei, Sun & Shi, Eq (31): from the position-loop command u_p = [u_x, u_y, u_z]
// (an acceleration, m/s^2, world frame z up) and the yaw reference psi^d to the thrust and the
// roll and pitch references:
//
//   T     = m u_z / (cos(phi) cos(theta))                           (phi, theta: measured angles)
//   phi^d = arcsin((u_x sin(psi^d) - u_y cos(psi^d)) / ||u_p||)
//   theta^d = arctan((u_x cos(psi^d) + u_y sin(psi^d)) / u_z)
//
// Deviations from the paper:
//  - Eq (43) prints T = g_bar_p^T u_p / (g cos(phi) cos(theta)) = u_z / (cos cos): it drops m_i and
//    the UAVs then cannot hold altitude.  T uses m_i as in Eq (31).
//  - Not in paper: u_z is floored at min_vertical_accel > 0 (the airframe cannot push downwards and
//    arctan would flip the pitch), and cos(phi) cos(theta) is floored at min_tilt_cosine.  Both are
//    flagged; neither is active in the paper's scenario.
#include "common/eigen_types.hpp"

namespace hfc::agents {

struct GuidanceLaw {
  struct Params {
    double min_vertical_accel = 0.1;  ///< floor on u_z [m/s^2], > 0, not in paper
    double min_tilt_cosine = 0.2;     ///< floor on cos(phi) cos(theta), in (0, 1], not in paper
  };

  struct Output {
    double thrust = 0.0;          ///< T [N]
    Vec3 attitude_ref = Vec3::Zero();  ///< [phi^d, theta^d, psi^d] [rad]
    bool floored = false;         ///< a floor above was active
  };

  /// `angles` are the measured [roll, pitch, yaw] [rad]; mass [kg].
  static Output compute(const Params& p, const Vec3& u_p, double yaw_ref, const Vec3& angles, double mass);
};

}  // namespace hfc::agents
