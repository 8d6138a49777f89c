#pragma once
// DDS adapter of the swarm plant (hfc_plant).  It turns command samples into motor forces, steps
// SwarmPlant, and publishes each UAV's state; it contains no dynamics.
//
//   start-up  wait until every configured agent reports READY (and a monitor is matched, unless
//             told not to expect one); after ready_timeout fail naming the missing UAVs
//   step k    publish every UAV's state for step k; collect each UAV's command for step k (lockstep:
//             wait for all; real time: until the step's wall deadline, holding the last command of
//             any UAV that is late); publish the telemetry of step k; integrate [t_k, t_{k+1}]
//   end       publish the final state (final_step = true) and report DONE
#include <atomic>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "scenario/scenario.hpp"

namespace hfc::plant {

class PlantNode {
 public:
  struct Options {
    bool expect_monitor = true;
    std::string stats_file;  ///< if set: JSON with steps/s and the per-step round trip's p50/p99 (bench/)
  };

  PlantNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log);
  ~PlantNode();

  /// 0 done, 1 failure, 3 diverged, 4 timeout (agents not ready, or lost in lockstep), 130 stopped.
  int run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfc::plant
