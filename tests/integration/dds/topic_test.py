#!/usr/bin/python3
"""hfc_topic against a running swarm (docs/tools.md).

usage: topic_test.py BIN_DIR DOMAIN

Before the swarm: an unknown topic, a UAV id outside the swarm and bad numbers exit 2 with one clear
message.  Then, with `hfc_launch --config config/paper.yaml` flying (lockstep, shared memory, its own
domain, a private /dev/shm as root):
  - `echo hfc/plant/status --once` prints a decoded PlantStatus (text, and --json);
  - `echo hfc/state/uav1 --count 3` prints three UavStates of UAV 1 in text, in step order;
    `--count 40 --json` prints 40 more, whose step, t, x and v are checked below;
  - `echo hfc/plant/telemetry --count 4 --json` prints telemetry batches (read BEST_EFFORT) of
    consecutive steps with every UAV's truth;
  - `list` shows hfc/state/uav1..6 with 1 writer (the plant) and hfc/command/uav1..6 with 1 writer each;
  - `hz hfc/state/uav3 --duration 4` prints a line a second and a summary whose steps/s (steps advanced
    over the time they took) lies within the range of the per-second steps/s the monitor printed over
    the same seconds (15 % margin), and which saw at least 98 % of the steps it spanned; an `hz`
    stopped by SIGINT prints its summary and exits 130.
The swarm is then stopped by SIGINT (its 60 s are never flown in full) and the values echoed are
checked against what was recorded: for every echoed step on the monitor's 10 ms grid, UAV 1's state
equals, exactly, the row of the monitor's timeseries.csv and the row of hfc_sim's for that step, and
the telemetry's states and applied motor forces equal the monitor's rows too.
"""
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
from harness import check  # noqa: E402

PAPER = harness.PAPER
T_STEP, RECORD_EVERY = 0.001, 0.01  # config/paper.yaml: simulation.t_step, simulation.record_every


def topic(bin_dir, domain, args, timeout=60):
    """Runs hfc_topic to the end (killed, and the test failed, after `timeout` s)."""
    try:
        p = subprocess.run([os.path.join(bin_dir, "hfc_topic")] + args + ["--config", PAPER, "--domain", str(domain)],
                           capture_output=True, text=True, timeout=timeout, errors="replace")
    except subprocess.TimeoutExpired:
        raise harness.Fail("hfc_topic %s: still running after %d s (killed)" % (" ".join(args), timeout))
    return p.returncode, p.stdout, p.stderr


def bad_input(bin_dir, domain):
    def refused(args, needle):
        code, out, err = topic(bin_dir, domain, args, timeout=30)
        check(code == 2, "hfc_topic %s: exit %d, not 2:\n%s%s" % (" ".join(args), code, out, err))
        check(needle in err, "hfc_topic %s: message lacks %r:\n%s" % (" ".join(args), needle, err))
        check("Traceback" not in err and "terminate called" not in err, "hfc_topic %s aborted:\n%s" % (args, err))
        return err
    err = refused(["echo", "hfc/nosuch"], "unknown topic 'hfc/nosuch'")
    for known in ["hfc/state/uav<i>", "hfc/command/uav<i>", "hfc/virtual_error/uav<i>", "hfc/diagnostics/uav<i>",
                  "hfc/plant/telemetry", "hfc/agent/status/uav<i>", "hfc/plant/status", "i = 1..6"]:
        check(known in err, "the unknown-topic message does not list %s:\n%s" % (known, err))
    refused(["hz", "hfc/state/uav7"], "unknown topic 'hfc/state/uav7'")
    refused(["echo", "hfc/state/uav03"], "unknown topic")
    refused(["hz", "hfc/state/uav3", "--window", "0"], "--window")
    refused(["hz", "hfc/state/uav3", "--window", "nan"], "--window")
    refused(["echo", "hfc/plant/status", "--count", "0"], "--count")
    refused(["echo", "hfc/plant/status", "--once", "--count", "2"], "--once")
    refused(["list", "--duration", "-1"], "--duration")
    refused(["echo"], "topic")
    refused([], "subcommand")
    code, out, err = topic(bin_dir, domain, ["list", "--set", "dds.transport=tcp"], timeout=30)
    check(code == 2 and "dds.transport" in err, "a bad --set: exit %d\n%s" % (code, err))
    print("bad input: exit 2 with the message each time")


