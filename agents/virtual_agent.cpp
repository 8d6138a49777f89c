#include "agents/virtual_agent.hpp"

#include "common/saturation.hpp"

namespace hfc::agents {

std::vector<std::string> VirtualAgent::Params::problems() const {
  std::vector<std::string> out;
  auto positive = [&out](double v, const char* name) {
    if (!(v > 0.0)) out.push_back(std::string(name) + " must be > 0");
  };
  positive(u_max, "u_max");
  positive(tau_e, "tau_e");
  positive(psi_e, "psi_e");
  positive(c, "c");
  positive(lambda, "lambda");
  positive(k, "k");
  positive(tau_u, "tau_u");
  positive(psi_u, "psi_u");
  return out;
}

VirtualAgent::Output VirtualAgent::control(const ReferenceSample& ref,
                                           std::span<const NeighbourError> neighbours) const {
  const VirtualError own = error(ref);
  Output out;
  // Eq (14): e_bar = sum_j l_ij delta_bar_j + b_i delta_bar_i, with l_ii = sum_j a_ij and l_ij = -a_ij.
  double degree = 0.0;
  Vec3 sum_x = Vec3::Zero(), sum_v = Vec3::Zero();
  for (const NeighbourError& n : neighbours) {
    degree += n.weight;
    sum_x += n.weight * n.error.delta_x_bar;
    sum_v += n.weight * n.error.delta_v_bar;
  }
  out.e_x = (degree + b_) * own.delta_x_bar - sum_x;
  out.e_v = (degree + b_) * own.delta_v_bar - sum_v;
  // Eq (15): s_bar = e_bar_v + lambda_bar S_bar(e_bar_x, tau_e, psi_e).
  out.s_bar = out.e_v + p_.lambda * smooth_projection(out.e_x, p_.tau_e, p_.psi_e);
  // Nominal law, with d2x^d/dt2 (see the header's deviations).
  const Vec3 slope = smooth_projection_slope(out.e_x, p_.tau_e, p_.psi_e);
  out.u_nom = ref.acceleration - p_.c * out.s_bar - p_.lambda * slope.cwiseProduct(own.delta_v_bar) -
              p_.k * own.delta_x_bar;
  // Eq (18): u_bar = S_bar(u_nom, tau_u, psi_u).
  out.u_bar = smooth_projection(out.u_nom, p_.tau_u, p_.psi_u);
  out.saturated = out.u_nom.cwiseAbs().maxCoeff() > p_.tau_u;
  // Eqs (10)-(11): the virtual agent's actuator saturation.
  out.accel = saturate(out.u_bar, p_.u_max);
  return out;
}

}  // namespace hfc::agents
