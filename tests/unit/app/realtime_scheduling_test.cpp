// apply_realtime_scheduling changes the whole process, so every case runs in a forked child, which
// reports by its exit code: 0 as expected, else the number of the check that failed (and a line on
// stderr).  The refusal is made real by dropping to an unprivileged user in the child.
#include "app/realtime_scheduling.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

namespace hfc::app {
namespace {

int in_child(const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    int code = 99;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: unexpected exception: %s\n", e.what());
    }
    std::fflush(nullptr);
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

/// The refusal's text, or "" when nothing was thrown.
std::string refusal(int priority) {
  try {
    apply_realtime_scheduling(priority, "--rt-priority");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

int fail(int n, const std::string& what) {
  std::fprintf(stderr, "check %d: %s\n", n, what.c_str());
  return n;
}

/// Drops to user nobody with this RLIMIT_RTPRIO (the child only).
bool unprivileged(rlim_t rtprio) {
  const rlimit rt{rtprio, rtprio};
  return setrlimit(RLIMIT_RTPRIO, &rt) == 0 && setgid(65534) == 0 && setuid(65534) == 0;
}

TEST(RealtimeScheduling, ZeroChangesNothing) {
  EXPECT_EQ(0, in_child([] {
    const int before = sched_getscheduler(0);
    const RealtimeScheduling r = apply_realtime_scheduling(0);
    if (r.priority != 0) return fail(1, "priority " + std::to_string(r.priority));
    if (sched_getscheduler(0) != before) return fail(2, "the policy changed");
    return r.describe() == "normal scheduling" ? 0 : fail(3, r.describe());
  }));
}

TEST(RealtimeScheduling, OutOfRangeIsRefusedNamingTheKey) {
  EXPECT_EQ(0, in_child([] {
    const std::string why = refusal(100);
    if (why.find("--rt-priority 100") == std::string::npos || why.find("1..99") == std::string::npos)
      return fail(1, "message: " + why);
    return sched_getscheduler(0) == SCHED_OTHER ? 0 : fail(2, "the policy changed");
  }));
}

TEST(RealtimeScheduling, GrantedFifoIsInheritedByLaterThreads) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (CAP_SYS_NICE, CAP_IPC_LOCK)";
  EXPECT_EQ(0, in_child([] {
    const RealtimeScheduling r = apply_realtime_scheduling(12);
    if (r.priority != 12) return fail(1, "priority " + std::to_string(r.priority));
    sched_param p{};
    if (sched_getscheduler(0) != SCHED_FIFO || sched_getparam(0, &p) != 0 || p.sched_priority != 12)
      return fail(2, "the calling thread is not SCHED_FIFO 12");
    int thread_policy = -1, thread_priority = -1;
    std::thread([&] {  // a thread made afterwards, as the DDS participant's are
      sched_param q{};
      thread_policy = sched_getscheduler(0);
      if (sched_getparam(0, &q) == 0) thread_priority = q.sched_priority;
    }).join();
    if (thread_policy != SCHED_FIFO || thread_priority != 12)
      return fail(3, "a later thread has policy " + std::to_string(thread_policy) + " priority " +
                         std::to_string(thread_priority));
    return r.describe() == "SCHED_FIFO priority 12" ? 0 : fail(4, r.describe());
  }));
}

TEST(RealtimeScheduling, WithoutPermissionIsRefusedWithTheReason) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to drop to an unprivileged user";
  EXPECT_EQ(0, in_child([] {
    if (!unprivileged(0)) return fail(1, "could not drop privileges");
    const std::string why = refusal(10);
    if (why.find("--rt-priority 10: cannot take SCHED_FIFO") == std::string::npos ||
        why.find("RLIMIT_RTPRIO of at least 10; this process's is 0") == std::string::npos)
      return fail(2, "message: " + why);
    return sched_getscheduler(0) == SCHED_OTHER ? 0 : fail(3, "the policy changed");
  }));
}

TEST(RealtimeScheduling, TheLaunchersCheckLeavesItsOwnSchedulingAlone) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root (CAP_SYS_NICE)";
  EXPECT_EQ(0, in_child([] {
    if (!realtime_scheduling_refusal(0).empty()) return fail(1, "0 refused");
    const std::string granted = realtime_scheduling_refusal(30, "--rt-priority");
    if (!granted.empty()) return fail(2, "refused as root: " + granted);
    if (sched_getscheduler(0) != SCHED_OTHER) return fail(3, "the checking process changed its own policy");
    if (!unprivileged(0)) return fail(4, "could not drop privileges");
    const std::string why = realtime_scheduling_refusal(30, "--rt-priority");
    if (why.find("--rt-priority 30: cannot take SCHED_FIFO: Operation not permitted") == std::string::npos)
      return fail(5, "unprivileged: " + (why.empty() ? std::string("granted") : why));
    return realtime_scheduling_refusal(100).find("dds.rt_priority 100: SCHED_FIFO priorities are 1..99") == 0
               ? 0
               : fail(6, "out of range: " + realtime_scheduling_refusal(100));
  }));
}

}  // namespace
}  // namespace hfc::app
