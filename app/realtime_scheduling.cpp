#include "app/realtime_scheduling.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hfc::app {

std::string RealtimeScheduling::describe() const {
  if (priority == 0) return "normal scheduling";
  return "SCHED_FIFO priority " + std::to_string(priority);
}

RealtimeScheduling apply_realtime_scheduling(int priority, const std::string& what) {
  if (priority == 0) return {};
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi)
    throw std::runtime_error(what + " " + std::to_string(priority) + ": SCHED_FIFO priorities are " +
                             std::to_string(lo) + ".." + std::to_string(hi) + " (0: normal scheduling)");
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    const int e = errno;
    std::string why = what + " " + std::to_string(priority) + ": cannot take SCHED_FIFO: " + std::strerror(e);
    if (e == EPERM) {
      rlimit r{};
      getrlimit(RLIMIT_RTPRIO, &r);
      why += " (needs root, CAP_SYS_NICE, or an RLIMIT_RTPRIO of at least " + std::to_string(priority) +
             "; this process's is " +
             (r.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(r.rlim_cur)) +
             "; in a container: cap_add SYS_NICE; or set it to 0 for normal scheduling)";
    }
    throw std::runtime_error(why);
  }
  return {priority};
}

std::string realtime_scheduling_refusal(int priority, const std::string& what) {
  if (priority == 0) return "";
  int fd[2];
  if (pipe(fd) != 0) return what + ": cannot check SCHED_FIFO: pipe: " + std::strerror(errno);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    return what + ": cannot check SCHED_FIFO: fork: " + std::strerror(errno);
  }
  if (pid == 0) {
    close(fd[0]);
    int code = 0;
    try {
      apply_realtime_scheduling(priority, what);
    } catch (const std::exception& e) {
      const std::string m = e.what();
      [[maybe_unused]] const ssize_t n = write(fd[1], m.data(), m.size());
      code = 1;
    }
    _exit(code);
  }
  close(fd[1]);
  std::string why;
  char buf[512];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR);)
    if (n > 0) why.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (why.empty() && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) why = what + ": the SCHED_FIFO check failed";
  return why;
}

}  // namespace hfc::app
