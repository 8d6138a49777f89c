#pragma once
// Fixed-size Eigen types used across hfc.
//
// Frame: one world frame, z up (Eq 1 of Fei, Sun & Shi). Per-UAV 6-vectors follow the paper's
// x_i = [x_{i,p}; x_{i,a}] = [p_x, p_y, p_z, roll, pitch, yaw] and v_i = d/dt x_i.
#include <Eigen/Core>

namespace hfc {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat12x6 = Eigen::Matrix<double, 12, 6>;

}  // namespace hfc
