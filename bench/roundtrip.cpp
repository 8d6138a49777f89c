// hfc_bench_roundtrip: the bare lockstep round trip, the limit of the middleware on this machine.
// The same processes (a plant and one agent per UAV), transport, participant profile and endpoint QoS
// (hfc_lockstep) as the real swarm, and the same main-thread drain, but each sample carries only a UAV
// id and a step, and there is no control code.
//   plant:  for k in 0..N-1: write token(k) to every hfc_bench/state/uav<i>, wait for every agent's token(k)
//   agent:  on token(k), write token(k) to hfc_bench/command; on step -1, exit
// With --exchange an agent also does what the real agents do over the graph: it waits for each
// in-neighbour's token for step k before replying, then writes its own token for k + 1 to
// hfc_bench/error/uav<i> (same topics per edge, same QoS as the virtual errors).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "app/process_main.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topic_names.hpp"
#include "common/dds/write.hpp"
#include "idl/benchPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using hfc::bench::Token;
using hfc::bench::TokenPubSubType;

std::string state_topic(int id) { return "hfc_bench/state/uav" + std::to_string(id); }
const std::string kCommand = "hfc_bench/command";
std::string error_topic(int id) { return "hfc_bench/error/uav" + std::to_string(id); }

struct Waker : public fdds::DataReaderListener {
  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> l(m);
      woken = true;
    }
    cv.notify_one();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m);
    cv.wait_for(l, std::chrono::milliseconds(1), [this] { return woken; });
    woken = false;
  }
  std::mutex m;
  std::condition_variable cv;
  bool woken = false;
};

int matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return st.current_count;
}
int matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return st.current_count;
}

// The endpoint profiles of the run: hfc's own (BEST_EFFORT) or their RELIABLE variants (--qos).
std::string g_lockstep = hfc::dds::kLockstepProfile;
std::string g_error = hfc::dds::kErrorProfile;

