"""hfc_compose (tools/hfc_compose.py) without an engine; docker_engine_test.py's `generated` case flies a bundle.
Usage: compose_gen_test.py BIN_DIR SOURCE_DIR.  Run with /usr/bin/python3 (python3-yaml, docker-compose).

  paper      the paper's scenario, one agent per container, a discovery server: `docker-compose config` accepts
             the bundle; one service per UAV; every address unique, in the subnet and the container's own; every
             node a client of the server service; the bundle's scenario resolves to the source's (its profiles
             file moved beside it, byte-identical) and hfc_sim flies it to the same timeseries.csv
  secure     a generated 12-UAV scenario in containers of 5 with --security: the containers partition the UAVs,
             no server, every container's address an initial peer, each container mounting the CA, the
             governance and only its own participants' credentials, which exist with private keys 0600
  refusals   an existing --out, K out of range, per-host dds keys, dds.security without --security, a subnet too
             small: exit 2, each naming what is wrong; --force replaces a bundle
"""
import filecmp
import ipaddress
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

BIN, SOURCE = (os.path.abspath(a) for a in sys.argv[1:3])
COMPOSE = os.path.join(BIN, "hfc_compose")
PAPER = os.path.join(SOURCE, "config", "paper.yaml")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(ok, msg):
    if not ok:
        fail(msg)


def run(*args, code=0):
    p = subprocess.run(list(args), capture_output=True, text=True, timeout=300)
    if code is not None and p.returncode != code:
        fail("%s exited %d, expected %d:\n%s%s" % (" ".join(args), p.returncode, code, p.stdout, p.stderr))
    return p


def compose_config(bundle):
    if not shutil.which("docker-compose"):
        fail("docker-compose is not installed (scripts/setup installs it)")
    env = {k: v for k, v in os.environ.items() if not k.startswith("HFC_")}
    p = subprocess.run(["docker-compose", "-f", os.path.join(bundle, "docker-compose.yml"), "config"],
                       capture_output=True, text=True, env=env)
    check(p.returncode == 0, "docker-compose config rejected %s: %s" % (bundle, p.stderr.strip()))
    return yaml.safe_load(p.stdout)


def address_of(svc):
    return svc["networks"]["swarm"]["ipv4_address"]


def uavs_of(command):
    words = command.split()
    if "--uav" in words:
        return [int(words[words.index("--uav") + 1])]
    a, b = words[words.index("--uavs") + 1].split("-")
    return list(range(int(a), int(b) + 1))


def common_checks(c, bundle, n):
    """What every bundle must hold: addresses, the agents' partition of the UAVs, the internal network."""
    net = c["networks"]["swarm"]
    check(net.get("internal") is True, "the swarm network is not internal: %s" % net)
    subnet = ipaddress.IPv4Network(net["ipam"]["config"][0]["subnet"])
    services = c["services"]
    addrs = [address_of(s) for s in services.values()]
    check(len(set(addrs)) == len(addrs), "addresses not unique: %s" % addrs)
    for name, s in services.items():
        a = address_of(s)
        check(ipaddress.IPv4Address(a) in subnet and ipaddress.IPv4Address(a) != next(subnet.hosts()),
              "%s: %s is not a host address of %s other than the gateway" % (name, a, subnet))
        check(s["environment"]["HFC_DDS_ADDRESS"] == a, "%s binds to %s but is at %s" % (name, s["environment"]["HFC_DDS_ADDRESS"], a))
        check("--transport udp" in s["command"][2], "%s: not on UDP: %s" % (name, s["command"]))
        check(s["environment"]["HFC_CONFIG"] == "/etc/hfc/scenario.yaml", "%s: HFC_CONFIG %s" % (name, s["environment"]["HFC_CONFIG"]))
        check(os.path.join(bundle, "config") + ":/etc/hfc:ro" in s["volumes"], "%s does not mount the bundle's config: %s" % (name, s["volumes"]))
    agents = {k: s for k, s in services.items() if k.startswith("agent")}
    flown = sorted(i for s in agents.values() for i in uavs_of(s["command"][2]))
    check(flown == list(range(1, n + 1)), "the agent containers fly UAVs %s, expected 1..%d once each" % (flown, n))
    check(os.path.join(bundle, "runs") + ":/runs:rw" in services["monitor"]["volumes"], "the monitor writes elsewhere: %s" % services["monitor"]["volumes"])
    return services, agents


