#!/usr/bin/env bash
# Makes the report of a real job with remesh-client and renders it in headless Chromium.
# Usage: render_test.sh REMESH_CLIENT DATA_DIR OUT_DIR CASE   (CASE: fandisk | sphere)
# Exit 77 (skipped) when chromium is not installed (scripts/deps.sh --test installs it).
set -euo pipefail
CLIENT=$1 DATA=$2 OUT=$3 CASE=$4
HERE=$(cd "$(dirname "$0")" && pwd)
command -v chromium >/dev/null || { echo "skip: chromium not installed (scripts/deps.sh --test)"; exit 77; }
mkdir -p "$OUT"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
case $CASE in
  fandisk)
    "$CLIENT" run "$DATA/fandisk.obj" "$WORK/out.glb" --optimize 3 --adapt --target-edge-rel 1 \
        --quiet --report "$OUT/report_fandisk.html"
    python3 "$HERE/check_report.py" "$OUT/report_fandisk.html" "$OUT/report_fandisk.png" ;;
  sphere)
    "$CLIENT" generate latlong-sphere "$WORK/sphere.obj" --n 24
    "$CLIENT" run "$WORK/sphere.obj" "$WORK/out.obj" --optimize 4 --reference sphere:r=1 \
        --quiet --report "$OUT/report_sphere.html"
    python3 "$HERE/check_report.py" "$OUT/report_sphere.html" "$OUT/report_sphere.png" \
        --expect-accuracy ;;
  *) echo "unknown case $CASE"; exit 2 ;;
esac
