#include "agents/lockstep_batch_link.hpp"

#include <utility>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "agents/agent_messages.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "idl/hfcPubSubTypes.h"

namespace hfc::agents {

namespace fdds = eprosima::fastdds::dds;

namespace {
// Depth of state-batch dispatches in this thread: an agent's own write of its virtual error can run a
// neighbour's listener (intra-process delivery) inside the dispatch, and that neighbour's pass must
// leave its command to the dispatch's one batch.
thread_local int dispatching = 0;
}  // namespace

LockstepBatchLink::LockstepBatchLink(dds::Participant& participant, std::shared_ptr<spdlog::logger> log)
    : participant_(participant), log_(std::move(log)) {
  state_reader_ = participant_.reader<msg::UavStateBatchPubSubType>(dds::kStateBatchTopic, dds::kLockstepBatchProfile);
  command_writer_ =
      participant_.writer<msg::MotorCommandBatchPubSubType>(dds::kCommandBatchTopic, dds::kLockstepBatchProfile);
  listener_.data = [this](fdds::DataReader* r) { on_data(r); };
  dds::listen({state_reader_}, &listener_);
}

LockstepBatchLink::~LockstepBatchLink() {
  dds::stop_listening({state_reader_});
  participant_.remove(state_reader_);
  participant_.remove(command_writer_);
}

void LockstepBatchLink::attach(int uav_id, Sink* sink) {
  std::lock_guard<std::mutex> lock(sinks_mutex_);
  sinks_[uav_id] = sink;
}

void LockstepBatchLink::detach(int uav_id) {
  std::lock_guard<std::mutex> lock(sinks_mutex_);
  sinks_.erase(uav_id);
}

void LockstepBatchLink::on_data(fdds::DataReader* r) {
  // Every UAV's states arrive here; each attached agent gets its own, in the order they came.
  std::map<int, std::vector<StateSample>> per_uav;
  fdds::SampleInfo info;
  for (msg::UavStateBatch b; r->take_next_sample(&b, &info) == ReturnCode_t::RETCODE_OK;)
    if (info.valid_data)
      for (const msg::UavState& m : b.states()) per_uav[m.uav_id()].push_back(state_from_msg(m));
  {
    std::lock_guard<std::mutex> lock(sinks_mutex_);
    ++dispatching;
    for (auto& [uav, states] : per_uav)
      if (auto it = sinks_.find(uav); it != sinks_.end()) it->second->on_states(std::move(states));
    --dispatching;
  }
  flush();
}

void LockstepBatchLink::put(const msg::MotorCommand& command) {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.commands().push_back(command);
}

void LockstepBatchLink::flush() {
  if (dispatching > 0) return;
  std::lock_guard<std::mutex> lock(pending_mutex_);
  write_pending();
}

void LockstepBatchLink::write_pending() {
  if (pending_.commands().empty()) return;
  dds::write(command_writer_, pending_, *log_);
  pending_.commands().clear();
}

bool LockstepBatchLink::state_matched() const {
  fdds::SubscriptionMatchedStatus st;
  state_reader_->get_subscription_matched_status(st);
  return st.current_count >= 1;
}

bool LockstepBatchLink::command_matched() const {
  fdds::PublicationMatchedStatus st;
  command_writer_->get_publication_matched_status(st);
  return st.current_count >= 1;
}

}  // namespace hfc::agents
