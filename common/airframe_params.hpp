#pragma once
// Physical parameters of one UAV, Table 2 of Fei, Sun & Shi.  The plant integrates Eq (1) with
// them; each agent uses its own UAV's values as the known input gains g_{i,p}, g_{i,a}.
#include <string>
#include <vector>

#include "common/eigen_types.hpp"

namespace hfc {

struct AirframeParams {
  double mass = 2.08;                       ///< m_i [kg], > 0
  double arm_length = 0.29;                 ///< R_i, rotor arm [m], > 0
  Vec3 inertia = Vec3(1.25, 1.24, 2.50);    ///< J_{i,x}, J_{i,y}, J_{i,z} [N s^2/rad], > 0
  double drag = 1.2e-2;                     ///< K_i, the same on all six axes [N s/m and N m s/rad], >= 0
  double yaw_coefficient = 5.1e-2;          ///< v_i, the drag-force (yaw moment) coefficient [m], > 0
  double gravity = 9.81;                    ///< g [m/s^2], > 0

  /// Reasons the parameters are unusable, empty when valid.
  std::vector<std::string> problems() const {
    std::vector<std::string> p;
    if (!(mass > 0.0)) p.push_back("mass must be > 0");
    if (!(arm_length > 0.0)) p.push_back("arm_length must be > 0");
    if (!(inertia.minCoeff() > 0.0)) p.push_back("inertia entries must be > 0");
    if (!(drag >= 0.0)) p.push_back("drag must be >= 0");
    if (!(yaw_coefficient > 0.0)) p.push_back("yaw_coefficient must be > 0");
    if (!(gravity > 0.0)) p.push_back("gravity must be > 0");
    return p;
  }
};

}  // namespace hfc
