"""The swarm across "hosts": network namespaces joined by a bridge, UDP only, discovery over a Fast DDS
discovery server on a veth address (run with /usr/bin/python3, as root).

Each test creates its namespaces, veths and bridge itself, with addresses only on those veths
(10.77.<n>.0/24, nothing routed), and removes them on exit, even when it fails.  Where namespaces
cannot be created (not root, no `ip netns`), it prints why and exits 77, which ctest reports as skipped.

  multihost   the discovery server on one host, plant + monitor on another, agents 1-3 and 4-6 on two more:
              the 20 s lockstep run equals hfc_sim's to 1e-9.  A second run puts the monitor on a host of its
              own (as in docker compose: its record stream crosses the bridge): still exact.  A third kills the
              server with SIGKILL at t = 5 s: matched participants keep talking (the server only brokers
              discovery), the run completes, and it is still exact.
  netloss     10 % random loss (nftables numgen) on the agents-1-3 host's egress for 20 s of an 80 s flight: the
              protocol repairs every lost sample, so the run still equals hfc_sim's exactly; prints the step
              rate during the loss against the rate before it
  netfaults   30 % random loss (nftables numgen) on the agents-1-3 host's veth for 10 s, then that veth
              down for 5 s: no process hangs, edges go STALE and LOST and back to ALIVE, and the formation
              error re-converges (100 s).  On that host UAVs 1-2 fly in one agent process (their shared
              participant is rebuilt as one) and UAV 3 in its own.  Agents cut off for dds.rebuild_after (6 s here) rebuild their
              participants: the discovery server can keep one without its endpoints (README).
  secure_multihost  DDS Security on 3 hosts with simple discovery: the 20 s flight equals hfc_sim's.
  generated   a generated 24-UAV scenario (hfc_scenario: a random strongly connected graph of in-degree 3, so
              most edges cross hosts) with a discovery server: UAVs 1-12 on one host in agent containers of 6,
              13-24 on another in containers of 4: the 10 s flight equals hfc_sim's, and every agent container
              reports its UAVs' in-neighbours as the scenario's graph says.
"""
import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import harness
from harness import check, Fail

PAPER = harness.PAPER
PROFILES = os.path.join(harness.SOURCE, "config", "dds", "hfc_profiles.xml")
SKIP = 77


def run(*cmd, check_rc=True):
    p = subprocess.run(list(cmd), capture_output=True, text=True)
    if check_rc and p.returncode != 0:
        raise Fail("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p


class Hosts:
    """Namespaces hfc<tag>-<name>, each with one veth (v0) into a bridge kept in its own namespace."""

    def __init__(self, subnet, names):
        self.tag = "%d" % os.getpid()
        self.subnet = subnet
        self.bridge_ns = "hfc%s-br" % self.tag
        self.names = names
        self.ns = {}
        self.addr = {}

    def __enter__(self):
        try:
            run("ip", "netns", "add", self.bridge_ns)
            run("ip", "netns", "exec", self.bridge_ns, "ip", "link", "add", "br0", "type", "bridge")
            run("ip", "netns", "exec", self.bridge_ns, "ip", "link", "set", "br0", "up")
            for n, name in enumerate(self.names, start=1):
                ns = "hfc%s-%s" % (self.tag, name)
                run("ip", "netns", "add", ns)
                self.ns[name] = ns
                peer = "p%d" % n
                run("ip", "netns", "exec", ns, "ip", "link", "add", "v0", "type", "veth", "peer", "name", peer)
                run("ip", "netns", "exec", ns, "ip", "link", "set", peer, "netns", self.bridge_ns)
                run("ip", "netns", "exec", self.bridge_ns, "ip", "link", "set", peer, "master", "br0")
                run("ip", "netns", "exec", self.bridge_ns, "ip", "link", "set", peer, "up")
                self.addr[name] = "%s.%d" % (self.subnet, n)
                run("ip", "netns", "exec", ns, "ip", "addr", "add", self.addr[name] + "/24", "dev", "v0")
                run("ip", "netns", "exec", ns, "ip", "link", "set", "v0", "up")
                run("ip", "netns", "exec", ns, "ip", "link", "set", "lo", "up")
            # Fast DDS drops whitelisted interfaces that are not running yet: wait for every carrier.
            end = time.time() + 10
            for ns in self.ns.values():
                while run("ip", "netns", "exec", ns, "cat", "/sys/class/net/v0/operstate").stdout.strip() != "up":
                    if time.time() > end:
                        raise Fail("veth v0 in %s never came up" % ns)
                    time.sleep(0.05)
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc):
        for ns in list(self.ns.values()) + [self.bridge_ns]:
            run("ip", "netns", "del", ns, check_rc=False)
        left = [n for n in run("ip", "netns", "list", check_rc=False).stdout.split() if n.startswith("hfc%s-" % self.tag)]
        if left:
            print("warning: namespaces left behind: %s" % left)
        return False

    def cmd(self, name, env, args):
        """argv running `args` in host `name` with the given environment (ip netns exec keeps the PID)."""
        return ["ip", "netns", "exec", self.ns[name], "env"] + ["%s=%s" % kv for kv in env.items()] + args


