#!/usr/bin/env bash
# A textured asset made by another tool, remeshed, renders as before (glb_render_test.py: three.js
# in headless Chromium, one camera, mean pixel difference under 2 %; both pictures saved in
# WORK_DIR). CASE cube: glTF-Transform's checkerboard cube (tests/data/gltf/textured_cube.glb),
# `--optimize 5 --adapt --target-edge-rel 0.5`. CASE spot: obj2gltf's GLB of tests/data/spot.obj
# (its UVs, seams included) with the checkerboard as its texture, made here,
# `--optimize 5 --adapt --target-edge-rel 1`. The output also passes the Khronos glTF-Validator
# (when installed). Exit 77 (skipped) without chromium, three.js or,
# for spot, node and obj2gltf (scripts/deps.sh --test installs them).
# Usage: glb_render_test.sh REMESH_CLIENT SOURCE_DIR WORK_DIR CASE
set -euo pipefail
CLIENT=$1
SRC=$(cd "$2" && pwd)
WORK=$3
CASE=$4
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"
case $CASE in
  cube)
    cp "$SRC/tests/data/gltf/textured_cube.glb" input.glb
    job=(--optimize 5 --adapt --target-edge-rel 0.5) ;;
  spot)
    obj2gltf=$SRC/tests/tools/gltf/node_modules/obj2gltf/bin/obj2gltf.js
    if ! command -v node >/dev/null || [[ ! -f $obj2gltf ]]; then
      echo "skip: node or obj2gltf not installed (scripts/deps.sh --test)"; exit 77
    fi
    cp "$SRC/tests/data/gltf/checker.png" .
    printf 'newmtl checker\nKd 1 1 1\nmap_Kd checker.png\n' >spot.mtl
    { echo "mtllib spot.mtl"; echo "usemtl checker"; grep -v -e '^mtllib' -e '^usemtl' "$SRC/tests/data/spot.obj"; } >spot.obj
    node "$obj2gltf" -i spot.obj -o input.glb -b >obj2gltf.log 2>&1 || { cat obj2gltf.log; exit 1; }
    job=(--optimize 5 --adapt --target-edge-rel 1) ;;
  *) echo "unknown case $CASE"; exit 2 ;;
esac
"$CLIENT" run input.glb remeshed.glb "${job[@]}" --quiet
# The remeshed asset is valid glTF (the Khronos validator, when installed: exit 3 when not).
if command -v node >/dev/null; then
  rc=0
  node "$SRC/tests/tools/gltf/validate.mjs" remeshed.glb || rc=$?
  [[ $rc -eq 0 || $rc -eq 3 ]] || { echo "FAIL: validator errors on remeshed.glb"; exit 1; }
fi
python3 "$SRC/tests/io/glb_render_test.py" input.glb remeshed.glb "$WORK"
