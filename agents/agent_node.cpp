#include "agents/agent_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <optional>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "agents/uav_agent.hpp"
#include "common/dds/eigen_array.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "idl/hfcPubSubTypes.h"

namespace hfc::agents {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct AgentNode::Impl : public fdds::DataReaderListener {
  Impl(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> logger)
      : s(scenario),
        opt(options),
        index(options.uav_id - 1),
        log(std::move(logger)),
        participant(scenario.dds, scenario.size(), "agent-" + std::to_string(options.uav_id)),
        neighbours(scenario.graph->in_neighbours(index)) {
    agent.emplace(scenario, index, scenario.initial_state(index));
    for (int j = 0; j < scenario.size(); ++j)
      for (const InNeighbour& nb : scenario.graph->in_neighbours(j))
        if (nb.index == index) ++out_degree;
    using namespace hfc::msg;
    state_reader = participant.reader<UavStatePubSubType>(dds::state_topic(opt.uav_id), dds::kLockstepProfile);
    command_writer = participant.writer<MotorCommandPubSubType>(dds::kCommandTopic, dds::kLockstepProfile);
    error_writer = participant.writer<VirtualErrorPubSubType>(dds::virtual_error_topic(opt.uav_id), dds::kErrorProfile);
    if (opt.expect_monitor)
      diag_writer = participant.writer<AgentDiagnosticsPubSubType>(dds::kDiagnosticsTopic, dds::kRecordProfile);
    status_writer = participant.writer<AgentStatusPubSubType>(dds::kAgentStatusTopic, dds::kStatusProfile);
    plant_status_reader = participant.reader<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    errors.resize(neighbours.size());
    edge_stats.resize(neighbours.size());
    edge_dds = std::vector<EdgeDds>(neighbours.size());
    lost.assign(neighbours.size(), 0);
    timeouts.assign(neighbours.size(), 0);
    for (const InNeighbour& nb : neighbours) {
      const auto it = scenario.faults.edges.find({nb.index + 1, opt.uav_id});
      if (it != scenario.faults.edges.end()) max_delay = std::max(max_delay, it->second.delay_steps);
    }
    // Readers only for in-neighbours: the graph decides who listens to whom.
    for (const InNeighbour& n : neighbours)
      error_readers.push_back(
          participant.reader<VirtualErrorPubSubType>(dds::virtual_error_topic(n.index + 1), dds::kErrorProfile));
    diag.uav_id(static_cast<uint16_t>(opt.uav_id));
    command.uav_id(static_cast<uint16_t>(opt.uav_id));
    error_sample.uav_id(static_cast<uint16_t>(opt.uav_id));
    // Listeners last, once every member they touch exists.
    for (fdds::DataReader* r : all_readers()) r->set_listener(this);
  }

  ~Impl() override {
    // Stop callbacks into this object, and let one in progress finish, before its members go.
    for (fdds::DataReader* r : all_readers()) r->set_listener(nullptr);
    participant.close();
  }

  std::vector<fdds::DataReader*> all_readers() {
    std::vector<fdds::DataReader*> r = error_readers;
    r.push_back(state_reader);
    r.push_back(plant_status_reader);
    return r;
  }

  // ---- listener (DDS threads): only records and wakes the main thread ----
  int edge_of(const fdds::DataReader* reader) const {
    for (size_t j = 0; j < error_readers.size(); ++j)
      if (error_readers[j] == reader) return static_cast<int>(j);
    return -1;
  }

  void on_requested_deadline_missed(fdds::DataReader* reader, const fdds::RequestedDeadlineMissedStatus&) override {
    const int j = edge_of(reader);
    if (j >= 0) edge_dds[static_cast<size_t>(j)].deadline_missed.store(true, std::memory_order_release);
  }

  void on_liveliness_changed(fdds::DataReader* reader, const fdds::LivelinessChangedStatus& st) override {
    const int j = edge_of(reader);
    if (j < 0) return;
    edge_dds[static_cast<size_t>(j)].alive.store(st.alive_count > 0, std::memory_order_release);
    edge_dds[static_cast<size_t>(j)].ever_alive.store(true, std::memory_order_release);
    {
      std::lock_guard<std::mutex> lock(mutex);
      woken = true;
    }
    cv.notify_one();
  }

