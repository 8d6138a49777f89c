#pragma once
// DDS adapter of one UAV's controller (hfc_agent).  It turns samples into core types, calls
// UavController, and publishes; it contains no control math.
//
// Lockstep protocol (identical to hfc_sim's order, so the two runs are equal):
//   start-up  publish the virtual error for step 0, wait until the plant and every in-neighbour are
//             matched, report READY
//   step k    on the plant's state for step k, wait for every in-neighbour's error for step k, run
//             UavController::step, publish the motor command and diagnostics for step k, then this
//             UAV's virtual error for step k + 1
//   end       on the plant's final state, report DONE and return 0
//   cut off   flying, no state for dds.rebuild_after, or only states saying that this agent's commands
//             do not reach the plant (UavState.agent_lost): report FAILED and return kRebuild.  The
//             caller builds a new node, with a new participant, which rejoins as a restarted agent does.
//             (Fast DDS 2.9.1's discovery server can keep a participant whose lease expired during a cut
//             without its endpoints, so that nothing ever matches them again: docs/dds.md.)
// Real-time mode does not wait for neighbours: it uses the newest error each has sent for a step <= k.
#include <atomic>
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "scenario/scenario.hpp"

namespace hfc::agents {

class AgentNode {
 public:
  struct Options {
    int uav_id = 1;              ///< 1-based
    bool expect_monitor = true;  ///< wait for a monitor to match before READY, and publish diagnostics
    bool rebuilt = false;        ///< replaces a node that was cut off: its start-up timeouts ask for another
  };

  /// Creates every DDS entity; throws std::runtime_error naming what failed.
  AgentNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log);
  ~AgentNode();

  /// run()'s result when this node is cut off from the plant: build a new node and run it.
  static constexpr int kRebuild = -1;

  /// Runs until the plant's final step (0), a stop request (130), a failure (1, or 4 for a timeout) or
  /// a cut-off (kRebuild).
  int run(const std::atomic<bool>& stop);

  /// Control steps this node has run.
  std::uint64_t steps() const;

  /// Before a rebuild: waits (at most dds.ready_timeout) until this host's DDS interface is up, since a
  /// participant built while it is down never communicates.  False on a timeout or a stop request.
  static bool wait_for_interface(const Scenario& scenario, const std::atomic<bool>& stop, spdlog::logger& log);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfc::agents