def namespaces_usable():
    if os.geteuid() != 0:
        return "not root"
    if not shutil.which("ip"):
        return "no ip (iproute2)"
    probe = "hfcprobe%d" % os.getpid()
    p = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if p.returncode != 0:
        return "ip netns add failed: " + p.stderr.strip()
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


class Swarm:
    """plant + monitor, and agents 1-3 / 4-6, each launched in its host; with monitor_apart, the monitor in a
    host of its own (its record stream crosses the bridge, as between containers).  With a discovery server,
    the server in a host of its own (hfc_launch --discovery-server --only server), else simple discovery over
    unicast peers on the veth addresses."""

    HOSTS = ["plant", "agents_a", "agents_b"]
    DS_HOSTS = ["ds", "monitor"] + HOSTS

    def __init__(self, hosts, procs, bin_dir, tmp, domain, config, duration, quiet=True, server=True,
                 monitor_apart=False, security=None, container=False):
        self.hosts, self.procs, self.tmp, self.server = hosts, procs, tmp, server
        self.monitor_host = "monitor" if monitor_apart else "plant"
        layout = [("plant", "plant"), ("monitor", "monitor")] if monitor_apart else [("plant", "plant,monitor")]
        # container: on agents_a, UAVs 1-2 in one agent process (a shared participant) beside UAV 3 in its own
        # (launcher log launch-agents_a3).
        layout += [("agents_a", "1,2"), ("agents_a3", "3")] if container else [("agents_a", "1,2,3")]
        layout += [("agents_b", "4,5,6")]
        peers = self.HOSTS + (["monitor"] if monitor_apart else [])
        launch = os.path.join(bin_dir, "hfc_launch")
        common = ["--config", config, "--transport", "udp", "--domain", str(domain)]
        self.out = os.path.join(tmp, "dds")
        if server:
            self.locator = "%s:11811" % hosts.addr["ds"]
            procs.start("launch-ds", hosts.cmd("ds", {"HFC_DDS_ADDRESS": hosts.addr["ds"]},
                                               [launch] + common + ["--discovery-server", "--only", "server"]), tmp)
            harness.wait_until(lambda: "Server is running" in open(self.log("ds")).read(), "the discovery server", procs, 30)
        for name, only in layout:
            host = "agents_a" if name == "agents_a3" else name
            # As in docker compose: the profiles named by the environment.
            env = {"HFC_DDS_ADDRESS": hosts.addr[host], "FASTDDS_DEFAULT_PROFILES_FILE": PROFILES}
            if security:
                env["HFC_DDS_SECURITY"] = security
            if server:
                env["ROS_DISCOVERY_SERVER"] = self.locator
            else:
                env["HFC_DDS_PEERS"] = ",".join(hosts.addr[h] for h in peers)
            extra = ["--out", self.out] + (["--quiet"] if quiet else []) if host == self.monitor_host else []
            if container and name == "agents_a":
                extra += ["--agents-per-process", "2"]
            procs.start("launch-" + name, hosts.cmd(host, env, [launch] + common + ["--duration", str(duration),
                                                                                   "--only", only] + extra), tmp)

    def log(self, host=None):
        """A host's launcher log; by default the monitor's (its progress lines: harness.sim_time)."""
        return os.path.join(self.tmp, "launch-%s.log" % (host or self.monitor_host))

    def server_pid(self):
        m = re.search(r"started discovery-server \(pid (\d+)\)", open(self.log("ds")).read())
        check(m, "the launcher did not report the discovery server's pid:\n" + harness.tail(self.log("ds")))
        return int(m.group(1))

    def wait(self, timeout):
        """Waits for the swarm (not the server), which must succeed; then stops the server's launcher."""
        codes = self.procs.wait_all_but(["launch-ds"], timeout)
        for name, code in codes.items():
            check(code == 0, "%s exited %s:\n%s" % (name, code, harness.tail(os.path.join(self.tmp, name + ".log"))))
        if self.server:
            ds = next(p for p in self.procs.procs if p.hfc_name == "launch-ds")
            if ds.poll() is None:
                ds.send_signal(signal.SIGTERM)
                ds.wait(15)
        return codes


