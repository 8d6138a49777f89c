#pragma once
// A mutex whose try_lock() fails, rather than being undefined, when the calling thread already holds it.
//
// An agent's DDS listener never waits for the agent's mutex: it try-locks and, when the mutex is busy,
// wakes the agent's main thread instead (agents/agent_node.cpp).  With intra-process delivery, agent i's
// own write of its virtual error runs its in-neighbours' listeners in i's thread, and one of those may
// write an error that runs i's listener again, still in the thread that holds i's mutex.  std::mutex's
// try_lock from its owner is undefined behaviour; this one returns false, so that listener hands the
// sample to i's main thread like any busy one.  Usable with std::lock_guard and std::unique_lock.
#include <atomic>
#include <mutex>
#include <thread>

namespace hfc {

class OwnedMutex {
 public:
  void lock() {
    mutex_.lock();
    owner_.store(std::this_thread::get_id(), std::memory_order_relaxed);
  }

  /// False when another thread holds the mutex, and when the calling thread does.
  bool try_lock() {
    // Only the owner itself can have stored its own id, so this read cannot race to a wrong "mine".
    if (owned_by_caller()) return false;
    if (!mutex_.try_lock()) return false;
    owner_.store(std::this_thread::get_id(), std::memory_order_relaxed);
    return true;
  }

  void unlock() {
    owner_.store(std::thread::id(), std::memory_order_relaxed);
    mutex_.unlock();
  }

  /// Whether the calling thread holds the mutex.
  bool owned_by_caller() const { return owner_.load(std::memory_order_relaxed) == std::this_thread::get_id(); }

 private:
  std::mutex mutex_;
  std::atomic<std::thread::id> owner_{};
};

}  // namespace hfc
