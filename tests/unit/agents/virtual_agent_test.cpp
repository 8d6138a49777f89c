#include "agents/virtual_agent.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

ReferenceSample still_reference(const Vec3& accel = Vec3::Zero()) {
  ReferenceSample r;
  r.acceleration = accel;
  return r;
}

TEST(VirtualAgent, ComputesEqs14To18ByHand) {
  // Given x_bar = [0.1, 0, 0], v_bar = 0, a still reference with d2x^d/dt2 = [0.01, 0, 0], b_i = 1 and
  // one neighbour with delta_bar_x = [0.05, 0, 0]:
  //   e_x = (1 + 1) 0.1 - 0.05 = 0.15, e_v = 0, s_bar = 0 + 2 * 0.15 = 0.3,
  //   u_nom = 0.01 - 1 * 0.3 - 2 * 1 * 0 - 1.5 * 0.1 = -0.44,
  //   u_bar = S_bar(-0.44, 0.19, 0.01) = 0.01 (exp(-25) - 1) - 0.19.
  const VirtualAgent va(VirtualAgent::Params{}, 1.0, Vec3(0.1, 0, 0), Vec3::Zero());
  const std::vector<NeighbourError> n{{1.0, {Vec3(0.05, 0, 0), Vec3::Zero()}}};
  const auto out = va.control(still_reference(Vec3(0.01, 0, 0)), n);
  EXPECT_NEAR(out.e_x(0), 0.15, 1e-15);
  EXPECT_NEAR(out.s_bar(0), 0.3, 1e-15);
  EXPECT_NEAR(out.u_nom(0), -0.44, 1e-15);
  EXPECT_NEAR(out.u_bar(0), 0.01 * (std::exp(-25.0) - 1.0) - 0.19, 1e-15);
  EXPECT_NEAR(out.accel(0), out.u_bar(0), 1e-15);  // |u_bar| < U_M: Eq (11) inactive
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.u_bar.tail<2>(), Eigen::Vector2d::Zero());
}

TEST(VirtualAgent, UsesTheSlopeOfEq17AtEBarXOnDeltaBarV) {
  // The nominal law's term is lambda_bar diag(S_bar_d(e_bar_x)) delta_bar_v: the slope is taken at the
  // local formation error e_bar_x and multiplies the agent's own delta_bar_v.  Pick a pinning b_i = 0.5 and
  // one neighbour (a_ij = 1) so that e_bar_x != delta_bar_x (they even sit on different branches of Eq (16))
  // and e_bar_v != delta_bar_v.  Defaults: tau_e = 0.5, psi_e = 0.05, c = 1, lambda = 2, k = 1.5.
  //   own delta_bar_x = (0.4, -0.3, 0), delta_bar_v = (0.02, -0.04, 0); neighbour (-0.05, 0.3, 0), (0.1, 0.02, 0).
  //   Eq (14): e_bar = (1 + 0.5) own - neighbour:  e_bar_x = (0.65, -0.75, 0),  e_bar_v = (-0.07, -0.08, 0).
  //   x: S_bar = 0.5 + 0.05 (1 - e^-3) = 0.55 - 0.05 e^-3,   S_bar_d = e^-3   (|delta_bar_x| < tau_e: slope 1)
  //      s_bar = -0.07 + 2 S_bar = 1.03 - 0.1 e^-3
  //      u_nom = -s_bar - 2 e^-3 (0.02) - 1.5 (0.4) = -1.63 + 0.06 e^-3
  //   y: S_bar = 0.05 (e^-5 - 1) - 0.5 = -0.55 + 0.05 e^-5,  S_bar_d = e^-5
  //      s_bar = -0.08 + 2 S_bar = -1.18 + 0.1 e^-5
  //      u_nom = -s_bar - 2 e^-5 (-0.04) - 1.5 (-0.3) = 1.63 - 0.02 e^-5
  // With the slope on e_bar_v instead, u_nom_x = -1.63 + 0.24 e^-3; with the slope at delta_bar_x,
  // u_nom_x = -1.67 + 0.1 e^-3; with k_bar e_bar_x, u_nom_x = -2.005 + 0.06 e^-3.
  const VirtualAgent va(VirtualAgent::Params{}, 0.5, Vec3(0.4, -0.3, 0), Vec3(0.02, -0.04, 0));
  const std::vector<NeighbourError> n{{1.0, {Vec3(-0.05, 0.3, 0), Vec3(0.1, 0.02, 0)}}};
  const auto out = va.control(still_reference(), n);
  EXPECT_NEAR(out.e_x(0), 0.65, 1e-15);
  EXPECT_NEAR(out.e_x(1), -0.75, 1e-15);
  EXPECT_NEAR(out.e_v(0), -0.07, 1e-15);
  EXPECT_NEAR(out.e_v(1), -0.08, 1e-15);
  EXPECT_NEAR(out.s_bar(0), 1.03 - 0.1 * std::exp(-3.0), 1e-14);
  EXPECT_NEAR(out.s_bar(1), -1.18 + 0.1 * std::exp(-5.0), 1e-14);
  EXPECT_NEAR(out.u_nom(0), -1.63 + 0.06 * std::exp(-3.0), 1e-14);
  EXPECT_NEAR(out.u_nom(1), 1.63 - 0.02 * std::exp(-5.0), 1e-14);
  EXPECT_NEAR(out.u_nom(2), 0.0, 1e-15);
}