def multihost(bin_dir, domain):
    """Three 20 s flights across hosts with a discovery server: each must equal hfc_sim's.  The second puts the
    monitor on a host of its own (its record stream crosses the bridge).  In the third the server is killed
    (SIGKILL) at t = 5 s: matched participants keep talking."""
    with tempfile.TemporaryDirectory() as tmp:
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", "20", "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        with Hosts("10.77.1", Swarm.DS_HOSTS) as hosts:
            for kill_at, apart in ((None, False), (None, True), (5.0, False)):
                run_dir = os.path.join(tmp, "kill" if kill_at else "apart" if apart else "plain")
                os.mkdir(run_dir)
                with harness.Procs() as procs:
                    t0 = time.time()
                    # The kill waits for the monitor's progress lines (t = ...), which --quiet would hide.
                    swarm = Swarm(hosts, procs, bin_dir, run_dir, domain, PAPER, 20, quiet=not kill_at,
                                  monitor_apart=apart)
                    if kill_at:
                        pid = swarm.server_pid()
                        harness.wait_sim_time(swarm.log(), kill_at, procs)
                        os.kill(pid, signal.SIGKILL)  # the server our launcher started, by its PID
                        t_kill = harness.sim_time(swarm.log())
                        ds = next(p for p in procs.procs if p.hfc_name == "launch-ds")
                        ds.wait(30)
                        ds_log = open(swarm.log("ds")).read()
                        check("discovery-server exited with code 137" in ds_log and ds.returncode == 137,
                              "the server's launcher did not report the kill (code %s):\n%s" % (ds.returncode, ds_log[-2000:]))
                    swarm.wait(900)
                    worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), swarm.out)
                    ready = re.search(r"all 6 agents ready ([0-9.]+) s after", open(swarm.log("plant")).read())
                    check(ready, "no ready line in the plant's log")
                    what = ("discovery server SIGKILLed at t = %.2f s, the swarm flew on: " % t_kill) if kill_at else \
                        "the monitor on a host of its own: " if apart else ""
                    print("%s%d hosts (%s), discovery server %s: all 6 agents ready %s s after the plant started; "
                          "%d rows equal to hfc_sim, max relative difference %.3g (%.0f s wall)" % (
                              what, 5 if apart else 4, ", ".join("%s %s" % kv for kv in hosts.addr.items()
                                                                 if kv[0] != "monitor" or apart), swarm.locator,
                              ready.group(1), rows, worst, time.time() - t0))


class Loss:
    """Random loss of `percent` % of the UDP packets leaving host `ns`'s veth (nftables), while inside."""

    def __init__(self, ns, percent):
        self.nft = ["ip", "netns", "exec", ns, "nft"]
        self.percent = percent
        self.dropped = None

    def __enter__(self):
        run(*self.nft, "add", "table", "inet", "hfc_lossy")
        run(*self.nft, "add", "chain", "inet", "hfc_lossy", "out", "{ type filter hook output priority 0 ; }")
        run(*self.nft, "add", "rule", "inet", "hfc_lossy", "out", "oifname", "v0", "meta", "l4proto", "udp", "numgen",
            "random", "mod", "100", "<", str(self.percent), "counter", "drop")
        return self

    def __exit__(self, *exc):
        counters = run(*self.nft, "list", "table", "inet", "hfc_lossy", check_rc=False).stdout
        run(*self.nft, "delete", "table", "inet", "hfc_lossy", check_rc=False)
        m = re.search(r"counter packets (\d+)", counters)
        self.dropped = int(m.group(1)) if m else None
        return False


def rate_over(log, wall_s):
    """Simulated seconds per wall second over the next wall_s seconds, from the monitor's lines."""
    t0 = harness.sim_time(log)
    time.sleep(wall_s)
    return (harness.sim_time(log) - t0) / wall_s


