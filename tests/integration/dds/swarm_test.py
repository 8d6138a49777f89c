#!/usr/bin/python3
"""The multi-process DDS swarm, end to end.

usage: swarm_test.py BIN_DIR DOMAIN CASE [ARG]
  equality shm|udp   20 s lockstep over DDS equals hfc_sim to 1e-9 in every column (HFC_EQUALITY_DURATION
                     sets another flight time: the sanitizer tier flies 3 s under ThreadSanitizer)
  paper120           a full 120 s lockstep run meets the paper's bounds
  missing_agent      start-up with UAV 6 missing fails within the ready timeout, naming UAV 6
  ctrl_c             SIGINT to hfc_launch leaves no process and no shared-memory segment
  sockets shm|udp    no socket of ours is bound to anything but 127.0.0.1 (none at all on SHM)
  realtime           --realtime paces to wall time and reports deadline misses
  kill_restart       agent 3 killed (SIGKILL) at t = 20 s and started again at 25 s rejoins; the swarm re-converges
  plant_pause [K]    the plant stopped (SIGSTOP) for 10 s: every agent, cut off for rebuild_after, rebuilds its
                     participant and rejoins; the swarm re-converges (K > 1: agent processes of K, whose shared
                     participants are rebuilt as one)
  monitor_pause      the monitor stopped (SIGSTOP) for twice the participant lease: it gives up the steps it
                     missed, says so in summary.json, and records the rest exactly
  hostile            hostile samples (NaN, unknown UAV, past/future step, over-limit force, impostor) are rejected
  manual_agent       --only plant,monitor plus agents started by hand, as a user would
  tui                the full-screen console under tmux (80x24, then 120x40): the real screen content
  line_view          without a TTY the monitor prints plain lines, no escape sequences
  secure             DDS Security: a secure UDP flight equals hfc_sim; strangers see nothing; bad credentials
                     are refused at start
  hostile_secure     the hostile case under DDS Security, hfc_hostile holding an insider's identity
  scale [N [K]]      a generated N-UAV scenario (default 100) in agent processes of K (default 25), 20 s over SHM
                     with the monitor: equal to hfc_sim
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import harness
from harness import check

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import run_consistency  # noqa: E402

PAPER = harness.PAPER


def overlay(tmp, body, name="scenario.yaml"):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write("extends: %s\n%s" % (PAPER, body))
    return path


def launch(procs, bin_dir, tmp, domain, args, name="launch"):
    return procs.start(name, [os.path.join(bin_dir, "hfc_launch"), "--domain", str(domain)] + args, tmp)


def batched_overlay(tmp, config):
    """`config` with dds.batched_lockstep (one state sample per step, one command sample per agent process)."""
    path = os.path.join(tmp, "batched.yaml")
    with open(path, "w") as f:
        f.write("extends: %s\ndds: {batched_lockstep: true}\n" % os.path.abspath(config))
    return path


def equality(bin_dir, domain, transport, config=PAPER, agents_per_process="1", layout="per-uav"):
    config = os.path.join(harness.SOURCE, config)
    duration = os.environ.get("HFC_EQUALITY_DURATION", "20")
    per = int(agents_per_process)
    check(layout in ("per-uav", "batched"), "layout %s: per-uav or batched" % layout)
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        if layout == "batched":
            config = batched_overlay(tmp, config)
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", config, "--duration", duration, "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        launch(procs, bin_dir, tmp, domain, ["--config", config, "--duration", duration, "--transport", transport,
                                             "--out", os.path.join(tmp, "dds"), "--quiet",
                                             "--agents-per-process", str(per)])
        codes = procs.wait_all(600)
        check(codes["launch"] == 0, "hfc_launch exited %s:\n%s" % (codes, harness.tail(os.path.join(tmp, "launch.log"))))
        log = open(os.path.join(tmp, "launch.log")).read()
        started = re.findall(r"started (agents?-[0-9,-]+) \(pid (\d+)\)", log)
        n = json.load(open(os.path.join(tmp, "sim", "summary.json")))["n_uavs"]
        check(len(started) == -(-n // per) and len({pid for _, pid in started}) == len(started),
              "%d UAVs in processes of %d: started %s" % (n, per, started))
        done = re.findall(r"\[agent-(\d+)\] \[info\] done: " if per > 1 else r"\[agent-(\d+) *\] \S+ \[info\] done: ",
                          log)
        check(sorted(int(i) for i in done) == list(range(1, n + 1)), "agents that logged done: %s" % done)
        worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), os.path.join(tmp, "dds"))
        run_consistency.run(os.path.join(tmp, "dds"))  # the monitor's CSV says what its columns hold
        summary = json.load(open(os.path.join(tmp, "dds", "summary.json")))
        check(summary["runner"] == "dds-lockstep", "runner %s" % summary["runner"])
        sim_faults = json.load(open(os.path.join(tmp, "sim", "summary.json")))["faults"]
        check(summary["faults"] == sim_faults, "fault counts differ:\n dds %s\n sim %s" % (summary["faults"], sim_faults))
        injected = sum(v for link in ("edges", "command", "state") for c in sim_faults[link].values()
                       for k, v in c.items() if k.startswith("dropped_"))
        # Each node says which layout it flies: a node on the other one would never have matched, so this
        # shows that the layout asked for is the one flown.
        batches = len(re.findall(r"transport hfc_(?:shm|udp), state and command batches", log))
        check(batches == (n + 1 if layout == "batched" else 0),
              "%d of the plant and %d agents say they fly state and command batches (layout %s)" % (batches, n, layout))
        print("%s%s, %d agent process(es) [%s]: %d rows equal to hfc_sim, max relative difference %.3g; %d injected "
              "drops counted alike" % (transport, ", batched" if layout == "batched" else "", len(started),
                                       " ".join(name for name, _ in started), rows, worst, injected))


def scale(bin_dir, domain, n="100", per="25", layout="per-uav"):
    """Issue 12: a generated N-UAV scenario (hfc_scenario, bidirectional-ring circle) over SHM with agent
    containers of `per` (hfc_launch --agents-per-process), 20 s with the monitor: equal to hfc_sim.  `layout`
    batched: with dds.batched_lockstep."""
    with tempfile.TemporaryDirectory() as gen:
        config = os.path.join(gen, "n%s.yaml" % n)
        g = subprocess.run([os.path.join(bin_dir, "hfc_scenario"), "-n", n, "--graph", "bidirectional-ring", "--base",
                            PAPER, "--out", config], capture_output=True, text=True)
        check(g.returncode == 0, "hfc_scenario failed: " + g.stderr)
        equality(bin_dir, domain, "shm", config, per, layout)


def paper120(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--out", os.path.join(tmp, "dds"), "--quiet"])
        codes = procs.wait_all(1800)
        check(codes["launch"] == 0, "hfc_launch exited %s:\n%s" % (codes, harness.tail(os.path.join(tmp, "launch.log"))))
        s = json.load(open(os.path.join(tmp, "dds", "summary.json")))
        claims = {"x_tilde": 2e-3, "s_tilde": 2e-3, "w_tilde": 2e-3, "delta_x_a": 4e-4, "delta_x_p": 7e-4,
                  "s_a": 3e-4, "s_p": 1.5e-3}
        check(s["steps"] == 120000 and not s["diverged"], "steps %s diverged %s" % (s["steps"], s["diverged"]))
        for key, bound in claims.items():
            check(s["bounds"][key] < bound, "%s = %.3g, paper claims < %.3g" % (key, s["bounds"][key], bound))
        check(s["max_roll_deg"] < 30 and s["max_pitch_deg"] < 30, "angles %s %s" % (s["max_roll_deg"], s["max_pitch_deg"]))
        check(s["settle_time_s"]["0.01"] is not None and s["settle_time_s"]["0.01"] <= 60, "settle %s" % s["settle_time_s"])
        print("120 s over DDS: bounds %s, %.0f steps/s" % (s["bounds"], s["steps"] / s["wall_time_s"]))


def missing_agent(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        cfg = overlay(tmp, "dds: {ready_timeout: 4.0}\n")
        t0 = time.time()
        launch(procs, bin_dir, tmp, domain, ["--config", cfg, "--only", "plant,monitor,1,2,3,4,5", "--duration", "5",
                                             "--out", os.path.join(tmp, "dds"), "--quiet"])
        codes = procs.wait_all(60)
        elapsed = time.time() - t0
        log = open(os.path.join(tmp, "launch.log")).read()
        check(codes["launch"] == 4, "hfc_launch exited %s, expected 4 (timeout):\n%s" % (codes["launch"], log[-3000:]))
        check(re.search(r"not ready after 4 s:.*UAV 6 \(no agent\)", log), "the plant must name UAV 6:\n" + log[-3000:])
        # UAV 6's neighbours may be reported "not ready" (they wait for its error), but only UAV 6 has no agent.
        line = log.split("not ready after 4 s:")[1].split("\n")[0]
        check(re.findall(r"UAV (\d+) \(no agent\)", line) == ["6"], "only UAV 6 has no agent: " + line)
        check(re.search(r"plant exited with code 4 \(timeout\)", log), "hfc_launch must name the plant:\n" + log[-2000:])
        check(elapsed < 4 + 20, "took %.1f s" % elapsed)
        print("missing UAV 6 reported after %.1f s" % elapsed)


def ctrl_c(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        before = harness.shm_segments()
        p = launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--duration", "60", "--out", os.path.join(tmp, "dds")])
        log_path = os.path.join(tmp, "launch.log")
        deadline = time.time() + 30
        while time.time() < deadline and "steps/s" not in open(log_path).read():
            time.sleep(0.2)
        check("steps/s" in open(log_path).read(), "the swarm never ran:\n" + harness.tail(log_path))
        during = harness.shm_segments() - before
        p.send_signal(signal.SIGINT)
        t0 = time.time()
        codes = procs.wait_all(20)
        check(codes["launch"] == 130, "hfc_launch exited %s after SIGINT, expected 130" % codes["launch"])
        children = harness.logged_children(log_path)
        check(len(children) == 8, "expected 8 children, log names %d" % len(children))
        alive = [pid for pid in children if os.path.exists("/proc/%d" % pid)]
        check(not alive, "children still running: %s" % alive)
        left = harness.shm_segments() - before
        check(not left, "shared-memory segments left: %s" % sorted(left))
        print("stopped in %.1f s; %d children reaped; %d segments during the run, 0 after" %
              (time.time() - t0, len(children), len(during)))


def sockets_of(pid):
    inodes = set()
    try:
        for fd in os.listdir("/proc/%d/fd" % pid):
            try:
                target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
            except OSError:
                continue
            m = re.match(r"socket:\[(\d+)\]", target)
            if m:
                inodes.add(m.group(1))
    except OSError:
        pass
    return inodes


def bound_addresses(inodes):
    """(protocol, local address) of every inet socket with one of these inodes, from /proc/net."""
    found = []
    for proto in ["udp", "udp6", "tcp", "tcp6", "raw", "raw6"]:
        try:
            lines = open("/proc/net/" + proto).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            cols = line.split()
            if cols[9] in inodes:
                found.append((proto, cols[1]))
    return found


def sockets(bin_dir, domain, transport):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--duration", "30", "--transport", transport,
                                             "--out", os.path.join(tmp, "dds"), "--quiet"])
        log_path = os.path.join(tmp, "launch.log")
        deadline = time.time() + 40
        while time.time() < deadline and "all 6 agents ready" not in open(log_path).read():
            time.sleep(0.2)
        check("all 6 agents ready" in open(log_path).read(), "the swarm never started:\n" + harness.tail(log_path))
        children = harness.logged_children(log_path)
        inodes = set()
        for pid in children:
            inodes |= sockets_of(pid)
        addrs = bound_addresses(inodes)
        # /proc/net/udp shows the local address as hex, little-endian: 0100007F is 127.0.0.1.
        bad = [(proto, a) for proto, a in addrs if not a.split(":")[0] == "0100007F"]
        if transport == "shm":
            check(not addrs, "SHM must open no socket, found %s" % addrs)
        else:
            check(addrs, "UDP run opened no socket?")
            check(not bad, "sockets not on 127.0.0.1: %s" % bad)
        print("%s: %d processes, %d inet sockets, all on 127.0.0.1" % (transport, len(children), len(addrs)))


RT_FACTOR = 1.0
RT_PRIORITY = 20


def thread_policies(pid):
    """{tid: (policy, rt_priority)} of a running process's threads, from /proc (policy 1 is SCHED_FIFO)."""
    out = {}
    for tid in os.listdir("/proc/%d/task" % pid):
        try:
            f = open("/proc/%d/task/%s/stat" % (pid, tid)).read().rsplit(")", 1)[1].split()
        except (FileNotFoundError, ProcessLookupError):
            continue
        out[int(tid)] = (int(f[38]), int(f[37]))  # fields 41 (policy) and 40 (rt_priority), after "pid (comm)"
    return out


