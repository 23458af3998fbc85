#!/usr/bin/env bash
# CLI tests: remesh-client run/generate, exit codes and one-line errors; with the service:
# remesh-server on port 0 (--port-file), health, info, submit, and submit output == run output.
# Usage: cli_test.sh BIN_DIR WORK_DIR WITH_SERVICE(0|1)
set -uo pipefail
BIN=$(cd "$1" && pwd)
WORK=$2
WITH_SERVICE=${3:-1}
CLIENT=$BIN/remesh-client
SERVER=$BIN/remesh-server
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK" || exit 1
failures=0
SERVER_PID=

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok:   $*"; }
cleanup() { [[ -n $SERVER_PID ]] && kill -9 "$SERVER_PID" 2>/dev/null; }
trap cleanup EXIT

# expect_ok NAME CMD...
expect_ok() {
  local name=$1; shift
  if "$@" >"$name.out" 2>"$name.err"; then pass "$name"; else fail "$name (rc $?): $(cat "$name.err")"; fi
}
# expect_error NAME RC PATTERN CMD...: exit code RC, exactly one stderr line matching PATTERN.
expect_error() {
  local name=$1 want_rc=$2 pattern=$3; shift 3
  "$@" >"$name.out" 2>"$name.err"
  local rc=$?
  local lines
  lines=$(wc -l <"$name.err")
  if [[ $rc -ne $want_rc ]]; then fail "$name: exit $rc, want $want_rc: $(cat "$name.err")"; return; fi
  if [[ $lines -ne 1 ]]; then fail "$name: $lines stderr lines, want 1: $(cat "$name.err")"; return; fi
  if ! grep -q "^remesh-client: error: " "$name.err"; then fail "$name: no error prefix: $(cat "$name.err")"; return; fi
  if ! grep -qE "$pattern" "$name.err"; then fail "$name: '$pattern' not in: $(cat "$name.err")"; return; fi
  pass "$name"
}

