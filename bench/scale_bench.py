#!/usr/bin/python3
"""Scale benchmark (issue 12): prints figures, asserts nothing.

usage: bench/scale_bench.py [--uavs 6,12,25,50,100] [--containers 1,5,25,all] [--duration S] [--t-step S]
                            [--transport shm|udp] [--layouts per-uav,batched] [--set KEY=VALUE ...] [--bin build/bin]
                            [--domain D]

For each N it generates the bidirectional-ring circle (hfc_scenario -n N --graph bidirectional-ring, 3 m
apart, at the paper's 0.24 m/s), flies it in-process (hfc_sim) and over DDS with the monitor recording every
step (hfc_launch --agents-per-process K, for each K of --containers that is <= N; "all" is K = N, one agent
process), in each layout of --layouts (per-uav: a state and a command topic per UAV; batched:
dds.batched_lockstep, one state sample per step and one command sample per agent process and round), and
prints per run:
  steps/s and the real-time factor at --t-step (1x real time is 1 / t_step steps/s),
  ready: from the plant's participant to "all N agents ready" (discovery, from the plant's log),
  equal: whether the monitor's timeseries.csv is byte-identical to hfc_sim's,
  the plant's round trip p50/p99.
One run per cell, in one invocation: compare rows of the same run only (2 noisy cores).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")


def generate(bin_dir, n, path):
    subprocess.run([os.path.join(bin_dir, "hfc_scenario"), "-n", str(n), "--graph", "bidirectional-ring", "--base", PAPER,
                    "--out", path, "--overwrite"], check=True, capture_output=True, text=True)


def sim(bin_dir, config, duration, t_step, out):
    t0 = time.monotonic()
    subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", config, "--duration", str(duration), "--t-step",
                    str(t_step), "--out", out, "--overwrite", "--quiet"], check=True, capture_output=True, text=True)
    wall = time.monotonic() - t0
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"steps_per_s": s["steps_flown"] / s["wall_time_s"], "wall_s": wall}


def dds(bin_dir, config, duration, t_step, transport, domain, k, sim_csv, timeout, batched=False, sets=()):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        stats, out = os.path.join(tmp, "stats.json"), os.path.join(tmp, "run")
        procs.start("launch", [os.path.join(bin_dir, "hfc_launch"), "--config", config, "--domain", str(domain),
                               "--transport", transport, "--duration", str(duration), "--set",
                               "simulation.t_step=%g" % t_step, "--stats", stats, "--out", out, "--quiet",
                               "--agents-per-process", str(k)] +
                    (["--set", "dds.batched_lockstep=true"] if batched else []) +
                    sum([["--set", kv] for kv in sets], []), tmp)
        try:
            codes = procs.wait_all(timeout)
        except harness.Fail as e:
            return {"error": "still running after %.0f s" % timeout, "detail": str(e)[-400:]}
        log = open(os.path.join(tmp, "launch.log")).read()
        if codes["launch"] != 0:
            return {"error": "exit %d" % codes["launch"], "detail": harness.tail(os.path.join(tmp, "launch.log"), 6)}
        r = json.load(open(stats))
        m = re.search(r"all \d+ agents ready ([0-9.]+) s after", log)
        r["ready_s"] = float(m.group(1)) if m else float("nan")
        with open(os.path.join(out, "timeseries.csv"), "rb") as a, open(sim_csv, "rb") as b:
            r["equal"] = a.read() == b.read()
        return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--uavs", default="6,12,25,50,100")
    ap.add_argument("--containers", default="1,5,25,all", help="agents per process; all: one agent process")
    ap.add_argument("--duration", type=float, default=5.0, help="simulated seconds per run")
    ap.add_argument("--t-step", type=float, default=0.001, help="control step [s] (the 100-UAV circle settles at "
                    "1 ms and 2 ms, not at 5 ms: tests/integration/scenario_gen_test.py)")
    ap.add_argument("--transport", default="shm", choices=["shm", "udp"])
    ap.add_argument("--layouts", default="per-uav", help="comma-separated: per-uav, batched")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario key for every DDS run (hfc_launch --set), e.g. dds.ready_timeout=120")
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=173)
    ap.add_argument("--timeout", type=float, default=600.0, help="per DDS run [s]")
    a = ap.parse_args()
    harness.private_shm("8g")  # a participant maps a 16 MiB SHM segment: 100 processes of one agent need 1.7 GiB
    print("scale benchmark: generated bidirectional-ring circles, t_step %g s (1x real time = %.0f steps/s), %g s "
          "simulated per run, %s, monitor recording every step, %d cores, one run per row" %
          (a.t_step, 1.0 / a.t_step, a.duration, a.transport, os.cpu_count()))
    print("%5s %-31s %9s %7s %8s %6s %8s %8s" % ("N", "runner", "steps/s", "x real", "ready s", "equal", "p50 us",
                                                 "p99 us"))
    with tempfile.TemporaryDirectory() as tmp:
        for n in [int(x) for x in a.uavs.split(",")]:
            config = os.path.join(tmp, "n%d.yaml" % n)
            generate(a.bin, n, config)
            s = sim(a.bin, config, a.duration, a.t_step, os.path.join(tmp, "sim%d" % n))
            print("%5d %-31s %9.0f %7.2f %8s %6s %8s %8s" % (n, "hfc_sim (in-process)", s["steps_per_s"],
                                                              s["steps_per_s"] * a.t_step, "-", "-", "-", "-"),
                  flush=True)
            ks = []
            for k in a.containers.split(","):
                k = n if k.strip() == "all" else int(k)
                if k <= n and k not in ks:
                    ks.append(k)
            for k, layout in [(k, l) for k in ks for l in a.layouts.split(",")]:
                name = "1 process per UAV" if k == 1 else ("1 agent process" if k == n else "%d per process" % k)
                if layout == "batched":
                    name += ", batched"
                r = dds(a.bin, config, a.duration, a.t_step, a.transport, a.domain, k,
                        os.path.join(tmp, "sim%d" % n, "timeseries.csv"), a.timeout, layout == "batched", a.set)
                if "error" in r:
                    print("%5d %-31s failed: %s: %s" % (n, name, r["error"], r["detail"].strip().splitlines()[-1]
                                                         if r["detail"].strip() else ""), flush=True)
                    continue
                print("%5d %-31s %9.0f %7.2f %8.2f %6s %8.0f %8.0f" % (n, name, r["steps_per_s"],
                                                                       r["steps_per_s"] * a.t_step, r["ready_s"],
                                                                       "yes" if r["equal"] else "NO", r["p50_us"],
                                                                       r["p99_us"]), flush=True)


if __name__ == "__main__":
    main()
