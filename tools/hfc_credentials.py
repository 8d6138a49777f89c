#!/usr/bin/python3
"""hfc_credentials: DDS Security credentials for one scenario's swarm (docs/security.md).

Usage: hfc_credentials --config SCENARIO.yaml --out DIR [--force] [--days N] [--protection sign|encrypt]

Writes, with Debian's openssl:
  DIR/ca.pem, DIR/ca.key         one CA, both the identity and the permissions CA (ECDSA P-256);
  DIR/governance.xml, .p7s       join access control on, discovery and liveliness encrypted, every RTPS
                                 message signed or encrypted (--protection), every hfc topic access-controlled;
  DIR/<name>/cert.pem, key.pem   one identity per participant: plant, monitor, agent-1 .. agent-N, and
                                 hfc_topic (an observer that reads every topic and writes none);
  DIR/<name>/permissions.xml, .p7s
                                 what that participant may publish and subscribe, from the scenario's
                                 graph: agent i reads the virtual errors of its in-neighbours only
                                 (row i of graph.adjacency), and writes only its own state-side topics.
Every signed document is S/MIME (openssl smime -sign -text), as DDS-Security 1.1 specifies.  Private keys
are written with mode 0600.  An existing DIR is refused unless --force, which replaces it whole.
"""
import argparse
import datetime
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

BIN = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    print("hfc_credentials: " + msg, file=sys.stderr)
    sys.exit(2)


