"""The compose demo in a real Docker engine (docs/docker.md), from this build's programs: run with /usr/bin/python3,
as root.  Usage: docker_engine_test.py BUILD_DIR

  engine    scripts/docker_engine start (installs docker.io from Debian and starts dockerd where none answers),
            base (debian:bookworm-slim, made with debootstrap where no registry has it), image (hfc:latest from
            BUILD_DIR's `cmake --install`); prints the image's size and the setup's wall time
  flight    the swarm under docker-compose (docker/docker-compose.yml, internal network) for 20 s: every node
            container exits 0 and was healthy, the monitor's timeseries.csv equals hfc_sim's with difference 0,
            and its summary.json agrees; prints the monitor container's dropped UDP datagrams
  dropout   the dropout override (docker/docker-compose.dropout.yml) on a 20 s cut of the dropout demo: the
            record equals hfc_sim's, and every fault count equals hfc_sim's with the same seed
  generated hfc_compose's bundle for a generated 12-UAV scenario (hfc_scenario) in agent containers of 4, with
            DDS Security (simple discovery, each container mounting only its own credentials), 20 s: every node
            container exits 0, the record equals hfc_sim's with difference 0, and each agent container holds the
            keys of its own UAVs only
  restart   140 s: agent 3's container killed (`docker kill`) at t = 20 s and started again (`docker start`) 5 s
            later: it rejoins, the formation re-converges by the end, and every row before the kill equals
            hfc_sim's.  Then the monitor's process frozen (SIGSTOP) until its container turns unhealthy, and
            resumed: healthy again, the steps it missed named as a gap
Every container, network and volume a case creates is removed (checked), also when it fails; the dockerd it
started is stopped.  Where no engine can be had (not root and none answering) it exits 77 (ctest: skipped).
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "dds"))
import harness  # noqa: E402
from harness import check, Fail  # noqa: E402

SOURCE = harness.SOURCE
ENGINE = os.path.join(SOURCE, "scripts", "docker_engine")
COMPOSE = os.path.join(SOURCE, "docker", "docker-compose.yml")
DROPOUT = os.path.join(SOURCE, "docker", "docker-compose.dropout.yml")
IMAGE_UID = 10001
SKIP = 77
NODES = ["plant", "monitor"] + ["agent%d" % i for i in range(1, 7)]

# The scenarios of the cases, under the mounted config directory (ci/ beside the shipped files).
SHORT = "extends: ../paper.yaml\nname: compose-20s\nsimulation: {duration: 20.0, bound_window: 5.0}\n"
DROPOUT_CUT = """extends: ../dropout_demo.yaml
name: compose-dropout-20s
simulation: {duration: 20.0, bound_window: 5.0}
faults:
  seed: 21
  stale_after: 0.5
  command_timeout: 0.5
  resync_after: 1.0
  edges:
    - {edge: all, drop: 0.02}
    - {edge: "5->6", p_good_bad: 0.002, p_bad_good: 0.01}
    - {edge: "2->3", blackouts: [[8.0, 11.0]]}
  uavs:
    - {uav: 4, command: {blackouts: [[12.0, 13.5]]}}
    - {uav: 1, state: {blackouts: [[15.0, 16.5]]}}