def scheduling_of_children(log_path, deadline):
    """Once the flight runs: {name: {tid: (policy, prio)}} for the plant, the agents and the monitor."""
    while time.time() < deadline:
        log = open(log_path).read()
        pids = {m.group(1): int(m.group(2)) for m in re.finditer(r"started (\S+) \(pid (\d+)\)", log)}
        if len(pids) == 8 and "all 6 agents ready" in log:
            time.sleep(0.5)  # every participant's threads exist once the flight runs
            try:
                return {name: thread_policies(pid) for name, pid in pids.items()}
            except FileNotFoundError:
                return None
        time.sleep(0.05)
    return None


def realtime(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        # Real time at the paper's 1 kHz, the plant and the agents at SCHED_FIFO where this user may
        # (docs/architecture.md#real-time: on 2 cores for 8 processes some commands come late and the
        # plant holds the last one; pacing that failed would hold nearly every command).
        rt = os.geteuid() == 0
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--duration", "3", "--realtime", "--rate-factor",
                                             str(RT_FACTOR), "--out", os.path.join(tmp, "dds"), "--quiet"] +
               (["--rt-priority", str(RT_PRIORITY)] if rt else []))
        sched = scheduling_of_children(os.path.join(tmp, "launch.log"), time.time() + 60) if rt else None
        codes = procs.wait_all(120)
        check(codes["launch"] == 0, "hfc_launch exited %s:\n%s" % (codes, harness.tail(os.path.join(tmp, "launch.log"))))
        log = open(os.path.join(tmp, "launch.log")).read()
        if rt:
            check(sched is not None, "the processes' scheduling was not read during the flight:\n" + log[-2000:])
            for name, threads in sched.items():
                want = (0, 0) if name == "monitor" else (1, RT_PRIORITY)  # the monitor is not in the loop
                wrong = {t: p for t, p in threads.items() if p != want}
                check(threads and not wrong, "%s: %d thread(s), these not (policy, priority) %s: %s" % (
                    name, len(threads), want, wrong))
            check(log.count("real-time scheduling: SCHED_FIFO priority %d" % RT_PRIORITY) == 7,
                  "the plant and 6 agents do not all log their scheduling:\n" + log[-2000:])
            print("SCHED_FIFO %d: %d threads of the plant and agents; the monitor's %d at normal scheduling" % (
                RT_PRIORITY, sum(len(t) for n, t in sched.items() if n != "monitor"), len(sched["monitor"])))
        m = re.search(r"done: 3000 steps in ([0-9.]+) s .* (\d+) held, (\d+) deadline misses", log)
        check(m, "no plant summary:\n" + log[-2000:])
        wall = float(m.group(1))
        expected = 3.0 / RT_FACTOR
        check(0.97 * expected < wall < 1.5 * expected, "real time x%g: 3 s of flight took %.2f s of wall time" % (
            RT_FACTOR, wall))
        s = json.load(open(os.path.join(tmp, "dds", "summary.json")))
        check(s["runner"] == "dds-realtime" and "deadline_misses" in s["dds"], "summary: %s" % s.get("dds"))
        check(s["dds"]["deadline_misses"] == int(m.group(3)), "monitor and plant disagree on deadline misses")
        held = int(m.group(2))
        check(held < 0.5 * 3000 * 6, "%d of %d commands held: the agents did not keep up" % (held, 3000 * 6))
        print("3 s at x%g in %.2f s of wall time, %d of %d commands held, %s deadline misses" % (
            RT_FACTOR, wall, held, 3000 * 6, m.group(3)))


