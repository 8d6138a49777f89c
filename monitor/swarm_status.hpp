#pragma once
// What the monitor knows of the swarm from its status streams (PlantStatus, AgentStatus), as pure
// data: the plant's latest status, each agent's latest, and the latest of every generation of each
// agent, from which the `faults` key of summary.json and the console's edge table are built.  No DDS:
// the monitor node decodes the samples into these structs; the tests feed them directly.
//
//   generations  an agent is a (UAV id, pid, start step): a restarted process (a new pid) or a rebuilt
//                participant (a later start step) counts its faults from zero, so the report sums the
//                latest counts of every generation; a later status of one generation replaces its
//                earlier one (the counts are cumulative).
//   console      an edge is shown as its receiver's latest status says; before the receiver reports,
//                the graph's edges are listed with state UNKNOWN.
//   ids          a status for a UAV outside 1..n, or claiming another UAV than its topic's (only UAV i's
//                agent may write UAV i's status topic under DDS Security), is ignored (counted in ignored()).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "common/formation_graph.hpp"
#include "common/lockstep_protocol.hpp"
#include "monitor/console_snapshot.hpp"
#include "monitor/fault_report.hpp"

namespace hfc::monitor {

/// One AgentStatus, decoded.
struct AgentStatusSample {
  struct Edge {
    int from_uav = 0;
    double rate_hz = 0.0, age_s = -1.0;
    std::uint64_t drops = 0;
    EdgeState state = EdgeState::kUnknown;
    FaultReport::Edge faults;
  };
  int uav_id = 0;
  int topic_uav = 0;  ///< the status topic's UAV (each UAV has its own); 0: not known
  std::int64_t pid = 0, start_step = 0;
  AgentPhase phase = AgentPhase::kStarting;
  std::vector<Edge> edges;
  FaultReport::State state_link;
};

/// One PlantStatus, decoded.
struct PlantStatusSample {
  PlantPhase phase = PlantPhase::kWaiting;
  std::int64_t step = 0;
  std::string message;
  std::map<int, FaultReport::Command> commands;  ///< by UAV id
  std::uint64_t rejected[kCommandRejectReasons] = {};
};

class SwarmStatus {
 public:
  SwarmStatus(const FormationGraph& graph, std::uint64_t fault_seed);

  void on_plant(const PlantStatusSample& s) { plant_ = s; }
  /// False (and ignored) for a UAV id outside the graph, or other than its topic's.
  bool on_agent(const AgentStatusSample& s);

  const std::optional<PlantStatusSample>& plant() const { return plant_; }
  /// The latest status of UAV `uav`'s agent (of whichever generation sent last), if any.
  const AgentStatusSample* agent(int uav) const;
  std::uint64_t ignored() const { return ignored_; }

  /// summary.json's `faults`, as hfc_sim counts them.
  FaultReport fault_report() const;
  /// Every edge of the graph (receivers in order, then their in-neighbours), as its receiver reports it.
  std::vector<ConsoleSnapshot::Edge> edges() const;
  /// Commands rejected, and injected drops on every link, so far.
  std::uint64_t rejected() const;
  std::uint64_t injected() const;

 private:
  const FormationGraph& graph_;
  std::uint64_t seed_;
  std::optional<PlantStatusSample> plant_;
  std::map<int, AgentStatusSample> latest_;
  std::map<std::tuple<int, std::int64_t, std::int64_t>, AgentStatusSample> generations_;
  std::uint64_t ignored_ = 0;
};

}  // namespace hfc::monitor
