// hfc_launch: starts the plant, one agent per UAV and the monitor as separate processes, prefixes each
// child's output with its name, forwards Ctrl-C, reaps every child and exits non-zero naming the one
// that failed.  `--only plant,monitor` leaves the agents to be started by hand (hfc_agent --uav N).
// `--discovery-server` also starts a Fast DDS discovery server and makes every child its client; with
// `--only server` a host runs nothing else (docker compose, several hosts).
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/process_main.hpp"
#include "app/realtime_scheduling.hpp"
#include "common/end_of_run.hpp"
#include "common/security_files.hpp"
#include "common/uav_list.hpp"
#include "monitor/run_directory.hpp"
#include "launch/child_process.hpp"
#include "launch/discovery_server.hpp"
#include "launch/shm_janitor.hpp"

namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

std::filesystem::path own_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfc_launch: runs the multi-process DDS swarm (plant, one agent per UAV, monitor)"};
  hfc::app::CommonOptions common;
  hfc::app::add_common_options(app, common);
  std::string out = "runs/launch";
  std::string only, stats;
  bool no_monitor = false, quiet = false, with_server = false;
  app.add_option("--out", out, "the monitor's output directory")->capture_default_str();
  bool overwrite = false;
  app.add_flag("--overwrite", overwrite, "replace the run already in --out (its files are removed first)");
  app.add_option("--only", only,
                 "start only these, comma-separated: plant, monitor, agents, server (with --discovery-server), or "
                 "UAV ids (e.g. plant,monitor or 1,2)");
  app.add_flag("--discovery-server", with_server,
               "start a Fast DDS discovery server (fast-discovery-server, id 0) and make every child its client. It "
               "listens on the first entry of ROS_DISCOVERY_SERVER (or dds.discovery_server), else on "
               "<dds.address>:11811; UDP only");
  app.add_flag("--no-monitor", no_monitor, "run without a monitor (plant and agents do not wait for one)");
  app.add_flag("--quiet", quiet, "pass --quiet to the monitor");
  app.add_option("--stats", stats, "pass --stats FILE to the plant (bench/)");
  int per_process = 1;
  app.add_option("--agents-per-process", per_process,
                 "agents per hfc_agent process (an agent container, hfc_agent --uavs): consecutive UAVs in "
                 "groups of this many; 1, the default, is one process per UAV")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  return hfc::app::run(app, argc, argv, [&]() -> int {
    auto [log, scenario, exit_code] = hfc::app::start(common, "launch");
    if (!scenario) return exit_code;

    // Which processes to start.
    bool want_plant = true, want_monitor = !no_monitor, want_server = with_server;
    std::set<int> agents;
    for (int i = 1; i <= scenario->size(); ++i) agents.insert(i);
    if (!only.empty()) {
      want_plant = want_monitor = want_server = false;
      agents.clear();
      std::stringstream ss(only);
      for (std::string item; std::getline(ss, item, ',');) {
        if (item == "plant") {
          want_plant = true;
        } else if (item == "monitor") {
          want_monitor = !no_monitor;
        } else if (item == "server" && with_server) {
          want_server = true;
        } else if (item == "agents") {
          for (int i = 1; i <= scenario->size(); ++i) agents.insert(i);
        } else {
          try {
            const int id = std::stoi(item);
            if (id < 1 || id > scenario->size()) throw std::out_of_range(item);
            agents.insert(id);
          } catch (const std::exception&) {
            log->error("--only: '{}' is not plant, monitor, agents, server (with --discovery-server) or a UAV id in 1..{}",
                       item, scenario->size());
            return hfc::app::kBadConfig;
          }
        }
      }
    }

    // The discovery server: where it listens, and every child its client (ROS_DISCOVERY_SERVER).
    std::optional<hfc::DiscoveryServer> server;
    std::string server_exe, server_list;
    if (with_server) {
      const char* inherited = std::getenv("ROS_DISCOVERY_SERVER");
      const std::string inherited_list = inherited ? inherited : "";
      if (scenario->dds.transport != "udp") {
        log->error("--discovery-server needs transport udp (dds.transport or --transport udp)");
        return hfc::app::kBadConfig;
      }
      const char* env_address = std::getenv("HFC_DDS_ADDRESS");
      std::string list = !inherited_list.empty() ? inherited_list : scenario->dds.discovery_server;
      unsetenv("ROS_DISCOVERY_SERVER");  // set again, for the clients only, once the server runs
      if (list.empty()) list = (env_address && *env_address ? std::string(env_address) : scenario->dds.address) + ":11811";
      try {
        const auto servers = hfc::parse_discovery_servers(list);
        if (servers.front().id != 0) throw std::invalid_argument("'" + list + "' names no server 0");
        server = servers.front();
      } catch (const std::invalid_argument& e) {
        log->error("--discovery-server: ROS_DISCOVERY_SERVER / dds.discovery_server {}", e.what());
        return hfc::app::kBadConfig;
      }
      server_list = list;
      server_exe = hfc::launch::find_discovery_server_binary();
      if (want_server && server_exe.empty()) {
        log->error("--discovery-server: fast-discovery-server is not on PATH (Debian package fastdds-tools)");
        return hfc::app::kFailure;
      }
    }

    // Refused once, here, rather than by every child alike after they have started.
    if (const std::string why = hfc::app::realtime_scheduling_refusal(scenario->dds.rt_priority); !why.empty()) {
      log->error("{}", why);
      return hfc::app::kFailure;
    }
    // DDS Security: every child's credentials are there before any child starts (each child checks them
    // again, and Fast DDS verifies them); a child without its own would fail alone, the others waiting for it.
    const std::string security = hfc::security_dir(std::getenv(hfc::kSecurityEnv), scenario->dds.security);
    if (!security.empty()) {
      if (with_server) {
        // Measured 2026-12-24 (docs/security.md): a server given the credentials in its XML profile aborted
        // at once (SecurityManager.cpp:2272, `receiving_list.size() > 0`), and without message protection no
        // client matched any endpoint in 30 s.  Fast DDS added the secure discovery server in 2.10.0.
        log->error("dds.security with --discovery-server: not supported by Fast DDS 2.9.1 (a secure discovery "
                   "server needs Fast DDS 2.10 or later; with credentials, 2.9.1's server aborts); use simple "
                   "discovery, with HFC_DDS_PEERS across hosts (docs/security.md)");
        return hfc::app::kBadConfig;
      }
      std::vector<std::string> names;
      if (want_plant) names.push_back("plant");
      if (want_monitor) names.push_back("monitor");
      for (int id : agents) names.push_back("agent-" + std::to_string(id));
      for (const std::string& name : names) {
        const hfc::SecurityFiles files = hfc::security_files(security, name);  // all() points into it
        for (const std::string* f : files.all()) {
          std::error_code ec;
          if (!std::filesystem::is_regular_file(*f, ec) || access(f->c_str(), R_OK) != 0) {
            log->error("DDS Security (dds.security / HFC_DDS_SECURITY = {}): {} for participant '{}': {} "
                       "(hfc_credentials makes a swarm's credentials); nothing started", security, *f, name,
                       std::filesystem::exists(*f, ec) ? "not a readable file" : "no such file");
            return hfc::app::kFailure;
          }
        }
      }
    }

    // The same options for every child, exactly as the user typed them (the children load and check
    // the same configuration).
    std::vector<std::string> shared = common.forwarded();
    if (no_monitor) shared.push_back("--no-monitor");
    const auto bin = own_dir();
    // The monitor's directory is checked (and, with --overwrite, cleared) here, before any child runs:
    // processes.log goes there too, and a refused directory must not cost a swarm start.
    if (want_monitor) hfc::monitor::prepare_run_directory(out, overwrite, scenario->sources);

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    setenv("HFC_LAUNCHED", "1", 1);
    const hfc::launch::ShmJanitor janitor;
    std::vector<std::unique_ptr<hfc::launch::ChildProcess>> children;
    // On a terminal the monitor's full-screen view gets it; every other line goes to <out>/processes.log.
    const bool tui = want_monitor && !quiet && isatty(STDOUT_FILENO) && isatty(STDERR_FILENO);
    std::FILE* sink_out = stdout;
    std::FILE* sink_err = stderr;
    std::string processes_log;
    if (tui) {
      processes_log = (std::filesystem::path(out) / "processes.log").string();
      sink_out = sink_err = std::fopen(processes_log.c_str(), "w");
      if (!sink_out) {
        log->error("{}: cannot open for writing", processes_log);
        return hfc::app::kFailure;
      }
      log->info("processes log to {}; the monitor takes the terminal", processes_log);
    }
    std::vector<std::string> errors_seen;
    // Removes the server's profile however the launcher leaves.
    struct Remove {
      std::string path;
      ~Remove() {
        if (!path.empty()) std::filesystem::remove(path);
      }
    } server_profile;
    auto start = [&](const std::string& name, const std::string& exe, std::vector<std::string> extra, bool pipe_out = true) {
      std::vector<std::string> args{(bin / exe).string()};
      args.insert(args.end(), shared.begin(), shared.end());
      args.insert(args.end(), extra.begin(), extra.end());
      children.push_back(std::make_unique<hfc::launch::ChildProcess>(name, args, pipe_out));
      (tui ? static_cast<void>(std::fprintf(sink_out, "started %s (pid %d)\n", name.c_str(), children.back()->pid()))
           : log->info("started {} (pid {})", name, children.back()->pid()));
    };
    hfc::launch::ChildProcess* server_child = nullptr;
    try {
      if (want_server) {
        const std::string server_xml = (std::filesystem::temp_directory_path() /
                      ("hfc_discovery_server_" + std::to_string(getpid()) + ".xml")).string();
        std::FILE* f = std::fopen(server_xml.c_str(), "w");
        if (!f) throw std::runtime_error(server_xml + ": cannot open for writing");
        server_profile.path = server_xml;
        const std::string xml = hfc::launch::discovery_server_profile(*server);
        std::fwrite(xml.data(), 1, xml.size(), f);
        std::fclose(f);
        children.push_back(std::make_unique<hfc::launch::ChildProcess>(
            "discovery-server", std::vector<std::string>{server_exe, "-x", server_xml}, true));
        server_child = children.back().get();
        log->info("started discovery-server (pid {}) on {}:{}", server_child->pid(), server->ip, server->port);
      }
      // Only the clients get the server list: a server that inherits ROS_DISCOVERY_SERVER lists itself as
      // its own remote server, and Fast DDS 2.9.1 then can abort at start-up (DiscoveryDataBase.cpp:1630,
      // server_acked_by_my_servers: this_server != participants_.end()).
      if (server) setenv("ROS_DISCOVERY_SERVER", server_list.c_str(), 1);
      if (want_monitor) {
        std::vector<std::string> extra{"--out", out};
        if (quiet) extra.push_back("--quiet");
        if (tui) extra.insert(extra.end(), {"--view", "tui"});
        start("monitor", "hfc_monitor", extra, !tui);
      }
      for (const std::vector<int>& group : hfc::group_uavs({agents.begin(), agents.end()}, per_process)) {
        if (per_process == 1) {
          start("agent-" + std::to_string(group.front()), "hfc_agent", {"--uav", std::to_string(group.front())});
        } else {
          const std::string list = hfc::uav_list_text(group);
          start("agents-" + list, "hfc_agent", {"--uavs", list});
        }
      }
      if (want_plant) start("plant", "hfc_plant", stats.empty() ? std::vector<std::string>{} : std::vector<std::string>{"--stats", stats});
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      for (auto& c : children) c->signal(SIGTERM);
    }
    log->info("started {} process(es) on domain {} ({}){}", children.size(), scenario->dds.domain, scenario->dds.transport,
              only.empty() ? "" : "; start the others by hand");

    size_t width = 0;
    for (auto& c : children) width = std::max(width, c->name().size());
    using Clock = std::chrono::steady_clock;
    std::optional<Clock::time_point> stopping_since;
    std::optional<Clock::time_point> plant_failed_at;
    while (true) {
      std::vector<pollfd> fds;
      std::vector<hfc::launch::ChildProcess*> owners;
      for (auto& c : children)
        for (int fd : {c->stdout_fd(), c->stderr_fd()})
          if (fd >= 0) {
            fds.push_back({fd, POLLIN, 0});
            owners.push_back(c.get());
          }
      if (!fds.empty()) poll(fds.data(), fds.size(), 100);
      for (size_t k = 0; k < fds.size(); ++k) {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        auto* c = owners[k];
        const bool is_err = fds[k].fd == c->stderr_fd();
        std::FILE* sink = is_err ? sink_err : sink_out;
        for (const auto& line : c->read_lines(fds[k].fd)) {
          std::fprintf(sink, "[%-*s] %s\n", static_cast<int>(width), c->name().c_str(), line.c_str());
          if (tui && line.find("[error]") != std::string::npos) errors_seen.push_back("[" + c->name() + "] " + line);
        }
        std::fflush(sink);
      }
      bool all_done = true;
      for (auto& c : children) {
        const bool was_running = c->running();
        if (!c->poll_exit() && c.get() != server_child) all_done = false;
        if (c.get() == server_child && was_running && !c->running() && !stopping_since)
          log->warn("the discovery server (pid {}) exited with code {}: matched participants keep talking, but no "
                    "participant can join until a server with the same id returns", c->pid(), c->exit_code());
        if (!c->running() && c->name() == "plant" && c->exit_code() != 0 && !plant_failed_at) plant_failed_at = Clock::now();
      }
      // The server runs as long as anything else does (or, alone, until Ctrl-C).
      if (server_child && server_child->running() && all_done && children.size() > 1 && !stopping_since) {
        server_child->signal(SIGTERM);
        stopping_since = Clock::now();
      }
      // Done when every child has exited and its pipes reached EOF.
      if (all_done && !(server_child && server_child->running()) &&
          std::none_of(children.begin(), children.end(), [](auto& c) { return c->output_open(); }))
        break;
      // Ctrl-C / SIGTERM: forward to every child, then kill what is left after a grace time.
      if (g_signal && !stopping_since) {
        stopping_since = Clock::now();
        log->warn("stopping: forwarding SIGTERM to every child");
        for (auto& c : children) c->signal(SIGTERM);
      }
      // If the plant failed, the others cannot finish: stop them after a grace time, long enough for the
      // monitor to record the steps up to the failure and end on its own (StepAssembler: 4 s after the
      // plant's FAILED status; a diverged run then says so in summary.json).
      if (plant_failed_at && !stopping_since && Clock::now() - *plant_failed_at > std::chrono::duration<double>(hfc::kFailedRunGrace)) {
        stopping_since = Clock::now();
        for (auto& c : children) c->signal(SIGTERM);
      }
      if (stopping_since && Clock::now() - *stopping_since > std::chrono::duration<double>(hfc::kStopGrace)) {
        for (auto& c : children)
          if (c->running()) {
            log->warn("{} (pid {}) did not stop; killing it", c->name(), c->pid());
            c->signal(SIGKILL);
          }
        stopping_since = Clock::now() + std::chrono::hours(1);  // kill once
      }
    }

    if (tui) {
      std::fclose(sink_out);
      // The terminal is the launcher's again: show what went wrong, if anything.
      for (const auto& e : errors_seen) std::fprintf(stderr, "%s\n", e.c_str());
      std::fprintf(stderr, "every process's output: %s\n", processes_log.c_str());
    }
    const int removed = janitor.clean();
    if (removed > 0) log->info("removed {} orphaned shared-memory segment(s)", removed);

    // Exit: 0 if every child succeeded; else the plant's code, or the first failure's; always name them.
    int code = 0;
    for (auto& c : children) {
      if (c->exit_code() == 0) continue;
      if (g_signal && c->exit_code() == hfc::app::kInterrupted) continue;  // what Ctrl-C asked for
      // The server stopped by us, or lost while the swarm flew on (logged above): the swarm's codes decide.
      if (c.get() == server_child && children.size() > 1) continue;
      log->error("{} exited with code {} ({})", c->name(), c->exit_code(), hfc::exit_meaning(c->exit_code()));
      if (code == 0 || c->name() == "plant") code = c->exit_code();
    }
    if (g_signal) {
      log->info("stopped; every child reaped");
      return hfc::app::kInterrupted;
    }
    return code;
  });
}