def kill_restart(bin_dir, domain, layout="per-uav"):
    """SIGKILL agent 3 at t = 20 s, start it again at t = 25 s: the others fly on, it rejoins, and the
    formation re-converges by the end.  From a restart the formation takes about as long to settle as from
    t = 0 (about 55 s), and a fast swarm flies on while the new process starts (it rejoined at t = 28-30 s on
    an idle machine): 120 s leave the last 20 s after it.  rebuild_after 4 s: a restarted agent that hears its
    neighbours but nothing of the plant rebuilds its participant after 4 s, not 20.  Over SHM the restarted
    process used to take the killed one's port, which the plant still had mapped, and never heard a state,
    however often it rebuilt (docs/dds.md; common/shm_ports.hpp now gives it a fresh port).  HFC_KILL_RESTART_DURATION (at least 30 s) flies a shorter run
    that checks everything but the final bound, which needs the 120 s: the sanitizer tier flies 40 s.  `layout`
    batched: the same with dds.batched_lockstep (the killed agent's process has a batch link of its own)."""
    duration = int(os.environ.get("HFC_KILL_RESTART_DURATION", "120"))
    check(duration >= 30, "HFC_KILL_RESTART_DURATION must be at least 30 s (the rejoin comes at t = 26-30 s)")
    check(layout in ("per-uav", "batched"), "layout %s: per-uav or batched" % layout)
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        cfg = overlay(tmp, "dds: {step_timeout: 2.0, rebuild_after: 4.0%s}\n" % (
            ", batched_lockstep: true" if layout == "batched" else ""))
        out = os.path.join(tmp, "dds")
        log = os.path.join(tmp, "launch.log")
        launch(procs, bin_dir, tmp, domain, ["--config", cfg, "--only", "plant,monitor,1,2,4,5,6", "--duration",
                                             str(duration), "--out", out])
        agent = lambda name: procs.start(name, [os.path.join(bin_dir, "hfc_agent"), "--config", cfg, "--uav", "3",
                                                "--duration", str(duration), "--domain", str(domain)], tmp)
        first = agent("agent-3")
        harness.wait_sim_time(log, 20.0, procs, may_exit=("agent-3",))
        first.send_signal(signal.SIGKILL)
        first.wait()
        killed_at = harness.sim_time(log)
        harness.wait_sim_time(log, 25.0, procs, may_exit=("agent-3",))
        second = agent("agent-3-again")
        restarted_at = harness.sim_time(log)
        codes = procs.wait_all(900)
        check(codes["launch"] == 0 and codes["agent-3-again"] == 0, "exit codes %s:\n%s\n%s" % (
            codes, harness.tail(log), harness.tail(second.hfc_log)))
        s = json.load(open(os.path.join(out, "summary.json")))
        check(s["steps"] == duration * 1000 and not s["diverged"], "steps %s, diverged %s" % (s["steps"], s["diverged"]))
        again = open(second.hfc_log).read()
        m = re.search(r"rejoined at step (\d+)", again)
        check(m, "the restarted agent did not rejoin:\n" + again[-2000:])
        c = s["faults"]["command"]["3"]
        check(c["held"] + c["failsafe"] > 0, "the plant never held UAV 3: %s" % c)
        final = s["bounds"]["formation_error"]
        if duration >= 120:
            check(final < 0.05, "formation error bound over the last %s s: %.3g m" % (s["bound_window_s"], final))
        else:
            print("a %d s flight: the formation has not settled again by the end, its bound is not checked" % duration)
        print("killed at t = %.1f s, restarted at t = %.1f s, rejoined at step %s; UAV 3 held %d and failsafe %d "
              "steps; formation error bound at the end %.3g m" % (killed_at, restarted_at, m.group(1), c["held"],
                                                                  c["failsafe"], final))