def openssl(*args, cwd=None):
    r = subprocess.run(["openssl"] + list(args), cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        fail("openssl %s failed: %s" % (args[0], r.stderr.strip()))
    return r.stdout


def resolved_scenario(config):
    r = subprocess.run([os.path.join(BIN, "hfc_sim"), "--config", config, "--print-config"], capture_output=True,
                       text=True)
    if r.returncode != 0:
        fail("cannot load %s: %s" % (config, r.stderr.strip()))
    return yaml.safe_load(r.stdout)


# Topic names: common/dds/topic_names.hpp.
def state(i): return "hfc/state/uav%d" % i
def error(i): return "hfc/virtual_error/uav%d" % i
def command(i): return "hfc/command/uav%d" % i
def diagnostics(i): return "hfc/diagnostics/uav%d" % i
def agent_status(i): return "hfc/agent/status/uav%d" % i
TELEMETRY, PLANT_STATUS = "hfc/plant/telemetry", "hfc/plant/status"


def roles(n, adjacency):
    """{participant name: (publishes, subscribes)}, least privilege per role."""
    uavs = range(1, n + 1)
    r = {
        "plant": ([state(i) for i in uavs] + [TELEMETRY, PLANT_STATUS],
                  [command(i) for i in uavs] + [agent_status(i) for i in uavs]),
        "monitor": ([], [TELEMETRY, PLANT_STATUS] + [diagnostics(i) for i in uavs] + [agent_status(i) for i in uavs]),
        # hfc_topic (list, echo, hz): an observer that reads every topic and writes none.
        "hfc_topic": ([], [f(i) for f in (state, command, error, diagnostics, agent_status) for i in uavs]
                      + [TELEMETRY, PLANT_STATUS]),
    }
    for i in range(1, n + 1):
        in_neighbours = [j + 1 for j, a in enumerate(adjacency[i - 1]) if a]
        r["agent-%d" % i] = ([error(i), command(i), diagnostics(i), agent_status(i)],
                             [state(i), PLANT_STATUS] + [error(j) for j in in_neighbours])
    return r


def governance_xml(protection):
    """Every RTPS message between the swarm's participants is signed (or encrypted as well), which covers
    every hfc topic at once.  Per-topic protection on top of it cost more and added nothing (bench/
    security_bench.py: with the paper's 6 UAVs on UDP, message-level signing alone ran at 1,426-1,498 steps/s,
    submessage signing alone at 1,185-1,206, both at 1,038-1,092); Fast DDS 2.9.1's payload protection
    failed to decode every BEST_EFFORT lockstep sample here ("Error decoding encoded payload")."""
    kind = {"sign": "SIGN", "encrypt": "ENCRYPT"}[protection]
    return """<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>%s</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>hfc/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
""" % kind


def topics_xml(tag, topics):
    if not topics:
        return ""
    return "        <%s>\n          <topics>\n%s          </topics>\n        </%s>\n" % (
        tag, "".join("            <topic>%s</topic>\n" % t for t in topics), tag)


def permissions_xml(name, subject, not_before, not_after, publishes, subscribes):
    return """<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="%s">
      <subject_name>%s</subject_name>
      <validity><not_before>%s</not_before><not_after>%s</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
%s%s      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
""" % (name, subject, not_before, not_after, topics_xml("publish", publishes), topics_xml("subscribe", subscribes))


def write_private(path, text):
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", required=True, help="scenario YAML (its graph decides who reads whom)")
    ap.add_argument("--out", required=True, help="credentials directory (dds.security / HFC_DDS_SECURITY)")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    ap.add_argument("--days", type=int, default=365, help="validity of every certificate and permission")
    ap.add_argument("--protection", choices=["sign", "encrypt"], default="encrypt",
                    help="every RTPS message of the swarm: signed, or encrypted as well (the default: 3.5 %% slower than signed, docs/security.md)")
    a = ap.parse_args()
    if a.days < 1:
        fail("--days: must be at least 1, got %d" % a.days)
    if shutil.which("openssl") is None:
        fail("openssl is not installed (Debian package openssl; scripts/setup installs it)")
    s = resolved_scenario(a.config)
    adjacency = s["graph"]["adjacency"]
    n = len(adjacency)
    out = os.path.abspath(a.out)
    if os.path.exists(out):
        if not a.force:
            fail("%s exists: refusing to overwrite credentials (--force replaces them)" % out)
        shutil.rmtree(out)
    parent = os.path.dirname(out)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=".hfc_credentials_", dir=parent)  # renamed into place when complete
    try:
        os.chmod(tmp, 0o755)
        days = str(a.days)
        openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "ca.key", cwd=tmp)
        os.chmod(os.path.join(tmp, "ca.key"), 0o600)
        openssl("req", "-x509", "-new", "-key", "ca.key", "-out", "ca.pem", "-days", days, "-sha256",
                "-subj", "/O=hfc/CN=hfc swarm CA", "-addext", "basicConstraints=critical,CA:TRUE",
                "-addext", "keyUsage=critical,keyCertSign,cRLSign,digitalSignature", cwd=tmp)
        smime = ["smime", "-sign", "-text", "-signer", "ca.pem", "-inkey", "ca.key"]
        with open(os.path.join(tmp, "governance.xml"), "w") as f:
            f.write(governance_xml(a.protection))
        openssl(*smime, "-in", "governance.xml", "-out", "governance.p7s", cwd=tmp)
        now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
        not_before = (now - datetime.timedelta(minutes=5)).strftime("%Y-%m-%dT%H:%M:%S")
        not_after = (now + datetime.timedelta(days=a.days)).strftime("%Y-%m-%dT%H:%M:%S")
        ext = os.path.join(tmp, "participant.ext")
        with open(ext, "w") as f:
            f.write("basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n")
        for name, (pub, sub) in roles(n, adjacency).items():
            d = os.path.join(tmp, name)
            os.mkdir(d)
            openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", "key.tmp", cwd=d)
            with open(os.path.join(d, "key.tmp")) as f:
                write_private(os.path.join(d, "key.pem"), f.read())
            os.remove(os.path.join(d, "key.tmp"))
            openssl("req", "-new", "-key", "key.pem", "-out", "cert.csr", "-subj", "/O=hfc/CN=" + name, cwd=d)
            openssl("x509", "-req", "-in", "cert.csr", "-CA", "../ca.pem", "-CAkey", "../ca.key", "-CAcreateserial",
                    "-out", "cert.pem", "-days", days, "-sha256", "-extfile", ext, cwd=d)
            os.remove(os.path.join(d, "cert.csr"))
            subject = openssl("x509", "-in", "cert.pem", "-noout", "-subject", "-nameopt", "RFC2253",
                              cwd=d).strip().split("=", 1)[1].strip()
            with open(os.path.join(d, "permissions.xml"), "w") as f:
                f.write(permissions_xml(name, subject, not_before, not_after, pub, sub))
            openssl("smime", "-sign", "-text", "-signer", "../ca.pem", "-inkey", "../ca.key", "-in",
                    "permissions.xml", "-out", "permissions.p7s", cwd=d)
        os.remove(ext)
        for f in ("ca.srl",):
            if os.path.exists(os.path.join(tmp, f)):
                os.remove(os.path.join(tmp, f))
        os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    print("wrote credentials for %d participants (plant, monitor, agent-1..agent-%d, hfc_topic) to %s" % (
        n + 3, n, out))


if __name__ == "__main__":
    main()
