# remesh-server with compose (docker compose, or podman-compose). From the repository root:
#   docker compose -f docker/compose.yaml up -d --build
#   build/bin/remesh-client health --server 127.0.0.1:50051
#   docker compose -f docker/compose.yaml down          # SIGTERM, graceful drain
# Without registry access, make a Debian 12 base image first and pass it as REMESH_BASE
# (see docker/README.md), e.g. REMESH_BASE=localhost/remesh-base:bookworm.
name: remesh

services:
  remesh-server:
    image: ${REMESH_IMAGE:-localhost/remesh-server:latest}
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: runtime
      args:
        BASE: ${REMESH_BASE:-docker.io/library/debian:bookworm-slim}
        JOBS: "2"
    # 50051: gRPC (Remesh, GetServerInfo, health, reflection); 50052: plaintext health only.
    # Loopback only; publish on 0.0.0.0 only together with TLS + an auth token (see below).
    ports:
      - "127.0.0.1:${REMESH_PORT:-50051}:50051"
      - "127.0.0.1:${REMESH_HEALTH_HOST_PORT:-50052}:50052"
    # Limits of the service (docker/entrypoint.sh maps them to remesh-server flags; empty =
    # the server's default). Keep REMESH_WORKERS <= the CPU limit below.
    environment:
      REMESH_LISTEN: "0.0.0.0:50051"
      REMESH_HEALTH_PORT: "50052"
      REMESH_WORKERS: "2"
      REMESH_MAX_QUEUE: "16"
      REMESH_MAX_MESH_BYTES: "1073741824"   # 1 GiB upload cap
      REMESH_MAX_VERTICES: "20000000"
      REMESH_JOB_TIME_LIMIT: "600"          # seconds
      # On SIGTERM: wait up to REMESH_DRAIN_TIMEOUT for running jobs (= the job time limit, so
      # they finish), then close RPCs after REMESH_SHUTDOWN_GRACE; stop_grace_period > both.
      REMESH_DRAIN_TIMEOUT: "600"
      REMESH_SHUTDOWN_GRACE: "5"
      # TLS and a bearer token: mount the files (e.g. the secrets below) and set
      # REMESH_TLS_CERT: /run/secrets/remesh-tls-cert
      # REMESH_TLS_KEY: /run/secrets/remesh-tls-key
      # REMESH_AUTH_TOKEN_FILE: /run/secrets/remesh-token
    healthcheck:
      test: ["CMD-SHELL", "remesh-client health --server 127.0.0.1:50052 --timeout 3 || exit 1"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 10s
    # remesh-server is PID 1 and drains on SIGTERM: finish or cancel running jobs, exit 0.
    stop_signal: SIGTERM
    stop_grace_period: 630s                 # drain 600 s + grace 5 s + margin
    restart: unless-stopped
    read_only: true
    tmpfs:
      - /tmp
    cap_drop: [ALL]
    security_opt:
      - no-new-privileges:true
    # Listing ulimits replaces the engine's defaults: give both (hosts without
    # CAP_SYS_RESOURCE, like this project's CI machine, refuse podman's larger nproc default).
    ulimits:
      nofile: {soft: 20000, hard: 20000}
      nproc: {soft: 4096, hard: 4096}
    deploy:
      resources:
        limits:
          cpus: "2"
          memory: 4g
          pids: 512
        reservations:
          cpus: "1"
          memory: 1g
