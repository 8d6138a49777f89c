#pragma once
// DDS topic names of hfc (types in idl/hfc.idl).  One state, command, virtual-error, diagnostics and
// agent-status topic per UAV: an agent's readers are exactly its graph edges, and each topic has one
// legitimate writer, so DDS Security can grant each agent its own topics only (docs/security.md).
#include <string>

namespace hfc::dds {

inline std::string state_topic(int uav_id) { return "hfc/state/uav" + std::to_string(uav_id); }
inline std::string virtual_error_topic(int uav_id) { return "hfc/virtual_error/uav" + std::to_string(uav_id); }
inline std::string command_topic(int uav_id) { return "hfc/command/uav" + std::to_string(uav_id); }
inline std::string diagnostics_topic(int uav_id) { return "hfc/diagnostics/uav" + std::to_string(uav_id); }
inline std::string agent_status_topic(int uav_id) { return "hfc/agent/status/uav" + std::to_string(uav_id); }
/// dds.batched_lockstep: every UAV's state in one sample, and one command sample per agent process.
inline const std::string kStateBatchTopic = "hfc/state/batch";
inline const std::string kCommandBatchTopic = "hfc/command/batch";
inline const std::string kTelemetryTopic = "hfc/plant/telemetry";
inline const std::string kPlantStatusTopic = "hfc/plant/status";

// Endpoint profile names in config/dds/hfc_profiles.xml.
inline const std::string kLockstepProfile = "hfc_lockstep";
inline const std::string kLockstepBatchProfile = "hfc_lockstep_batch";
inline const std::string kErrorProfile = "hfc_error";
inline const std::string kRecordProfile = "hfc_record";
inline const std::string kStatusProfile = "hfc_status";

}  // namespace hfc::dds
