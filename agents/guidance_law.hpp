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
//  - Not in paper: a tilt limit, as flight stacks have (PX4's MPC_TILTMAX_AIR).  When the commanded
//    tilt atan(||[u_x, u_y]|| / u_z) exceeds max_tilt, the horizontal part of u_p is scaled down to it,
//    u_z kept (altitude first).  Why: the paper's attitude loop (wn = sqrt(k_a + c_a lambda_a) = 3.5
//    rad/s) is barely faster than its position loop (2.4 rad/s), and Algorithm 1 clips the reference
//    rates at zeta_M = 0.2 rad/s.  A UAV knocked 0.3 rad off level (a held command, a restart in the
//    transient) then enters a growing x-pitch oscillation and diverges 20-30 s later: 9 of 81 command
//    blackouts of 0.3-0.95 s did in hfc_sim (docs/deviations.md, item 10).  Bounding the reference's
//    tilt bounds the outer loop's authority, and the cascade recovers.  The paper's flight tilts at most
//    7.1 deg, so the 20 deg default never acts there and the reproduction is unchanged.
#include <cmath>

#include "common/eigen_types.hpp"

namespace hfc::agents {

struct GuidanceLaw {
  struct Params {
    double min_vertical_accel = 0.1;  ///< floor on u_z [m/s^2], > 0, not in paper
    double min_tilt_cosine = 0.2;     ///< floor on cos(phi) cos(theta), in (0, 1], not in paper
    double max_tilt = 20.0 * M_PI / 180.0;  ///< limit on the commanded tilt [rad], in (0, pi/2), not in paper
  };

  struct Output {
    double thrust = 0.0;          ///< T [N]
    Vec3 attitude_ref = Vec3::Zero();  ///< [phi^d, theta^d, psi^d] [rad]
    bool floored = false;         ///< a floor above was active
    bool tilt_limited = false;    ///< max_tilt scaled the horizontal command down
  };

  /// `angles` are the measured [roll, pitch, yaw] [rad]; mass [kg].
  static Output compute(const Params& p, const Vec3& u_p, double yaw_ref, const Vec3& angles, double mass);
};

}  // namespace hfc::agents
