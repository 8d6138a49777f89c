#!/usr/bin/python3
"""Real-time benchmark: prints figures, asserts nothing.

Run: bench/realtime_bench.py [--duration S] [--rounds N] [--rt-priority P] [--transport shm|udp]

Flies the paper scenario (6 UAVs, 1 kHz) with `hfc_launch --realtime --rate-factor 1` and the monitor
recording every step, interleaving two variants per round: normal scheduling, and the plant and the
agents at SCHED_FIFO priority P (`--rt-priority`; the monitor keeps normal scheduling).  For each run it
prints the deadline misses (steps whose command from some UAV came after the step's end, so the plant
held it), the held commands, the round trip's p50/p99, and how the misses are spread in time:
  clusters    misses less than 30 ms apart are one cluster
  period      the median time from one cluster's start to the next [ms]: a periodic disturbance of the
              machine (a kernel thread, a timer) shows as a steady period
and the formation-error bound over the run's last --window seconds, beside in-process hfc_sim's for
the same flight (the lossless reference).
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")
CLUSTER_GAP_STEPS = 30


def missed_steps(timeseries):
    """Steps at which some UAV's command was held (late), from a timeseries.csv with one row per step."""
    with open(timeseries) as f:
        r = csv.reader(f)
        header = next(r)
        status = [i for i, c in enumerate(header) if c.endswith("_status")]
        return [k for k, row in enumerate(r) if k > 0 and any(row[i] == "1" for i in status)]


def clusters(steps):
    out = []
    for s in steps:
        if out and s - out[-1][-1] <= CLUSTER_GAP_STEPS:
            out[-1].append(s)
        else:
            out.append([s])
    return out


def fly(bin_dir, transport, duration, window, domain, rt_priority):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        run = os.path.join(tmp, "run")
        args = [os.path.join(bin_dir, "hfc_launch"), "--config", PAPER, "--domain", str(domain), "--transport", transport,
                "--duration", str(duration), "--realtime", "--rate-factor", "1", "--out", run, "--quiet",
                "--set", "simulation.record_every=0.001", "--set", "simulation.bound_window=%g" % window]
        if rt_priority:
            args += ["--rt-priority", str(rt_priority)]
        procs.start("launch", args, tmp)
        codes = procs.wait_all(duration * 3 + 120)
        log = open(os.path.join(tmp, "launch.log")).read()
        if codes["launch"] != 0:
            raise RuntimeError("real-time flight failed (%s):\n%s" % (codes, log[-3000:]))
        m = re.search(r"round trip p50 (\d+) us p99 (\d+) us, (\d+) held, (\d+) deadline misses", log)
        summary = json.load(open(os.path.join(run, "summary.json")))
        missed = missed_steps(os.path.join(run, "timeseries.csv"))
        cl = clusters(missed)
        starts = [c[0] for c in cl]
        gaps = [b - a for a, b in zip(starts, starts[1:])]
        return {"p50_us": int(m.group(1)), "p99_us": int(m.group(2)), "held": int(m.group(3)),
                "misses": int(m.group(4)), "missed_in_csv": len(missed), "clusters": len(cl),
                "per_cluster": statistics.median([len(c) for c in cl]) if cl else 0,
                "period_ms": statistics.median(gaps) if gaps else float("nan"),
                "bound": summary["bounds"]["formation_error"], "wall_s": summary["wall_time_s"]}


def reference_bound(bin_dir, duration, window):
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", str(duration), "--out", tmp,
                        "--overwrite", "--set", "simulation.bound_window=%g" % window], check=True, capture_output=True)
        return json.load(open(os.path.join(tmp, "summary.json")))["bounds"]["formation_error"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0, help="simulated (= wall) seconds per flight")
    ap.add_argument("--window", type=float, default=5.0, help="the formation-error bound's window: the last S seconds")
    ap.add_argument("--rounds", type=int, default=2, help="interleaved rounds of the two variants")
    ap.add_argument("--rt-priority", type=int, default=20, help="SCHED_FIFO priority of the second variant")
    ap.add_argument("--transport", default="shm", choices=["shm", "udp"])
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=170)
    a = ap.parse_args()
    harness.private_shm()
    steps = int(round(a.duration / 0.001))
    ref = reference_bound(a.bin, a.duration, a.window)
    print("Real-time benchmark: paper scenario, 6 UAVs at 1 kHz, rate factor 1, %s, monitor recording, %d cores, "
          "%d steps per flight" % (a.transport, os.cpu_count(), steps))
    print("formation-error bound over the last %g s, in-process hfc_sim: %.3e m" % (a.window, ref))
    print("%-5s %-16s %7s %7s %8s %7s %7s %9s %11s %10s %11s" % (
        "round", "scheduling", "misses", "%", "held", "p50 us", "p99 us", "clusters", "per cluster", "period ms",
        "bound m"))
    for r in range(1, a.rounds + 1):
        for prio in (0, a.rt_priority):
            x = fly(a.bin, a.transport, a.duration, a.window, a.domain + r, prio)
            name = "SCHED_FIFO %d" % prio if prio else "normal"
            print("%-5d %-16s %7d %7.3f %8d %7d %7d %9d %11g %10g %11.3e" % (
                r, name, x["misses"], 100.0 * x["misses"] / steps, x["held"], x["p50_us"], x["p99_us"], x["clusters"],
                x["per_cluster"], x["period_ms"], x["bound"]), flush=True)


if __name__ == "__main__":
    main()
