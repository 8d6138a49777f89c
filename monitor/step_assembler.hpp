#pragma once
// The monitor's side of the protocol, as a pure state machine: the plant's telemetry and the agents'
// diagnostics in (by step and batched; each writer's in order, the writers' in any order), complete
// steps out in step order, and the decisions about what will never come.  No DDS and no clock; the
// monitor node feeds it and records what it hands out.
//
//   complete   a step is complete when its telemetry is here and every agent's diagnostics are, except
//              those of agents the plant no longer waits for (agent_lost in the telemetry).
//   passed     the record streams are RELIABLE, so each writer's samples arrive in order: what a writer
//              has passed never comes.  At once, without waiting to be stuck:
//                - a step whose telemetry is here, and whose missing diagnostics are all of agents whose
//                  diagnostics of a later step are here, is recorded without them (a partial step: those
//                  UAVs' controller fields keep their last values; an agent restarted or rebuilt writes
//                  afresh from its rejoin, and a monitor rebuilt hears each writer from its new match);
//                - steps without telemetry before a later step's telemetry are a gap (a monitor paused past
//                  the participant lease: the writers drop it, match it again, and being VOLATILE never
//                  resend what it missed).  Only the telemetry of the writer of the last recorded step (the
//                  first writer, before any) counts, and the same per agent for its diagnostics: a second
//                  writer on a topic (a forged or stray sample of a later step, without DDS Security) must
//                  not make the plant's steps a gap, or an agent's diagnostics given up.
//   give up    stuck (no step recorded for step_timeout, or the plant has ended), while a later step's
//              telemetry is here, a step whose telemetry is here is recorded without the diagnostics
//              still missing (of agents whose writers have sent nothing later).
//   rebuild    flying, no step recorded for rebuild_after (and no plant status saying it waits) while the
//              plant has not ended: the node rebuilds its participant, once per rebuild_after.  A plant
//              stopped past the participant lease can drop the monitor for good (Fast DDS 2.9 rediscovers it
//              but never matches its readers again); a new participant is matched afresh, and the steps
//              missed meanwhile become a gap.
//   stopped    a poll more than 1 s after the last is time this process did not run: it moves the
//              progress time, so it is not taken for a stalled swarm.  Stopped for the participant lease
//              or longer (rebuild_after_stop), the writers have dropped this participant, and Fast DDS 2.9
//              may not match it again (CI: a monitor SIGSTOPped 8 s got nothing more, and the plant ended
//              before the rebuild_after rebuild): the node rebuilds at once.
//   end        every planned step recorded: done (0), after waiting up to 3 s for the final status of
//              the plant and of every agent.  2 s after the plant's end, its last steps are recorded with
//              what came (samples of different writers are not ordered: an agent's DONE may overtake its
//              last diagnostics).  The plant failed or done with steps still missing, 2 s after the later
//              of that and the last recorded step: 3 (diverged) or 1.  No step for
//              3 step_timeouts while flying, or no run for 2 (4 while the plant waits) ready_timeouts: 4.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/lockstep_protocol.hpp"
#include "monitor/record_builder.hpp"

namespace hfc::monitor {

/// The plant's telemetry of one step.
struct TelemetryStep {
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<PlantSide> uavs;
  std::vector<char> agent_lost;  ///< per UAV: the plant no longer waits for its agent
  std::uint64_t held_commands = 0, deadline_misses = 0;
  std::uint64_t writer = 0;  ///< who wrote it (the node: a hash of the writer's GUID)
};

class StepAssembler {
 public:
  struct Params {
    int n_uavs = 0;
    std::int64_t total_steps = 0;
    Seconds step_timeout = 10.0, ready_timeout = 30.0;
    Seconds rebuild_after = 20.0;  ///< flying, no step for this long: rebuild the participant
    Seconds rebuild_after_stop = 0.0;  ///< stopped this long (the participant lease): rebuild; 0: never
  };

  /// A step ready to record: its telemetry and each UAV's diagnostics (missing ones: nullopt).
  struct Step {
    TelemetryStep telemetry;
    std::vector<std::optional<ControllerSide>> diag;
    bool partial = false;  ///< recorded without some diagnostics that never came
  };

