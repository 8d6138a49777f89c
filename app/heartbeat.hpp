#pragma once
// A process's liveness, for a container healthcheck that means something: the node reports its phase
// and every step it completes; when the environment names a file (HFC_HEALTH_FILE), a thread rewrites
// it once a second with one line
//   <phase> <step> <seconds since the last progress> <unix time written>
// where progress is a completed step (or, before the run, the phase changing).  `hfc_health FILE AGE`
// (scripts/) then fails when the process is stuck: no progress for AGE seconds while running, or the
// file not rewritten (the process is gone or frozen).
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace hfc::app {

class Heartbeat {
 public:
  enum class Phase : int { kStarting = 0, kRunning = 1, kDone = 2, kFailed = 3 };

  /// Starts the writer thread when HFC_HEALTH_FILE is set; otherwise every call is a no-op.
  Heartbeat();
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  void phase(Phase p);
  /// Step k completed (any thread).
  void progress(std::int64_t k);

  /// The process-wide one (the nodes report to it; main need not pass it around).
  static Heartbeat& instance();

 private:
  void write_loop();
  std::string path_;
  std::atomic<int> phase_{0};
  std::atomic<std::int64_t> step_{-1};
  std::atomic<std::int64_t> progress_ns_;
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

}  // namespace hfc::app
