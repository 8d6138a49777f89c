#include "agents/smoothed_differentiator.hpp"

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

using Mode = SmoothedDifferentiator::Mode;
constexpr double kDt = 1e-3;

SmoothedDifferentiator::Params params(std::int64_t delay, std::int64_t window, Mode mode = Mode::kIntent,
                                      double limit = 0.2) {
  return {delay, window, limit, kDt, mode};
}

Vec3 ramp(std::int64_t k, double slope) { return Vec3::Constant(slope * k * kDt); }
Vec3 parabola(std::int64_t k, double c) { return Vec3::Constant(0.5 * c * (k * kDt) * (k * kDt)); }

TEST(SmoothedDifferentiator, OutputsZeroDuringTheDelay) {
  SmoothedDifferentiator d(params(2, 10));
  for (std::int64_t k = 0; k <= 2; ++k) EXPECT_EQ(d.update(k, ramp(k, 0.05)), Vec3::Zero()) << k;
  EXPECT_NE(d.update(3, ramp(3, 0.05)), Vec3::Zero());
}

TEST(SmoothedDifferentiator, TscReturnsTheTrueSlopeOfARamp) {
  // Algorithm 1, intended reading, t_diff = 10 t_step: the slope 0.05, from the first refresh on.
  SmoothedDifferentiator d(params(1, 10));
  for (std::int64_t k = 0; k < 100; ++k) {
    const Vec3 out = d.update(k, ramp(k, 0.05));
    if (k >= 2) {
      EXPECT_NEAR(out(0), 0.05, 1e-12) << k;
    }
  }
}

TEST(SmoothedDifferentiator, LiteralAlgorithm1ReturnsATenthOfTheSlope) {
  // As printed, zeta_in^- is overwritten on every call: one step's difference over t_diff.
  SmoothedDifferentiator d(params(1, 10, Mode::kLiteral));
  Vec3 out;
  for (std::int64_t k = 0; k <= 40; ++k) out = d.update(k, ramp(k, 0.05));
  EXPECT_NEAR(out(0), 0.005, 1e-12);
}

TEST(SmoothedDifferentiator, TscOnAParabolaRefreshesEveryWindowWithTheSecantSlope) {
  // x = c t^2 / 2: at refresh step k the secant over the last window is c (t_k - 5 t_step);
  // the value is held until the next multiple of 10.  (The refresh at k = 10 spans k = 2..10, since the
  // first refresh after the delay was at k = 2: c (10 + 2) / 2 t_step.)
  const double c = 0.05;
  SmoothedDifferentiator d(params(1, 10));
  for (std::int64_t k = 0; k <= 60; ++k) {
    const Vec3 out = d.update(k, parabola(k, c));
    if (k >= 10 && k < 20) {
      EXPECT_NEAR(out(0), c * 6 * kDt, 1e-12) << k;
    }
    if (k >= 20) {
      const std::int64_t refresh = (k / 10) * 10;
      EXPECT_NEAR(out(0), c * (refresh - 5) * kDt, 1e-12) << k;
    }
  }
}

TEST(SmoothedDifferentiator, SecondOrderTscOfAParabolaIsItsCurvature) {
  // zeta_1 = D(t_step, ...), zeta_2 = D(2 t_step, ..., zeta_1): Eq (39).
  const double c = 0.05;
  SmoothedDifferentiator d1(params(1, 10)), d2(params(2, 10, Mode::kIntent, 0.1));
  Vec3 z2;
  for (std::int64_t k = 0; k <= 100; ++k) z2 = d2.update(k, d1.update(k, parabola(k, c)));
  EXPECT_NEAR(z2(0), c, 1e-9);
}

TEST(SmoothedDifferentiator, TocBackwardDifferencesOfEqs32And33) {
  // t_diff = t_step: Eq (32) gives (x(t) - x(t - t_step)) / t_step for t > t_step, Eq (33) the same on zeta_1.
  const double c = 0.05;
  SmoothedDifferentiator d1(params(1, 1)), d2(params(2, 1, Mode::kIntent, 0.1));
  for (std::int64_t k = 0; k <= 50; ++k) {
    const Vec3 z1 = d1.update(k, parabola(k, c));
    const Vec3 z2 = d2.update(k, z1);
    if (k <= 1) {
      EXPECT_EQ(z1, Vec3::Zero());
    }
    if (k >= 2) {
      EXPECT_NEAR(z1(0), c * (k - 0.5) * kDt, 1e-12) << k;
    }
    if (k <= 2) {
      EXPECT_EQ(z2, Vec3::Zero());
    }
    if (k >= 4) {
      EXPECT_NEAR(z2(0), c, 1e-9) << k;
    }
  }
  SmoothedDifferentiator r(params(1, 1));
  for (std::int64_t k = 0; k <= 5; ++k) {
    const Vec3 z = r.update(k, ramp(k, 0.05));
    if (k >= 2) {
      EXPECT_NEAR(z(0), 0.05, 1e-12);
    }
  }
}

TEST(SmoothedDifferentiator, SaturatesAtZetaM) {
  SmoothedDifferentiator d(params(1, 10));
  Vec3 out;
  for (std::int64_t k = 0; k < 30; ++k) out = d.update(k, ramp(k, 1.0));
  EXPECT_DOUBLE_EQ(out(0), 0.2);
  EXPECT_TRUE(d.saturated());
}

}  // namespace
}  // namespace hfc::agents