def plant_status(bin_dir, domain):
    code, out, err = topic(bin_dir, domain, ["echo", "hfc/plant/status", "--once", "--timeout", "40"])
    check(code == 0, "echo hfc/plant/status --once: exit %d\n%s%s" % (code, out, err))
    lines = out.splitlines()
    check(len(lines) == 1, "echo --once printed %d lines:\n%s" % (len(lines), out))
    line = lines[0]
    check(re.match(r"^phase=PLANT_(WAITING|RUNNING) step=\d+ total_steps=60000 realtime=false rate_factor=1 "
                   r"message=\"[^\"]*\" commands=\[.*\] rejected=\[0, 0, 0, 0, 0, 0, 0\]$", line),
          "not a decoded PlantStatus: %s" % line)
    code, out, err = topic(bin_dir, domain, ["echo", "hfc/plant/status", "--once", "--json", "--timeout", "40"])
    check(code == 0, "echo --json: exit %d\n%s" % (code, err))
    j = json.loads(out)
    check(list(j) == ["phase", "step", "total_steps", "realtime", "rate_factor", "message", "commands", "rejected"],
          "PlantStatus JSON keys: %s" % list(j))
    check(j["total_steps"] == 60000 and j["phase"] in ("PLANT_WAITING", "PLANT_RUNNING"), "PlantStatus JSON: %s" % j)
    print("echo hfc/plant/status: %s" % line[:100])


def states(bin_dir, domain):
    code, out, err = topic(bin_dir, domain, ["echo", "hfc/state/uav1", "--count", "3", "--timeout", "60"], timeout=90)
    check(code == 0, "echo hfc/state/uav1 --count 3: exit %d\n%s%s" % (code, out, err))
    lines = out.splitlines()
    check(len(lines) == 3, "--count 3 printed %d lines" % len(lines))
    steps = []
    for l in lines:
        m = re.match(r"^uav_id=1 step=(\d+) t=\S+ s x=\[\S+, \S+, \S+ m; \S+, \S+, \S+ rad\] "
                     r"v=\[\S+, \S+, \S+ m/s; \S+, \S+, \S+ rad/s\] final_step=false command_applied=(true|false) "
                     r"agent_lost=false$", l)
        check(m, "not a decoded UavState of UAV 1: %s" % l)
        steps.append(int(m.group(1)))
    check(steps == sorted(steps), "steps out of order: %s" % steps)
    print("echo hfc/state/uav1: steps %s" % steps)

    code, out, err = topic(bin_dir, domain, ["echo", "hfc/state/uav1", "--count", "40", "--json", "--timeout", "60"],
                           timeout=90)
    check(code == 0, "echo hfc/state/uav1 --count 40 --json: exit %d\n%s%s" % (code, out, err))
    samples = [json.loads(l) for l in out.splitlines()]
    check(len(samples) == 40, "--count 40 printed %d lines" % len(samples))
    for j in samples:
        check(list(j) == ["uav_id", "step", "t", "x", "v", "final_step", "command_applied", "agent_lost"] and
              j["uav_id"] == 1 and len(j["x"]) == 6 and len(j["v"]) == 6, "UavState JSON: %s" % j)
        check(abs(j["t"] - j["step"] * T_STEP) < 1e-9, "step %d at t = %r" % (j["step"], j["t"]))
    js = [j["step"] for j in samples]
    check(js == sorted(js) and js[0] > steps[-1], "JSON steps out of order: %s" % js)
    # A repair may repeat a step, and best effort may drop one: the 40 still span about 40 steps.
    check(js[-1] - js[0] <= 60, "40 samples spread over steps %d..%d" % (js[0], js[-1]))
    print("echo --json hfc/state/uav1: steps %d..%d" % (js[0], js[-1]))
    return samples


