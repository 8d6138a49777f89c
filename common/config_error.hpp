#pragma once
// Error thrown when a configuration file is unusable.  It carries every problem found, each as
// "file:key: message", so that a user fixes them all in one pass.  Programs exit with kExitCode.
#include <stdexcept>
#include <string>
#include <vector>

namespace hfc {

class ConfigError : public std::runtime_error {
 public:
  static constexpr int kExitCode = 2;

  explicit ConfigError(std::vector<std::string> messages)
      : std::runtime_error(join(messages)), messages_(std::move(messages)) {}

  const std::vector<std::string>& messages() const { return messages_; }

 private:
  static std::string join(const std::vector<std::string>& m) {
    std::string s;
    for (const auto& line : m) s += (s.empty() ? "" : "\n") + line;
    return s;
  }
  std::vector<std::string> messages_;
};

}  // namespace hfc
