#pragma once
// Loads a scenario YAML file (config/paper.yaml is the reference) strictly: unknown keys, wrong
// types, wrong sizes, out-of-range values and cross-field problems (t_diff not a multiple of t_step, a
// graph that fails Lemma 1, ...) are all collected and thrown together as one ConfigError.
#include <optional>
#include <string>

#include "common/config_error.hpp"
#include "common/scenario.hpp"

namespace hfc {

/// Command-line overrides, applied before validation so that they are checked like the file.
struct ScenarioOverrides {
  std::optional<agents::Variant> variant;
  std::optional<double> duration;  ///< [s]
  std::optional<double> t_step;    ///< [s]
  std::optional<int> domain;       ///< DDS domain id
  std::optional<std::string> transport;  ///< "shm" | "udp"
  std::optional<bool> realtime;
  std::optional<double> rate_factor;
};

/// Throws ConfigError (every problem, "file:key: message") or never returns an invalid scenario.
Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides = {});

/// Same, from YAML text; `source` names it in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const ScenarioOverrides& overrides = {});

/// "tsc" / "toc" -> Variant; nullopt otherwise.
std::optional<agents::Variant> parse_variant(const std::string& name);
const char* variant_name(agents::Variant v);

}  // namespace hfc
