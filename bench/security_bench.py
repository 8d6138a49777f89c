#!/usr/bin/python3
"""DDS Security benchmark: prints figures, asserts nothing.  Run: bench/security_bench.py [--duration S] [--rounds R]

For the paper scenario (6 UAVs, one process per UAV, the monitor recording every step, UDP loopback: DDS
Security is refused over shared memory) it measures, interleaved in one run:
  off        no security
  signed     hfc_credentials --protection sign: every hfc topic's submessages signed (GMAC)
  encrypted  hfc_credentials --protection encrypt: encrypted as well (AES-GCM)
and prints steps/s, the round trip p50/p99, the ratio to `off`, and the discovery time: from the launcher
starting the processes to the plant's first step (authentication and matching of all 8 participants).
"""
import argparse
import datetime
import os
import re
import statistics
import subprocess
import sys
import tempfile
import json

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration", "dds"))
import harness  # noqa: E402  (process ownership and /dev/shm hygiene)

PAPER = os.path.join(SOURCE, "config", "paper.yaml")
STAMP = re.compile(r"\[(\d\d:\d\d:\d\d\.\d\d\d)\]")


def seconds(line):
    t = datetime.datetime.strptime(STAMP.search(line).group(1), "%H:%M:%S.%f")
    return t.hour * 3600 + t.minute * 60 + t.second + t.microsecond * 1e-6


def flight(bin_dir, duration, domain, cred):
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        stats = os.path.join(tmp, "stats.json")
        args = [os.path.join(bin_dir, "hfc_launch"), "--config", PAPER, "--domain", str(domain), "--transport", "udp",
                "--duration", str(duration), "--stats", stats, "--out", os.path.join(tmp, "run"), "--quiet"]
        if cred:
            args += ["--set", "dds.security=" + cred]
        procs.start("launch", args, tmp)
        codes = procs.wait_all(900)
        log = open(os.path.join(tmp, "launch.log")).read().splitlines()
        if codes["launch"] != 0:
            raise RuntimeError("flight failed (%s):\n%s" % (cred, "\n".join(log[-20:])))
        started = next(seconds(l) for l in log if "started 8 process(es)" in l)
        running = next(seconds(l) for l in log if l.startswith("[plant") and "] transport hfc_udp" in l)
        r = json.load(open(stats))
        r["discovery_s"] = running - started
        return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per flight")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds; the median of each mode is printed")
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build", "bin"))
    ap.add_argument("--domain", type=int, default=170)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as keys:
        modes = {"off": None}
        for protection in ("sign", "encrypt"):
            d = os.path.join(keys, protection)
            subprocess.run([os.path.join(a.bin, "hfc_credentials"), "--config", PAPER, "--out", d, "--protection",
                            protection], check=True, capture_output=True)
            modes["signed" if protection == "sign" else "encrypted"] = d
        results = {m: [] for m in modes}
        for r in range(a.rounds):
            for m, cred in modes.items():
                results[m].append(flight(a.bin, a.duration, a.domain, cred))
                print("round %d %-9s %6.0f steps/s, discovery %.2f s" % (r + 1, m, results[m][-1]["steps_per_s"],
                                                                    results[m][-1]["discovery_s"]), file=sys.stderr)
    print("DDS Security: paper scenario, 6 UAVs, UDP loopback, monitor recording, %g s flights, median of %d "
          "interleaved rounds" % (a.duration, a.rounds))
    print("%-10s %8s %7s %7s %8s %10s" % ("mode", "steps/s", "p50 us", "p99 us", "vs off", "discovery"))
    off = statistics.median(x["steps_per_s"] for x in results["off"])
    for m, rs in results.items():
        rate = statistics.median(x["steps_per_s"] for x in rs)
        print("%-10s %8.0f %7.0f %7.0f %8.2f %8.2f s" % (m, rate, statistics.median(x["p50_us"] for x in rs),
                                                        statistics.median(x["p99_us"] for x in rs), rate / off,
                                                        statistics.median(x["discovery_s"] for x in rs)))


if __name__ == "__main__":
    main()