def telemetry(bin_dir, domain):
    code, out, err = topic(bin_dir, domain, ["echo", "hfc/plant/telemetry", "--count", "4", "--json", "--timeout", "60"],
                           timeout=90)
    check(code == 0, "echo hfc/plant/telemetry --count 4 --json: exit %d\n%s%s" % (code, out, err))
    batches = [json.loads(l) for l in out.splitlines()]
    check(len(batches) == 4, "--count 4 printed %d lines" % len(batches))
    steps = []
    # step_rate is 0 until the plant has measured its first second (a loaded CI machine echoed those).
    for b in batches:
        check(list(b) == ["steps", "held_commands", "deadline_misses", "step_rate"] and b["steps"],
              "PlantTelemetryBatch JSON keys: %s" % list(b))
        check(b["held_commands"] == 0 and b["deadline_misses"] == 0 and b["step_rate"] >= 0, "lockstep batch: %s" %
              {k: b[k] for k in ("held_commands", "deadline_misses", "step_rate")})
        ks = [t["step"] for t in b["steps"]]
        check(ks == list(range(ks[0], ks[0] + len(ks))), "a batch of steps that are not consecutive: %s" % ks)
        for t in b["steps"]:
            check([u["uav_id"] for u in t["uavs"]] == [1, 2, 3, 4, 5, 6] and
                  all(u["mode"] == "UAV_FLYING" and not u["agent_lost"] for u in t["uavs"]),
                  "step %d: %s" % (t["step"], [(u["uav_id"], u["mode"]) for u in t["uavs"]]))
        steps.append(ks)
    print("echo --json hfc/plant/telemetry: %d batches of %s steps" % (len(batches), [len(k) for k in steps]))
    return [t for b in batches for t in b["steps"]]


def recorded(bin_dir, tmp, states_json, telemetry_steps):
    """The values hfc_topic echoed are those the monitor recorded and hfc_sim computes, exactly."""
    run = os.path.join(tmp, "run")
    header, rows = harness.read_csv(os.path.join(run, "timeseries.csv"))
    col = {name: i for i, name in enumerate(header)}
    every = int(round(RECORD_EVERY / T_STEP))
    last = max([j["step"] for j in states_json] + [t["step"] for t in telemetry_steps])
    sim_dir = os.path.join(tmp, "sim")
    sim = subprocess.run([os.path.join(bin_dir, "hfc_sim"), "--config", PAPER, "--duration", "%.3f" % ((last + 20) * T_STEP),
                          "--out", sim_dir, "--quiet"], capture_output=True, text=True, timeout=120)
    check(sim.returncode == 0, "hfc_sim: exit %d\n%s" % (sim.returncode, sim.stderr))
    sim_header, sim_rows = harness.read_csv(os.path.join(sim_dir, "timeseries.csv"))
    check(sim_header == header, "hfc_sim's and the monitor's timeseries.csv headers differ")

    def row_of(table, step, what):
        i = step // every
        check(i < len(table), "%s: no row for step %d (%d rows)" % (what, step, len(table)))
        check(abs(table[i][0] - step * T_STEP) < 1e-9, "%s: row %d is t = %r, not step %d" % (what, i, table[i][0], step))
        return table[i]

    def state_columns(uav):
        p = "uav%d_" % uav
        return ([p + c for c in ("x", "y", "z", "roll", "pitch", "yaw")],
                [p + c for c in ("vx", "vy", "vz", "roll_rate", "pitch_rate", "yaw_rate")])

    compared = 0
    xs, vs = state_columns(1)
    for j in states_json:
        if j["step"] % every:
            continue
        for table, what in ((rows, "the monitor's timeseries.csv"), (sim_rows, "hfc_sim's timeseries.csv")):
            r = row_of(table, j["step"], what)
            want_x, want_v = [r[col[c]] for c in xs], [r[col[c]] for c in vs]
            check(j["x"] == want_x and j["v"] == want_v, "step %d, UAV 1: hfc_topic echoed x %s v %s; %s has x %s v %s" % (
                j["step"], j["x"], j["v"], what, want_x, want_v))
        compared += 1
    check(compared >= 3, "only %d echoed states fell on the 10 ms grid" % compared)
    compared_t = 0
    for t in telemetry_steps:
        if t["step"] % every:
            continue
        r = row_of(rows, t["step"], "the monitor's timeseries.csv")
        for u in t["uavs"]:
            xs_u, vs_u = state_columns(u["uav_id"])
            forces = [r[col["uav%d_f%d" % (u["uav_id"], m)]] for m in range(1, 5)]
            check(u["x"] == [r[col[c]] for c in xs_u] and u["v"] == [r[col[c]] for c in vs_u] and
                  u["applied_motor_forces"] == forces,
                  "step %d, UAV %d: telemetry x %s v %s forces %s; the monitor's row %s" % (
                      t["step"], u["uav_id"], u["x"], u["v"], u["applied_motor_forces"],
                      [r[col[c]] for c in xs_u + vs_u] + forces))
        compared_t += 1
    check(compared_t >= 1, "no echoed telemetry step fell on the 10 ms grid: %s" % [t["step"] for t in telemetry_steps])
    print("recorded: %d echoed states of UAV 1 equal the monitor's and hfc_sim's rows exactly; %d telemetry steps "
          "(6 UAVs' states and motor forces) equal the monitor's rows" % (compared, compared_t))