def netloss(bin_dir, domain):
    # Long enough that the loss ends before the flight: a swarm that repairs quickly flies over 1 s of flight
    # per wall second through its 20 s (a 40 s flight ended during it on 2026-12-21).
    duration = 80
    with tempfile.TemporaryDirectory() as tmp, Hosts("10.77.3", Swarm.DS_HOSTS) as hosts, harness.Procs() as procs:
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", str(duration),
                              "--out", os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        swarm = Swarm(hosts, procs, bin_dir, tmp, domain, PAPER, duration, quiet=False)
        log = swarm.log()
        harness.wait_sim_time(log, 1.0, procs)
        before = rate_over(log, 5.0)
        with Loss(hosts.ns["agents_a"], 10) as loss:
            t_loss = harness.sim_time(log)
            during = rate_over(log, 20.0)
            t_end = harness.sim_time(log)
        check(t_end < duration, "the flight ended during the loss (t = %.1f s): lengthen it" % t_end)
        swarm.wait(900)
        worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), swarm.out)
        repairs = re.search(r"done: .* (\d+) repairs", open(log).read())
        print("10 %% loss on agents 1-3's egress from t = %.1f to %.1f s (%s packets dropped, %s repairs by the "
              "plant): %d rows equal to hfc_sim, max relative difference %.3g; %.3f s of flight per wall second "
              "during the loss against %.3f before it (%.0f %%)" % (
                  t_loss, t_end, loss.dropped, repairs.group(1) if repairs else "?", rows, worst, during, before,
                  100.0 * during / before if before > 0 else 0.0))


def netfaults(bin_dir, domain):
    # The faults last 10 s + 5 s of wall time, during which a fast swarm flies on (the cut ends at t = 20-30 s of
    # flight); the formation then takes about 55 s to settle again, as from t = 0: 140 s leave the last 20 s after.
    duration = 140
    # HFC_KEEP_LOGS=1 keeps the processes' logs (printed path) for a post-mortem.
    scratch = contextlib.nullcontext(tempfile.mkdtemp(prefix="hfc_netfaults_")) if os.environ.get("HFC_KEEP_LOGS") \
        else tempfile.TemporaryDirectory()
    with scratch as tmp, Hosts("10.77.2", Swarm.DS_HOSTS) as hosts, harness.Procs() as procs:
        print("logs in " + tmp)
        cfg = os.path.join(tmp, "scenario.yaml")
        with open(cfg, "w") as f:
            f.write("extends: %s\ndds: {step_timeout: 3.0}\n" % harness.PAPER_LONG)  # 140 s: past paper.yaml's 120
        swarm = Swarm(hosts, procs, bin_dir, tmp, domain, cfg, duration, quiet=False, container=True)
        log = swarm.log()
        harness.wait_sim_time(log, 5.0, procs)
        a = hosts.ns["agents_a"]
        before = rate_over(log, 3.0)
        with Loss(a, 30) as loss:
            t_loss = harness.sim_time(log)
            during = rate_over(log, 10.0)
        t_cut = harness.sim_time(log)
        run("ip", "netns", "exec", a, "ip", "link", "set", "v0", "down")
        time.sleep(5)
        run("ip", "netns", "exec", a, "ip", "link", "set", "v0", "up")
        t_up = harness.sim_time(log)
        swarm.wait(1200)
        text = open(log).read()
        lines = re.findall(r"\[monitor\] t +([0-9.]+) / .*edges: (\d+) stale, (\d+) lost", text)
        states = [(float(t), int(s), int(l)) for t, s, l in lines]
        check(any(s > 0 for t, s, l in states if t >= t_loss), "no edge went STALE:\n" + text[-3000:])
        check(any(l > 0 for t, s, l in states if t >= t_cut), "no edge went LOST:\n" + text[-3000:])
        # The last line drawn during the flight: the one after it is drawn once agents have begun to exit.
        flying = [x for x in states if x[0] < duration]
        check(flying and flying[-1][1] == 0 and flying[-1][2] == 0, "edges not ALIVE at the end: %s" % flying[-3:])
        s = json.load(open(os.path.join(swarm.out, "summary.json")))
        check(s["steps"] == duration * 1000 and not s["diverged"], "steps %s diverged %s" % (s["steps"], s["diverged"]))
        final = s["bounds"]["formation_error"]
        check(final < 0.05, "formation error bound over the last %s s: %.3g m" % (s["bound_window_s"], final))
        agents = "".join(open(swarm.log(h)).read() for h in ("agents_a", "agents_a3", "agents_b"))
        # A container's agents log "[agents-1-2] time [agent-1] [warning]", a process's "[agent-3] time [warning]".
        rebuilt = sorted(set(re.findall(r"\[agent-(\d)\s*\] (?:\S+ )?\[warning\] .*rebuilding this agent's participant",
                                        agents)))
        if re.search(r"rebuilding the participant of UAV\(s\) 1-2", agents):
            rebuilt.append("the container of 1-2")
        skipped = re.search(r"Skipping", open(swarm.log("ds")).read())
        print("30 %% loss from t = %.1f s (%s packets dropped; %.3f s of flight per wall second against %.3f before, "
              "%.0f %%), link down from t = %.1f s to %.1f s; edges went STALE and LOST and came back; agents that "
              "rebuilt their participant: %s%s; formation error bound at the end %.3g m" % (
                  t_loss, loss.dropped, during, before, 100.0 * during / before if before > 0 else 0.0, t_cut, t_up,
                  ",".join(rebuilt) or "none", " (the server skipped endpoints of a participant)" if skipped else "",
                  final))


