#include "plant/airframe.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"

namespace hfc::plant {
namespace {

Disturbance::Params no_disturbance() {
  Disturbance::Params d;
  d.amplitude.setZero();
  return d;
}

AirframeParams uav2() {  // Table 2, UAV 2
  AirframeParams p;
  p.mass = 2.10;
  p.arm_length = 0.31;
  p.inertia = Vec3(1.23, 1.25, 2.52);
  p.drag = 1.3e-2;
  p.yaw_coefficient = 5.2e-2;
  return p;
}

TEST(Airframe, HoversAtEquilibrium) {
  // Given level attitude, no disturbance and each motor at m g / 4,
  // When stepped for 1 s, Then nothing moves.
  const AirframeParams p = uav2();
  const Airframe a(p, Disturbance(no_disturbance(), 2), 1e-3, 1);
  UavState s;
  s.x << 1.0, -2.0, 5.0, 0.0, 0.0, 0.3;
  const Vec4 u = Vec4::Constant(p.mass * p.gravity / 4.0);
  EXPECT_LT(a.acceleration(s, u, 0.0).norm(), 1e-14);
  UavState y = s;
  for (int k = 0; k < 1000; ++k) y = a.step(y, u, k * 1e-3);
  EXPECT_LT((y.x - s.x).norm(), 1e-12);
  EXPECT_LT(y.v.norm(), 1e-12);
}

TEST(Airframe, FreeFallWithDragMatchesTheAnalyticSolution) {
  // z'' = -K/m z' - g from rest: z'(t) = -(g m/K)(1 - e^{-K t/m}),
  // z(t) = -(g m/K) (t - (m/K)(1 - e^{-K t/m})).
  const AirframeParams p = uav2();
  const Airframe a(p, Disturbance(no_disturbance(), 2), 1e-3, 1);
  UavState y;
  for (int k = 0; k < 2000; ++k) y = a.step(y, Vec4::Zero(), k * 1e-3);
  const double t = 2.0, c = p.drag / p.mass, g = p.gravity;
  EXPECT_NEAR(y.v(2), -(g / c) * (1.0 - std::exp(-c * t)), 1e-11);
  EXPECT_NEAR(y.x(2), -(g / c) * (t - (1.0 - std::exp(-c * t)) / c), 1e-11);
  EXPECT_NEAR(y.x(2), -0.5 * g * t * t, 0.1);  // and close to the drag-free value
  EXPECT_EQ(y.x.head<2>(), Eigen::Vector2d::Zero());
}

TEST(Airframe, AccelerationEqualsAnIndependentTranscriptionOfEq1) {
  // Given a tilted, spinning UAV with a disturbance, When Eq (1) is written out term by term
  // straight from the paper, Then the model agrees.
  const AirframeParams p = uav2();
  const int i = 2;
  const Airframe a(p, Disturbance(Disturbance::Params{}, i), 1e-3, 1);
  UavState s;
  s.x << 0.5, 1.0, 3.0, 0.1, -0.2, 0.3;
  s.v << 0.4, -0.3, 0.2, 0.05, -0.07, 0.02;
  const Vec4 u(5.0, 5.3, 4.9, 5.6);
  const double t = 7.5;
  const double phi = s.x(3), th = s.x(4), ps = s.x(5), dphi = s.v(3), dth = s.v(4), dps = s.v(5);
  const double m = p.mass, K = p.drag, Jx = p.inertia(0), Jy = p.inertia(1), Jz = p.inertia(2), R = p.arm_length;
  const double U = u.sum();
  const double wx = 0.6 * std::sin(0.3 * t + i * M_PI / 6), wy = 0.8 * std::sin(0.2 * t + i * M_PI / 5);
  const double wz = 0.9 * std::sin(0.2 * t + i * M_PI / 4), wf = 0.1 * std::sin(0.5 * t - i * M_PI / 6);
  const double wt = 0.08 * std::sin(0.6 * t - i * M_PI / 5), wp = 0.06 * std::sin(0.4 * t - i * M_PI / 4);
  Vec6 expected;
  expected(0) = -K / m * s.v(0) + (std::cos(phi) * std::sin(th) * std::cos(ps) + std::sin(phi) * std::sin(ps)) / m * U + wx;
  expected(1) = -K / m * s.v(1) + (std::cos(phi) * std::sin(th) * std::sin(ps) - std::sin(phi) * std::cos(ps)) / m * U + wy;
  expected(2) = -K / m * s.v(2) - p.gravity + std::cos(phi) * std::cos(th) / m * U + wz;
  expected(3) = -K / Jx * dphi + (Jy - Jz) / Jx * dth * dps + R / Jx * (-u(1) + u(3)) + wf;
  expected(4) = -K / Jy * dth + (Jz - Jx) / Jy * dphi * dps + R / Jy * (-u(0) + u(2)) + wt;
  expected(5) = -K / Jz * dps + (Jx - Jy) / Jz * dphi * dth + p.yaw_coefficient / Jz * (-u(0) + u(1) - u(2) + u(3)) + wp;
  EXPECT_LT((a.acceleration(s, u, t) - expected).norm(), 1e-13);

  // And w_i = f_i + w_bar_i is Eq (1) without the inputs and gravity.
  Vec6 w = expected;
  w.head<3>() -= position_input_gain(s.angles(), m) * U;
  w(2) += p.gravity;
  w.tail<3>() -= attitude_input_gain(p).cwiseProduct(wrench_from_motors(u).tau);
  EXPECT_LT((a.uncertainty(s, t) - w).norm(), 1e-13);
}

TEST(Airframe, SubStepsConvergeToTheSameSolution) {
  const AirframeParams p = uav2();
  UavState s;
  s.x << 0, 0, 1, 0.2, -0.1, 0.05;
  s.v << 0.1, 0.2, 0.0, 0.3, -0.2, 0.1;
  const Vec4 u(5.5, 5.0, 4.8, 5.3);
  const Airframe one(p, Disturbance(Disturbance::Params{}, 1), 1e-2, 1);
  const Airframe many(p, Disturbance(Disturbance::Params{}, 1), 1e-2, 50);
  UavState a = s, b = s;
  for (int k = 0; k < 100; ++k) {
    a = one.step(a, u, k * 1e-2);
    b = many.step(b, u, k * 1e-2);
  }
  // RK4's global error at h = 10 ms is far below a millimetre over 1 s.
  EXPECT_LT((a.x - b.x).norm(), 1e-7);
  EXPECT_LT((a.v - b.v).norm(), 1e-6);
}

}  // namespace
}  // namespace hfc::plant
