#include "agents/uav_controller.hpp"

#include "common/input_gain.hpp"
#include "common/motor_mixer.hpp"

namespace hfc::agents {

SmoothedDifferentiator::Params zeta_params(const UavController::Params& p, int order) {
  SmoothedDifferentiator::Params d;
  d.t_step = p.t_step;
  // Eq (39): zeta_1 = D(t_step, t_diff, x_a^d, t, zeta_M^1), zeta_2 = D(2 t_step, t_diff, zeta_1, t, zeta_M^2).
  d.delay_steps = order;
  d.limit = order == 1 ? p.differentiator.zeta1_max : p.differentiator.zeta2_max;
  if (p.variant == Variant::kTsc) {
    d.window_steps = p.differentiator.tsc_window_steps;
    d.mode = p.differentiator.tsc_mode;
  } else {
    d.window_steps = 1;  // Eqs (32)-(33): one-step backward differences
    d.mode = SmoothedDifferentiator::Mode::kIntent;
  }
  return d;
}

UavController::UavController(const Params& params, const UavState& initial, std::int64_t start_step)
    : p_(params),
      reference_(params.reference, params.uav_id),
      start_step_(start_step),
      next_step_(start_step),
      next_reference_(reference_.at(time(start_step))),
      virtual_agent_(params.virtual_agent, params.pinning, initial.position(), Vec3::Zero()),
      observer_(params.observer, params.t_step, initial.x, initial.v),
      position_(params.position),
      attitude_(params.attitude),
      zeta1_(zeta_params(params, 1)),
      zeta2_(zeta_params(params, 2)),
      g_a_(attitude_input_gain(params.airframe)) {}

UavController::Output UavController::step(std::int64_t k, const UavState& measured,
                                          std::span<const NeighbourError> neighbours) {
  Output out;
  if (k != next_step_) {
    out.fault = Fault::kOutOfOrderStep;
    return out;
  }
  if (!measured.all_finite()) {
    out.fault = Fault::kNonFiniteMeasurement;
    return out;
  }
  for (const NeighbourError& n : neighbours) {
    if (!(std::isfinite(n.weight) && n.error.delta_x_bar.allFinite() && n.error.delta_v_bar.allFinite())) {
      out.fault = Fault::kNonFiniteNeighbour;
      return out;
    }
  }

  const std::int64_t local = k - start_step_;
  const ReferenceSample ref = next_reference_;
  Diagnostics& d = out.diag;
  d.reference = ref.position;
  d.virtual_error = virtual_agent_.error(ref);
  d.x_bar = virtual_agent_.x_bar();

  // High level: Eqs (13)-(18).
  const VirtualAgent::Output va = virtual_agent_.control(ref, neighbours);
  d.s_bar = va.s_bar;
  d.u_bar = va.accel;
  d.virtual_saturated = va.saturated;

  // Observer estimate at t_k: Eqs (21)-(22).
  const NeuralObserver::Estimate est = observer_.update(measured.x, measured.v);
  d.w_hat = est.w_hat;
  d.x_tilde = est.x_tilde;
  d.s_tilde = est.s_tilde;

  // Eq (40), TSC only; counted from this controller's start.
  d.intro = p_.variant == Variant::kTsc ? p_.introduction(static_cast<double>(local) * p_.t_step) : 1.0;

  // Position loop: Eqs (25), (28), (41).
  PositionController::Input pin;
  pin.x_p = measured.position();
  pin.v_p = measured.velocity();
  pin.x_bar = virtual_agent_.x_bar();
  pin.v_bar = virtual_agent_.v_bar();
  pin.u_bar = va.accel;
  pin.w_hat_p = est.w_hat.head<3>();
  pin.intro = d.intro;
  pin.gravity = p_.airframe.gravity;
  const PositionController::Output pos = position_.compute(pin);
  d.delta_x_p = pos.delta_x;
  d.s_p = pos.s_p;
  d.u_p = pos.u_p;

  // Guidance: Eq (31).
  const GuidanceLaw::Output g =
      GuidanceLaw::compute(p_.guidance, pos.u_p, ref.yaw, measured.angles(), p_.airframe.mass);
  d.attitude_ref = g.attitude_ref;
  d.guidance_floored = g.floored;
  d.tilt_limited = g.tilt_limited;

  // Attitude-reference derivatives: Eq (39) (TSC) or Eqs (32)-(33) (TOC).
  d.zeta1 = zeta1_.update(local, g.attitude_ref);
  d.zeta2 = zeta2_.update(local, d.zeta1);
  d.zeta1_saturated = zeta1_.saturated();
  d.zeta2_saturated = zeta2_.saturated();

  // Attitude loop: Eqs (34), (36), (42), (43).
  AttitudeController::Input ain;
  ain.x_a = measured.angles();
  ain.v_a = measured.rates();
  ain.x_a_ref = g.attitude_ref;
  ain.zeta1 = d.zeta1;
  ain.zeta2 = d.zeta2;
  ain.w_hat_a = est.w_hat.tail<3>();
  ain.intro = d.intro;
  ain.g_a = g_a_;
  const AttitudeController::Output att = attitude_.compute(ain);
  d.delta_x_a = att.delta_x;
  d.s_a_hat = att.s_hat;

  out.thrust = g.thrust;
  out.tau = att.tau;
  out.motor_forces = motors_from_wrench(g.thrust, att.tau);  // inverse of Eq (2)
  if (!out.motor_forces.allFinite() || !std::isfinite(out.thrust)) {
    out.fault = Fault::kNonFiniteOutput;
    return out;
  }
  if (out.motor_forces.cwiseAbs().maxCoeff() > p_.max_motor_force) {  // actuator limit, Eq (2) forward
    out.motor_forces = out.motor_forces.cwiseMax(-p_.max_motor_force).cwiseMin(p_.max_motor_force);
    const Wrench w = wrench_from_motors(out.motor_forces);
    out.thrust = w.thrust;
    out.tau = w.tau;
    d.motor_clipped = true;
  }

  // Advance to k + 1: the observer with the applied u_i - g_bar_i (Eq 19), the virtual agent by Eq (10).
  // The known input is first order over the interval: the thrust direction turns with the
  // measured rates (holding it constant instead excites the NN mode; see NeuralObserver).
  AppliedInput known =
      applied_input_with_rate(p_.airframe, measured.angles(), measured.rates(), out.thrust, out.tau);
  known.value(2) -= p_.airframe.gravity;
  observer_.advance(known.value, known.rate);
  virtual_agent_.advance(va.accel, p_.t_step);
  ++next_step_;
  next_reference_ = reference_.at(time(next_step_));
  out.valid = true;
  return out;
}

}  // namespace hfc::agents
