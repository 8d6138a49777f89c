#pragma once
// One agent's side of the lockstep protocol, as a pure state machine: samples and time in, decisions
// out (AgentLockstep::Outputs), no DDS and no clock.  hfc_agent's node feeds it what its readers take
// and writes what it decides; the tests drive it with a fake clock.
//
// Protocol (the same order as hfc_sim, so the two runs are equal):
//   start-up  wait until the adapter reports every peer matched (the plant; unless rebuilt also every
//             out-neighbour, every in-neighbour and the monitor), at most ready_timeout; then, if the
//             plant is already running, rejoin (every neighbour taken as lost until its errors arrive),
//             else publish the virtual error for step 0.  Report READY.
//   step k    on the plant's state for step k, wait for each in-neighbour's error that step k wants
//             (NeighbourFilter: delays, injected drops), at most step_timeout / 2 per neighbour (then it
//             is marked lost and not waited for until it sends again; a neighbour whose writer is not
//             alive is not waited for either); run UavAgent::step; publish this UAV's virtual error
//             for step k + 1, then the command and diagnostics of step k (the error first, so that it
//             is on its way before the plant can send the next states).
//   repair    the lockstep streams are BEST_EFFORT.  Waiting with nothing new for RepairTimer::after(),
//             the agent re-publishes its last command and its last error (the error sample repeats the
//             previous step's error too); a state for the step it already answered is the plant asking
//             again, and is answered at once.  Duplicates change nothing anywhere.
//   end       on the plant's final state: DONE, exit 0.  The plant done but its final state lost for 2 s:
//             DONE, exit 0.
//   cut off   flying, no state for rebuild_after, or only states saying that the plant no longer hears
//             this agent (agent_lost) for rebuild_after: FAILED and kRebuild (the caller builds a new
//             participant, which rejoins as a restarted agent does).  Not ready in time: exit 4 (a rebuilt
//             node: kRebuild).  No first state within max(ready_timeout, 2 step_timeout): exit 4.
//   lagging   a backlog of states whose newest says agent_lost is skipped: the agent rejoins at the newest.
//   gap       a state later than the next step restarts the controller there from the measurement (the
//             virtual agent at the measured position and velocity, W_hat = 0).
// Real time (not lockstep) never waits for neighbours: the newest error of a step <= the wanted one is used.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agents/uav_agent.hpp"
#include "common/lockstep_protocol.hpp"
#include "scenario/scenario.hpp"

