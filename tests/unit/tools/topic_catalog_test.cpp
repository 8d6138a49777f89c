#include "tools/topic_catalog.hpp"

#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "common/dds/topic_names.hpp"

namespace hfc::tools {
namespace {

TEST(TopicCatalog, ListsFivePerUavTopicsPerUavAndTheFourSharedOnes) {
  // Given a swarm of 6 UAVs, when its topics are listed, then there are 5 x 6 + 4 of them: the plant's
  // telemetry and status, and dds.batched_lockstep's state and command batches, are the topics shared
  // by every UAV.
  const auto topics = known_topics(6);
  ASSERT_EQ(topics.size(), 34u);
  EXPECT_EQ(topics.front().name, "hfc/state/uav1");
  EXPECT_EQ(topics.back().name, "hfc/plant/status");
}

TEST(TopicCatalog, MapsEachTopicToItsTypeAndTheProfileItIsReadWith) {
  const struct {
    const char* name;
    TopicKind kind;
    const char* type;
    const std::string& profile;
    int uav;
  } cases[] = {
      {"hfc/state/uav3", TopicKind::kState, "hfc::msg::UavState", dds::kLockstepProfile, 3},
      {"hfc/command/uav6", TopicKind::kCommand, "hfc::msg::MotorCommand", dds::kLockstepProfile, 6},
      {"hfc/virtual_error/uav1", TopicKind::kVirtualError, "hfc::msg::VirtualError", dds::kErrorProfile, 1},
      // The record topics are read BEST_EFFORT: an observer never holds the KEEP_ALL writers' histories.
      {"hfc/diagnostics/uav2", TopicKind::kDiagnostics, "hfc::msg::AgentDiagnosticsBatch", kObserveRecordProfile, 2},
      {"hfc/plant/telemetry", TopicKind::kTelemetry, "hfc::msg::PlantTelemetryBatch", kObserveRecordProfile, 0},
      {"hfc/agent/status/uav5", TopicKind::kAgentStatus, "hfc::msg::AgentStatus", dds::kStatusProfile, 5},
      {"hfc/plant/status", TopicKind::kPlantStatus, "hfc::msg::PlantStatus", dds::kStatusProfile, 0},
      {"hfc/state/batch", TopicKind::kStateBatch, "hfc::msg::UavStateBatch", dds::kLockstepBatchProfile, 0},
      {"hfc/command/batch", TopicKind::kCommandBatch, "hfc::msg::MotorCommandBatch", dds::kLockstepBatchProfile, 0},
  };
  for (const auto& c : cases) {
    const auto t = find_topic(c.name, 6);
    ASSERT_TRUE(t) << c.name;
    EXPECT_EQ(t->name, c.name);
    EXPECT_EQ(t->kind, c.kind) << c.name;
    EXPECT_EQ(t->type, c.type) << c.name;
    EXPECT_EQ(t->profile, c.profile) << c.name;
    EXPECT_EQ(t->uav_id, c.uav) << c.name;
  }
}

TEST(TopicCatalog, ReadsWithProfilesThatConfigDdsDefinesAsReaderProfiles) {
  // Given the profiles file every hfc program loads, each profile the catalog names is a data_reader there.
  std::ifstream f(std::string(HFC_SOURCE_DIR) + "/config/dds/hfc_profiles.xml");
  ASSERT_TRUE(f) << "config/dds/hfc_profiles.xml";
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const auto& t : known_topics(2))
    EXPECT_NE(xml.find("<data_reader profile_name=\"" + t.profile + "\">"), std::string::npos) << t.name << ": " << t.profile;
}

TEST(TopicCatalog, UsesTheNamesOfTopicNamesHpp) {
  // Every name the nodes use is known, and every known name is one the nodes use.
  for (int id = 1; id <= 4; ++id) {
    EXPECT_TRUE(find_topic(dds::state_topic(id), 4));
    EXPECT_TRUE(find_topic(dds::command_topic(id), 4));
    EXPECT_TRUE(find_topic(dds::virtual_error_topic(id), 4));
    EXPECT_TRUE(find_topic(dds::diagnostics_topic(id), 4));
    EXPECT_TRUE(find_topic(dds::agent_status_topic(id), 4));
  }
  for (const auto& t : known_topics(4)) EXPECT_TRUE(find_topic(t.name, 4)) << t.name;
}

TEST(TopicCatalog, RefusesUnknownNamesAndUavIdsOutsideTheSwarm) {
  for (const char* bad : {"", "hfc/state", "hfc/state/uav", "hfc/state/uav0", "hfc/state/uav7", "hfc/state/uav03",
                          "hfc/state/uav3x", "hfc/state/uav-1", "hfc/state/uav+3", "hfc/state/uav 3", "hfc/command",
                          "hfc/plant/status/", "HFC/PLANT/STATUS", "hfc/diagnostics", "hfc/agent/status", "hfc/agent/status/uav7", "hfc/state/uav99999999999999999999", "rt/chatter"})
    EXPECT_FALSE(find_topic(bad, 6)) << bad;
}

TEST(TopicCatalog, DescribesThePatternsForTheUnknownTopicMessage) {
  const std::string d = describe_known_topics(6);
  EXPECT_NE(d.find("hfc/state/uav<i>  (hfc::msg::UavState, i = 1..6)"), std::string::npos) << d;
  EXPECT_NE(d.find("hfc/plant/status  (hfc::msg::PlantStatus)"), std::string::npos) << d;
  EXPECT_NE(describe_known_topics(1).find("i = 1)"), std::string::npos);
}

}  // namespace
}  // namespace hfc::tools
