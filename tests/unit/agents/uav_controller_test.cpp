#include "agents/uav_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

UavController::Params hover_params() {
  UavController::Params p;
  p.reference.radius = 0.0;
  p.reference.climb_rate = 0.0;
  p.reference.z0 = 0.0;  // x^d = 0 for all t
  return p;
}

TEST(UavController, DiagnosticsFlagsHaveOneBitPerLimit) {
  UavController::Diagnostics d;
  EXPECT_EQ(d.flags(), 0);
  bool UavController::Diagnostics::*limits[] = {
      &UavController::Diagnostics::virtual_saturated, &UavController::Diagnostics::zeta1_saturated,
      &UavController::Diagnostics::zeta2_saturated,   &UavController::Diagnostics::guidance_floored,
      &UavController::Diagnostics::tilt_limited,      &UavController::Diagnostics::motor_clipped};
  for (int b = 0; b < 6; ++b) {
    UavController::Diagnostics one;
    one.*limits[b] = true;
    EXPECT_EQ(one.flags(), 1 << b) << "limit " << b;
    d.*limits[b] = true;
  }
  EXPECT_EQ(d.flags(), 63);
}

TEST(UavController, CommandsExactHoverOnTheReference) {
  // Given a UAV at rest on a still reference, When step 0 runs, Then every error is zero and each motor
  // carries m g / 4 (Eq 31 with u_p = g_bar_p, Eq 43 with u_a = 0, the inverse of Eq 2).
  const auto p = hover_params();
  UavController c(p, UavState{});
  const auto out = c.step(0, UavState{}, {});
  ASSERT_TRUE(out.valid);
  EXPECT_NEAR(out.thrust, p.airframe.mass * 9.81, 1e-12);
  EXPECT_LT(out.tau.norm(), 1e-15);
  EXPECT_LT((out.motor_forces - Vec4::Constant(p.airframe.mass * 9.81 / 4)).norm(), 1e-12);
  EXPECT_EQ(c.next_step(), 1);
}

TEST(UavController, HandsTheObserverTheAppliedInputMinusGravity) {
  // Eq (19) with Eq (6): the observer's known input is u_i - g_bar_i, u_i = [g_p T; g_a tau],
  // g_bar_i = [0, 0, g, 0, 0, 0].
  // Given a forward-Euler observer (v_hat(k+1) = v_hat(k) + t_step (known + w_hat(k))) started on the
  // measured state, so that x_tilde = v_tilde = 0 and W_hat = 0 give w_hat(0) = 0, and a UAV at rest,
  // rolled by phi = 0.1 rad, yawed by psi = 0.2 rad and 1 m off the reference in x (so T != m g and every
  // tau_j != 0),
  auto p = hover_params();
  p.observer.discretisation = NeuralObserver::Discretisation::kForwardEuler;
  UavState s;
  s.x << 1.0, 0.0, 0.0, 0.1, 0.0, 0.2;
  UavController c(p, s);
  // When step 0 runs,
  const auto out = c.step(0, s, {});
  ASSERT_TRUE(out.valid);
  ASSERT_EQ(out.diag.w_hat, Vec6::Zero());
  ASSERT_GT(out.tau.cwiseAbs().minCoeff(), 1e-6);
  ASSERT_GT(std::abs(out.thrust - p.airframe.mass * 9.81), 1e-3);
  // Then the observer's predicted velocity is t_step (u - g_bar), with (roll 0.1, pitch 0, yaw 0.2)
  //   g_p = [cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi), cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi),
  //          cos(phi) cos(theta)] / m = [sin(0.1) sin(0.2), -sin(0.1) cos(0.2), cos(0.1)] / m,
  //   g_a = [R / J_x, R / J_y, v / J_z] = [0.29 / 1.25, 0.29 / 1.24, 0.051 / 2.5]   (Table 2, UAV 1),
  // and x_hat(1) = x + t_step v_hat(0) = x.
  const double m = 2.08, T = out.thrust, dt = p.t_step;
  Vec6 known;
  known << T * std::sin(0.1) * std::sin(0.2) / m, -T * std::sin(0.1) * std::cos(0.2) / m,
      T * std::cos(0.1) / m - 9.81, 0.29 / 1.25 * out.tau(0), 0.29 / 1.24 * out.tau(1), 0.051 / 2.5 * out.tau(2);
  const UavState predicted = c.predicted_state();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(predicted.v(i), dt * known(i), 1e-15) << "v_hat(" << i << ")";
  EXPECT_LT((predicted.x - s.x).norm(), 1e-15);
}

