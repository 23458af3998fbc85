#!/usr/bin/env bash
# remesh-client batch end to end: three remesh-server processes on 127.0.0.1, a batch of 46
# files (the vendored real meshes, generated ones, and 6 the server must refuse) with --jobs 6;
# mid-batch one server is killed (SIGKILL) and another drained (SIGTERM). Then:
#   - every valid input has its output, byte-identical to a run of the same batch on a single
#     server, and no temporary file is left;
#   - every invalid input is "refused" in the manifest with the server's error, and was not
#     retried; some jobs were retried on another replica;
#   - the manifest has one line per input (nothing finished twice), and rerunning the command
#     does no work (no new job in the surviving server's log, no new manifest line);
#   - the exit code is 1 (not everything succeeded), 0 for a batch of valid files only.
# Usage: batch_test.sh BIN_DIR WORK_DIR DATA_DIR
set -uo pipefail
BIN=$(cd "$1" && pwd)
WORK=$2
DATA=$(cd "$3" && pwd)
CLIENT=$BIN/remesh-client
SERVER=$BIN/remesh-server
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK" || exit 1
failures=0
PIDS=()
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok:   $*"; }
cleanup() { for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null; done; }
trap cleanup EXIT

# start_server NAME: a server with one worker on a free port; sets PORT_<NAME>, PID_<NAME>.
start_server() {
  local name=$1
  rm -f "$name.port"
  "$SERVER" --listen 127.0.0.1:0 --port-file "$name.port" --workers 1 --max-queue 16 \
    --drain-timeout 0.3 --shutdown-grace 0.5 2>"$name.log" &
  local pid=$!
  PIDS+=("$pid")
  for _ in $(seq 1 200); do [[ -s $name.port ]] && break; sleep 0.05; done
  [[ -s $name.port ]] || { echo "FAIL: server $name did not start: $(cat "$name.log")"; exit 1; }
  printf -v "PORT_$name" '%s' "$(cat "$name.port")"
  printf -v "PID_$name" '%s' "$pid"
}
# manifest_lines FILE: records so far (0 when missing).
manifest_lines() { [[ -f $1 ]] && wc -l <"$1" || echo 0; }

# ---- inputs: 40 valid, 6 invalid ----
mkdir -p in/real in/generated in/bad
cp "$DATA"/beetle-alt.obj "$DATA"/fandisk.obj "$DATA"/spot.obj "$DATA"/stanford-bunny.obj \
   "$DATA"/suzanne.obj "$DATA"/teapot.obj in/real/
for n in $(seq 10 39); do "$CLIENT" generate latlong-sphere "in/generated/sphere-$n.obj" --n "$n" || fail "generate $n"; done
for n in 1 2 3; do "$CLIENT" generate icosphere "in/generated/ico-$n.ply" --n "$n" || fail "generate ico $n"; done
"$CLIENT" generate cylinder in/generated/cylinder.stl --n 24 || fail "generate cylinder"
head -c 3000 /dev/urandom >in/bad/noise.obj
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' >in/bad/face-index.obj
printf 'ply\nformat ascii 1.0\nelement vertex 3\n' >in/bad/truncated.ply
printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n' >in/bad/degenerate.obj
: >in/bad/empty.off
head -c 120 in/generated/cylinder.stl >in/bad/cut.stl
valid=$(find in/real in/generated -type f | wc -l)
invalid=$(find in/bad -type f | wc -l)
[[ $valid -eq 40 && $invalid -eq 6 ]] || fail "inputs: $valid valid, $invalid invalid (want 40, 6)"
OPTS=(--optimize 2 --adapt --target-edge-rel 1.5)

# ---- usage errors ----
"$CLIENT" batch nowhere out-x --server 127.0.0.1:1 --quiet 2>usage.err
rc=$?
[[ $rc -eq 1 ]] && grep -q "nowhere: no such directory or list file" usage.err &&
  pass "missing input is refused with its name" || fail "missing input: rc $rc $(cat usage.err)"
