#!/usr/bin/python3
"""Faults at scale (issue 12): prints figures, asserts nothing.

usage: bench/scale_faults.py [--uavs 100] [--per-process 25] [--drop 0.2] [--duration 60] [--t-step 0.002]
                             [--kill-at 10] [--down 5] [--transport shm|udp] [--bin build/bin] [--domain 174]

The generated bidirectional-ring circle of --uavs UAVs (hfc_scenario), with every graph edge dropping --drop of
its virtual errors (faults.edges: all, seeded), flown over DDS in agent containers of --per-process with the
monitor recording.  The last container is SIGKILLed at t = --kill-at and started again --down s of simulated
time later.  hfc_sim flies the same lossy scenario without the kill, and the bench prints:
  - whether every row before the kill equals hfc_sim's (the injected loss is the same, seeded);
  - the steps/s of the whole flight, when each of the container's agents rejoined, and how long the plant held
    and failsafed their UAVs;
  - the position errors |x_i - x^d_i| of the UAVs of the surviving containers and of the killed one, before
    the kill, during the outage and over the last 10 s, against hfc_sim's;
  - the formation error bound over the last 10 s (summary.json) of both runs.
"""
import argparse
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")


def position_errors(run_dir, n):
    """[(t, [|x_i - x^d_i| for i in 1..n])] from timeseries.csv."""
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        r = csv.reader(f)
        head = next(r)
        col = {h: i for i, h in enumerate(head)}
        idx = [[col["uav%d_%s" % (i, a)] for a in ("x", "y", "z", "xd", "yd", "zd")] for i in range(1, n + 1)]
        rows = []
        for line in r:
            v = [float(x) for x in line]
            rows.append((v[0], [math.dist([v[j] for j in c[:3]], [v[j] for j in c[3:]]) for c in idx]))
    return rows


def worst(rows, uavs, t0, t1):
    """max over t in [t0, t1) and i in uavs of the position error; nan when no row is in the window."""
    vals = [e[i - 1] for t, e in rows if t0 <= t < t1 for i in uavs]
    return max(vals) if vals else float("nan")


