#!/usr/bin/python3
"""DDS discovery benchmark: prints figures, asserts nothing.
Run: bench/discovery_bench.py [--repeat R] [--sizes 6,30] [--per-process K] [--bin build/bin]

Measures how long DDS discovery takes until every agent is ready, for a swarm of N agent processes plus
the plant (N = 6: config/paper.yaml; N = 30: a directed ring generated here), over UDP loopback with
  simple   Fast DDS simple discovery (unicast initial peers on 127.0.0.1)
  server   a Fast DDS discovery server (hfc_launch --discovery-server: fast-discovery-server on 127.0.0.1:11811)
Each run is `hfc_launch --transport udp --no-monitor` for 0.05 simulated seconds on its own domain id, with the
agents in processes of --per-process (default 1: one per UAV; an agent container shares one participant per 25).  The figure
is the plant's "all N agents ready T s after the plant's participant was created" (the plant starts last, after
the agents); "wall" is from the launcher's first child to that line (includes the processes' start-up).
Runs are interleaved over --repeat rounds; the table gives the median and min..max, and server/simple per N.
"""
import argparse
import math
import os
import re
import socket
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")
READY_TIMEOUT = 120.0  # [s] dds.ready_timeout of every run: slow discovery is measured, not failed

READY = re.compile(r"\[(\d\d):(\d\d):(\d\d)\.(\d{3})\] \[info\] all (\d+) agents ready ([0-9.]+) s after the plant's "
                   r"participant was created")
FIRST_CHILD = re.compile(r"^\[(\d\d):(\d\d):(\d\d)\.(\d{3})\] \[launch\] \[info\] started \S+ \(pid \d+\)", re.M)


def clock(m):
    """Seconds since midnight of a [HH:MM:SS.mmm] log stamp (groups 1-4)."""
    return int(m.group(1)) * 3600 + int(m.group(2)) * 60 + int(m.group(3)) + int(m.group(4)) / 1000.0


def six_yaml(tmp):
    """The paper scenario with the longer ready timeout."""
    path = os.path.join(tmp, "paper_6.yaml")
    with open(path, "w") as f:
        f.write("# discovery_bench: the paper scenario, ready timeout %.0f s\n" % READY_TIMEOUT)
        f.write("extends: %s\n" % PAPER)
        f.write("dds: {ready_timeout: %g}\n" % READY_TIMEOUT)
    return path


def ring_yaml(tmp, n, radius=6.0):
    """paper.yaml with n UAVs on a directed ring (UAV i listens to UAV i-1, UAV 1 to UAV n), all pinned; the
    paper's six airframes reused cyclically, initial positions on a circle of `radius` at z 0."""
    frames = re.findall(r"^\s*- \{id: \d+, (.*), initial_position: \[[^\]]*\]\}\s*$", open(PAPER).read(), re.M)
    if len(frames) != 6:
        raise RuntimeError("%s: expected 6 one-line uavs entries, found %d" % (PAPER, len(frames)))
    lines = ["# discovery_bench: %d UAVs on a directed ring, generated from paper.yaml" % n,
             "extends: %s" % PAPER,
             "name: ring_%d" % n,
             "description: discovery benchmark, %d UAVs, directed ring (UAV i listens to UAV i-1)" % n,
             "graph:",
             "  adjacency:"]
    for i in range(n):
        row = [0] * n
        row[(i - 1) % n] = 1
        lines.append("    - [%s]" % ", ".join(map(str, row)))
    lines.append("  pinning: [%s]" % ", ".join(["1"] * n))
    lines += ["reference:", "  phase_step_deg: %g" % (360.0 / n), "uavs:"]
    for i in range(n):
        a = 2 * math.pi * i / n
        lines.append("  - {id: %d, %s, initial_position: [%.4f, %.4f, 0.0]}" %
                     (i + 1, frames[i % 6], radius * math.cos(a), radius * math.sin(a)))
    lines += ["dds: {ready_timeout: %g}" % READY_TIMEOUT, ""]
    path = os.path.join(tmp, "ring_%d.yaml" % n)
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def validate(bin_dir, cfg, tmp):
    """One short in-process run of the generated scenario, so that a bad file fails here and not in DDS."""
    with harness.Procs() as procs:
        procs.start("validate", [os.path.join(bin_dir, "hfc_sim"), "--config", cfg, "--duration", "0.1", "--out",
                                 os.path.join(tmp, "validate"), "--quiet"], tmp)
        if procs.wait_all(120)["validate"] != 0:
            raise RuntimeError("%s does not run in hfc_sim:\n%s" % (cfg, harness.tail(os.path.join(tmp, "validate.log"))))


