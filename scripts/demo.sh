#!/usr/bin/env bash
# Demo (Fig. 1): installs what is missing, builds, starts remesh-server on a free port,
# generates the 40x40 lat-long mesh of the harmonic surface r = 1 + 0.5 Y, submits it with
# --reference harmonic:eps=0.5 --optimize 10, prints the per-iteration metrics, writes the
# result under build/demo/, stops the server (SIGTERM, graceful) and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

# DEMO_BIN=DIR uses binaries built elsewhere (skips deps and build).
if [[ -z ${DEMO_BIN:-} ]]; then
  scripts/deps.sh
  scripts/build.sh --target remesh-server remesh-worker remesh-client
fi
BIN=${DEMO_BIN:-$ROOT/build/bin}
OUT=${DEMO_OUT:-$ROOT/build/demo}
mkdir -p "$OUT"
SERVER_PID=
stop_server() {
  if [[ -n $SERVER_PID ]] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -TERM "$SERVER_PID"
    local rc=0
    wait "$SERVER_PID" || rc=$?
    SERVER_PID=
    return $rc
  fi
}
trap 'stop_server || true' EXIT

rm -f "$OUT/port"
"$BIN/remesh-server" --listen 127.0.0.1:0 --port-file "$OUT/port" --drain-timeout 5 \
  2>"$OUT/server.log" &
SERVER_PID=$!
for _ in $(seq 1 200); do [[ -s $OUT/port ]] && break; sleep 0.05; done
[[ -s $OUT/port ]] || { echo "demo: the server did not start:"; cat "$OUT/server.log"; exit 1; }
ADDR=127.0.0.1:$(cat "$OUT/port")
echo "== server on $ADDR: $("$BIN/remesh-client" health --server "$ADDR")"
"$BIN/remesh-client" info --server "$ADDR"

echo "== 40x40 lat-long mesh of the harmonic surface (eps = 0.5)"
"$BIN/remesh-client" generate latlong-harmonic "$OUT/harmonic40.obj" --n 40 --eps 0.5

JOB=(--reference harmonic:eps=0.5 --optimize 10)
echo "== submit ${JOB[*]}"
if ! "$BIN/remesh-client" submit "$OUT/harmonic40.obj" "$OUT/harmonic40-optimized.obj" \
     --server "$ADDR" --metrics "$OUT/metrics.jsonl" "${JOB[@]}" 2>"$OUT/submit.err"; then
  cat "$OUT/submit.err"
  if grep -q "not available" "$OUT/submit.err"; then
    # Stages land over time: run with what this build has (the input metrics).
    JOB=(--reference harmonic:eps=0.5)
    echo "== optimize is not in this build yet; submit ${JOB[*]}"
    "$BIN/remesh-client" submit "$OUT/harmonic40.obj" "$OUT/harmonic40-optimized.obj" \
      --server "$ADDR" --metrics "$OUT/metrics.jsonl" "${JOB[@]}"
  else
    exit 1
  fi
else
  cat "$OUT/submit.err"
fi

echo "== per-iteration metrics ($OUT/metrics.jsonl)"
python3 - "$OUT/metrics.jsonl" <<'PY' || cat "$OUT/metrics.jsonl"
import json, sys
cols = ["stage", "iteration", "vertices", "min_angle_deg", "max_angle_deg", "folded",
        "ref_dist_max", "ref_normal_err_max", "ref_mean_curv_err_max"]
print(" ".join(f"{c:>14}" for c in cols))
for line in open(sys.argv[1]):
    m = json.loads(line)
    flat = dict(m)
    flat.update(m.get("ref", {}) or {})
    cells = []
    for c in cols:
        v = flat.get(c, "")
        cells.append(f"{v:>14.6g}" if isinstance(v, float) else f"{str(v):>14}")
    print(" ".join(cells) + ("   " + str(m["status"]) if "status" in m else ""))
PY

echo "== result: $OUT/harmonic40-optimized.obj"
echo "== server log:"
cat "$OUT/server.log"
stop_server
echo "== server stopped (exit 0)"
