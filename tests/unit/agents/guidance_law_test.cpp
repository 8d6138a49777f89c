#include "agents/guidance_law.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace hfc::agents {
namespace {

const GuidanceLaw::Params kP{};

TEST(GuidanceLaw, PitchesTowardsAnXCommandAtZeroYaw) {
  // u = [1, 0, 9.81], psi^d = 0: phi^d = asin(0) = 0, theta^d = atan(1 / 9.81), T = m 9.81 when level.
  const auto g = GuidanceLaw::compute(kP, Vec3(1.0, 0.0, 9.81), 0.0, Vec3::Zero(), 2.0);
  EXPECT_NEAR(g.attitude_ref(0), 0.0, 1e-16);
  EXPECT_NEAR(g.attitude_ref(1), std::atan(1.0 / 9.81), 1e-15);
  EXPECT_NEAR(g.attitude_ref(2), 0.0, 1e-16);
  EXPECT_NEAR(g.thrust, 2.0 * 9.81, 1e-13);
  EXPECT_FALSE(g.floored);
}

TEST(GuidanceLaw, RollsForAnXCommandAtNinetyDegreesYaw) {
  // psi^d = pi/2: phi^d = asin(u_x / ||u||), theta^d = atan(u_y / u_z) = 0.
  const auto g = GuidanceLaw::compute(kP, Vec3(1.0, 0.0, 9.81), M_PI / 2, Vec3::Zero(), 2.0);
  EXPECT_NEAR(g.attitude_ref(0), std::asin(1.0 / std::sqrt(1.0 + 9.81 * 9.81)), 1e-15);
  EXPECT_NEAR(g.attitude_ref(1), 0.0, 1e-15);
}

TEST(GuidanceLaw, NegativeYCommandRollsPositive) {
  // phi^d = asin(-u_y / ||u||) at psi^d = 0.
  const auto g = GuidanceLaw::compute(kP, Vec3(0.0, -0.5, 9.81), 0.0, Vec3::Zero(), 2.0);
  EXPECT_NEAR(g.attitude_ref(0), std::asin(0.5 / std::sqrt(0.25 + 9.81 * 9.81)), 1e-15);
}

TEST(GuidanceLaw, ThrustUsesTheMassAndTheMeasuredTilt) {
  // Eq (31): T = m u_z / (cos(phi) cos(theta)), not Eq (43)'s u_z / (cos cos).
  const auto g = GuidanceLaw::compute(kP, Vec3(0.0, 0.0, 9.5), 0.0, Vec3(0.1, 0.2, 0.0), 2.1);
  EXPECT_NEAR(g.thrust, 2.1 * 9.5 / (std::cos(0.1) * std::cos(0.2)), 1e-12);
}

TEST(GuidanceLaw, FloorsADownwardCommandAndFlagsIt) {
  const auto g = GuidanceLaw::compute(kP, Vec3(0.5, 0.0, -3.0), 0.0, Vec3::Zero(), 2.0);
  EXPECT_TRUE(g.floored);
  EXPECT_NEAR(g.thrust, 2.0 * kP.min_vertical_accel, 1e-15);
  EXPECT_GT(g.attitude_ref(1), 0.0);  // still pitches towards +x, never flips
}


TEST(GuidanceLaw, BelowTheTiltLimitTheCommandIsEqThirtyOneUntouched) {
  // 15 deg commanded (tan 15 deg = 0.268 of u_z), limit 20 deg: Eq (31) exactly.
  const double ux = 9.81 * std::tan(15.0 * M_PI / 180.0);
  const auto g = GuidanceLaw::compute(kP, Vec3(ux, 0.0, 9.81), 0.0, Vec3::Zero(), 2.0);
  EXPECT_NEAR(g.attitude_ref(1), 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_FALSE(g.tilt_limited);
}

TEST(GuidanceLaw, LimitsTheTiltKeepingItsDirectionAndTheVerticalCommand) {
  // u = [6, 8, 9.81] asks for atan(10 / 9.81) = 45.5 deg of tilt towards (0.6, 0.8).  With the limit at
  // 20 deg the horizontal part becomes 9.81 tan 20 deg (3.57 m/s^2) in the same direction, so at
  // psi^d = 0: theta^d = atan(0.6 tan 20 deg), phi^d = asin(-0.8 h / ||[0.6 h, 0.8 h, 9.81]||), and
  // T = m u_z as before.
  GuidanceLaw::Params p;
  p.max_tilt = 20.0 * M_PI / 180.0;
  const auto g = GuidanceLaw::compute(p, Vec3(6.0, 8.0, 9.81), 0.0, Vec3::Zero(), 2.0);
  const double h = 9.81 * std::tan(p.max_tilt);
  EXPECT_TRUE(g.tilt_limited);
  EXPECT_NEAR(g.attitude_ref(1), std::atan(0.6 * h / 9.81), 1e-14);
  EXPECT_NEAR(g.attitude_ref(0), std::asin(-0.8 * h / std::sqrt(h * h + 9.81 * 9.81)), 1e-14);
  EXPECT_NEAR(g.thrust, 2.0 * 9.81, 1e-13);
  // The tilt of the limited command is the limit: the thrust axis leans max_tilt from vertical.
  const double tilt = std::acos(std::cos(g.attitude_ref(0)) * std::cos(g.attitude_ref(1)));
  EXPECT_NEAR(tilt, p.max_tilt, 1e-12);
}

TEST(GuidanceLaw, TheTiltLimitActsAboveTheFloorOfUz) {
  // A downward command is floored first (u_z = 0.1); the horizontal part is then limited against it.
  const auto g = GuidanceLaw::compute(kP, Vec3(0.5, 0.0, -3.0), 0.0, Vec3::Zero(), 2.0);
  EXPECT_TRUE(g.floored);
  EXPECT_TRUE(g.tilt_limited);
  EXPECT_NEAR(g.attitude_ref(1), kP.max_tilt, 1e-14);
}

}  // namespace
}  // namespace hfc::agents
