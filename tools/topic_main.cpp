// hfc_topic: what `ros2 topic` does, for a running hfc swarm.
//   hfc_topic list --config FILE [--duration S]          topics on the domain, types, writers and readers
//   hfc_topic echo TOPIC --config FILE [--once|--count N] decoded samples, one a line (text, or --json)
//   hfc_topic hz   TOPIC --config FILE [--window S]       rate, largest gap, age of the newest; a summary at the end
//                                                        (samples/s, and steps/s on the topics that carry a step)
// The configuration names the domain, the transport and the profiles (--domain, --transport, --set
// override them).  Every participant is loopback or shared memory only (hfc::dds::Participant).
// Exit codes: 0 done, 1 a DDS failure, 2 bad arguments or an unknown topic, 4 no sample within --timeout
// (or, for hz --duration, none at all), 130 interrupted (hz prints its summary first).
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/process_main.hpp"
#include "tools/rate_meter.hpp"
#include "tools/topic_catalog.hpp"
#include "tools/topic_discovery.hpp"
#include "tools/topic_reader.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// A time span option: a finite number of seconds in (0, 1e7].
CLI::Validator seconds_validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          return "'" + s + "' is not a number of seconds";
        }
        if (used != s.size() || !std::isfinite(v)) return "'" + s + "' is not a number of seconds";
        if (v <= 0 || v > 1e7) return "'" + s + "' is out of range (0, 1e7] s";
        return "";
      },
      "SECONDS");
}

/// Sleeps in short slices until `until` or the stop flag.
void sleep_until(Clock::time_point until, const std::atomic<bool>& stop) {
  while (!stop && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

void print_line(const std::string& s) {
  std::fwrite(s.data(), 1, s.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

std::string ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 1.0 ? "%.2f ms" : "%.0f ms", s * 1e3);
  return buf;
}

int list(const hfc::Scenario& s, double duration, const std::atomic<bool>& stop) {
  hfc::tools::TopicDiscovery discovery(s);
  sleep_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration)), stop);
  const auto rows = discovery.snapshot();
  const std::size_t n = discovery.participants();
  std::fputs(hfc::tools::TopicTable::format(rows).c_str(), stdout);
  std::printf("%zu topic%s, %zu other participant%s on domain %d (%s) after %s s\n", rows.size(), rows.size() == 1 ? "" : "s",
              n, n == 1 ? "" : "s", s.dds.domain, s.dds.transport.c_str(), hfc::tools::number_text(duration).c_str());
  std::fflush(stdout);
  return stop ? hfc::kExitInterrupted : hfc::kExitOk;
}

int echo(const hfc::Scenario& s, const hfc::tools::TopicInfo& topic, std::optional<long long> count, bool json,
         std::optional<double> timeout, spdlog::logger& log, const std::atomic<bool>& stop) {
  std::mutex mutex;
  std::condition_variable cv;
  long long printed = 0;
  hfc::tools::TopicReader reader(s, topic, true, [&](hfc::tools::TopicReader::Sample&& sample) {
    std::lock_guard<std::mutex> lock(mutex);
    if (count && printed >= *count) return;
    print_line(json ? hfc::tools::to_json(sample.record) : hfc::tools::to_text(sample.record));
    ++printed;
    cv.notify_all();
  });
  const auto start = Clock::now();
  std::unique_lock<std::mutex> lock(mutex);
  while (!stop && !(count && printed >= *count)) {
    if (timeout && printed == 0 && Clock::now() - start > std::chrono::duration<double>(*timeout)) {
      lock.unlock();
      const int writers = reader.matched_writers();
      reader.close();
      log.error("no sample on {} within {} s (--timeout); {} writer{} matched", topic.name,
                hfc::tools::number_text(*timeout), writers, writers == 1 ? "" : "s");
      return hfc::kExitTimeout;
    }
    cv.wait_for(lock, std::chrono::milliseconds(50));
  }
  lock.unlock();
  reader.close();  // no callback runs after this
  return stop ? hfc::kExitInterrupted : hfc::kExitOk;
}

std::string report_line(const std::string& topic, const hfc::tools::RateMeter::Report& r, double window) {
  char buf[256];
  if (r.samples == 0) {
    std::snprintf(buf, sizeof buf, "%s: no sample in the last %s s", topic.c_str(), hfc::tools::number_text(window).c_str());
    std::string s = buf;
    if (r.age) s += ", newest " + ms(*r.age) + " ago";
    return s;
  }
  std::snprintf(buf, sizeof buf, "%s: rate %.1f /s over %llu samples (window %s s), max gap %s, min gap %s, newest %s ago",
                topic.c_str(), r.rate_hz, static_cast<unsigned long long>(r.samples), hfc::tools::number_text(window).c_str(),
                ms(r.max_gap).c_str(), ms(r.min_gap).c_str(), ms(r.age.value_or(0.0)).c_str());
  std::string s = buf;
  if (r.repeats) s += ", " + std::to_string(r.repeats) + " repeated";
  return s;
}

