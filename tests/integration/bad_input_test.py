#!/usr/bin/python3
"""Bad input and interrupted runs, as a careless or hostile user produces them, through the real programs.

usage: bad_input_test.py BIN_DIR SOURCE_DIR [CASE ...]

One case per defect found by trying (each failed on the code before the fix): every configuration and
argument error is `file:key: message` (or `--flag: message`) with exit 2, never an abort; runs never
destroy their inputs or mix with another run; an interrupted run says so; a full disk is exit 1.
Ends with a seeded fuzz of the programs themselves: nothing exits outside {0, 2, 3}.
"""
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BIN, SRC = sys.argv[1], os.path.abspath(sys.argv[2])
PAPER = os.path.join(SRC, "config", "paper.yaml")
# A build without DDS (HFC_BUILD_DDS=OFF: the sanitizer tier of scripts/test) has hfc_sim and the tools
# only.  With HFC_WITHOUT_DDS=1, the DDS programs' cases are left out and the others run as always.
WITHOUT_DDS = os.environ.get("HFC_WITHOUT_DDS") == "1"
DDS_PROGRAMS = {"hfc_plant", "hfc_agent", "hfc_monitor", "hfc_launch", "hfc_bench_roundtrip", "hfc_hostile"}


def built(progs):
    """progs (program names, or argument lists starting with one) without those this build lacks."""
    return [p for p in progs if not (WITHOUT_DDS and (p if isinstance(p, str) else p[0]) in DDS_PROGRAMS)]


PROGRAMS = built([["hfc_sim"], ["hfc_plant"], ["hfc_agent", "--uav", "1"], ["hfc_monitor"], ["hfc_launch"]])