namespace hfc::agents {

/// The plant's state sample for this UAV, as the adapter decoded it.
struct StateSample {
  int uav_id = 0;
  std::int64_t step = 0;
  double t = 0.0;  ///< [s]
  UavState state;
  bool final_step = false;
  bool command_applied = true;  ///< the plant applied this UAV's own command over the last step
  bool agent_lost = false;      ///< the plant no longer waits for this agent
};

/// A virtual error sample (Eq 13) for step `step`, with the previous step's when it continues a series.
struct ErrorSample {
  int uav_id = 0;
  std::int64_t step = 0;
  VirtualError error;
  std::optional<VirtualError> previous;  ///< the error of step - 1 (fills a gap left by a lost sample)
};

/// What the adapter took from its readers in one drain (and the edge events filed since the last one).
/// AgentLockstep::on_drain applies it in the protocol's order, not the order the readers were taken in.
struct AgentDrain {
  struct EdgeEvent {
    size_t edge = 0;
    bool matched = false;  ///< the in-neighbour's error writer is matched now (or no longer)
  };
  std::vector<StateSample> states;
  std::vector<PlantPhase> plant;
  std::vector<EdgeEvent> edge_events;
  std::vector<std::pair<size_t, ErrorSample>> errors;  ///< (in-edge, sample)
};

/// What the adapter's discovery says (DDS matching), for the start-up check.  Matched readers count
/// whoever they are: a topic tool reading this UAV's errors counts as an out-neighbour (one that missed
/// the error of step 0 gets it again from the repair).
struct AgentMatching {
  bool plant_state = false;     ///< this UAV's state topic has a writer
  bool plant_commands = false;  ///< its command topic has a reader
  int error_readers = 0;        ///< readers of its virtual-error topic
  std::vector<bool> in_edges;   ///< per in-neighbour (in_neighbours order): its error topic has a writer
  bool monitor = false;         ///< the diagnostics topic has a reader
};

/// ALIVE / STALE / LOST of an in-edge, as its receiver reports it.
enum class EdgeHealthState { kAlive, kStale, kLost };

/// What an agent reports about itself (AgentStatus), for the plant and the monitor.
struct AgentReport {
  struct Edge {
    int from_uav = 0;
    double rate_hz = 0.0;
    double age_s = -1.0;  ///< -1: nothing received yet
    std::uint64_t received = 0, drops = 0;
    EdgeHealthState state = EdgeHealthState::kAlive;
    NeighbourFilter::EdgeCounts injected;
    std::uint64_t timeouts = 0;
  };
  AgentPhase phase = AgentPhase::kStarting;
  std::int64_t next_step = 0, start_step = 0;
  std::uint64_t steps = 0, invalid_inputs = 0;
  std::vector<Edge> edges;
  UavAgent::Counts state_link;
};

class AgentLockstep {
 public:
  struct Params {
    int uav_id = 1;              ///< 1-based
    bool expect_monitor = true;  ///< publish diagnostics (the adapter waits for a monitor before READY)
    bool rebuilt = false;        ///< replaces a node that was cut off: it waits for the plant only
    Seconds repair_min = 0.002;  ///< RepairTimer bounds [s]
    Seconds repair_max = 0.05;
  };

  /// Where the decisions go: the DDS adapter writes samples, the tests record them.
  class Outputs {
   public:
    virtual ~Outputs() = default;
    /// The command (and, with a monitor, the diagnostics) of step k.  `repeat`: the same again.
    virtual void command(std::int64_t k, const UavController::Output& out, bool repeat) = 0;
    virtual void error(const ErrorSample& e, bool repeat) = 0;
    /// No command follows: send the diagnostics gathered so far.  Called just before a final status (the
    /// monitor ends a UAV's records on it; samples of two writers are not ordered, but sent first they
    /// are on their way first).
    virtual void end_of_records() = 0;
    virtual void status(const AgentReport& report) = 0;
    virtual void log(LogLevel level, const std::string& message) = 0;
  };

  /// What run-loop iterations end in.
  enum class Outcome { kContinue, kExit, kRebuild };
  struct Result {
    Outcome outcome = Outcome::kContinue;
    int exit_code = 0;          ///< with kExit
    Seconds wake_at = 0.0;      ///< poll again by then at the latest (sooner when a sample arrives)
  };

  AgentLockstep(const Scenario& s, const Params& p, Outputs& out, Seconds now);

  // ---- events (the adapter calls these from its main thread, in arrival order) ----
  void on_state(const StateSample& m, Seconds now);
  void on_error(size_t edge, const ErrorSample& m, Seconds now);
  void on_plant_phase(PlantPhase p, Seconds now);
  /// In-edge j's writer is matched (DDS discovery), or no longer: unmatched once its participant is gone
  /// (closed, or silent for the participant lease).  An unmatched writer that was matched is not waited
  /// for.  (Not DDS liveliness: a finite liveliness lease, like a deadline, restarts a timer on every
  /// sample written and received, and waking the timer thread twice per sample cost the swarm a third of
  /// its speed: docs/benchmarks.md.)
  void on_edge_writer(size_t edge, bool matched);
  /// One drain, in this order: the states, the plant's phases, the edge events, then the errors.
  void on_drain(const AgentDrain& d, Seconds now);
  /// The adapter's view of discovery.
  void on_matching(const AgentMatching& m);
  /// What `m` still lacks before READY, as the log names it ("" when nothing): the plant's state writer
  /// and command reader; unless rebuilt (a rebuilt node rejoins with every neighbour taken as lost, and
  /// a neighbour or a monitor gone for good must not keep it out) also a reader per out-neighbour, a
  /// writer per in-neighbour, and with a monitor expected, the monitor.
  std::string unmatched(const AgentMatching& m) const;

