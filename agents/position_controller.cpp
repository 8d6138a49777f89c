#include "agents/position_controller.hpp"

namespace hfc::agents {

std::vector<std::string> PositionController::Params::problems() const {
  std::vector<std::string> out;
  if (!(lambda > 0.0)) out.push_back("lambda must be > 0");
  if (!(c > 0.0)) out.push_back("c must be > 0");
  if (!(k > 0.0)) out.push_back("k must be > 0");
  return out;
}

PositionController::Output PositionController::compute(const Input& in) const {
  Output out;
  // Eq (25).
  out.delta_x = in.x_p - in.x_bar;
  out.delta_v = in.v_p - in.v_bar;
  // Eq (28).
  out.s_p = out.delta_v + p_.lambda * out.delta_x;
  // Eq (41) (Eq (29) when intro = 1).
  out.u_p = in.u_bar - in.intro * in.w_hat_p - p_.lambda * out.delta_v - p_.k * out.delta_x - p_.c * out.s_p;
  out.u_p(2) += in.gravity;  // + g_bar_p
  return out;
}

}  // namespace hfc::agents
