#pragma once
// When an agent cut off from the plant builds a new participant, and when it gives up: pure (no DDS,
// time passed in).  hfc_agent's main loop asks it; the tests drive it with a fake clock.
//
//   rebuild    a node that ends asking for a rebuild (AgentLockstep's kRebuild: no state for
//              rebuild_after) is replaced by a new participant, which rejoins as a restarted agent does.
//              A rebuild that fails to build counts as one that flew no step.  max_idle (3) rebuilt
//              participants in a row that flew no step mean the plant is not coming back: exit 4.
//   interface  before each rebuild, an interface with the bound address must be up (a participant
//              built while it is down never communicates): polled every 100 ms, at most ready_timeout,
//              then exit 4.
#include <cstdint>

#include "common/lockstep_protocol.hpp"

namespace hfc::agents {

class RebuildPolicy {
 public:
  static constexpr int kMaxIdle = 3;
  static constexpr Seconds kInterfacePoll = 0.1;  ///< [s]

  explicit RebuildPolicy(Seconds interface_timeout, int max_idle = kMaxIdle)
      : timeout_(interface_timeout), max_idle_(max_idle) {}

  /// A node asked to be rebuilt after flying `steps` control steps (0 also for one that failed to
  /// build).  True: build another; false: give up (max_idle in a row flew nothing).
  bool node_ended(std::uint64_t steps) {
    idle_ = steps > 0 ? 0 : idle_ + 1;
    waiting_since_ = -1.0;
    return idle_ < max_idle_;
  }
  /// Rebuilt participants in a row that flew no step.
  int idle() const { return idle_; }

  enum class Interface { kUp, kWait, kGiveUp };
  /// Before a rebuild, whether the interface is `up` at `now`: build (kUp), poll again after
  /// kInterfacePoll (kWait), or give up (kGiveUp: down for interface_timeout since the first kWait).
  Interface interface(bool up, Seconds now) {
    if (up) return Interface::kUp;
    if (waiting_since_ < 0.0) waiting_since_ = now;
    return now - waiting_since_ > timeout_ ? Interface::kGiveUp : Interface::kWait;
  }
  /// True once interface() has said kWait since the last node_ended() (the log says it is up again).
  bool waited() const { return waiting_since_ >= 0.0; }

 private:
  Seconds timeout_;
  int max_idle_;
  int idle_ = 0;
  Seconds waiting_since_ = -1.0;
};

}  // namespace hfc::agents
