#pragma once
// What the live console shows at one instant (pure data; the monitor node fills it, a view draws it).
#include <cstdint>
#include <string>
#include <vector>

#include "monitor/uav_record.hpp"

namespace hfc::monitor {

enum class EdgeState : int { kUnknown = -1, kAlive = 0, kStale = 1, kLost = 2 };

struct ConsoleSnapshot {
  struct Uav {
    int id = 0;
    double pos_err = 0.0;       ///< ||x_i - x_i^d|| [m]
    double delta_x_bar = 0.0;   ///< ||delta_bar_x,i|| [m]
    double w_tilde = 0.0;       ///< ||w_i - w_hat_i||
    double roll_deg = 0.0;
    double pitch_deg = 0.0;
    double thrust = 0.0;        ///< [N]
    UavStatus status = UavStatus::kFlying;
  };
  struct Edge {
    int from = 0, to = 0;       ///< j -> i: i receives from j
    double rate_hz = 0.0;
    double age_s = 0.0;
    std::uint64_t drops = 0;
    EdgeState state = EdgeState::kUnknown;
  };

  std::string scenario;
  std::string mode;             ///< "lockstep shm", "real time x1 udp", ...
  std::string plant_phase;      ///< "waiting", "running", "done", "failed"
  double t = 0.0, duration = 0.0;            ///< [s]
  double step_rate = 0.0;                     ///< steps per wall second
  double realtime_factor = 0.0;
  std::uint64_t deadline_misses = 0, held_commands = 0;
  std::uint64_t rejected = 0;                 ///< commands the plant rejected (hostile or broken)
  std::uint64_t injected = 0;                 ///< injected drops so far, every link
  double formation_error = 0.0, w_tilde = 0.0;
  std::vector<Uav> uavs;
  std::vector<Edge> edges;
  std::vector<double> trend;    ///< formation error, oldest first, one sample per trend_period
  double trend_period = 0.5;    ///< [s] of simulated time per trend sample
};

const char* to_string(UavStatus s);
const char* to_string(EdgeState s);

}  // namespace hfc::monitor