int hz(const hfc::Scenario& s, const hfc::tools::TopicInfo& topic, double window, std::optional<double> duration,
       spdlog::logger& log, const std::atomic<bool>& stop) {
  std::mutex mutex;
  hfc::tools::RateMeter meter({.window = window});
  hfc::tools::TopicReader reader(s, topic, false, [&](hfc::tools::TopicReader::Sample&& sample) {
    std::lock_guard<std::mutex> lock(mutex);
    meter.arrived(sample.received, sample.step);
  });
  const auto start = Clock::now();
  const auto end = duration ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*duration))
                            : Clock::time_point::max();
  auto next = start + std::chrono::seconds(1);
  while (!stop && Clock::now() < end) {
    sleep_until(std::min(next, end), stop);
    if (stop || Clock::now() < next) continue;
    next += std::chrono::seconds(1);
    std::lock_guard<std::mutex> lock(mutex);
    print_line(report_line(topic.name, meter.report(wall_now()), window));
  }
  reader.close();  // no callback runs after this
  const auto& sum = meter.summary();
  const double ran = std::chrono::duration<double>(Clock::now() - start).count();
  char buf[320];
  if (sum.samples == 0) {
    std::snprintf(buf, sizeof buf, "summary: %s: no sample in %.1f s", topic.name.c_str(), ran);
    print_line(buf);
    if (!stop) log.error("no sample on {} in {:.1f} s", topic.name, ran);
    return stop ? hfc::kExitInterrupted : hfc::kExitTimeout;
  }
  std::snprintf(buf, sizeof buf, "summary: %s: %llu samples in %.3f s, rate %.1f /s, max gap %s, %llu repeated",
                topic.name.c_str(), static_cast<unsigned long long>(sum.samples), sum.duration, sum.rate_hz,
                ms(sum.max_gap).c_str(), static_cast<unsigned long long>(sum.repeats));
  std::string line = buf;
  if (sum.first_step && sum.last_step) {
    std::snprintf(buf, sizeof buf, ", steps %lld..%lld at %.1f steps/s", static_cast<long long>(*sum.first_step),
                  static_cast<long long>(*sum.last_step), sum.step_rate);
    line += buf;
  }
  print_line(line);
  return stop ? hfc::kExitInterrupted : hfc::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_topic: lists, echoes and measures the DDS topics of a running hfc swarm (loopback or shared "
               "memory only). Options before or after the subcommand."};
  app.fallthrough();
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand and exit");
  hfc::app::CommonOptions common;
  app.add_option("--config", common.config, "scenario YAML file (its dds section: domain, transport, profiles)")
      ->required();
  app.add_option("--set", common.sets, "override one key of the configuration, as key.path=value (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  app.add_option("--domain", common.domain, "DDS domain id (overrides dds.domain)");
  app.add_option("--transport", common.transport, "shm | udp (loopback); overrides dds.transport")
      ->check(CLI::IsMember({"shm", "udp"}));

  auto* list_cmd = app.add_subcommand("list", "the topics seen on the domain, their types, writers and readers");
  double list_duration = 2.0;
  list_cmd->add_option("--duration", list_duration, "how long to listen to discovery [s]")
      ->check(seconds_validator())
      ->capture_default_str();

  std::string topic_name;
  auto* echo_cmd = app.add_subcommand("echo", "print the decoded samples of TOPIC, one a line");
  echo_cmd->add_option("topic", topic_name, "topic name, e.g. hfc/state/uav3 or hfc/plant/status")->required();
  bool once = false, json = false;
  std::optional<long long> count;
  std::optional<double> timeout;
  auto* once_opt = echo_cmd->add_flag("--once", once, "print one sample and exit");
  echo_cmd->add_option("--count", count, "print N samples and exit")->check(CLI::Range(1LL, 1000000000000LL))->excludes(once_opt);
  echo_cmd->add_flag("--json", json, "JSON lines (IDL field names, SI values, non-finite numbers as null) instead of text");
  echo_cmd->add_option("--timeout", timeout, "exit 4 if no sample arrives within this time [s]")->check(seconds_validator());

  auto* hz_cmd = app.add_subcommand("hz", "print the rate, the largest gap and the age of the newest sample of TOPIC "
                                          "about once a second, and a summary at the end (Ctrl-C or --duration)");
  hz_cmd->add_option("topic", topic_name, "topic name, e.g. hfc/state/uav3")->required();
  double window = 5.0;
  std::optional<double> hz_duration;
  hz_cmd->add_option("--window", window, "the sliding window of the once-a-second lines [s]")
      ->check(seconds_validator())
      ->capture_default_str();
  hz_cmd->add_option("--duration", hz_duration, "stop after this time [s] (default: at Ctrl-C)")->check(seconds_validator());

  return hfc::app::run(app, argc, argv, [&]() -> int {
    auto [log, scenario, exit_code] = hfc::app::start(common, "topic");
    if (!scenario) return exit_code;
    const auto& stop = hfc::app::stop_flag();
    std::optional<hfc::tools::TopicInfo> topic;
    if (!list_cmd->parsed()) {
      topic = hfc::tools::find_topic(topic_name, scenario->size());
      if (!topic) {
        std::fprintf(stderr, "hfc_topic: unknown topic '%s'; the topics of this %d-UAV swarm are:\n%s",
                     topic_name.c_str(), scenario->size(), hfc::tools::describe_known_topics(scenario->size()).c_str());
        return hfc::kExitBadConfig;
      }
    }
    try {
      if (list_cmd->parsed()) return list(*scenario, list_duration, stop);
      if (echo_cmd->parsed()) return echo(*scenario, *topic, once ? std::optional<long long>(1) : count, json, timeout, *log, stop);
      return hz(*scenario, *topic, window, hz_duration, *log, stop);
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return hfc::kExitFailure;
    }
  });
}
