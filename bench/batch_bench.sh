#!/usr/bin/env bash
# Throughput of `remesh-client batch` with 1, 2 and 3 local remesh-server replicas (one worker
# each; --jobs = 2 x replicas) on the same 40 inputs: the 6 vendored real meshes and 34
# lat-long spheres (n = 20..53), job `--optimize 5 --adapt --target-edge-rel 1`.
# The replicas share this machine's cores: on a machine with fewer cores than replicas the
# figures show the batch path's overhead and balance, not a cluster's scaling.
# Usage: bench/batch_bench.sh [BIN_DIR (build/bin)] [WORK_DIR (/tmp/batch_bench)]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$(cd "${1:-$ROOT/build/bin}" && pwd)
WORK=${2:-/tmp/batch_bench}
rm -rf "$WORK" && mkdir -p "$WORK/in" && cd "$WORK"
cp "$ROOT"/tests/data/*.obj in/
for n in $(seq 20 53); do "$BIN/remesh-client" generate latlong-sphere "in/sphere-$n.obj" --n "$n"; done
verts=$(cat in/*.obj | grep -c '^v ')
files=$(ls in/*.obj | wc -l)
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; done' EXIT
printf '%-9s %6s %9s %8s %12s\n' replicas files seconds jobs/s vertices/s
for r in 1 2 3; do
  targets=()
  for i in $(seq 1 "$r"); do
    rm -f "s$i.port"
    "$BIN/remesh-server" --listen 127.0.0.1:0 --port-file "s$i.port" --workers 1 2>"s$i.log" &
    PIDS+=($!)
    for _ in $(seq 1 200); do [[ -s s$i.port ]] && break; sleep 0.05; done
    targets+=("127.0.0.1:$(cat "s$i.port")")
  done
  target=$(IFS=,; echo "${targets[*]}")
  rm -rf out
  t0=$(date +%s.%N)
  "$BIN/remesh-client" batch in out --server "$target" --jobs $((2 * r)) --quiet \
    --optimize 5 --adapt --target-edge-rel 1
  t1=$(date +%s.%N)
  python3 -c "
s = $t1 - $t0
print(f'{$r:<9d} {$files:6d} {s:9.2f} {$files / s:8.2f} {$verts / s:12.0f}')"
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  PIDS=()
done
echo "($verts input vertices in all; $(nproc) cores)"