  void on_data_available(fdds::DataReader* reader) override {
    // A neighbour's error usually arrives while this agent waits for its state: it is drained then,
    // without a wake-up of its own.  Only a main thread that waits for errors is woken by one.
    if (reader != state_reader && reader != plant_status_reader && !waiting_for_errors.load(std::memory_order_acquire))
      return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      woken = true;
    }
    cv.notify_one();
  }

  /// Waits for a listener wake-up (at most 1 ms, so a notification DDS never delivers costs at most that),
  /// then takes every available sample from every reader.  Main thread only.
  void wait_and_drain() {
    if (running && Clock::now() - last_status > std::chrono::milliseconds(500)) {
      last_status = Clock::now();
      publish_status(msg::AgentPhase::AGENT_RUNNING);  // keeps edge health current while waiting
    }
    if (Clock::now() - last_assert > std::chrono::milliseconds(200)) {
      last_assert = Clock::now();
      error_writer->assert_liveliness();  // waiting is not dying (MANUAL_BY_TOPIC, hfc_error profile)
    }
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait_for(lock, std::chrono::milliseconds(1), [this] { return woken; });
      woken = false;
    }
    drain();
  }

  void drain() {
    fdds::SampleInfo info;
    for (msg::UavState m; state_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
      if (info.valid_data) states.push_back(m);
    for (msg::PlantStatus m; plant_status_reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
      if (info.valid_data) plant_phase = m.phase();
    for (size_t j = 0; j < error_readers.size(); ++j) {
      for (msg::VirtualError m; error_readers[j]->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;) {
        if (!info.valid_data) continue;
        if (m.uav_id() != neighbours[j].index + 1 || !dds::all_finite(m.delta_x_bar()) ||
            !dds::all_finite(m.delta_v_bar())) {
          ++invalid_inputs;
          log->warn("rejected a virtual error on {} (uav_id {}, step {}, delta_x_bar[0] {})",
                    dds::virtual_error_topic(neighbours[j].index + 1), m.uav_id(), m.step(), m.delta_x_bar()[0]);
          continue;
        }
        errors[j][m.step()] = VirtualError{dds::get<3>(m.delta_x_bar()), dds::get<3>(m.delta_v_bar())};
        EdgeStats& e = edge_stats[j];
        e.note(m.step());
        edge_dds[j].deadline_missed.store(false, std::memory_order_release);
        if (lost[j]) {
          lost[j] = 0;
          log->info("UAV {} is back (virtual error of step {})", neighbours[j].index + 1, m.step());
        }
        // The repeated previous step fills a gap left by a lost sample (and is identical otherwise).
        if (m.has_previous() && dds::all_finite(m.previous_delta_x_bar()) && dds::all_finite(m.previous_delta_v_bar()) &&
            !errors[j].count(m.step() - 1) && m.step() - 1 >= agent->next_step() - max_delay) {
          errors[j][m.step() - 1] =
              VirtualError{dds::get<3>(m.previous_delta_x_bar()), dds::get<3>(m.previous_delta_v_bar())};
          e.recovered(m.step() - 1);
          ++recovered_errors;
        }
      }
    }
  }

  // ---- helpers (main thread) ----
  static int matched_count(fdds::DataReader* r) {
    fdds::SubscriptionMatchedStatus st;
    r->get_subscription_matched_status(st);
    return st.current_count;
  }
  static int matched_count(fdds::DataWriter* w) {
    fdds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count;
  }

  /// What is still missing before READY; empty when ready.  A rebuilt node needs the plant only: it
  /// rejoins with every neighbour taken as lost until its errors arrive, and a neighbour or a monitor
  /// that is gone for good must not keep it out.
  std::string missing() const {
    std::ostringstream os;
    if (matched_count(state_reader) < 1) os << " plant state writer;";
    if (matched_count(command_writer) < 1) os << " plant command reader;";
    if (opt.rebuilt) return os.str();
    if (matched_count(error_writer) < out_degree) os << " out-neighbours " << matched_count(error_writer) << "/" << out_degree << ";";
    for (size_t j = 0; j < error_readers.size(); ++j)
      if (matched_count(error_readers[j]) < 1) os << " virtual error of UAV " << neighbours[j].index + 1 << ";";
    if (diag_writer && matched_count(diag_writer) < 1) os << " monitor;";
    return os.str();
  }

  /// Receive-side health of one in-edge: counts, rate, age and the steps that never arrived.
  struct EdgeStats {
    std::uint64_t received = 0;           ///< samples
    std::uint64_t obtained = 0;           ///< distinct steps, including ones recovered from the next sample
    std::int64_t first = -1, newest = -1;
    Clock::time_point last_rx{};
    std::uint64_t window_count = 0;
    Clock::time_point window_start = Clock::now();
    double rate = 0.0;
    void note(std::int64_t step) {
      ++received;
      ++window_count;
      last_rx = Clock::now();
      if (first < 0) first = step;
      if (step > newest) {
        newest = step;
        ++obtained;
      }
    }
    void recovered(std::int64_t) { ++obtained; }
    std::uint64_t drops() const {
      const std::int64_t span = newest < 0 ? 0 : newest - first + 1;
      return span > static_cast<std::int64_t>(obtained) ? static_cast<std::uint64_t>(span) - obtained : 0;
    }
  };

  void publish_status(msg::AgentPhase phase) {
    msg::AgentStatus st;
    const auto now = Clock::now();
    for (size_t j = 0; j < neighbours.size(); ++j) {
      EdgeStats& e = edge_stats[j];
      const double win = std::chrono::duration<double>(now - e.window_start).count();
      if (win > 0.2) {
        e.rate = static_cast<double>(e.window_count) / win;
        e.window_count = 0;
        e.window_start = now;
      }
      msg::EdgeHealth h;
      h.from_uav(static_cast<uint16_t>(neighbours[j].index + 1));
      h.rate_hz(e.rate);
      const double age = e.received ? std::chrono::duration<double>(now - e.last_rx).count() : 1e9;
      h.age_s(e.received ? age : -1.0);
      h.received(e.received);
      const NeighbourFilter::EdgeCounts c = agent->neighbours().counts(j);
      h.drops(e.drops() + c.injected.dropped());
      h.state(edge_state(j, age));
      h.injected_iid(c.injected.dropped_iid);
      h.injected_burst(c.injected.dropped_burst);
      h.injected_blackout(c.injected.dropped_blackout);
      h.stale_steps(c.stale_steps);
      h.timeouts(timeouts[j]);
      st.edges().push_back(h);
    }
    const UavAgent::Counts a = agent->counts();
    st.state_link().injected_iid(a.state_injected.dropped_iid);
    st.state_link().injected_burst(a.state_injected.dropped_burst);
    st.state_link().injected_blackout(a.state_injected.dropped_blackout);
    st.state_link().predicted_steps(a.predicted_steps);
    st.state_link().resyncs(a.resyncs);
    st.uav_id(static_cast<uint16_t>(opt.uav_id));
    st.phase(phase);
    st.next_step(agent->next_step());
    st.start_step(start_step);
    st.steps(steps);
    st.invalid_inputs(invalid_inputs);
    st.pid(static_cast<int64_t>(::getpid()));
    dds::write(status_writer, st, *log);
  }

  void publish_error() {
    const VirtualError e = agent->virtual_error();
    const bool continues = error_sample.step() + 1 == agent->next_step() && published_error;
    error_sample.has_previous(continues);
    error_sample.previous_delta_x_bar(error_sample.delta_x_bar());
    error_sample.previous_delta_v_bar(error_sample.delta_v_bar());
    error_sample.step(agent->next_step());
    dds::put<3>(error_sample.delta_x_bar(), e.delta_x_bar);
    dds::put<3>(error_sample.delta_v_bar(), e.delta_v_bar);
    published_error = true;
    dds::write(error_writer, error_sample, *log);
  }

  void publish_output(std::int64_t k, const UavController::Output& out) {
    command.step(k);
    dds::put<4>(command.motor_forces(), out.motor_forces);
    dds::write(command_writer, command, *log);
    if (!diag_writer) return;
    const auto& d = out.diag;
    diag.step(k);
    dds::put<3>(diag.reference(), d.reference);
    diag.thrust(out.thrust);
    dds::put<3>(diag.tau(), out.tau);
    dds::put<4>(diag.motor_forces(), out.motor_forces);
    dds::put<6>(diag.w_hat(), d.w_hat);
    dds::put<6>(diag.x_tilde(), d.x_tilde);
    dds::put<6>(diag.s_tilde(), d.s_tilde);
    dds::put<3>(diag.delta_x_bar(), d.virtual_error.delta_x_bar);
    dds::put<3>(diag.s_bar(), d.s_bar);
    dds::put<3>(diag.u_bar(), d.u_bar);
    dds::put<3>(diag.delta_x_p(), d.delta_x_p);
    dds::put<3>(diag.s_p(), d.s_p);
    dds::put<3>(diag.attitude_ref(), d.attitude_ref);
    dds::put<3>(diag.zeta1(), d.zeta1);
    dds::put<3>(diag.zeta2(), d.zeta2);
    dds::put<3>(diag.delta_x_a(), d.delta_x_a);
    dds::put<3>(diag.s_a(), d.s_a_hat);
    diag.intro(d.intro);
    diag.flags(static_cast<uint16_t>((d.virtual_saturated ? 1 : 0) | (d.zeta1_saturated ? 2 : 0) |
                                     (d.zeta2_saturated ? 4 : 0) | (d.guidance_floored ? 8 : 0)));
    dds::write(diag_writer, diag, *log);
  }

  /// ALIVE / STALE / LOST of in-edge j: DDS liveliness and deadline first, the sample age as a fallback.
  msg::EdgeState edge_state(size_t j, double age_s) const {
    const EdgeDds& d = edge_dds[j];
    if ((d.ever_alive.load(std::memory_order_acquire) && !d.alive.load(std::memory_order_acquire)) ||
        age_s >= s.dds.edge_lost_after)
      return msg::EdgeState::EDGE_LOST;
    if (d.deadline_missed.load(std::memory_order_acquire) || age_s >= s.dds.edge_stale_after)
      return msg::EdgeState::EDGE_STALE;
    return msg::EdgeState::EDGE_ALIVE;
  }

  /// Neighbour j's error is not worth waiting for: its writer is not alive, or it timed out before and
  /// has sent nothing since.
  bool gone(size_t j) const {
    const EdgeDds& d = edge_dds[j];
    return lost[j] || (d.ever_alive.load(std::memory_order_acquire) && !d.alive.load(std::memory_order_acquire));
  }

  /// Delivers the neighbour errors step k wants (NeighbourFilter::want) that are here.  Lockstep: returns
  /// false while one is missing that is neither an injected drop nor from a neighbour that is gone.
  /// Real time takes the newest error <= the wanted step and never waits.
  bool gather(std::int64_t k, bool lockstep, const std::vector<NeighbourFilter::Want>& wants,
              std::vector<char>& delivered) {
    bool complete = true;
    NeighbourFilter& f = agent->neighbours();
    for (size_t j = 0; j < neighbours.size(); ++j) {
      const NeighbourFilter::Want& w = wants[j];
      auto& m = errors[j];
      while (!m.empty() && m.begin()->first < k - max_delay - 1) m.erase(m.begin());  // never needed again
      if (w.step < 0 || w.dropped || delivered[j]) continue;
      auto exact = m.find(w.step);
      if (exact != m.end()) {
        f.deliver(j, w.step, exact->second);
        delivered[j] = 1;
        continue;
      }
      if (!lockstep) {
        auto it = m.upper_bound(w.step);
        if (it != m.begin()) f.deliver(j, std::prev(it)->first, std::prev(it)->second);
        continue;
      }
      if (!gone(j)) complete = false;
    }
    return complete;
  }

  int run(const std::atomic<bool>& stop) {
    using namespace std::chrono;
    const bool lockstep = !s.dds.realtime;
    publish_status(msg::AgentPhase::AGENT_STARTING);

    // Matching is polled: it may complete before any listener could report it.
    const auto ready_deadline = Clock::now() + duration<double>(s.dds.ready_timeout);
    while (!missing().empty() && !stop) {
      if (Clock::now() > ready_deadline) {
        if (opt.rebuilt) {
          log->warn("rebuilt participant not ready after {:.0f} s; still unmatched:{}", s.dds.ready_timeout, missing());
          return AgentNode::kRebuild;
        }
        log->error("not ready after {:.0f} s; still unmatched:{}", s.dds.ready_timeout, missing());
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return 4;
      }
      wait_and_drain();
    }
    if (stop) return 130;
    // A plant that already runs means this agent (re)joins a flying swarm: it starts from the first
    // state it gets, and waits for no neighbour until that neighbour's errors arrive.
    const auto settle = Clock::now() + milliseconds(200);
    while (plant_phase == msg::PlantPhase::PLANT_WAITING && Clock::now() < settle && !stop) wait_and_drain();
    const bool joining = plant_phase == msg::PlantPhase::PLANT_RUNNING;
    if (joining) {
      lost.assign(neighbours.size(), 1);
      log->info("the plant is running: rejoining the swarm");
    } else {
      publish_error();  // step 0: every out-neighbour is matched, so none misses it
    }
    publish_status(msg::AgentPhase::AGENT_READY);
    log->info("ready: {} in-neighbour(s), transport {}", neighbours.size(), participant.profile());

    last_status = Clock::now();
    running = true;
    std::vector<NeighbourFilter::Want> wants(neighbours.size());
    std::vector<char> delivered(neighbours.size());
    bool first = true;
    while (!stop) {
      // The first state may take the ready timeout (the plant waits that long for the other agents),
      // and never less than twice the step timeout, which the plant may spend on a dead agent.  Once
      // flying, a cut link or a partition can outlast the plant's step timeout, after which the plant
      // flies on without this UAV and takes it back when its commands resume (the agent restarts from
      // the newest state); one that outlasts dds.rebuild_after (>= 1.5 step timeouts) rebuilds the participant.
      const double state_wait = first ? std::max(s.dds.ready_timeout, 2.0 * s.dds.step_timeout) : s.dds.rebuild_after;
      const auto state_deadline = Clock::now() + duration<double>(state_wait);
      std::optional<Clock::time_point> plant_done_at;
      while (states.empty() && !stop && plant_phase != msg::PlantPhase::PLANT_FAILED) {
        wait_and_drain();  // first: a process resumed after a stop finds what arrived meanwhile
        if (!states.empty()) break;
        // The plant is done, and its final state (another topic) has not come within 2 s: it never will.
        if (plant_phase == msg::PlantPhase::PLANT_DONE && !plant_done_at) plant_done_at = Clock::now();
        if (plant_done_at && Clock::now() - *plant_done_at > seconds(2)) {
          log->warn("the plant is done, and its final state never reached this agent (step {})", agent->next_step());
          publish_status(msg::AgentPhase::AGENT_DONE);
          status_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
          return 0;
        }
        if (Clock::now() > state_deadline) {
          if (!first || opt.rebuilt) {
            log->warn("no state for step {} from the plant for {:.1f} s: rebuilding this agent's participant",
                      agent->next_step(), state_wait);
            publish_status(msg::AgentPhase::AGENT_FAILED);
            return AgentNode::kRebuild;
          }
          log->error("no state for step {} from the plant within {:.1f} s", agent->next_step(), state_wait);
          publish_status(msg::AgentPhase::AGENT_FAILED);
          return 4;
        }
      }
      if (stop) break;
      if (states.empty()) {
        log->error("the plant failed; stopping");
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return 1;
      }
      if (first && joining)
        while (states.size() > 1) states.pop_front();  // rejoin at the newest state, not at a backlog
      // A backlog whose newest state says the plant stopped waiting for this agent (it lags, after a cut
      // or a stop): the plant would reject every command for those steps as past.  Rejoin at the newest.
      if (states.size() > 1 && states.back().agent_lost() && !states.back().final_step()) {
        log->warn("the plant no longer waits for this agent: skipping {} queued states (steps {}..{})",
                  states.size() - 1, states.front().step(), states[states.size() - 2].step());
        while (states.size() > 1) states.pop_front();
      }
      const msg::UavState st = states.front();
      states.pop_front();
      if (st.final_step()) {
        // Reliable delivery needs the writers alive until their samples are acknowledged.
        if (diag_writer && diag_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) != ReturnCode_t::RETCODE_OK)
          log->warn("diagnostics not acknowledged by the monitor within 10 s");
        publish_status(msg::AgentPhase::AGENT_DONE);
        status_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
        log->info("done: {} steps, {} rejected input(s), {} virtual error(s) recovered from the next sample", steps,
                  invalid_inputs, recovered_errors);
        return 0;
      }
      const std::int64_t k = st.step();
      // The plant says it no longer hears this agent's commands: for rebuild_after, rebuild.
      if (!st.agent_lost()) {
        unheard_since.reset();
      } else if (!unheard_since) {
        unheard_since = Clock::now();
      } else if (Clock::now() - *unheard_since > duration<double>(s.dds.rebuild_after)) {
        log->warn("step {}: the plant has not heard this agent's commands for {:.1f} s: rebuilding this agent's "
                  "participant", k, s.dds.rebuild_after);
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return AgentNode::kRebuild;
      }
      if (st.uav_id() != opt.uav_id || !dds::all_finite(st.x()) || !dds::all_finite(st.v()) ||
          (!(first && joining) && k < agent->next_step())) {
        ++invalid_inputs;
        log->warn("rejected a state sample (uav {}, step {}, expected step {})", st.uav_id(), k, agent->next_step());
        continue;
      }
      UavState measured;
      measured.x = dds::get<6>(st.x());
      measured.v = dds::get<6>(st.v());
      if (k > agent->next_step() && !(first && joining))
        log->warn("states of steps {}..{} never arrived (a cut link?); restarting at step {}", agent->next_step(), k - 1, k);
      if (k != agent->next_step()) {
        // Re-initialise from the measured state at step k: the virtual agent at the measured position,
        // W_hat = 0 (UavAgent).  The injected decisions of earlier steps are replayed, not repeated.
        agent.emplace(s, index, measured, k);
        start_step = k;
        publish_error();  // for step k, late for the neighbours (they no longer wait for this UAV)
        log->info("rejoined at step {} (t = {:.3f} s) from x = [{:.2f}, {:.2f}, {:.2f}] m", k, st.t(), measured.x(0),
                  measured.x(1), measured.x(2));
      }
      first = false;
      for (size_t j = 0; j < neighbours.size(); ++j) {
        wants[j] = agent->neighbours().want(j, k);
        delivered[j] = 0;
      }
      // Wait for neighbours at most half the step timeout, so that the plant, which waits the whole
      // step timeout for this UAV's command, never gives up on a live agent that waited for a dead one.
      const auto error_deadline = Clock::now() + duration<double>(0.5 * s.dds.step_timeout);
      waiting_for_errors.store(true, std::memory_order_release);
      drain();  // an error may have arrived between the last drain and the flag
      while (!gather(k, lockstep, wants, delivered) && !stop) {
        if (Clock::now() > error_deadline) {
          for (size_t j = 0; j < neighbours.size(); ++j) {
            if (delivered[j] || wants[j].dropped || wants[j].step < 0 || gone(j)) continue;
            fdds::SampleLostStatus dds_lost;
            error_readers[j]->get_sample_lost_status(dds_lost);
            log->warn("step {}: no virtual error of step {} from UAV {} within {:.1f} s (DDS lost {}); "
                      "not waiting for it until it sends again",
                      k, wants[j].step, neighbours[j].index + 1, 0.5 * s.dds.step_timeout, dds_lost.total_count);
            lost[j] = 1;
            ++timeouts[j];
          }
          continue;
        }
        wait_and_drain();
      }
      waiting_for_errors.store(false, std::memory_order_release);
      if (stop) break;
      const bool state_lost = agent->state_dropped(k);
      const UavController::Output out =
          agent->step(k, state_lost ? nullptr : &measured, state_lost || k == start_step || st.command_applied());
      if (!out.valid) {
        ++invalid_inputs;
        log->error("step {}: no valid command (fault {})", k, static_cast<int>(out.fault));
        continue;
      }
      publish_output(k, out);
      publish_error();  // for step k + 1
      ++steps;
      if (Clock::now() - last_status > milliseconds(500)) {
        last_status = Clock::now();
        publish_status(msg::AgentPhase::AGENT_RUNNING);
      }
    }
    return 130;
  }

  const Scenario& s;
  Options opt;
  int index;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  std::optional<UavAgent> agent;
  std::vector<InNeighbour> neighbours;
  int out_degree = 0;  ///< UAVs that receive from this one

  fdds::DataReader* state_reader = nullptr;
  fdds::DataReader* plant_status_reader = nullptr;
  std::vector<fdds::DataReader*> error_readers;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* error_writer = nullptr;
  fdds::DataWriter* diag_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  std::mutex mutex;  // guards `woken` only; everything else belongs to the main thread
  std::condition_variable cv;
  bool woken = false;
  std::atomic<bool> waiting_for_errors{false};
  std::deque<msg::UavState> states;
  std::vector<std::map<std::int64_t, VirtualError>> errors;  // per in-neighbour, by step
  std::vector<EdgeStats> edge_stats;                          // per in-neighbour
  msg::PlantPhase plant_phase = msg::PlantPhase::PLANT_WAITING;
  struct EdgeDds {  // written by the listener
    std::atomic<bool> alive{true}, ever_alive{false}, deadline_missed{false};
  };
  std::vector<EdgeDds> edge_dds;                       // per in-neighbour
  std::vector<char> lost;                              // per in-neighbour: timed out, not waited for
  std::vector<std::uint64_t> timeouts;                 // per in-neighbour
  std::int64_t max_delay = 0;                          // longest injected delay on an in-edge [steps]
  std::int64_t start_step = 0;
  Clock::time_point last_assert{};
  std::uint64_t steps = 0;
  std::uint64_t invalid_inputs = 0;
  std::uint64_t recovered_errors = 0;
  Clock::time_point last_status{};
  std::optional<Clock::time_point> unheard_since;  // states say agent_lost since then
  bool running = false;
  bool published_error = false;

  msg::MotorCommand command;
  msg::AgentDiagnostics diag;
  msg::VirtualError error_sample;
};

AgentNode::AgentNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
AgentNode::~AgentNode() = default;
int AgentNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }
std::uint64_t AgentNode::steps() const { return impl_->steps; }

bool AgentNode::wait_for_interface(const Scenario& scenario, const std::atomic<bool>& stop, spdlog::logger& log) {
  if (dds::interface_up(scenario.dds)) return true;
  log.warn("waiting for an interface that is up with {} before rebuilding", dds::bound_address(scenario.dds));
  const auto until = Clock::now() + std::chrono::duration<double>(scenario.dds.ready_timeout);
  while (!dds::interface_up(scenario.dds)) {
    if (stop) return false;
    if (Clock::now() > until) {
      log.error("no interface came up with {} within {:.0f} s", dds::bound_address(scenario.dds),
                scenario.dds.ready_timeout);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  log.info("{} is up again", dds::bound_address(scenario.dds));
  return true;
}

}  // namespace hfc::agents
