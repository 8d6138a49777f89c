// The end of a run: what each node waits for after its last step, against the launcher's graces.
#include "common/end_of_run.hpp"

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(EndOfRun, ThePlantWaitsForTheMonitorOnEveryOutcome) {
  for (const bool ok : {true, false}) {
    const EndOfRunWaits w = end_of_run_waits(NodeRole::kPlant, ok);
    EXPECT_GT(w.records, 0.0) << "the monitor needs the steps up to a failure too";
    EXPECT_GT(w.status, 0.0);
    EXPECT_LT(w.status, w.records);
  }
}

TEST(EndOfRun, AnAgentWaitsForItsDiagnosticsOnlyOnSuccess) {
  EXPECT_GT(end_of_run_waits(NodeRole::kAgent, true).records, 0.0);
  EXPECT_EQ(end_of_run_waits(NodeRole::kAgent, false).records, 0.0);
  EXPECT_GT(end_of_run_waits(NodeRole::kAgent, false).status, 0.0);  // its FAILED reaches the monitor
}

TEST(EndOfRun, AFailedAgentEndsOnItsOwnWithinTheLaunchersGrace) {
  // After the plant has failed, an agent sees the FAILED status (within a status period) and ends: it
  // must be gone before hfc_launch sends SIGTERM, which would turn its exit code into "interrupted".
  const EndOfRunWaits w = end_of_run_waits(NodeRole::kAgent, false);
  EXPECT_LT(w.records + w.status, kFailedRunGrace);
}

TEST(EndOfRun, AnAgentStoppedDuringItsWaitsIsKilledOnlyAfterThem) {
  // SIGTERM does not cut a wait for acknowledgements short: a node stopped at its end ends within
  // its waits, and the launcher's SIGKILL comes only after the SIGTERM grace.
  const EndOfRunWaits w = end_of_run_waits(NodeRole::kAgent, false);
  EXPECT_LT(w.records + w.status, kStopGrace);
}

}  // namespace
}  // namespace hfc
