#pragma once
// Saturated high-level virtual agent (trajectory planner) of Fei, Sun & Shi, Section 3.1,
// Eqs (10)-(18), for one UAV:
//
//   Eq (10)  dx_bar/dt = v_bar,  dv_bar/dt = S(u_bar, U_M)                 (S: Eq (11))
//   Eq (13)  delta_bar_x = x_bar - x^d,  delta_bar_v = v_bar - dx^d/dt
//   Eq (14)  e_bar_x = sum_j l_ij delta_bar_xj + b_i delta_bar_xi   (same for v)
//   Eq (15)  s_bar = e_bar_v + lambda_bar S_bar(e_bar_x, tau_e, psi_e)      (S_bar: Eq (16))
//   nominal  u_nom = d2x^d/dt2 - c_bar s_bar - lambda_bar diag(S_bar_d(e_bar_x)) delta_bar_v - k_bar delta_bar_x
//   Eq (18)  u_bar = S_bar(u_nom, tau_u, psi_u)
//
// The class receives the in-neighbours' (delta_bar_x, delta_bar_v) with their weights a_ij and never
// knows how they arrive.  l_ii = sum of the weights passed in, so a neighbour that is left out drops
// out of Eq (14) cleanly and the pinning term b_i keeps the agent on its reference.
//
// Deviations from the paper:
//  - The nominal law uses the reference acceleration d2x^d/dt2 where the paper prints dx^d/dt.
//    Theorem 1's proof needs d2x^d/dt2 (the error dynamics are d(delta_bar_v)/dt = S(u_bar) - d2x^d/dt2);
//    with dx^d/dt the virtual error never drops below 0.1 m.
//  - Eq (10) is integrated exactly over a step with the acceleration held (zero-order hold).
//  - The low-level loops receive the applied acceleration S(u_bar, U_M) as the reference
//    acceleration.  With the paper's gains tau_u + psi_u <= U_M it equals u_bar.
#include <span>
#include <vector>
#include <string>

#include "common/eigen_types.hpp"
#include "common/formation_reference.hpp"

namespace hfc::agents {

/// A virtual agent's tracking error, Eq (13): the datum UAVs exchange over the graph.
struct VirtualError {
  Vec3 delta_x_bar = Vec3::Zero();  ///< x_bar - x^d [m], world frame
  Vec3 delta_v_bar = Vec3::Zero();  ///< v_bar - dx^d/dt [m/s], world frame
};

/// One in-neighbour's error with its edge weight a_ij > 0.
struct NeighbourError {
  double weight = 1.0;
  VirtualError error;
};

class VirtualAgent {
 public:
  struct Params {
    double u_max = 0.2;    ///< U_M, hard saturation of Eq (11) [m/s^2], > 0
    double tau_e = 0.5;    ///< tau_bar_e of Eq (15) [m], > 0
    double psi_e = 0.05;   ///< psi_bar_e of Eq (15) [m], > 0
    double c = 1.0;        ///< c_bar [1/s], > 0
    double lambda = 2.0;   ///< lambda_bar [1/s], > 0
    double k = 1.5;        ///< k_bar [1/s^2], > 0
    double tau_u = 0.19;   ///< tau_bar_u of Eq (18) [m/s^2], > 0
    double psi_u = 0.01;   ///< psi_bar_u of Eq (18) [m/s^2], > 0

    std::vector<std::string> problems() const;
  };

  struct Output {
    Vec3 e_x = Vec3::Zero();     ///< e_bar_x, Eq (14)
    Vec3 e_v = Vec3::Zero();     ///< e_bar_v, Eq (14)
    Vec3 s_bar = Vec3::Zero();   ///< Eq (15)
    Vec3 u_nom = Vec3::Zero();   ///< nominal law
    Vec3 u_bar = Vec3::Zero();   ///< Eq (18)
    Vec3 accel = Vec3::Zero();   ///< S(u_bar, U_M), Eq (10)-(11): the applied acceleration
    bool saturated = false;      ///< |u_nom| > tau_u on some axis (Eq (18) active)
  };

  VirtualAgent(const Params& params, double pinning, const Vec3& x0, const Vec3& v0)
      : p_(params), b_(pinning), x_bar_(x0), v_bar_(v0) {}

  const Vec3& x_bar() const { return x_bar_; }
  const Vec3& v_bar() const { return v_bar_; }

  /// Eq (13) against the reference at the current instant.
  VirtualError error(const ReferenceSample& ref) const { return {x_bar_ - ref.position, v_bar_ - ref.velocity}; }

  /// Eqs (14)-(18) at the current instant.
  Output control(const ReferenceSample& ref, std::span<const NeighbourError> neighbours) const;

  /// Eq (10) over dt [s], with the acceleration `accel` held (exact for a double integrator).
  void advance(const Vec3& accel, double dt) {
    x_bar_ += v_bar_ * dt + 0.5 * dt * dt * accel;
    v_bar_ += accel * dt;
  }

 private:
  Params p_;
  double b_;
  Vec3 x_bar_;
  Vec3 v_bar_;
};

}  // namespace hfc::agents
