# syntax=docker/dockerfile:1
# remesh-server image. Build from the repository root:
#
#   podman build --format docker -f docker/Dockerfile --ignorefile docker/Dockerfile.dockerignore \
#       --build-arg BASE=localhost/remesh-base:bookworm -t remesh-server .
#   docker build -f docker/Dockerfile -t remesh-server .     # with registry access (BuildKit
#                                                            # reads docker/Dockerfile.dockerignore)
#
# Targets (see docker/README.md):
#   runtime  (default, last stage)  self-contained: compiles the project in the `build` stage,
#                                   runs a fast unit-test subset, copies the four binaries.
#   prebuilt                        the same runtime image, but with the binaries that
#                                   scripts/build.sh made on the host (build/bin/); for CI on a
#                                   Debian 12 host, where the compile stage would cost minutes.
#
# BASE must be Debian 12 (bookworm): the runtime package names below are bookworm's. Without
# registry access, make it with debootstrap + `podman import` (scripts/container-test.sh does).
ARG BASE=docker.io/library/debian:bookworm-slim

############################################################################ build stage
FROM ${BASE} AS build
ARG JOBS=2
# Unit tests: with RUN_TESTS=1 the build compiles the test executables in TEST_TARGETS (a
# fast subset of tests/; building every test would double the compile time) and ctest runs
# their tests plus cli_test (a smoke test of the two binaries, server SIGTERM included).
# CTEST_ARGS: extra ctest arguments (the real meshes the tests read are in tests/data).
# RUN_TESTS=0 builds only the four binaries (server, worker, client, client-service).
ARG RUN_TESTS=1
ARG TEST_TARGETS="mesh_test quality_test shapes_test io_test ops_test"
ARG CTEST_ARGS="--timeout 300"
ENV DEBIAN_FRONTEND=noninteractive
# The -dev package list lives in one place, scripts/deps.sh; its layer is cached until the
# script changes.
COPY scripts/deps.sh /src/scripts/deps.sh
RUN /src/scripts/deps.sh && apt-get install -y -qq --no-install-recommends binutils \
 && rm -rf /var/lib/apt/lists/*
# Only the source directories (docs/ARCHITECTURE.md §1), so that docker/, README or CI changes do
# not invalidate the compile layer.
COPY CMakeLists.txt CMakePresets.json /src/
COPY cmake/  /src/cmake/
COPY proto/  /src/proto/
COPY core/   /src/core/
COPY server/ /src/server/
COPY client/ /src/client/
COPY tests/  /src/tests/
COPY bench/  /src/bench/
WORKDIR /src
RUN targets="remesh-server remesh-worker remesh-client remesh-client-service"; BUILD_TESTS=OFF; \
    if [ "$RUN_TESTS" = 1 ]; then BUILD_TESTS=ON; targets="$targets $TEST_TARGETS"; fi; \
    cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DREMESH_BUILD_BENCH=OFF \
          -DREMESH_BUILD_TESTS=$BUILD_TESTS \
 && cmake --build /build -j"$JOBS" --target $targets
RUN if [ "$RUN_TESTS" = 1 ]; then \
      tests="^($(echo $TEST_TARGETS | tr ' ' '|'))\.|^cli_test\$"; \
      ctest --test-dir /build --output-on-failure -j"$JOBS" -R "$tests" $CTEST_ARGS; \
    fi
RUN mkdir -p /out/bin \
 && cp /build/bin/remesh-server /build/bin/remesh-worker /build/bin/remesh-client \
       /build/bin/remesh-client-service /out/bin/ \
 && strip --strip-unneeded /out/bin/*

##################################################################### runtime base stage
FROM ${BASE} AS runtime-base
ENV DEBIAN_FRONTEND=noninteractive
# Shared libraries only (no -dev packages); docker/runtime-packages.txt is the list.
COPY docker/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends $(grep -v '^#' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb /tmp/runtime-packages.txt \
 && groupadd --system --gid 10001 remesh \
 && useradd --system --uid 10001 --gid 10001 --home-dir /nonexistent --no-create-home \
            --shell /usr/sbin/nologin remesh
COPY docker/entrypoint.sh /usr/local/bin/remesh-entrypoint
# Configuration: flags after the image name, or these variables (entrypoint.sh maps them).
# Empty means the server's own default.
ENV REMESH_LISTEN=0.0.0.0:50051 \
    REMESH_HEALTH_PORT=50052 \
    REMESH_WORKERS="" \
    REMESH_MAX_QUEUE="" \
    REMESH_MAX_MESH_BYTES="" \
    REMESH_MAX_VERTICES="" \
    REMESH_JOB_TIME_LIMIT="" \
    REMESH_MAX_ITERATIONS="" \
    REMESH_MAX_STREAMS="" \
    REMESH_DRAIN_TIMEOUT="" \
    REMESH_SHUTDOWN_GRACE="" \
    REMESH_TLS_CERT="" \
    REMESH_TLS_KEY="" \
    REMESH_AUTH_TOKEN_FILE=""
# 50051: gRPC (Remesh, GetServerInfo, health, reflection; TLS + token when configured).
# 50052: plaintext health-only listener for the kubelet's native gRPC probe.
EXPOSE 50051 50052
# The server drains on SIGTERM: health NOT_SERVING, no new jobs, waits up to
# REMESH_DRAIN_TIMEOUT (server default 10 s) for running jobs, cancels the rest, closes RPCs
# after REMESH_SHUTDOWN_GRACE (default 3 s), exits 0. It is PID 1 (entrypoint.sh execs it).
# For jobs to finish on stop: drain timeout >= job time limit, and `podman stop -t` /
# terminationGracePeriodSeconds > drain timeout + shutdown grace.
STOPSIGNAL SIGTERM
# Kept by `docker build` and by `podman build --format docker` (the OCI format has no
# HEALTHCHECK). Kubernetes ignores it and uses the probes in docker/k8s/.
HEALTHCHECK --interval=10s --timeout=5s --start-period=10s --retries=3 \
  CMD remesh-client health --server "127.0.0.1:${REMESH_HEALTH_PORT:-50052}" --timeout 3 || exit 1
LABEL org.opencontainers.image.title="remesh-server" \
      org.opencontainers.image.description="High-order surface remeshing gRPC service" \
      org.opencontainers.image.licenses="see LICENSE"
WORKDIR /tmp
ENTRYPOINT ["/usr/local/bin/remesh-entrypoint"]
CMD []

######################################################## prebuilt target (CI on the host)
FROM runtime-base AS prebuilt
COPY build/bin/remesh-server build/bin/remesh-worker build/bin/remesh-client \
     build/bin/remesh-client-service /usr/local/bin/
# Fails the build when a shared library is missing from docker/runtime-packages.txt.
RUN ! ldd /usr/local/bin/remesh-server /usr/local/bin/remesh-worker /usr/local/bin/remesh-client \
         /usr/local/bin/remesh-client-service | grep 'not found'
USER 10001:10001

############################################################ runtime target (default)
FROM runtime-base AS runtime
COPY --from=build /out/bin/remesh-server /out/bin/remesh-worker /out/bin/remesh-client \
     /out/bin/remesh-client-service /usr/local/bin/
RUN ! ldd /usr/local/bin/remesh-server /usr/local/bin/remesh-worker /usr/local/bin/remesh-client \
         /usr/local/bin/remesh-client-service | grep 'not found'
USER 10001:10001
