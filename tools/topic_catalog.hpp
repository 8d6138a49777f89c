#pragma once
// The topics of an hfc swarm of N UAVs, by name: which IDL type each carries and which reader profile
// hfc_topic uses on it (config/dds/hfc_profiles.xml): the profile of the topic's real readers, except on
// the RELIABLE KEEP_ALL record topics, where an observer reads BEST_EFFORT (hfc_observe_record) so that
// it never holds samples in the writers' histories.  Pure: names only, no DDS.  The names come from
// common/dds/topic_names.hpp, so a renamed topic is renamed here too.
#include <optional>
#include <string>
#include <vector>

namespace hfc::tools {

/// hfc_topic's BEST_EFFORT reader profile of the record topics (diagnostics, telemetry).
inline const std::string kObserveRecordProfile = "hfc_observe_record";

/// What a topic carries (idl/hfc.idl).
enum class TopicKind {
  kState,          ///< hfc/state/uav<i>          UavState
  kCommand,        ///< hfc/command/uav<i>        MotorCommand
  kVirtualError,   ///< hfc/virtual_error/uav<i>  VirtualError
  kDiagnostics,    ///< hfc/diagnostics/uav<i>    AgentDiagnosticsBatch
  kTelemetry,      ///< hfc/plant/telemetry       PlantTelemetryBatch
  kAgentStatus,    ///< hfc/agent/status/uav<i>   AgentStatus
  kPlantStatus,    ///< hfc/plant/status          PlantStatus
  kStateBatch,     ///< hfc/state/batch           UavStateBatch      (dds.batched_lockstep)
  kCommandBatch,   ///< hfc/command/batch         MotorCommandBatch  (dds.batched_lockstep)
};

struct TopicInfo {
  std::string name;     ///< e.g. "hfc/state/uav3"
  TopicKind kind;
  std::string type;     ///< the DDS type name, e.g. "hfc::msg::UavState"
  std::string profile;  ///< the reader profile hfc_topic uses, e.g. "hfc_lockstep", "hfc_observe_record"
  int uav_id = 0;       ///< 1..N for the per-UAV topics, else 0
};

/// Every topic of a swarm of `swarm_size` UAVs: the per-UAV ones for UAV 1..N, then the shared ones.
std::vector<TopicInfo> known_topics(int swarm_size);

/// The topic called `name` in a swarm of `swarm_size` UAVs, or nullopt (unknown name, or a UAV id
/// outside 1..N, or a malformed one such as "uav03" or "uav3x").
std::optional<TopicInfo> find_topic(const std::string& name, int swarm_size);

/// "hfc/state/uav<i>" and the other names, one a line with their types: for the message that lists the
/// known topics after an unknown one.
std::string describe_known_topics(int swarm_size);

}  // namespace hfc::tools
