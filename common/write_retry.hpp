#pragma once
// The retry rule of every hfc DDS write, free of DDS: the attempt, the pause and the clock are passed
// in, so a test drives it with fakes and common/dds/write.hpp drives it with DataWriter::write.
//
// Measured here with Fast DDS 2.9.1 under load (8 processes on 2 cores): about one write in 50,000
// returns false at once, with nothing logged, and the next attempt succeeds.  In lockstep a dropped
// write is a lost step, so a write is tried again: twice at once, then after pauses that double from
// 800 us up to 102.4 ms, 20 attempts in all (about 1.1 s), before the sample is given up as lost.
#include <algorithm>

#include "common/lockstep_protocol.hpp"

namespace hfc {

struct WriteRetry {
  int attempts = 20;              ///< tries before the sample is given up
  Seconds blocked_warning = 0.2;  ///< [s] a write that took longer is reported (a RELIABLE KEEP_ALL writer
                                  ///< blocks while its history is full of unacknowledged samples, and in
                                  ///< lockstep a blocked writer stalls every process that waits for it)

  /// The pause [s] after failed attempt `attempt` (1-based) before the next one: none after the first
  /// two (the failure is transient), then 100 us x 2^min(attempt, 10).
  static Seconds pause_after(int attempt) { return attempt <= 2 ? 0.0 : 100e-6 * static_cast<double>(1 << std::min(attempt, 10)); }
};

struct WriteOutcome {
  bool written = false;
  int attempts = 0;      ///< tries made (the last one succeeded if written)
  Seconds elapsed = 0.0; ///< [s] from the first try to the success or the giving up
  bool blocked = false;  ///< written, but later than WriteRetry::blocked_warning
};

/// Calls `try_write()` (true: the sample went out) until it succeeds or `rule.attempts` tries have failed,
/// calling `pause(seconds)` between tries as WriteRetry::pause_after says; `now()` is a monotonic clock [s].
template <typename TryWrite, typename Pause, typename Now>
WriteOutcome write_with_retry(TryWrite&& try_write, Pause&& pause, Now&& now, const WriteRetry& rule = {}) {
  WriteOutcome o;
  const Seconds start = now();
  for (o.attempts = 1; o.attempts <= rule.attempts; ++o.attempts) {
    if (try_write()) {
      o.written = true;
      o.elapsed = now() - start;
      o.blocked = o.elapsed > rule.blocked_warning;
      return o;
    }
    if (o.attempts == rule.attempts) break;  // no pause after the last try
    if (const Seconds p = WriteRetry::pause_after(o.attempts); p > 0.0) pause(p);
  }
  o.elapsed = now() - start;
  return o;
}

}  // namespace hfc
