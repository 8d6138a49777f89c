#include "agents/neural_observer.hpp"

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

using D = NeuralObserver::Discretisation;

TEST(NeuralObserver, EstimateAtStartIsZeroAndFollowsEq22) {
  // x_hat = x, v_hat = v, W_hat = 0: u_hat = 0.  Then with a known offset:
  // x_tilde = 0.1, v_tilde = 0.2 -> s_tilde = 0.2 + 2 * 0.1 = 0.4, u_hat = 2 * 0.2 + 4 * 0.4 + 4 * 0.1 = 2.4.
  NeuralObserver obs(NeuralObserver::Params{}, 1e-3, Vec6::Zero(), Vec6::Zero());
  EXPECT_EQ(obs.update(Vec6::Zero(), Vec6::Zero()).w_hat, Vec6::Zero());
  NeuralObserver obs2(NeuralObserver::Params{}, 1e-3, Vec6::Zero(), Vec6::Zero());
  const auto e = obs2.update(Vec6::Constant(0.1), Vec6::Constant(0.2));
  EXPECT_NEAR(e.s_tilde(0), 0.4, 1e-15);
  EXPECT_NEAR(e.w_hat(0), 2.4, 1e-15);
}

TEST(NeuralObserver, NormCappedActivationEqualsIdentityBelowTheCap) {
  NeuralObserver::Params p;
  p.activation = NeuralObserver::Activation::kNormCapped;
  p.phi_max = 10.0;
  const NeuralObserver obs(p, 1e-3, Vec6::Zero(), Vec6::Zero());
  Vec6 x = Vec6::Zero(), v = Vec6::Zero();
  x(2) = 3.0;
  v(0) = 4.0;
  Vec12 expected = Vec12::Zero();
  expected(2) = 3.0;
  expected(6) = 4.0;
  EXPECT_EQ(obs.activation(x, v), expected);
  x(2) = 30.0;  // ||phi|| = sqrt(916): scaled to 10
  EXPECT_NEAR(obs.activation(x, v).norm(), 10.0, 1e-12);
  EXPECT_NEAR(obs.activation(x, v)(2) / obs.activation(x, v)(6), 7.5, 1e-12);
}

class NeuralObserverConverges : public testing::TestWithParam<D> {};

TEST_P(NeuralObserverConverges, OnAKnownConstantDisturbance) {
  // Given a body held still at x0 by a known input that cancels a constant unknown w
  // (x'' = a + w with a = -w), When the observer runs for 30 s, Then w_hat -> w (Theorem 2).
  const double dt = 1e-3;
  NeuralObserver::Params p;
  p.discretisation = GetParam();
  Vec6 x0;
  x0 << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0;
  Vec6 w;
  w << 0.3, -0.2, 0.1, 0.05, -0.02, 0.01;
  NeuralObserver obs(p, dt, x0, Vec6::Zero());
  NeuralObserver::Estimate e;
  for (int k = 0; k < 30000; ++k) {
    e = obs.update(x0, Vec6::Zero());
    obs.advance(-w);
  }
  EXPECT_LT((e.w_hat - w).norm(), 1e-6);
  EXPECT_LT(e.x_tilde.norm(), 1e-6);
  EXPECT_LT(e.s_tilde.norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllDiscretisations, NeuralObserverConverges,
                         testing::Values(D::kForwardEuler, D::kHeldRk4, D::kExtrapolatedRk4, D::kSemiImplicit,
                                         D::kPredictedRk4));

TEST(NeuralObserver, TracksASinusoidalDisturbanceOnAMovingBody) {
  // Given a body moving at constant velocity with w(t) = 0.5 sin(0.3 t) on every axis and the known
  // input cancelling nothing, When observed for 60 s, Then |w_hat - w| is small at the end.
  const double dt = 1e-3;
  NeuralObserver obs(NeuralObserver::Params{}, dt, Vec6::Zero(), Vec6::Constant(0.1));
  Vec6 x = Vec6::Zero(), v = Vec6::Constant(0.1);
  NeuralObserver::Estimate e;
  double err = 0.0;
  for (int k = 0; k < 60000; ++k) {
    const double t = k * dt;
    const Vec6 w = Vec6::Constant(0.5 * std::sin(0.3 * t));
    e = obs.update(x, v);
    if (t > 50.0) err = std::max(err, (e.w_hat - w).norm());
    // exact motion under the held known input -w(t_k) and the true w(t)
    const Vec6 a_known = -Vec6::Constant(0.5 * std::sin(0.3 * t));
    obs.advance(a_known);
    const double t1 = t + dt;
    // integrate x'' = a_known + w(t) exactly over the step
    const double c0 = std::cos(0.3 * t), c1 = std::cos(0.3 * t1), s0 = std::sin(0.3 * t), s1 = std::sin(0.3 * t1);
    const double dv = 0.5 * (-(c1 - c0) / 0.3) - 0.5 * s0 * dt;
    const double dx = 0.5 * (-(s1 - s0) / 0.09 + c0 * dt / 0.3) - 0.25 * s0 * dt * dt;
    x += Vec6::Constant(dx) + v * dt;
    v += Vec6::Constant(dv);
  }
  EXPECT_LT(err, 2e-3);
}

}  // namespace
}  // namespace hfc::agents
