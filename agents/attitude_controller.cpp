#include "agents/attitude_controller.hpp"

#include <cmath>

namespace hfc::agents {

std::vector<std::string> AttitudeController::Params::problems() const {
  std::vector<std::string> out;
  if (!(lambda > 0.0)) out.push_back("lambda must be > 0");
  if (!(c > 0.0)) out.push_back("c must be > 0");
  if (!(k > 0.0)) out.push_back("k must be > 0");
  return out;
}

AttitudeController::Output AttitudeController::compute(const Input& in) const {
  Output out;
  // Eq (34).
  out.delta_x = in.x_a - in.x_a_ref;
  if (std::abs(out.delta_x(2)) > M_PI)
    out.delta_x(2) = std::remainder(out.delta_x(2), 2.0 * M_PI);  // not in paper: shortest yaw error
  out.delta_v_hat = in.v_a - in.zeta1;
  // Eq (36).
  out.s_hat = out.delta_v_hat + p_.lambda * out.delta_x;
  // Eq (42) (Eq (37) when intro = 1).
  out.u_a = in.zeta2 - in.intro * in.w_hat_a - p_.lambda * out.delta_v_hat - p_.k * out.delta_x - p_.c * out.s_hat;
  // Eq (43): tau = g_a^{-1} u_a.
  out.tau = out.u_a.cwiseQuotient(in.g_a);
  return out;
}

}  // namespace hfc::agents
