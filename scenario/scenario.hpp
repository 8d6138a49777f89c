#pragma once
// A complete scenario: the swarm, the graph, the reference, the disturbances and every gain.
// config/paper.yaml is the Section 4 scenario of Fei, Sun & Shi.  load_scenario() (scenario_loader.hpp)
// builds and validates it; everything downstream takes it as already valid.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agents/uav_agent.hpp"
#include "agents/uav_controller.hpp"
#include "common/airframe_params.hpp"
#include "common/dds/dds_config.hpp"
#include "common/fault_model.hpp"
#include "common/formation_graph.hpp"
#include "common/formation_reference.hpp"
#include "plant/command_arbiter.hpp"
#include "plant/disturbance.hpp"
#include "plant/swarm_plant.hpp"

namespace hfc {

struct UavConfig {
  int id = 1;                              ///< 1-based, = position in the list
  AirframeParams airframe;
  Vec3 initial_position = Vec3::Zero();    ///< [m]; every other initial state is zero
  Vec3 formation_offset = Vec3::Zero();    ///< d_i [m] added to the Eq (46) reference (not in paper)
};

/// Sizes beyond which a run cannot finish in reasonable time or space; the loader refuses them and
/// says which key to raise (`limits:` in the scenario).
struct RunLimits {
  double max_steps = 1e8;           ///< duration / t_step (1 ms steps: about 28 h of simulated time)
  int max_plant_substeps = 1000;    ///< RK4 sub-steps per control step
  int max_uavs = 1000;              ///< Lemma 1's check alone is O(N^3)
  double max_csv_mb = 2048.0;       ///< estimated timeseries.csv size [MB]
};

struct Scenario {
  std::string name;
  std::string source;         ///< file it was loaded from, for messages
  std::vector<std::string> sources;  ///< every file read (source, then its extends: bases), canonical
  std::string resolved_yaml;  ///< the configuration as loaded: bases merged, command-line overrides applied

  // simulation
  double t_step = 1e-3;            ///< control period [s]
  double duration = 120.0;         ///< [s]
  agents::Variant variant = agents::Variant::kTsc;
  int plant_substeps = 1;          ///< RK4 sub-steps per control step
  std::int64_t record_every_steps = 10;  ///< timeseries.csv decimation
  double bound_window = 20.0;      ///< summary.json bounds: max over the last bound_window [s]

  double gravity = 9.81;
  std::optional<FormationGraph> graph;
  FormationReference::Params reference;
  plant::Disturbance::Params disturbance;
  std::vector<UavConfig> uavs;

  agents::VirtualAgent::Params virtual_agent;
  agents::NeuralObserver::Params observer;
  agents::PositionController::Params position;
  agents::AttitudeController::Params attitude;
  agents::GuidanceLaw::Params guidance;
  /// Algorithm 1 window t_diff in steps: the paper's t_diff = 10 t_step (Section 4, Eq 39), so a
  /// changed t_step keeps 10 steps (a window in seconds would shrink to 5 steps at t_step = 2 ms).
  std::int64_t t_diff_steps = 10;
  agents::UavController::DifferentiatorParams differentiator;
  agents::IntroductionFunction introduction;

  DdsConfig dds;
  RunLimits limits;
  FaultsConfig faults;  ///< injected communication faults (none by default)

  int size() const { return static_cast<int>(uavs.size()); }
  std::int64_t total_steps() const;

  // The composition root: each class's own parameters, from this scenario.
  /// The controller parameters of UAV `index` (0-based).
  agents::UavController::Params controller_params(int index) const;
  /// UAV `index`'s agent: its controller, in-neighbours and faults.
  agents::UavAgent::Params agent_params(int index) const;
  /// Every airframe, its disturbance and its initial state.
  plant::SwarmPlant::Params plant_params() const;
  /// The plant's command policy: command links, timeout, failsafe and the airframes it hovers.
  plant::CommandArbiter::Params arbiter_params() const;
  /// The initial measured state of UAV `index` (0-based): position set, all else zero.
  UavState initial_state(int index) const;
};

/// "tsc" or "toc", as simulation.variant spells them.
const char* variant_name(agents::Variant v);

}  // namespace hfc