  enum class Outcome { kContinue, kDone };
  struct Result {
    std::vector<Step> steps;                                  ///< in step order
    std::vector<std::pair<std::int64_t, std::int64_t>> gaps;  ///< new gaps [from, to)
    std::uint64_t partial = 0;                                ///< new partial steps
    std::optional<Seconds> stopped_for;                       ///< this process did not run for so long
    bool rebuild = false;  ///< rebuild the DDS participant (and its readers): no step for rebuild_after
    std::string rebuild_reason;  ///< with rebuild: why, as the log says it
    Outcome outcome = Outcome::kContinue;
    int exit_code = 0;
    std::string failure;
    Seconds wake_at = 0.0;
  };

  StepAssembler(const Params& p, Seconds now);

  void on_telemetry(TelemetryStep t);
  /// `writer`: who wrote it (the node: a hash of the writer's GUID; see plant_writer_).
  void on_diagnostics(int uav_id, std::int64_t step, const ControllerSide& c, std::uint64_t writer = 0);
  /// The same, from UAV `topic_uav`'s diagnostics topic, which only that UAV's agent may write (DDS
  /// Security): diagnostics claiming another UAV are a buggy or hostile writer's, ignored and counted in
  /// foreign_diagnostics().  False when ignored.
  bool on_diagnostics(int topic_uav, int uav_id, std::int64_t step, const ControllerSide& c, std::uint64_t writer = 0) {
    if (topic_uav != uav_id) {
      ++foreign_;
      return false;
    }
    on_diagnostics(uav_id, step, c, writer);
    return true;
  }
  std::uint64_t foreign_diagnostics() const { return foreign_; }
  /// The plant's status (phase; the step it is at; its message, e.g. "diverged").
  void on_plant(PlantPhase phase, std::int64_t step, const std::string& message, Seconds now);
  /// An agent's status phase (the end waits for every agent's final one).
  void on_agent(int uav_id, AgentPhase phase);

  Result poll(Seconds now);
  /// The adapter finished the rebuild a poll asked for at `now`.  The time it took is neither a stop
  /// nor a lack of progress: under ThreadSanitizer a rebuild took 8 s, and without this every rebuild
  /// read as another stop past the lease and asked for the next one, forever.
  void rebuilt(Seconds now);

  std::int64_t next_step() const { return next_; }
  std::uint64_t recorded() const { return recorded_; }
  std::uint64_t partial_steps() const { return partial_steps_; }
  const std::vector<std::pair<std::int64_t, std::int64_t>>& gaps() const { return gaps_; }
  const std::vector<std::pair<std::int64_t, std::int64_t>>& partial_ranges() const { return partial_ranges_; }
  std::optional<PlantPhase> plant_phase() const { return plant_phase_; }
  /// Steps held in memory, waiting (for the tests: nothing leaks).
  std::size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    std::optional<TelemetryStep> telemetry;
    std::vector<std::optional<ControllerSide>> diag;
    std::vector<std::uint64_t> diag_writer;  ///< per UAV: who wrote diag[i]
    int diag_count = 0;
  };
  enum class Stage { kRecording, kFinalWait, kEnded };

  Pending& at(std::int64_t k);
  bool complete(const Pending& p) const;
  bool settled(std::int64_t k, const Pending& p) const;
  bool plant_ended() const;
  void take(std::map<std::int64_t, Pending>::iterator it, bool partial, Result& r);
  Result finish(Result r, int code, const std::string& failure, Seconds now);

  Params p_;
  Stage stage_ = Stage::kRecording;
  std::map<std::int64_t, Pending> pending_;
  std::int64_t next_ = 0;
  std::uint64_t recorded_ = 0, partial_steps_ = 0, foreign_ = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> gaps_, partial_ranges_;
  Seconds last_poll_, progress_at_;
  std::optional<Seconds> first_at_, ended_at_, final_wait_since_;
  std::optional<PlantPhase> plant_phase_;
  std::int64_t plant_step_ = 0;
  std::string plant_message_;
  Seconds plant_heard_ = -1e9;
  Seconds rebuilt_at_ = -1e9;
  std::map<int, AgentPhase> agents_;
  std::int64_t telemetry_past_ = -1;    ///< the latest step whose telemetry came from plant_writer_
  std::optional<std::uint64_t> plant_writer_;  ///< the writer of the last recorded step's telemetry
  /// Per UAV: the writer of its diagnostics in the last recorded step (the first writer, before any), and
  /// the latest step whose diagnostics came from it.  As for the telemetry, a second writer on the topic
  /// must not make the agent's own diagnostics be given up.
  std::vector<std::optional<std::uint64_t>> diag_writer_;
  std::vector<std::int64_t> diag_past_;
};

}  // namespace hfc::monitor
