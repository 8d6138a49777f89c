#include "plant/swarm_plant.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/scenario_loader.hpp"

namespace hfc::plant {
namespace {

TEST(SwarmPlant, StartsAtTheConfiguredPositionsAndRefusesNonFiniteCommands) {
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  SwarmPlant plant(s.plant_params());
  ASSERT_EQ(plant.size(), 6);
  EXPECT_EQ(plant.state(0).position(), Vec3(4, 1, 0));
  EXPECT_EQ(plant.state(2).position(), Vec3(-2, -4, 0));
  std::vector<Vec4> u(6, Vec4::Constant(5.0));
  ASSERT_TRUE(plant.step(u));
  EXPECT_EQ(plant.step_index(), 1);
  const UavState before = plant.state(1);
  u[1](2) = std::nan("");
  EXPECT_FALSE(plant.step(u));
  EXPECT_EQ(plant.step_index(), 1);  // state left at t_k
  EXPECT_EQ(plant.state(1).x, before.x);
}

TEST(SwarmPlant, IntegratingInChunksThenCommittingIsOneStep) {
  const Scenario s = load_scenario(std::string(HFC_SOURCE_DIR) + "/config/paper.yaml");
  SwarmPlant whole(s.plant_params()), parts(s.plant_params());
  std::vector<Vec4> u(6, Vec4::Constant(5.0));
  for (int k = 0; k < 50; ++k) {
    u[static_cast<size_t>(k % 6)](k % 4) += 0.1;
    ASSERT_TRUE(whole.step(u));
    ASSERT_TRUE(parts.integrate(3, 6, u));  // in any order
    ASSERT_TRUE(parts.integrate(0, 3, u));
    EXPECT_EQ(parts.step_index(), k);  // nothing moves before the commit
    parts.commit();
    ASSERT_EQ(parts.step_index(), whole.step_index());
    for (int i = 0; i < 6; ++i) ASSERT_EQ(parts.state(i).x, whole.state(i).x) << "step " << k << " UAV " << i + 1;
  }
  // A non-finite share reports it; without a commit the state stays at t_k.
  const UavState before = parts.state(4);
  u[4](0) = std::nan("");
  EXPECT_TRUE(parts.integrate(0, 3, u));
  EXPECT_FALSE(parts.integrate(3, 6, u));
  EXPECT_EQ(parts.state(4).x, before.x);
}

}  // namespace
}  // namespace hfc::plant