def secure_multihost(bin_dir, domain):
    """DDS Security across hosts: plant + monitor, agents 1-3 and agents 4-6 each in a namespace of their own,
    simple discovery over the veth addresses (hfc_launch refuses security with a discovery server), every
    participant with its credentials from hfc_credentials: the 20 s flight equals hfc_sim's."""
    with tempfile.TemporaryDirectory() as tmp:
        cred = os.path.join(tmp, "cred")
        made = subprocess.run([os.path.join(bin_dir, "hfc_credentials"), "--config", PAPER, "--out", cred],
                              capture_output=True, text=True)
        check(made.returncode == 0, "hfc_credentials: " + made.stderr)
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", "20", "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        with Hosts("10.77.4", Swarm.HOSTS) as hosts, harness.Procs() as procs:
            t0 = time.time()
            swarm = Swarm(hosts, procs, bin_dir, tmp, domain, PAPER, 20, server=False, security=cred)
            swarm.wait(900)
            worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), swarm.out)
            plant_log = open(swarm.log("plant")).read()
            check("DDS Security" not in plant_log or "refused" not in plant_log, "a refusal:\n" + plant_log[-2000:])
            print("secure, 3 hosts (%s), simple discovery: %d rows equal to hfc_sim, max relative difference %.3g "
                  "(%.0f s wall)" % (", ".join("%s %s" % kv for kv in hosts.addr.items()), rows, worst,
                                     time.time() - t0))


