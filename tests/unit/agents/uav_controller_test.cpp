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
