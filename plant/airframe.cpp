#include "plant/airframe.hpp"

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"

namespace hfc::plant {

Airframe::Airframe(const AirframeParams& params, const Disturbance& disturbance, double dt, int substeps)
    : p_(params),
      disturbance_(disturbance),
      dt_(dt),
      substeps_(substeps),
      stepper_(disturbance.stepper(dt / substeps)) {}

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

Vec6 Airframe::acceleration(const UavState& s, const AngleTrig& trig, double thrust, const Vec3& tau,
                           const Vec6& w_bar) const {
  // Eq (6) form of Eq (1): u_i + f_i + w_bar_i - g_bar.
  Vec6 a = applied_input(p_, trig, thrust, tau) + drift(s.v) + w_bar;
  a(2) -= p_.gravity;
  return a;
}

Vec6 Airframe::acceleration(const UavState& s, const Vec4& motor_forces, double t) const {
  const Wrench w = wrench_from_motors(motor_forces);  // Eq (2)
  return acceleration(s, AngleTrig::of(s.x.tail<3>()), w.thrust, w.tau, disturbance_.at(t));
}

UavState Airframe::step(const UavState& s, const Vec4& motor_forces, double t) const {
  const Wrench w = wrench_from_motors(motor_forces);  // Eq (2), held over the step
  const double h = dt_ / substeps_;
  UavState y = s;
  for (int n = 0; n < substeps_; ++n) {
    const Disturbance::StepSamples wb = disturbance_.over_step(t + n * h, stepper_);
    // The stage angles differ from y's by h k_x: shift y's trig instead of recomputing it.
    const AngleTrig trig = AngleTrig::of(y.x.tail<3>());
    const Vec6 k1x = y.v;
    const Vec6 k1v = acceleration(y, trig, w.thrust, w.tau, wb.start);
    const UavState y2{y.x + 0.5 * h * k1x, y.v + 0.5 * h * k1v};
    const Vec6 k2x = y2.v;
    const Vec6 k2v = acceleration(y2, trig.shifted(0.5 * h * k1x.tail<3>()), w.thrust, w.tau, wb.mid);
    const UavState y3{y.x + 0.5 * h * k2x, y.v + 0.5 * h * k2v};
    const Vec6 k3x = y3.v;
    const Vec6 k3v = acceleration(y3, trig.shifted(0.5 * h * k2x.tail<3>()), w.thrust, w.tau, wb.mid);
    const UavState y4{y.x + h * k3x, y.v + h * k3v};
    const Vec6 k4x = y4.v;
    const Vec6 k4v = acceleration(y4, trig.shifted(h * k3x.tail<3>()), w.thrust, w.tau, wb.end);
    y.x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    y.v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  return y;
}

}  // namespace hfc::plant
