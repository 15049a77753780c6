# Bionic Swarm on one laptop (docs/deploy.md):
#
#   docker compose -f deploy/docker-compose.yml up -d                   the services
#   docker compose -f deploy/docker-compose.yml --profile sim up -d     … plus simulated agents
#   docker compose -f deploy/docker-compose.yml --profile scale up -d   … with two kriging instances
#
# A second machine runs deploy/docker-compose.host.yml (docs/deploy.md, "Several machines").
#
# DDS networking: every container shares the host's network and IPC namespaces. DDS then works
# as between processes on one machine (shared memory needs the common /dev/shm: with the host
# network but a private /dev/shm, peers believe they share a host and nothing ever matches), and
# BIONIC_DDS_LOCALHOST=1 keeps all of it on loopback, so nothing on the field Wi-Fi can join or
# inject readings into DDS, which has no authentication. Only the gateway faces the phones.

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
  environment: &dds
    BIONIC_DOMAIN_ID: ${BIONIC_DOMAIN_ID:-0}
    BIONIC_DDS_LOCALHOST: ${BIONIC_DDS_LOCALHOST:-1}
    BIONIC_LOG_LEVEL: ${BIONIC_LOG_LEVEL:-info}
    # Passed on only when set in the environment of `docker compose` (past one machine).
    BIONIC_DDS_PROFILES:
    ROS_DISCOVERY_SERVER:

services:
  gateway:
    <<: *bionic
    # With the host network the listeners are the host's: HTTPS on every interface for the
    # phones, plain HTTP on 127.0.0.1 for the laptop's browser and tools.
    command:
      - gateway
      - --https-port
      - "${BIONIC_HTTPS_PORT:-8443}"
      - --http-port
      - "${BIONIC_HTTP_PORT:-8080}"
      - --data-dir
      - /data/gateway
      - --webapp
      - /usr/share/bionic-swarm/webapp
    volumes:
      - gateway:/data/gateway
    healthcheck:
      test: ["CMD", "bionic-healthcheck", "gateway", "${BIONIC_HTTP_PORT:-8080}"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 20s

  recorder:
    <<: *bionic
    command: [recorder, --store, /data/store.sqlite]
    volumes:
      - store:/data
    healthcheck:
      test: ["CMD", "bionic-healthcheck", "recorder", "/data/store.sqlite"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 30s

  # Kriging and the planner are healthy when `bionic status` hears their own heartbeat on DDS.
  # Kriging instances share the sessions by rendezvous hashing of their --id over the instances
  # they hear (`--shard auto`), and take over the sessions of one that falls silent for
  # BIONIC_KRIGING_TAKEOVER_MS; BIONIC_KRIGING_SHARD=I/N pins a static shard instead.
  kriging:
    <<: *bionic
    command:
      - kriging
      - --id
      - kriging-0
      - --shard
      - "${BIONIC_KRIGING_SHARD:-auto}"
      - --takeover-after-ms
      - "${BIONIC_KRIGING_TAKEOVER_MS:-5000}"
    healthcheck: &service-heartbeat
      test: [CMD, bionic, status, --instance, kriging-0, --wait, "4"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 20s

  # A second instance on this machine. With static shards, set BIONIC_KRIGING_SHARD=0/2 and
  # BIONIC_KRIGING_SHARD_1=1/2 (both, or the two would krige some sessions twice).
  kriging-1:
    <<: *bionic
    profiles: [scale]
    command:
      - kriging
      - --id
      - kriging-1
      - --shard
      - "${BIONIC_KRIGING_SHARD_1:-auto}"
      - --takeover-after-ms
      - "${BIONIC_KRIGING_TAKEOVER_MS:-5000}"
    healthcheck:
      <<: *service-heartbeat
      test: [CMD, bionic, status, --instance, kriging-1, --wait, "4"]

  planner:
    <<: *bionic
    command: [planner]
    healthcheck:
      <<: *service-heartbeat
      test: [CMD, bionic, status, --instance, planner, --wait, "4"]

  # Simulated agents in a session created through the gateway's API; not restarted, since each
  # start creates a new session.
  sim:
    <<: *bionic
    profiles: [sim]
    restart: "no"
    entrypoint: [bionic-sim]
    environment:
      <<: *dds
      BIONIC_GATEWAY_URL: http://127.0.0.1:${BIONIC_HTTP_PORT:-8080}
      BIONIC_LAPTOP_KEY_FILE: /data/gateway/laptop.key
      BIONIC_SIM_AGENTS: ${BIONIC_SIM_AGENTS:-4}
      BIONIC_SIM_SEED: ${BIONIC_SIM_SEED:-1}
      BIONIC_SIM_TIME_SCALE: ${BIONIC_SIM_TIME_SCALE:-8}
      BIONIC_SIM_SESSION:
    # The gateway's laptop key, which its loopback listener asks the laptop's tools for.
    volumes:
      - gateway:/data/gateway:ro
    depends_on:
      gateway:
        condition: service_healthy

  # Past one machine: the Fast DDS Discovery Server, on one machine of the network. The others
  # set ROS_DISCOVERY_SERVER=<its address>:<port> (docs/deploy.md).
  discovery:
    <<: *bionic
    profiles: [discovery-server]
    entrypoint: [fast-discovery-server]
    # It shuts down on SIGINT and ignores SIGTERM.
    stop_signal: SIGINT
    command:
      - --server-id
      - "0"
      - --ip-address
      - "${BIONIC_DISCOVERY_ADDRESS:-0.0.0.0}"
      - --port
      - "${BIONIC_DISCOVERY_PORT:-11811}"

volumes:
  store:
  gateway:
