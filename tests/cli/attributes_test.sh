#!/usr/bin/env bash
# Attributes on the user's path: a vertex-coloured PLY written by an independent tool
# (tests/data/draco-colored-cube.ply, Draco's draco_decoder) through `remesh-client run` with
# `--optimize 5 --adapt`, to PLY and OBJ; the output has a colour for every vertex, inside the
# input's colour range, and reads back with Draco's PLY reader; `--attributes drop` writes
# positions only; with the service, `submit` gives the same bytes as `run`.
# Usage: attributes_test.sh BIN_DIR WORK_DIR DATA_DIR WITH_SERVICE(0|1)
set -uo pipefail
BIN=$(cd "$1" && pwd)
WORK=$2
DATA=$(cd "$3" && pwd)
WITH_SERVICE=${4:-1}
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

cp "$DATA/draco-colored-cube.ply" in.ply
JOB=(--optimize 5 --adapt --target-edge-rel 0.35 --quiet)
if "$CLIENT" run in.ply out.ply "${JOB[@]}" --metrics run.jsonl 2>run.err; then
  pass "run coloured PLY"
else
  fail "run coloured PLY: $(cat run.err)"
fi
# Output as ASCII for inspection: the same job to OBJ (`v x y z r g b`).
"$CLIENT" run in.ply out.obj "${JOB[@]}" 2>obj.err || fail "run to OBJ: $(cat obj.err)"
grep -q "property uchar red" out.ply && pass "PLY output has 8-bit colours" ||
  fail "PLY output has no colour property: $(head -c 400 out.ply | strings)"
nv=$(grep -c '^v ' out.obj)
nc=$(awk '$1 == "v" && NF == 7' out.obj | wc -l)
[[ $nv -gt 8 && $nc -eq $nv ]] && pass "OBJ output: all $nv vertices coloured" ||
  fail "OBJ output: $nc of $nv vertices coloured (want all, and more than the input's 8)"
# Input colours' range, per channel, then every output colour inside it (a blend of fits of
# the cube's eight corner colours may not leave their range by more than rounding).
"$CLIENT" run in.ply in.obj --quiet 2>/dev/null || fail "in.ply -> in.obj"
read -r lo hi < <(awk '$1 == "v" && NF == 7 { for (i = 5; i <= 7; ++i) { if (lo == "" || $i < lo) lo = $i; if (hi == "" || $i > hi) hi = $i } } END { print lo, hi }' in.obj)
out_of_range=$(awk -v lo="$lo" -v hi="$hi" '$1 == "v" && NF == 7 { for (i = 5; i <= 7; ++i) if ($i < lo - 1e-6 || $i > hi + 1e-6) ++n } END { print n + 0 }' out.obj)
[[ $out_of_range -eq 0 ]] && pass "output colours within the input's range [$lo, $hi]" ||
  fail "$out_of_range output colour channels outside the input's range [$lo, $hi]"
# An independent reader: Draco's PLY reader takes our PLY, colours included.
if command -v draco_encoder >/dev/null && command -v draco_decoder >/dev/null; then
  if draco_encoder -i out.ply -o out.drc -cl 0 >draco.log 2>&1 && draco_decoder -i out.drc -o back.ply >>draco.log 2>&1 &&
     grep -aq "property uchar red" back.ply; then
    pass "draco_encoder reads the coloured output and keeps its colours"
  else
    fail "Draco's PLY reader on the output: $(cat draco.log)"
  fi
fi
"$CLIENT" run in.ply drop.ply "${JOB[@]}" --attributes drop 2>drop.err || fail "--attributes drop: $(cat drop.err)"
grep -aq "red" drop.ply && fail "--attributes drop wrote colours" || pass "--attributes drop: positions only"

if [[ $WITH_SERVICE == 1 || $WITH_SERVICE == ON || $WITH_SERVICE == true ]]; then
  "$SERVER" --listen 127.0.0.1:0 --port-file port --workers 1 --drain-timeout 2 2>server.log &
  SERVER_PID=$!
  for _ in $(seq 1 200); do [[ -s port ]] && break; sleep 0.05; done
  if [[ ! -s port ]]; then
    fail "server did not write its port file: $(cat server.log)"
  else
    if "$CLIENT" submit in.ply sub.ply "${JOB[@]}" --server "127.0.0.1:$(cat port)" 2>sub.err; then
      cmp -s out.ply sub.ply && pass "submit output == run output (coloured PLY)" ||
        fail "submit output differs from run output (coloured PLY)"
    else
      fail "submit coloured PLY: $(cat sub.err)"
    fi
  fi
fi
echo "$failures failure(s)"
exit $((failures > 0))
