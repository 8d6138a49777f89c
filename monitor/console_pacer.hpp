#pragma once
// When the monitor's console redraws, and the steps/s it shows: pure, the time is passed in.
//
//   redraw  at most once per `redraw` [s] of wall time (the full-screen view 4 times a second, the line
//           view every --print-period), never per step: a step takes a few hundred microseconds and a
//           redraw several milliseconds.
//   rate    the steps recorded per second over the last completed window of at least `rate_window` [s],
//           refreshed at a redraw: over one 0.25 s redraw the rate jumps with every record batch (a
//           batch carries up to 64 steps), over a second it reads steadily.  0 before the first window.
#include <cstdint>

#include "common/lockstep_protocol.hpp"

namespace hfc::monitor {

class ConsolePacer {
 public:
  struct Params {
    Seconds redraw = 0.25;      ///< [s] between redraws, > 0
    Seconds rate_window = 1.0;  ///< [s] the shortest window of the steps/s, > 0
  };

  ConsolePacer(Params p, Seconds now) : p_(p), last_draw_(now), window_start_(now) {}

  /// Called on every pass of the monitor's loop with the steps recorded so far: true when a redraw is
  /// due (the caller draws then), with rate() refreshed if a window has passed.
  bool due(Seconds now, std::uint64_t recorded) {
    if (now - last_draw_ <= p_.redraw) return false;
    last_draw_ = now;
    if (now - window_start_ > p_.rate_window) {
      rate_ = static_cast<double>(recorded - window_steps_) / (now - window_start_);
      window_start_ = now;
      window_steps_ = recorded;
    }
    return true;
  }

  /// [steps/s] over the last completed window.
  double rate() const { return rate_; }

 private:
  Params p_;
  Seconds last_draw_, window_start_;
  std::uint64_t window_steps_ = 0;
  double rate_ = 0.0;
};

}  // namespace hfc::monitor
