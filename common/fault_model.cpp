#include "common/fault_model.hpp"

namespace hfc {

bool FaultsConfig::any() const {
  for (const auto& [k, v] : edges)
    if (v.any()) return true;
  for (const auto& [k, v] : command_links)
    if (v.any()) return true;
  for (const auto& [k, v] : state_links)
    if (v.any()) return true;
  return false;
}

double fault_uniform(std::uint64_t seed, std::uint64_t stream, std::int64_t step) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull ^ stream * 0xBF58476D1CE4E5B9ull ^
                    static_cast<std::uint64_t>(step) * 0x94D049BB133111EBull;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);  // 53 bits
}

LinkFaults::LinkFaults(const FaultSpec& spec, std::uint64_t seed, std::uint64_t stream, double t_step)
    : spec_(spec), seed_(seed), stream_(stream), t_step_(t_step) {}

bool LinkFaults::dropped(std::int64_t k) {
  if (!spec_.any() || k < 0) return false;
  if (k == last_) return last_result_;
  if (k < last_) {  // replay from the start: rare (a restarted receiver)
    bad_ = false;
    last_ = -1;
  }
  bool result = false;
  for (std::int64_t s = last_ + 1; s <= k; ++s) {
    // Independent streams per cause: decisions do not depend on which other causes are configured.
    if (spec_.burst()) {
      const double u = fault_uniform(seed_, stream_ ^ 0xB0B0ull, s);
      bad_ = bad_ ? !(u < spec_.p_bad_good) : (u < spec_.p_good_bad);
    }
    if (s != k) continue;
    ++counts_.decided;
    const double t = static_cast<double>(s) * t_step_;
    bool blackout = false;
    for (const auto& [t0, t1] : spec_.blackouts)
      if (t >= t0 && t < t1) blackout = true;
    if (blackout) {
      ++counts_.dropped_blackout;
      result = true;
    } else if (spec_.burst() && bad_) {
      ++counts_.dropped_burst;
      result = true;
    } else if (spec_.drop > 0.0 && fault_uniform(seed_, stream_, s) < spec_.drop) {
      ++counts_.dropped_iid;
      result = true;
    }
  }
  last_ = k;
  last_result_ = result;
  return result;
}

const char* reject_name(CommandReject r) {
  switch (r) {
    case CommandReject::kNone: return "none";
    case CommandReject::kNonFinite: return "non_finite";
    case CommandReject::kUnknownUav: return "unknown_uav";
    case CommandReject::kPastStep: return "past_step";
    case CommandReject::kFutureStep: return "future_step";
    case CommandReject::kForceLimit: return "force_limit";
    case CommandReject::kImpostor: return "impostor";
  }
  return "?";
}

}  // namespace hfc
