#include "plant/swarm_plant.hpp"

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

}  // namespace
}  // namespace hfc::plant