"$CLIENT" batch in in --server 127.0.0.1:1 --quiet 2>same.err
[[ $? -eq 1 ]] && grep -q "overwritten by its own output" same.err &&
  pass "OUT_DIR == IN_DIR is refused" || fail "OUT_DIR == IN_DIR: $(cat same.err)"

# ---- reference: the same batch on one server ----
start_server ref
"$CLIENT" batch in ref-out --server "127.0.0.1:$PORT_ref" --jobs 6 "${OPTS[@]}" 2>ref.err
rc=$?
[[ $rc -eq 1 ]] && pass "reference batch: exit 1 (invalid inputs)" || fail "reference batch: rc $rc: $(cat ref.err)"
ok_ref=$(grep -c '"status":"ok"' ref-out/manifest.jsonl)
[[ $ok_ref -eq 40 ]] && pass "reference batch: 40 ok" || fail "reference batch: $ok_ref ok: $(grep -v '"status":"ok"' ref-out/manifest.jsonl | head -3)"
kill -9 "$PID_ref"; wait "$PID_ref" 2>/dev/null

# ---- the batch over three replicas, one killed and one drained mid-batch ----
start_server a
start_server b
start_server c
TARGET="127.0.0.1:$PORT_a,127.0.0.1:$PORT_b,127.0.0.1:$PORT_c"
"$CLIENT" batch in out --server "$TARGET" --jobs 6 "${OPTS[@]}" 2>batch.err &
batch_pid=$!
for _ in $(seq 1 600); do [[ $(manifest_lines out/manifest.jsonl) -ge 14 ]] && break; sleep 0.05; done
kill -9 "$PID_a"; wait "$PID_a" 2>/dev/null
for _ in $(seq 1 600); do [[ $(manifest_lines out/manifest.jsonl) -ge 20 ]] && break; sleep 0.05; done
kill -TERM "$PID_b"
wait "$batch_pid"
rc=$?
[[ $rc -eq 1 ]] && pass "batch with failures: exit 1" || fail "batch: rc $rc: $(cat batch.err)"
wait "$PID_b" 2>/dev/null
lines=$(manifest_lines out/manifest.jsonl)
[[ $lines -eq 46 ]] && pass "manifest: one line per input (46)" || fail "manifest: $lines lines, want 46"
dups=$(python3 -c '
import json, sys, collections
c = collections.Counter(json.loads(l)["input"] for l in open(sys.argv[1]))
print(sum(1 for v in c.values() if v > 1))' out/manifest.jsonl)
[[ $dups -eq 0 ]] && pass "no input finished twice" || fail "$dups inputs have several records"

# Outputs: present and byte-identical to the single-server run; nothing temporary left.
missing=0 differ=0
while IFS= read -r f; do
  rel=${f#ref-out/}
  if [[ ! -f out/$rel ]]; then missing=$((missing + 1)); echo "  missing: $rel"
  elif ! cmp -s "$f" "out/$rel"; then differ=$((differ + 1)); echo "  differs: $rel"; fi
done < <(find ref-out -type f ! -name manifest.jsonl)
n_out=$(find out -type f ! -name manifest.jsonl | wc -l)
[[ $missing -eq 0 && $differ -eq 0 && $n_out -eq 40 ]] &&
  pass "40 outputs, byte-identical to the single-server run" ||
  fail "outputs: $n_out, $missing missing, $differ differ"
[[ -z $(find out -name '*.tmp.*') ]] && pass "no temporary files left" || fail "temporary files left: $(find out -name '*.tmp.*')"

python3 - out/manifest.jsonl "$WORK/in/bad" <<'EOF' || failures=$((failures + 1))
import json, sys
recs = [json.loads(l) for l in open(sys.argv[1])]
bad = [r for r in recs if r["input"].startswith(sys.argv[2])]
good = [r for r in recs if not r["input"].startswith(sys.argv[2])]
errors = []
for r in bad:
    if r["status"] != "refused" or r["code"] in ("OK", "UNAVAILABLE") or not r["message"]:
        errors.append(f"invalid input not refused with a message: {r}")
    if r["attempts"] != 1:
        errors.append(f"invalid input retried: {r['input']} ({r['attempts']} attempts)")
for r in good:
    if r["status"] != "ok":
        errors.append(f"valid input not ok: {r}")
    if "min_angle_deg" not in r["summary"]:
        errors.append(f"no summary metrics: {r}")
retried = [r for r in good if r["attempts"] > 1]
replicas = {r["replica"] for r in good}
if not retried:
    errors.append("no job was retried, though a replica was killed with jobs in flight")
if len(replicas) < 2:
    errors.append(f"the jobs ran on {replicas} only")
for e in errors:
    print("FAIL:", e)
print(f"ok:   manifest: {len(good)} ok, {len(bad)} refused ({', '.join(sorted({r['code'] for r in bad}))}), "
      f"{len(retried)} retried on another replica, replicas {len(replicas)}")
sys.exit(1 if errors else 0)
EOF

# ---- rerun: nothing to do ----
jobs_c=$(grep -c '"event":"job"' c.log)
"$CLIENT" batch in out --server "$TARGET" --jobs 6 "${OPTS[@]}" 2>rerun.err
rc=$?
[[ $rc -eq 1 ]] && pass "rerun: exit 1 (the refused inputs)" || fail "rerun: rc $rc"
[[ $(manifest_lines out/manifest.jsonl) -eq 46 ]] && pass "rerun: no new manifest line" || fail "rerun: manifest grew to $(manifest_lines out/manifest.jsonl)"
[[ $(grep -c '"event":"job"' c.log) -eq $jobs_c ]] && pass "rerun: no job reached the server" || fail "rerun: the server ran $(( $(grep -c '"event":"job"' c.log) - jobs_c )) jobs"
grep -q "46 files: 0 ok, 0 refused, 0 failed, 46 done before" rerun.err && pass "rerun: reports 46 done before" || fail "rerun: $(head -1 rerun.err)"

# A removed output is redone (and only that one); other options redo everything.
rm out/real/spot.obj
"$CLIENT" batch in out --server "127.0.0.1:$PORT_c" "${OPTS[@]}" 2>redo.err
grep -q "1 ok, 0 refused, 0 failed, 45 done before" redo.err && cmp -s out/real/spot.obj ref-out/real/spot.obj &&
  pass "a missing output is redone, identical" || fail "redo: $(head -1 redo.err)"

# ---- a list file of valid inputs only: exit 0 ----
find in/real -type f | sort | sed "s|^in/real/|real/|" >in/list.txt
"$CLIENT" batch in/list.txt list-out --server "127.0.0.1:$PORT_c" --format drc --quiet --optimize 1
rc=$?
[[ $rc -eq 0 && $(find list-out -name '*.drc' | wc -l) -eq 6 ]] && pass "list file, --format drc: exit 0, 6 outputs" || fail "list batch: rc $rc, $(ls list-out)"

# ---- every replica gone: the jobs end "failed" after their attempts, exit 1 ----
kill -9 "$PID_c"; wait "$PID_c" 2>/dev/null
"$CLIENT" batch in/list.txt gone-out --server "127.0.0.1:$PORT_c" --attempts 2 --quiet --optimize 1
rc=$?
failed=$(grep -c '"status":"failed"' gone-out/manifest.jsonl)
[[ $rc -eq 1 && $failed -eq 6 ]] && pass "no replica: 6 failed after 2 attempts, exit 1" || fail "no replica: rc $rc, $failed failed"
grep -q '"code":"UNAVAILABLE"' gone-out/manifest.jsonl || fail "no replica: no UNAVAILABLE in the manifest"

if [[ $failures -gt 0 ]]; then echo "batch_test: $failures failure(s)"; exit 1; fi
echo "batch_test: all passed"
