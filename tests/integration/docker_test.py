"""Validates docker/ without a Docker engine (docker_engine_test.py runs it in one): `docker-compose config`
accepts the compose files, and the services agree with config/paper.yaml (one agent per UAV id, the same domain, transport udp,
profiles that exist in config/dds/hfc_profiles.xml, unique addresses, and every service a client of the
discovery server service, which listens on its own address).
Run with /usr/bin/python3 (python3-yaml comes with Debian's docker-compose)."""
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import yaml

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMPOSE = os.path.join(SOURCE, "docker", "docker-compose.yml")
DROPOUT = os.path.join(SOURCE, "docker", "docker-compose.dropout.yml")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def compose_config(*files):
    if not shutil.which("docker-compose"):
        fail("docker-compose is not installed (scripts/setup installs it)")
    args = ["docker-compose"] + sum([["-f", f] for f in files], []) + ["config"]
    p = subprocess.run(args, capture_output=True, text=True, cwd=SOURCE)
    if p.returncode != 0:
        fail("%s rejected: %s" % (" ".join(args), p.stderr.strip()))
    return yaml.safe_load(p.stdout)


def main():
    paper = yaml.safe_load(open(os.path.join(SOURCE, "config", "paper.yaml")))
    ids = [u["id"] for u in paper["uavs"]]
    domain = paper["dds"]["domain"]
    profiles = {e.get("profile_name") for e in ET.parse(os.path.join(SOURCE, "config", "dds", "hfc_profiles.xml")).iter()
                if e.get("profile_name")}
    cfg = compose_config(COMPOSE)
    services = cfg["services"]
    expected = {"discovery", "plant", "monitor"} | {"agent%d" % i for i in ids}
    if set(services) != expected:
        fail("services %s, expected %s (one agent per UAV of config/paper.yaml)" % (sorted(services), sorted(expected)))
    addresses, servers = {}, None
    for name, svc in services.items():
        cmd = " ".join(svc["command"])
        env = svc["environment"]
        if "--transport udp" not in cmd:
            fail("%s: not on UDP (no shared memory across containers): %s" % (name, cmd))
        m = re.search(r"--domain (\d+)", cmd)
        if not m or int(m.group(1)) != domain:
            fail("%s: domain %s, config/paper.yaml says %d" % (name, m.group(1) if m else None, domain))
        if name.startswith("agent"):
            m = re.search(r"--uav (\d+)", cmd)
            if not m or "agent%s" % m.group(1) != name:
                fail("%s runs %s" % (name, cmd))
        if not env.get("FASTDDS_DEFAULT_PROFILES_FILE", "").startswith("/etc/hfc/"):
            fail("%s: FASTDDS_DEFAULT_PROFILES_FILE %s is not the mounted config/" % (name, env.get("FASTDDS_DEFAULT_PROFILES_FILE")))
        addr = env.get("HFC_DDS_ADDRESS")
        if svc["networks"]["swarm"]["ipv4_address"] != addr:
            fail("%s: HFC_DDS_ADDRESS %s is not its address %s" % (name, addr, svc["networks"]["swarm"]))
        addresses[name] = addr
        if "HFC_DDS_PEERS" in env:
            fail("%s: HFC_DDS_PEERS (simple discovery) set beside the discovery server" % name)
        servers = servers or env.get("ROS_DISCOVERY_SERVER")
        if env.get("ROS_DISCOVERY_SERVER") != servers:
            fail("%s: ROS_DISCOVERY_SERVER %s, others %s" % (name, env.get("ROS_DISCOVERY_SERVER"), servers))
        if name != "discovery" and "discovery" not in (svc.get("depends_on") or {}):
            fail("%s does not depend on the discovery service" % name)
        if not any(v["target"] == "/etc/hfc" for v in svc["volumes"] if isinstance(v, dict)) and \
                not any(str(v).endswith(":/etc/hfc:ro") for v in svc["volumes"]):
            fail("%s: config/ is not mounted at /etc/hfc" % name)
    if len(set(addresses.values())) != len(addresses):
        fail("addresses are not unique: %s" % addresses)
    if servers != "%s:11811" % addresses["discovery"]:
        fail("ROS_DISCOVERY_SERVER %s is not the discovery service's address %s:11811" % (servers, addresses["discovery"]))
    if "--discovery-server --only server" not in " ".join(services["discovery"]["command"]):
        fail("the discovery service does not run hfc_launch --discovery-server --only server")
    for p in ("hfc_udp", "hfc_lockstep", "hfc_error", "hfc_record", "hfc_status"):
        if p not in profiles:
            fail("profile %s missing from config/dds/hfc_profiles.xml" % p)
    if cfg["networks"]["swarm"].get("driver") != "bridge":
        fail("the swarm network is not a user-defined bridge")
    dropout = compose_config(COMPOSE, DROPOUT)
    for name, svc in dropout["services"].items():
        path = svc["environment"]["HFC_CONFIG"]
        if not path.startswith("/etc/hfc/") or not os.path.isfile(os.path.join(SOURCE, "config", path[len("/etc/hfc/"):])):
            fail("dropout %s: HFC_CONFIG %s is not a file in config/" % (name, path))
    if cfg["networks"]["swarm"].get("internal") is not True:
        fail("the swarm network is not internal: true (DDS traffic must have no route out)")
    for name, svc in services.items():
        if name != "discovery" and (svc.get("depends_on") or {}).get("discovery", {}).get("condition") != "service_healthy":
            fail("%s does not wait for the discovery service to be healthy" % name)
    if "healthcheck" not in services["discovery"]:
        fail("the discovery service has no healthcheck (the launcher writes no heartbeat)")
    dockerfile = open(os.path.join(SOURCE, "docker", "Dockerfile")).read()
    stages = re.findall(r"^FROM (\S+)", dockerfile, re.M)
    if stages != ["debian:bookworm-slim"]:
        fail("Dockerfile stages %s, expected one on debian:bookworm-slim" % stages)
    for needle in ("COPY stage/ /", "packages.txt", "USER hfc", "HEALTHCHECK", "hfc_health", "HFC_HEALTH_FILE"):
        if needle not in dockerfile:
            fail("Dockerfile lacks %s" % needle)
    if "kill -0" in dockerfile:
        fail("Dockerfile's healthcheck is kill -0 (true while PID 1 exists)")
    print("compose: %d services agree with config/paper.yaml (UAVs %s, domain %d, udp, discovery server %s); dropout "
          "override valid; internal network; Dockerfile from the install tree, non-root, heartbeat healthcheck" % (len(services), ids, domain, servers))


if __name__ == "__main__":
    main()
