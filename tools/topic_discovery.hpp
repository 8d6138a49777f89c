#pragma once
// Watches a domain's discovery traffic for `hfc_topic list`: a participant with no endpoints of its own
// (loopback or shared memory only, hfc::dds::Participant) whose DomainParticipantListener files every
// discovered participant, writer and reader into a TopicTable.  The participant is created disabled and
// enabled only once the listener is attached, so no announcement arrives before it can be counted.
#include <memory>
#include <mutex>

#include "common/dds/participant.hpp"
#include "scenario/scenario.hpp"
#include "tools/topic_table.hpp"

namespace hfc::tools {

class TopicDiscovery {
 public:
  explicit TopicDiscovery(const Scenario& scenario);
  ~TopicDiscovery();
  TopicDiscovery(const TopicDiscovery&) = delete;
  TopicDiscovery& operator=(const TopicDiscovery&) = delete;

  /// What has been discovered so far.
  TopicTable::Rows snapshot() const;
  /// Participants discovered so far (excluding this one).
  std::size_t participants() const;

  class Listener;

 private:
  std::unique_ptr<Listener> listener_;  // outlives the participant, whose close() waits for callbacks
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace hfc::tools
