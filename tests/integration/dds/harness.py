"""Process harness for the DDS integration tests (stdlib only; run with /usr/bin/python3).

- Every process a test starts is tracked by PID and ended by PID (SIGTERM, then SIGKILL) in teardown,
  even when the test fails.
- As root, the test re-executes itself in a private mount namespace with a fresh tmpfs on /dev/shm,
  so Fast DDS segments can never outlive the test or touch anyone else's.  Without root it falls back
  to removing only the segments that appeared during the test and that no process maps.
"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PAPER = os.path.join(SOURCE, "config", "paper.yaml")
# Flights past 120 s: the paper's identity NN activation leaves its bounds from about 130 s (its altitude
# limit, docs/deviations.md item 6: lossless, the bound over 120-140 s is 9.9e-3 m), so they fly
# paper_long.yaml (norm_capped, 1.1e-4 m at 140 s).
PAPER_LONG = os.path.join(SOURCE, "config", "paper_long.yaml")


def private_shm(size="1g"):
    """Call first: re-executes under `unshare --mount` as root and mounts a private /dev/shm of at most `size`
    (a limit, not a reservation: each SHM participant maps a 16 MiB segment, so 1 GiB holds about 55 of them;
    50 agent processes of their own beside the plant and the monitor ended with SIGABRT there, 100 with SIGBUS)."""
    if os.environ.get("HFC_PRIVATE_SHM") == "1":
        size = os.environ.get("HFC_PRIVATE_SHM_SIZE", size)
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", "/dev/shm"], check=True)
        return True
    if os.geteuid() == 0 and shutil.which("unshare"):
        env = dict(os.environ, HFC_PRIVATE_SHM="1", HFC_PRIVATE_SHM_SIZE=size)
        probe = subprocess.run(["unshare", "--mount", "true"], capture_output=True)
        if probe.returncode == 0:
            os.execvpe("unshare", ["unshare", "--mount", "--propagation", "private", sys.executable] + sys.argv, env)
    print("note: cannot make a private /dev/shm (not root); cleaning this test's own segments instead")
    return False


def shm_segments():
    try:
        return {n for n in os.listdir("/dev/shm") if n.startswith(("fastrtps_", "sem.fastrtps_"))}
    except FileNotFoundError:
        return set()


class Fail(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Fail(message)


class Procs:
    """Context manager owning every process a test starts."""

    def __init__(self):
        self.procs = []
        self.shm_before = shm_segments()

    def start(self, name, args, log_dir, env=None):
        out = open(os.path.join(log_dir, name + ".log"), "w")
        p = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT, env=env)
        p.hfc_name, p.hfc_log = name, out.name
        self.procs.append(p)
        return p

    def wait_all(self, timeout):
        end = time.time() + timeout
        for p in self.procs:
            left = max(0.1, end - time.time())
            try:
                p.wait(left)
            except subprocess.TimeoutExpired:
                raise Fail("%s (pid %d) still running after %.0f s; log:\n%s" % (p.hfc_name, p.pid, timeout, tail(p.hfc_log)))
        return {p.hfc_name: p.returncode for p in self.procs}

    def wait_all_but(self, exclude, timeout):
        """wait_all for every process not named in `exclude` (servers that run until teardown)."""
        end = time.time() + timeout
        for p in self.procs:
            if p.hfc_name in exclude:
                continue
            try:
                p.wait(max(0.1, end - time.time()))
            except subprocess.TimeoutExpired:
                raise Fail("%s (pid %d) still running after %.0f s; log:\n%s" % (p.hfc_name, p.pid, timeout, tail(p.hfc_log)))
        return {p.hfc_name: p.returncode for p in self.procs if p.hfc_name not in exclude}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        # hfc_launch itself forwards SIGTERM and kills what is left after 5 s: give it the time.
        deadline = time.time() + 10
        for p in self.procs:
            try:
                p.wait(max(0.1, deadline - time.time()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        # Whatever a launcher started and left behind (it logs each child's PID) is ended by PID too.
        for p in self.procs:
            for pid in logged_children(p.hfc_log):
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        if os.environ.get("HFC_PRIVATE_SHM") != "1":
            maps = mapped_shm()
            for n in shm_segments() - self.shm_before:
                base = n[:-3] if n.endswith(("_el", "_sl")) else n
                if n not in maps and base not in maps:
                    try:
                        os.remove(os.path.join("/dev/shm", n))
                    except OSError:
                        pass
        return False


def logged_children(log_path):
    """The pids hfc_launch logged for the children it started."""
    try:
        return [int(x) for x in re.findall(r"started \S+ \(pid (\d+)\)", open(log_path).read())]
    except OSError:
        return []


def mapped_shm():
    names = set()
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/maps" % pid) as f:
                for line in f:
                    i = line.find("/dev/shm/")
                    if i >= 0:
                        names.add(line[i + 9:].split()[0])
        except OSError:
            pass
    return names


def tail(path, n=25):
    try:
        with open(path) as f:
            return "".join(f.readlines()[-n:])
    except OSError:
        return "(no log)"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def row_difference(x, y):
    """The largest relative difference (absolute below 1) between two rows of timeseries.csv."""
    return max(abs(u - v) / max(1.0, abs(u)) for u, v in zip(x, y))


def compare_runs(a_dir, b_dir, tol=1e-9):
    """Every column of timeseries.csv within tol (relative, absolute below 1), and the summary's figures."""
    ha, ra = read_csv(os.path.join(a_dir, "timeseries.csv"))
    hb, rb = read_csv(os.path.join(b_dir, "timeseries.csv"))
    check(ha == hb, "timeseries.csv headers differ")
    check(len(ra) == len(rb), "timeseries.csv has %d rows against %d" % (len(rb), len(ra)))
    worst, where = 0.0, None
    for i, (x, y) in enumerate(zip(ra, rb)):
        for j, (u, v) in enumerate(zip(x, y)):
            d = abs(u - v) / max(1.0, abs(u))
            if d > worst:
                worst, where = d, (i, ha[j], u, v)
    check(worst <= tol, "timeseries.csv differs by %.3g (row, column, a, b) = %s" % (worst, where))
    sa = json.load(open(os.path.join(a_dir, "summary.json")))
    sb = json.load(open(os.path.join(b_dir, "summary.json")))
    for key in ["steps", "max_roll_deg", "max_pitch_deg", "settle_time_s", "tv_tau_0_4s", "tv_thrust_0_4s",
                "tv_tau_last_window", "tv_thrust_last_window", "motor_force_min", "motor_force_max", "diverged"]:
        check(close(sa[key], sb[key], tol), "summary.json %s: %s against %s" % (key, sa[key], sb[key]))
    for key, value in sa["bounds"].items():
        check(close(value, sb["bounds"][key], tol), "summary.json bounds.%s: %s against %s" % (key, value, sb["bounds"][key]))
    return worst, len(ra)


