#pragma once
// Fast DDS leaves /dev/shm/fastrtps_* and sem.fastrtps_* behind when a participant dies without
// cleaning up (SIGKILL, crash).  The janitor remembers what existed before the launch and, at the end,
// removes only the segments that appeared since and that no running process still maps.
#include <set>
#include <string>

namespace hfc::launch {

class ShmJanitor {
 public:
  ShmJanitor();
  /// Removes orphaned segments created since construction; returns how many.
  int clean() const;

 private:
  std::set<std::string> before_;
};

}  // namespace hfc::launch