"""
# The formation takes about 55 s to settle again after a restart, as from t = 0 (hfc_sim).  The swarm flies
# faster than real time while the container restarts: on 2026-12-21 agent 3 was back only at t = 35.5 s,
# and at 100 s the formation had not settled again (0.47 m).  140 s leave the last 10 s well after it.
# paper_long.yaml: past 120 s the paper's identity NN activation leaves its bounds (lossless, 9.9e-3 m over
# 120-140 s; docs/deviations.md item 6), the norm-capped one does not (1.1e-4 m).
RESTART_S = 140
RESTART = ("extends: ../paper_long.yaml\nname: compose-restart\nsimulation: {duration: %d.0, bound_window: 10.0}\n"
           "dds: {step_timeout: 2.0}\n" % RESTART_S)


# An engine query (docker logs, inspect, ps, exec) answers in well under a second.  A container whose
# containerd shim has died can still be listed as running, and `docker logs` of it then never returns (seen
# once, 2026-12-24): such a query fails the case after QUERY_S instead of hanging it.
QUERY_S = 60


def run(*cmd, timeout=900, check_rc=True, env=None):
    """Runs a command; a non-zero exit (with check_rc) or a command still running after `timeout` s is a Fail
    that names the command."""
    try:
        p = subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"")[-2000:] if isinstance(e.stdout, bytes) else (e.stdout or "")[-2000:]
        raise Fail("%s did not finish within %.0f s (the engine may have lost a container's process); its "
                   "output so far:\n%s" % (" ".join(cmd), timeout, out))
    if check_rc and p.returncode != 0:
        raise Fail("%s failed (%d):\n%s%s" % (" ".join(cmd), p.returncode, p.stdout[-2000:], p.stderr[-3000:]))
    return p


class Swarm:
    """One docker-compose project: up on enter, down (containers, networks, volumes) on exit, checked."""

    def __init__(self, tmp, name, scenario, files=(COMPOSE,), nodes=NODES):
        """`scenario` under config/ci/ for the shipped compose files; None for a bundle of hfc_compose, which
        mounts its own configuration."""
        self.project = "hfcci%d%s" % (os.getpid(), name)
        self.files = list(files)
        self.nodes = list(nodes)
        self.unhealthy_why = {}
        self.runs = os.path.join(tmp, name)
        os.makedirs(self.runs)
        os.chown(self.runs, IMAGE_UID, IMAGE_UID)
        self.env = {k: v for k, v in os.environ.items() if k not in ("HFC_CONFIG", "HFC_CONFIG_DIR", "HFC_SECURITY_DIR")}
        self.env.update(HFC_RUNS=self.runs, HFC_UID=str(IMAGE_UID), HFC_GID=str(IMAGE_UID))
        if scenario is not None:
            self.env.update(HFC_CONFIG="/etc/hfc/ci/" + scenario, HFC_CONFIG_DIR=os.path.join(tmp, "config"))

    def compose(self, *args, timeout=300, check_rc=True):
        cmd = ["docker-compose", "-p", self.project] + sum([["-f", f] for f in self.files], []) + list(args)
        return run(*cmd, timeout=timeout, check_rc=check_rc, env=self.env)

    def container(self, service):
        return "%s_%s_1" % (self.project, service)

    def __enter__(self):
        self.compose("up", "-d", "--no-build")
        return self

    def __exit__(self, *exc):
        if exc[0] is not None:
            print("--- monitor log ---\n" + self.logs("monitor")[-3000:])
            print("--- plant log ---\n" + self.logs("plant")[-2000:])
        try:
            self.compose("down", "--volumes", "--remove-orphans", "--timeout", "5", check_rc=False)
        except Fail as e:
            if exc[0] is None:
                raise
            print("--- compose down failed too: %s" % e)  # the case's own failure is the one reported
            return False
        label = "label=com.docker.compose.project=" + self.project
        left = [run("docker", kind, "ls", "-q", "--filter", label, timeout=QUERY_S).stdout.split()
                for kind in ("network", "volume")]
        left.append(run("docker", "ps", "-aq", "--filter", label, timeout=QUERY_S).stdout.split())
        if any(left) and exc[0] is None:
            raise Fail("compose down left networks %s, volumes %s, containers %s" % tuple(left))

    def logs(self, service):
        """The container's stdout then stderr; a note instead where the engine does not answer (the failure
        being reported is more use than a second one about its logs)."""
        try:
            p = run("docker", "logs", self.container(service), check_rc=False, timeout=QUERY_S)
        except Fail as e:
            return "(no logs: %s)" % e
        return p.stdout + p.stderr

    def state(self, service, field):
        fmt = " ".join("{{%s}}" % f for f in field.split())
        return run("docker", "inspect", "-f", fmt, self.container(service), check_rc=False,
                   timeout=QUERY_S).stdout.strip()

    def check_alive(self, service):
        """A container the engine lists as running must have its process: the engine runs as root here, so
        the container's init is a process of this host (.State.Pid), in /proc."""
        fields = self.state(service, ".State.Status .State.Pid").split()
        if len(fields) != 2:  # no such container (yet): the other checks say so
            return
        status, pid = fields
        if status == "running" and not os.path.exists("/proc/%s" % pid):
            raise Fail("the engine lists %s as running, but its process %s is gone (its containerd shim may "
                       "have died; dockerd's log says why)" % (self.container(service), pid))

    def wait_monitor(self, timeout, watch=None):
        """Polls until the monitor's container exits; records each node's health seen meanwhile."""
        seen = {s: set() for s in self.nodes}
        end = time.time() + timeout
        while time.time() < end:
            for s in self.nodes:
                self.check_alive(s)
                # Only while it runs: the engine marks a container unhealthy once it has exited.
                status, health = self.state(s, ".State.Status .State.Health.Status").split()
                if status == "running":
                    seen[s].add(health)
                    if health == "unhealthy":  # what hfc_health said then (the engine keeps its last 5)
                        self.unhealthy_why.setdefault(s, self.health_log(s))
            if watch:
                watch()
            if self.state("monitor", ".State.Status") == "exited":
                return seen
            time.sleep(1.0)
        raise Fail("the monitor's container did not exit within %d s; it logged:\n%s" % (timeout, self.logs("monitor")[-3000:]))

    def inspect_json(self, service, field):
        """A field of `docker inspect` of the service's container, as JSON (None if there is no such container)."""
        out = run("docker", "inspect", "-f", "{{json %s}}" % field, self.container(service), check_rc=False,
                  timeout=QUERY_S).stdout.strip()
        return json.loads(out) if out else None

    def health_log(self, service):
        """The engine's last healthcheck results of the container: when and what hfc_health said."""
        log = self.inspect_json(service, ".State.Health.Log") or []
        return "; ".join("%s exit %s: %s" % (h["Start"][11:19], h["ExitCode"], h["Output"].strip()) for h in log)

    def exit_codes(self):
        return {s: self.state(s, ".State.ExitCode") for s in self.nodes}

    def udp_drops(self, service):
        """RcvbufErrors of the container's network namespace (/proc/net/snmp), or None once it has exited."""
        p = run("docker", "exec", self.container(service), "cat", "/proc/net/snmp", check_rc=False, timeout=QUERY_S)
        lines = [l.split() for l in p.stdout.splitlines() if l.startswith("Udp:")]
        if len(lines) < 2:
            return None
        return int(dict(zip(lines[0], lines[1]))["RcvbufErrors"])