def alive(pids):
    """Those of `pids` that still are an hfc_* or fast-discovery-server process (not a zombie)."""
    left = []
    for pid in pids:
        try:
            comm = open("/proc/%d/comm" % pid).read().strip()
            state = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and (comm.startswith("hfc_") or comm.startswith("fast-discovery")):
            left.append("%s (pid %d)" % (comm, pid))
    return left


def port_free(port, wait):
    """Whether UDP 127.0.0.1:port can be bound (no other discovery server there), waiting up to `wait` s."""
    end = time.time() + wait
    while True:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            if time.time() > end:
                return False
            time.sleep(1.0)
        finally:
            s.close()


def run(bin_dir, cfg, n, server, domain, tmp, per_process=1):
    """One launch; returns {"ready": s, "wall": s} or {"error": text}, and the processes it left (none expected)."""
    name = "%s_n%d_d%d" % ("server" if server else "simple", n, domain)
    args = [os.path.join(bin_dir, "hfc_launch"), "--config", cfg, "--transport", "udp", "--domain", str(domain),
            "--duration", "0.05", "--no-monitor", "--quiet", "--out", os.path.join(tmp, name)]
    if server:
        args.append("--discovery-server")
    if per_process > 1:
        args += ["--agents-per-process", str(per_process)]
    log = os.path.join(tmp, name + ".log")
    result = {}
    if server and not port_free(11811, 60):
        return {"error": "UDP 127.0.0.1:11811 is in use by a process this benchmark did not start"}, []
    with harness.Procs() as procs:  # ends the launcher and every child it logged, by PID, however the run went
        launch = procs.start(name, args, tmp)
        try:
            code = procs.wait_all(READY_TIMEOUT + 120)[name]
        except harness.Fail as e:
            code, result["error"] = None, str(e)
    pids = [launch.pid] + harness.logged_children(log)
    text = open(log).read()
    m, first = READY.search(text), FIRST_CHILD.search(text)
    if m and int(m.group(5)) == n:
        result["ready"] = float(m.group(6))
        if first:
            result["wall"] = (clock(m) - clock(first)) % 86400.0
    if code != 0 and "error" not in result:
        result["error"] = "hfc_launch exited with code %s:\n%s" % (code, harness.tail(log, 12))
    if "ready" not in result and "error" not in result:
        result["error"] = "no ready line:\n" + harness.tail(log, 12)
    # A discovery server that dies (e.g. on a Fast DDS assertion) is worth a line even when the run got through.
    died = re.findall(r"^.*(?:\[discovery-server\].*(?:Assertion|terminate|Segmentation)|the discovery server \(pid \d+\) "
                      r"exited with code -?\d+).*$", text, re.M)
    if died:
        result["server"] = " / ".join(x.strip() for x in died)
    time.sleep(0.2)  # let the kernel finish reaping before looking
    return result, alive(sorted(set(pids)))


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def stats(values):
    """The median and min..max of `values`, formatted; dashes when there are none."""
    if not values:
        return "-", "-"
    return "%.3f" % median(values), "%.3f..%.3f" % (min(values), max(values))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3, help="interleaved rounds per (N, discovery)")
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=150, help="first domain id; each run takes the next one (<= 232)")
    ap.add_argument("--sizes", default="6,30", help="comma-separated swarm sizes (6 is the paper scenario)")
    ap.add_argument("--per-process", type=int, default=1, help="agents per hfc_agent process (hfc_launch --agents-per-process)")
    ap.add_argument("--verbose", action="store_true", help="print every run as it ends")
    a = ap.parse_args()
    harness.private_shm()
    sizes = [int(x) for x in a.sizes.split(",")]
    if a.domain + a.repeat * 2 * len(sizes) - 1 > 232:
        sys.exit("--domain %d: %d runs would go past domain 232" % (a.domain, a.repeat * 2 * len(sizes)))
    t_start = time.time()
    load_before = os.getloadavg()
    results = {(n, s): [] for n in sizes for s in (False, True)}
    leftovers = []
    with tempfile.TemporaryDirectory(prefix="hfc_discovery_bench_") as tmp:
        configs = {}
        for n in sizes:
            configs[n] = six_yaml(tmp) if n == 6 else ring_yaml(tmp, n)
            if n != 6:
                validate(a.bin, configs[n], tmp)
        domain = a.domain
        for r in range(a.repeat):  # interleaved, so that slow phases of a noisy machine hit every mode
            for n in sizes:
                for server in (False, True):
                    res, left = run(a.bin, configs[n], n, server, domain, tmp, a.per_process)
                    results[(n, server)].append(res)
                    if left:
                        leftovers.append("round %d, N %d, %s: %s" % (r + 1, n, "server" if server else "simple",
                                                                     ", ".join(left)))
                    if a.verbose:
                        print("round %d N %2d %-6s domain %d: %s" % (r + 1, n, "server" if server else "simple", domain,
                                                                     res.get("ready", "FAIL")), flush=True)
                    domain += 1
    elapsed = time.time() - t_start

    print("DDS discovery benchmark: UDP loopback, plant + N agents in processes of %d (no monitor), %d cores, %d "
          "interleaved rounds, ready_timeout %.0f s" % (a.per_process, os.cpu_count(), a.repeat, READY_TIMEOUT))
    print("ready = plant's participant created -> all N agents ready; wall = launcher's first child -> that line [s]")
    print("%-4s %-10s %5s %9s %13s %9s %13s" % ("N", "discovery", "ok", "ready med", "ready min..max", "wall med",
                                               "wall min..max"))
    for n in sizes:
        for server in (False, True):
            runs = results[(n, server)]
            ready = [x["ready"] for x in runs if "ready" in x and "error" not in x]
            wall = [x["wall"] for x in runs if "wall" in x and "error" not in x]
            print("%-4d %-10s %5s %9s %13s %9s %13s" % ((n, "server" if server else "simple", "%d/%d" % (len(ready), len(runs)))
                                                       + stats(ready) + stats(wall)))
    print("server/simple (ratio of medians):")
    for n in sizes:
        parts = []
        for key in ("ready", "wall"):
            s = [x[key] for x in results[(n, False)] if key in x and "error" not in x]
            d = [x[key] for x in results[(n, True)] if key in x and "error" not in x]
            parts.append("%s %s" % (key, "%.2f" % (median(d) / median(s)) if s and d and median(s) > 0 else "-"))
        print("  N %-3d %s" % (n, ", ".join(parts)))
    for n in sizes:
        for server in (False, True):
            for i, x in enumerate(results[(n, server)]):
                if "error" in x:
                    print("FAILED round %d, N %d, %s: %s" % (i + 1, n, "server" if server else "simple", x["error"]))
    for n in sizes:
        for i, x in enumerate(results[(n, True)]):
            if "server" in x:
                print("discovery server died in round %d, N %d%s: %s" % (i + 1, n, " (run ok)" if "error" not in x else "",
                                                                         x["server"]))
    print("processes left behind: %s" % ("; ".join(leftovers) if leftovers else "none"))
    print("benchmark took %.0f s; load average (1 min) %.1f before, %.1f after" % (elapsed, load_before[0],
                                                                                 os.getloadavg()[0]))


if __name__ == "__main__":
    main()