def hostile_identity(cred):
    """A participant 'hostile' of the swarm's own CA, permitted to write every topic hfc_hostile writes: an
    insider (a stolen or misused identity), which DDS Security lets through and only hfc's checks stop."""
    d = os.path.join(cred, "hostile")
    os.mkdir(d)
    grants = ["hfc/command/uav%d" % i for i in range(1, 7)] + ["hfc/agent/status/uav1", "hfc/virtual_error/uav1",
                                                              "hfc/state/uav1"]
    perms = open(os.path.join(cred, "agent-1", "permissions.xml")).read()
    perms = re.sub(r'<grant name="agent-1">', '<grant name="hostile">', perms)
    perms = perms.replace("CN=agent-1,O=hfc", "CN=hostile,O=hfc")
    perms = re.sub(r"<publish>.*?</publish>", "<publish><topics>%s</topics></publish>" % "".join(
        "<topic>%s</topic>" % t for t in grants), perms, flags=re.S)
    perms = re.sub(r"<subscribe>.*?</subscribe>", "<subscribe><topics><topic>hfc/state/uav2</topic></topics></subscribe>",
                   perms, flags=re.S)
    open(os.path.join(d, "permissions.xml"), "w").write(perms)
    open(os.path.join(d, "ext"), "w").write("basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n")
    for cmd in (["ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "key.pem"],
                ["req", "-new", "-key", "key.pem", "-subj", "/O=hfc/CN=hostile", "-out", "cert.csr"],
                ["x509", "-req", "-in", "cert.csr", "-CA", "../ca.pem", "-CAkey", "../ca.key", "-CAcreateserial", "-out",
                 "cert.pem", "-days", "2", "-sha256", "-extfile", "ext"],
                ["smime", "-sign", "-text", "-signer", "../ca.pem", "-inkey", "../ca.key", "-in", "permissions.xml",
                 "-out", "permissions.p7s"]):
        r = subprocess.run(["openssl"] + cmd, cwd=d, capture_output=True, text=True)
        check(r.returncode == 0, "openssl %s: %s" % (cmd[0], r.stderr))


def hostile(bin_dir, domain, security=None):
    """hfc_hostile publishes NaN/Inf, unknown-UAV, past, future, over-limit and impostor samples at a
    running swarm: each is rejected and counted, none is integrated (the run still equals hfc_sim's).
    With `security`, on UDP with DDS Security and hfc_hostile holding an identity of the swarm's CA
    permitted to write those topics: the same rejections, since permissions do not make a sample valid."""
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", "5", "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        env, transport = None, []
        if security:
            cred = os.path.join(tmp, "cred")
            made = subprocess.run([os.path.join(bin_dir, "hfc_credentials"), "--config", PAPER, "--out", cred],
                                  capture_output=True, text=True)
            check(made.returncode == 0, "hfc_credentials: " + made.stderr)
            hostile_identity(cred)
            env, transport = dict(os.environ, HFC_DDS_SECURITY=cred), ["--transport", "udp"]
        procs.start("launch", [os.path.join(bin_dir, "hfc_launch"), "--domain", str(domain), "--config", PAPER,
                               "--duration", "5", "--out", os.path.join(tmp, "dds"), "--quiet"] + transport, tmp, env)
        tool = procs.start("hostile", [os.path.join(bin_dir, "hfc_hostile"), "--config", PAPER, "--domain", str(domain),
                                       "--at-step", "2000"] + transport, tmp, env)
        codes = procs.wait_all(300)
        out = open(tool.hfc_log).read()
        check(codes["hostile"] == 0 and "sent 11 hostile samples" in out, "hfc_hostile: %s\n%s" % (codes, out[-2000:]))
        check(codes["launch"] == 0, "hfc_launch exited %s:\n%s" % (codes, harness.tail(os.path.join(tmp, "launch.log"))))
        worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), os.path.join(tmp, "dds"))
        rej = json.load(open(os.path.join(tmp, "dds", "summary.json")))["faults"]["rejected"]
        check(rej["non_finite"] == 2 and rej["unknown_uav"] == 1 and rej["future_step"] == 1 and rej["force_limit"] == 1,
              "rejected %s" % rej)
        # The three impostor commands race UAV 2's own answer: one that lands before the plant moves on counts as
        # impostor, a later one as past_step (at 2,000 steps/s all three were late once).  Either way it is
        # rejected and not integrated; the impostor rule itself has a fake-clock test
        # (PlantLockstepTest.CommandsFromAnotherParticipantAreImpostors).
        check(rej["impostor"] + rej["past_step"] == 4, "rejected %s" % rej)
        log = open(os.path.join(tmp, "launch.log")).read()
        for agent, what in (("agent-2", "rejected a virtual error"), ("agent-1", "rejected a state sample")):
            check(re.search(r"\[%s *\].*%s" % (agent, what), log), "%s did not report: %s" % (agent, what))
        print("%s%d rows equal to hfc_sim (max relative difference %.3g) with 11 hostile samples; plant rejected %s" % (
            "DDS Security, an insider's identity: " if security else "", rows, worst, rej))


def manual_agent(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--only", "plant,monitor", "--duration", "2",
                                             "--out", os.path.join(tmp, "dds"), "--quiet"])
        for i in range(1, 7):  # as a user would, one terminal per UAV
            procs.start("agent-%d" % i, [os.path.join(bin_dir, "hfc_agent"), "--config", PAPER, "--uav", str(i),
                                         "--duration", "2", "--domain", str(domain)], tmp)
        codes = procs.wait_all(120)
        check(all(c == 0 for c in codes.values()), "exit codes %s" % codes)
        s = json.load(open(os.path.join(tmp, "dds", "summary.json")))
        check(s["steps"] == 2000, "steps %s" % s["steps"])
        print("plant + monitor launched, 6 agents by hand: %d steps recorded" % s["steps"])


