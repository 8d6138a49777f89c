#!/usr/bin/env python3
"""The layers of the tree, checked on every #include "..." of the sources (tests/ aside).

Lowest first: common/ (math and plain data) and idl/ (generated types); common/dds/ (the DDS
helpers); the pure laws of plant/ and agents/ and the monitor's pure parts; scenario/, the
composition root that configures them; app/, what every main shares; then the adapters: the lockstep
classes and *_node files of plant/, agents/ and monitor/, sim/, launch/, tools/ and bench/.

An include may point to its own layer or to one the table below allows; anything else (a pure law
including the scenario, common/ including a layer above it, the agent's process including the plant's
code) fails with the file, the line and the rule.  A source file that no rule places fails too, so a
new file has to be given a layer.  Before checking the tree, the checker is shown to fail on a copy of
the tree with one upward include planted in it.

Usage: layering_test.py [SOURCE_DIR]
"""
import os
import re
import shutil
import sys
import tempfile

# (layer, path regex), first match wins.  Paths are relative to the source root.
LAYERS = [
    ("idl", r"^idl/"),
    ("dds", r"^common/dds/"),
    ("common", r"^common/[^/]+$"),
    ("plant_core", r"^plant/(airframe|disturbance|swarm_plant|command_arbiter)\.(hpp|cpp)$"),
    ("plant_adapter", r"^plant/(plant_lockstep|plant_node|main)\.(hpp|cpp)$"),
    ("agents_adapter", r"^agents/(agent_lockstep|agent_messages|agent_node|lockstep_batch_link|main)\.(hpp|cpp)$"),
    ("agents_core", r"^agents/[^/]+$"),
    ("monitor_adapter", r"^monitor/(monitor_node|main)\.(hpp|cpp)$"),
    ("monitor_core", r"^monitor/[^/]+$"),
    ("scenario", r"^scenario/"),
    ("app", r"^app/"),
    ("sim", r"^sim/"),
    ("launch", r"^launch/"),
    ("tools", r"^tools/"),
    ("bench", r"^bench/"),
]

CORE = {"common", "idl"}
# What each layer may include besides itself.
ALLOWED = {
    "idl": set(),
    "common": set(),
    "dds": {"common", "idl"},
    "plant_core": {"common"},
    "agents_core": {"common"},
    "monitor_core": {"common"},
    "scenario": {"common", "dds", "plant_core", "agents_core"},
    "app": {"common", "scenario"},
    # Each process's adapter sees its own laws, never another process's.
    "plant_adapter": {"common", "dds", "idl", "plant_core", "scenario", "app"},
    "agents_adapter": {"common", "dds", "idl", "agents_core", "scenario", "app"},
    "monitor_adapter": {"common", "dds", "idl", "monitor_core", "scenario", "app"},
    "sim": {"common", "plant_core", "agents_core", "monitor_core", "scenario", "app"},
    "launch": {"common", "monitor_core", "scenario", "app"},
    "tools": {"common", "dds", "idl", "scenario", "app"},
    "bench": {"common", "dds", "idl", "plant_core", "agents_core", "monitor_core", "scenario", "app", "sim"},
}
SOURCE_DIRS = ["common", "idl", "plant", "agents", "monitor", "scenario", "app", "sim", "launch", "tools", "bench"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path):
    for name, pattern in LAYERS:
        if re.search(pattern, path):
            return name
    return None


def check(root):
    """Every violation in the tree at root, as 'file:line: message'."""
    problems = []
    for top in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".hpp", ".cpp", ".h")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, f), root)
                src_layer = layer_of(rel)
                if src_layer is None:
                    problems.append(f"{rel}: no layer in tests/layering_test.py places this file")
                    continue
                with open(os.path.join(root, rel), encoding="utf-8") as fh:
                    for n, line in enumerate(fh, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        inc = m.group(1)
                        if "/" not in inc:
                            # Only generated code includes by bare name (fastddsgen's own files).
                            if src_layer != "idl":
                                problems.append(f"{rel}:{n}: #include \"{inc}\" is not a path from the source root")
                            continue
                        dst_layer = layer_of(inc)
                        if dst_layer is None:
                            problems.append(f"{rel}:{n}: #include \"{inc}\" names no layer")
                        elif dst_layer != src_layer and dst_layer not in ALLOWED[src_layer]:
                            problems.append(f"{rel}:{n}: {src_layer} must not include {dst_layer} (\"{inc}\")")
    return problems


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))

    # The checker must be able to fail: plant one upward include of each kind in a copy of the tree.
    planted = [
        ("common/saturation.hpp", "scenario/scenario.hpp", "common must not include scenario"),
        ("plant/swarm_plant.hpp", "agents/uav_controller.hpp", "plant_core must not include agents_core"),
        ("agents/agent_node.cpp", "plant/swarm_plant.hpp", "agents_adapter must not include plant_core"),
        ("agents/virtual_agent.hpp", "scenario/scenario.hpp", "agents_core must not include scenario"),
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for top in SOURCE_DIRS:
            if os.path.isdir(os.path.join(root, top)):
                shutil.copytree(os.path.join(root, top), os.path.join(tmp, top))
        for victim, inc, _ in planted:
            with open(os.path.join(tmp, victim), "a", encoding="utf-8") as fh:
                fh.write(f'\n#include "{inc}"\n')
        os.makedirs(os.path.join(tmp, "plant", "extra"))
        with open(os.path.join(tmp, "plant", "extra", "unplaced.hpp"), "w", encoding="utf-8") as fh:
            fh.write("#pragma once\n")
        found = check(tmp)
        if not any(p.startswith("plant/extra/unplaced.hpp: no layer") for p in found):
            print("FAIL: the checker placed a file that no rule names")
            return 1
        for victim, inc, message in planted:
            if not any(p.startswith(victim + ":") and message in p for p in found):
                print(f"FAIL: the checker missed a planted include of {inc} in {victim}")
                return 1

    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"FAIL: {len(problems)} include(s) against the layers")
        return 1
    counted = sum(1 for top in SOURCE_DIRS for _, _, fs in os.walk(os.path.join(root, top))
                  for f in fs if f.endswith((".hpp", ".cpp", ".h")))
    print(f"ok: {counted} source files, every include points down the layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
