#pragma once
// One DDS reader on one hfc topic, for `hfc_topic echo` and `hfc_topic hz`: its own participant (loopback
// or shared memory only, hfc::dds::Participant), the topic's IDL type, and the endpoint profile the
// topic's real readers use (tools/topic_catalog.hpp).  Every sample is handed to a callback in the
// listener thread, decoded or not, with the time it was received.  It only reads: it writes nothing a
// swarm could act on, but it is a matched reader like any other (see docs/tools.md).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "common/dds/participant.hpp"
#include "scenario/scenario.hpp"
#include "tools/sample_record.hpp"
#include "tools/topic_catalog.hpp"

namespace hfc::tools {

class TopicReader {
 public:
  struct Sample {
    Record record;                      ///< the decoded fields (empty unless `decode`)
    std::optional<std::int64_t> step;   ///< tools/sample_decoder.hpp step_of
    double received = 0.0;              ///< [s] since the epoch (system clock): when Fast DDS received it
    double sent = 0.0;                  ///< [s] since the epoch: the writer's source timestamp
  };
  /// Runs in a Fast DDS listener thread; samples of one reader arrive one call at a time, in order.
  using Callback = std::function<void(Sample&&)>;

  TopicReader(const Scenario& scenario, const TopicInfo& topic, bool decode, Callback on_sample);
  ~TopicReader();
  TopicReader(const TopicReader&) = delete;
  TopicReader& operator=(const TopicReader&) = delete;

  /// Writers matched now.
  int matched_writers() const;
  /// Deletes the reader and the participant; callbacks in progress finish first.  Idempotent.
  void close();

  class Listener;

 private:
  std::unique_ptr<Listener> listener_;          // outlives the participant, whose close() waits for it
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace hfc::tools
