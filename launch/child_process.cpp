#include "launch/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hfc::launch {

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, bool pipe_stdout)
    : name_(std::move(name)) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);  // the launcher died before prctl took effect
    if (pipe_stdout) dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    const std::string msg = "cannot execute " + argv[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(STDERR_FILENO, msg.data(), msg.size());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  if (!pipe_stdout) {
    close(out[0]);
    out[0] = -1;
  }
  out_fd_ = out[0];
  err_fd_ = err[0];
  if (out_fd_ >= 0) fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
  running_ = true;
}

ChildProcess::~ChildProcess() {
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

bool ChildProcess::poll_exit() {
  if (!running_) return true;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return false;
  running_ = false;
  if (r < 0) {
    exit_code_ = 1;
  } else if (WIFEXITED(status)) {
    exit_code_ = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    exit_code_ = 128 + WTERMSIG(status);
  }
  return true;
}

void ChildProcess::signal(int sig) const {
  if (running_ && pid_ > 0) kill(pid_, sig);
}

std::vector<std::string> ChildProcess::read_lines(int fd) {
  std::vector<std::string> lines;
  std::string& buf = fd == out_fd_ ? out_buf_ : err_buf_;
  char chunk[4096];
  bool eof = false;
  while (true) {
    const ssize_t n = read(fd, chunk, sizeof chunk);
    if (n > 0) {
      buf.append(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) eof = true;
    break;  // EAGAIN or EOF or error
  }
  size_t start = 0;
  for (size_t nl; (nl = buf.find('\n', start)) != std::string::npos; start = nl + 1)
    lines.push_back(buf.substr(start, nl - start));
  buf.erase(0, start);
  if (eof) {
    if (!buf.empty()) lines.push_back(buf);
    buf.clear();
    close(fd);
    (fd == out_fd_ ? out_fd_ : err_fd_) = -1;
  }
  return lines;
}

}  // namespace hfc::launch