TEST(UavController, PublishesTheVirtualErrorForTheNextStep) {
  UavController::Params p;  // paper reference for UAV 1: x^d(0) = [3, 0, 0.5]
  UavState s;
  s.x.head<3>() = Vec3(4, 1, 0);
  UavController c(p, s);
  const VirtualError e0 = c.virtual_error();
  EXPECT_LT((e0.delta_x_bar - Vec3(1.0, 1.0, -0.5)).norm(), 1e-15);
  EXPECT_LT((e0.delta_v_bar - Vec3(0.0, -0.24, -0.15)).norm(), 1e-15);
  ASSERT_TRUE(c.step(0, s, {}).valid);
  const VirtualError e1 = c.virtual_error();  // at t = t_step
  EXPECT_NE(e1.delta_x_bar, e0.delta_x_bar);
}

TEST(UavController, RejectsBadInputWithoutAdvancing) {
  UavController c(UavController::Params{}, UavState{});
  EXPECT_EQ(c.step(5, UavState{}, {}).fault, UavController::Fault::kOutOfOrderStep);
  UavState bad;
  bad.v(4) = std::nan("");
  const auto out = c.step(0, bad, {});
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.fault, UavController::Fault::kNonFiniteMeasurement);
  const NeighbourError n{1.0, {Vec3(INFINITY, 0, 0), Vec3::Zero()}};
  EXPECT_EQ(c.step(0, UavState{}, std::span(&n, 1)).fault, UavController::Fault::kNonFiniteNeighbour);
  EXPECT_EQ(c.next_step(), 0);
  EXPECT_TRUE(c.step(0, UavState{}, {}).valid);
}

TEST(UavController, TocAndTscDifferOnlyInDifferentiatorAndIntroduction) {
  UavController::Params tsc, toc;
  toc.variant = Variant::kToc;
  EXPECT_EQ(zeta_params(tsc, 1).window_steps, 10);
  EXPECT_EQ(zeta_params(toc, 1).window_steps, 1);
  EXPECT_EQ(zeta_params(tsc, 2).delay_steps, 2);
  EXPECT_DOUBLE_EQ(zeta_params(toc, 2).limit, 0.1);
  UavState s;
  s.x.head<3>() = Vec3(4, 1, 0);
  UavController a(tsc, s), b(toc, s);
  const auto oa = a.step(0, s, {}), ob = b.step(0, s, {});
  EXPECT_NEAR(oa.diag.intro, 1.0 / (1.0 + std::exp(8.0)), 1e-15);
  EXPECT_DOUBLE_EQ(ob.diag.intro, 1.0);
}

TEST(UavController, ARestartedControllerStartsFromTheMeasuredState) {
  UavController::Params p;
  UavState s;
  s.x.head<3>() = Vec3(1, 2, 8);
  s.v.head<3>() = Vec3(0.1, 0.2, 0.15);
  UavController c(p, s, 20000);
  EXPECT_EQ(c.next_step(), 20000);
  const ReferenceSample ref = FormationReference(p.reference, 1).at(20.0);
  EXPECT_LT((c.virtual_error().delta_x_bar - (s.position() - ref.position)).norm(), 1e-14);
  const auto out = c.step(20000, s, {});
  ASSERT_TRUE(out.valid);
  EXPECT_NEAR(out.diag.intro, 1.0 / (1.0 + std::exp(8.0)), 1e-15);  // f_bar restarts
  EXPECT_EQ(out.diag.w_hat, Vec6::Zero());                         // W_hat = 0, x_hat = x
}

}  // namespace
}  // namespace hfc::agents
