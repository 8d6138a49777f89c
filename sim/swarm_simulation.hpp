#pragma once
// The whole closed loop in one process, with no DDS: the reference the multi-process DDS run must
// equal, with or without injected faults.  Each step follows the lockstep protocol of UavController:
//   1. every agent's virtual error for step k is collected (it was known at the end of step k-1);
//   2. each agent gets the plant's state at t_k, or, when the state link drops it, flies on its
//      observer's prediction; its in-neighbours' errors pass its NeighbourFilter (drops, delays,
//      staleness); it runs step k;
//   3. the CommandArbiter decides what the plant applies (the command, a held one, the failsafe), and
//      the plant integrates [t_k, t_{k+1}].
// The agent adapter, the plant adapter and this class use the same FaultModel, NeighbourFilter and
// CommandArbiter, so the DDS run decides exactly as this one does.
// The agents' steps of 2 and the airframes of 3 are independent of each other, and run on a StepPool of
// `threads`; the arbiter's decisions and the records are made in UAV order on the calling thread.  The
// files are the same for any number of threads.
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "agents/uav_agent.hpp"
#include "scenario/scenario.hpp"
#include "monitor/fault_report.hpp"
#include "monitor/record_builder.hpp"
#include "monitor/uav_record.hpp"
#include "plant/command_arbiter.hpp"
#include "plant/swarm_plant.hpp"
#include "sim/step_pool.hpp"

namespace hfc::sim {

class SwarmSimulation {
 public:
  /// threads: the StepPool's, the caller included (sim/step_pool.hpp, simulation_threads).
  explicit SwarmSimulation(const Scenario& scenario, int threads = 1);

  int threads() const { return pool_.threads(); }
  /// The pool the steps run on, for other per-UAV work between steps (the recorder's rows).
  StepPool& pool() { return pool_; }

  int size() const { return plant_.size(); }
  std::int64_t next_step() const { return plant_.step_index(); }
  const plant::SwarmPlant& plant() const { return plant_; }

  /// Runs one control step and fills records[i] for UAV i (records.size() == size()).
  /// Returns false with a message when the loop diverged (non-finite command or state).
  bool step(std::span<monitor::UavRecord> records, std::string& failure);

  /// Every injected event so far, and the plant's rejections.
  monitor::FaultReport fault_report() const;

 private:
  const Scenario& scenario_;
  plant::SwarmPlant plant_;
  plant::CommandArbiter arbiter_;
  std::vector<agents::UavAgent> agents_;
  std::vector<std::deque<agents::VirtualError>> history_;  ///< per UAV, the errors of the last steps
  std::int64_t history_depth_ = 1;
  std::vector<Vec4> applied_;
  std::vector<char> fresh_;  ///< the plant applied UAV i's own command last step
  std::vector<agents::UavController::Output> outputs_;  ///< of this step, per UAV
  std::vector<Vec6> w_true_;  ///< of this step, per UAV: the plant's true uncertainty (for the record)
  std::vector<char> finite_;  ///< per chunk of the plant's step: its states are finite
  StepPool pool_;
};

/// The controller's side of a record (monitor::build_record), from a step's output.
monitor::ControllerSide controller_side(const agents::UavController::Output& out);

monitor::UavStatus status_of(plant::CommandMode m);

}  // namespace hfc::sim
