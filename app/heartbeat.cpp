#include "app/heartbeat.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace hfc::app {
namespace {
std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
constexpr const char* kPhaseNames[] = {"starting", "running", "done", "failed"};
}  // namespace

Heartbeat::Heartbeat() : progress_ns_(now_ns()) {
  const char* p = std::getenv("HFC_HEALTH_FILE");
  if (!p || !*p) return;
  path_ = p;
  writer_ = std::thread([this] { write_loop(); });
}

Heartbeat::~Heartbeat() {
  stop_ = true;
  if (writer_.joinable()) writer_.join();
}

Heartbeat& Heartbeat::instance() {
  static Heartbeat h;
  return h;
}

void Heartbeat::phase(Phase p) {
  if (phase_.exchange(static_cast<int>(p)) != static_cast<int>(p)) progress_ns_ = now_ns();
}

void Heartbeat::progress(std::int64_t k) {
  step_.store(k, std::memory_order_relaxed);
  progress_ns_.store(now_ns(), std::memory_order_relaxed);
}

void Heartbeat::write_loop() {
  const std::string tmp = path_ + ".partial";
  while (!stop_) {
    const double age = static_cast<double>(now_ns() - progress_ns_.load()) * 1e-9;
    const double unix_now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%s %lld %.3f %.3f\n", kPhaseNames[phase_.load()], static_cast<long long>(step_.load()), age,
                   unix_now);
      const bool ok = std::fclose(f) == 0;
      std::error_code ec;
      if (ok) std::filesystem::rename(tmp, path_, ec);
    }
    for (int i = 0; i < 10 && !stop_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace hfc::app
