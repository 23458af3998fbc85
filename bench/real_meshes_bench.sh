#!/usr/bin/env bash
# Whole-process time on the real meshes of tests/data, side by side in one run: one or two
# remesh-client builds (say the commit before a change and after it) and, optionally, the
# CGAL runner (a separate program built outside this tree, never linked). Each job is
# `remesh-client run IN OUT --optimize 5 --adapt --target-edge-rel 1` (spot also with
# `--attributes drop`, as CGAL keeps no texture coordinates); CGAL runs isotropic_remeshing,
# 5 iterations at the input's mean edge. Every job runs 3 times, interleaved with the others,
# and the median wall time is printed with the output's minimum angle (ours from the metrics'
# summary, CGAL's from its OBJ). CGAL refuses some files as given (polygons): "n/a".
# Usage: bench/real_meshes_bench.sh CLIENT [CLIENT_B] [--cgal RUNNER] [--work DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CLIENTS=() CGAL="" WORK=/tmp/real_meshes_bench
while (($#)); do
  case $1 in
    --cgal) CGAL=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    *) CLIENTS+=("$(realpath "$1")"); shift ;;
  esac
done
((${#CLIENTS[@]})) || { echo "usage: $0 CLIENT [CLIENT_B] [--cgal RUNNER] [--work DIR]" >&2; exit 2; }
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"

min_angle_of_obj() {  # the smallest corner angle of an OBJ's triangles, degrees
  /usr/bin/env python3 - "$1" <<'PY'
import math, sys
v, best = [], 180.0
try:
    for line in open(sys.argv[1]):
        s = line.split()
        if not s: continue
        if s[0] == "v": v.append(tuple(map(float, s[1:4])))
        elif s[0] == "f":
            t = [v[int(x.split("/")[0]) - 1] for x in s[1:4]]
            for i in range(3):
                a, b, c = t[i], t[(i + 1) % 3], t[(i + 2) % 3]
                u = [b[k] - a[k] for k in range(3)]; w = [c[k] - a[k] for k in range(3)]
                cr = (u[1]*w[2]-u[2]*w[1], u[2]*w[0]-u[0]*w[2], u[0]*w[1]-u[1]*w[0])
                best = min(best, math.degrees(math.atan2(math.hypot(*cr), sum(p*q for p, q in zip(u, w)))))
    print(f"{best:.2f}")
except Exception:
    print("n/a")
PY
}

summary_angle() {
  tail -1 "$1" | /usr/bin/env python3 -c 'import json,sys; print("%.2f" % json.loads(sys.stdin.read())["min_angle_deg"])' 2>/dev/null || echo n/a
}

run_one() {  # who mesh extra...: prints the wall seconds
  local who=$1 mesh=$2; shift 2
  local t0 t1
  t0=$(date +%s.%N)
  if [[ $who == cgal ]]; then
    "$CGAL" "$ROOT/tests/data/$mesh.obj" "cgal-$mesh.obj" >"cgal-$mesh.log" 2>&1 || true
  else
    "${CLIENTS[$who]}" run "$ROOT/tests/data/$mesh.obj" "$who-$mesh.obj" --optimize 5 --adapt \
      --target-edge-rel 1 --metrics "$who-$mesh.jsonl" "$@" >/dev/null 2>&1
  fi
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}

whos=()
for i in "${!CLIENTS[@]}"; do whos+=("$i"); done
[[ -n $CGAL ]] && whos+=(cgal)
printf '%-22s' mesh
for w in "${whos[@]}"; do printf ' %18s' "$([[ $w == cgal ]] && echo CGAL || echo "client $w")"; done
echo "   (median s of 3 : min angle)"
for job in "spot --attributes drop" fandisk suzanne teapot stanford-bunny beetle-alt \
           bunny-decimated spot-decimated thin-box; do
  read -r mesh extra <<<"$job"
  declare -A times=()
  for _ in 1 2 3; do
    for w in "${whos[@]}"; do
      # shellcheck disable=SC2086
      times[$w]+="$(run_one "$w" "$mesh" $extra) "
    done
  done
  printf '%-22s' "$mesh${extra:+ (drop)}"
  for w in "${whos[@]}"; do
    med=$(tr ' ' '\n' <<<"${times[$w]}" | grep . | sort -n | sed -n 2p)
    if [[ $w == cgal ]]; then ang=$(min_angle_of_obj "cgal-$mesh.obj"); else ang=$(summary_angle "$w-$mesh.jsonl"); fi
    printf ' %9.3f : %6s' "$med" "$ang"
  done
  echo
  unset times
done