def tui(bin_dir, domain):
    import shutil
    check(shutil.which("tmux"), "tmux is not installed")
    with tempfile.TemporaryDirectory() as tmp:
        tmux = ["tmux", "-L", "hfc_test_%d" % domain]  # a private server: nobody else's sessions
        out = os.path.join(tmp, "dds")
        # 30 s of flight: at 4,000 steps/s an 8 s flight ended before the resized screen was captured.
        cmd = "%s --config %s --duration 30 --domain %d --out %s; echo HFC_EXIT=$?; sleep 60" % (
            os.path.join(bin_dir, "hfc_launch"), PAPER, domain, out)
        env = dict(os.environ, TERM="xterm-256color")
        env.pop("TMUX", None)
        subprocess.run(tmux + ["new-session", "-d", "-s", "hfc", "-x", "80", "-y", "24", cmd], check=True, env=env)
        try:
            def screen():
                return subprocess.run(tmux + ["capture-pane", "-p", "-t", "hfc"], capture_output=True, text=True).stdout

            deadline, shot = time.time() + 60, ""
            while time.time() < deadline:
                shot = screen()
                if ("hfc monitor" in shot and re.search(r"^[1-9]\d* steps/s", shot, re.M) and
                        re.search(r"^\s+6\s", shot, re.M) and "ALIVE" in shot):
                    break
                time.sleep(0.3)
            lines = shot.rstrip("\n").split("\n")
            check("hfc monitor | paper | lockstep shm" in shot, "no header on screen:\n" + shot)
            check(len(lines) <= 24 and max(len(l) for l in lines) <= 80, "does not fit 80x24:\n" + shot)
            check(re.search(r"t\s+[0-9.]+ / 30 s \[#*\.*\]", shot), "no progress bar:\n" + shot)
            for uav in range(1, 7):
                check(re.search(r"^\s+%d\s+\S+e[-+]\d\d" % uav, shot, re.M), "no row for UAV %d:\n%s" % (uav, shot))
            check("flying" in shot and "steps/s" in shot, "no status or rate:\n" + shot)
            check(re.search(r"6->1\s+\d+\s+[0-9.]+\s+\d+\s+ALIVE", shot), "no live edge 6->1:\n" + shot)
            check("#" in shot.split("|x_p - x_p^d| [m] (log)")[1], "no trend chart:\n" + shot)
            print("80x24 screen:\n" + shot)
            # A larger terminal: the view uses the width (a longer progress bar, edges in columns).
            subprocess.run(tmux + ["resize-window", "-t", "hfc", "-x", "120", "-y", "40"], check=True)
            time.sleep(1.0)
            wide = screen()
            check("hfc monitor |" in wide, "the flight ended before the resized screen was captured:\n" + wide)
            check(max(len(l) for l in wide.split("\n")) > 80, "the view did not use the wider terminal:\n" + wide)
            check(re.search(r"edge.*edge", wide), "edges not laid out in columns at 120 wide:\n" + wide)
            deadline = time.time() + 90
            while time.time() < deadline and "HFC_EXIT=" not in screen():
                time.sleep(0.5)
            final = screen()
            check("HFC_EXIT=0" in final, "hfc_launch did not exit 0:\n" + final)
            check(os.path.exists(os.path.join(out, "summary.json")), "no summary.json")
            check(os.path.exists(os.path.join(out, "processes.log")), "the other processes' output has no log")
        finally:
            subprocess.run(tmux + ["kill-server"], capture_output=True)


def line_view(bin_dir, domain):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--duration", "4", "--out", os.path.join(tmp, "dds")])
        codes = procs.wait_all(120)
        log = open(os.path.join(tmp, "launch.log")).read()
        check(codes["launch"] == 0, "exit %s:\n%s" % (codes, log[-2000:]))
        lines = [l for l in log.split("\n") if l.startswith("[monitor] t ")]
        check(len(lines) >= 2, "expected a line per second, got %d:\n%s" % (len(lines), log[-2000:]))
        check(all("steps/s" in l and "worst UAV" in l and "edges:" in l for l in lines), "lines: %s" % lines[:3])
        check("\x1b[" not in "".join(lines), "escape sequences in line mode")
        print("%d plain lines, e.g. %s" % (len(lines), lines[-1]))


def plant_pause(bin_dir, domain, agents_per_process="1"):
    """The plant SIGSTOPped for 10 s at t = 10 s.  Every agent, without a state for dds.rebuild_after
    (8 s here), rebuilds its participant (the remedy for a participant the discovery server keeps without
    its endpoints, docs/dds.md) and rejoins as a restarted agent does; the plant, resumed, takes the new
    participants over, and the formation re-converges by the end.  UDP on loopback: on shared memory a
    rebuilt participant once never matched the resumed plant (3 x 30 s).  The plant's own
    participant may lose its matches while it is stopped: the monitor may miss the steps around the
    resume, which must then be named in dds.gaps.  With agents_per_process K > 1, the agents fly in
    processes of K (shared participants), and each process's participant must be rebuilt as one."""
    duration = 90
    per = int(agents_per_process)
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        cfg = overlay(tmp, "dds: {step_timeout: 4.0}\n")  # rebuild_after 8 s; the monitor waits 12 s for a step
        out = os.path.join(tmp, "dds")
        log = os.path.join(tmp, "launch.log")
        transport = os.environ.get("HFC_PLANT_PAUSE_TRANSPORT", "udp")  # shm: to measure docs/dds.md's stale port
        launch(procs, bin_dir, tmp, domain, ["--config", cfg, "--duration", str(duration), "--transport", transport,
                                             "--out", out, "--agents-per-process", str(per)])
        harness.wait_sim_time(log, 10.0, procs)
        m = re.search(r"started plant \(pid (\d+)\)", open(log).read())
        check(m, "no plant pid in the launch log:\n" + harness.tail(log))
        plant = int(m.group(1))  # hfc_launch's child, which this test started
        os.kill(plant, signal.SIGSTOP)
        stopped_at = harness.sim_time(log)
        try:
            time.sleep(10.0)
        finally:
            os.kill(plant, signal.SIGCONT)
        codes = procs.wait_all(900)
        text = open(log).read()
        check(codes["launch"] == 0, "exit codes %s:\n%s" % (codes, text[-3000:]))
        # A process's agent logs "[agent-3] time [warning]", a container's "[agents-1-3] time [agent-3] [warning]".
        rebuilt = sorted(set(re.findall(r"\[agent-(\d)\s*\] (?:\S+ )?\[warning\] no state for step \d+ from the plant "
                                        r"for [0-9.]+ s: rebuilding", text)))
        if per > 1:
            # In a container the first agent to time out ends its participant's other nodes, which may not
            # have timed out themselves yet: every agent must rejoin (below), not every one log its timeout.
            rebuilt = [str(i) for i in range(1, 7)] if rebuilt else rebuilt
        check(rebuilt == [str(i) for i in range(1, 7)], "agents that rebuilt their participant: %s:\n%s" % (
            rebuilt, text[-3000:]))
        if per > 1:
            groups = ["%d-%d" % (a, min(a + per - 1, 6)) if min(a + per - 1, 6) > a else str(a) for a in range(1, 7, per)]
            missing = [g for g in groups if "rebuilding the participant of UAV(s) %s" % g not in text]
            check(not missing, "containers whose shared participant was not rebuilt: %s:\n%s" % (missing, text[-3000:]))
        rejoined = re.findall(r"\[agent-(\d)\s*\] (?:\S+ )?\[info\] rejoined at step (\d+)", text)
        check(sorted(set(a for a, _ in rejoined)) == rebuilt, "agents that rejoined: %s" % rejoined)
        s = json.load(open(os.path.join(out, "summary.json")))
        gaps = s["dds"]["gaps"]
        check(s["steps"] + s["missing_steps"] == duration * 1000 and not s["diverged"],
              "steps %s + missing %s, diverged %s" % (s["steps"], s["missing_steps"], s["diverged"]))
        check(all(stopped_at - 0.5 <= t0 and t1 <= stopped_at + 2.0 for t0, t1 in gaps),
              "steps missing away from the stop at t = %.2f s: %s" % (stopped_at, gaps))
        final = s["bounds"]["formation_error"]
        check(final < 0.05, "formation error bound over the last %s s: %.3g m" % (s["bound_window_s"], final))
        print("%d steps the monitor missed around the resume (%s); " % (s["missing_steps"], gaps), end="")
        print("plant stopped at t = %.2f s for 10 s: agents %s rebuilt their participants and rejoined at steps %s; "
              "formation error bound at the end %.3g m" % (stopped_at, ",".join(rebuilt),
                                                           ",".join(k for _, k in rejoined), final))


