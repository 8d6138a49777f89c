#pragma once
// A child process of hfc_launch: started with its stdout and stderr on pipes, so the launcher can prefix
// every line with the child's name; ended only by its own PID.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hfc::launch {

class ChildProcess {
 public:
  /// Starts `argv[0]` with the arguments; throws std::runtime_error when fork/pipe fail.  The child
  /// gets SIGTERM if the launcher dies (PR_SET_PDEATHSIG), so nothing outlives a killed launcher.
  /// With pipe_stdout false the child writes straight to the launcher's stdout (a terminal it may own).
  ChildProcess(std::string name, std::vector<std::string> argv, bool pipe_stdout = true);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  bool running() const { return running_; }
  int exit_code() const { return exit_code_; }  ///< 128 + signal when killed by one
  int stdout_fd() const { return out_fd_; }
  int stderr_fd() const { return err_fd_; }

  /// Non-blocking reap; returns true when the child has exited (now or before).
  bool poll_exit();
  /// Sends `sig` to this child's PID if it still runs.
  void signal(int sig) const;

  /// Reads what is available on fd; returns complete lines (a last partial line at EOF).
  std::vector<std::string> read_lines(int fd);
  bool output_open() const { return out_fd_ >= 0 || err_fd_ >= 0; }

 private:
  std::string name_;
  pid_t pid_ = -1;
  bool running_ = false;
  int exit_code_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string out_buf_, err_buf_;
};

}  // namespace hfc::launch
