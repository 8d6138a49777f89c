#include "common/saturation.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc {
namespace {

constexpr double kTau = 0.5, kPsi = 0.05;  // tau_bar_e, psi_bar_e of Section 4

TEST(Saturation, ClipsAtTheLimitEq11) {
  EXPECT_DOUBLE_EQ(saturate(0.3, 0.2), 0.2);
  EXPECT_DOUBLE_EQ(saturate(-0.3, 0.2), -0.2);
  EXPECT_DOUBLE_EQ(saturate(0.1, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(saturate(0.2, 0.2), 0.2);
  const Vec3 v = saturate(Vec3(1.0, -1.0, 0.05), 0.2);
  EXPECT_EQ(v, Vec3(0.2, -0.2, 0.05));
}

TEST(SmoothProjection, IsIdentityInsideTauEq16) {
  EXPECT_DOUBLE_EQ(smooth_projection(0.3, kTau, kPsi), 0.3);
  EXPECT_DOUBLE_EQ(smooth_projection(-0.5, kTau, kPsi), -0.5);
  EXPECT_DOUBLE_EQ(smooth_projection(0.5, kTau, kPsi), 0.5);
}

TEST(SmoothProjection, MatchesHandValuesOutsideTauEq16) {
  // e = 0.6: 0.5 + 0.05 (1 - exp(-2)) = 0.5 + 0.05 * 0.8646647167633873
  EXPECT_NEAR(smooth_projection(0.6, kTau, kPsi), 0.54323323583816936, 1e-15);
  EXPECT_NEAR(smooth_projection(-0.6, kTau, kPsi), -0.54323323583816936, 1e-15);
  // Bounded by tau + psi.
  EXPECT_NEAR(smooth_projection(100.0, kTau, kPsi), 0.55, 1e-15);
  EXPECT_NEAR(smooth_projection(-100.0, kTau, kPsi), -0.55, 1e-15);
}

TEST(SmoothProjection, IsContinuousWithContinuousSlopeAtPlusMinusTau) {
  for (double sign : {1.0, -1.0}) {
    const double e = sign * kTau;
    EXPECT_NEAR(smooth_projection(e + sign * 1e-9, kTau, kPsi), smooth_projection(e - sign * 1e-9, kTau, kPsi),
                2.1e-9);
    EXPECT_NEAR(smooth_projection_slope(e + sign * 1e-9, kTau, kPsi), 1.0, 1e-7);
    EXPECT_DOUBLE_EQ(smooth_projection_slope(e, kTau, kPsi), 1.0);
  }
}

TEST(SmoothProjectionSlope, MatchesHandValuesAndFiniteDifferences) {
  // Eq (17): exp((tau - e)/psi) = exp(-2) at e = 0.6.
  EXPECT_NEAR(smooth_projection_slope(0.6, kTau, kPsi), 0.1353352832366127, 1e-15);
  EXPECT_NEAR(smooth_projection_slope(-0.6, kTau, kPsi), 0.1353352832366127, 1e-15);
  EXPECT_DOUBLE_EQ(smooth_projection_slope(0.2, kTau, kPsi), 1.0);
  // Independent check: central differences of Eq (16).
  for (double e : {-0.9, -0.55, -0.2, 0.0, 0.45, 0.52, 0.8}) {
    const double h = 1e-6;
    const double fd = (smooth_projection(e + h, kTau, kPsi) - smooth_projection(e - h, kTau, kPsi)) / (2 * h);
    EXPECT_NEAR(smooth_projection_slope(e, kTau, kPsi), fd, 1e-6) << "e = " << e;
  }
}

TEST(SmoothProjection, WorksElementWiseOnVectors) {
  const Vec3 e(0.6, 0.1, -0.6);
  const Vec3 p = smooth_projection(e, kTau, kPsi);
  EXPECT_NEAR(p(0), 0.54323323583816936, 1e-15);
  EXPECT_DOUBLE_EQ(p(1), 0.1);
  EXPECT_NEAR(p(2), -0.54323323583816936, 1e-15);
}

}  // namespace
}  // namespace hfc
