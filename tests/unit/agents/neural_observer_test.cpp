#include "agents/neural_observer.hpp"

#include <initializer_list>
#include <tuple>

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

// Two steps of Eqs (21)-(23) on two axes (x and roll), with every gain distinct so that a swapped gain,
// a flipped eta_2 leakage sign or a changed update order moves a pinned number.  The numbers were
// derived by hand below and re-checked with an independent numpy transcription of the paper's formulas.
//
//   lambda = 1.5, c = 0.8, k = 0.6, eta_1 = 2, eta_2 = 2.5, t_step = 0.1, x_hat(0) = v_hat(0) = 0, W_hat(0) = 0.
//   Only axes 0 (x) and 3 (roll) are non-zero; below "(a, b)" is (axis 0, axis 3).
//   phi = [x; v] in R^12, so phi's non-zero rows are 0, 3 (from x) and 6, 9 (from v).
//
//   Step 1: x = (0.2, 0.2), v = (0, 0.1):  x_tilde = (0.2, 0.2), v_tilde = (0, 0.1),
//           s_tilde_1 = v_tilde + 1.5 x_tilde = (0.3, 0.4), ||s_tilde_1|| = 0.5,
//           phi_1: rows 0, 3, 9 = 0.2, 0.2, 0.1 (phi_1 . phi_1 = 0.09).
//           W_hat_1 = W_hat_0 + dt (eta_1 phi_1 s_1^T - eta_2 ||s_1|| W_hat_0) = 0.2 phi_1 s_1^T:
//             rows 0 and 3 = (0.012, 0.016), row 9 = (0.006, 0.008)   [columns 0 and 3].
//   Step 2: the measurement sits at x_tilde = (0.1, 0.1), v_tilde = (-0.45, 0.25) from the prediction:
//           s_tilde_2 = (-0.45 + 0.15, 0.25 + 0.15) = (-0.3, 0.4), ||s_tilde_2|| = 0.5,
//           W_hat_2 = (1 - dt eta_2 ||s_2||) W_hat_1 + dt eta_1 phi_2 s_2^T = 0.875 W_hat_1 + 0.2 phi_2 s_2^T.
//           With the leakage sign flipped the factor would be 1.125 instead of 0.875.
constexpr double kDt = 0.1;

NeuralObserver::Params eq23_params(D discretisation) {
  NeuralObserver::Params p;
  p.lambda = 1.5;
  p.c = 0.8;
  p.k = 0.6;
  p.eta1 = 2.0;
  p.eta2 = 2.5;
  p.discretisation = discretisation;
  return p;
}

Vec6 axes_x_roll(double x, double roll) {
  Vec6 v = Vec6::Zero();
  v(0) = x;
  v(3) = roll;
  return v;
}

// Expects exactly the entries listed (row, column, value) to be non-zero in W_hat.
void expect_weights(const Mat12x6& W, std::initializer_list<std::tuple<int, int, double>> nonzero) {
  Mat12x6 expected = Mat12x6::Zero();
  for (const auto& [r, c, value] : nonzero) expected(r, c) = value;
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(W(r, c), expected(r, c), 1e-15) << "W_hat(" << r << ", " << c << ")";
}

TEST(NeuralObserver, SemiImplicitUpdatesWeightsFirstAndLeaksWithMinusEta2ByHand) {
  // Given the semi-implicit scheme (W_hat first, then the estimate with W_hat(k+1), then v_hat, then x_hat
  // with the new v_hat) and the step-1 measurement above,
  NeuralObserver obs(eq23_params(D::kSemiImplicit), kDt, Vec6::Zero(), Vec6::Zero());
  // When update() runs, Then W_hat_1 = 0.2 phi_1 s_1^T already enters Eq (22):
  //   W_hat_1^T phi_1 = 0.2 (phi_1 . phi_1) s_1 = 0.018 (0.3, 0.4) = (0.0054, 0.0072),
  //   w_hat_1 = (0.0054, 0.0072) + 1.5 (0, 0.1) + 0.8 (0.3, 0.4) + 0.6 (0.2, 0.2) = (0.3654, 0.5972).
  //   (Estimating before updating W_hat would give (0.36, 0.59).)
  const auto e1 = obs.update(axes_x_roll(0.2, 0.2), axes_x_roll(0.0, 0.1));
  EXPECT_NEAR(e1.s_tilde(0), 0.3, 1e-15);
  EXPECT_NEAR(e1.s_tilde(3), 0.4, 1e-15);
  EXPECT_NEAR(e1.w_hat(0), 0.3654, 1e-14);
  EXPECT_NEAR(e1.w_hat(3), 0.5972, 1e-14);
  expect_weights(obs.state().W_hat, {{0, 0, 0.012}, {0, 3, 0.016}, {3, 0, 0.012}, {3, 3, 0.016},
                                     {9, 0, 0.006}, {9, 3, 0.008}});
  // When advanced with the known input a = (0.5, 1) - w_hat_1 = (0.1346, 0.4028),
  // Then v_hat_1 = dt (a + w_hat_1) = (0.05, 0.1) and x_hat_1 = dt v_hat_1 = (0.005, 0.01)
  // (x_hat with the old v_hat = 0 would stay at 0).
  obs.advance(axes_x_roll(0.1346, 0.4028));
  EXPECT_NEAR(obs.state().v_hat(0), 0.05, 1e-15);
  EXPECT_NEAR(obs.state().v_hat(3), 0.1, 1e-15);
  EXPECT_NEAR(obs.state().x_hat(0), 0.005, 1e-15);
  EXPECT_NEAR(obs.state().x_hat(3), 0.01, 1e-15);
  // When the step-2 measurement x = x_hat_1 + (0.1, 0.1) = (0.105, 0.11), v = v_hat_1 + (-0.45, 0.25)
  // = (-0.4, 0.35) arrives (phi_2: rows 0, 3, 6, 9 = 0.105, 0.11, -0.4, 0.35),
  // Then W_hat_2 = 0.875 W_hat_1 + 0.2 phi_2 s_2^T, with 0.2 phi_2 s_2^T = 0.2 phi_2 (-0.3, 0.4):
  //   (0,0) = 0.875 * 0.012 - 0.2 * 0.105 * 0.3 = 0.0105 - 0.0063 = 0.0042    (flipped leakage: 0.0072)
  //   (0,3) = 0.014 + 0.0084 = 0.0224,  (3,0) = 0.0105 - 0.0066 = 0.0039,  (3,3) = 0.014 + 0.0088 = 0.0228
  //   (6,0) = 0.024,  (6,3) = -0.032,  (9,0) = 0.00525 - 0.021 = -0.01575,  (9,3) = 0.007 + 0.028 = 0.035
  const auto e2 = obs.update(axes_x_roll(0.105, 0.11), axes_x_roll(-0.4, 0.35));
  EXPECT_NEAR(e2.s_tilde(0), -0.3, 1e-15);
  EXPECT_NEAR(e2.s_tilde(3), 0.4, 1e-15);
  expect_weights(obs.state().W_hat, {{0, 0, 0.0042}, {0, 3, 0.0224}, {3, 0, 0.0039}, {3, 3, 0.0228},
                                     {6, 0, 0.024}, {6, 3, -0.032}, {9, 0, -0.01575}, {9, 3, 0.035}});
  // And w_hat_2 = W_hat_2^T phi_2 + 1.5 v_tilde + 0.8 s_tilde + 0.6 x_tilde:
  //   axis 0: (0.000441 + 0.000429 - 0.0096 - 0.0055125) + (-0.675 - 0.24 + 0.06) = -0.0142425 - 0.855 = -0.8692425
  //   axis 3: (0.002352 + 0.002508 + 0.0128 + 0.01225) + (0.375 + 0.32 + 0.06) = 0.02991 + 0.755 = 0.78491
  EXPECT_NEAR(e2.w_hat(0), -0.8692425, 1e-14);
  EXPECT_NEAR(e2.w_hat(3), 0.78491, 1e-14);
}

