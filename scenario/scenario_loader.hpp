#pragma once
// Loads a scenario YAML file (config/paper.yaml is the reference) strictly: unknown keys, wrong
// types, wrong sizes, out-of-range values and cross-field problems (t_diff not a multiple of t_step, a
// graph that fails Lemma 1, ...) are all collected and thrown together as one ConfigError.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config_error.hpp"
#include "scenario/scenario.hpp"

namespace hfc {

/// One value set from the command line: `flag` names it in messages ("--duration", "--set a.b").
struct SetOverride {
  std::string flag;
  std::string path;   ///< "simulation.duration", "uavs[2].mass"
  std::string value;  ///< YAML text, exactly as the user typed it
};

/// "--set key.path=value" as SetOverride; throws ConfigError naming the argument if it has no '='.
SetOverride parse_set_argument(const std::string& argument);

/// Command-line overrides, applied to the YAML tree before validation, so that they are checked like
/// the file and their problems name the flag.
struct ScenarioOverrides {
  std::optional<agents::Variant> variant;
  std::optional<double> duration;  ///< [s]
  std::optional<double> t_step;    ///< [s]
  std::optional<int> domain;       ///< DDS domain id
  std::optional<std::string> transport;  ///< "shm" | "udp"
  std::optional<bool> realtime;
  std::optional<double> rate_factor;
  /// Applied first, in order (--set, or numeric flags as the user typed them); the typed fields above
  /// are applied after them.
  std::vector<SetOverride> sets;
};

/// Largest configuration file read [bytes]: a scenario of 1000 UAVs is about 3 MB.
inline constexpr std::uintmax_t kMaxConfigFileBytes = 16u << 20;

/// Throws ConfigError (every problem, "file:key: message") or never returns an invalid scenario.
Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides = {});

/// Same, from YAML text; `source` names it in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const ScenarioOverrides& overrides = {});

/// "tsc" / "toc" -> Variant; nullopt otherwise.
std::optional<agents::Variant> parse_variant(const std::string& name);

}  // namespace hfc
