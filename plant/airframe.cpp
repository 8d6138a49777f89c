#include "plant/airframe.hpp"

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"

namespace hfc::plant {

Vec6 Airframe::drift(const Vec6& v) const {
  const Vec3& J = p_.inertia;
  const double K = p_.drag;
  Vec6 f;
  f.head<3>() = -K / p_.mass * v.head<3>();
  f(3) = ((J(1) - J(2)) * v(4) * v(5) - K * v(3)) / J(0);
  f(4) = ((J(2) - J(0)) * v(3) * v(5) - K * v(4)) / J(1);
  f(5) = ((J(0) - J(1)) * v(3) * v(4) - K * v(5)) / J(2);
  return f;
}

Vec6 Airframe::acceleration(const UavState& s, const Vec4& motor_forces, double t) const {
  // Eq (2): motor forces to thrust and torques.
  const Wrench w = wrench_from_motors(motor_forces);
  // Eq (6) form of Eq (1): u_i + w_i - g_bar.
  Vec6 a = applied_input(p_, s.x.tail<3>(), w.thrust, w.tau) + uncertainty(s, t);
  a(2) -= p_.gravity;
  return a;
}

UavState Airframe::step(const UavState& s, const Vec4& motor_forces, double t, double dt,
                             int substeps) const {
  const double h = dt / substeps;
  UavState y = s;
  for (int n = 0; n < substeps; ++n) {
    const double tn = t + n * h;
    const Vec6 k1x = y.v;
    const Vec6 k1v = acceleration(y, motor_forces, tn);
    const UavState y2{y.x + 0.5 * h * k1x, y.v + 0.5 * h * k1v};
    const Vec6 k2x = y2.v;
    const Vec6 k2v = acceleration(y2, motor_forces, tn + 0.5 * h);
    const UavState y3{y.x + 0.5 * h * k2x, y.v + 0.5 * h * k2v};
    const Vec6 k3x = y3.v;
    const Vec6 k3v = acceleration(y3, motor_forces, tn + 0.5 * h);
    const UavState y4{y.x + h * k3x, y.v + h * k3v};
    const Vec6 k4x = y4.v;
    const Vec6 k4v = acceleration(y4, motor_forces, tn + h);
    y.x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    y.v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  return y;
}

}  // namespace hfc::plant