def monitor_pause(bin_dir, domain):
    """The monitor SIGSTOPped for 8 s (twice the 4 s participant lease) from t = 5 s, then resumed.  The
    writers drop it and match it again; it gives up the steps it missed (they are not resent: VOLATILE),
    names them in summary.json (missing_steps, dds.gaps), exits 0, and every row it recorded equals
    hfc_sim's.  Before, it waited for the missed steps until "no new step for 30 s" (exit 4).  The flight
    must outlast the stop: 30 s of it took 8.4 s of wall time on 2026-12-21, so the swarm finished while the
    monitor was stopped (then nobody is left to match it again, and it exits 4).  60 s took 15-58 s and
    failed 1 round of 10, on a machine also running deadlocking agent containers: the monitor recorded
    nothing after the resume and exited 4 once the swarm, unmatched from it and so faster, had finished
    (docs/faults.md).  120 s leave the rebuilt monitor about 25 s of wall time to match again.  The
    ThreadSanitizer tier flew HFC_MONITOR_PAUSE_DURATION=60 until a fresh-clone CI run failed so on 2026-12-23 (the
    monitor heard nothing after its rebuild, the others exited 0); 9 of 10 other TSan rounds passed, in which the
    rebuilt monitor recorded again 10.5 s after its resume (it gave up the missed steps after a step timeout) and
    the swarm flew on 80 s after it.  It flies 120 s now, and a failure says when the plant ended after the resume.
    Since 2026-12-24 the monitor gives up what the writers have passed at once: it records again about 0.2 s
    after the resume (printed), against 10.3-10.4 s before in the same run."""
    duration = int(os.environ.get("HFC_MONITOR_PAUSE_DURATION", "120"))
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", str(duration),
                              "--out", os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        out = os.path.join(tmp, "dds")
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--only", "plant,agents", "--duration", str(duration)])
        mon = procs.start("monitor", [os.path.join(bin_dir, "hfc_monitor"), "--config", PAPER, "--domain", str(domain),
                                      "--duration", str(duration), "--out", out], tmp)
        monitor_time = lambda: max([float(t) for t in re.findall(r"(?m)^t +([0-9.]+) /", open(mon.hfc_log).read())]
                                   or [-1.0])
        end = time.time() + 300
        while monitor_time() < 5.0:
            check(all(p.poll() is None for p in procs.procs), "a process exited early:\n" + harness.tail(mon.hfc_log))
            check(time.time() < end, "the monitor never reached t = 5 s:\n" + harness.tail(mon.hfc_log))
            time.sleep(0.05)
        mon.send_signal(signal.SIGSTOP)
        stopped_at = monitor_time()
        time.sleep(8.0)
        mon.send_signal(signal.SIGCONT)
        resumed = time.time()
        codes = procs.wait_all(600)
        if codes != {"launch": 0, "monitor": 0}:
            # A swarm that finishes before the rebuilt monitor matches it leaves that monitor nothing to record
            # (exit 4, "no new step"): say so, with how long the flight lasted after the resume.
            done = re.search(r"(?m)^\[plant *\] \[(\d\d):(\d\d):(\d\d)\.(\d{3})\] \[info\] done:",
                             open(os.path.join(tmp, "launch.log")).read())
            after = "the plant logged no end"
            if done:
                lt = time.localtime(resumed)
                at = int(done.group(1)) * 3600 + int(done.group(2)) * 60 + int(done.group(3)) + int(done.group(4)) / 1e3
                after = "the plant ended %.1f s after the monitor was resumed%s" % (
                    (at - (lt.tm_hour * 3600 + lt.tm_min * 60 + lt.tm_sec + resumed % 1)) % 86400,
                    " (raise HFC_MONITOR_PAUSE_DURATION)" if codes.get("launch") == 0 else "")
            check(False, "exit codes %s; %s:\n%s\n--- launch.log ---\n%s" % (codes, after, harness.tail(mon.hfc_log),
                                                                      harness.tail(os.path.join(tmp, "launch.log"), 60)))
        s = json.load(open(os.path.join(out, "summary.json")))
        gaps = s["dds"]["gaps"]
        check(s["missing_steps"] > 0 and gaps, "no gap recorded: missing_steps %s, gaps %s" % (s["missing_steps"], gaps))
        check(s["steps"] + s["missing_steps"] == duration * 1000, "steps %s + missing %s" % (s["steps"], s["missing_steps"]))
        gap_steps = sum(round((t1 - t0) * 1000) for t0, t1 in gaps)
        check(gap_steps == s["missing_steps"], "gaps %s do not add up to %s missing steps" % (gaps, s["missing_steps"]))
        check(gaps[0][0] >= stopped_at - 1.0, "gap %s starts before the stop at t = %.2f s" % (gaps[0], stopped_at))
        log = open(mon.hfc_log).read()
        check("never arrived" in log, "the monitor did not say which steps it missed:\n" + log[-2000:])
        # Stopped past the lease, it rebuilds at once (Fast DDS 2.9 need not match the old one again).
        check("stopped past the participant lease" in log, "the monitor did not rebuild after its stop:\n" + log[-2000:])
        # Every row recorded with every agent's diagnostics equals hfc_sim's row at the same time (a step
        # recorded without some, listed in dds.without_diagnostics, keeps that UAV's last controller fields).
        partial = s["dds"]["without_diagnostics"]
        header, sim_rows = harness.read_csv(os.path.join(tmp, "sim", "timeseries.csv"))
        _, dds_rows = harness.read_csv(os.path.join(out, "timeseries.csv"))
        by_t = {round(r[0] * 1000): r for r in sim_rows}
        in_gap = [r for r in sim_rows if any(t0 <= r[0] < t1 for t0, t1 in gaps)]
        check(len(dds_rows) == len(sim_rows) - len(in_gap), "%d rows, expected %d - %d in the gaps" % (
            len(dds_rows), len(sim_rows), len(in_gap)))
        whole = [r for r in dds_rows if not any(t0 <= r[0] < t1 for t0, t1 in partial)]
        worst = max(harness.row_difference(by_t[round(r[0] * 1000)], r) for r in whole)
        check(worst <= 1e-9, "recorded rows differ from hfc_sim's by %.3g" % worst)
        # When it recorded again: its first "never arrived" line after the resume (wall clock, as logged).
        again = "?"
        m = re.search(r"(?m)^\[(\d\d):(\d\d):(\d\d)\.(\d{3})\] (?:\[\S+\] )?\[warning\] steps \d+ to \d+ .* never arrived", log)
        if m:
            lt = time.localtime(resumed)
            at = int(m.group(1)) * 3600 + int(m.group(2)) * 60 + int(m.group(3)) + int(m.group(4)) / 1e3
            again = "%.1f s" % ((at - (lt.tm_hour * 3600 + lt.tm_min * 60 + lt.tm_sec + resumed % 1)) % 86400)
        print("monitor stopped at t = %.2f s for 8 s: gaps %s (%d steps) given up and named, recording again %s after "
              "the resume; %d rows recorded, %d recorded without some diagnostics (%s); the others equal hfc_sim's "
              "(max relative difference %.3g)" % (stopped_at, gaps, s["missing_steps"], again, len(dds_rows),
                                                  len(dds_rows) - len(whole), partial, worst))


