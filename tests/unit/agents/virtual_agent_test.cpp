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

TEST(VirtualAgent, UsesTheSlopeOfEq17OnDeltaV) {
  // Given e_x beyond tau_e, the delta_bar_v term is weighted by S_bar_d = exp((tau - e)/psi).
  VirtualAgent::Params p;
  const VirtualAgent va(p, 1.0, Vec3(0.6, 0, 0), Vec3(0.02, 0, 0));
  const auto out = va.control(still_reference(), {});
  const double e = 0.6, slope = std::exp((0.5 - e) / 0.05);
  const double s_bar = 0.02 + 2.0 * (0.5 + 0.05 * (1.0 - std::exp((0.5 - e) / 0.05)));
  EXPECT_NEAR(out.s_bar(0), s_bar, 1e-15);
  EXPECT_NEAR(out.u_nom(0), -1.0 * s_bar - 2.0 * slope * 0.02 - 1.5 * 0.6, 1e-15);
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