def close(a, b, tol):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k], tol) for k in a)
    if a is None or b is None or isinstance(a, bool):
        return a == b
    return abs(a - b) <= tol * max(1.0, abs(a))


def wait_until(pred, what, procs, timeout=300, may_exit=()):
    """Waits for pred(); fails when it times out, or when a process of procs exits first (except those
    named in may_exit: a process the test killed itself)."""
    end = time.time() + timeout
    while not pred():
        for p in procs.procs:
            check(p.poll() is None or p.hfc_name in may_exit, "%s exited early (%s) while waiting for %s:\n%s" % (
                p.hfc_name, p.returncode, what, tail(p.hfc_log)))
        check(time.time() < end, "timed out after %.0f s waiting for %s" % (timeout, what))
        time.sleep(0.05)


def wait_sim_time(log_path, t, procs, timeout=300, may_exit=()):
    """Waits until the monitor's progress lines in log_path reach simulated time t."""
    wait_until(lambda: sim_time(log_path) >= t, "simulated time %.1f s" % t, procs, timeout, may_exit)


def sim_time(log_path):
    """The newest simulated time the monitor's line view printed into a launch log, or -1."""
    t = -1.0
    try:
        for m in re.finditer(r"\[monitor *\] t +([0-9.]+) /", open(log_path).read()):  # padded beside agents-1-3
            t = float(m.group(1))
    except FileNotFoundError:
        pass
    return t


def run_test(fn, *args):
    """Runs one test function and turns the outcome into an exit code for ctest."""
    t0 = time.time()
    try:
        fn(*args)
    except Fail as e:
        print("FAIL: %s" % e)
        return 1
    print("PASS (%.1f s)" % (time.time() - t0))
    return 0