def diverged(bin_dir, domain):
    """A swarm whose controller diverges (Algorithm 1 as printed, without the tilt limit: UAV 5's command is
    non-finite at step 34707) ends as hfc_sim's run does: at the same step, every recorded row equal to
    hfc_sim's, the same divergence in summary.json, the plant and the monitor exiting 3, within seconds.
    Before, the agent answered every repeat of that state with another invalid command and the swarm
    stalled until it was killed (found 2026-12-21: still at step 34707 after 300 s)."""
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        cfg = overlay(tmp, "differentiator: {algorithm1: literal}\nguidance: {max_tilt_deg: 89}\n")
        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", cfg, "--duration", "60", "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 3, "hfc_sim exited %d, expected 3 (diverged): %s" % (sim.returncode, sim.stderr))
        started = time.monotonic()
        launch(procs, bin_dir, tmp, domain, ["--config", cfg, "--duration", "60", "--out", os.path.join(tmp, "dds"),
                                             "--quiet"])
        codes = procs.wait_all(240)
        wall = time.monotonic() - started
        log = os.path.join(tmp, "launch.log")
        text = open(log).read()
        check(codes["launch"] != 0, "hfc_launch exited 0 from a diverged run")
        for name, code in (("plant", 3), ("monitor", 3), ("agent-5", 3)):
            check("%s exited with code %d" % (name, code) in text, "%s did not exit %d:\n%s" % (name, code, harness.tail(log)))
        s_sim = json.load(open(os.path.join(tmp, "sim", "summary.json")))
        s_dds = json.load(open(os.path.join(tmp, "dds", "summary.json")))
        check(s_dds["diverged"] and s_dds["stop_reason"] == "diverged", "summary: diverged %s, stop_reason %s" % (
            s_dds["diverged"], s_dds["stop_reason"]))
        check(s_dds["divergence"] == s_sim["divergence"], "divergence %r, hfc_sim's %r" % (
            s_dds["divergence"], s_sim["divergence"]))
        check(s_dds["steps"] == s_sim["steps"], "%d steps, hfc_sim %d" % (s_dds["steps"], s_sim["steps"]))
        worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), os.path.join(tmp, "dds"))
        print("diverged like hfc_sim at step %d (%s); %d rows equal (max relative difference %.3g); every process "
              "ended %.1f s after the launch" % (s_dds["steps"], s_dds["divergence"], rows, worst, wall))


