#!/usr/bin/python3
"""DDS benchmark: prints figures, asserts nothing.  Run: bench/dds_bench.py [--duration S] [--bin build/bin]

For the paper scenario (6 UAVs, 1 ms step) it measures, in one run on this machine, per transport:
  in-process            hfc_bench_sim (the same control code, no DDS)
  bare RELIABLE         hfc_bench_roundtrip --qos reliable: plant + 6 agent processes, empty samples
  bare round trip       the same on hfc's lockstep profile (BEST_EFFORT), which the swarm uses
  bare + edge exchange  the same, the agents also exchanging a token per graph edge and step
  lockstep, no monitor  hfc_launch --no-monitor: plant + 6 agent processes running the controllers
  lockstep + monitor    hfc_launch with the monitor recording every step
  in containers of K    the same with K agents per process (--containers K,...: hfc_agent --uavs)
and prints steps/s, the real-time factor, the per-step round trip p50/p99, each mode's ratio to
in-process, and lockstep as a fraction of the bare round trip (BEST_EFFORT) of the same transport.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")


def in_process(bin_dir, duration):
    out = subprocess.run([os.path.join(bin_dir, "hfc_bench_sim"), "--config", PAPER, "--duration", str(duration),
                          "--repeat", "3"], capture_output=True, text=True, check=True).stdout
    m = re.search(r"control loop only :\s+([0-9.]+) x real time\s+([0-9.]+) steps/s", out)
    return {"steps_per_s": float(m.group(2)), "real_time_factor": float(m.group(1)), "p50_us": 1e6 / float(m.group(2)),
            "p99_us": float("nan")}


def bare(bin_dir, transport, steps, domain, exchange=False, qos="best_effort"):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        stats = os.path.join(tmp, "stats.json")
        exe = os.path.join(bin_dir, "hfc_bench_roundtrip")
        common = ["--config", PAPER, "--domain", str(domain), "--transport", transport, "--qos", qos]
        for i in range(1, 7):
            procs.start("agent%d" % i, [exe, "--role", "agent", "--uav", str(i)] + common +
                        (["--exchange"] if exchange else []), tmp)
        procs.start("plant", [exe, "--role", "plant", "--steps", str(steps), "--stats", stats] + common, tmp)
        codes = procs.wait_all(600)
        if any(codes.values()):
            raise RuntimeError("bare %s failed: %s\n%s" % (transport, codes, harness.tail(os.path.join(tmp, "plant.log"))))
        return json.load(open(stats))


def lockstep(bin_dir, transport, duration, domain, monitor, per_process=1):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        stats = os.path.join(tmp, "stats.json")
        args = [os.path.join(bin_dir, "hfc_launch"), "--config", PAPER, "--domain", str(domain), "--transport", transport,
                "--duration", str(duration), "--stats", stats, "--out", os.path.join(tmp, "run"), "--quiet"]
        if not monitor:
            args.append("--no-monitor")
        if per_process > 1:
            args += ["--agents-per-process", str(per_process)]
        procs.start("launch", args, tmp)
        codes = procs.wait_all(900)
        if codes["launch"] != 0:
            raise RuntimeError("lockstep %s failed:\n%s" % (transport, harness.tail(os.path.join(tmp, "launch.log"))))
        return json.load(open(stats))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per DDS run")
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=150)
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds; the median of each mode is printed")
    ap.add_argument("--containers", default="",
                    help="comma-separated agents per process (e.g. 2,3,6): also lockstep + monitor with agent "
                         "containers of that size (hfc_launch --agents-per-process)")
    a = ap.parse_args()
    harness.private_shm()
    steps = int(round(a.duration / 0.001))
    modes = [("in-process (hfc_sim core)", "-", lambda: in_process(a.bin, a.duration))]
    for i, t in enumerate(["shm", "udp"]):
        d = a.domain + 10 * i
        modes.append(("bare RELIABLE", t, lambda t=t, d=d: bare(a.bin, t, steps, d + 4, qos="reliable")))
        modes.append(("bare round trip", t, lambda t=t, d=d: bare(a.bin, t, steps, d)))
        modes.append(("bare + edge exchange", t, lambda t=t, d=d: bare(a.bin, t, steps, d + 1, exchange=True)))
        modes.append(("lockstep, no monitor", t, lambda t=t, d=d: lockstep(a.bin, t, a.duration, d + 2, False)))
        modes.append(("lockstep + monitor", t, lambda t=t, d=d: lockstep(a.bin, t, a.duration, d + 3, True)))
        for k in [int(x) for x in a.containers.split(",") if x.strip()]:
            modes.append(("  in containers of %d" % k, t,
                          lambda t=t, d=d, k=k: lockstep(a.bin, t, a.duration, d + 5, True, per_process=k)))
    results = {(name, t): [] for name, t, _ in modes}
    for r in range(a.rounds):  # interleaved, so that slow phases of a noisy machine hit every mode
        for name, t, fn in modes:
            results[(name, t)].append(fn())
    def median(runs):
        runs = sorted(runs, key=lambda x: x["steps_per_s"])
        return runs[len(runs) // 2]
    rows = [(name, t, median(results[(name, t)])) for name, t, _ in modes]
    base = rows[0][2]["steps_per_s"]
    bare_rate = {t: r["steps_per_s"] for name, t, r in rows if name == "bare round trip"}
    edge_rate = {t: r["steps_per_s"] for name, t, r in rows if name == "bare + edge exchange"}
    print("DDS benchmark: paper scenario, 6 UAVs, t_step 1 ms, %d steps per DDS run, %d cores, median of %d "
          "interleaved rounds" % (steps, os.cpu_count(), a.rounds))
    print("%-24s %-5s %9s %7s %8s %8s %11s %8s %9s" % ("mode", "xport", "steps/s", "x real", "p50 us", "p99 us",
                                                     "vs in-proc", "vs bare", "vs edges"))
    for name, t, r in rows:
        lock = name.startswith(("lockstep", "  in containers"))
        vs_bare = "%.2f" % (r["steps_per_s"] / bare_rate[t]) if t in bare_rate and name != "bare round trip" else "-"
        vs_edge = "%.2f" % (r["steps_per_s"] / edge_rate[t]) if t in edge_rate and lock else "-"
        print("%-24s %-5s %9.0f %7.2f %8.0f %8.0f %11.4f %8s %9s" % (name, t, r["steps_per_s"], r["real_time_factor"],
                                                                  r["p50_us"], r["p99_us"], r["steps_per_s"] / base,
                                                                  vs_bare, vs_edge))


if __name__ == "__main__":
    main()
