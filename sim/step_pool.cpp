#include "sim/step_pool.hpp"

#include <algorithm>
#include <stdexcept>

namespace hfc::sim {
namespace {

constexpr int kSpins = 4000;  ///< polls before a thread sleeps: a few tens of microseconds

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

StepPool::StepPool(int threads) {
  if (threads < 1) throw std::invalid_argument("StepPool: threads must be at least 1");
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

StepPool::~StepPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int StepPool::chunks(int n) const { return std::max(1, std::min({n, 4 * threads(), 0xffff})); }

std::pair<int, int> StepPool::chunk_range(int n, int index, int parts) {
  const auto at = [&](int i) { return static_cast<int>(static_cast<std::int64_t>(n) * i / parts); };
  return {at(index), at(index + 1)};
}

bool StepPool::drain(std::uint32_t gen) {
  bool last = false;
  for (;;) {
    // The chunk count travels in claim_ with the generation: a late worker of the last step reads
    // nothing the caller is writing for the next one (ThreadSanitizer found it reading parts_).
    std::uint64_t v = claim_.load(std::memory_order_acquire);
    const auto parts = static_cast<std::uint32_t>((v >> 16) & 0xffffu), next = static_cast<std::uint32_t>(v & 0xffffu);
    if (static_cast<std::uint32_t>(v >> 32) != gen || next >= parts) return last;
    if (!claim_.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel)) continue;
    const int chunk = static_cast<int>(next);
    try {
      const auto [b, e] = chunk_range(n_, chunk, static_cast<int>(parts));
      (*fn_)(chunk, b, e);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    last = done_.fetch_add(1, std::memory_order_acq_rel) + 1 == parts;
  }
}

void StepPool::run(int n, const std::function<void(int, int, int)>& fn) {
  const int parts = chunks(n);
  if (workers_.empty()) {
    for (int c = 0; c < parts; ++c) {
      const auto [b, e] = chunk_range(n, c, parts);
      fn(c, b, e);
    }
    return;
  }
  fn_ = &fn;
  n_ = n;
  error_ = nullptr;
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t gen = generation_.load(std::memory_order_relaxed) + 1;
  claim_.store(static_cast<std::uint64_t>(gen) << 32 | static_cast<std::uint64_t>(parts) << 16,
               std::memory_order_release);  // publishes fn_ and n_
  generation_.store(gen, std::memory_order_release);
  generation_.notify_all();
  drain(gen);
  // Only chunks already claimed can still be running: wait for those, never for a worker yet to start.
  const auto target = static_cast<std::uint32_t>(parts);
  for (int spin = 0; done_.load(std::memory_order_acquire) != target && spin < kSpins; ++spin) relax();
  for (std::uint32_t d; (d = done_.load(std::memory_order_acquire)) != target;) done_.wait(d, std::memory_order_acquire);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void StepPool::work() {
  std::uint32_t seen = 0;
  for (;;) {
    for (int spin = 0; generation_.load(std::memory_order_acquire) == seen && spin < kSpins; ++spin) relax();
    generation_.wait(seen, std::memory_order_acquire);
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    if (drain(seen)) done_.notify_all();
  }
}

int simulation_threads(int requested, int n_uavs, unsigned hardware_threads) {
  if (requested > 0) return requested;
  return n_uavs >= 24 && hardware_threads >= 2 ? 2 : 1;
}

}  // namespace hfc::sim
