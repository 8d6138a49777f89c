#!/usr/bin/python3
"""gen_completion.py OUT_DIR PROGRAM...: writes OUT_DIR/<name>, a bash completion script for each
PROGRAM, from what the program's own --help prints (CLI11 or argparse), so that completion offers
exactly the options the program has.  Run at build time (cmake/install.cmake); the scripts are
installed into share/bash-completion/completions/, where bash-completion loads them by command name.

What completes:
  - option names, and for a program with subcommands (hfc_topic) the subcommands, then the options of
    the one given plus the program's own;
  - the values of an option that lists its choices ({tsc,toc});
  - file names after --config, --stats and --sim, directory names after --out and --compare;
  - hfc_plot's run directory, and hfc_topic's TOPIC (the names of the paper's six-UAV swarm).
It uses bash builtins only (compgen, compopt), so it also works without the bash-completion package.
"""
import os
import re
import subprocess
import sys

FILE_OPTIONS = {"--config", "--stats", "--sim"}
DIR_OPTIONS = {"--out", "--compare"}
TOPICS = (["hfc/state/uav%d" % i for i in range(1, 7)] + ["hfc/command/uav%d" % i for i in range(1, 7)]
          + ["hfc/virtual_error/uav%d" % i for i in range(1, 7)]
          + ["hfc/diagnostics/uav%d" % i for i in range(1, 7)] + ["hfc/agent/status/uav%d" % i for i in range(1, 7)]
          + ["hfc/plant/telemetry", "hfc/plant/status"])
POSITIONAL = {"hfc_plot": "dirs", "hfc_topic echo": "topics", "hfc_topic hz": "topics"}

OPTION_RE = re.compile(r"^\s+(?:-\w,\s?)?(--[A-Za-z][\w-]*)(?: (\S+))?")
CHOICES_RE = re.compile(r"\{([^{}]+)\}")


def help_text(argv):
    p = subprocess.run(argv + ["--help"], capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, LC_ALL="C", COLUMNS="200"))
    if p.returncode != 0:
        raise SystemExit("gen_completion.py: %s --help exited %d: %s" % (" ".join(argv), p.returncode, p.stderr.strip()))
    return p.stdout


def parse(text):
    """({option: choices or None for a value or False for a flag}, [subcommands])."""
    options, subcommands, section = {}, [], None
    for line in text.splitlines():
        if re.match(r"^\S.*:\s*$", line):
            section = line.strip().rstrip(":").lower()
            continue
        if section == "subcommands":
            m = re.match(r"^\s{2}([a-z][\w-]*)(\s{2,}|$)", line)
            if m:
                subcommands.append(m.group(1))
            continue
        m = OPTION_RE.match(line)
        if not m or m.group(1) == "--help":
            continue
        value = m.group(2)
        if value is not None and value.endswith(":"):  # CLI11's "--once Excludes: --count": a flag
            value = None
        if value is None:
            options[m.group(1)] = False
            continue
        c = CHOICES_RE.search(value)
        options[m.group(1)] = c.group(1).split(",") if c else None
    return options, subcommands


def function_name(name):
    return "_" + re.sub(r"\W", "_", name)


def value_cases(options):
    lines = []
    for opt, kind in sorted(options.items()):
        if kind is False:
            continue
        if isinstance(kind, list):
            action = 'COMPREPLY=($(compgen -W "%s" -- "$cur"))' % " ".join(kind)
        elif opt in FILE_OPTIONS:
            action = 'compopt -o filenames 2>/dev/null; COMPREPLY=($(compgen -f -- "$cur"))'
        elif opt in DIR_OPTIONS:
            action = 'compopt -o filenames 2>/dev/null; COMPREPLY=($(compgen -d -- "$cur"))'
        else:
            action = "COMPREPLY=()"
        lines.append("    %s) %s; return 0 ;;" % (opt, action))
    return lines


def positional_action(kind):
    if kind == "dirs":
        return 'compopt -o filenames 2>/dev/null; COMPREPLY=($(compgen -d -- "$cur"))'
    if kind == "topics":
        return 'COMPREPLY=($(compgen -W "%s" -- "$cur"))' % " ".join(TOPICS)
    return "COMPREPLY=()"


def script(name, options, subs):
    """The completion function of program `name`; subs: {subcommand: options} (may be empty)."""
    f = function_name(name)
    out = ["# bash completion for %s, generated from its --help by tools/gen_completion.py: do not edit." % name,
           "%s() {" % f,
           '  local cur="${COMP_WORDS[COMP_CWORD]}" prev="${COMP_WORDS[COMP_CWORD-1]}" sub="" i',
           "  COMPREPLY=()"]
    if subs:
        out += ["  for ((i = 1; i < COMP_CWORD; i++)); do",
                '    case "${COMP_WORDS[i]}" in %s) sub="${COMP_WORDS[i]}"; break ;; esac' % "|".join(sorted(subs)),
                "  done"]
    merged = dict(options)  # an option that takes a value in any subcommand takes one (none is a flag in another)
    for sopts in subs.values():
        for k, v in sopts.items():
            if merged.get(k, False) is False:
                merged[k] = v
    out += ['  case "$prev" in'] + value_cases(merged)
    out += ["  esac"]
    if subs:
        out += ['  case "$sub" in']
        for s, sopts in sorted(subs.items()):
            words = " ".join(sorted(set(options) | set(sopts)))
            pos = POSITIONAL.get("%s %s" % (name, s))
            out.append("    %s)" % s)
            out.append('      if [[ "$cur" == -* ]]; then COMPREPLY=($(compgen -W "%s" -- "$cur"));' % words)
            out.append("      else %s; fi ;;" % positional_action(pos) if pos else
                       '      else COMPREPLY=($(compgen -W "%s" -- "$cur")); fi ;;' % words)
        out.append('    *) COMPREPLY=($(compgen -W "%s %s" -- "$cur")) ;;' % (" ".join(sorted(subs)),
                                                                           " ".join(sorted(options))))
        out.append("  esac")
    else:
        words = " ".join(sorted(options))
        pos = POSITIONAL.get(name)
        if pos:
            out.append('  if [[ "$cur" == -* ]]; then COMPREPLY=($(compgen -W "%s" -- "$cur")); else %s; fi'
                       % (words, positional_action(pos)))
        else:
            out.append('  COMPREPLY=($(compgen -W "%s" -- "$cur"))' % words)
    out += ["  return 0", "}", "complete -F %s %s" % (f, name), ""]
    return "\n".join(out)


def main(argv):
    if len(argv) < 2:
        raise SystemExit("usage: gen_completion.py OUT_DIR PROGRAM...")
    out_dir = argv[0]
    os.makedirs(out_dir, exist_ok=True)
    for program in argv[1:]:
        name = os.path.basename(program)
        options, subcommands = parse(help_text([program]))
        subs = {s: parse(help_text([program, s]))[0] for s in subcommands}
        text = script(name, options, subs)
        tmp = os.path.join(out_dir, name + ".partial")
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(out_dir, name))


if __name__ == "__main__":
    main(sys.argv[1:])
