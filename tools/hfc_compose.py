#!/usr/bin/python3
"""hfc_compose: a docker-compose bundle for any scenario's swarm (docs/docker.md, "Any scenario").

Usage: hfc_compose --config SCENARIO.yaml --out DIR [--agents-per-process K] [--security [--protection P]]
                   [--subnet CIDR] [--force]

Writes DIR/, which `docker-compose -f DIR/docker-compose.yml up` runs with the image hfc:latest
(`scripts/docker_engine image` builds it):
  DIR/docker-compose.yml         the plant, the monitor and one service per agent container of K UAVs
                                 (`hfc_agent --uavs a-b`, sharing participants), each at its own fixed
                                 address on an internal bridge (no route out), UDP only;
  DIR/config/scenario.yaml       the scenario resolved (hfc_sim --print-config: no extends:), mounted
                                 read-only at /etc/hfc, with DIR/config/dds/hfc_profiles.xml beside it;
  DIR/runs/                      where the monitor writes its run;
  DIR/credentials/               with --security: hfc_credentials' files for this scenario.
Discovery: without --security, a Fast DDS discovery server service (hfc_launch --discovery-server) of
which every container is a client.  With --security, simple discovery with every container's address
as an initial peer (HFC_DDS_PEERS): Fast DDS 2.9.1 has no secure discovery server (docs/security.md).
Each container then mounts only the CA, the governance and its own participants' credentials.
The containers run as the user who ran hfc_compose (HFC_UID / HFC_GID override it), who owns runs/ and
the private keys; when root runs it, as the image's user hfc (10001), to whom runs/ and the credentials
are then given.  An existing DIR is refused unless --force, which replaces it whole.
"""
import argparse
import ipaddress
import os
import re
import shutil
import subprocess
import sys

import yaml

BIN = os.path.dirname(os.path.abspath(__file__))
MOUNT = "/etc/hfc"
SECURITY_MOUNT = "/etc/hfc-security"
IMAGE_UID = 10001  # the image's user hfc (docker/Dockerfile)
# Per-host settings that the bundle sets for each container itself (HFC_DDS_ADDRESS, ROS_DISCOVERY_SERVER,
# HFC_DDS_PEERS, HFC_DDS_SECURITY): a scenario that fixes them cannot run in it as written.
HOST_KEYS = ("address", "discovery_server", "peers")


def fail(msg):
    print("hfc_compose: " + msg, file=sys.stderr)
    sys.exit(2)


def resolved_scenario(config):
    """The scenario's text resolved by hfc_sim (every key, no extends:), and its parsed form."""
    r = subprocess.run([os.path.join(BIN, "hfc_sim"), "--config", config, "--print-config"], capture_output=True,
                       text=True)
    if r.returncode != 0:
        fail("%s: %s" % (config, (r.stderr or r.stdout).strip()))
    return r.stdout, yaml.safe_load(r.stdout)


def agent_groups(n, k):
    """UAVs 1..n in consecutive containers of k: [(first, last), ...]."""
    return [(a, min(a + k - 1, n)) for a in range(1, n + 1, k)]


def service_name(group):
    a, b = group
    return "agent%d" % a if a == b else "agents%d-%d" % (a, b)


def participants(group):
    """The credential names of a container's agents (tools/hfc_credentials.py)."""
    return ["agent-%d" % i for i in range(group[0], group[1] + 1)]


