#pragma once
// DDS adapter of one UAV's controller (hfc_agent): its readers' samples become AgentLockstep's events,
// and its decisions become samples.  The protocol (start-up, steps, repair, end, cut-off, rejoin) is
// AgentLockstep's (agents/agent_lockstep.hpp); when to rebuild a cut-off node is RebuildPolicy's.  It
// contains no control math and no protocol rule.
// (Fast DDS 2.9.1's discovery server can keep a participant whose lease expired during a cut without its
// endpoints, so that nothing ever matches them again: hence a new participant after a cut; docs/dds.md.)
#include <atomic>
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "agents/rebuild_policy.hpp"
#include "scenario/scenario.hpp"

namespace hfc::dds {
class Participant;
}

namespace hfc::agents {

class LockstepBatchLink;

class AgentNode {
 public:
  struct Options {
    int uav_id = 1;              ///< 1-based
    bool expect_monitor = true;  ///< wait for a monitor to match before READY, and publish diagnostics
    bool rebuilt = false;        ///< replaces a node that was cut off: its start-up timeouts ask for another
    /// An agent container's participant, which this node shares with the container's other agents and
    /// does not own (its own endpoints only); null: a participant of its own, named agent-<uav_id>.
    dds::Participant* shared = nullptr;
    /// Set by the container when one of its agents was cut off: run() then ends with kRebuild, so that
    /// the shared participant can be rebuilt.  Null: never.
    const std::atomic<bool>* rebuild_all = nullptr;
    /// dds.batched_lockstep: the shared participant's link (agents/lockstep_batch_link.hpp), which
    /// carries this agent's states and commands; null: a link of its own (on its own participant).
    LockstepBatchLink* batch_link = nullptr;
  };

  /// Creates every DDS entity; throws std::runtime_error naming what failed.
  AgentNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log);
  ~AgentNode();

  /// run()'s result when this node is cut off from the plant: build a new node and run it.
  static constexpr int kRebuild = -1;

  /// Runs until the plant's final step (0), a stop request (130), a failure (1, or 4 for a timeout) or
  /// a cut-off (kRebuild, also when options.rebuild_all is set).
  int run(const std::atomic<bool>& stop);

  /// Control steps this node has run.
  std::uint64_t steps() const;

  /// Before a rebuild: waits, as `policy` says, until this host's DDS interface is up.  False when the
  /// policy gives up or on a stop request.
  static bool wait_for_interface(const Scenario& scenario, RebuildPolicy& policy, const std::atomic<bool>& stop,
                                 spdlog::logger& log);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfc::agents
