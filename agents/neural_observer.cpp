#include "agents/neural_observer.hpp"

#include <cmath>

namespace hfc::agents {

std::vector<std::string> NeuralObserver::Params::problems() const {
  std::vector<std::string> out;
  if (!(lambda > 0.0)) out.push_back("lambda must be > 0");
  if (!(c > 0.0)) out.push_back("c must be > 0");
  if (!(k > 0.0)) out.push_back("k must be > 0");
  if (!(eta1 > 0.0)) out.push_back("eta1 must be > 0");
  if (!(eta2 >= 0.0)) out.push_back("eta2 must be >= 0");
  if (!(phi_max > 0.0)) out.push_back("phi_max must be > 0");
  return out;
}

NeuralObserver::NeuralObserver(const Params& params, double t_step, const Vec6& x0, const Vec6& v0)
    : p_(params), dt_(t_step) {
  s_.x_hat = x0;
  s_.v_hat = v0;
  x_k_ = x0;
  v_k_ = v0;
}

Vec12 NeuralObserver::activation(const Vec6& x, const Vec6& v) const {
  // Section 2.3 (after Eq 9): identity activation.
  Vec12 phi;
  phi << x, v;
  if (p_.activation == Activation::kNormCapped) {
    const double n = phi.norm();
    if (n > p_.phi_max) phi *= p_.phi_max / n;  // not in paper
  }
  return phi;
}

Vec6 NeuralObserver::u_hat(const State& s, const Vec12& phi, const Vec6& x_tilde, const Vec6& v_tilde,
                           const Vec6& s_tilde) const {
  // Eq (22).
  return s.W_hat.transpose() * phi + p_.lambda * v_tilde + p_.c * s_tilde + p_.k * x_tilde;
}

NeuralObserver::Derivative NeuralObserver::rhs(const State& s, const Vec6& x, const Vec6& v,
                                               const Vec6& known_accel) const {
  const Vec6 x_tilde = x - s.x_hat;
  const Vec6 v_tilde = v - s.v_hat;
  const Vec6 s_tilde = v_tilde + p_.lambda * x_tilde;  // Eq (21)
  const Vec12 phi = activation(x, v);
  Derivative d;
  d.x_hat = s.v_hat;                                                 // Eq (19)
  d.v_hat = known_accel + u_hat(s, phi, x_tilde, v_tilde, s_tilde);  // Eq (19) with Eq (22)
  d.W_hat = p_.eta1 * phi * s_tilde.transpose() - p_.eta2 * s_tilde.norm() * s.W_hat;  // Eq (23)
  return d;
}

NeuralObserver::Estimate NeuralObserver::update(const Vec6& x, const Vec6& v) {
  x_k_ = x;
  v_k_ = v;
  Estimate e;
  e.x_tilde = x - s_.x_hat;
  e.v_tilde = v - s_.v_hat;
  e.s_tilde = e.v_tilde + p_.lambda * e.x_tilde;  // Eq (21)
  const Vec12 phi = activation(x, v);
  if (p_.discretisation == Discretisation::kSemiImplicit) {
    // Eq (23) first, so that the estimate below uses W_hat(k+1)^T phi(k).
    s_.W_hat += dt_ * (p_.eta1 * phi * e.s_tilde.transpose() - p_.eta2 * e.s_tilde.norm() * s_.W_hat);
  }
  e.w_hat = u_hat(s_, phi, e.x_tilde, e.v_tilde, e.s_tilde);  // Eq (22)
  w_hat_k_ = e.w_hat;
  return e;
}

void NeuralObserver::advance(const Vec6& known_accel, const Vec6& known_accel_rate) {
  const double dt = dt_;
  switch (p_.discretisation) {
    case Discretisation::kForwardEuler: {
      const Derivative d = rhs(s_, x_k_, v_k_, known_accel);
      s_.x_hat += dt * d.x_hat;
      s_.v_hat += dt * d.v_hat;
      s_.W_hat += dt * d.W_hat;
      break;
    }
    case Discretisation::kHeldRk4:
    case Discretisation::kExtrapolatedRk4:
    case Discretisation::kPredictedRk4: {
      const double order = p_.discretisation == Discretisation::kHeldRk4 ? 0.0 : 1.0;
      const Vec6 accel = p_.discretisation == Discretisation::kPredictedRk4 ? Vec6(known_accel + w_hat_k_) : Vec6::Zero();
      auto measured_x = [&](double tau) -> Vec6 { return x_k_ + order * tau * v_k_ + 0.5 * tau * tau * accel; };
      auto measured_v = [&](double tau) -> Vec6 { return v_k_ + tau * accel; };
      auto add = [](const State& a, const Derivative& d, double h) {
        return State{a.x_hat + h * d.x_hat, a.v_hat + h * d.v_hat, a.W_hat + h * d.W_hat};
      };
      const Vec6 a_mid = known_accel + 0.5 * dt * known_accel_rate;
      const Vec6 a_end = known_accel + dt * known_accel_rate;
      const Derivative k1 = rhs(s_, measured_x(0.0), measured_v(0.0), known_accel);
      const Derivative k2 = rhs(add(s_, k1, 0.5 * dt), measured_x(0.5 * dt), measured_v(0.5 * dt), a_mid);
      const Derivative k3 = rhs(add(s_, k2, 0.5 * dt), measured_x(0.5 * dt), measured_v(0.5 * dt), a_mid);
      const Derivative k4 = rhs(add(s_, k3, dt), measured_x(dt), measured_v(dt), a_end);
      s_.x_hat += dt / 6.0 * (k1.x_hat + 2.0 * k2.x_hat + 2.0 * k3.x_hat + k4.x_hat);
      s_.v_hat += dt / 6.0 * (k1.v_hat + 2.0 * k2.v_hat + 2.0 * k3.v_hat + k4.v_hat);
      s_.W_hat += dt / 6.0 * (k1.W_hat + 2.0 * k2.W_hat + 2.0 * k3.W_hat + k4.W_hat);
      break;
    }
    case Discretisation::kSemiImplicit:
      // Eq (19): v_hat first, then x_hat with the new v_hat (symplectic Euler).
      s_.v_hat += dt * (known_accel + 0.5 * dt * known_accel_rate + w_hat_k_);
      s_.x_hat += dt * s_.v_hat;
      break;
  }
}

}  // namespace hfc::agents
