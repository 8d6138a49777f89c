#pragma once
// dds.batched_lockstep: the state and command streams of one agent participant's agents, batched
// (idl/hfc.idl).  The plant sends every UAV's states of a round as one UavStateBatch; this link's one
// reader hands each attached agent its own states, all in the listener's thread, and gathers the
// commands they answer with into one MotorCommandBatch, written when that dispatch ends.  A command
// produced anywhere else (an agent's main thread, a neighbour's error arriving) is written at the end of
// that agent's own pass.  Each agent stays its own agent: its own machine, virtual-error topic,
// in-neighbour readers, diagnostics and status; only the two lockstep streams are shared.
//
// Thread rules (as agents/agent_node.cpp's): the listener never waits for an agent's mutex (the agent's
// Sink does not either), and the commands wait for nothing but this link's own mutex, which nothing
// holds while it calls into an agent.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <spdlog/logger.h>

#include "agents/agent_lockstep.hpp"
#include "common/dds/node_loop.hpp"
#include "common/dds/participant.hpp"
#include "idl/hfc.h"

namespace hfc::agents {

class LockstepBatchLink {
 public:
  /// An agent of this link: receives its states, in the listener's thread.  It must not wait for its
  /// own mutex there (it hands them to its main thread when the mutex is busy).
  class Sink {
   public:
    virtual ~Sink() = default;
    virtual void on_states(std::vector<StateSample>&& states) = 0;
  };

  /// Creates the state batch reader and the command batch writer on `participant`, which must outlive
  /// the link.  Throws std::runtime_error naming what failed.
  LockstepBatchLink(dds::Participant& participant, std::shared_ptr<spdlog::logger> log);
  ~LockstepBatchLink();
  LockstepBatchLink(const LockstepBatchLink&) = delete;
  LockstepBatchLink& operator=(const LockstepBatchLink&) = delete;

  /// UAV `uav_id`'s states go to `sink` from now on (until detach).  Any thread.
  void attach(int uav_id, Sink* sink);
  /// No more states to UAV `uav_id`; a dispatch to it in progress finishes first.  Not from a Sink.
  void detach(int uav_id);

  /// Queues one command for the next batch.  Any thread.
  void put(const msg::MotorCommand& command);
  /// Writes the queued commands as one batch, unless the calling thread is dispatching a state batch
  /// (that dispatch writes them when it ends).
  void flush();

  /// Discovery: the state batch has a writer (the plant), the command batch a reader.
  bool state_matched() const;
  bool command_matched() const;

 private:
  void on_data(eprosima::fastdds::dds::DataReader* reader);
  void write_pending();  // under pending_mutex_

  dds::Participant& participant_;
  std::shared_ptr<spdlog::logger> log_;
  eprosima::fastdds::dds::DataReader* state_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* command_writer_ = nullptr;
  dds::ForwardingListener listener_;

  std::mutex sinks_mutex_;  // held by a dispatch, and by attach/detach
  std::map<int, Sink*> sinks_;

  std::mutex pending_mutex_;
  msg::MotorCommandBatch pending_;
};

}  // namespace hfc::agents
