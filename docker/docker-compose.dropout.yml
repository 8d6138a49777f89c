# Dropout demo: the same swarm on config/faults/mixed.yaml (every injected fault kind, seeded).
#   docker compose -f docker/docker-compose.yml -f docker/docker-compose.dropout.yml up
x-dropout: &dropout
  HFC_CONFIG: /etc/hfc/faults/mixed.yaml
services:
  discovery: {environment: *dropout}
  plant: {environment: *dropout}
  agent1: {environment: *dropout}
  agent2: {environment: *dropout}
  agent3: {environment: *dropout}
  agent4: {environment: *dropout}
  agent5: {environment: *dropout}
  agent6: {environment: *dropout}
  monitor: {environment: *dropout}
