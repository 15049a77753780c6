# Bionic Swarm on a second (third, …) machine: more kriging, and optionally the planner, joining
# the services of the first machine through its Fast DDS Discovery Server (docs/deploy.md,
# "Several machines"). On machine B, with the first machine's address A:
#
#   export BIONIC_DISCOVERY_SERVER=A:11811 BIONIC_KRIGING_ID=kriging-b
#   docker compose -f deploy/docker-compose.host.yml up -d                      kriging
#   docker compose -f deploy/docker-compose.host.yml --profile planner up -d    … and the planner
#
# Run the planner on one machine only (the first machine's compose file has one too: stop that
# one if it runs here). Every machine uses the same image, BIONIC_DOMAIN_ID and UDP-only
# profile: DDS reaches the others over UDP unicast, discovered only through the server.

x-bionic: &bionic
  image: ${BIONIC_IMAGE:-bionic-swarm:latest}
  build:
    context: ..
    dockerfile: deploy/Dockerfile
    args:
      BASE_IMAGE: ${BIONIC_BASE_IMAGE:-debian:bookworm-slim}
  network_mode: host
  ipc: host
  restart: unless-stopped
  stop_grace_period: 15s
  environment:
    BIONIC_DOMAIN_ID: ${BIONIC_DOMAIN_ID:-0}
    BIONIC_DDS_LOCALHOST: "0"
    BIONIC_DDS_PROFILES: ${BIONIC_DDS_PROFILES:-/usr/share/bionic-swarm/dds/udp-only.xml}
    ROS_DISCOVERY_SERVER: ${BIONIC_DISCOVERY_SERVER:?set BIONIC_DISCOVERY_SERVER=address:port of the Discovery Server}
    BIONIC_LOG_LEVEL: ${BIONIC_LOG_LEVEL:-info}

services:
  # Shares the sessions with every other kriging instance it hears, by its id: give each
  # machine's instance its own.
  kriging:
    <<: *bionic
    command:
      - kriging
      - --id
      - ${BIONIC_KRIGING_ID:?set BIONIC_KRIGING_ID to a name no other kriging instance has}
      - --takeover-after-ms
      - "${BIONIC_KRIGING_TAKEOVER_MS:-5000}"
    healthcheck:
      test: [CMD, bionic, status, --instance, "${BIONIC_KRIGING_ID}", --wait, "4"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 20s

  planner:
    <<: *bionic
    profiles: [planner]
    command: [planner]
    healthcheck:
      test: [CMD, bionic, status, --instance, planner, --wait, "4"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 20s