  /// Runs the protocol as far as the samples received allow.
  Result poll(Seconds now);

  /// True while the agent waits for neighbour errors (their arrival should wake it).
  bool waiting_for_errors() const { return waiting_errors_; }
  AgentPhase phase() const { return phase_; }
  std::uint64_t steps() const { return steps_; }
  std::int64_t next_step() const { return agent_->next_step(); }
  std::uint64_t invalid_inputs() const { return invalid_inputs_; }
  std::uint64_t recovered_errors() const { return recovered_errors_; }
  std::uint64_t repairs() const { return repairs_; }
  /// In-neighbour j's UAV id (1-based).
  int neighbour_id(size_t j) const { return neighbours_[j].index + 1; }
  size_t in_degree() const { return neighbours_.size(); }
  /// The status to publish now (also sent by the machine itself twice a second while running).
  AgentReport report(Seconds now);

 private:
  enum class Stage { kMatching, kSettling, kAwaitState, kAwaitErrors, kEnded };

  struct Edge {
    std::map<std::int64_t, VirtualError> errors;  ///< by step
    bool lost = false;                            ///< timed out: not waited for until it sends again
    bool alive = true, ever_alive = false;  ///< its writer is matched; it has been
    std::uint64_t timeouts = 0;
    // Receive-side health.
    std::uint64_t received = 0, obtained = 0, window_count = 0;
    std::int64_t first = -1, newest = -1;
    Seconds last_rx = -1.0, window_start = 0.0;
    double rate = 0.0;
    std::uint64_t drops() const;
  };

  Result end(int code, AgentPhase phase, Seconds now);
  Result rebuild(Seconds now);
  void publish_error(bool repeat);
  void send_status(AgentPhase phase, Seconds now);
  bool gone(size_t j) const;
  bool gather(std::int64_t k);
  bool begin_step(Seconds now, Result& r);
  /// false: the controller diverged (a non-finite command), and the agent must end.
  bool finish_step(Seconds now);
  void log(LogLevel l, const std::string& m) { out_.log(l, m); }
  EdgeHealthState edge_state(size_t j, Seconds now) const;

  const Scenario& s_;
  Params p_;
  Outputs& out_;
  int index_;
  bool lockstep_;
  std::vector<InNeighbour> neighbours_;
  int out_degree_ = 0;  ///< UAVs that receive this one's errors
  std::optional<UavAgent> agent_;
  std::int64_t max_delay_ = 0;

  Stage stage_ = Stage::kMatching;
  AgentPhase phase_ = AgentPhase::kStarting;
  Seconds created_, stage_since_, last_status_ = -1e9, last_publish_ = 0.0, last_progress_ = 0.0;
  std::string missing_ = "(not yet checked)";
  PlantPhase plant_phase_ = PlantPhase::kWaiting;
  std::optional<Seconds> plant_done_at_;
  std::optional<Seconds> unheard_since_;
  bool joining_ = false, first_ = true, waiting_errors_ = false, published_error_ = false;
  bool swarm_flying_ = false;  ///< before the first state, a neighbour's error past step 0 arrived
  bool plant_seen_ = false;    ///< a plant status arrived (TRANSIENT_LOCAL: at once when matched)
  std::deque<StateSample> states_;
  std::vector<Edge> edges_;

  // The step in progress (kAwaitErrors) and the last one answered.
  StateSample current_;
  std::vector<NeighbourFilter::Want> wants_;
  std::vector<char> delivered_;
  Seconds errors_deadline_ = 0.0;
  std::optional<std::int64_t> answered_step_;
  UavController::Output last_output_;
  ErrorSample last_error_;
  std::int64_t start_step_ = 0;
  RepairTimer repair_;
  Seconds step_started_ = 0.0;

  std::uint64_t steps_ = 0, invalid_inputs_ = 0, recovered_errors_ = 0, repairs_ = 0;
};

}  // namespace hfc::agents