def settled(rows, uavs, after, bound):
    """The first t >= after from which every position error of `uavs` stays below `bound`; None if never."""
    t_ok = None
    for t, e in rows:
        if t < after:
            continue
        if max(e[i - 1] for i in uavs) < bound:
            t_ok = t if t_ok is None else t_ok
        else:
            t_ok = None
    return t_ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--uavs", type=int, default=100)
    ap.add_argument("--per-process", type=int, default=25)
    ap.add_argument("--drop", type=float, default=0.2, help="share of virtual errors every edge drops")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--t-step", type=float, default=0.002, help="the 100-UAV circle settles at 1 ms and 2 ms")
    ap.add_argument("--kill-at", type=float, default=10.0, help="simulated time of the SIGKILL [s]")
    ap.add_argument("--down", type=float, default=5.0, help="simulated seconds before the restart")
    ap.add_argument("--transport", default="shm", choices=["shm", "udp"])
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=174)
    a = ap.parse_args()
    harness.private_shm("8g")
    n, k = a.uavs, a.per_process
    last = list(range(n - k + 1, n + 1)) if n % k == 0 else list(range(n - n % k + 1, n + 1))
    others = [i for i in range(1, n + 1) if i not in last]
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        gen = os.path.join(tmp, "gen.yaml")
        subprocess.run([os.path.join(a.bin, "hfc_scenario"), "-n", str(n), "--graph", "bidirectional-ring", "--base",
                        PAPER, "--out", gen], check=True, capture_output=True, text=True)
        cfg = os.path.join(tmp, "lossy.yaml")
        with open(cfg, "w") as f:
            f.write("extends: gen.yaml\nname: scale-faults\nsimulation: {duration: %g, t_step: %g, bound_window: 10.0}\n"
                    "dds: {step_timeout: 2.0, rebuild_after: 4.0}\nfaults:\n  seed: 12\n  edges:\n"
                    "    - {edge: all, drop: %g}\n" % (a.duration, a.t_step, a.drop))
        sim_dir = os.path.join(tmp, "sim")
        subprocess.run([os.path.join(a.bin, "hfc_sim"), "--config", cfg, "--out", sim_dir, "--quiet"], check=True,
                       capture_output=True, text=True)
        out = os.path.join(tmp, "dds")
        log = os.path.join(tmp, "launch.log")
        t0 = time.monotonic()
        procs.start("launch", [os.path.join(a.bin, "hfc_launch"), "--config", cfg, "--domain", str(a.domain),
                               "--transport", a.transport, "--agents-per-process", str(k), "--out", out, "--only",
                               ",".join(["plant", "monitor"] + [str(i) for i in others])], tmp)
        agents = lambda name: procs.start(name, [os.path.join(a.bin, "hfc_agent"), "--config", cfg, "--uavs",
                                                 "%d-%d" % (last[0], last[-1]), "--domain", str(a.domain),
                                                 "--transport", a.transport], tmp)
        first = agents("container")
        harness.wait_sim_time(log, a.kill_at, procs, timeout=900)
        first.send_signal(signal.SIGKILL)
        first.wait()
        killed_at = harness.sim_time(log)
        harness.wait_sim_time(log, a.kill_at + a.down, procs, timeout=900, may_exit=("container",))
        second = agents("container-again")
        restarted_at = harness.sim_time(log)
        codes = procs.wait_all(1800)
        wall = time.monotonic() - t0
        s = json.load(open(os.path.join(out, "summary.json")))
        ref = json.load(open(os.path.join(sim_dir, "summary.json")))
        again = open(second.hfc_log).read()
        joins = re.findall(r"\[agent-(\d+)\] \[info\] rejoined at step (\d+)", again)
        first_join = {}
        for uav, step in joins:
            first_join.setdefault(int(uav), int(step))
        rejoined = list(first_join.values())
        held = [s["faults"]["command"].get(str(i), {}) for i in last]
        dds_rows, sim_rows = position_errors(out, n), position_errors(sim_dir, n)
        _, sim_csv = harness.read_csv(os.path.join(sim_dir, "timeseries.csv"))
        _, dds_csv = harness.read_csv(os.path.join(out, "timeseries.csv"))
        by_t = {round(r[0] / a.t_step): r for r in sim_csv}
        before = [r for r in dds_csv if r[0] < killed_at - 0.5]
        diff = max((harness.row_difference(by_t[round(r[0] / a.t_step)], r) for r in before), default=float("nan"))
    print("faults at scale: %d UAVs, bidirectional ring, %d agent containers of %d (the last, UAVs %d-%d, killed), "
          "every edge dropping %.0f %% of its virtual errors, %s, t_step %g s, %g s simulated, monitor recording" % (
              n, (n + k - 1) // k, k, last[0], last[-1], 100 * a.drop, a.transport, a.t_step, a.duration))
    print("exit codes %s; %d steps recorded, %d missing, in %.0f s of wall time (%.0f steps/s, %.2fx real time)" % (
        codes, s["steps"], s["missing_steps"], wall, s["steps"] / wall, s["steps"] / wall * a.t_step))
    print("before the kill: %d rows, max relative difference from hfc_sim's %.3g (0: equal)" % (len(before), diff))
    print("killed at t = %.2f s, restarted at t = %.2f s; %d of %d agents rejoined, at steps %s..%s (t = %.2f..%.2f s); "
          "%d rejoins in all" % (killed_at, restarted_at, len(rejoined), len(last), min(rejoined, default="-"),
                                 max(rejoined, default="-"), min(rejoined, default=0) * a.t_step,
                                 max(rejoined, default=0) * a.t_step, len(joins)))
    print("the plant held their commands %d..%d steps each and failsafed them %d..%d steps each" % (
        min(h.get("held", 0) for h in held), max(h.get("held", 0) for h in held),
        min(h.get("failsafe", 0) for h in held), max(h.get("failsafe", 0) for h in held)))
    back = max(rejoined, default=0) * a.t_step
    windows = (("before the kill", 5.0, killed_at), ("during the outage", killed_at, back),
               ("after the rejoin, 10 s", back, back + 10.0), ("last 10 s", a.duration - 10.0, a.duration))
    print("%-24s %14s %14s %14s %14s" % ("max |x_i - x^d_i| [m]", "others (DDS)", "others (sim)", "killed (DDS)",
                                          "killed (sim)"))
    for name, w0, w1 in windows:
        print("%-24s %14.3g %14.3g %14.3g %14.3g" % (name, worst(dds_rows, others, w0, w1), worst(sim_rows, others, w0, w1),
                                                   worst(dds_rows, last, w0, w1), worst(sim_rows, last, w0, w1)))
    for bound in (0.1, 0.01):
        t_k, t_o = settled(dds_rows, last, back, bound), settled(dds_rows, others, back, bound)
        print("below %g m for good after the rejoin: the killed container's UAVs from %s, the others from %s" % (
            bound, "t = %.1f s" % t_k if t_k is not None else "never", "t = %.1f s" % t_o if t_o is not None else "never"))
    print("formation error bound over the last 10 s: DDS %.3g m, hfc_sim %.3g m (without the kill)" % (
        s["bounds"]["formation_error"], ref["bounds"]["formation_error"]))


if __name__ == "__main__":
    main()
