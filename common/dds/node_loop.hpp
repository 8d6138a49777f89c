#pragma once
// The skeleton every DDS node shares: DDS listener callbacks (DDS threads) only file what they must and
// wake the main thread; the main thread waits for a wake-up or its protocol's next deadline, drains its
// readers into the pure protocol class, and polls it.  One implementation for the plant, the agents and
// the monitor.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "common/lockstep_protocol.hpp"

namespace hfc::dds {

/// Monotonic time in seconds (the protocol classes' clock, read only by the adapters).
inline Seconds monotonic_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Wake-ups from DDS threads to the main thread.
class Waker {
 public:
  void wake() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      woken_ = true;
    }
    cv_.notify_one();
  }
  /// Returns when woken or at `until` (monotonic_now() seconds), whichever is first.
  void wait_until(Seconds until) {
    const auto deadline = std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(until)));
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_until(lock, deadline, [this] { return woken_; });
    woken_ = false;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
};

/// A DataReaderListener that forwards to functions (set before the listener is attached).  Fast DDS
/// calls them with the reader's own mutex held: they must not take a lock the main thread holds while
/// it calls into DDS.
class ForwardingListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  std::function<void(eprosima::fastdds::dds::DataReader*)> data;
  /// The reader's matched writers changed: `matched`, whether it has any now.
  std::function<void(eprosima::fastdds::dds::DataReader*, bool matched)> matched;

  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    if (data) data(r);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* r,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& st) override {
    if (matched) matched(r, st.current_count > 0);
  }
};

/// Sets `listener` on every reader: last in a node's constructor, once every member a callback touches
/// exists.
inline void listen(const std::vector<eprosima::fastdds::dds::DataReader*>& readers,
                   eprosima::fastdds::dds::DataReaderListener* listener) {
  for (eprosima::fastdds::dds::DataReader* r : readers) r->set_listener(listener);
}
/// Takes the listener off every reader, which lets a callback in progress finish: first in a node's
/// destructor, before the participant and the members a callback touches go (under a backlog a callback
/// was once still running during destruction).
inline void stop_listening(const std::vector<eprosima::fastdds::dds::DataReader*>& readers) { listen(readers, nullptr); }

/// The position of `r` in `readers` (which of a node's readers a callback came from), -1 if none.
inline int index_of(const std::vector<eprosima::fastdds::dds::DataReader*>& readers,
                    const eprosima::fastdds::dds::DataReader* r) {
  for (size_t i = 0; i < readers.size(); ++i)
    if (readers[i] == r) return static_cast<int>(i);
  return -1;
}

}  // namespace hfc::dds
