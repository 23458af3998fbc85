#!/usr/bin/env bash
# Container test: builds the remesh-server image with podman and checks it end to end.
#
#   bash scripts/container-test.sh            # after scripts/build.sh, from the repo root
#
#  1. installs podman, runc and debootstrap from Debian when missing (root only);
#  2. writes a project-local containers.conf/storage.conf (runc, cgroupfs, lowered ulimits,
#     overlay storage; see docs/SERVICE-NOTES.md §3) under build/containers/ and points
#     CONTAINERS_CONF / CONTAINERS_STORAGE_CONF at them; system files stay untouched;
#  3. base image: debootstrap --variant=minbase bookworm from the host's Debian mirror,
#     cached as a tarball in $REMESH_BASE_CACHE (default /var/tmp/remesh-base), imported as
#     localhost/remesh-base:bookworm (no registry is reachable here);
#  4. podman build of docker/Dockerfile, target `prebuilt` (host-built binaries from build/bin,
#     ~30 s) or, with REMESH_CONTAINER_BUILD=full, target `runtime` (compiles in the image);
#  5. runs the image on 127.0.0.1 (random published ports), waits for health with the host's
#     build/bin/remesh-client, checks the image's HEALTHCHECK, non-root user, PID 1;
#  6. submits a job through the published port (a generated icosphere OBJ), checks the
#     result and the metrics files;
#  7. starts a second job (tests/data/spot.obj), sends SIGTERM with
#     `podman stop` while it runs, checks that the job still completes (drain) and that the
#     server exited 0; the container is always removed (trap).
#
# Environment:
#   REMESH_CONTAINER_BUILD=prebuilt|full   which image to build (default prebuilt)
#   REMESH_CONTAINER_TEST=skip             skip the whole test (exit 0)
#   REMESH_BASE_CACHE=DIR                  base tarball cache (default /var/tmp/remesh-base)
#   REMESH_BASE_REFRESH=1                  re-run debootstrap even when the tarball is cached
#   REMESH_CONTAINER_STORAGE=DIR           podman graphroot (default /var/tmp/remesh-containers)
#   REMESH_IMAGE=NAME                      image tag (default localhost/remesh-server:ci)
#   REMESH_CONTAINER_KEEP=1                keep a failed test's container (for debugging)
#   REMESH_CONTAINER_STOP_AFTER=base|build stop after that step (debugging the set-up)
# Prints a timing summary at the end. Exit 0: passed or skipped (with a SKIP line); 1: failed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
T0=$SECONDS

log() { printf '[container-test %3ds] %s\n' "$((SECONDS - T0))" "$*"; }
die() { printf '[container-test] FAIL: %s\n' "$*" >&2; exit 1; }
skip() { printf '[container-test] SKIP: %s\n' "$*"; exit 0; }

[[ ${REMESH_CONTAINER_TEST:-} == skip ]] && skip "REMESH_CONTAINER_TEST=skip"

MODE=${REMESH_CONTAINER_BUILD:-prebuilt}
[[ $MODE == prebuilt || $MODE == full ]] || die "REMESH_CONTAINER_BUILD must be prebuilt or full"
BASE_CACHE=${REMESH_BASE_CACHE:-/var/tmp/remesh-base}
STORAGE=${REMESH_CONTAINER_STORAGE:-/var/tmp/remesh-containers}
IMAGE=${REMESH_IMAGE:-localhost/remesh-server:ci}
SUITE=bookworm
BASE_IMAGE=localhost/remesh-base:$SUITE
CLIENT=$ROOT/build/bin/remesh-client
SERVER=$ROOT/build/bin/remesh-server
CONF_DIR=$ROOT/build/containers

STOP_AFTER=${REMESH_CONTAINER_STOP_AFTER:-}
[[ $STOP_AFTER == base ]] || [[ -x $CLIENT ]] || die "$CLIENT missing: run scripts/build.sh first"
[[ $STOP_AFTER == base || $MODE == full || -x $SERVER ]] || die "$SERVER missing: run scripts/build.sh first"

