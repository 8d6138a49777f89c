#pragma once
// The thread rule every DDS node shares around its protocol machine (AgentLockstep, PlantLockstep): the
// machine is polled from the DDS listener thread (a sample arrived) and from the main thread (timers),
// under one mutex, and the main thread sleeps until a wake-up or its planned time.  Pure: the node
// keeps one PollLatch under that mutex and wakes the main thread when file() says so.
//
//   latch   the first result that is not kContinue (exit, rebuild) is kept, and the machine is not
//           polled again: the main thread acts on it.
//   wake    the main thread is woken when the run ended, a record batch is due (only the main thread
//           writes records: a RELIABLE write may block), or the machine wants to be polled before the
//           main thread's planned wake-up.
//   plan    the main thread sleeps until the earliest of the machine's wake_at, now + max_wait (a safety
//           net for a notification DDS never delivers) and the record batch's deadline.
#include "common/lockstep_protocol.hpp"

namespace hfc {

template <class Result>
class PollLatch {
 public:
  /// Whether the machine may still be polled.
  bool ended() const { return ended_; }
  const Result& result() const { return result_; }

  /// Files one poll's result (ignored once ended).  True: wake the main thread.
  bool file(const Result& r, bool records_due) {
    if (ended_) return false;
    result_ = r;
    ended_ = r.outcome != decltype(r.outcome)::kContinue;
    return ended_ || records_due || r.wake_at < main_wake_at_;
  }

  /// The main thread's next wake-up, planned after its own poll at `now`.
  Seconds plan(Seconds now, Seconds max_wait, Seconds records_deadline) {
    Seconds w = result_.wake_at < now + max_wait ? result_.wake_at : now + max_wait;
    if (records_deadline < w) w = records_deadline;
    return main_wake_at_ = w;
  }
  Seconds main_wake_at() const { return main_wake_at_; }

 private:
  Result result_{};
  bool ended_ = false;
  Seconds main_wake_at_ = 0.0;
};

}  // namespace hfc
