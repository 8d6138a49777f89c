#pragma once
// Kinematic state of one UAV as Eq (6) of Fei, Sun & Shi stacks it, in the world frame (z up):
//   x = [p_x, p_y, p_z (m), roll, pitch, yaw (rad)],  v = dx/dt [m/s, rad/s] (Euler-angle rates).
#include "common/eigen_types.hpp"

namespace hfc {

struct UavState {
  Vec6 x = Vec6::Zero();
  Vec6 v = Vec6::Zero();

  bool all_finite() const { return x.allFinite() && v.allFinite(); }
  Vec3 position() const { return x.head<3>(); }
  Vec3 angles() const { return x.tail<3>(); }
  Vec3 velocity() const { return v.head<3>(); }
  Vec3 rates() const { return v.tail<3>(); }
};

}  // namespace hfc