TEST(NeuralObserver, ForwardEulerLeaksTheWeightsWithMinusEta2ByHand) {
  // Given forward Euler (Eq 23 evaluated with W_hat(k) and s_tilde(k), in advance()) and the same two
  // measurements relative to the prediction as above:
  NeuralObserver obs(eq23_params(D::kForwardEuler), kDt, Vec6::Zero(), Vec6::Zero());
  // Step 1: W_hat_0 = 0 so w_hat_1 = 1.5 (0, 0.1) + 0.8 (0.3, 0.4) + 0.6 (0.2, 0.2) = (0.36, 0.59);
  // the known input (0.14, 0.41) makes v_hat_1 = dt (0.5, 1) = (0.05, 0.1); x_hat_1 = x_hat_0 + dt v_hat_0 = 0;
  // W_hat_1 = 0.2 phi_1 s_1^T as above.
  const auto e1 = obs.update(axes_x_roll(0.2, 0.2), axes_x_roll(0.0, 0.1));
  EXPECT_NEAR(e1.w_hat(0), 0.36, 1e-14);
  EXPECT_NEAR(e1.w_hat(3), 0.59, 1e-14);
  obs.advance(axes_x_roll(0.14, 0.41));
  EXPECT_NEAR(obs.state().v_hat(0), 0.05, 1e-15);
  EXPECT_NEAR(obs.state().v_hat(3), 0.1, 1e-15);
  EXPECT_EQ(obs.state().x_hat, Vec6::Zero());
  expect_weights(obs.state().W_hat, {{0, 0, 0.012}, {0, 3, 0.016}, {3, 0, 0.012}, {3, 3, 0.016},
                                     {9, 0, 0.006}, {9, 3, 0.008}});
  // Step 2: x = (0.1, 0.1), v = (-0.4, 0.35): s_tilde_2 = (-0.3, 0.4), ||s_tilde_2|| = 0.5,
  // phi_2: rows 0, 3, 6, 9 = 0.1, 0.1, -0.4, 0.35.  W_hat_2 = 0.875 W_hat_1 + 0.2 phi_2 s_2^T:
  //   (0,0) = (3,0) = 0.0105 - 0.006 = 0.0045    (flipped leakage: 0.0135 - 0.006 = 0.0075)
  //   (0,3) = (3,3) = 0.014 + 0.008 = 0.022,  (6,0) = 0.024,  (6,3) = -0.032,
  //   (9,0) = 0.00525 - 0.021 = -0.01575,  (9,3) = 0.007 + 0.028 = 0.035
  const auto e2 = obs.update(axes_x_roll(0.1, 0.1), axes_x_roll(-0.4, 0.35));
  EXPECT_NEAR(e2.s_tilde(0), -0.3, 1e-15);
  EXPECT_NEAR(e2.s_tilde(3), 0.4, 1e-15);
  obs.advance(Vec6::Zero());
  expect_weights(obs.state().W_hat, {{0, 0, 0.0045}, {0, 3, 0.022}, {3, 0, 0.0045}, {3, 3, 0.022},
                                     {6, 0, 0.024}, {6, 3, -0.032}, {9, 0, -0.01575}, {9, 3, 0.035}});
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