def sim_reference(bin_dir, tmp, scenario):
    out = os.path.join(tmp, "sim-" + scenario.split(".")[0])
    run(os.path.join(bin_dir, "hfc_sim"), "--config", os.path.join(tmp, "config", "ci", scenario), "--out", out)
    return out


def flight(tmp, bin_dir):
    with Swarm(tmp, "flight", "short.yaml") as swarm:
        drops = []
        seen = swarm.wait_monitor(600, watch=lambda: drops.append(swarm.udp_drops("monitor")))
        codes = swarm.exit_codes()
        check(all(c == "0" for c in codes.values()), "exit codes %s; monitor:\n%s" % (codes, swarm.logs("monitor")[-3000:]))
        check(all("healthy" in seen[s] for s in NODES), "health seen while flying: %s" % seen)
        check(not any("unhealthy" in seen[s] for s in NODES), "a container turned unhealthy in a clean flight: %s" % seen)
        drops = [d for d in drops if d is not None]
    worst, rows = harness.compare_runs(sim_reference(bin_dir, tmp, "short.yaml"), swarm.runs, tol=0.0)
    s = json.load(open(os.path.join(swarm.runs, "summary.json")))
    check(s["completed"] and s["steps"] == 20000, "summary: completed %s, steps %s" % (s["completed"], s["steps"]))
    print("flight: 20 s under compose, %d rows equal hfc_sim's (difference %g); monitor dropped %s UDP datagrams "
          "(RcvbufErrors)" % (rows, worst, drops[-1] if drops else "?"))


