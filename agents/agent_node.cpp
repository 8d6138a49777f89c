#include "agents/agent_node.hpp"

#include <unistd.h>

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
    using namespace hfc::msg;
    state_reader = participant.reader<UavStatePubSubType>(dds::state_topic(opt.uav_id), dds::kLockstepProfile);
    command_writer = participant.writer<MotorCommandPubSubType>(dds::kCommandTopic, dds::kLockstepProfile);
    error_writer = participant.writer<VirtualErrorPubSubType>(dds::virtual_error_topic(opt.uav_id), dds::kErrorProfile);
    if (opt.expect_monitor)
      diag_writer = participant.writer<AgentDiagnosticsPubSubType>(dds::kDiagnosticsTopic, dds::kRecordProfile);
    status_writer = participant.writer<AgentStatusPubSubType>(dds::kAgentStatusTopic, dds::kStatusProfile);
    plant_status_reader = participant.reader<PlantStatusPubSubType>(dds::kPlantStatusTopic, dds::kStatusProfile);
    errors.resize(neighbours.size());
    // Readers only for in-neighbours: the graph decides who listens to whom.
    for (const InNeighbour& n : neighbours)
      error_readers.push_back(
          participant.reader<VirtualErrorPubSubType>(dds::virtual_error_topic(n.index + 1), dds::kErrorProfile));
    diag.uav_id(static_cast<uint16_t>(opt.uav_id));
    command.uav_id(static_cast<uint16_t>(opt.uav_id));
    error_sample.uav_id(static_cast<uint16_t>(opt.uav_id));
    // Listeners last, once every member they touch exists; then take what arrived before.
    for (fdds::DataReader* r : all_readers()) {
      r->set_listener(this);
      on_data_available(r);
    }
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

  // ---- listener callbacks (DDS threads) ----
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    if (reader == state_reader) {
      msg::UavState m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex);
        states.push_back(m);
      }
    } else if (reader == plant_status_reader) {
      msg::PlantStatus m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::lock_guard<std::mutex> lock(mutex);
        plant_phase = m.phase();
      }
    } else {
      for (size_t j = 0; j < error_readers.size(); ++j) {
        if (reader != error_readers[j]) continue;
        msg::VirtualError m;
        while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::lock_guard<std::mutex> lock(mutex);
          if (m.uav_id() != neighbours[j].index + 1 || !dds::all_finite(m.delta_x_bar()) ||
              !dds::all_finite(m.delta_v_bar())) {
            ++invalid_inputs;
            continue;
          }
          errors[j][m.step()] = VirtualError{dds::get<3>(m.delta_x_bar()), dds::get<3>(m.delta_v_bar())};
        }
      }
    }
    cv.notify_all();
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
    for (size_t j = 0; j < error_readers.size(); ++j)
      if (matched_count(error_readers[j]) < 1) os << " virtual error of UAV " << neighbours[j].index + 1 << ";";
    if (diag_writer && matched_count(diag_writer) < 1) os << " monitor;";
    return os.str();
  }

  void publish_status(msg::AgentPhase phase) {
    msg::AgentStatus st;
    st.uav_id(static_cast<uint16_t>(opt.uav_id));
    st.phase(phase);
    st.next_step(controller.next_step());
    st.start_step(0);
    st.steps(steps);
    st.invalid_inputs(invalid_inputs);
    st.pid(static_cast<int64_t>(::getpid()));
    status_writer->write(&st);
  }

  void publish_error() {
    const VirtualError e = controller.virtual_error();
    error_sample.step(controller.next_step());
    dds::put<3>(error_sample.delta_x_bar(), e.delta_x_bar);
    dds::put<3>(error_sample.delta_v_bar(), e.delta_v_bar);
    error_writer->write(&error_sample);
  }

  void publish_output(std::int64_t k, const UavController::Output& out) {
    command.step(k);
    dds::put<4>(command.motor_forces(), out.motor_forces);
    command_writer->write(&command);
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
    diag_writer->write(&diag);
  }

  /// Neighbour errors for step k: lockstep requires each one; real time takes the newest <= k.
  /// Caller holds the mutex.  Returns false while something is missing.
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
    publish_error();  // step 0, TRANSIENT_LOCAL: late-matching neighbours still receive it

    // Matching is polled: it may complete before any listener could report it.
    const auto ready_deadline = Clock::now() + duration<double>(s.dds.ready_timeout);
    while (!missing().empty() && !stop) {
      if (Clock::now() > ready_deadline) {
        log->error("not ready after {:.0f} s; still unmatched:{}", s.dds.ready_timeout, missing());
        publish_status(msg::AgentPhase::AGENT_FAILED);
        return 4;
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
    if (stop) return 130;
    publish_status(msg::AgentPhase::AGENT_READY);
    log->info("ready: {} in-neighbour(s), transport {}", neighbours.size(), participant.profile());

    auto last_status = Clock::now();
    while (!stop) {
      msg::UavState st;
      {
        std::unique_lock<std::mutex> lock(mutex);
        const auto deadline = Clock::now() + duration<double>(s.dds.step_timeout);
        while (states.empty() && !stop && plant_phase != msg::PlantPhase::PLANT_FAILED) {
          if (cv.wait_until(lock, deadline) == std::cv_status::timeout && states.empty()) {
            log->error("no state for step {} from the plant within {:.1f} s", controller.next_step(),
                       s.dds.step_timeout);
            lock.unlock();
            publish_status(msg::AgentPhase::AGENT_FAILED);
            return 4;
          }
        }
        if (stop) break;
        if (states.empty()) {
          log->error("the plant failed; stopping");
          lock.unlock();
          publish_status(msg::AgentPhase::AGENT_FAILED);
          return 1;
        }
        st = states.front();
        states.pop_front();
      }
      if (st.final_step()) {
        publish_status(msg::AgentPhase::AGENT_DONE);
        log->info("done: {} steps, {} rejected input(s)", steps, invalid_inputs);
        return 0;
      }
      const std::int64_t k = st.step();
      if (st.uav_id() != opt.uav_id || k != controller.next_step() || !dds::all_finite(st.x()) ||
          !dds::all_finite(st.v())) {
        ++invalid_inputs;
        log->warn("rejected a state sample (uav {}, step {}, expected step {})", st.uav_id(), k, controller.next_step());
        continue;
      }
      {
        std::unique_lock<std::mutex> lock(mutex);
        const auto deadline = Clock::now() + duration<double>(s.dds.step_timeout);
        while (!gather(k, lockstep) && !stop) {
          if (cv.wait_until(lock, deadline) == std::cv_status::timeout && !gather(k, lockstep)) {
            log->error("step {}: no virtual error from every in-neighbour within {:.1f} s", k, s.dds.step_timeout);
            lock.unlock();
            publish_status(msg::AgentPhase::AGENT_FAILED);
            return 4;
          }
        }
      }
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
      if (Clock::now() - last_status > seconds(1)) {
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

  fdds::DataReader* state_reader = nullptr;
  fdds::DataReader* plant_status_reader = nullptr;
  std::vector<fdds::DataReader*> error_readers;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* error_writer = nullptr;
  fdds::DataWriter* diag_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  std::mutex mutex;
  std::condition_variable cv;
  std::deque<msg::UavState> states;
  std::vector<std::map<std::int64_t, VirtualError>> errors;  // per in-neighbour, by step
  msg::PlantPhase plant_phase = msg::PlantPhase::PLANT_WAITING;
  std::vector<NeighbourError> gathered;
  std::uint64_t steps = 0;
  std::uint64_t invalid_inputs = 0;

  msg::MotorCommand command;
  msg::AgentDiagnostics diag;
  msg::VirtualError error_sample;
};

AgentNode::AgentNode(const Scenario& scenario, const Options& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(log))) {}
AgentNode::~AgentNode() = default;
int AgentNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }

}  // namespace hfc::agents
