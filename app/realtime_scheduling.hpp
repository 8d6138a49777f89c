#pragma once
// Real-time scheduling for the processes in the control loop (the plant and the agents), asked for by
// dds.rt_priority (or --rt-priority): SCHED_FIFO at that priority for the calling thread, which every
// thread created afterwards inherits (glibc's default PTHREAD_INHERIT_SCHED), so it is applied before
// the DDS participant exists.  Measured in docs/realtime.md: at 1 kHz on 2 cores it cut the deadline
// misses 3-9 fold; locking the memory (mlockall) as well made no measurable difference, so it is not done.
//
// A request that cannot be granted is an error, never a silent fallback to normal scheduling: the user
// asked for real-time scheduling and would otherwise measure something else.
#include <string>

namespace hfc::app {

/// What apply_realtime_scheduling did, for the log.
struct RealtimeScheduling {
  int priority = 0;  ///< 0: normal scheduling, nothing changed
  std::string describe() const;
};

/// priority 0: nothing.  1..99: SCHED_FIFO at `priority`.  Throws std::runtime_error naming `what` (the
/// key or flag that asked) and the reason: out of range, or not permitted (needs root, CAP_SYS_NICE or
/// an RLIMIT_RTPRIO of at least `priority`).
RealtimeScheduling apply_realtime_scheduling(int priority, const std::string& what = "dds.rt_priority");

/// Whether apply_realtime_scheduling(priority) would be granted to a child of this process, tried in a
/// forked child (this process's scheduling is untouched): "" when granted, else the refusal's text.
/// The launcher asks once before it starts anything, instead of every child failing alike.
std::string realtime_scheduling_refusal(int priority, const std::string& what = "dds.rt_priority");

}  // namespace hfc::app
