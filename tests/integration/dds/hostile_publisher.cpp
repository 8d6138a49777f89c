// hfc_hostile: a test tool that publishes hostile or broken samples at a running swarm, once each, at a
// step it picks from the plant's state stream.  Every one must be rejected and counted, never
// integrated, so the run stays equal to hfc_sim's (tests/integration/dds/swarm_test.py, case hostile).
//
//   command  NaN forces, Inf forces, unknown uav id, a step from the past, a step far in the future,
//            forces beyond faults.max_motor_force, and commands for UAV 2 from a participant that is not
//            UAV 2's agent (it announces itself, AgentStatus, as agent 1): an impostor
//   error    a NaN virtual error on UAV 1's topic (UAV 2 reads it)
//   state    a NaN state on UAV 1's state topic (agent 1 reads it)
// It prints one line per sample sent, then "sent N hostile samples", and exits 0.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "app/process_main.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "idl/hfcPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{"hfc_hostile: publishes hostile samples at a running swarm (a test tool)"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common, /*paces=*/false);
  long long at_step = 2000;
  app.add_option("--at-step", at_step, "send once the plant has published this step");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    auto [log, scenario, exit_code] = hfc::app::start(common, "hostile");
    if (!scenario) return exit_code;
    const auto& stop = hfc::app::stop_flag();
    try {
      hfc::dds::Participant p(scenario->dds, scenario->size(), "hostile");
      // One writer per UAV's command topic; "unknown UAV" goes to UAV 1's topic naming UAV 99.
      std::vector<eprosima::fastdds::dds::DataWriter*> commands;
      for (int i = 1; i <= scenario->size(); ++i)
        commands.push_back(p.writer<hfc::msg::MotorCommandPubSubType>(hfc::dds::command_topic(i), hfc::dds::kLockstepProfile));
      auto* status = p.writer<hfc::msg::AgentStatusPubSubType>(hfc::dds::agent_status_topic(1), hfc::dds::kStatusProfile);
      auto* errors = p.writer<hfc::msg::VirtualErrorPubSubType>(hfc::dds::virtual_error_topic(1), hfc::dds::kErrorProfile);
      auto* states_out = p.writer<hfc::msg::UavStatePubSubType>(hfc::dds::state_topic(1), hfc::dds::kLockstepProfile);
      auto* states_in = p.reader<hfc::msg::UavStatePubSubType>(hfc::dds::state_topic(2), hfc::dds::kLockstepProfile);

      // Follow the plant until it reaches at_step.
      std::int64_t k = -1;
      const auto deadline = Clock::now() + std::chrono::duration<double>(2.0 * scenario->dds.ready_timeout + 600.0);
      while (k < at_step && !stop) {
        if (Clock::now() > deadline) {
          log->error("the plant never reached step {}", at_step);
          return hfc::app::kTimeout;
        }
        fdds::SampleInfo info;
        bool any = false;
        for (hfc::msg::UavState m; states_in->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
          if (info.valid_data) {
            k = std::max<std::int64_t>(k, m.step());
            any = true;
          }
        if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (stop) return hfc::app::kInterrupted;

      const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
      int sent = 0;
      auto command = [&](const char* what, unsigned id, std::int64_t step, double f) {
        hfc::msg::MotorCommand c;
        c.uav_id(static_cast<uint16_t>(id));
        c.step(step);
        c.motor_forces({f, 5.0, 5.0, 5.0});
        const unsigned topic = id >= 1 && id <= commands.size() ? id : 1;
        hfc::dds::write(commands[topic - 1], c, *log);
        std::printf("sent command: %s (uav %u, step %lld, u1 %g N)\n", what, id, static_cast<long long>(step), f);
        ++sent;
      };
      // A valid-looking command for UAV 2's current step, from this participant: an impostor.  Sent at
      // once on three consecutive states, so that at least one lands before the plant moves on (a late
      // one counts as past_step).
      for (int n = 0; n < 3 && !stop; ++n) {
        if (n > 0) {
          const std::int64_t seen = k;
          while (k == seen && !stop) {
            fdds::SampleInfo info;
            for (hfc::msg::UavState m; states_in->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
              if (info.valid_data) k = std::max<std::int64_t>(k, m.step());
          }
        }
        command("impostor", 2, k, 5.0);
      }

      // Claim to be agent 1.  The plant keeps UAV 1's first (real) agent and counts this claim.
      hfc::msg::AgentStatus claim;
      claim.uav_id(1);
      claim.phase(hfc::msg::AgentPhase::AGENT_RUNNING);
      claim.next_step(k);
      hfc::dds::write(status, claim, *log);

      command("non_finite NaN", 1, k, nan);
      command("non_finite Inf", 2, k, inf);
      command("unknown_uav", 99, k, 5.0);
      command("past_step", 3, k - 100, 5.0);
      command("future_step", 4, k + 1000000, 5.0);
      command("force_limit", 5, k, 10.0 * scenario->faults.max_motor_force);

      hfc::msg::VirtualError e;
      e.uav_id(1);
      e.step(k + 1);
      e.delta_x_bar({nan, 0.0, 0.0});
      hfc::dds::write(errors, e, *log);
      std::printf("sent virtual error: NaN on %s\n", hfc::dds::virtual_error_topic(1).c_str());
      ++sent;

      hfc::msg::UavState s;
      s.uav_id(1);
      s.step(k + 1);
      s.x({nan, 0.0, 0.0, 0.0, 0.0, 0.0});
      hfc::dds::write(states_out, s, *log);
      std::printf("sent state: NaN on %s\n", hfc::dds::state_topic(1).c_str());
      ++sent;

      for (auto* w : {status, errors, states_out}) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
      for (auto* w : commands) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
      std::printf("sent %d hostile samples\n", sent);
      std::fflush(stdout);
      return hfc::app::kOk;
    } catch (const std::exception& ex) {
      log->error("{}", ex.what());
      return hfc::app::kFailure;
    }
  });
}