def listing(bin_dir, domain):
    code, out, err = topic(bin_dir, domain, ["list", "--duration", "2"])
    check(code == 0, "list: exit %d\n%s%s" % (code, out, err))
    rows = {}
    for l in out.splitlines()[1:]:
        m = re.match(r"^(\S+)\s+(\S+)\s+(\d+)\s+(\d+)\s+(\S+)$", l)
        if m:
            rows[m.group(1)] = (m.group(2), int(m.group(3)), int(m.group(4)), m.group(5))
    for i in range(1, 7):
        name = "hfc/state/uav%d" % i
        check(name in rows, "list does not show %s:\n%s" % (name, out))
        type_, writers, readers, who = rows[name]
        check(type_ == "hfc::msg::UavState" and writers == 1 and readers >= 1 and "plant" in who.split(","),
              "%s: %s (want UavState, 1 writer: plant, at least its agent reading):\n%s" % (name, rows[name], out))
        type_, writers, readers, who = rows["hfc/command/uav%d" % i]
        check(type_ == "hfc::msg::MotorCommand" and writers == 1 and readers == 1 and "agent-%d" % i in who,
              "hfc/command/uav%d: %s" % (i, rows["hfc/command/uav%d" % i]))
        # Each agent's diagnostics and status have a topic of their own, with that agent as the only writer.
        for name, type_want in (("hfc/diagnostics/uav%d" % i, "hfc::msg::AgentDiagnosticsBatch"),
                                ("hfc/agent/status/uav%d" % i, "hfc::msg::AgentStatus")):
            check(name in rows and rows[name][0] == type_want and rows[name][1] == 1 and
                  "agent-%d" % i in rows[name][3].split(",") and "monitor" in rows[name][3].split(","),
                  "%s: %s (want %s, 1 writer: agent-%d, the monitor reading):\n%s" % (name, rows.get(name), type_want,
                                                                                   i, out))
    check(rows.get("hfc/plant/status", ("",))[0] == "hfc::msg::PlantStatus", "no hfc/plant/status:\n%s" % out)
    check(re.search(r"^\d+ topics, \d+ other participants on domain %d \(shm\)" % domain, out, re.M),
          "no footer:\n%s" % out)
    print("list: %d topics; hfc/state/uav1..6 with 1 writer each" % len(rows))


