#pragma once
// The `faults` key of summary.json: every injected event, counted per link, and every command the
// plant rejected, by reason.  Filled by the in-process runner from its filters and arbiter, and by the
// DDS monitor from the agents' and the plant's status, so the two runs report the same numbers.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/fault_model.hpp"
#include "common/formation_graph.hpp"

namespace hfc::monitor {

struct FaultReport {
  struct Link {
    std::uint64_t dropped_iid = 0, dropped_burst = 0, dropped_blackout = 0;
  };
  struct Edge : Link {
    std::uint64_t stale_steps = 0;  ///< steps the neighbour was out of Eq (14) at the receiver
  };
  struct State : Link {
    std::uint64_t predicted_steps = 0;  ///< steps the agent flew on its observer's prediction
    std::uint64_t resyncs = 0;          ///< controller restarts after a long gap
  };
  struct Command : Link {
    std::uint64_t held = 0, failsafe = 0;  ///< steps the plant held the last command / applied the failsafe
  };
  /// Every edge of the graph, and every UAV's command and state link, at zero (a complete report even
  /// before any count comes in).
  static FaultReport for_graph(std::uint64_t seed, const FormationGraph& graph);
  /// Adds one agent's counts for UAV `uav`: its in-edges (by the neighbour they come from) and its state
  /// link.  Counts add up, so a UAV whose agent restarted (a new process, or a rebuilt participant,
  /// each counting from zero) is reported over the whole run: call once per generation.
  void add_agent(int uav, const std::vector<std::pair<int, Edge>>& in_edges, const State& state);
  /// The plant's rejections by CommandReject (index 0, kNone, is not a reason).
  void set_rejected(const std::uint64_t (&by_reason)[kCommandRejectReasons]);

  std::uint64_t seed = 0;
  std::map<std::pair<int, int>, Edge> edges;  ///< (from j, to i)
  std::map<int, Command> command;             ///< by UAV id
  std::map<int, State> state;                  ///< by UAV id
  std::map<std::string, std::uint64_t> rejected;  ///< by reason

  /// summary.json's "faults": {seed, edges {"j->i": ...}, command {id: ...}, state {id: ...}, rejected}.
  nlohmann::ordered_json to_json() const;
};

}  // namespace hfc::monitor
