#include "agents/agent_node.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "agents/uav_controller.hpp"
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
        controller(scenario.controller_params(index), scenario.initial_state(index)),
        neighbours(scenario.graph->in_neighbours(index)) {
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
    // Entities go with the participant; stop callbacks into this object first.
    for (fdds::DataReader* r : all_readers()) r->set_listener(nullptr);
  }

  std::vector<fdds::DataReader*> all_readers() {
    std::vector<fdds::DataReader*> r = error_readers;
    r.push_back(state_reader);
    r.push_back(plant_status_reader);
    return r;
  }

  // ---- listener (DDS threads): only wakes the main thread ----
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
        // The repeated previous step fills a gap left by a lost sample (and is identical otherwise).
        if (m.has_previous() && dds::all_finite(m.previous_delta_x_bar()) && dds::all_finite(m.previous_delta_v_bar()) &&
            !errors[j].count(m.step() - 1) && m.step() - 1 >= controller.next_step()) {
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

  /// What is still missing before READY; empty when ready.
  std::string missing() const {
    std::ostringstream os;
    if (matched_count(state_reader) < 1) os << " plant state writer;";
    if (matched_count(command_writer) < 1) os << " plant command reader;";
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
      h.drops(e.drops());
      h.state(age < s.dds.edge_stale_after  ? msg::EdgeState::EDGE_ALIVE
              : age < s.dds.edge_lost_after ? msg::EdgeState::EDGE_STALE
                                            : msg::EdgeState::EDGE_LOST);
      st.edges().push_back(h);
    }
    st.uav_id(static_cast<uint16_t>(opt.uav_id));
    st.phase(phase);
    st.next_step(controller.next_step());
    st.start_step(0);
    st.steps(steps);
    st.invalid_inputs(invalid_inputs);
    st.pid(static_cast<int64_t>(::getpid()));
    dds::write(status_writer, st, *log);
  }

  void publish_error() {
    const VirtualError e = controller.virtual_error();
    const bool continues = error_sample.step() + 1 == controller.next_step() && published_error;
    error_sample.has_previous(continues);
    error_sample.previous_delta_x_bar(error_sample.delta_x_bar());
    error_sample.previous_delta_v_bar(error_sample.delta_v_bar());
    error_sample.step(controller.next_step());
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

  /// Neighbour errors for step k: lockstep requires each one; real time takes the newest <= k.
  /// Returns false while something is missing.
  bool gather(std::int64_t k, bool lockstep) {
    gathered.clear();
    for (size_t j = 0; j < neighbours.size(); ++j) {
      auto& m = errors[j];
      while (!m.empty() && m.begin()->first < k - 1) m.erase(m.begin());  // old steps are never needed again
      auto it = m.upper_bound(k);
      if (lockstep) {
        auto exact = m.find(k);
        if (exact == m.end()) return false;
        gathered.push_back({neighbours[j].weight, exact->second});
      } else {
        if (it == m.begin()) continue;  // nothing yet: drops out of Eq (14) for this step
        gathered.push_back({neighbours[j].weight, std::prev(it)->second});
      }
    }
    return true;
  }

  int run(const std::atomic<bool>& stop) {
    using namespace std::chrono;
    const bool lockstep = !s.dds.realtime;
    publish_status(msg::AgentPhase::AGENT_STARTING);

    // Matching is polled: it may complete before any listener could report it.
    const auto ready_deadline = Clock::now() + duration<double>(s.dds.ready_timeout);
    while (!missing().empty() && !stop) {
      if (Clock::now() > ready_deadline) {
        log->error("not ready after {:.0f} s; still unmatched:{}", s.dds.ready_timeout, missing());
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return 4;
      }
      wait_and_drain();
    }
    if (stop) return 130;
    publish_error();  // step 0: every out-neighbour is matched, so none misses it
    publish_status(msg::AgentPhase::AGENT_READY);
    log->info("ready: {} in-neighbour(s), transport {}", neighbours.size(), participant.profile());

    last_status = Clock::now();
    running = true;
    while (!stop) {
      const auto state_deadline = Clock::now() + duration<double>(s.dds.step_timeout);
      while (states.empty() && !stop && plant_phase != msg::PlantPhase::PLANT_FAILED) {
        if (Clock::now() > state_deadline) {
          log->error("no state for step {} from the plant within {:.1f} s", controller.next_step(), s.dds.step_timeout);
          publish_status(msg::AgentPhase::AGENT_FAILED);
          return 4;
        }
        wait_and_drain();
      }
      if (stop) break;
      if (states.empty()) {
        log->error("the plant failed; stopping");
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return 1;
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
      if (st.uav_id() != opt.uav_id || k != controller.next_step() || !dds::all_finite(st.x()) ||
          !dds::all_finite(st.v())) {
        ++invalid_inputs;
        log->warn("rejected a state sample (uav {}, step {}, expected step {})", st.uav_id(), k, controller.next_step());
        continue;
      }
      const auto error_deadline = Clock::now() + duration<double>(s.dds.step_timeout);
      waiting_for_errors.store(true, std::memory_order_release);
      drain();  // an error may have arrived between the last drain and the flag
      while (!gather(k, lockstep) && !stop) {
        if (Clock::now() > error_deadline) {
          std::ostringstream why;
          for (size_t j = 0; j < neighbours.size(); ++j) {
            fdds::SampleLostStatus lost;
            fdds::SampleRejectedStatus rejected;
            error_readers[j]->get_sample_lost_status(lost);
            error_readers[j]->get_sample_rejected_status(rejected);
            why << " UAV " << neighbours[j].index + 1 << ": holds steps";
            for (const auto& [step, e] : errors[j]) why << " " << step;
            why << ", DDS lost " << lost.total_count << ", rejected " << rejected.total_count << " (last reason "
                << static_cast<int>(rejected.last_reason) << ");";
          }
          log->error("step {}: no virtual error from every in-neighbour within {:.1f} s:{}", k, s.dds.step_timeout,
                     why.str());
          publish_status(msg::AgentPhase::AGENT_FAILED);
          return 4;
        }
        wait_and_drain();
      }
      waiting_for_errors.store(false, std::memory_order_release);
      if (stop) break;
      UavState measured;
      measured.x = dds::get<6>(st.x());
      measured.v = dds::get<6>(st.v());
      const UavController::Output out = controller.step(k, measured, gathered);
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
  UavController controller;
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
  std::vector<NeighbourError> gathered;
  std::uint64_t steps = 0;
  std::uint64_t invalid_inputs = 0;
  std::uint64_t recovered_errors = 0;
  Clock::time_point last_status{};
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

}  // namespace hfc::agents
