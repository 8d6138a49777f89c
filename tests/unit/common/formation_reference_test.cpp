#include "common/formation_reference.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(FormationReference, MatchesEq46AtTimeZero) {
  const FormationReference::Params p;  // r 3, w 0.08, pi/3, z0 0.5, climb 0.15
  const ReferenceSample r1 = FormationReference(p, 1).at(0.0);
  EXPECT_NEAR(r1.position(0), 3.0, 1e-15);
  EXPECT_NEAR(r1.position(1), 0.0, 1e-15);
  EXPECT_NEAR(r1.position(2), 0.5, 1e-15);
  EXPECT_NEAR(r1.velocity(0), 0.0, 1e-15);
  EXPECT_NEAR(r1.velocity(1), 0.24, 1e-15);  // r w
  EXPECT_NEAR(r1.velocity(2), 0.15, 1e-15);
  EXPECT_NEAR(r1.acceleration(0), -0.0192, 1e-15);  // -r w^2
  const ReferenceSample r2 = FormationReference(p, 2).at(0.0);
  EXPECT_NEAR(r2.position(0), 1.5, 1e-14);                 // 3 cos(pi/3)
  EXPECT_NEAR(r2.position(1), 2.598076211353316, 1e-14);   // 3 sin(pi/3)
}

TEST(FormationReference, DerivativesMatchFiniteDifferences) {
  const FormationReference ref(FormationReference::Params{}, 4);
  const double t = 37.3, h = 1e-5;
  const ReferenceSample a = ref.at(t - h), b = ref.at(t), c = ref.at(t + h);
  EXPECT_TRUE(((c.position - a.position) / (2 * h)).isApprox(b.velocity, 1e-8));
  EXPECT_LT(((c.velocity - a.velocity) / (2 * h) - b.acceleration).norm(), 1e-9);
  EXPECT_NEAR(b.position(2), 0.5 + 0.15 * t, 1e-12);
}

TEST(FormationReference, OffsetShiftsPositionOnly) {
  // Given the paper's reference with dphi = 0 and UAV 3's offset d_3 = (1, -2, 0.5)
  FormationReference::Params p;
  p.phase_step = 0.0;
  p.offset = Vec3(1.0, -2.0, 0.5);
  FormationReference::Params centre_params;
  centre_params.phase_step = 0.0;
  // When it is sampled at t = 10 s
  const ReferenceSample r = FormationReference(p, 3).at(10.0);
  const ReferenceSample centre = FormationReference(centre_params, 3).at(10.0);
  // Then the position is the circle's point plus d_3 (hand values: a = w t = 0.8 rad), and the velocity and
  // acceleration are the circle's
  EXPECT_NEAR(r.position(0), 3.0 * 0.6967067093471654 + 1.0, 1e-12);   // 3 cos(0.8) + 1
  EXPECT_NEAR(r.position(1), 3.0 * 0.7173560908995228 - 2.0, 1e-12);   // 3 sin(0.8) - 2
  EXPECT_NEAR(r.position(2), 0.5 + 1.5 + 0.5, 1e-12);                  // z0 + c t + 0.5
  EXPECT_EQ(r.velocity, centre.velocity);
  EXPECT_EQ(r.acceleration, centre.acceleration);
}

}  // namespace
}  // namespace hfc
