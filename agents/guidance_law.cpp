#include "agents/guidance_law.hpp"

#include <algorithm>
#include <cmath>

namespace hfc::agents {

GuidanceLaw::Output GuidanceLaw::compute(const Params& p, const Vec3& u_p, double yaw_ref, const Vec3& angles,
                                         double mass) {
  Output out;
  double u_z = u_p(2);
  if (u_z < p.min_vertical_accel) {
    u_z = p.min_vertical_accel;  // not in paper
    out.floored = true;
  }
  Vec3 u(u_p(0), u_p(1), u_z);
  const double horizontal = std::hypot(u(0), u(1));
  const double horizontal_max = std::tan(p.max_tilt) * u_z;
  if (horizontal > horizontal_max) {  // not in paper: the tilt limit
    u.head<2>() *= horizontal_max / horizontal;
    out.tilt_limited = true;
  }
  const double cy = std::cos(yaw_ref), sy = std::sin(yaw_ref);
  // Eq (31): roll and pitch references.
  const double roll_arg = std::clamp((u(0) * sy - u(1) * cy) / u.norm(), -1.0, 1.0);
  out.attitude_ref = {std::asin(roll_arg), std::atan((u(0) * cy + u(1) * sy) / u_z), yaw_ref};
  // Eq (31): thrust with the measured angles and the mass.
  double tilt = std::cos(angles(0)) * std::cos(angles(1));
  if (tilt < p.min_tilt_cosine) {
    tilt = p.min_tilt_cosine;  // not in paper
    out.floored = true;
  }
  out.thrust = mass * u_z / tilt;
  return out;
}

}  // namespace hfc::agents