def dropout(tmp, bin_dir):
    with Swarm(tmp, "dropout", "dropout.yaml", files=(COMPOSE, DROPOUT)) as swarm:
        swarm.wait_monitor(600)
        codes = swarm.exit_codes()
        check(all(c == "0" for c in codes.values()), "exit codes %s; monitor:\n%s" % (codes, swarm.logs("monitor")[-3000:]))
    sim = sim_reference(bin_dir, tmp, "dropout.yaml")
    worst, rows = harness.compare_runs(sim, swarm.runs, tol=0.0)
    a = json.load(open(os.path.join(sim, "summary.json")))["faults"]
    b = json.load(open(os.path.join(swarm.runs, "summary.json")))["faults"]
    check(a == b, "fault counts differ:\nhfc_sim %s\ncompose %s" % (json.dumps(a, sort_keys=True), json.dumps(b, sort_keys=True)))
    # Every kind of fault of the cut happened (so "equal" compares something): loss, bursts, an edge blackout,
    # a held command and the failsafe, a state blackout flown on the observer's prediction.
    e, c, st = a["edges"], a["command"], a["state"]
    seen = {"iid loss": sum(x["dropped_iid"] for x in e.values()), "burst 5->6": e["5->6"]["dropped_burst"],
            "blackout 2->3": e["2->3"]["dropped_blackout"], "held 4": c["4"]["held"], "failsafe 4": c["4"]["failsafe"],
            "predicted 1": st["1"]["predicted_steps"], "resyncs 1": st["1"]["resyncs"]}
    check(all(v > 0 for v in seen.values()), "a fault of the cut never happened: %s" % seen)
    print("dropout: %d rows equal hfc_sim's (difference %g); every fault count equals hfc_sim's: %s" % (
        rows, worst, ", ".join("%s %d" % kv for kv in seen.items())))


def generated(tmp, bin_dir):
    n12 = os.path.join(tmp, "config", "ci", "n12.yaml")
    run(os.path.join(bin_dir, "hfc_scenario"), "-n", "12", "--graph", "bidirectional-ring", "--base",
        os.path.join(tmp, "config", "paper.yaml"), "--out", n12)
    short = os.path.join(tmp, "config", "ci", "n12-20s.yaml")
    with open(short, "w") as f:
        f.write("extends: n12.yaml\nname: compose-n12-20s\nsimulation: {duration: 20.0, bound_window: 5.0}\n")
    bundle = os.path.join(tmp, "bundle-n12")
    run(os.path.join(bin_dir, "hfc_compose"), "--config", short, "--out", bundle, "--agents-per-process", "4", "--security")
    agents = ["agents1-4", "agents5-8", "agents9-12"]
    with Swarm(tmp, "generated", None, files=(os.path.join(bundle, "docker-compose.yml"),),
               nodes=["plant", "monitor"] + agents) as swarm:
        seen = swarm.wait_monitor(600)
        codes = swarm.exit_codes()
        check(all(c == "0" for c in codes.values()), "exit codes %s; monitor:\n%s" % (codes, swarm.logs("monitor")[-3000:]))
        check(not any("unhealthy" in h for h in seen.values()), "a container turned unhealthy: %s\n%s" % (seen, "\n".join(
            "%s: %s" % (n, w) for n, w in swarm.unhealthy_why.items())))
        # Least privilege: each container holds the CA, the governance and its own participants' files only.
        for name, first in zip(agents, (1, 5, 9)):
            mounts = swarm.inspect_json(name, ".Mounts") or []
            held = sorted(m["Destination"].rsplit("/", 1)[1] for m in mounts if m["Destination"].startswith("/etc/hfc-security/"))
            own = sorted(["ca.pem", "governance.p7s"] + ["agent-%d" % i for i in range(first, first + 4)])
            check(held == own, "%s holds %s, expected %s" % (name, held, own))
            env = swarm.inspect_json(name, ".Config.Env") or []
            check("HFC_DDS_SECURITY=/etc/hfc-security" in env and "ROS_DISCOVERY_SERVER" not in env,
                  "%s: security or discovery not as written: %s" % (name, env))
    worst, rows = harness.compare_runs(sim_reference(bin_dir, tmp, "n12-20s.yaml"), swarm.runs, tol=0.0)
    s = json.load(open(os.path.join(swarm.runs, "summary.json")))
    check(s["completed"] and s["steps"] == 20000 and s["n_uavs"] == 12,
          "summary: completed %s, steps %s, uavs %s" % (s["completed"], s["steps"], s.get("n_uavs")))
    print("generated: 12 UAVs in 3 agent containers of 4 under compose with DDS Security, 20 s: %d rows equal hfc_sim's "
          "(difference %g); each container holds only its own credentials" % (rows, worst))