class Fail(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Fail(message)


def run(args, timeout=60, **kw):
    exe = os.path.join(BIN, args[0])
    p = subprocess.run([exe] + args[1:], capture_output=True, text=True, timeout=timeout, errors="replace", **kw)
    return p.returncode, p.stdout + p.stderr


def no_abort(code, out, what):
    check(code not in (-6, 134, -11, 139) and "terminate called" not in out and "Traceback" not in out,
          "%s aborted (exit %s):\n%s" % (what, code, out[-2000:]))


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def paper():
    return open(PAPER).read()


def expect_refused(args, needle, what, timeout=30):
    t0 = time.time()
    code, out = run(args, timeout=timeout)
    no_abort(code, out, what)
    check(code == 2, "%s: exit %s, expected 2:\n%s" % (what, code, out[-2000:]))
    check(needle in out, "%s: message lacks %r:\n%s" % (what, needle, out[-2000:]))
    return time.time() - t0


# --- 1. A key that is a list or a map aborted every program (exit 134). --------------------------------
def non_scalar_keys(tmp):
    bad = write(os.path.join(tmp, "nk.yaml"), paper() + "? [a, b]\n: 1\n")
    via = write(os.path.join(tmp, "via.yaml"), "extends: nk.yaml\nname: via\n")
    for prog in PROGRAMS:
        for cfg in (bad, via):
            expect_refused(prog + ["--config", cfg, "--print-config"], "a key must be a plain name, got a list",
                           "%s on %s" % (prog[0], os.path.basename(cfg)))


# --- 7. Duplicate keys were accepted (the first won). ----------------------------------------------------
def duplicate_keys(tmp):
    dup = write(os.path.join(tmp, "dup.yaml"), paper().replace("eta1: 20.0", "eta1: 20.0, eta1: 5.0"))
    for prog in PROGRAMS:
        expect_refused(prog + ["--config", dup, "--print-config"], "observer.eta1: duplicate key", prog[0])


# --- 9. /dev/zero exhausted memory; a directory was "empty"; a symlinked extends cycle ran 1000 levels. --
def not_regular_files(tmp):
    for prog in PROGRAMS:
        took = expect_refused(prog + ["--config", "/dev/zero", "--print-config"], "/dev/zero: is not a regular file",
                              prog[0] + " /dev/zero", timeout=20)
        # Before: memory exhausted after about 17 s.  A start-up on a loaded 2-core machine takes seconds.
        check(took < 8, "%s took %.1f s to refuse /dev/zero" % (prog[0], took))
        expect_refused(prog + ["--config", tmp, "--print-config"], "is a directory, not a file", prog[0] + " dir")
    ext = write(os.path.join(tmp, "ext_zero.yaml"), "extends: /dev/zero\n")
    expect_refused(["hfc_sim", "--config", ext, "--print-config"], "extends: /dev/zero is not a regular file", "extends")
    os.makedirs(os.path.join(tmp, "real"))
    os.symlink(os.path.join(tmp, "real"), os.path.join(tmp, "link"))
    cyc = write(os.path.join(tmp, "real", "a.yaml"), "extends: ../link/a.yaml\n")
    code, out = run(["hfc_sim", "--config", cyc, "--print-config"])
    check(code == 2 and "extends: cycle through" in out and out.count("error") <= 2,
          "symlinked cycle: exit %s\n%s" % (code, out[-1500:]))


# --- 8. Absurd sizes hung or were accepted. -------------------------------------------------------------
def absurd_sizes(tmp):
    sub = write(os.path.join(tmp, "sub.yaml"), "extends: %s\nsimulation: {plant_substeps: 2000000000}\n" % PAPER)
    expect_refused(["hfc_sim", "--config", sub, "--out", os.path.join(tmp, "o1")],
                   "simulation.plant_substeps: is over limits.max_plant_substeps = 1000", "substeps")
    took = expect_refused(["hfc_sim", "--config", PAPER, "--t-step", "1e-9", "--out", os.path.join(tmp, "o2")],
                          "--t-step (simulation.t_step)", "--t-step 1e-9")
    check(took < 5, "--t-step 1e-9 took %.1f s to refuse" % took)
    # 200 UAVs recorded every step for 120 s: about 16 GB of CSV.  Refused, naming the limit to raise.
    n = 200
    uavs = "".join("  - {id: %d, mass: 2.0, arm_length: 0.3, inertia: [1.25, 1.24, 2.5], drag: 0.01, "
                   "yaw_coefficient: 0.05, initial_position: [%d, 0, 0]}\n" % (i + 1, 2 * i) for i in range(n))
    rows = "".join("    - [%s]\n" % ", ".join("1" if j == (i - 1) % n else "0" for j in range(n)) for i in range(n))
    big = write(os.path.join(tmp, "big.yaml"), "extends: %s\nsimulation: {record_every: 0.001}\nuavs:\n%s"
                "graph:\n  pinning: [%s]\n  adjacency:\n%s" % (PAPER, uavs, ", ".join(["1"] * n), rows))
    expect_refused(["hfc_sim", "--config", big, "--out", os.path.join(tmp, "o3")],
                   "timeseries.csv would be about", "200 UAVs", timeout=120)
    check(not os.path.exists(os.path.join(tmp, "o3")), "a refused run created its output directory")


# --- 12. Numbers on the command line: empty was ignored, inf blamed the file, nan added an error. ------
def command_line_numbers(tmp):
    for value, needle in [("", "--duration: needs a value"),
                          ("inf", "--duration (simulation.duration): must be a number, got 'inf'"),
                          ("nan", "--duration (simulation.duration): must be a number, got 'nan'"),
                          ("-1", "--duration (simulation.duration): must be > 0, got -1")]:
        for prog in PROGRAMS:
            code, out = run(prog + ["--config", PAPER, "--duration", value, "--print-config"])
            no_abort(code, out, prog[0])
            check(code == 2 and needle in out, "%s --duration %r: exit %s\n%s" % (prog[0], value, code, out))
            errors = [l for l in out.splitlines() if "error" in l or l.startswith(prog[0] + ":")]
            check(len(errors) == 1, "%s --duration %r: %d messages, expected 1:\n%s" % (prog[0], value, len(errors), out))
    # --set: any key, checked like the file; a bad one names the flag.
    code, out = run(["hfc_sim", "--config", PAPER, "--set", "observer.eta1=-1", "--print-config"])
    check(code == 2 and "--set observer.eta1 (observer.eta1): must be > 0, got -1" in out, out)
    code, out = run(["hfc_sim", "--config", PAPER, "--set", "observer.eta1=7", "--set", "uavs[1].mass=2.5",
                     "--print-config"])
    check(code == 0 and "eta1: 7" in out and "mass: 2.5" in out, "--set then --print-config:\n" + out[-1500:])
    # Programs that validate their own flags: exit 2, not CLI11's 105 or garbage with exit 0.
    for args, needle in [(a, n) for a, n in [(["hfc_bench_roundtrip", "--config", PAPER, "--role", "bogus"], "--role"),
                                             (["hfc_bench_sim", "--config", PAPER, "--repeat", "0"], "--repeat"),
                                             (["hfc_sim", "--config", PAPER, "--variant", "fast"], "--variant"),
                                             (["hfc_monitor", "--config", PAPER, "--line-period", "0"], "--line-period")]
                         if built([a])]:
        code, out = run(args)
        check(code == 2 and needle in out, "%s: exit %s\n%s" % (" ".join(args[:3]), code, out[-800:]))
    for prog in PROGRAMS + built([["hfc_bench_sim"], ["hfc_bench_roundtrip"], ["hfc_hostile"]]):
        code, out = run(prog[:1] + ["--version"])
        check(code == 0 and "0.1.0" in out, "%s --version: %s %s" % (prog[0], code, out))
    for prog in built(["hfc_monitor", "hfc_hostile"]):
        code, out = run([prog, "--help"])
        check(code == 0 and "pace steps to wall time" not in out, "%s --help claims to pace:\n%s" % (prog, out))


# --- 11. hfc_launch forwarded numbers through std::to_string: 1e-7 reached the children as 0.000000. ---
def launch_forwards_exactly(tmp):
    cfg = write(os.path.join(tmp, "rt.yaml"), "extends: %s\ndds: {ready_timeout: 1.0, domain: 131}\n" % PAPER)
    code, out = run(["hfc_launch", "--config", cfg, "--only", "plant", "--no-monitor", "--realtime", "--rate-factor",
                     "1e-7", "--duration", "0.002"], timeout=60)
    no_abort(code, out, "hfc_launch")
    # The plant accepted --rate-factor 1e-7 and then waited for agents that were never started: timeout.
    check("rate_factor" not in out and code == 4 and "plant exited with code 4 (timeout)" in out,
          "hfc_launch --rate-factor 1e-7: exit %s\n%s" % (code, out[-2000:]))


# --- 12b. DDS Security: refused over shared memory (Fast DDS 2.9.1 left pairs unauthenticated there), and a
#     participant without its credentials exits naming the missing file, never starting insecure. ----------
def security(tmp):
    expect_refused(["hfc_sim", "--config", PAPER, "--set", "dds.security=" + tmp, "--print-config"],
                   "dds.security): needs dds.transport udp", "hfc_sim dds.security over shm")
    # Batched lockstep streams carry several UAVs on one topic, which per-UAV grants cannot allow.
    expect_refused(["hfc_sim", "--config", PAPER, "--set", "dds.transport=udp", "--set", "dds.security=" + tmp,
                    "--set", "dds.batched_lockstep=true", "--print-config"],
                   "dds.batched_lockstep): cannot be used with DDS Security", "hfc_sim dds.batched_lockstep with security")
    for prog in built([["hfc_plant"], ["hfc_agent", "--uav", "4"]]):
        p = subprocess.run([os.path.join(BIN, prog[0])] + prog[1:] + ["--config", PAPER, "--transport", "udp", "--set",
                           "dds.batched_lockstep=true", "--domain", "133"], capture_output=True, text=True, timeout=60,
                           env=dict(os.environ, HFC_DDS_SECURITY=tmp))
        out = p.stdout + p.stderr
        no_abort(p.returncode, out, prog[0])
        check(p.returncode != 0 and "dds.batched_lockstep cannot be used with DDS Security" in out and
              "HFC_DDS_SECURITY" in out, "%s batched with HFC_DDS_SECURITY: exit %s\n%s" % (prog[0], p.returncode, out[-800:]))
    for prog in built([["hfc_plant"], ["hfc_agent", "--uav", "4"], ["hfc_monitor", "--out", os.path.join(tmp, "m")]]):
        p = subprocess.run([os.path.join(BIN, prog[0])] + prog[1:] + ["--config", PAPER, "--transport", "udp", "--set",
                           "dds.security=" + os.path.join(tmp, "nowhere"), "--domain", "133"],
                           capture_output=True, text=True, timeout=60)
        out = p.stdout + p.stderr
        no_abort(p.returncode, out, prog[0])
        check(p.returncode == 1 and "nowhere/ca.pem: no such file" in out and "hfc_credentials" in out,
              "%s without credentials: exit %s\n%s" % (prog[0], p.returncode, out[-800:]))
    if WITHOUT_DDS:
        return
    # hfc_launch checks every child's credentials before it starts any: here agent 5's are missing.
    cred = os.path.join(tmp, "cred")
    os.makedirs(cred)
    for f in ("ca.pem", "governance.p7s"):
        write(os.path.join(cred, f), "x")
    for name in ["plant", "monitor"] + ["agent-%d" % i for i in (1, 2, 3, 4, 6)]:
        os.makedirs(os.path.join(cred, name))
        for f in ("cert.pem", "key.pem", "permissions.p7s"):
            write(os.path.join(cred, name, f), "x")
    launch = [os.path.join(BIN, "hfc_launch"), "--config", PAPER, "--transport", "udp", "--set", "dds.security=" + cred,
              "--domain", "134", "--out", os.path.join(tmp, "sec_run"), "--quiet"]
    p = subprocess.run(launch, capture_output=True, text=True, timeout=60)
    out = p.stdout + p.stderr
    no_abort(p.returncode, out, "hfc_launch")
    check(p.returncode == 1 and "agent-5/cert.pem for participant 'agent-5': no such file" in out and
          "nothing started" in out and "started " not in out.replace("nothing started", ""),
          "hfc_launch without agent 5's credentials: exit %s\n%s" % (p.returncode, out[-800:]))
    p = subprocess.run(launch + ["--discovery-server"], capture_output=True, text=True, timeout=60)
    check(p.returncode == 2 and "not supported by Fast DDS 2.9.1" in p.stdout + p.stderr and "started " not in p.stdout + p.stderr,
          "hfc_launch --discovery-server with security: exit %s\n%s" % (p.returncode, (p.stdout + p.stderr)[-800:]))


# --- 12. Real-time scheduling: out of range is a configuration error; not permitted, a refusal with the
#     reason before anything starts, never a silent run at normal scheduling. -----------------------------
def rt_priority(tmp):
    for prog in built([["hfc_plant"], ["hfc_agent", "--uav", "1"], ["hfc_monitor"], ["hfc_launch"]]):
        expect_refused(prog + ["--config", PAPER, "--rt-priority", "100", "--print-config"],
                       "--rt-priority (dds.rt_priority): must be 0 (normal scheduling) or a SCHED_FIFO priority in "
                       "[1, 99], got 100", prog[0] + " --rt-priority 100")
    bad = write(os.path.join(tmp, "rtp.yaml"), "extends: %s\ndds: {rt_priority: 1.5}\n" % PAPER)
    expect_refused(["hfc_sim", "--config", bad, "--print-config"], "dds.rt_priority", "hfc_sim rt_priority 1.5")
    setpriv = shutil.which("setpriv")
    if os.geteuid() != 0 or not setpriv:
        print("  rt_priority: not root or no setpriv: the refusal without CAP_SYS_NICE is not tried")
        return
    drop = [setpriv, "--bounding-set", "-sys_nice", "--inh-caps", "-sys_nice"]
    needle = "dds.rt_priority 20: cannot take SCHED_FIFO: Operation not permitted (needs root, CAP_SYS_NICE"
    for prog in [["hfc_launch", "--out", os.path.join(tmp, "o")], ["hfc_plant"], ["hfc_agent", "--uav", "2"]]:
        t0 = time.time()
        p = subprocess.run(drop + [os.path.join(BIN, prog[0])] + prog[1:] +
                           ["--config", PAPER, "--rt-priority", "20", "--domain", "132"],
                           capture_output=True, text=True, timeout=60)
        out = p.stdout + p.stderr
        no_abort(p.returncode, out, prog[0])
        check(p.returncode == 1 and needle in out, "%s without CAP_SYS_NICE: exit %s\n%s" % (
            prog[0], p.returncode, out[-2000:]))
        check("started" not in out and time.time() - t0 < 10, "%s started something before refusing:\n%s" % (
            prog[0], out[-2000:]))
    check(not os.path.exists(os.path.join(tmp, "o")), "a refused launch created its output directory")


# --- 13. Agent containers: a bad UAV list is exit 2 naming the flag and the reason, before any DDS. ------
def agent_lists(tmp):
    for args, needle in [(["--uavs", "0-3"], "--uavs '0-3': UAV 0 is not in the scenario's 1..6"),
                         (["--uavs", "1-3,2"], "--uavs '1-3,2': UAV 2 is given twice"),
                         (["--uavs", "3-1"], "--uavs '3-1': a range must go up"),
                         (["--uavs", "1,x"], "--uavs 'x': 'x' is not a UAV id"),
                         (["--uav", "1", "--uavs", "2"], "excludes"),
                         ([], "--uav N or --uavs LIST is required")]:
        code, out = run(["hfc_agent", "--config", PAPER, "--domain", "133"] + args, timeout=30)
        no_abort(code, out, "hfc_agent " + " ".join(args))
        check(code == 2 and needle in out, "hfc_agent %s: exit %s\n%s" % (" ".join(args), code, out[-1500:]))
    for value in ["0", "-1", "x"]:
        code, out = run(["hfc_launch", "--config", PAPER, "--agents-per-process", value, "--print-config"])
        no_abort(code, out, "hfc_launch --agents-per-process " + value)
        check(code == 2 and "--agents-per-process" in out, "--agents-per-process %s: exit %s\n%s" % (value, code, out))


# --- 3. --out equal to the config's directory overwrote a config named config.yaml. --------------------
def out_holds_the_config(tmp):
    d = os.path.join(tmp, "cfgdir")
    os.makedirs(d)
    cfg = write(os.path.join(d, "config.yaml"), paper())
    before = open(cfg).read()
    for prog in built([["hfc_sim"], ["hfc_monitor"], ["hfc_launch"]]):
        expect_refused(prog + ["--config", cfg, "--duration", "1", "--out", d, "--overwrite"],
                       "a configuration file this run reads", prog[0])
    check(open(cfg).read() == before, "the configuration was changed")
    # A base of the config (extends:) is an input too.
    d2 = os.path.join(tmp, "basedir")
    os.makedirs(d2)
    shutil.copy(PAPER, os.path.join(d2, "base.yaml"))
    over = write(os.path.join(tmp, "over.yaml"), "extends: basedir/base.yaml\nname: over\n")
    expect_refused(["hfc_sim", "--config", over, "--out", d2], "a configuration file this run reads", "base dir")


# --- 4. A reused run directory kept the old run's files (a new CSV beside an old summary and PNGs). -----
def reused_run_directory(tmp):
    out = os.path.join(tmp, "run")
    code, text = run(["hfc_sim", "--config", PAPER, "--duration", "1", "--out", out, "--quiet"])
    check(code == 0, text)
    write(os.path.join(out, "fig03_virtual_errors.png"), "old figure")
    write(os.path.join(out, "notes.txt"), "mine")
    first = json.load(open(os.path.join(out, "summary.json")))
    expect_refused(["hfc_sim", "--config", PAPER, "--duration", "2", "--out", out], "holds an earlier run", "reuse")
    for prog in built(["hfc_monitor"]):
        expect_refused([prog, "--config", PAPER, "--out", out], "holds an earlier run", "monitor reuse")
    check(json.load(open(os.path.join(out, "summary.json"))) == first, "a refused run touched the old files")
    code, text = run(["hfc_sim", "--config", PAPER, "--duration", "2", "--out", out, "--overwrite", "--quiet"])
    check(code == 0, text)
    check(not os.path.exists(os.path.join(out, "fig03_virtual_errors.png")), "--overwrite left the old figure")
    check(os.path.exists(os.path.join(out, "notes.txt")), "--overwrite removed a file that is not a run's")
    s = json.load(open(os.path.join(out, "summary.json")))
    check(s["steps"] == 2000 and s["completed"], "after --overwrite: %s steps" % s["steps"])
    # Output that is a file, or cannot be created: exit 2 with the reason (hfc_monitor aborted, 134).
    f = write(os.path.join(tmp, "afile"), "x")
    for prog in built([["hfc_sim"], ["hfc_monitor"]]):
        expect_refused(prog + ["--config", PAPER, "--out", f], "exists and is not a directory", prog[0] + " file")
        expect_refused(prog + ["--config", PAPER, "--out", "/proc/hfc_x"], "--out: cannot create /proc/hfc_x",
                       prog[0] + " /proc")
    # An invalid configuration creates no output tree (hfc_monitor created it first).
    bad = write(os.path.join(tmp, "bad.yaml"), paper().replace("mass: 2.08", "mass: -1"))
    for prog in built([["hfc_sim"], ["hfc_monitor"], ["hfc_launch"]]):
        o = os.path.join(tmp, "never_" + prog[0])
        expect_refused(prog + ["--config", bad, "--out", o], "uavs[0].mass: must be > 0", prog[0] + " bad config")
        check(not os.path.exists(o), "%s created %s for an invalid configuration" % (prog[0], o))


# --- 2. A run stopped early reported every bound 0 (and hfc_plot said "met"). ---------------------------
def interrupted_run(tmp):
    out = os.path.join(tmp, "int")
    exe = os.path.join(BIN, "hfc_sim")
    p = subprocess.Popen([exe, "--config", PAPER, "--duration", "3000", "--set", "simulation.record_every=0.1",
                          "--out", out, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.time() + 30
        while not os.path.exists(os.path.join(out, "timeseries.csv.partial")) and time.time() < deadline:
            time.sleep(0.05)
        # Past the 20 s bound window (a loaded machine flew 18.5 s in a fixed 1.5 s): rows every 0.1 s.
        def rows():
            with open(os.path.join(out, "timeseries.csv.partial"), "rb") as f:
                return f.read().count(b"\n")
        deadline = time.time() + 60
        while rows() < 300 and time.time() < deadline:
            time.sleep(0.1)
        t0 = time.time()
        p.send_signal(signal.SIGINT)
        text = p.communicate(timeout=20)[0]
        took = time.time() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    check(p.returncode == 130, "SIGINT: exit %s\n%s" % (p.returncode, text))
    check(took < 5, "SIGINT took %.1f s" % took)  # before: never (SIGKILL needed); 5 s allows a loaded machine
    s = json.load(open(os.path.join(out, "summary.json")))
    check(s["completed"] is False and s["stop_reason"] == "interrupted", "summary: %s %s" % (s["completed"], s["stop_reason"]))
    check(0 < s["steps_flown"] < s["planned_steps"] == 3000000, "steps %s of %s" % (s["steps_flown"], s["planned_steps"]))
    check(s["bound_window_flown_s"] == 20.0 and s["bound_window_complete"], "window %s" % s["bound_window_flown_s"])
    check(all(v > 0 for v in s["bounds"].values()), "bounds of an interrupted run: %s" % s["bounds"])
    check(not any(f.endswith(".partial") for f in os.listdir(out)), "partial files left: %s" % os.listdir(out))
    print("  interrupted at %.1f s of 3000 s: exit 130 in %.2f s, bounds over the last 20 s flown" % (
        s["flown_s"], took))


# --- 5. Write errors were ignored: a full device gave exit 0 and "wrote". -------------------------------
def full_disk(tmp):
    out = os.path.join(tmp, "full")

    def small_files():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG, as ENOSPC on a full disk, instead of a signal
        resource.setrlimit(resource.RLIMIT_FSIZE, (200000, resource.RLIM_INFINITY))

    p = subprocess.run([os.path.join(BIN, "hfc_sim"), "--config", PAPER, "--duration", "20", "--out", out, "--quiet"],
                       capture_output=True, text=True, preexec_fn=small_files, timeout=60)
    text = p.stdout + p.stderr
    check(p.returncode == 1, "full disk: exit %s\n%s" % (p.returncode, text))
    check(re.search(r"(timeseries|early_inputs)\.csv\.partial: write failed: File too large", text) and
          "wrote" not in text, "message:\n" + text)
    check(not os.path.exists(os.path.join(out, "timeseries.csv")), "a failed CSV took the real name")


# --- Fuzz: seeded mutations of paper.yaml through every program: exit codes in {0, 2, 3} only. ---------
def fuzz(tmp):
    rng = random.Random(20261216)
    text = paper()
    tokens = ["[", "]", "{", "}", ": ", "- ", "? [x]\n: 1\n", "&a ", "*a", "\t", "'", "name: dup\n", ".nan", "1e400",
              "99999999999999999999", "extends: /dev/zero\n", "\x00", "\xff"]
    cases = 0
    for c in range(60):
        t = text
        for _ in range(rng.randint(1, 3)):
            op = rng.randrange(4)
            i = rng.randrange(len(t) + 1)
            if op == 0:
                t = t[:i] + t[i + rng.randint(1, 20):]
            elif op == 1:
                t = t[:i] + rng.choice(tokens) + t[i:]
            elif op == 2:
                t = t[:i]
            else:
                lines = t.split("\n")
                j = rng.randrange(len(lines))
                lines.insert(rng.randrange(len(lines) + 1), lines[j])
                t = "\n".join(lines)
        cfg = os.path.join(tmp, "fuzz%d.yaml" % c)
        with open(cfg, "w", errors="surrogateescape") as f:
            f.write(t)
        for prog in PROGRAMS:
            code, out = run(prog + ["--config", cfg, "--print-config"], timeout=30)
            no_abort(code, out, "%s on fuzz case %d" % (prog[0], c))
            check(code in (0, 2), "%s on fuzz case %d: exit %s\n%s" % (prog[0], c, code, out[-1500:]))
            cases += 1
        code, out = run(["hfc_sim", "--config", cfg, "--duration", "0.05", "--out", os.path.join(tmp, "f%d" % c)],
                        timeout=60)
        no_abort(code, out, "hfc_sim flying fuzz case %d" % c)
        check(code in (0, 2, 3), "hfc_sim flying fuzz case %d: exit %s\n%s" % (c, code, out[-1500:]))
        cases += 1
    print("  fuzz: %d program runs on 60 mutated configurations, every exit in {0, 2, 3}" % cases)


CASES = [non_scalar_keys, duplicate_keys, not_regular_files, absurd_sizes, command_line_numbers,
         launch_forwards_exactly, rt_priority, security, agent_lists, out_holds_the_config, reused_run_directory, interrupted_run, full_disk, fuzz]


def main():
    wanted = sys.argv[3:]
    failed = 0
    for case in CASES:
        if wanted and case.__name__ not in wanted:
            continue
        if WITHOUT_DDS and case in (launch_forwards_exactly, rt_priority, security, agent_lists):
            print("skip %s (no DDS programs in this build)" % case.__name__)
            continue
        tmp = tempfile.mkdtemp(prefix="hfc_bad_input_")
        t0 = time.time()
        try:
            case(tmp)
            print("ok   %s (%.1f s)" % (case.__name__, time.time() - t0))
        except (Fail, subprocess.TimeoutExpired) as e:
            print("FAIL %s: %s" % (case.__name__, e))
            failed += 1
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
