#!/usr/bin/python3
"""hfc_sweep on a small grid, and every bad grid it must refuse (docs/tools.md).

usage: sweep_test.py BIN_DIR SOURCE_DIR

  - a 3 x 2 grid (virtual_agent.tau_u x faults.seed, on config/faults/loss20.yaml, 3 s, bounds over the
    last 1 s) on 2 jobs: 6 runs, exactly 2 at once at the peak (timed through a --sim wrapper); sweep.csv
    has one row per run whose every value equals that run's own summary.json (read here independently),
    the grid values in their columns; each run's config and fault counts carry its grid values; the
    seeds drop different errors, and the formation error bound falls as tau_u grows;
  - the plot: a valid PNG (signature, IHDR, CRC of every chunk, IEND) whose axis labels, as drawn
    (the figure's own axes, and the labels the PNG carries), are the parameter and the metric, with a
    log y axis, one line per seed, and the CSV's values as its points;
  - a sweep already in --out is refused without --overwrite and replaced with it;
  - bad grids, plots and numbers: exit 2, one line `hfc_sweep: ...` naming the option, no traceback, and
    no run started.
"""
import csv
import importlib.machinery
import importlib.util
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

BIN, SRC = sys.argv[1], os.path.abspath(sys.argv[2])
PAPER = os.path.join(SRC, "config", "paper.yaml")
SWEEP = os.path.join(BIN, "hfc_sweep")


class Fail(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Fail(message)


def sweep(args, timeout=150):
    """Runs hfc_sweep to the end.  Past `timeout` it gets SIGTERM, which it forwards to its hfc_sim runs (each in
    a session of its own) before it exits, then SIGKILL if it is still there 15 s later; the test fails."""
    p = subprocess.Popen([SWEEP] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, errors="replace")
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGTERM)
        try:
            p.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
        raise Fail("hfc_sweep %s: still running after %d s (stopped)" % (" ".join(args), timeout))
    return p.returncode, out, err


