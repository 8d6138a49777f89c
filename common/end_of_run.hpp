#pragma once
// How a run's processes end, free of DDS: how long each node keeps its writers after its last step
// (reliable delivery needs a writer alive until its samples are acknowledged), and how long the
// launcher lets them end on their own.  Both sides read these numbers from here, so a test can check
// that they fit together.
//
//   plant   waits for the monitor to acknowledge its telemetry on every outcome: the monitor records
//           the steps up to a failure, and the launcher's grace starts only once the plant has exited;
//   agent   waits for its diagnostics only on success: after a failure (the plant's FAILED, a
//           divergence) it must end on its own within the launcher's grace, which a wait for a monitor
//           that may be gone would overrun;
//   status  then each waits, shorter, for its final status (DONE or FAILED), which the monitor and the
//           agents end on.
#include "common/lockstep_protocol.hpp"

namespace hfc {

/// hfc_launch: once the plant has exited with a failure, the others have this long to end on their own
/// before they get SIGTERM; after a SIGTERM, this long before SIGKILL.
constexpr Seconds kFailedRunGrace = 8.0;
constexpr Seconds kStopGrace = 5.0;

enum class NodeRole { kPlant, kAgent };

/// What a node waits for after its run, in this order; 0: not at all.
struct EndOfRunWaits {
  Seconds records = 0.0;  ///< [s] the monitor acknowledges the last record batch (telemetry, diagnostics)
  Seconds status = 0.0;   ///< [s] every reader acknowledges the final status
};

inline EndOfRunWaits end_of_run_waits(NodeRole role, bool succeeded) {
  constexpr Seconds kRecords = 10.0, kStatus = 2.0;
  if (role == NodeRole::kAgent && !succeeded) return {0.0, kStatus};
  return {kRecords, kStatus};
}

}  // namespace hfc
