#include "tools/topic_reader.hpp"

#include <chrono>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "idl/hfcPubSubTypes.h"
#include "tools/sample_decoder.hpp"

namespace hfc::tools {

namespace fdds = eprosima::fastdds::dds;

class TopicReader::Listener : public fdds::DataReaderListener {
 public:
  Listener(bool decode, Callback cb) : decode_(decode), cb_(std::move(cb)) {}
  /// Takes and hands on every available sample of `reader` (a reader of type Data).
  virtual void drain(fdds::DataReader* reader) = 0;
  void on_data_available(fdds::DataReader* reader) override { drain(reader); }

 protected:
  bool decode_;
  Callback cb_;
};

namespace {

double seconds(const eprosima::fastrtps::rtps::Time_t& t) { return t.to_ns() * 1e-9; }

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

template <typename Data>
class TypedListener : public TopicReader::Listener {
 public:
  using Listener::Listener;
  void drain(fdds::DataReader* reader) override {
    // Batched takes: take_next_sample rescans the history on every call (common/dds/take.hpp).
    constexpr int32_t kBatch = 256;
    fdds::LoanableSequence<Data> data;
    fdds::SampleInfoSeq infos;
    while (reader->take(data, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
      for (fdds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data) continue;
        TopicReader::Sample s;
        s.received = seconds(infos[i].reception_timestamp);
        if (s.received <= 0.0) s.received = now_seconds();
        s.sent = seconds(infos[i].source_timestamp);
        s.step = step_of(data[i]);
        if (decode_) s.record = decode(data[i]);
        cb_(std::move(s));
      }
      reader->return_loan(data, infos);
    }
  }
};

template <typename PubSub, typename Data>
void make(dds::Participant& p, const TopicInfo& t, bool decode, TopicReader::Callback cb,
          std::unique_ptr<TopicReader::Listener>& listener, fdds::DataReader*& reader) {
  listener = std::make_unique<TypedListener<Data>>(decode, std::move(cb));
  reader = p.reader<PubSub>(t.name, t.profile, listener.get());
}

}  // namespace

TopicReader::TopicReader(const Scenario& scenario, const TopicInfo& topic, bool decode, Callback on_sample) {
  participant_ = std::make_unique<dds::Participant>(scenario.dds, scenario.size(), "hfc_topic");
  dds::Participant& p = *participant_;
  switch (topic.kind) {
    case TopicKind::kState: make<msg::UavStatePubSubType, msg::UavState>(p, topic, decode, on_sample, listener_, reader_); break;
    case TopicKind::kCommand:
      make<msg::MotorCommandPubSubType, msg::MotorCommand>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kVirtualError:
      make<msg::VirtualErrorPubSubType, msg::VirtualError>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kDiagnostics:
      make<msg::AgentDiagnosticsBatchPubSubType, msg::AgentDiagnosticsBatch>(p, topic, decode, on_sample, listener_,
                                                                             reader_);
      break;
    case TopicKind::kTelemetry:
      make<msg::PlantTelemetryBatchPubSubType, msg::PlantTelemetryBatch>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kAgentStatus:
      make<msg::AgentStatusPubSubType, msg::AgentStatus>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kPlantStatus:
      make<msg::PlantStatusPubSubType, msg::PlantStatus>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kStateBatch:
      make<msg::UavStateBatchPubSubType, msg::UavStateBatch>(p, topic, decode, on_sample, listener_, reader_);
      break;
    case TopicKind::kCommandBatch:
      make<msg::MotorCommandBatchPubSubType, msg::MotorCommandBatch>(p, topic, decode, on_sample, listener_, reader_);
      break;
  }
}

TopicReader::~TopicReader() { close(); }

void TopicReader::close() {
  if (participant_) participant_->close();
  reader_ = nullptr;
}

int TopicReader::matched_writers() const {
  if (!reader_) return 0;
  fdds::SubscriptionMatchedStatus st;
  reader_->get_subscription_matched_status(st);
  return st.current_count;
}

}  // namespace hfc::tools
