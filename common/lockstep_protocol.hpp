#pragma once
// The vocabulary of the lockstep protocol between the plant, the agents and the monitor, free of DDS:
// the pure protocol classes (AgentLockstep, PlantLockstep, StepAssembler) speak it, and the *_node
// adapters translate it to and from the IDL types.  Times are seconds on a monotonic clock, passed in.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hfc {

/// Monotonic time [s], as the caller's clock gives it (the protocol classes never read a clock).
using Seconds = double;

enum class PlantPhase { kWaiting, kRunning, kDone, kFailed };
/// kDiverged: the agent's controller produced a non-finite command (UavController::Fault::kNonFiniteOutput).
/// A retry cannot help (the controller did not advance), so the agent ends, and the plant ends the run as
/// diverged: the DDS run stops at the same step as hfc_sim's.
enum class AgentPhase { kStarting, kReady, kRunning, kDone, kFailed, kDiverged };

/// An agent in this phase has ended: it sends nothing more, and a new process may take its UAV over.
inline bool is_final(AgentPhase p) { return p == AgentPhase::kDone || p == AgentPhase::kFailed || p == AgentPhase::kDiverged; }

/// Who wrote a sample: an opaque participant identity (the DDS GUID prefix).  A command for UAV i is
/// accepted only from the participant that announced itself as UAV i's agent.
using ParticipantId = std::array<std::uint8_t, 12>;

/// How a log line is meant (the adapter maps it to spdlog).
enum class LogLevel { kDebug, kInfo, kWarn, kError };

/// How long a receiver waits, with nothing new, before it asks again by re-publishing what the other
/// side needs to answer (the lockstep streams are BEST_EFFORT: a lost sample is repaired this way,
/// never by a heartbeat).  Adapts to the measured step time: `factor` x the running mean, within
/// [min, max].  A repair that comes too early costs a duplicate, which every receiver ignores.
///
/// Two regimes, by how often repairs were needed lately (a running share of the events "a step
/// completed without a repair" and "a repair fired", over about the last 1/kLossWeight of them):
///   calm   (no loss seen): factor x mean within [min, max]; a late sample is far likelier than a lost one
///   lossy  (the share rose above kEnterLossy, until it falls below kLeaveLossy): lossy_factor x mean
///          within [lossy_min, max], since a wait is then likelier a loss than a late answer.
/// Measured (docs/faults.md): always lossy repaired 3-4 times as often without loss and ran 5-10 % slower;
/// always calm ran at 45-50 % of the lossless rate under 10 % loss, against 64-79 % lossy.
class RepairTimer {
 public:
  static constexpr double kLossWeight = 0.01;
  static constexpr double kEnterLossy = 0.05, kLeaveLossy = 0.02;

  RepairTimer(Seconds min, Seconds max, double factor = 4.0, Seconds lossy_min = -1.0, double lossy_factor = 2.5)
      : min_(min), max_(max), lossy_min_(lossy_min < 0.0 ? 0.5 * min : lossy_min), factor_(factor),
        lossy_factor_(lossy_factor), mean_(min) {}
  /// A step (or wait) that completed without a repair took `dt`.
  void sample(Seconds dt) {
    if (dt > 0.0 && dt < max_) mean_ += 0.05 * (dt - mean_);
    loss(0.0);
  }
  /// A repair fired (the wait reached after()).
  void repaired() { loss(1.0); }
  bool lossy() const { return lossy_; }
  /// The running share of repairs among the recent events, in [0, 1].
  double loss_share() const { return share_; }
  Seconds after() const {
    const Seconds lo = lossy_ ? lossy_min_ : min_;
    const Seconds a = (lossy_ ? lossy_factor_ : factor_) * mean_;
    return a < lo ? lo : (a > max_ ? max_ : a);
  }

 private:
  void loss(double event) {
    share_ += kLossWeight * (event - share_);
    if (!lossy_ && share_ > kEnterLossy) lossy_ = true;
    if (lossy_ && share_ < kLeaveLossy) lossy_ = false;
  }

  Seconds min_, max_, lossy_min_;
  double factor_, lossy_factor_;
  Seconds mean_;
  double share_ = 0.0;
  bool lossy_ = false;
};

}  // namespace hfc

namespace hfc {

/// When a record stream (telemetry, diagnostics) sends the steps it has gathered: once it holds
/// `max_steps` of them, or once the oldest is `max_age` old (so a live console lags by that at most),
/// or when told to (the end of a run).  Batching turns 7 samples per step into about 1 per 10 steps.
class RecordBatch {
 public:
  RecordBatch(std::size_t max_steps, Seconds max_age) : max_(max_steps < 1 ? 1 : max_steps), age_(max_age) {}
  /// Steps per batch for samples of about `bytes_per_step`, kept under `target_bytes` per sample.
  static std::size_t steps_for(std::size_t bytes_per_step, std::size_t target_bytes = 16384, std::size_t most = 32) {
    const std::size_t k = bytes_per_step ? target_bytes / bytes_per_step : most;
    return k < 1 ? 1 : (k > most ? most : k);
  }
  void added(Seconds now) {
    if (count_++ == 0) first_ = now;
  }
  bool due(Seconds now) const { return count_ >= max_ || (count_ > 0 && now - first_ >= age_); }
  bool empty() const { return count_ == 0; }
  void flushed() { count_ = 0; }
  /// When the batch becomes due by age (far away when empty).
  Seconds deadline() const { return count_ ? first_ + age_ : 1e300; }

 private:
  std::size_t max_;
  Seconds age_;
  std::size_t count_ = 0;
  Seconds first_ = 0.0;
};

}  // namespace hfc
