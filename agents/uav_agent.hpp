#pragma once
// One UAV's agent, whatever carries its data: the controller (Eqs 10-43), its in-neighbour filter, and
// the state-link policy.  The in-process runner and the DDS agent adapter both run this class, so
// they decide identically under faults.
//
// State-link policy:
//   - A lost state sample (injected drop, or none in time) is replaced by the observer's prediction
//     (UavController::predicted_state()), so the loop keeps running on dead reckoning.
//   - When samples resume after a gap longer than FaultsConfig::resync_after, the prediction has
//     drifted by metres.  The controller restarts from the measurement as at k = 0: the virtual agent
//     from the measured position (so the low level starts with delta_x_p = 0 and the saturated plan,
//     Eqs 10-18, brings the UAV back into formation), the observer with W_hat = 0 (so the jump never
//     enters the adaptation law, Eq 23), the differentiators and the introduction function (Eq 40).
//     Restarting only the observer is not enough: the metres of delta_x_p drive the sliding-mode
//     laws past the 30 deg envelope.
//   - The same restart follows a gap in the command link: while the plant holds an old command or
//     applies its failsafe (it says so with each state sample), the observer integrates an input that
//     was never applied (Eq 19), and W_hat adapts to that mismatch; once the gap exceeded
//     resync_after, the first applied command restarts the controller from the measurement.
//   - A restarted agent process constructs its UavAgent at the current step from the measured state:
//     everything restarts, the virtual agent too (its state died with the process), with W_hat = 0.
#include <cstdint>
#include <optional>
#include <vector>

#include "agents/neighbour_filter.hpp"
#include "agents/uav_controller.hpp"
#include "common/fault_model.hpp"
#include "common/formation_graph.hpp"

namespace hfc::agents {

class UavAgent {
 public:
  struct Params {
    UavController::Params controller;        ///< its uav_id and t_step are the agent's
    std::vector<InNeighbour> in_neighbours;  ///< row uav_id - 1 of the graph (Eq 10's a_ij)
    FaultsConfig faults;                     ///< injected faults (its state link, its in-edges) and resync_after
  };

  /// The controller starts at start_step from `initial`.
  UavAgent(const Params& p, const UavState& initial, std::int64_t start_step = 0);

  int id() const { return id_; }
  std::int64_t next_step() const { return controller_.next_step(); }
  VirtualError virtual_error() const { return controller_.virtual_error(); }
  const UavController& controller() const { return controller_; }
  NeighbourFilter& neighbours() { return filter_; }
  const NeighbourFilter& neighbours() const { return filter_; }

  /// The injected decision about the state sample of step k (call once per step, in step order).
  bool state_dropped(std::int64_t k) { return state_link_.dropped(k); }

  /// Runs step k with the measured state, or with the prediction when `measured` is null.
  /// previous_applied: the plant applied this agent's command of step k-1 (as the state sample says).
  UavController::Output step(std::int64_t k, const UavState* measured, bool previous_applied = true);

  struct Counts {
    LinkFaults::Counts state_injected;  ///< injected state-link drops
    std::uint64_t predicted_steps = 0;  ///< steps flown on the prediction
    std::uint64_t unapplied_steps = 0;  ///< steps whose command the plant did not apply
    std::uint64_t resyncs = 0;          ///< controller restarts after a long gap
  };
  Counts counts() const { return {state_link_.counts(), predicted_steps_, unapplied_steps_, resyncs_}; }

 private:
  int id_;
  UavController controller_;
  NeighbourFilter filter_;
  LinkFaults state_link_;
  std::int64_t resync_steps_;
  std::int64_t state_gap_ = 0;    ///< consecutive steps without a measurement
  std::int64_t command_gap_ = 0;  ///< consecutive steps whose command was not applied
  std::uint64_t predicted_steps_ = 0, unapplied_steps_ = 0, resyncs_ = 0;
};

}  // namespace hfc::agents
