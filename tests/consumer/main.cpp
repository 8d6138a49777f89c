// One control step of the Section 4 swarm with hfc's installed libraries: every agent's step 0 from the
// plant's initial states (its in-neighbours' errors delivered, as hfc_sim does), then one plant step.
// Prints each UAV's motor forces of step 0, which must equal hfc_sim's first timeseries.csv row.
// usage: hfc_consumer [SCENARIO]   (default: the installed paper.yaml)
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "agents/uav_agent.hpp"
#include "scenario/scenario_loader.hpp"
#include "plant/swarm_plant.hpp"

namespace {
std::string text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(HFC_DATA_DIR) + "/config/paper.yaml";
  try {
    const hfc::Scenario s = hfc::load_scenario(path);
    hfc::plant::SwarmPlant plant(s.plant_params());
    std::vector<hfc::agents::UavAgent> agents;
    for (int i = 0; i < s.size(); ++i) agents.emplace_back(s.agent_params(i), s.initial_state(i));
    std::vector<hfc::agents::VirtualError> errors;
    for (const auto& a : agents) errors.push_back(a.virtual_error());
    std::vector<hfc::Vec4> forces;
    for (int i = 0; i < s.size(); ++i) {
      auto& f = agents[static_cast<size_t>(i)].neighbours();
      for (size_t j = 0; j < f.size(); ++j) {
        const auto want = f.want(j, 0);
        if (want.step == 0 && !want.dropped) f.deliver(j, 0, errors[static_cast<size_t>(f.neighbour_id(j) - 1)]);
      }
      const hfc::UavState measured = plant.state(i);
      const auto out = agents[static_cast<size_t>(i)].step(0, &measured);
      if (!out.valid || !out.motor_forces.allFinite()) {
        std::fprintf(stderr, "hfc_consumer: UAV %d: no valid command at step 0\n", i + 1);
        return 1;
      }
      forces.push_back(out.motor_forces);
      std::printf("uav%d motor_forces %s %s %s %s\n", i + 1, text(out.motor_forces(0)).c_str(),
                  text(out.motor_forces(1)).c_str(), text(out.motor_forces(2)).c_str(), text(out.motor_forces(3)).c_str());
    }
    if (!plant.step(forces)) {
      std::fprintf(stderr, "hfc_consumer: the plant state is not finite after step 0\n");
      return 1;
    }
    std::printf("t = %s s after one step of %d UAVs\n", text(plant.time()).c_str(), s.size());
    return 0;
  } catch (const hfc::ConfigError& e) {
    for (const auto& m : e.messages()) std::fprintf(stderr, "hfc_consumer: %s\n", m.c_str());
    return 2;
  }
}
