#pragma once
// The whole closed loop in one process, with no DDS: the reference the multi-process DDS run must
// equal.  Each step follows the lockstep protocol of UavController:
//   1. every agent's virtual error for step k is collected (it was known at the end of step k-1);
//   2. each agent runs step k on the plant's state at t_k and its in-neighbours' errors;
//   3. the plant integrates [t_k, t_{k+1}] with every UAV's motor forces.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "agents/uav_controller.hpp"
#include "common/scenario.hpp"
#include "monitor/uav_record.hpp"
#include "plant/swarm_plant.hpp"

namespace hfc::sim {

class SwarmSimulation {
 public:
  explicit SwarmSimulation(const Scenario& scenario);

  int size() const { return plant_.size(); }
  std::int64_t next_step() const { return plant_.step_index(); }
  const plant::SwarmPlant& plant() const { return plant_; }

  /// Runs one control step and fills records[i] for UAV i (records.size() == size()).
  /// Returns false with a message when the loop diverged (non-finite command or state).
  bool step(std::span<monitor::UavRecord> records, std::string& failure);

 private:
  const Scenario& scenario_;
  plant::SwarmPlant plant_;
  std::vector<agents::UavController> controllers_;
  std::vector<agents::VirtualError> errors_;
  std::vector<agents::NeighbourError> neighbours_;
  std::vector<Vec4> commands_;
};

/// Fills the controller-side fields of a record from a step's output.
void fill_record(const agents::UavController::Output& out, monitor::UavRecord& r);

}  // namespace hfc::sim