# ------------------------------------------------------------------ 1. tools from Debian
need=()
command -v podman >/dev/null || need+=(podman)
command -v runc >/dev/null || need+=(runc)
command -v debootstrap >/dev/null || need+=(debootstrap)
if ((${#need[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    skip "needs root (rootful podman, see docs/SERVICE-NOTES.md §3) to install ${need[*]}"
  fi
  log "installing ${need[*]} from Debian"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}" \
      netavark aardvark-dns iptables containernetworking-plugins conmon >/dev/null \
    || skip "could not install ${need[*]} with apt-get"
fi
[[ $(id -u) -eq 0 ]] || skip "rootful podman needed (this script is not run as root)"

# ------------------------------------------- 2. project-local podman configuration
# The host forbids raising RLIMIT_NOFILE/NPROC (no CAP_SYS_RESOURCE) and podman's defaults
# are above its hard limits; crun refuses the hybrid cgroup layout, runc works.
hard_nofile=$(ulimit -Hn); hard_nproc=$(ulimit -Hu)
nofile=20000; nproc=4096
[[ $hard_nofile != unlimited && $hard_nofile -lt $nofile ]] && nofile=$hard_nofile
[[ $hard_nproc != unlimited && $hard_nproc -lt $nproc ]] && nproc=$hard_nproc
mkdir -p "$CONF_DIR" "$STORAGE"
cat >"$CONF_DIR/containers.conf" <<EOF
# Written by scripts/container-test.sh; see docs/SERVICE-NOTES.md §3.
[containers]
default_ulimits = ["nofile=$nofile:$nofile", "nproc=$nproc:$nproc"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
cat >"$CONF_DIR/storage.conf" <<EOF
# Written by scripts/container-test.sh.
[storage]
driver = "overlay"
graphroot = "$STORAGE/storage"
runroot = "/run/remesh-containers"
EOF
export CONTAINERS_CONF=$CONF_DIR/containers.conf
export CONTAINERS_STORAGE_CONF=$CONF_DIR/storage.conf
podman info --format '{{.Host.OCIRuntime.Name}} {{.Store.GraphDriverName}}' >/dev/null \
  || die "podman info failed with $CONTAINERS_CONF"
log "podman $(podman version --format '{{.Client.Version}}'): runtime runc, overlay storage in $STORAGE"

# ----------------------------------------------------------- 3. base image (cached)
# Only the Debian mirror is reachable: take the host's mirror for debootstrap and give the
# image the same apt sources (main + updates + security).
host_uri() {  # host_uri security|main: first matching Debian URI in the host's apt sources
  local want=$1 f u
  for f in /etc/apt/sources.list.d/*.sources /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -r $f ]] || continue
    if [[ $f == *.sources ]]; then
      u=$(awk '/^URIs:/ {for (i = 2; i <= NF; i++) print $i}' "$f")
    else
      u=$(awk '$1 == "deb" {for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) {print $i; break}}' "$f")
    fi
    while read -r u; do
      [[ $u == */debian-security* ]] && [[ $want == security ]] && { echo "${u%/}"; return; }
      [[ $u == */debian ]] || [[ $u == */debian/ ]] && [[ $want == main ]] && { echo "${u%/}"; return; }
    done <<<"$u"
  done
  [[ $want == security ]] && echo http://deb.debian.org/debian-security || echo http://deb.debian.org/debian
}
MIRROR=${REMESH_DEBIAN_MIRROR:-$(host_uri main)}
SECURITY_MIRROR=${REMESH_DEBIAN_SECURITY_MIRROR:-$(host_uri security)}
TARBALL=$BASE_CACHE/$SUITE-minbase.tar
KEY="$SUITE minbase $MIRROR $SECURITY_MIRROR v1"

make_base_tarball() {
  local rootfs=$BASE_CACHE/rootfs.tmp
  mkdir -p "$BASE_CACHE"
  rm -rf "$rootfs"
  log "debootstrap --variant=minbase $SUITE from $MIRROR (about 1-2 min)"
  debootstrap --variant=minbase "$SUITE" "$rootfs" "$MIRROR" >"$BASE_CACHE/debootstrap.log" 2>&1 \
    || { tail -20 "$BASE_CACHE/debootstrap.log"; die "debootstrap failed"; }
  rm -f "$rootfs/etc/apt/sources.list"
  cat >"$rootfs/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $MIRROR
Suites: $SUITE $SUITE-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $SECURITY_MIRROR
Suites: $SUITE-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  # Like the official slim images: no recommends, no cached .debs, no translations.
  cat >"$rootfs/etc/apt/apt.conf.d/90remesh-container" <<'EOF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
Acquire::Languages "none";
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Binary::apt::APT::Keep-Downloaded-Packages "false";
EOF
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/log/*.log
  tar --numeric-owner -C "$rootfs" -cf "$TARBALL.tmp" .
  mv "$TARBALL.tmp" "$TARBALL"
  echo "$KEY" >"$TARBALL.key"
  rm -rf "$rootfs"
}

t=$SECONDS
if [[ ${REMESH_BASE_REFRESH:-0} == 1 || ! -s $TARBALL || $(cat "$TARBALL.key" 2>/dev/null) != "$KEY" ]]; then
  make_base_tarball
  podman rmi -f "$BASE_IMAGE" >/dev/null 2>&1 || true
fi
# Re-import when the tarball is newer than the image (podman keeps the tarball's digest as
# a label for this).
digest=$(cksum <"$TARBALL.key" | cut -d' ' -f1)-$(stat -c %Y "$TARBALL")
if [[ $(podman image inspect --format '{{index .Labels "remesh.base.key"}}' "$BASE_IMAGE" 2>/dev/null) != "$digest" ]]; then
  log "podman import $TARBALL -> $BASE_IMAGE"
  podman import --quiet \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["/bin/bash"]' \
    --change "LABEL remesh.base.key=$digest" \
    "$TARBALL" "$BASE_IMAGE" >/dev/null
fi
BASE_SECS=$((SECONDS - t))
log "base image $BASE_IMAGE ready (${BASE_SECS}s)"
[[ $STOP_AFTER == base ]] && { log "stopping after the base image"; exit 0; }

# ------------------------------------------------------------------ 4. image build
TARGET=prebuilt; [[ $MODE == full ]] && TARGET=runtime
t=$SECONDS
log "podman build --target $TARGET -> $IMAGE"
# Builder containers left by an interrupted earlier build (none while another build runs).
if ! pgrep -f '^podman build' >/dev/null; then
  podman ps -a --external --format '{{.ID}} {{.Names}}' \
    | awk '$2 ~ /-working-container$/ {print $1}' | xargs -r podman rm -f >/dev/null 2>&1 || true
fi
build_args=(--format docker --layers --force-rm --runtime runc
            --build-arg "BASE=$BASE_IMAGE" --build-arg "JOBS=$(nproc)"
            -f docker/Dockerfile --ignorefile docker/Dockerfile.dockerignore
            --target "$TARGET" -t "$IMAGE")
podman build "${build_args[@]}" . >"$CONF_DIR/build.log" 2>&1 \
  || { tail -40 "$CONF_DIR/build.log"; die "podman build failed (log: $CONF_DIR/build.log)"; }
BUILD_SECS=$((SECONDS - t))
IMAGE_SIZE=$(podman image inspect --format '{{.Size}}' "$IMAGE")
log "image built in ${BUILD_SECS}s, $((IMAGE_SIZE / 1000000)) MB"
# No `podman image prune` here: the build stage's layer cache consists of untagged images.
[[ $STOP_AFTER == build ]] && { log "stopping after the image build"; exit 0; }

# ------------------------------------------------------------------- 5. run + health
NAME=remesh-ct-$$
WORK=$(mktemp -d /tmp/remesh-ct.XXXXXX)
cleanup() {
  local rc=$?
  if [[ ${REMESH_CONTAINER_KEEP:-0} == 1 && $rc -ne 0 ]]; then
    log "keeping container $NAME (REMESH_CONTAINER_KEEP=1)"
  else
    podman rm -f -t 0 "$NAME" >/dev/null 2>&1 || true
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Podman 4.3 tries to create systemd timers for the image's HEALTHCHECK and logs an error when
# there is no systemd (harmless: `podman healthcheck run` works without them). Such stderr
# goes to a file, shown only on failure.
quiet_podman() {  # quiet_podman ARGS...: podman with stderr kept in $WORK/podman.err
  podman "$@" 2>"$WORK/podman.err" && return 0
  local rc=$?; grep -v 'systemd connection' "$WORK/podman.err" >&2 || true; return "$rc"
}

JOB_LIMIT=120
t_run=$SECONDS; t_run_ns=$(date +%s%N)
quiet_podman run -d --name "$NAME" --health-interval disable \
  -p 127.0.0.1::50051 -p 127.0.0.1::50052 \
  -e REMESH_WORKERS=2 -e REMESH_MAX_QUEUE=8 -e REMESH_JOB_TIME_LIMIT=$JOB_LIMIT \
  -e REMESH_DRAIN_TIMEOUT=$JOB_LIMIT -e REMESH_SHUTDOWN_GRACE=3 \
  --memory 2g --pids-limit 512 \
  "$IMAGE" >/dev/null || die "podman run failed"
host_port() { podman port "$NAME" "$1/tcp" | head -1 | sed 's/.*://'; }
PORT=$(host_port 50051); HPORT=$(host_port 50052)
[[ -n $PORT && -n $HPORT ]] || die "no published ports"
log "container $NAME: gRPC 127.0.0.1:$PORT, health 127.0.0.1:$HPORT"

healthy=0
for _ in $(seq 1 300); do
  if "$CLIENT" health --server "127.0.0.1:$PORT" --timeout 1 >"$WORK/health.out" 2>&1; then healthy=1; break; fi
  [[ $(podman inspect --format '{{.State.Running}}' "$NAME") == true ]] || break
  sleep 0.1
done
HEALTHY_MS=$((($(date +%s%N) - t_run_ns) / 1000000))
if ((!healthy)); then
  cat "$WORK/health.out"; podman logs "$NAME" 2>&1 | tail -30
  die "server did not become healthy"
fi
log "healthy $HEALTHY_MS ms after podman run: $(tr '\n' ' ' <"$WORK/health.out")"
"$CLIENT" health --server "127.0.0.1:$HPORT" --timeout 2 >/dev/null 2>&1 \
  || die "plaintext health port (container 50052) does not answer"
"$CLIENT" info --server "127.0.0.1:$PORT" --timeout 5 >"$WORK/info.out" 2>&1 || die "info failed: $(cat "$WORK/info.out")"
log "info: $(tr '\n' ' ' <"$WORK/info.out" | cut -c1-200)"
podman healthcheck run "$NAME" >/dev/null 2>&1 || die "the image's HEALTHCHECK failed"
[[ $(podman exec "$NAME" id -u) == 10001 ]] || die "server does not run as uid 10001"
[[ $(podman exec "$NAME" cat /proc/1/comm) == remesh-server ]] || die "PID 1 is not remesh-server"
log "HEALTHCHECK ok, uid 10001, PID 1 = remesh-server"

# ------------------------------------------------------------------------- 6. jobs
# An icosphere (subdivided icosahedron, 642 vertices), written here so no data is needed.
icosphere() {
  awk -v levels=3 'BEGIN {
    t = (1 + sqrt(5)) / 2; n = 0
    split("-1 t 0 1 t 0 -1 -t 0 1 -t 0 0 -1 t 0 1 t 0 -1 -t 0 1 -t t 0 -1 t 0 1 -t 0 -1 -t 0 1", c, " ")
    for (i = 0; i < 12; i++) {
      for (k = 0; k < 3; k++) { s = c[3 * i + k + 1]; v[k] = (s == "t") ? t : (s == "-t") ? -t : s + 0 }
      add(v[0], v[1], v[2])
    }
    split("0 11 5 0 5 1 0 1 7 0 7 10 0 10 11 1 5 9 5 11 4 11 10 2 10 7 6 7 1 8 3 9 4 3 4 2 3 2 6 3 6 8 3 8 9 4 9 5 2 4 11 6 2 10 8 6 7 9 8 1", f, " ")
    nf = 20; for (i = 0; i < 60; i++) F[i] = f[i + 1]
    for (l = 0; l < levels; l++) {
      m = 0; delete mid
      for (i = 0; i < nf; i++) {
        a = F[3 * i]; b = F[3 * i + 1]; cc = F[3 * i + 2]
        ab = midp(a, b); bc = midp(b, cc); ca = midp(cc, a)
        G[m++] = a; G[m++] = ab; G[m++] = ca;  G[m++] = b; G[m++] = bc; G[m++] = ab
        G[m++] = cc; G[m++] = ca; G[m++] = bc; G[m++] = ab; G[m++] = bc; G[m++] = ca
      }
      nf *= 4; for (i = 0; i < m; i++) F[i] = G[i]
    }
    for (i = 0; i < n; i++) printf "v %.9f %.9f %.9f\n", X[i], Y[i], Z[i]
    for (i = 0; i < nf; i++) printf "f %d %d %d\n", F[3 * i] + 1, F[3 * i + 1] + 1, F[3 * i + 2] + 1
  }
  function add(x, y, z,   r) { r = sqrt(x * x + y * y + z * z); X[n] = x / r; Y[n] = y / r; Z[n] = z / r; return n++ }
  function midp(a, b,   k) {
    k = (a < b) ? a "_" b : b "_" a
    if (!(k in mid)) mid[k] = add((X[a] + X[b]) / 2, (Y[a] + Y[b]) / 2, (Z[a] + Z[b]) / 2)
    return mid[k]
  }'
}
icosphere >"$WORK/icosphere.obj"

check_result() {  # check_result NAME: the result and metrics files of job NAME
  local name=$1 out=$WORK/$1.out.obj metrics=$WORK/$1.metrics.jsonl nv nf
  [[ -s $out ]] || die "job $name: no result file"
  nv=$(grep -c '^v ' "$out" || true); nf=$(grep -c '^f ' "$out" || true)
  ((nv > 0 && nf > 0)) || die "job $name: result has $nv vertices, $nf faces"
  [[ -s $metrics ]] || die "job $name: no metrics file"
  # JSON Lines: every line one object; the last one is the summary.
  if grep -qv '^[[:space:]]*{.*}[[:space:]]*$' "$metrics"; then die "job $name: metrics are not JSON Lines"; fi
  RESULT="$nv vertices, $nf faces, $(wc -l <"$metrics") metrics lines; last: $(tail -1 "$metrics" | cut -c1-160)"
}
submit() {  # submit NAME IN [job options]: runs a job through the published port
  local name=$1 in=$2; shift 2
  "$CLIENT" submit "$in" "$WORK/$name.out.obj" --server "127.0.0.1:$PORT" \
      --metrics "$WORK/$name.metrics.jsonl" --quiet "$@" >"$WORK/$name.log" 2>&1
}
job_failed() {
  cat "$WORK/$1.log"; podman logs "$NAME" 2>&1 | grep -v 'systemd connection' | tail -20
  die "job $1 failed"
}
t=$SECONDS
submit icosphere "$WORK/icosphere.obj" --optimize 3 || job_failed icosphere
check_result icosphere
log "job icosphere ok in $((SECONDS - t))s: $RESULT"

# ------------------------------------------ 7. SIGTERM with a job in flight, exit 0
# A second job runs while `podman stop` sends SIGTERM: the server stops taking jobs, drains
# (REMESH_DRAIN_TIMEOUT), so the job still completes, and then exits 0.
SPOT=$ROOT/tests/data/spot.obj
if [[ -r $SPOT ]]; then DRAIN_IN=$SPOT; DRAIN_OPTS=(--optimize 30)   # ~3 s
else DRAIN_IN=$WORK/icosphere.obj; DRAIN_OPTS=(--optimize 60); log "no $SPOT: drain job uses the icosphere"; fi
t=$SECONDS
submit drain "$DRAIN_IN" "${DRAIN_OPTS[@]}" & job_pid=$!
# Stop once the job is running (its first metrics line is written), at most after 30 s.
for _ in $(seq 1 300); do
  [[ -s $WORK/drain.metrics.jsonl ]] && break
  kill -0 "$job_pid" 2>/dev/null || break
  sleep 0.1
done
t_stop=$SECONDS
quiet_podman stop -t $((JOB_LIMIT + 15)) "$NAME" >/dev/null || die "podman stop failed"
STOP_SECS=$((SECONDS - t_stop))
wait "$job_pid" || job_failed drain
check_result drain
# Was the job still running when SIGTERM came? (server log: shutdown before the job's line)
in_flight=no
podman logs "$NAME" 2>&1 | grep -E '"event":"(shutdown|job)"' | tail -2 | head -1 | grep -q '"shutdown"' \
  && in_flight=yes
log "job drain (${DRAIN_IN##*/}) ok in $((SECONDS - t))s, in flight at SIGTERM: $in_flight: $RESULT"
rc=$(podman inspect --format '{{.State.ExitCode}}' "$NAME")
if [[ $rc != 0 ]]; then
  podman logs "$NAME" 2>&1 | grep -v 'systemd connection' | tail -30
  die "server exited $rc after SIGTERM (expected 0)"
fi
log "podman stop (SIGTERM): exit code 0 after ${STOP_SECS}s"

echo "[container-test] PASS: mode=$MODE base=${BASE_SECS}s build=${BUILD_SECS}s" \
     "size=$((IMAGE_SIZE / 1000000))MB start-to-healthy=${HEALTHY_MS}ms" \
     "stop=${STOP_SECS}s(drain in flight: $in_flight)" \
     "total=$((SECONDS - T0))s"
