#pragma once
// A fork-join pool for one simulation step.  run(n, fn) cuts [0, n) into chunks(n) fixed, contiguous
// chunks and calls fn(chunk, begin, end) once for each, on the calling thread and threads() - 1 workers,
// whichever claims it first; it returns when every chunk is done.  Each chunk writes only its own
// elements, so the result does not depend on the threads or on who ran which chunk: hfc_sim's files are
// byte for byte the same with 1 or 2 threads (tests/unit/sim/step_pool_test.cpp, hfc_sim_cli_test.sh).
// The caller never waits for a worker that has not started: on a VM whose second core is often taken,
// the caller then simply runs every chunk itself.  Between steps a worker spins briefly, then sleeps on
// an atomic (a futex), so an idle pool costs nothing.
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace hfc::sim {

class StepPool {
 public:
  /// `threads` >= 1, the caller included: 1 runs everything in the caller, with no worker.
  explicit StepPool(int threads);
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// How many chunks run() cuts [0, n) into: min(n, 4 x threads()), at least 1 (and at most 65,535).
  int chunks(int n) const;

  /// Calls fn(chunk, begin, end) for every chunk of [0, n) (chunk_range), each exactly once.  An exception
  /// thrown by a chunk is rethrown here once every chunk has ended.
  void run(int n, const std::function<void(int chunk, int begin, int end)>& fn);

  /// Chunk `index` of `parts` of [0, n): [n * index / parts, n * (index + 1) / parts).
  static std::pair<int, int> chunk_range(int n, int index, int parts);

 private:
  void work();
  /// Claims and runs chunks of generation `gen` until none is left; true if it ran the last one to end.
  bool drain(std::uint32_t gen);

  std::vector<std::thread> workers_;
  /// generation << 32 | chunks << 16 | next unclaimed chunk: a worker claims only chunks of the generation
  /// it woke for.
  std::atomic<std::uint64_t> claim_{0};
  std::atomic<std::uint32_t> generation_{0};  ///< bumped by run(): workers wake on it
  std::atomic<std::uint32_t> done_{0};        ///< chunks of this generation that have ended
  std::atomic<bool> stop_{false};
  const std::function<void(int, int, int)>* fn_ = nullptr;
  int n_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;  ///< the first of this generation
};

/// The threads hfc_sim uses for `requested` (0: automatic) with `n_uavs` UAVs: automatic is 2 from
/// 24 UAVs on a machine with 2 or more cores, else 1 (docs/benchmarks.md, "In process").
int simulation_threads(int requested, int n_uavs, unsigned hardware_threads);

}  // namespace hfc::sim