def sim_time_of(swarm):
    t = -1.0
    for m in re.finditer(r"t +([0-9.]+) /", swarm.logs("monitor")):
        t = float(m.group(1))
    return t


def freeze_monitor(swarm):
    """SIGSTOP the monitor's process until its container reports unhealthy, then SIGCONT; returns the simulated
    time of the stop and the seconds it took to turn unhealthy."""
    pid = int(swarm.state("monitor", ".State.Pid"))
    check(swarm.state("monitor", ".State.Health.Status") == "healthy", "the monitor is not healthy while flying")
    os.kill(pid, signal.SIGSTOP)
    stopped_at, stopped = sim_time_of(swarm), time.time()
    try:
        while swarm.state("monitor", ".State.Health.Status") != "unhealthy":
            check(time.time() - stopped < 60, "the frozen monitor still reports %s after 60 s" %
                  swarm.state("monitor", ".State.Health.Status"))
            time.sleep(0.5)
    finally:
        os.kill(pid, signal.SIGCONT)
    return stopped_at, time.time() - stopped


def restart(tmp, bin_dir):
    """One 140 s flight, two failures.  Agent 3's container killed at t = 20 s and started again 5 s later: it
    rejoins, and the formation re-converges by the end.  Then the monitor's process frozen: its container turns
    unhealthy; resumed, it turns healthy again, names the steps it missed and records on.  Every row recorded
    before the kill equals hfc_sim's."""
    with Swarm(tmp, "restart", "restart.yaml") as swarm:
        def wait_t(t, timeout=300):
            end = time.time() + timeout
            while sim_time_of(swarm) < t:
                check(time.time() < end, "simulated time %.1f s never reached %.1f s" % (sim_time_of(swarm), t))
                check(swarm.state("monitor", ".State.Status") == "running", "the monitor exited:\n" +
                      swarm.logs("monitor")[-3000:])
                time.sleep(0.2)
        agent = swarm.container("agent3")
        wait_t(20.0)
        run("docker", "kill", agent)
        killed_at = sim_time_of(swarm)
        wait_t(killed_at + 5.0)
        run("docker", "start", agent)
        restarted_at = sim_time_of(swarm)
        wait_t(restarted_at + 3.0)
        frozen_at, unhealthy_after = freeze_monitor(swarm)
        resumed = time.time()
        while swarm.state("monitor", ".State.Health.Status") != "healthy":
            check(time.time() - resumed < 60, "the resumed monitor did not turn healthy again within 60 s:\n" +
                  swarm.logs("monitor")[-2000:])
            time.sleep(0.5)
        healthy_after = time.time() - resumed
        swarm.wait_monitor(900)
        codes = swarm.exit_codes()
        again = swarm.logs("agent3")
        check(codes["monitor"] == "0" and codes["plant"] == "0" and codes["agent3"] == "0",
              "exit codes %s; agent3:\n%s" % (codes, again[-2000:]))
        m = re.search(r"rejoined at step (\d+)", again)
        check(m, "the restarted agent did not rejoin:\n" + again[-2000:])
        plant_log = swarm.logs("plant")
    s = json.load(open(os.path.join(swarm.runs, "summary.json")))
    gaps, partial = s["dds"]["gaps"], s["dds"]["without_diagnostics"]
    check(s["missing_steps"] > 0 and gaps and gaps[0][0] >= frozen_at - 1.0,
          "no gap recorded after the freeze at t = %.1f s: missing_steps %s, gaps %s" % (frozen_at, s["missing_steps"], gaps))
    check(s["steps"] + s["missing_steps"] == RESTART_S * 1000 and not s["diverged"], "steps %s + missing %s, diverged %s" % (
        s["steps"], s["missing_steps"], s["diverged"]))
    header, rows = harness.read_csv(os.path.join(swarm.runs, "timeseries.csv"))
    _, sim_rows = harness.read_csv(os.path.join(sim_reference(bin_dir, tmp, "restart.yaml"), "timeseries.csv"))
    by_t = {round(r[0] * 1000): r for r in sim_rows}
    before = [r for r in rows if r[0] < killed_at - 1.0 and not any(t0 <= r[0] < t1 for t0, t1 in gaps + partial)]
    check(len(before) > 500, "only %d rows before the kill at t = %.1f s" % (len(before), killed_at))
    worst = max(harness.row_difference(by_t[round(r[0] * 1000)], r) for r in before)
    check(worst == 0.0, "rows before the kill differ from hfc_sim's by %.3g" % worst)
    c = s["faults"]["command"]["3"]
    check(c["held"] + c["failsafe"] > 0, "the plant never held UAV 3: %s (killed at t = %.1f s, started at t = %.1f s); "
          "the plant logged:\n%s" % (c, killed_at, restarted_at, plant_log[-3000:]))
    final = s["bounds"]["formation_error"]
    j = header.index("formation_error")
    trace = ", ".join("%g s %.3g m" % (r[0], r[j]) for r in rows[::500])
    check(final < 0.05, "formation error bound over the last %s s: %.3g m (killed at t = %.1f s, started at t = %.1f s; "
          "formation error %s)" % (s["bound_window_s"], final, killed_at, restarted_at, trace))
    print("restart: agent3 killed at t = %.1f s, started again at t = %.1f s, rejoined at step %s; UAV 3 held %d and "
          "failsafe %d steps; %d rows before the kill equal hfc_sim's (difference %g); formation error bound over "
          "the last %g s %.3g m; monitor frozen at t = %.1f s, unhealthy %.1f s later, healthy %.1f s after its "
          "resumption, gaps %s named" % (killed_at, restarted_at, m.group(1), c["held"], c["failsafe"], len(before),
                                          worst, s["bound_window_s"], final, frozen_at, unhealthy_after, healthy_after,
                                          gaps))


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    build = os.path.abspath(sys.argv[1])
    bin_dir = os.path.join(build, "bin")
    t0 = time.time()
    p = subprocess.run([ENGINE, "start"], capture_output=True, text=True)
    sys.stderr.write(p.stderr)
    if p.returncode == SKIP:
        print("SKIP: no Docker engine can be had here: " + p.stderr.strip())
        return SKIP
    if p.returncode != 0:
        print("FAIL: scripts/docker_engine start exited %d" % p.returncode)
        return 1
    dockerd = p.stdout.split()[-1]
    code = 1
    try:
        with tempfile.TemporaryDirectory() as tmp:
            os.chmod(tmp, 0o755)
            shutil.copytree(os.path.join(SOURCE, "config"), os.path.join(tmp, "config"))
            os.makedirs(os.path.join(tmp, "config", "ci"))
            for name, body in (("short.yaml", SHORT), ("dropout.yaml", DROPOUT_CUT), ("restart.yaml", RESTART)):
                with open(os.path.join(tmp, "config", "ci", name), "w") as f:
                    f.write(body)
            try:
                run(ENGINE, "base", timeout=900)
                run(ENGINE, "image", build, timeout=900)
                size = int(run("docker", "image", "inspect", "-f", "{{.Size}}", "hfc:latest").stdout)
            except Fail as e:
                print("FAIL: %s" % e)
                return 1
            print("engine: dockerd %s, base and image ready in %.0f s; hfc:latest is %.0f MB" % (
                "started" if dockerd != "-" else "already running", time.time() - t0, size / 1e6))
            cases = [flight, dropout, generated, restart]
            chosen = os.environ.get("HFC_DOCKER_CASES")
            if chosen:
                cases = [c for c in cases if c.__name__ in chosen.split(",")]
            code = 0
            for case in cases:
                t = time.time()
                code = harness.run_test(case, tmp, bin_dir)
                print("%s: %.0f s" % (case.__name__, time.time() - t))
                if code:
                    break
            left = run("docker", "images", "-q", "-f", "dangling=true", "-f", "label=org.hfc.image=runtime").stdout.split()
            if code == 0 and left:
                print("FAIL: rebuilding hfc:latest left untagged images behind: %s" % left)
                code = 1
    finally:
        subprocess.run([ENGINE, "stop", dockerd])
    print("docker_engine: %s in %.0f s wall" % ("passed" if code == 0 else "FAILED", time.time() - t0))
    return code


if __name__ == "__main__":
    sys.exit(main())