TEST(VirtualAgent, SaturatesInputAtUMax) {
  VirtualAgent::Params p;
  p.tau_u = 0.5;  // projection wider than U_M: Eq (11) must clip
  const VirtualAgent va(p, 1.0, Vec3(50, -50, 10), Vec3::Zero());
  const auto out = va.control(still_reference(), {});
  EXPECT_DOUBLE_EQ(out.accel.cwiseAbs().maxCoeff(), p.u_max);
  EXPECT_GT(out.u_bar.cwiseAbs().maxCoeff(), p.u_max);
}

TEST(VirtualAgent, AdvanceIsTheExactDoubleIntegrator) {
  VirtualAgent va(VirtualAgent::Params{}, 1.0, Vec3(1, 2, 3), Vec3(0.1, 0, -0.2));
  for (int k = 0; k < 1000; ++k) va.advance(Vec3(0.05, -0.1, 0.0), 1e-3);
  // x = x0 + v0 t + a t^2 / 2 at t = 1.
  EXPECT_NEAR(va.x_bar()(0), 1.0 + 0.1 + 0.025, 1e-12);
  EXPECT_NEAR(va.x_bar()(1), 2.0 - 0.05, 1e-12);
  EXPECT_NEAR(va.x_bar()(2), 3.0 - 0.2, 1e-12);
  EXPECT_NEAR(va.v_bar()(0), 0.15, 1e-12);
}

TEST(VirtualAgent, ATwoAgentRingConvergesToTheReference) {
  // Theorem 1 on a small case: two agents that hear each other, b = 1, a moving reference.
  std::vector<VirtualAgent> agents{{VirtualAgent::Params{}, 1.0, Vec3(2, -1, 0), Vec3::Zero()},
                                   {VirtualAgent::Params{}, 1.0, Vec3(-1, 1, 0.5), Vec3::Zero()}};
  auto ref = [](double t) {
    ReferenceSample r;
    r.position = Vec3(0.1 * t, 0, 0.5);
    r.velocity = Vec3(0.1, 0, 0);
    return r;
  };
  const double dt = 1e-3;
  for (int k = 0; k < 120000; ++k) {
    const double t = k * dt;
    const VirtualError e0 = agents[0].error(ref(t)), e1 = agents[1].error(ref(t));
    const std::vector<NeighbourError> n0{{1.0, e1}}, n1{{1.0, e0}};
    const auto o0 = agents[0].control(ref(t), n0), o1 = agents[1].control(ref(t), n1);
    agents[0].advance(o0.accel, dt);
    agents[1].advance(o1.accel, dt);
  }
  EXPECT_LT(agents[0].error(ref(120.0)).delta_x_bar.norm(), 1e-4);
  EXPECT_LT(agents[1].error(ref(120.0)).delta_x_bar.norm(), 1e-4);
}

}  // namespace
}  // namespace hfc::agents
