#pragma once
// The plant's side of the lockstep protocol, as a pure state machine: samples and time in, decisions
// out (PlantLockstep::Outputs), no DDS and no clock.  It owns the airframes (SwarmPlant) and the command
// policy (CommandArbiter); hfc_plant's node feeds it commands and agent status and writes what it decides.
//
//   start-up  wait until every configured agent reports READY (or RUNNING) and the adapter reports its
//             state reader, every command writer and (unless told not to expect one) a monitor matched;
//             after ready_timeout: FAILED, exit 4, naming each missing UAV and why.
//   step k    publish every UAV's state for step k; collect each UAV's command for step k.  Lockstep:
//             wait for every agent that is not lost and whose command is not an injected drop, at most
//             step_timeout (time this process did not run, over 1 s between polls, is added: stopped is
//             not waiting); a UAV without a command then is held and marked lost (not waited for until it
//             sends again).  Real time: until the step's wall deadline; a late UAV is held (a deadline
//             miss).  Then the telemetry of step k, and [t_k, t_{k+1}] is integrated.
//   repair    the lockstep streams are BEST_EFFORT: waiting with nothing new for RepairTimer::after(),
//             the plant publishes the state again to each UAV whose command is missing.
//   commands  validated (CommandArbiter), and accepted only from the participant that announced itself as
//             that UAV's agent (AgentStatus).  A second participant claiming a UAV takes over only once
//             the first is silent for edge_lost_after, or done or failed (a restart).  A past step from the
//             owner is a duplicate or a late answer and changes nothing, except that a lost agent that is
//             back is waited for again from the next step.
//   end       publish the final state (final_step) and DONE; then linger: the final state is best effort,
//             so it is published again every final_repeat to each UAV whose agent has not said DONE, until
//             every agent has (or for `linger` at most), then exit 0.  A non-finite state, or an agent
//             that says DIVERGED: FAILED, exit 3, at once.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/lockstep_protocol.hpp"
#include "scenario/scenario.hpp"
#include "plant/command_arbiter.hpp"
#include "plant/swarm_plant.hpp"

namespace hfc::plant {

/// One UAV's state sample (UavState), as the plant publishes it.
struct StateOut {
  int uav_id = 0;
  std::int64_t step = 0;
  double t = 0.0;
  UavState state;
  bool final_step = false;
  bool command_applied = true;
  bool agent_lost = false;
};

/// The plant's record of one step for the monitor (PlantTelemetry).
struct TelemetryOut {
  struct Uav {
    UavState state;
    Vec6 w = Vec6::Zero();
    Vec4 applied = Vec4::Zero();
    CommandMode mode = CommandMode::kFresh;
    bool agent_lost = false;
  };
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<Uav> uavs;
  std::uint64_t held_commands = 0, deadline_misses = 0;
  double step_rate = 0.0;
};

/// What the plant reports about itself (PlantStatus).
struct PlantReport {
  struct Link {
    LinkFaults::Counts injected;
    std::uint64_t held = 0, failsafe = 0;
    bool lost = false;
  };
  PlantPhase phase = PlantPhase::kWaiting;
  std::int64_t step = 0, total_steps = 0;
  bool realtime = false;
  double rate_factor = 1.0;
  std::string message;
  std::vector<Link> commands;  ///< per UAV
  std::uint64_t rejected[kCommandRejectReasons] = {};
};

/// What the adapter took from its readers in one drain, decoded.  PlantLockstep::on_drain applies it in
/// the protocol's order, not the order the readers were taken in.
struct PlantDrain {
  struct Status {
    int topic_uav = 0;  ///< the status topic's UAV (1-based)
    int uav_id = 0;     ///< what the sample says
    ParticipantId who{};
    AgentPhase phase = AgentPhase::kStarting;
    std::int64_t pid = 0;
  };
  struct Command {
    int topic_uav = 0;  ///< the command topic's UAV (1-based)
    int uav_id = 0;     ///< what the sample says
    std::int64_t step = 0;
    Vec4 forces = Vec4::Zero();
    ParticipantId who{};
  };
  std::vector<Status> statuses;
  std::vector<Command> commands;
};

/// What the adapter's discovery says (DDS matching) for the start-up check.
struct PlantMatching {
  std::vector<bool> state_reader;  ///< per UAV: its state topic has a reader
  int command_writers = 0;         ///< command topics with a writer
  bool monitor = true;             ///< a monitor reads the telemetry (or none is expected)
  /// dds.batched_lockstep: one state topic and one command topic for all UAVs, so matching counts
  /// endpoints, not UAVs.  UAV i's links count as matched once the state batch has at least as many
  /// readers, and the command batch as many writers, as the UAVs' agents have distinct participants
  /// (their statuses' writers).  state_reader and command_writers are then derived from these.
  bool batched = false;
  int state_batch_readers = 0;
  int command_batch_writers = 0;
};

class PlantLockstep {
 public:
  struct Params {
    bool expect_monitor = true;
    Seconds repair_min = 0.002;  ///< RepairTimer bounds [s]
    Seconds repair_max = 0.05;
    Seconds linger = 2.0;         ///< after DONE: the final state reaches every agent, this long at most
    Seconds final_repeat = 0.02;  ///< meanwhile it is published again this often
  };

