#include "launch/shm_janitor.hpp"

#include <filesystem>
#include <fstream>

namespace hfc::launch {
namespace {

namespace fs = std::filesystem;
const fs::path kShm = "/dev/shm";

bool is_fastdds_segment(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("sem.fastrtps_", 0) == 0;
}

std::set<std::string> segments() {
  std::set<std::string> s;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kShm, ec))
    if (is_fastdds_segment(e.path().filename().string())) s.insert(e.path().filename().string());
  return s;
}

// Every /dev/shm file any process maps now.
std::set<std::string> mapped() {
  std::set<std::string> m;
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    std::ifstream maps(p.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto pos = line.find("/dev/shm/");
      if (pos == std::string::npos) continue;
      std::string name = line.substr(pos + 9);
      if (const auto sp = name.find(' '); sp != std::string::npos) name.erase(sp);
      m.insert(name);
    }
  }
  return m;
}

}  // namespace

ShmJanitor::ShmJanitor() : before_(segments()) {}

int ShmJanitor::clean() const {
  const auto in_use = mapped();
  int removed = 0;
  for (const auto& name : segments()) {
    if (before_.count(name) || in_use.count(name)) continue;
    // Lock files (_el, _sl) belong to a segment and are never mapped: remove them with their segment.
    std::string base = name;
    for (const char* suffix : {"_el", "_sl"})
      if (base.size() > 3 && base.compare(base.size() - 3, 3, suffix) == 0) base.erase(base.size() - 3);
    if (base != name && in_use.count(base)) continue;
    std::error_code ec;
    if (fs::remove(kShm / name, ec)) ++removed;
  }
  return removed;
}

}  // namespace hfc::launch