def png_chunks(path):
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", "%s: not a PNG signature" % path)
    chunks, i = [], 8
    while i < len(data):
        check(i + 8 <= len(data), "%s: truncated chunk header at %d" % (path, i))
        length, kind = struct.unpack(">I4s", data[i:i + 8])
        body = data[i + 8:i + 8 + length]
        crc = struct.unpack(">I", data[i + 8 + length:i + 12 + length])[0]
        check(zlib.crc32(kind + body) & 0xffffffff == crc, "%s: bad CRC in chunk %s" % (path, kind))
        chunks.append((kind, body))
        i += 12 + length
    check(chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND", "%s: IHDR ... IEND missing" % path)
    return chunks


def text_chunks(chunks):
    out = {}
    for kind, body in chunks:
        if kind == b"tEXt":
            k, _, v = body.partition(b"\0")
            out[k.decode("latin-1")] = v.decode("latin-1")
        elif kind == b"iTXt":
            k, _, rest = body.partition(b"\0")
            parts = rest[2:].split(b"\0", 2)
            out[k.decode("latin-1")] = parts[2].decode("utf-8") if len(parts) == 3 else ""
    return out


def expected_cell(v):
    """What sweep.csv must hold for a summary.json value."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (dict, list)):
        return json.dumps(v, separators=(",", ":"))
    return v


def same(cell, value):
    want = expected_cell(value)
    if isinstance(want, float):
        return float(cell) == want  # the CSV holds repr(): the same double
    if isinstance(want, int):
        return cell == str(want)
    return cell == want


LOSS20 = os.path.join(SRC, "config", "faults", "loss20.yaml")
TAU_U = ["0.05", "0.1", "0.19"]  # the virtual agent's acceleration limit (Eq 18), tau_u + psi_u <= U_M
SEEDS = ["1", "2"]               # faults.seed: which virtual errors the 20 % loss drops


def timing_wrapper(tmp):
    """A --sim that logs when each hfc_sim run starts and ends (not the --print-config checks before them),
    to count the runs flying at once."""
    log = os.path.join(tmp, "sim_times.log")
    path = os.path.join(tmp, "timed_sim")
    with open(path, "w") as f:
        f.write("#!/bin/sh\n"
                "case \" $* \" in *\" --print-config \"*) exec %s \"$@\" ;; esac\n"
                "echo \"start $(date +%%s.%%N) $$\" >> %s\n"
                "%s \"$@\"\ncode=$?\n"
                "echo \"end $(date +%%s.%%N) $$\" >> %s\n"
                "exit $code\n" % (os.path.join(BIN, "hfc_sim"), log, os.path.join(BIN, "hfc_sim"), log))
    os.chmod(path, 0o755)
    return path, log


def most_at_once(log):
    events = []
    for line in open(log):
        kind, t, _ = line.split()
        events.append((float(t), 1 if kind == "start" else -1))
    now = peak = 0
    for _, d in sorted(events, key=lambda e: (e[0], e[1])):
        now += d
        peak = max(peak, now)
    return peak, sum(1 for _, d in events if d > 0)


def grid_run(tmp):
    # A 3 x 2 grid on the 20 %-loss scenario, 3 s each, bounds over the last 1 s (so that they judge where
    # the formation is after 2-3 s of flight, not its initial error), 2 at a time.
    out = os.path.join(tmp, "sweep")
    sim, times = timing_wrapper(tmp)
    args = ["--config", LOSS20, "--grid", "virtual_agent.tau_u=" + ",".join(TAU_U), "--grid", "faults.seed=" + ",".join(SEEDS),
            "--set", "simulation.bound_window=1", "--duration", "3", "--jobs", "2", "--out", out, "--sim", sim,
            "--plot", "bounds.formation_error:virtual_agent.tau_u", "--plot", "max_roll_deg:faults.seed"]
    t0 = time.time()
    code, stdout, stderr = sweep(args)
    wall = time.time() - t0
    check(code == 0, "hfc_sweep exit %d:\n%s%s" % (code, stdout, stderr))
    rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
    n = len(TAU_U) * len(SEEDS)
    check(len(rows) == n, "sweep.csv has %d rows, not %d" % (len(rows), n))
    points = [(r["virtual_agent.tau_u"], r["faults.seed"]) for r in rows]
    check(points == [(t, k) for t in TAU_U for k in SEEDS], "grid points in the CSV: %s" % points)
    # In parallel: 2 runs flew at once at some point, never more.
    peak, started = most_at_once(times)
    check(started == n and peak == 2, "%d runs started, at most %d at once (want %d, 2)" % (started, peak, n))

    summaries = {}
    for r in rows:
        run_dir = os.path.join(out, r["run_dir"])
        s = json.load(open(os.path.join(run_dir, "summary.json")))
        summaries[(r["virtual_agent.tau_u"], r["faults.seed"])] = s
        check(r["status"] == "ok" and r["exit_code"] == "0", "%s: status %s exit %s" % (r["run"], r["status"], r["exit_code"]))
        check(s["steps"] == 3000 and s["completed"] is True and s["bound_window_s"] == 1,
              "%s: steps %s completed %s window %s" % (r["run"], s["steps"], s["completed"], s["bound_window_s"]))
        # Every value of the row is the run's own summary.json value, read here independently.
        for key in ["completed", "stop_reason", "diverged", "divergence", "steps", "wall_time_s", "max_roll_deg",
                    "max_pitch_deg"]:
            check(same(r[key], s.get(key)), "%s: %s is %r in the CSV, %r in summary.json" % (r["run"], key, r[key], s.get(key)))
        check(set(k[len("bounds."):] for k in r if k.startswith("bounds.")) == set(s["bounds"]),
              "%s: the CSV's bounds %s, summary.json's %s" % (r["run"], sorted(k for k in r if k.startswith("bounds.")),
                                                             sorted(s["bounds"])))
        for b, v in s["bounds"].items():
            check(same(r["bounds." + b], v), "%s: bounds.%s is %r in the CSV, %r in summary.json" % (r["run"], b, r["bounds." + b], v))
        for k in ["0.1", "0.01"]:
            check(same(r["settle_time_s." + k], s["settle_time_s"][k]), "%s: settle_time_s.%s" % (r["run"], k))
        # The run was given its grid values: its resolved config and its fault counts say so.
        cfg = open(os.path.join(run_dir, "config.yaml")).read()
        check("tau_u: %s," % r["virtual_agent.tau_u"] in cfg and "duration: 3" in cfg,
              "%s: config.yaml lacks its grid values" % r["run"])
        check(s["faults"]["seed"] == int(r["faults.seed"]), "%s: faults.seed %s" % (r["run"], s["faults"]["seed"]))
    # The seed changes which errors are dropped; tau_u changes the flight: a slower virtual agent is
    # further from its formation after 3 s (the same seed, so the same drops).
    for t in TAU_U:
        a, b = summaries[(t, "1")]["faults"]["edges"], summaries[(t, "2")]["faults"]["edges"]
        check(a != b, "tau_u %s: seeds 1 and 2 dropped the same errors: %s" % (t, a))
    fe = {p: float(r["bounds.formation_error"]) for p, r in zip(points, rows)}
    for k in SEEDS:
        ys = [fe[(t, k)] for t in TAU_U]
        check(ys[0] > ys[1] > ys[2], "seed %s: the formation error bound does not fall as tau_u grows: %s" % (k, ys))

    png = os.path.join(out, "bounds.formation_error_vs_virtual_agent.tau_u.png")
    chunks = png_chunks(png)
    width, height = struct.unpack(">II", chunks[0][1][:8])
    check(width >= 400 and height >= 300, "PNG is %dx%d" % (width, height))
    meta = text_chunks(chunks)
    check(meta.get("XLabel") == "virtual_agent.tau_u" and meta.get("YLabel") == "bounds.formation_error [m]",
          "the PNG's axis labels: %s" % meta)
    check("loss20.yaml, --duration 3, --set simulation.bound_window=1" in meta.get("Title", ""),
          "the title does not name the fixed settings: %s" % meta.get("Title"))
    check(os.path.isfile(os.path.join(out, "max_roll_deg_vs_faults.seed.png")), "the second plot is missing")

    # The same drawing, inspected as objects: labels, linear scale (the values span less than a decade),
    # one line per seed, the CSV's values.
    loader = importlib.machinery.SourceFileLoader("hfc_sweep", SWEEP)
    spec = importlib.util.spec_from_loader("hfc_sweep", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    fig = mod.plot(rows, "bounds.formation_error", "virtual_agent.tau_u", ["virtual_agent.tau_u", "faults.seed"],
                   os.path.join(tmp, "again.png"))
    ax = fig.axes[0]
    check(ax.get_xlabel() == "virtual_agent.tau_u" and ax.get_ylabel() == "bounds.formation_error [m]",
          "axes: %r, %r" % (ax.get_xlabel(), ax.get_ylabel()))
    check(ax.get_yscale() == "linear", "y scale %s" % ax.get_yscale())
    lines = ax.get_lines()
    check(sorted(l.get_label() for l in lines) == ["faults.seed=%s" % k for k in SEEDS],
          "lines: %s" % [l.get_label() for l in lines])
    for l in lines:
        k = l.get_label().split("=")[1]
        check(list(l.get_xdata()) == [float(t) for t in TAU_U], "x data %s" % list(l.get_xdata()))
        check(list(l.get_ydata()) == [fe[(t, k)] for t in TAU_U], "seed %s: y data %s" % (k, list(l.get_ydata())))
    # Values over decades: a log axis, and a value <= 0 (a bound of exactly 0) left out and counted.
    # The last run diverged: its point is crossed out.
    synthetic = [{"p": p, "q": "a", "m": m, "status": st} for p, m, st in
                 [("1", "1e-5", "ok"), ("2", "1e-3", "ok"), ("3", "0", "ok"), ("4", "1e80", "diverged")]]
    fig = mod.plot(synthetic, "m", "p", ["p", "q"], os.path.join(tmp, "log.png"))
    ax = fig.axes[0]
    check(ax.get_yscale() == "log" and "1 value missing or <= 0" in ax.get_title(),
          "decades: y scale %s, title %r" % (ax.get_yscale(), ax.get_title()))
    check(list(ax.get_lines()[0].get_xdata()) == [1.0, 2.0, 4.0], "decades: x %s" % ax.get_lines()[0].get_xdata())
    crossed = [c for c in ax.collections if c.get_label().startswith("diverged")]
    check(len(crossed) == 1 and crossed[0].get_offsets().tolist() == [[4.0, 1e80]],
          "the diverged run is not crossed out: %s" % [(c.get_label(), c.get_offsets().tolist()) for c in ax.collections])
    fig = mod.plot(rows, "bounds.formation_error", "virtual_agent.tau_u", ["virtual_agent.tau_u", "faults.seed"],
                   os.path.join(tmp, "again.png"))
    check(not fig.axes[0].collections, "runs that did not diverge crossed out")
    print("grid: %d runs in %.1f s (2 at once); sweep.csv equals every summary.json; formation error bound %s; "
          "plot %dx%d with its labels" % (n, wall, " ".join("%.4g" % fe[(t, "1")] for t in TAU_U), width, height))

    # A sweep already there: refused, then replaced with --overwrite.
    code, _, stderr = sweep(args)
    check(code == 2 and "--overwrite" in stderr and stderr.count("\n") == 1, "an existing sweep: exit %d\n%s" % (code, stderr))
    small = ["--config", PAPER, "--grid", "observer.eta1=20", "--duration", "0.5", "--out", out, "--overwrite", "--quiet"]
    code, stdout, stderr = sweep(small)
    check(code == 0, "--overwrite: exit %d\n%s" % (code, stderr))
    rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
    check(len(rows) == 1 and len(os.listdir(os.path.join(out, "runs"))) == 2,
          "after --overwrite: %d rows, runs/ %s" % (len(rows), os.listdir(os.path.join(out, "runs"))))
    check(not any(n.endswith(".png") for n in os.listdir(out)), "old plots left: %s" % os.listdir(out))


def refusals(tmp):
    out = os.path.join(tmp, "refused")
    base = ["--config", PAPER, "--duration", "1", "--out", out]
    cases = [
        (["--grid", "observer.eta1"], "--grid observer.eta1: expected KEY=V1,V2"),
        (["--grid", "=1,2"], "the key is empty"),
        (["--grid", "observer.eta1="], "no values"),
        (["--grid", "observer.eta1=10,,20"], "an empty value"),
        (["--grid", "observer.eta1=10,20,"], "an empty value"),
        (["--grid", "observer.eta1=10,10"], "given twice"),
        (["--grid", "observer.eta1=10", "--grid", "observer.eta1=20"], "two --grid options"),
        (["--grid", "observer eta1=1"], "not a key path"),
        (["--grid", "uavs[0].initial_position=[1, 2"], "unclosed"),
        (["--grid", "observer.eta1=abc"], "--grid observer.eta1=abc"),
        (["--grid", "observer.nosuch=1,2"], "observer.nosuch"),
        (["--grid", "observer.eta1=-5"], "--grid observer.eta1=-5"),
        (["--grid", "observer.eta1=10", "--set", "observer.eta1=3"], "also a --grid key"),
        (["--grid", "observer.eta1=10", "--set", "nothing"], "--set nothing"),
        (["--grid", "observer.eta1=10", "--plot", "bounds.formation_error"], "METRIC:PARAM"),
        (["--grid", "observer.eta1=10", "--plot", "bounds.formation_error:observer.eta2"], "not a --grid key"),
        (["--grid", "observer.eta1=10", "--plot", "speed:observer.eta1"], "unknown metric speed"),
        (["--grid", "observer.eta1=10", "--jobs", "0"], "--jobs 0"),
        (["--grid", "observer.eta1=10", "--jobs", "two"], "--jobs two"),
        (["--grid", "observer.eta1=10", "--duration", "nan"], "--duration nan"),
        (["--grid", "observer.eta1=10", "--duration", "-3"], "--duration -3"),
        (["--grid", "observer.eta1=10", "--variant", "pid"], "--variant"),
        (["--grid", "observer.eta1=10", "--frobnicate"], "unrecognized arguments: --frobnicate"),
        ([], "no --grid"),
    ]
    for extra, needle in cases:
        args = base + extra
        if "--duration" in extra:
            args = ["--config", PAPER, "--out", out] + extra
        code, stdout, stderr = sweep(args, timeout=60)
        what = "hfc_sweep %s" % " ".join(extra)
        check(code == 2, "%s: exit %d, not 2:\n%s%s" % (what, code, stdout, stderr))
        check(stderr.startswith("hfc_sweep: ") and stderr.count("\n") == 1, "%s: not one line:\n%s" % (what, stderr))
        check(needle in stderr, "%s: %r not in: %s" % (what, needle, stderr))
        check("Traceback" not in stderr, "%s: traceback" % what)
        check(not os.path.exists(os.path.join(out, "runs")), "%s: started runs before refusing" % what)
    code, _, stderr = sweep(["--config", os.path.join(tmp, "missing.yaml"), "--grid", "observer.eta1=1", "--out", out])
    check(code == 2 and "missing.yaml" in stderr, "a missing config: exit %d %s" % (code, stderr))
    print("refusals: %d bad inputs, each exit 2 with one line" % (len(cases) + 1))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        refusals(tmp)
        grid_run(tmp)


if __name__ == "__main__":
    t0 = time.time()
    try:
        main()
    except Fail as e:
        print("FAIL: %s" % e)
        sys.exit(1)
    print("PASS (%.1f s)" % (time.time() - t0))