def generated(bin_dir, domain):
    """Issue 12, item 5: a generated scenario across hosts, its agents in containers (hfc_launch
    --agents-per-process) as a user would split them over machines, with a discovery server."""
    n, duration = 24, 10
    with tempfile.TemporaryDirectory() as tmp:
        cfg = os.path.join(tmp, "n24.yaml")
        made = subprocess.run([os.path.join(bin_dir, "hfc_scenario"), "-n", str(n), "--graph", "random", "--degree",
                               "3", "--seed", "7", "--base", PAPER, "--out", cfg], capture_output=True, text=True)
        check(made.returncode == 0, "hfc_scenario: " + made.stderr)
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", cfg, "--duration", str(duration), "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        # The graph's rows (agent i hears j when a_ij != 0), to count the edges that cross hosts.
        import yaml
        adjacency = yaml.safe_load(open(cfg))["graph"]["adjacency"]
        host_of = lambda i: "a" if i <= 12 else "b"
        edges = [(i, j) for i in range(1, n + 1) for j in range(1, n + 1) if adjacency[i - 1][j - 1]]
        crossing = sum(1 for i, j in edges if host_of(i) != host_of(j))
        check(crossing > 0, "no edge of the generated graph crosses the hosts: the case tests nothing across them")
        with Hosts("10.77.5", Swarm.DS_HOSTS) as hosts, harness.Procs() as procs:
            t0 = time.time()
            launch = os.path.join(bin_dir, "hfc_launch")
            common = ["--config", cfg, "--transport", "udp", "--domain", str(domain), "--duration", str(duration)]
            locator = "%s:11811" % hosts.addr["ds"]
            procs.start("launch-ds", hosts.cmd("ds", {"HFC_DDS_ADDRESS": hosts.addr["ds"]},
                                               [launch] + common + ["--discovery-server", "--only", "server"]), tmp)
            harness.wait_until(lambda: "Server is running" in open(os.path.join(tmp, "launch-ds.log")).read(),
                               "the discovery server", procs, 30)
            out = os.path.join(tmp, "dds")
            layout = [("plant", "plant,monitor", ["--out", out, "--quiet"]),
                      ("agents_a", ",".join(str(i) for i in range(1, 13)), ["--agents-per-process", "6"]),
                      ("agents_b", ",".join(str(i) for i in range(13, n + 1)), ["--agents-per-process", "4"])]
            for host, only, extra in layout:
                env = {"HFC_DDS_ADDRESS": hosts.addr[host], "FASTDDS_DEFAULT_PROFILES_FILE": PROFILES,
                       "ROS_DISCOVERY_SERVER": locator}
                procs.start("launch-" + host, hosts.cmd(host, env, [launch] + common + ["--only", only] + extra), tmp)
            codes = procs.wait_all_but(["launch-ds"], 900)
            for name, code in codes.items():
                check(code == 0, "%s exited %s:\n%s" % (name, code, harness.tail(os.path.join(tmp, name + ".log"))))
            ds = next(p for p in procs.procs if p.hfc_name == "launch-ds")
            ds.send_signal(signal.SIGTERM)
            ds.wait(15)
            wall = time.time() - t0
            worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), out)
            steps = json.load(open(os.path.join(out, "summary.json")))["steps"]
            check(steps == duration * 1000, "%d steps, expected %d" % (steps, duration * 1000))
            plant_log = open(os.path.join(tmp, "launch-plant.log")).read()
            ready = re.search(r"all %d agents ready ([0-9.]+) s after" % n, plant_log)
            check(ready, "no 'all %d agents ready' line in the plant's log:\n%s" % (n, plant_log[-2000:]))
            # Each container: its processes, by the launcher's log (2 on agents_a, 3 on agents_b).
            groups = {}
            for host in ("agents_a", "agents_b"):
                text = open(os.path.join(tmp, "launch-%s.log" % host)).read()
                groups[host] = sorted(set(re.findall(r"started agents-(\d+-\d+)", text)))
            check(groups == {"agents_a": ["1-6", "7-12"], "agents_b": ["13-16", "17-20", "21-24"]},
                  "agent containers started: %s" % groups)
            # Each agent subscribed to its in-neighbours, as row i of the generated graph says ("[agents-1-6] time
            # [agent-3] [info] ready: 3 in-neighbour(s), ...").
            text = "".join(open(os.path.join(tmp, "launch-%s.log" % h)).read() for h in ("agents_a", "agents_b"))
            heard = {int(i): int(k) for i, k in re.findall(r"\[agent-(\d+)\] \[info\] ready: (\d+) in-neighbour", text)}
            want = {i: sum(1 for j in range(1, n + 1) if adjacency[i - 1][j - 1]) for i in range(1, n + 1)}
            check(heard == want, "in-neighbours per agent: %s, the graph's: %s" % (heard, want))
            print("generated %d-UAV scenario (random graph, in-degree 3, %d edges, %d across hosts), discovery server "
                  "%s; agents %s on %s and %s on %s: all %d agents ready %s s after the plant started; %d rows equal "
                  "to hfc_sim, max relative difference %.3g; %.0f s wall (start-up included), %.0f steps/s" % (
                      n, len(edges), crossing, locator, ",".join(groups["agents_a"]), hosts.addr["agents_a"],
                      ",".join(groups["agents_b"]), hosts.addr["agents_b"], n, ready.group(1), rows, worst, wall,
                      steps / wall))


CASES = {"multihost": multihost, "netloss": netloss, "netfaults": netfaults, "secure_multihost": secure_multihost,
         "generated": generated}

def on_sigterm(signum, frame):
    raise SystemExit(128 + signum)  # unwinds the with-blocks: processes reaped, namespaces removed


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, on_sigterm)  # ctest and timeout(1) stop a test with SIGTERM
    why = namespaces_usable()
    if why:
        print("SKIP: network namespaces cannot be created here (%s)" % why)
        sys.exit(SKIP)
    bin_dir, domain, case = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    sys.exit(harness.run_test(CASES[case], bin_dir, domain, *sys.argv[4:]))