int run_plant(const hfc::Scenario& s, std::int64_t steps, const std::string& stats, spdlog::logger& log) {
  const int n = s.size();
  hfc::dds::Participant p(s.dds, n, "bench-plant");
  Waker waker;
  std::vector<fdds::DataWriter*> out;
  for (int i = 1; i <= n; ++i) out.push_back(p.writer<TokenPubSubType>(state_topic(i), g_lockstep));
  fdds::DataReader* in = p.reader<TokenPubSubType>(kCommand, g_lockstep, &waker);
  const auto ready_by = Clock::now() + std::chrono::duration<double>(s.dds.ready_timeout);
  while (matched(in) < n || std::any_of(out.begin(), out.end(), [](auto* w) { return matched(w) < 1; })) {
    if (Clock::now() > ready_by) {
      log.error("bench agents not matched in time");
      return hfc::app::kTimeout;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let every agent's reader settle
  Token tok;
  fdds::SampleInfo info;
  std::vector<std::int64_t> got(static_cast<size_t>(n), -1);
  std::vector<float> rt;
  rt.reserve(static_cast<size_t>(steps));
  const auto t0 = Clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto ts = Clock::now();
    for (int i = 0; i < n; ++i) {
      tok.uav_id(static_cast<uint16_t>(i + 1));
      tok.step(k);
      hfc::dds::write(out[static_cast<size_t>(i)], tok, log);
    }
    int have = 0;
    const auto deadline = Clock::now() + std::chrono::duration<double>(s.dds.step_timeout);
    while (have < n) {
      for (Token m; in->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data && m.step() == k && m.uav_id() >= 1 && m.uav_id() <= n && got[m.uav_id() - 1] != k) {
          got[m.uav_id() - 1] = k;
          ++have;
        }
      if (have == n) break;
      if (Clock::now() > deadline) {
        log.error("step {}: lost an agent", k);
        return hfc::app::kTimeout;
      }
      waker.wait();
    }
    rt.push_back(static_cast<float>(std::chrono::duration<double, std::micro>(Clock::now() - ts).count()));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  for (int i = 0; i < n; ++i) {
    tok.uav_id(static_cast<uint16_t>(i + 1));
    tok.step(-1);
    hfc::dds::write(out[static_cast<size_t>(i)], tok, log);
  }
  std::sort(rt.begin(), rt.end());
  const double p50 = rt[rt.size() / 2], p99 = rt[static_cast<size_t>(0.99 * (rt.size() - 1))];
  log.info("bare round trip: {} steps in {:.2f} s ({:.0f} steps/s), p50 {:.0f} us, p99 {:.0f} us", steps, wall,
           steps / wall, p50, p99);
  if (!stats.empty()) {
    std::ofstream f(stats);
    f << "{\"steps\": " << steps << ", \"wall_s\": " << wall << ", \"steps_per_s\": " << steps / wall
      << ", \"real_time_factor\": " << steps * s.t_step / wall << ", \"p50_us\": " << p50 << ", \"p99_us\": " << p99
      << ", \"transport\": \"" << s.dds.transport << "\"}\n";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

int run_agent(const hfc::Scenario& s, int id, bool exchange, spdlog::logger& log) {
  hfc::dds::Participant p(s.dds, s.size(), "bench-agent-" + std::to_string(id));
  Waker waker;
  fdds::DataWriter* out = p.writer<TokenPubSubType>(kCommand, g_lockstep);
  fdds::DataReader* in = p.reader<TokenPubSubType>(state_topic(id), g_lockstep, &waker);
  fdds::DataWriter* err_out = nullptr;
  std::vector<fdds::DataReader*> err_in;
  std::vector<std::int64_t> newest;  // newest error step per in-neighbour
  int out_degree = 0;
  if (exchange) {
    err_out = p.writer<TokenPubSubType>(error_topic(id), g_error);
    for (const auto& nb : s.graph->in_neighbours(id - 1)) {
      err_in.push_back(p.reader<TokenPubSubType>(error_topic(nb.index + 1), g_error, &waker));
      newest.push_back(-1);
    }
    for (int j = 0; j < s.size(); ++j)
      for (const auto& nb : s.graph->in_neighbours(j))
        if (nb.index == id - 1) ++out_degree;
    while (matched(err_out) < out_degree || std::any_of(err_in.begin(), err_in.end(), [](auto* r) { return matched(r) < 1; }))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    Token first;
    first.uav_id(static_cast<uint16_t>(id));
    first.step(0);
    hfc::dds::write(err_out, first, log);
  }
  Token m;
  fdds::SampleInfo info;
  auto idle_since = Clock::now();
  while (true) {
    bool any = false;
    for (size_t j = 0; j < err_in.size(); ++j)
      for (Token e; err_in[j]->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK;)
        if (info.valid_data) newest[j] = std::max(newest[j], e.step());
    while (in->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (m.step() < 0) return 0;
      any = true;
      const std::int64_t k = m.step();
      while (std::any_of(newest.begin(), newest.end(), [k](std::int64_t st) { return st < k; })) {
        waker.wait();
        for (size_t j = 0; j < err_in.size(); ++j)
          for (Token e; err_in[j]->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK;)
            if (info.valid_data) newest[j] = std::max(newest[j], e.step());
      }
      hfc::dds::write(out, m, log);  // reply with the same token
      if (err_out) {
        Token e;
        e.uav_id(static_cast<uint16_t>(id));
        e.step(k + 1);
        hfc::dds::write(err_out, e, log);
      }
    }
    if (any) idle_since = Clock::now();
    if (Clock::now() - idle_since > std::chrono::duration<double>(s.dds.ready_timeout + s.dds.step_timeout)) {
      log.error("no token for too long");
      return hfc::app::kTimeout;
    }
    waker.wait();
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_bench_roundtrip: bare DDS lockstep round trip (no payload, no control code)"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  std::string role = "plant", stats;
  int uav = 1;
  std::int64_t steps = 20000;
  bool exchange = false;
  app.add_flag("--exchange", exchange, "agents also exchange a token per graph edge and step, like virtual errors");
  app.add_option("--role", role)->check(CLI::IsMember({"plant", "agent"}));
  std::string qos = "best_effort";
  app.add_option("--qos", qos, "best_effort (hfc's lockstep profiles) or reliable (their RELIABLE variants)")
      ->check(CLI::IsMember({"best_effort", "reliable"}))
      ->capture_default_str();
  app.add_option("--uav", uav)->check(CLI::PositiveNumber);
  app.add_option("--steps", steps)->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--stats", stats, "JSON output (plant)");
  return hfc::app::run(app, argc, argv, [&]() -> int {
    if (qos == "reliable") {
      g_lockstep += "_reliable";
      g_error += "_reliable";
    }
    auto [log, s, exit_code] = hfc::app::start(common, role == "plant" ? "bench-plant" : "bench-agent-" + std::to_string(uav));
    if (!s) return exit_code;
    try {
      return role == "plant" ? run_plant(*s, steps, stats, *log) : run_agent(*s, uav, exchange, *log);
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::app::kFailure;
    }
  });
}