  class Outputs {
   public:
    virtual ~Outputs() = default;
    virtual void state(const StateOut& s, bool repeat) = 0;
    virtual void telemetry(const TelemetryOut& t) = 0;
    virtual void status(const PlantReport& r) = 0;
    virtual void log(LogLevel level, const std::string& message) = 0;
  };

  enum class Outcome { kContinue, kExit };
  struct Result {
    Outcome outcome = Outcome::kContinue;
    int exit_code = 0;
    Seconds wake_at = 0.0;
  };

  PlantLockstep(const Scenario& s, const Params& p, Outputs& out, Seconds now);

  // ---- events ----
  void on_agent_status(int uav_id, const ParticipantId& who, AgentPhase phase, std::int64_t pid, Seconds now);
  /// A command taken from UAV `topic_uav`'s command topic (1-based).
  void on_command(int topic_uav, int uav_id, std::int64_t step, const Vec4& forces, const ParticipantId& who,
                  Seconds now);
  void on_matching(const PlantMatching& m);
  /// One drain: the agents' statuses first, then the commands (a restarted agent's status and first
  /// command often come in the same drain, and the command is its owner's only once the status has
  /// claimed the UAV; else it would count as an impostor).
  void on_drain(const PlantDrain& d, Seconds now);

  Result poll(Seconds now);

  // ---- for the adapter ----
  PlantPhase phase() const { return phase_; }
  /// The step whose commands are being collected, and how many UAVs' commands for it are still awaited.
  std::int64_t current_step() const { return current_; }
  int awaited() const;
  std::int64_t steps() const { return plant_.step_index(); }
  std::uint64_t repairs() const { return repairs_; }
  std::uint64_t rejected() const { return rejected_; }
  /// The run's figures: the wall time from the first step to the last [s], and the percentiles of the
  /// per-step round trip (states out -> every command in) [us].
  struct RunStats {
    Seconds wall = 0.0;
    double p50_us = 0.0, p99_us = 0.0;
  };
  RunStats run_stats() const;
  /// The status as of now (what is published once a second and at every phase change).
  PlantReport report(PlantPhase phase, const std::string& message = "") const;

 private:
  enum class Stage { kWaitingReady, kCollecting, kPacing, kLinger, kEnded };

  std::string not_ready() const;
  void begin_step(Seconds now);
  bool complete(std::int64_t k) const;
  Result finish_step(Seconds now);
  void send_status(PlantPhase phase, Seconds now, const std::string& message = "");
  StateOut state_of(int i, bool final_step) const;
  void publish_states(bool final_step, bool repeat_missing, Seconds now);
  Result linger(Seconds now);
  Result end(int code, PlantPhase phase, Seconds now, const std::string& message = "");
  void log(LogLevel l, const std::string& m) { out_.log(l, m); }

  const Scenario& s_;
  Params p_;
  Outputs& out_;
  int n_;
  bool lockstep_;
  SwarmPlant plant_;
  CommandArbiter arbiter_;
  std::int64_t total_;
  Seconds period_;  ///< real time: wall seconds per step

  Stage stage_ = Stage::kWaitingReady;
  PlantPhase phase_ = PlantPhase::kWaiting;
  Seconds created_, t0_ = 0.0, last_poll_ = 0.0, deadline_ = 0.0, step_start_ = 0.0, last_states_ = 0.0;
  Seconds status_at_ = -1e9, rate_mark_ = 0.0, wall_ = 0.0, linger_until_ = 0.0;
  int exit_code_ = 0;  ///< what kEnded repeats
  std::int64_t rate_steps_ = 0;
  double step_rate_ = 0.0;
  PlantMatching matching_;

  std::int64_t current_ = 0;
  std::vector<std::map<std::int64_t, Vec4>> commands_;  ///< per UAV, by step
  std::vector<std::optional<ParticipantId>> owner_;     ///< the participant of each UAV's agent
  std::vector<Seconds> agent_seen_;                     ///< its last status
  std::vector<int> agent_phase_;                        ///< AgentPhase, -1 before any status
  std::vector<char> lost_;                              ///< lockstep: not waited for (timed out)
  std::vector<std::set<std::int64_t>> dropped_;         ///< recent steps whose command was an injected loss
  std::vector<CommandMode> modes_;                      ///< what the last step applied
  std::vector<Vec4> applied_;
  bool rejoined_ = false;
  int diverged_uav_ = 0;  ///< the UAV whose agent said AgentPhase::kDiverged (its owner), 0 for none
  bool repaired_this_step_ = false;
  std::uint64_t held_ = 0, deadline_misses_ = 0, rejected_ = 0, rejected_logged_ = 0, repairs_ = 0;
  RepairTimer repair_;
  std::vector<float> round_trip_us_;
};

}  // namespace hfc::plant