def secure(bin_dir, domain):
    """DDS Security (docs/security.md): hfc_credentials makes a swarm's credentials; a secure flight on UDP
    equals hfc_sim; a participant without credentials on the same domain sees no hfc topic and receives
    nothing, while one holding credentials sees them all; an agent with another CA's certificate, with
    another agent's identity, with permissions it edited, with an expired certificate, or without
    credentials, is refused at start."""
    import shutil
    import stat
    tool, topic, agent = (os.path.join(bin_dir, b) for b in ("hfc_credentials", "hfc_topic", "hfc_agent"))
    duration = os.environ.get("HFC_EQUALITY_DURATION", "20")
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        cred = os.path.join(tmp, "cred")
        made = subprocess.run([tool, "--config", PAPER, "--out", cred], capture_output=True, text=True)
        check(made.returncode == 0, "hfc_credentials: %s" % made.stderr)
        again = subprocess.run([tool, "--config", PAPER, "--out", cred], capture_output=True, text=True)
        check(again.returncode == 2 and "refusing to overwrite" in again.stderr, "second hfc_credentials: %d %s" % (
            again.returncode, again.stderr))
        names = ["plant", "monitor", "hfc_topic"] + ["agent-%d" % i for i in range(1, 7)]
        for key in [os.path.join(cred, "ca.key")] + [os.path.join(cred, n, "key.pem") for n in names]:
            mode = stat.S_IMODE(os.stat(key).st_mode)
            check(mode == 0o600, "%s has mode %o" % (key, mode))
        # The paper's ring: agent 3 writes its own virtual error and reads only UAV 2's (row 3 of graph.adjacency).
        perms = open(os.path.join(cred, "agent-3", "permissions.xml")).read()
        pub, sub = perms.split("<subscribe>")
        check(re.findall(r"virtual_error/uav(\d+)", pub) == ["3"] and re.findall(r"virtual_error/uav(\d+)", sub) == ["2"],
              "agent-3's virtual-error grants: %s" % perms)
        check(re.findall(r"command/uav(\d+)", pub) == ["3"] and "command" not in sub, "agent-3's command grants")
        check(re.findall(r"<topic>hfc/(diagnostics|agent/status)/uav(\d+)</topic>", pub) ==
              [("diagnostics", "3"), ("agent/status", "3")] and "diagnostics" not in sub and "agent/status" not in sub,
              "agent-3's diagnostics and status grants: %s" % perms)

        sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", duration, "--out",
                              os.path.join(tmp, "sim"), "--quiet"], capture_output=True, text=True)
        check(sim.returncode == 0, "hfc_sim failed: " + sim.stderr)
        secure_set = ["--set", "dds.security=" + cred]
        launch(procs, bin_dir, tmp, domain, ["--config", PAPER, "--duration", duration, "--transport", "udp", "--out",
                                             os.path.join(tmp, "dds"), "--quiet"] + secure_set)
        # hfc_topic's observer identity waits until the swarm flies, and sees its topics.
        obs = open(os.path.join(cred, "hfc_topic", "permissions.xml")).read()
        check("<publish>" not in obs and len(re.findall(r"<topic>", obs)) == 5 * 6 + 2, "hfc_topic's grants: " + obs)
        base = [topic, "--config", PAPER, "--domain", str(domain), "--transport", "udp"]
        seen = subprocess.run(base + secure_set + ["echo", "hfc/plant/status", "--once", "--timeout", "60"],
                              capture_output=True, text=True, timeout=120)
        check(seen.returncode == 0 and "phase=PLANT_" in seen.stdout, "a participant with credentials heard no plant "
              "status: %d %s" % (seen.returncode, seen.stderr[-500:]))
        listed = subprocess.run(base + secure_set + ["list", "--duration", "3"], capture_output=True, text=True,
                                timeout=60)
        check("hfc/plant/telemetry" in listed.stdout and "hfc/virtual_error/uav6" in listed.stdout,
              "with credentials: %s" % listed.stdout)
        # A stranger: it sees that participants exist (their announcements are not protected), but no topic of
        # theirs, and receives nothing.
        stranger = subprocess.run(base + ["list", "--duration", "3"], capture_output=True, text=True, timeout=60)
        check(re.search(r"^0 topics, [1-9][0-9]* other participants", stranger.stdout, re.M),
              "a participant without credentials listed: %s" % stranger.stdout)
        heard = subprocess.run(base + ["echo", "hfc/plant/telemetry", "--once", "--timeout", "3"], capture_output=True,
                               text=True, timeout=60)
        check(heard.returncode == 4, "a participant without credentials: exit %d, %s" % (heard.returncode,
                                                                                      heard.stdout[:300]))
        codes = procs.wait_all(900)
        check(codes["launch"] == 0, "hfc_launch exited %s:\n%s" % (codes, harness.tail(os.path.join(tmp, "launch.log"))))
        worst, rows = harness.compare_runs(os.path.join(tmp, "sim"), os.path.join(tmp, "dds"))

        # Refusals at start: agent 3 alone, against the same domain with nobody else on it.
        def start_agent(cred_dir):
            r = subprocess.run([agent, "--config", PAPER, "--uav", "3", "--domain", str(domain), "--transport", "udp",
                                "--set", "dds.security=" + cred_dir, "--set", "dds.ready_timeout=2"],
                               capture_output=True, text=True, timeout=60)
            return r.returncode, r.stdout + r.stderr

        def variant(name, agent3_from, edit=None):
            d = os.path.join(tmp, name)
            os.mkdir(d)
            for f in ("ca.pem", "governance.p7s"):
                shutil.copy(os.path.join(cred, f), d)
            if agent3_from:
                shutil.copytree(agent3_from, os.path.join(d, "agent-3"))
            if edit:
                p = os.path.join(d, "agent-3", "permissions.p7s")
                text = open(p).read()
                check(edit[0] in text, "%s not in %s" % (edit[0], p))
                open(p, "w").write(text.replace(edit[0], edit[1]))
            return d

        def expired():
            """agent-3's key and permissions, with a certificate of the same CA and subject that expired in 2024."""
            d = variant("expired", os.path.join(cred, "agent-3"))
            work = os.path.join(tmp, "expired-ca")
            os.mkdir(work)
            open(os.path.join(work, "index.txt"), "w").close()
            open(os.path.join(work, "serial"), "w").write("01\n")
            open(os.path.join(work, "ca.cnf"), "w").write(
                "[ca]\ndefault_ca = hfc\n[hfc]\ndatabase = index.txt\nnew_certs_dir = .\nserial = serial\n"
                "default_md = sha256\npolicy = any\n[any]\norganizationName = optional\ncommonName = supplied\n")
            open(os.path.join(work, "ext"), "w").write(
                "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n")
            for cmd in (["req", "-new", "-key", os.path.join(d, "agent-3", "key.pem"), "-subj", "/O=hfc/CN=agent-3",
                         "-out", "a.csr"],
                        ["ca", "-batch", "-config", "ca.cnf", "-cert", os.path.join(cred, "ca.pem"), "-keyfile",
                         os.path.join(cred, "ca.key"), "-in", "a.csr", "-out", os.path.join(d, "agent-3", "cert.pem"),
                         "-startdate", "20240101000000Z", "-enddate", "20240102000000Z", "-extfile", "ext",
                         "-preserveDN", "-notext"]):
                r = subprocess.run(["openssl"] + cmd, cwd=work, capture_output=True, text=True)
                check(r.returncode == 0, "openssl %s: %s" % (cmd[0], r.stderr))
            subject = subprocess.run(["openssl", "x509", "-in", os.path.join(d, "agent-3", "cert.pem"), "-noout",
                                      "-subject", "-nameopt", "RFC2253"], capture_output=True, text=True).stdout
            check("CN=agent-3,O=hfc" in subject, "the expired certificate's subject: %s" % subject)
            return d

        code, out = start_agent(cred)
        check(code == 4 and "not ready after 2 s" in out, "agent 3 with its own credentials: %d %s" % (code, out[-600:]))
        other = os.path.join(tmp, "other")
        made = subprocess.run([tool, "--config", PAPER, "--out", other], capture_output=True, text=True)
        check(made.returncode == 0, "hfc_credentials (another CA): %s" % made.stderr)
        refused = {
            "another CA": (variant("foreign", os.path.join(other, "agent-3")), "DDS Security refused participant 'agent-3'"),
            "agent 4's identity": (variant("borrowed", os.path.join(cred, "agent-4")),
                                   "permissions of this participant do not allow"),
            "edited permissions": (variant("edited", os.path.join(cred, "agent-3"),
                                           ("<topic>hfc/command/uav3</topic>", "<topic>hfc/command/uav*</topic>")),
                                   "DDS Security refused participant 'agent-3'"),
            "no credentials": (variant("missing", None), "agent-3/cert.pem: no such file"),
            "an expired certificate": (expired(), "DDS Security refused participant 'agent-3'"),
        }
        for what, (d, expected) in refused.items():
            code, out = start_agent(d)
            check(code == 1 and expected in out, "agent 3 with %s: exit %d, %s" % (what, code, out[-800:]))
        print("secure UDP flight: %d rows equal to hfc_sim (max relative difference %.3g); a stranger listed 0 topics "
              "and heard nothing; refused at start: %s" % (rows, worst, ", ".join(refused)))


CASES = {"equality": equality, "paper120": paper120, "missing_agent": missing_agent, "ctrl_c": ctrl_c,
         "sockets": sockets, "realtime": realtime, "manual_agent": manual_agent, "tui": tui, "line_view": line_view,
         "kill_restart": kill_restart, "hostile": hostile, "monitor_pause": monitor_pause,
         "plant_pause": plant_pause, "diverged": diverged, "secure": secure, "scale": scale,
         "hostile_secure": lambda bin_dir, domain: hostile(bin_dir, domain, security=True)}

if __name__ == "__main__":
    harness.private_shm()
    bin_dir, domain, case = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    sys.exit(harness.run_test(CASES[case], bin_dir, domain, *sys.argv[4:]))