def compose_text(scenario, groups, addresses, security, subnet, uid, gid, source, argv):
    """The docker-compose file.  `addresses`: {service: address}."""
    services = ["plant", "monitor"] + [service_name(g) for g in groups]
    peers = ",".join(addresses[s] for s in services)
    server = addresses.get("discovery")
    lines = [
        "# Written by hfc_compose for %s (%d UAVs in %d agent containers%s), with" % (
            scenario["name"], sum(b - a + 1 for a, b in groups), len(groups), ", DDS Security" if security else ""),
        "#   " + " ".join(argv),
        "# from %s.  Run it with the image hfc:latest (scripts/docker_engine image):" % source,
        "#   docker-compose -f docker-compose.yml up -d && docker-compose -f docker-compose.yml logs -f monitor",
        "# The run lands in runs/ (HFC_RUNS), as the user HFC_UID:HFC_GID (default: who wrote this file).",
        "# UDP only, on an internal bridge (no route out); every container binds to its own address (HFC_DDS_ADDRESS).",
    ]
    if security:
        lines.append("# Simple discovery, every container's address an initial peer (HFC_DDS_PEERS): Fast DDS 2.9.1 has no")
        lines.append("# secure discovery server.  Each container mounts the CA, the governance and only its own credentials.")
    else:
        lines.append("# Every container is a client of the discovery server at %s:11811 (ROS_DISCOVERY_SERVER)." % server)
    lines += [
        "x-hfc: &hfc",
        "  image: hfc:latest",
        '  user: "${HFC_UID:-%d}:${HFC_GID:-%d}"' % (uid, gid),
        "  networks: [swarm]",
        '  restart: "no"',
        "x-env: &env",
        "  FASTDDS_DEFAULT_PROFILES_FILE: %s/dds/hfc_profiles.xml" % MOUNT,
        "  HFC_CONFIG: %s/scenario.yaml" % MOUNT,
        "  HFC_HEALTH_FILE: /tmp/hfc.health",
    ]
    if security:
        lines += ["  HFC_DDS_PEERS: %s" % peers, "  HFC_DDS_SECURITY: %s" % SECURITY_MOUNT]
    else:
        lines.append("  ROS_DISCOVERY_SERVER: %s:11811" % server)
    lines.append("")
    lines.append("services:")

    def service(name, command, owners, extra_volumes=()):
        out = ["  %s:" % name, "    <<: *hfc",
               '    command: ["sh", "-c", "exec %s"]' % command.replace('"', '\\"'),
               "    environment: {<<: *env, HFC_DDS_ADDRESS: %s}" % addresses[name],
               "    networks: {swarm: {ipv4_address: %s}}" % addresses[name],
               "    volumes:",
               "      - ${HFC_CONFIG_DIR:-./config}:%s:ro" % MOUNT]
        out += ["      - " + v for v in extra_volumes]
        if security:
            out.append("      - ${HFC_SECURITY_DIR:-./credentials}/ca.pem:%s/ca.pem:ro" % SECURITY_MOUNT)
            out.append("      - ${HFC_SECURITY_DIR:-./credentials}/governance.p7s:%s/governance.p7s:ro" % SECURITY_MOUNT)
            for p in owners:
                out.append("      - ${HFC_SECURITY_DIR:-./credentials}/%s:%s/%s:ro" % (p, SECURITY_MOUNT, p))
        if not security and name != "discovery":
            out.append("    depends_on:")
            out.append("      discovery: {condition: service_healthy}")
        return out

    cfg = '"$$HFC_CONFIG"'
    if not security:
        lines += service("discovery", "hfc_launch --config %s --transport udp --discovery-server --only server" % cfg, [])
        lines += ["    # Healthy while the server's UDP port 11811 (0x2E23) is bound: the clients need nothing else.",
                  "    healthcheck:",
                  '      test: ["CMD-SHELL", "grep -qi \':2E23 \' /proc/net/udp"]',
                  "      interval: 2s", "      timeout: 2s", "      retries: 3", "      start_period: 1s"]
    lines += service("plant", "hfc_plant --config %s --transport udp" % cfg, ["plant"])
    lines += service("monitor", "hfc_monitor --config %s --transport udp --out /runs --overwrite" % cfg, ["monitor"],
                     ["${HFC_RUNS:-./runs}:/runs"])
    for g in groups:
        uavs = "--uav %d" % g[0] if g[0] == g[1] else "--uavs %d-%d" % g
        lines += service(service_name(g), "hfc_agent --config %s --transport udp %s" % (cfg, uavs), participants(g))
    lines += ["", "networks:", "  swarm:", "    driver: bridge", "    internal: true", "    ipam:", "      config:",
              "        - subnet: %s" % subnet, ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", required=True, help="scenario YAML")
    ap.add_argument("--out", required=True, help="the bundle's directory")
    ap.add_argument("--agents-per-process", type=int, default=1, metavar="K",
                    help="UAVs per agent container (the last may hold fewer); default 1")
    ap.add_argument("--security", action="store_true",
                    help="DDS Security: make credentials (hfc_credentials) and mount each container's own")
    ap.add_argument("--protection", choices=["sign", "encrypt"], default="encrypt",
                    help="with --security: every RTPS message signed, or encrypted as well (hfc_credentials)")
    ap.add_argument("--subnet", default="172.29.0.0/24",
                    help="the internal bridge's IPv4 subnet (default 172.29.0.0/24; docker/docker-compose.yml uses 172.28.0.0/24)")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    a = ap.parse_args()
    text, s = resolved_scenario(a.config)
    n = len(s["graph"]["adjacency"])
    dds = s.get("dds", {})
    if a.agents_per_process < 1 or a.agents_per_process > n:
        fail("--agents-per-process: must be in 1..%d (the scenario's UAVs), got %d" % (n, a.agents_per_process))
    for key in HOST_KEYS:
        if key in dds:
            fail("%s sets dds.%s, which is per host: the bundle sets each container's own; remove it" % (a.config, key))
    if dds.get("security") and not a.security:
        fail("%s asks for DDS Security (dds.security): add --security, which makes the bundle's own credentials" % a.config)
    try:
        subnet = ipaddress.IPv4Network(a.subnet)
    except ValueError as e:
        fail("--subnet: %s" % e)
    groups = agent_groups(n, a.agents_per_process)
    hosts = list(subnet.hosts())  # the first is the bridge's gateway
    if len(hosts) < 10 + len(groups):
        fail("--subnet %s has %d addresses: too few for %d agent containers (raise --agents-per-process or widen "
             "the subnet)" % (subnet, len(hosts), len(groups)))
    addresses = {"discovery": str(hosts[1]), "plant": str(hosts[2]), "monitor": str(hosts[3])}
    for i, g in enumerate(groups):
        addresses[service_name(g)] = str(hosts[9 + i])
    if a.security:
        del addresses["discovery"]

    out = os.path.abspath(a.out)
    if os.path.exists(out):
        if not a.force:
            fail("%s exists: refusing to overwrite it (--force replaces it)" % out)
        shutil.rmtree(out)
    os.makedirs(os.path.join(out, "config", "dds"))
    os.makedirs(os.path.join(out, "runs"))
    shutil.copyfile(dds["profiles"], os.path.join(out, "config", "dds", "hfc_profiles.xml"))
    # The container's paths: the profiles beside the scenario, and no host path left in it.
    text = re.sub(r"(?m)^  profiles: .*$", "  profiles: dds/hfc_profiles.xml", text, count=1)
    text = re.sub(r"(?m)^  security: .*\n", "", text)
    text = re.sub(r"(?m)^# resolved from .*$", "# resolved by hfc_compose from " + os.path.abspath(a.config), text, count=1)
    scenario_path = os.path.join(out, "config", "scenario.yaml")
    with open(scenario_path, "w") as f:
        f.write(text)
    if a.security:
        r = subprocess.run([os.path.join(BIN, "hfc_credentials"), "--config", scenario_path, "--out",
                            os.path.join(out, "credentials"), "--protection", a.protection], capture_output=True, text=True)
        if r.returncode != 0:
            shutil.rmtree(out, ignore_errors=True)
            fail("hfc_credentials: " + (r.stderr or r.stdout).strip())
    uid, gid = os.getuid(), os.getgid()
    if uid == 0:  # not root in the containers: the image's user, who must own what they read and write
        uid = gid = IMAGE_UID
        for top in ("runs", "credentials"):
            for root, dirs, files in os.walk(os.path.join(out, top)):
                for p in [root] + [os.path.join(root, x) for x in dirs + files]:
                    os.chown(p, uid, gid)
    with open(os.path.join(out, "docker-compose.yml"), "w") as f:
        f.write(compose_text(s, groups, addresses, a.security, subnet, uid, gid,
                             os.path.abspath(a.config), ["hfc_compose"] + sys.argv[1:]))
    print("wrote %s: %d UAVs in %d agent containers, %s; up with: docker-compose -f %s up -d" % (
        out, n, len(groups), "DDS Security, simple discovery" if a.security else "a discovery server",
        os.path.join(out, "docker-compose.yml")))


if __name__ == "__main__":
    main()
