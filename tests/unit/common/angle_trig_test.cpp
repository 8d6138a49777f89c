#include "common/angle_trig.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(AngleTrig, ShiftedEqualsDirectEvaluationToRounding) {
  const Vec3 angles(0.3, -1.2, 2.9);
  const AngleTrig base = AngleTrig::of(angles);
  for (const Vec3& d : {Vec3(1e-4, -2e-4, 3e-5), Vec3(9e-3, -9e-3, 0.0), Vec3(0.05, -0.7, 1.5)}) {
    const AngleTrig s = base.shifted(d);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.s(k), std::sin(angles(k) + d(k)), 1e-15);
      EXPECT_NEAR(s.c(k), std::cos(angles(k) + d(k)), 1e-15);
    }
  }
}

}  // namespace
}  // namespace hfc
