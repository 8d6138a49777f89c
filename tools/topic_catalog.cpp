#include "tools/topic_catalog.hpp"

#include <charconv>

#include "common/dds/topic_names.hpp"

namespace hfc::tools {
namespace {

struct PerUav {
  TopicKind kind;
  std::string prefix;  ///< the name without the UAV id, e.g. "hfc/state/uav"
  const char* type;
  const std::string& profile;
};

const std::vector<PerUav>& per_uav() {
  static const std::vector<PerUav> v{
      {TopicKind::kState, "hfc/state/uav", "hfc::msg::UavState", dds::kLockstepProfile},
      {TopicKind::kCommand, "hfc/command/uav", "hfc::msg::MotorCommand", dds::kLockstepProfile},
      {TopicKind::kVirtualError, "hfc/virtual_error/uav", "hfc::msg::VirtualError", dds::kErrorProfile},
      {TopicKind::kDiagnostics, "hfc/diagnostics/uav", "hfc::msg::AgentDiagnosticsBatch", kObserveRecordProfile},
      {TopicKind::kAgentStatus, "hfc/agent/status/uav", "hfc::msg::AgentStatus", dds::kStatusProfile},
  };
  return v;
}

std::vector<TopicInfo> shared_topics() {
  return {
      {dds::kStateBatchTopic, TopicKind::kStateBatch, "hfc::msg::UavStateBatch", dds::kLockstepBatchProfile, 0},
      {dds::kCommandBatchTopic, TopicKind::kCommandBatch, "hfc::msg::MotorCommandBatch", dds::kLockstepBatchProfile, 0},
      {dds::kTelemetryTopic, TopicKind::kTelemetry, "hfc::msg::PlantTelemetryBatch", kObserveRecordProfile, 0},
      {dds::kPlantStatusTopic, TopicKind::kPlantStatus, "hfc::msg::PlantStatus", dds::kStatusProfile, 0},
  };
}

std::string per_uav_name(const PerUav& p, int id) {
  switch (p.kind) {
    case TopicKind::kState: return dds::state_topic(id);
    case TopicKind::kCommand: return dds::command_topic(id);
    case TopicKind::kDiagnostics: return dds::diagnostics_topic(id);
    case TopicKind::kAgentStatus: return dds::agent_status_topic(id);
    default: return dds::virtual_error_topic(id);
  }
}

/// The UAV id of "uav<i>" text after a prefix: digits only, no leading zero, 1..n.
std::optional<int> uav_id(const std::string& digits, int n) {
  if (digits.empty() || digits.size() > 6 || digits[0] == '0') return std::nullopt;
  int id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size() || id < 1 || id > n) return std::nullopt;
  return id;
}

}  // namespace

std::vector<TopicInfo> known_topics(int swarm_size) {
  std::vector<TopicInfo> out;
  for (const PerUav& p : per_uav())
    for (int id = 1; id <= swarm_size; ++id) out.push_back({per_uav_name(p, id), p.kind, p.type, p.profile, id});
  for (TopicInfo& t : shared_topics()) out.push_back(std::move(t));
  return out;
}

std::optional<TopicInfo> find_topic(const std::string& name, int swarm_size) {
  for (const PerUav& p : per_uav()) {
    if (name.compare(0, p.prefix.size(), p.prefix) != 0) continue;
    const auto id = uav_id(name.substr(p.prefix.size()), swarm_size);
    if (!id) return std::nullopt;
    TopicInfo t{per_uav_name(p, *id), p.kind, p.type, p.profile, *id};
    if (t.name != name) return std::nullopt;  // topic_names.hpp spells it otherwise
    return t;
  }
  for (TopicInfo& t : shared_topics())
    if (t.name == name) return std::move(t);
  return std::nullopt;
}

std::string describe_known_topics(int swarm_size) {
  std::string s;
  const std::string ids = swarm_size == 1 ? "1" : "1.." + std::to_string(swarm_size);
  for (const PerUav& p : per_uav()) s += "  " + p.prefix + "<i>  (" + p.type + ", i = " + ids + ")\n";
  for (const TopicInfo& t : shared_topics()) s += "  " + t.name + "  (" + t.type + ")\n";
  return s;
}

}  // namespace hfc::tools
