#!/usr/bin/python3
"""The installed hfc, as a user gets it (docs/install.md).

usage: install_test.py BUILD_DIR SOURCE_DIR DOMAIN [install|package]

install: `cmake --install BUILD_DIR --prefix P` into a temporary prefix, then from there:
  - every program is in P/bin and runs from there: P/bin/hfc_sim flies 1 s of
    P/share/hfc/config/paper.yaml and P/bin/hfc_plot writes that run's report.md; a faults scenario
    finds its `extends: ../paper.yaml`; hfc_topic
    creates a participant from the installed profiles (P/share/hfc/config/dds/hfc_profiles.xml, found
    relative to the installed config); hfc_plot and hfc_sweep start on /usr/bin/python3;
  - nothing installed names the build or source tree (the prefix is relocatable);
  - a man page per program (help2man: NAME, SYNOPSIS, the program's options; hfc_topic's subcommands as
    sections), which `man -l` renders without a warning, and a bash completion script per program that
    completes its options and their values, sourced in a clean bash;
  - tests/consumer, an outside CMake project, find_package(hfc)s the prefix, builds, and runs one step
    of the controller, whose motor forces equal hfc_sim's first timeseries.csv row.
package: `cpack -G DEB` into a temporary directory: hfc and hfc-dev packages whose Depends name the
  shared libraries (dpkg-shlibdeps) and the Python modules, whose files together are exactly those
  `cmake --install` puts under a prefix (dpkg-deb -c), and whose extracted hfc_sim runs.
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "dds"))
import harness  # noqa: E402
from harness import check  # noqa: E402

PROGRAMS = ["hfc_sim", "hfc_scenario", "hfc_plant", "hfc_agent", "hfc_monitor", "hfc_launch", "hfc_plot", "hfc_topic",
            "hfc_sweep", "hfc_health"]
WITH_MAN = [p for p in PROGRAMS if p != "hfc_health"]  # hfc_health is a sh script with no --help


def run(args, timeout=120, **kw):
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, errors="replace", **kw)
    return p.returncode, p.stdout + p.stderr


def ok(args, what, timeout=120, **kw):
    code, out = run(args, timeout, **kw)
    check(code == 0, "%s: exit %d\n%s" % (what, code, out[-3000:]))
    return out


def install(build, source, domain):
    with tempfile.TemporaryDirectory() as tmp:
        prefix = os.path.join(tmp, "prefix")
        ok(["cmake", "--install", build, "--prefix", prefix], "cmake --install")
        bin_dir = os.path.join(prefix, "bin")
        for p in PROGRAMS:
            exe = os.path.join(bin_dir, p)
            check(os.path.isfile(exe) and os.access(exe, os.X_OK), "%s is not installed (or not executable)" % exe)
        config = os.path.join(prefix, "share", "hfc", "config")
        paper = os.path.join(config, "paper.yaml")
        check(os.path.isfile(os.path.join(config, "dds", "hfc_profiles.xml")), "the profiles are not installed")

        # The programs run from the prefix.
        run_dir = os.path.join(tmp, "run")
        out = ok([os.path.join(bin_dir, "hfc_sim"), "--config", paper, "--duration", "1", "--out", run_dir, "--quiet"],
                 "installed hfc_sim", cwd=tmp)
        check(os.path.isfile(os.path.join(run_dir, "summary.json")), "hfc_sim wrote no summary.json:\n%s" % out)
        ok([os.path.join(bin_dir, "hfc_sim"), "--config", os.path.join(config, "faults", "loss20.yaml"), "--print-config"],
           "an installed faults scenario (extends ../paper.yaml)")
        summary = json.load(open(os.path.join(run_dir, "summary.json")))
        check(summary["steps"] == 1000 and summary["completed"] and os.path.realpath(summary["config_file"]) ==
              os.path.realpath(paper), "the installed hfc_sim's summary: steps %s, config %s" % (
                  summary["steps"], summary["config_file"]))
        # hfc_plot from the prefix reads that run (report only: the figures are hfc_plot's own test).
        out = ok([os.path.join(bin_dir, "hfc_plot"), run_dir, "--no-figures", "--out", os.path.join(tmp, "report")],
                 "installed hfc_plot", cwd=tmp)
        report = open(os.path.join(tmp, "report", "report.md")).read()
        check("Planned 1.0 s (1000 steps of 1 ms); flown 1.0 s (1000 steps): completed." in report and paper in report,
              "the installed hfc_plot's report.md:\n%s" % report[:1500])
        out = ok([os.path.join(bin_dir, "hfc_plot"), "--version"], "installed hfc_plot --version")
        check(re.match(r"^hfc_plot \d+\.\d+\.\d+", out), "hfc_plot --version: %s" % out)
        out = ok([os.path.join(bin_dir, "hfc_sweep"), "--version"], "installed hfc_sweep --version")
        check(re.match(r"^hfc_sweep \d+\.\d+\.\d+$", out.strip()), "hfc_sweep --version: %s" % out)
        for p in ["hfc_plot", "hfc_sweep"]:
            check(open(os.path.join(bin_dir, p)).readline().strip() == "#!/usr/bin/python3", "%s: not on /usr/bin/python3" % p)
        for p in ["hfc_plant", "hfc_agent", "hfc_monitor", "hfc_launch", "hfc_topic"]:
            out = ok([os.path.join(bin_dir, p), "--version"], p + " --version")
            check(out.startswith(p + " "), "%s --version: %s" % (p, out))
        # A participant from the installed profiles, found relative to the installed config (no source tree).
        with harness.Procs():
            out = ok([os.path.join(bin_dir, "hfc_topic"), "list", "--config", paper, "--domain", str(domain),
                      "--duration", "0.3"], "installed hfc_topic list", cwd=tmp)
        check("on domain %d (shm)" % domain in out, "hfc_topic list: %s" % out)
        code, out = run([os.path.join(bin_dir, "hfc_health"), os.path.join(tmp, "none")], 10)
        check(code == 1 and "no heartbeat file" in out, "installed hfc_health: exit %d %s" % (code, out))

        # Relocatable: nothing names the build or the source tree.
        for root, _, files in os.walk(prefix):
            for f in files:
                path = os.path.join(root, f)
                if f.endswith(".1.gz"):
                    text = ok(["gzip", "-dc", path], "gunzip " + path)
                elif f.endswith((".cmake", ".yaml", ".xml", ".md")) or "completions" in root:
                    text = open(path, errors="replace").read()
                else:
                    continue
                for tree in (build, source):
                    check(tree not in text, "%s names %s" % (path, tree))

        # Man pages and completion.
        for p in WITH_MAN:
            page = os.path.join(prefix, "share", "man", "man1", p + ".1.gz")
            check(os.path.isfile(page), "no man page %s" % page)
            text = ok(["gzip", "-dc", page], "gunzip " + page)
            check(re.search(r'^\.TH %s "1"' % p.upper(), text, re.M), "%s: no .TH header" % page)
            check(re.search(r"^\.SH NAME\n%s \\- \S" % re.escape(p), text, re.M),
                  "%s: no NAME section:\n%s" % (page, text[:600]))
            check("\\-\\-version" in text or "\\fB\\-\\-version" in text, "%s lists no --version" % page)
            check(re.search(r"^\.SH SYNOPSIS\n(\.B )?%s\b" % re.escape(p), text, re.M), "%s: no SYNOPSIS:\n%s" % (page, text[:800]))
            # As a reader sees it: man renders it without a warning, with the name, the synopsis and options.
            shown = subprocess.run(["man", "--warnings", "-l", page], capture_output=True, text=True, timeout=60,
                                   env=dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8"))
            plain = re.sub(r".\x08", "", shown.stdout)
            check(shown.returncode == 0 and not shown.stderr.strip(), "man -l %s: exit %d\n%s" % (
                page, shown.returncode, shown.stderr[-1500:]))
            check(re.search(r"^NAME\n +%s +- +\S" % re.escape(p), plain, re.M) and "SYNOPSIS" in plain and "--version" in plain,
                  "man -l %s shows:\n%s" % (page, plain[:1200]))
        topic_man = ok(["gzip", "-dc", os.path.join(prefix, "share", "man", "man1", "hfc_topic.1.gz")], "gunzip")
        for word in ['.SS "Subcommand list:"', '.SS "Subcommand echo:"', '.SS "Subcommand hz:"', "\\-\\-window",
                     "\\-\\-once", "\\-\\-json"]:
            check(word in topic_man, "hfc_topic.1 lacks %s" % word)
        completions = os.path.join(prefix, "share", "bash-completion", "completions")

        def complete(words):
            script = os.path.join(completions, words[0])
            check(os.path.isfile(script), "no completion for %s" % words[0])
            line = ("source %s; COMP_WORDS=(%s); COMP_CWORD=%d; %s; printf '%%s\\n' \"${COMPREPLY[@]}\"" % (
                script, " ".join("'%s'" % w for w in words), len(words) - 1, complete_function(script)))
            return ok(["bash", "--norc", "--noprofile", "-c", line], "completion %s" % words).split()

        for p in PROGRAMS:
            if p == "hfc_health":
                continue
            ok(["bash", "-n", os.path.join(completions, p)], "bash -n completion of " + p)
            check("--version" in complete([p, "--"]), "%s: --version not completed" % p)
        check("--config" in complete(["hfc_sim", "--con"]), "hfc_sim --con")
        check(complete(["hfc_sim", "--variant", ""]) == ["tsc", "toc"], "hfc_sim --variant")
        check(complete(["hfc_launch", "--transport", ""]) == ["shm", "udp"], "hfc_launch --transport")
        check({"echo", "hz", "list"} <= set(complete(["hfc_topic", ""])), "hfc_topic subcommands")
        check("--window" in complete(["hfc_topic", "hz", "--w"]), "hfc_topic hz --w")
        check("--json" in complete(["hfc_topic", "echo", "--once", "--"]), "hfc_topic echo --once --: a flag takes no value")
        check("hfc/state/uav3" in complete(["hfc_topic", "echo", "hfc/st"]), "hfc_topic echo hfc/st")
        check(complete(["hfc_plot", "--format", ""]) == ["png", "pdf", "svg"], "hfc_plot --format")
        check("--grid" in complete(["hfc_sweep", "--g"]), "hfc_sweep --g")

        # An outside project against the prefix.
        consumer_build = os.path.join(tmp, "consumer")
        ok(["cmake", "-S", os.path.join(source, "tests", "consumer"), "-B", consumer_build, "-G", "Ninja",
            "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_PREFIX_PATH=" + prefix], "configure the consumer")
        ok(["cmake", "--build", consumer_build], "build the consumer", timeout=300)
        out = ok([os.path.join(consumer_build, "hfc_consumer")], "run the consumer")
        forces = {int(m.group(1)): [float(x) for x in m.group(2).split()]
                  for m in re.finditer(r"^uav(\d+) motor_forces (.+)$", out, re.M)}
        check(sorted(forces) == [1, 2, 3, 4, 5, 6] and "t = 0.001 s after one step of 6 UAVs" in out, "consumer: %s" % out)
        with open(os.path.join(run_dir, "timeseries.csv")) as f:
            reader = csv.reader(f)
            header, first = next(reader), next(reader)
        for i, fs in forces.items():
            sim = [float(first[header.index("uav%d_f%d" % (i, m))]) for m in range(1, 5)]
            check(sim == fs, "UAV %d: the consumer's step-0 motor forces %s, hfc_sim's %s" % (i, fs, sim))
        print("install: %d programs run from the prefix; man pages, completion; the consumer's step 0 equals hfc_sim's"
              % len(PROGRAMS))


def complete_function(script):
    m = re.search(r"^complete -F (\S+) ", open(script).read(), re.M)
    check(m, "%s has no complete -F line" % script)
    return m.group(1)


def package(build, source, domain):
    with tempfile.TemporaryDirectory() as tmp:
        ok(["cpack", "--config", os.path.join(build, "CPackConfig.cmake"), "-G", "DEB", "-B", tmp], "cpack -G DEB",
           timeout=300)
        debs = sorted(f for f in os.listdir(tmp) if f.endswith(".deb"))
        check(len(debs) == 2 and debs[0].startswith("hfc-dev_") and debs[1].startswith("hfc_"), "packages: %s" % debs)
        dev, main = [os.path.join(tmp, d) for d in debs]
        info = ok(["dpkg-deb", "-f", main, "Package", "Version", "Depends", "Recommends"], "dpkg-deb -f")
        depends = re.search(r"^Depends: (.*)$", info, re.M).group(1)
        for lib in ["libfastrtps", "libyaml-cpp", "libstdc++6", "python3-matplotlib", "python3"]:
            check(lib in depends, "hfc's Depends lacks %s: %s" % (lib, depends))
        contents = ok(["dpkg-deb", "-c", main], "dpkg-deb -c")
        for path in ["./usr/bin/hfc_sim", "./usr/bin/hfc_topic", "./usr/bin/hfc_sweep", "./usr/share/hfc/config/paper.yaml",
                     "./usr/share/hfc/config/dds/hfc_profiles.xml", "./usr/share/man/man1/hfc_launch.1.gz",
                     "./usr/share/bash-completion/completions/hfc_sim"]:
            check(path in contents, "the hfc package lacks %s" % path)
        dev_info = ok(["dpkg-deb", "-f", dev, "Depends"], "dpkg-deb -f dev")
        check("libeigen3-dev" in dev_info and "libyaml-cpp-dev" in dev_info, "hfc-dev Depends: %s" % dev_info)
        dev_contents = ok(["dpkg-deb", "-c", dev], "dpkg-deb -c dev")
        for path in ["/cmake/hfc/hfcConfig.cmake", "./usr/include/hfc/agents/uav_controller.hpp", "/libhfc_agents_core.a"]:
            check(path in dev_contents, "the hfc-dev package lacks %s" % path)
        # Together the two packages hold exactly what `cmake --install` puts under a prefix, no more, no less.
        prefix = os.path.join(tmp, "prefix")
        ok(["cmake", "--install", build, "--prefix", prefix], "cmake --install")
        installed = {os.path.relpath(os.path.join(r, f), prefix) for r, _, fs in os.walk(prefix) for f in fs}
        packaged = set()
        for listing in (contents, dev_contents):
            for line in listing.splitlines():
                path = line.split()[-1]
                if not line.startswith("d"):
                    check(path.startswith("./usr/"), "a packaged file outside /usr: %s" % path)
                    packaged.add(path[len("./usr/"):])
        check(packaged == installed, "packaged but not installed: %s; installed but not packaged: %s" % (
            sorted(packaged - installed), sorted(installed - packaged)))
        root = os.path.join(tmp, "root")
        ok(["dpkg-deb", "-x", main, root], "dpkg-deb -x")
        ok([os.path.join(root, "usr", "bin", "hfc_sim"), "--config", os.path.join(root, "usr", "share", "hfc",
                  "config", "paper.yaml"), "--duration", "0.2", "--out", os.path.join(tmp, "run"), "--quiet"],
                 "the packaged hfc_sim")
        print("package: %s (%d kB; Depends: %s) and %s (%d kB)" % (
            debs[1], os.path.getsize(main) // 1024, depends, debs[0], os.path.getsize(dev) // 1024))


if __name__ == "__main__":
    if len(sys.argv) != 5 or sys.argv[4] not in ("install", "package"):
        sys.exit(__doc__)
    build, source, domain, case = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    if case == "install":
        harness.private_shm()
    t0 = time.time()
    sys.exit(harness.run_test(install if case == "install" else package, build, source, domain))