def print_config(path):
    lines = run(os.path.join(BIN, "hfc_sim"), "--config", path, "--print-config").stdout.splitlines()
    return [l for l in lines if not l.startswith("# resolved") and not l.startswith("  profiles: ")]


def paper(tmp):
    bundle = os.path.join(tmp, "paper")
    run(COMPOSE, "--config", PAPER, "--out", bundle)
    c = compose_config(bundle)
    services, agents = common_checks(c, bundle, 6)
    check(sorted(services) == sorted(["discovery", "plant", "monitor"] + ["agent%d" % i for i in range(1, 7)]),
          "services %s" % sorted(services))
    server = address_of(services["discovery"]) + ":11811"
    for name, s in services.items():
        check("HFC_DDS_PEERS" not in s["environment"] and "HFC_DDS_SECURITY" not in s["environment"],
              "%s: peers or security without --security: %s" % (name, s["environment"]))
        check(s["environment"].get("ROS_DISCOVERY_SERVER") == server, "%s: not a client of %s" % (name, server))
        if name != "discovery":
            check(s["depends_on"]["discovery"]["condition"] == "service_healthy", "%s starts before the server" % name)
    check("--discovery-server --only server" in services["discovery"]["command"][2], "discovery: %s" % services["discovery"]["command"])
    scenario = os.path.join(bundle, "config", "scenario.yaml")
    check(filecmp.cmp(os.path.join(SOURCE, "config", "dds", "hfc_profiles.xml"),
                      os.path.join(bundle, "config", "dds", "hfc_profiles.xml"), shallow=False), "profiles file differs")
    check(print_config(scenario) == print_config(PAPER), "the bundle's scenario resolves differently from the source's")
    runs = []
    for cfg, name in ((PAPER, "sim-source"), (scenario, "sim-bundle")):
        run(os.path.join(BIN, "hfc_sim"), "--config", cfg, "--duration", "2", "--quiet", "--out", os.path.join(tmp, name))
        runs.append(open(os.path.join(tmp, name, "timeseries.csv")).read())
    check(runs[0] == runs[1] and len(runs[0].splitlines()) > 100, "the bundle's scenario flies differently from the source's")
    print("paper: 9 services accepted by docker-compose, 6 agents, a server; the bundle's scenario flies hfc_sim's "
          "2 s byte for byte (%d rows)" % (len(runs[0].splitlines()) - 1))


