# The dropout demo under compose: the same swarm on config/dropout_demo.yaml (every kind of communication
# fault, one after another, seeded; as scripts/dropout_demo).
#   scripts/compose_demo --dropout
#   docker-compose -f docker/docker-compose.yml -f docker/docker-compose.dropout.yml up -d
x-dropout: &dropout
  HFC_CONFIG: ${HFC_CONFIG:-/etc/hfc/dropout_demo.yaml}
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