# ---- run (in-process) ----
expect_ok generate "$CLIENT" generate icosphere in.obj --n 2
[[ -s in.obj ]] || fail "generate wrote nothing"
expect_ok run "$CLIENT" run in.obj out.obj --metrics run.jsonl
[[ -s out.obj ]] || fail "run wrote no output"
grep -q '"stage":"input"' run.jsonl || fail "run metrics: no input line"
tail -n1 run.jsonl | grep -q '"status":"ok"' || fail "run metrics: last line is not an ok summary: $(tail -n1 run.jsonl)"
grep -q 'input' run.err || fail "run: no progress line on stderr"
# Self-intersections (input and summary records only): the icosphere has none; two of them,
# the second moved by half a radius, cross along a circle.
self_int() { grep -o '"self_intersections":[0-9]*' | cut -d: -f2; }
[[ $(head -n1 run.jsonl | self_int) == 0 ]] || fail "run: input record without self_intersections 0: $(head -n1 run.jsonl)"
[[ $(tail -n1 run.jsonl | self_int) == 0 ]] || fail "run: summary without self_intersections 0: $(tail -n1 run.jsonl)"
nv_in=$(grep -c '^v ' in.obj)
{ cat in.obj; awk -v n="$nv_in" '$1 == "v" { printf "v %.17g %s %s\n", $2 + 0.5, $3, $4 }
                                 $1 == "f" { print "f", $2 + n, $3 + n, $4 + n }' in.obj; } >two.obj
expect_ok run_two "$CLIENT" run two.obj two_out.obj --quiet --optimize 1 --metrics two.jsonl
two_in=$(head -n1 two.jsonl | self_int)
two_out=$(tail -n1 two.jsonl | self_int)
[[ -n $two_in && $two_in -gt 0 ]] || fail "run_two: input record without self_intersections > 0: $(head -n1 two.jsonl)"
[[ -n $two_out && $two_out -gt 0 ]] || fail "run_two: summary without self_intersections > 0: $(tail -n1 two.jsonl)"
[[ $(sed '1d;$d' two.jsonl | grep -c self_intersections) -eq 0 ]] || fail "run_two: an iteration record has self_intersections"
expect_ok run_quiet "$CLIENT" run in.obj out_q.obj --quiet
# --threads: the same output bytes on 1 and 2 threads (an adapt job: splits, contractions,
# flips); a count out of range is refused with its name.
expect_ok run_threads1 "$CLIENT" run two.obj t1.obj --quiet --optimize 2 --adapt --target-edge-rel 0.7 --threads 1
expect_ok run_threads2 "$CLIENT" run two.obj t2.obj --quiet --optimize 2 --adapt --target-edge-rel 0.7 --threads 2
cmp -s t1.obj t2.obj && pass "run --threads 1 and 2: same output" || fail "run --threads 1 and 2: outputs differ"
expect_error run_threads_bad 1 "threads: must be 0" "$CLIENT" run in.obj x.obj --quiet --threads -2
[[ -s run_quiet.err ]] && fail "run --quiet printed: $(cat run_quiet.err)"
expect_ok run_draco "$CLIENT" run in.obj out.drc --quiet --draco-bits 0
expect_ok run_glb "$CLIENT" run in.obj out.glb --quiet --report run_report.html
[[ $(head -c 4 out.glb) == glTF ]] && pass "run .glb starts with glTF" || fail "run .glb: no glTF magic"
grep -q 'id="report-data"' run_report.html && pass "run --report wrote the report" || fail "run --report: no report"
expect_ok run_glb_back "$CLIENT" run out.glb back_glb.obj --quiet
expect_ok generate_harmonic "$CLIENT" generate latlong-harmonic harmonic.obj --n 40 --eps 0.5
grep -c '^v ' harmonic.obj | grep -qx 1562 || fail "latlong-harmonic 40x40: not 1562 vertices"
expect_ok run_surface_iteration "$CLIENT" run harmonic.obj out_it.obj --quiet --optimize 2 --surface iteration
expect_ok run_surface_input "$CLIENT" run harmonic.obj out_in.obj --quiet --optimize 2 --surface input
cmp -s out_it.obj out_in.obj && fail "--surface iteration and input gave the same mesh"

# Features: the cylinder's two rims are creases, kept (metric feature_edges) and written back
# as OBJ l lines; --feature-angle 0 finds none; a bad --features file names its line.
expect_ok generate_cylinder "$CLIENT" generate cylinder cyl.obj --n 32
expect_ok run_features "$CLIENT" run cyl.obj cyl_out.obj --quiet --optimize 3 --reference cylinder:r=1,L=1 --metrics cyl.jsonl
grep -q '"feature_edges":64' cyl.jsonl || fail "run_features: no 64 feature edges in the input record: $(head -n1 cyl.jsonl)"
grep -q '"ref_feature_dist_max"' cyl.jsonl || fail "run_features: no ref_feature_dist_max"
[[ $(grep -c '^l ' cyl_out.obj) -ge 64 ]] || fail "run_features: the output has no l lines for its creases"
expect_ok run_no_features "$CLIENT" run cyl.obj cyl_nf.obj --quiet --optimize 1 --feature-angle 0 --metrics cyl_nf.jsonl
grep -q '"feature_edges":0' cyl_nf.jsonl || fail "--feature-angle 0: features found: $(head -n1 cyl_nf.jsonl)"
printf '0 1\n2 x\n' >bad_features.txt
expect_error run_bad_features 1 "bad_features.txt line 2" "$CLIENT" run cyl.obj x.obj --quiet --features bad_features.txt
printf '0 99999\n' >far_features.txt
expect_error run_far_features 1 "feature_edges: \(0, 99999\)" "$CLIENT" run cyl.obj x.obj --quiet --features far_features.txt
expect_error run_bad_feature_angle 1 "error: --feature-angle: 200 is out of range" "$CLIENT" run cyl.obj x.obj --quiet --feature-angle 200

# Error-driven sizing: --tolerance implies adapt and reports the faceted error estimate.
expect_ok run_tolerance "$CLIENT" run harmonic.obj tol.obj --quiet --tolerance 3e-3 --reference harmonic:eps=0.5 --metrics tol.jsonl
grep -q '"stage":"adapt"' tol.jsonl || fail "run_tolerance: no adapt stage"
tail -n1 tol.jsonl | grep -q '"faceted_dist_max"' || fail "run_tolerance: no faceted_dist_max in the summary"
tail -n1 tol.jsonl | grep -q '"ref_faceted_dist_max"' || fail "run_tolerance: no ref_faceted_dist_max"
expect_error run_tolerance_and_target 1 "tolerance" "$CLIENT" run harmonic.obj x.obj --quiet --tolerance 1e-3 --adapt --target-edge-rel 1

# Repair: a strip with a flap hanging from one of its inner edges (three faces on the edge,
# both ends inside the strip). The flap's two vertices on the edge are split off and the job
# runs; it was refused ("non-manifold input refused: vertex 12: its faces form several
# separate fans").
{
  for j in 0 1 2; do for i in 0 1 2 3 4; do echo "v $i $j 0"; done; done
  echo "v 1.5 1.3 -0.8"; echo "v 2.2 1.5 -1"
  echo "f 7 8 16"; echo "f 8 17 16"
  for j in 0 1; do for i in 0 1 2 3; do
    a=$((5 * j + i + 1)); echo "f $a $((a + 1)) $((a + 6))"; echo "f $a $((a + 6)) $((a + 5))"
  done; done
} >flap.obj
expect_ok run_flap "$CLIENT" run flap.obj flap_out.obj --optimize 3 --metrics flap.jsonl
grep -q 'repair: 2 pinched vertices split into one vertex per fan (+2 vertices)' run_flap.err || fail "run_flap: no pinched-vertex warning: $(cat run_flap.err)"
[[ $(grep -c '^f ' flap_out.obj) -eq 18 ]] || fail "run_flap: not 18 faces out"
grep -q '"repaired":3' flap.jsonl || fail "run_flap: input record without repaired 3: $(head -n1 flap.jsonl)"

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n' >bad.obj
expect_error run_missing 1 "nope.obj" "$CLIENT" run nope.obj x.obj --quiet
expect_error run_bad_obj 1 "line 4" "$CLIENT" run bad.obj x.obj --quiet
# A face continued over three lines with trailing backslashes is read; the error in the next
# one names the line that statement starts on.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 \\\n 2 \\\n 3\nf 1 2 \\\n x\n' >wrapped.obj
expect_error run_wrapped_obj 1 "wrapped.obj: OBJ line 7: bad vertex index 'x'" "$CLIENT" run wrapped.obj x.obj --quiet
expect_error run_bad_ext 1 "x.xyz" "$CLIENT" run in.obj x.xyz --quiet
expect_error run_bad_degree 1 "degree" "$CLIENT" run in.obj x.obj --quiet --degree 9
# --degree 0 is refused by run and submit alike (the wire's 0 = default must not leak in).
expect_error run_degree_zero 1 "error: --degree: 0 is out of range" "$CLIENT" run in.obj x.obj --quiet --degree 0
expect_error run_msh_without_refine 1 "refine" "$CLIENT" run in.obj x.msh --quiet
"$CLIENT" >/dev/null 2>&1
rc=$?
[[ $rc -eq 2 ]] && pass "usage error exit 2" || fail "usage error: exit $rc, want 2"

# ---- the service ----
if [[ $WITH_SERVICE == 1 || $WITH_SERVICE == ON || $WITH_SERVICE == true ]]; then
  "$SERVER" --listen 127.0.0.1:0 --port-file port --workers 2 --drain-timeout 2 2>server.log &
  SERVER_PID=$!
  for _ in $(seq 1 200); do [[ -s port ]] && break; sleep 0.05; done
  if [[ ! -s port ]]; then
    fail "server did not write its port file: $(cat server.log)"
  else
    ADDR=127.0.0.1:$(cat port)
    expect_ok health "$CLIENT" health --server "$ADDR"
    grep -qx SERVING health.out || fail "health: $(cat health.out)"
    expect_ok info "$CLIENT" info --server "$ADDR"
    grep -q '"workers":2' info.out || fail "info: $(cat info.out)"
    expect_ok submit "$CLIENT" submit in.obj sub.obj --server "$ADDR" --metrics sub.jsonl
    cmp -s out.obj sub.obj && pass "submit output == run output (obj)" || fail "submit output differs from run output (obj)"
    tail -n1 sub.jsonl | grep -q '"status":"ok"' || fail "submit metrics: no ok summary"
    [[ $(wc -l <sub.jsonl) -eq $(wc -l <run.jsonl) ]] || fail "submit and run metrics differ in line count"
    expect_ok submit_two "$CLIENT" submit two.obj two_sub.obj --server "$ADDR" --quiet --optimize 1 --metrics two_sub.jsonl
    [[ $(head -n1 two_sub.jsonl | self_int) == "$two_in" && $(tail -n1 two_sub.jsonl | self_int) == "$two_out" ]] &&
      pass "submit self_intersections == run's ($two_in, $two_out)" ||
      fail "submit self_intersections differ from run's ($two_in, $two_out): $(head -n1 two_sub.jsonl) ... $(tail -n1 two_sub.jsonl)"
    [[ $(sed '1d;$d' two_sub.jsonl | grep -c self_intersections) -eq 0 ]] || fail "submit_two: an iteration record has self_intersections"
    expect_ok submit_draco "$CLIENT" submit in.obj sub.drc --server "$ADDR" --quiet --draco-bits 0
    cmp -s out.drc sub.drc && pass "submit output == run output (drc)" || fail "submit output differs from run output (drc)"
    expect_ok submit_glb "$CLIENT" submit in.obj sub.glb --server "$ADDR" --quiet --report sub_report.html
    cmp -s out.glb sub.glb && pass "submit output == run output (glb)" || fail "submit output differs from run output (glb)"
    grep -q 'id="report-data"' sub_report.html && pass "submit --report: the server's report" || fail "submit --report: no report"
    # A real stage, when this build has it: both routes must give the same bytes.
    if "$CLIENT" run harmonic.obj opt_run.obj --quiet --optimize 2 --reference harmonic:eps=0.5 2>opt_run.err; then
      expect_ok submit_optimize "$CLIENT" submit harmonic.obj opt_sub.obj --server "$ADDR" --quiet --optimize 2 --reference harmonic:eps=0.5
      cmp -s opt_run.obj opt_sub.obj && pass "submit == run with --optimize 2" || fail "submit differs from run with --optimize 2"
    else
      echo "skip: --optimize not available in this build: $(cat opt_run.err)"
    fi
    expect_ok submit_features "$CLIENT" submit cyl.obj cyl_sub.obj --server "$ADDR" --quiet --optimize 3 --reference cylinder:r=1,L=1
    cmp -s cyl_out.obj cyl_sub.obj && pass "submit == run with features" || fail "submit differs from run with features"
    expect_error submit_bad_obj 1 "INVALID_ARGUMENT.*line 4" "$CLIENT" submit bad.obj x.obj --server "$ADDR" --quiet
    expect_error submit_bad_degree 1 "error: --degree: 9 is out of range" "$CLIENT" submit in.obj x.obj --server "$ADDR" --quiet --degree 9
    expect_error submit_degree_zero 1 "error: --degree: 0 is out of range" "$CLIENT" submit in.obj x.obj --server "$ADDR" --quiet --degree 0
    [[ -e x.obj ]] && fail "submit --degree 0 wrote an output"
    # A parameter only the server checks: INVALID_ARGUMENT naming it.
    # A value out of its range is refused by the CLI (the table's check, as run); a rule
    # between options is the server's (validate_options), mapped to INVALID_ARGUMENT.
    expect_error submit_bad_range 1 "error: --target-edge-rel: 5000 is out of range" "$CLIENT" submit in.obj x.obj --server "$ADDR" --quiet --target-edge-rel 5000
    expect_error submit_bad_param 1 "INVALID_ARGUMENT.*target_edge and target_edge_rel" "$CLIENT" submit in.obj x.obj --server "$ADDR" --quiet --adapt --target-edge 0.1 --target-edge-rel 1
    grep -q '"event":"job"' server.log || fail "server wrote no job log line"
    # Graceful stop: SIGTERM -> exit 0.
    kill -TERM "$SERVER_PID"
    wait "$SERVER_PID"
    rc=$?
    SERVER_PID=
    [[ $rc -eq 0 ]] && pass "server exits 0 on SIGTERM" || fail "server exit $rc on SIGTERM: $(tail -n3 server.log)"
    expect_error submit_no_server 1 "UNAVAILABLE" "$CLIENT" submit in.obj x.obj --server "$ADDR" --quiet --retries 0 --timeout 5
  fi
fi

if [[ $failures -ne 0 ]]; then echo "$failures failure(s)"; exit 1; fi
echo "all CLI tests passed"
