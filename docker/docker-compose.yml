# The hfc swarm as containers: a Fast DDS discovery server, the plant, one agent per UAV and the monitor,
# on an internal bridge (no route out: DDS traffic stays between these containers).
#   scripts/compose_demo                 engine, base image, image, the flight, the monitor's console, cleanup
#   scripts/compose_demo --dropout       the same with docker-compose.dropout.yml
# By hand (docs/docker.md), after `scripts/docker_engine image` has built hfc:latest:
#   docker-compose -f docker/docker-compose.yml up -d && docker-compose -f docker/docker-compose.yml logs -f monitor
# DDS: UDP only, no multicast and no shared memory across containers.  Each container binds to its own
# fixed address (HFC_DDS_ADDRESS) and is a client of the discovery server (ROS_DISCOVERY_SERVER, Fast
# DDS's convention), which hfc_launch --discovery-server starts on 172.28.0.2:11811 with a profile
# whitelisting that address only.  The profiles come from the mounted config/ (FASTDDS_DEFAULT_PROFILES_FILE).
# The swarm must match config/paper.yaml: 6 agents, domain and profile names (tests/integration/docker_test.py).
#   HFC_CONFIG      the scenario, as a path under /etc/hfc (default /etc/hfc/paper.yaml)
#   HFC_CONFIG_DIR  the host directory mounted read-only at /etc/hfc (default config/)
#   HFC_RUNS        the host directory the monitor writes its run into (default runs/compose)
#   HFC_UID/HFC_GID who the processes run as (default the image's user hfc, 10001), so that the run's files
#                   belong to whoever owns HFC_RUNS
x-hfc: &hfc
  image: hfc:latest
  user: "${HFC_UID:-10001}:${HFC_GID:-10001}"
  volumes:
    - ${HFC_CONFIG_DIR:-../config}:/etc/hfc:ro
  networks: [swarm]
  environment: &env
    FASTDDS_DEFAULT_PROFILES_FILE: /etc/hfc/dds/hfc_profiles.xml
    ROS_DISCOVERY_SERVER: 172.28.0.2:11811
    HFC_CONFIG: ${HFC_CONFIG:-/etc/hfc/paper.yaml}
    HFC_HEALTH_FILE: /tmp/hfc.health
  # The image's healthcheck (hfc_health): unhealthy when the process stops making progress.
  restart: "no"
  depends_on:
    discovery: {condition: service_healthy}

services:
  discovery:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_launch --config \"$$HFC_CONFIG\" --transport udp --domain 0 --discovery-server --only server"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.2}
    networks: {swarm: {ipv4_address: 172.28.0.2}}
    depends_on: []
    # Healthy while the server's UDP port 11811 (0x2E23) is bound on its address: the launcher writes no
    # heartbeat, the server is what the clients need.
    healthcheck:
      test: ["CMD-SHELL", "grep -qi ':2E23 ' /proc/net/udp"]
      interval: 2s
      timeout: 2s
      retries: 3
      start_period: 1s
  plant:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_plant --config \"$$HFC_CONFIG\" --transport udp --domain 0"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.10}
    networks: {swarm: {ipv4_address: 172.28.0.10}}
  agent1:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 1"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.11}
    networks: {swarm: {ipv4_address: 172.28.0.11}}
  agent2:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 2"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.12}
    networks: {swarm: {ipv4_address: 172.28.0.12}}
  agent3:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 3"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.13}
    networks: {swarm: {ipv4_address: 172.28.0.13}}
  agent4:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 4"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.14}
    networks: {swarm: {ipv4_address: 172.28.0.14}}
  agent5:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 5"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.15}
    networks: {swarm: {ipv4_address: 172.28.0.15}}
  agent6:
    <<: *hfc
    command: ["sh", "-c", "exec hfc_agent --config \"$$HFC_CONFIG\" --transport udp --domain 0 --uav 6"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.16}
    networks: {swarm: {ipv4_address: 172.28.0.16}}
  monitor:
    <<: *hfc
    # Not a TTY under compose: plain lines, one per second, readable with `docker-compose logs -f monitor`.
    # The run's files (timeseries.csv, summary.json, ...) go to HFC_RUNS on the host, for hfc_plot there.
    command: ["sh", "-c", "exec hfc_monitor --config \"$$HFC_CONFIG\" --transport udp --domain 0 --out /runs --overwrite"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.20}
    networks: {swarm: {ipv4_address: 172.28.0.20}}
    volumes:
      - ${HFC_CONFIG_DIR:-../config}:/etc/hfc:ro
      - ${HFC_RUNS:-../runs/compose}:/runs

networks:
  swarm:
    driver: bridge
    internal: true
    ipam:
      config:
        - subnet: 172.28.0.0/24