def secure(tmp):
    n12 = os.path.join(tmp, "n12.yaml")
    run(os.path.join(BIN, "hfc_scenario"), "-n", "12", "--graph", "bidirectional-ring", "--base", PAPER, "--out", n12)
    bundle = os.path.join(tmp, "n12")
    run(COMPOSE, "--config", n12, "--out", bundle, "--agents-per-process", "5", "--security", "--protection", "sign")
    c = compose_config(bundle)
    services, agents = common_checks(c, bundle, 12)
    check(sorted(agents) == ["agents1-5", "agents11-12", "agents6-10"], "agent containers %s" % sorted(agents))
    check("discovery" not in services, "a discovery server with security")
    peers = sorted(address_of(s) for s in services.values())
    cred = os.path.join(bundle, "credentials")
    for name, s in services.items():
        e = s["environment"]
        check("ROS_DISCOVERY_SERVER" not in e, "%s: a discovery server with security" % name)
        check(sorted(e["HFC_DDS_PEERS"].split(",")) == peers, "%s: peers %s, expected every container %s" % (name, e["HFC_DDS_PEERS"], peers))
        check(e["HFC_DDS_SECURITY"] == "/etc/hfc-security", "%s: HFC_DDS_SECURITY %s" % (name, e.get("HFC_DDS_SECURITY")))
        own = ["plant"] if name == "plant" else ["monitor"] if name == "monitor" else \
            ["agent-%d" % i for i in uavs_of(s["command"][2])]
        mounted = sorted(v.split(":")[1].rsplit("/", 1)[1] for v in s["volumes"] if ":/etc/hfc-security/" in v)
        check(mounted == sorted(["ca.pem", "governance.p7s"] + own), "%s mounts %s, expected only its own %s" % (name, mounted, own))
        for v in s["volumes"]:
            src = v.split(":")[0]
            if ":/etc/hfc-security/" in v:
                check(src.startswith(cred + os.sep) and os.path.exists(src), "%s mounts %s, which is not in %s" % (name, src, cred))
    for p in ["plant", "monitor"] + ["agent-%d" % i for i in range(1, 13)]:
        key = os.path.join(cred, p, "key.pem")
        st = os.stat(key)
        check(st.st_mode & 0o077 == 0, "%s is readable by others: %o" % (key, st.st_mode & 0o777))
        check(os.getuid() != 0 or st.st_uid == 10001, "%s belongs to uid %d, not the image's user 10001" % (key, st.st_uid))
    gov = open(os.path.join(cred, "governance.xml")).read()
    check("<rtps_protection_kind>SIGN</rtps_protection_kind>" in gov, "--protection sign did not reach the governance")
    print("secure: 12 UAVs in 3 containers (5, 5, 2), simple discovery over %d peers, each container mounting only "
          "its own credentials" % len(peers))


def refusals(tmp):
    bundle = os.path.join(tmp, "ref")
    run(COMPOSE, "--config", PAPER, "--out", bundle)
    p = run(COMPOSE, "--config", PAPER, "--out", bundle, code=2)
    check("refusing to overwrite" in p.stderr and "--force" in p.stderr, "existing --out: %s" % p.stderr)
    os.remove(os.path.join(bundle, "docker-compose.yml"))
    run(COMPOSE, "--config", PAPER, "--out", bundle, "--force", "--agents-per-process", "6")
    c = compose_config(bundle)
    check([k for k in c["services"] if k.startswith("agent")] == ["agents1-6"], "--force did not replace the bundle")
    for k in ("0", "7"):
        p = run(COMPOSE, "--config", PAPER, "--out", os.path.join(tmp, "k" + k), "--agents-per-process", k, code=2)
        check("--agents-per-process: must be in 1..6" in p.stderr, "K = %s: %s" % (k, p.stderr))
    for body, what in (("dds: {peers: '10.0.0.1'}", "dds.peers"), ("dds: {address: 127.0.0.2}", "dds.address"),
                       ("dds: {security: creds}", "dds.security")):
        s = os.path.join(tmp, "host.yaml")
        with open(s, "w") as f:
            f.write("extends: %s\n%s\n" % (PAPER, body))
        p = run(COMPOSE, "--config", s, "--out", os.path.join(tmp, "host"), code=2)
        check(what in p.stderr and not os.path.exists(os.path.join(tmp, "host")), "%s: %s" % (what, p.stderr))
    p = run(COMPOSE, "--config", PAPER, "--out", os.path.join(tmp, "small"), "--subnet", "10.9.0.0/29", code=2)
    check("too few" in p.stderr, "small subnet: %s" % p.stderr)
    p = run(COMPOSE, "--config", os.path.join(tmp, "missing.yaml"), "--out", os.path.join(tmp, "m"), code=2)
    check("missing.yaml" in p.stderr, "missing scenario: %s" % p.stderr)
    print("refusals: existing --out, K = 0 and 7, dds.peers, dds.address, dds.security, a /29 subnet, a missing "
          "scenario; --force replaces")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for case in (paper, secure, refusals):
            case(tmp)
    print("PASS")


if __name__ == "__main__":
    main()