def rates(bin_dir, domain, procs, tmp, launch_log):
    # An hz that the user stops with Ctrl-C, beside the measured one.
    stopped = procs.start("hz_sigint", [os.path.join(bin_dir, "hfc_topic"), "hz", "hfc/state/uav3", "--config", PAPER,
                                        "--domain", str(domain)], tmp)
    offset = os.path.getsize(launch_log)
    code, out, err = topic(bin_dir, domain, ["hz", "hfc/state/uav3", "--duration", "4", "--window", "2"])
    time.sleep(1.2)  # the monitor's next line covers the last second hz measured
    monitor = open(launch_log, errors="replace").read()[offset:]
    check(code == 0, "hz --duration 4: exit %d\n%s%s" % (code, out, err))
    lines = out.splitlines()
    periodic = [l for l in lines if l.startswith("hfc/state/uav3: rate")]
    check(len(periodic) >= 2, "hz printed %d once-a-second lines:\n%s" % (len(periodic), out))
    for l in periodic:
        m = re.search(r"max gap ([0-9.]+) ms, min gap ([0-9.]+) ms, newest ([0-9.]+) ms ago", l)
        check(m and 0 < float(m.group(1)) < 1000 and float(m.group(2)) <= float(m.group(1)) and float(m.group(3)) < 1000,
              "hz line: %s" % l)
    summary = [l for l in lines if l.startswith("summary: hfc/state/uav3:")]
    check(len(summary) == 1, "no summary line:\n%s" % out)
    m = re.search(r"(\d+) samples in ([0-9.]+) s, rate ([0-9.]+) /s, max gap ([0-9.]+) ms, (\d+) repeated, "
                  r"steps (\d+)\.\.(\d+) at ([0-9.]+) steps/s$", summary[0])
    check(m, "summary: %s" % summary[0])
    samples, repeats, first, last = int(m.group(1)), int(m.group(5)), int(m.group(6)), int(m.group(7))
    step_rate = float(m.group(8))
    # Every step spanned was seen (shared memory loses nothing here), the rest were repairs.
    distinct = samples - repeats
    check(last > first and 0.98 * (last - first + 1) <= distinct <= last - first + 1,
          "hz saw %d distinct steps of %d..%d" % (distinct, first, last))
    # The monitor prints the swarm's steps/s over the last second, once a second, and its lines from before hz
    # started to after it ended cover every second hz measured.  hz's rate is the mean over those seconds, so it
    # lies between the smallest and the largest the monitor printed (the swarm's rate varies second by second
    # on a loaded machine: 99 to 392 steps/s in one run), with a margin for the edges of the windows.
    plant = [float(x) for x in re.findall(r"\[monitor\] t +[0-9.]+ / \d+ s \| +([0-9.]+) steps/s", monitor)]
    plant = [x for x in plant if x > 0]
    check(len(plant) >= 3, "the monitor printed %d steps/s lines while hz ran:\n%s" % (len(plant), monitor[-2000:]))
    check(0.85 * min(plant) <= step_rate <= 1.15 * max(plant),
          "hz %.1f steps/s, outside the monitor's %s" % (step_rate, plant))
    print("hz: %.1f steps/s, the monitor printed %s (mean %.1f); %d of the %d steps seen; %s" % (
        step_rate, plant, statistics.mean(plant), distinct, last - first + 1, summary[0]))
    stopped.send_signal(signal.SIGINT)
    try:
        code = stopped.wait(20)
    except subprocess.TimeoutExpired:
        raise harness.Fail("hz did not end within 20 s of SIGINT")
    text = open(stopped.hfc_log, errors="replace").read()
    check(code == 130 and "summary: hfc/state/uav3:" in text, "hz stopped by SIGINT: exit %s\n%s" % (code, text[-1000:]))


def main(bin_dir, domain):
    domain = int(domain)
    bad_input(bin_dir, domain)
    with tempfile.TemporaryDirectory() as tmp, harness.Procs() as procs:
        launch = procs.start("launch", [os.path.join(bin_dir, "hfc_launch"), "--config", PAPER, "--duration", "60",
                                        "--domain", str(domain), "--out", os.path.join(tmp, "run")], tmp)
        plant_status(bin_dir, domain)
        states_json = states(bin_dir, domain)
        telemetry_steps = telemetry(bin_dir, domain)
        listing(bin_dir, domain)
        rates(bin_dir, domain, procs, tmp, launch.hfc_log)
        check(launch.poll() is None, "the swarm ended before the checks did:\n%s" % harness.tail(launch.hfc_log))
        launch.send_signal(signal.SIGINT)
        try:
            code = launch.wait(60)
        except subprocess.TimeoutExpired:
            raise harness.Fail("hfc_launch did not end within 60 s of SIGINT:\n%s" % harness.tail(launch.hfc_log))
        check(code == 130, "hfc_launch after SIGINT: exit %d\n%s" % (code, harness.tail(launch.hfc_log)))
        recorded(bin_dir, tmp, states_json, telemetry_steps)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    harness.private_shm()
    t0 = time.time()
    sys.exit(harness.run_test(main, sys.argv[1], sys.argv[2]))
