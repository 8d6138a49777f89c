# The hfc swarm as containers: the plant, one agent per UAV and the monitor, on a user-defined bridge.
#   docker compose -f docker/docker-compose.yml up            (then: docker compose ... logs -f monitor)
#   docker compose -f docker/docker-compose.yml -f docker/docker-compose.dropout.yml up   (dropout demo)
# DDS: UDP only, no multicast and no shared memory across containers.  Each container binds to its own
# fixed address (HFC_DDS_ADDRESS) and finds the others by unicast peers (HFC_DDS_PEERS, simple
# discovery).  The profiles come from config/ (FASTDDS_DEFAULT_PROFILES_FILE).  The swarm must match
# config/paper.yaml: 6 agents, domain and profile names (checked by tests/integration/docker_test.py).
x-hfc: &hfc
  image: hfc:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  volumes:
    - ../config:/etc/hfc:ro
    - runs:/runs
  networks: [swarm]
  environment: &env
    FASTDDS_DEFAULT_PROFILES_FILE: /etc/hfc/dds/hfc_profiles.xml
    HFC_DDS_PEERS: 172.28.0.10,172.28.0.11,172.28.0.12,172.28.0.13,172.28.0.14,172.28.0.15,172.28.0.16,172.28.0.20
    HFC_CONFIG: ${HFC_CONFIG:-/etc/hfc/paper.yaml}
  restart: "no"

services:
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
    # Not a TTY under compose: plain lines, readable with `docker compose logs -f monitor`.
    command: ["sh", "-c", "exec hfc_monitor --config \"$$HFC_CONFIG\" --transport udp --domain 0 --out /runs/compose"]
    environment: {<<: *env, HFC_DDS_ADDRESS: 172.28.0.20}
    networks: {swarm: {ipv4_address: 172.28.0.20}}

networks:
  swarm:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.0.0/24

volumes:
  runs:
