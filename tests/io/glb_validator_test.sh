#!/usr/bin/env bash
# Every GLB we write passes the Khronos glTF-Validator with 0 errors: plain (--glb-plain) and
# Draco-compressed (the default, lossless and quantized) GLBs of generated meshes, a real mesh
# and a mesh read from the glTF corpus, all written by `remesh-client run`, then checked by
# tests/tools/gltf/validate.mjs; and a textured GLB made by glTF-Transform, remeshed. Fails when
# node or the validator is missing
# (scripts/deps.sh --test installs both).
# With IO_TEST, also the plain GLBs with attributes and materials that io_test's
# GltfMaterials tests write (round trips of corpus files with TEXCOORD_0, NORMAL, COLOR_0,
# materials, textures, samplers and an embedded PNG; a mesh of ours with corner UVs, colours,
# normals and two groups).
# Usage: glb_validator_test.sh REMESH_CLIENT SOURCE_DIR WORK_DIR [IO_TEST]
set -uo pipefail
CLIENT=$1
SRC=$(cd "$2" && pwd)
WORK=$3
IO_TEST=${4:-}
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
command -v node >/dev/null || { echo "FAIL: node not found (scripts/deps.sh --test installs it)"; exit 1; }

run() {
  "$CLIENT" run "$@" --quiet || { echo "FAIL: remesh-client run $*"; exit 1; }
}
"$CLIENT" generate icosphere ico.obj --n 3 || exit 1
"$CLIENT" generate latlong-harmonic harmonic.obj --n 20 || exit 1
files=()
for m in ico.obj harmonic.obj "$SRC/tests/data/fandisk.obj" "$SRC/tests/data/gltf/hierarchy_multi_mesh.glb"; do
  name=$(basename "${m%.*}")
  run "$m" "$name.draco.glb"
  run "$m" "$name.draco14.glb" --draco-bits 14
  run "$m" "$name.plain.glb" --glb-plain
  files+=("$name.draco.glb" "$name.draco14.glb" "$name.plain.glb")
done
run fandisk.plain.glb fandisk.optimized.glb --optimize 2  # a job's result, read from our own GLB
files+=(fandisk.optimized.glb)
# A textured asset glTF-Transform wrote (a checkerboard cube, UV seams at its edges) through a
# remeshing job with the defaults (Draco asked for: written plain, attributes kept): the output
# keeps its texture coordinates, material, sampler and PNG.
run "$SRC/tests/data/gltf/textured_cube.glb" textured.remeshed.glb --optimize 5 --adapt --target-edge-rel 0.5
for want in TEXCOORD_0 baseColorTexture image/png; do
  grep -aq "$want" textured.remeshed.glb || { echo "FAIL: textured.remeshed.glb has no $want"; exit 1; }
done
files+=(textured.remeshed.glb)

if [[ -n $IO_TEST ]]; then
  REMESH_GLB_OUT="$WORK/materials" "$IO_TEST" --gtest_filter='GltfMaterials.*' >io_test.log 2>&1 ||
    { cat io_test.log; echo "FAIL: io_test GltfMaterials.*"; exit 1; }
  written=("$WORK"/materials/*.glb)
  [[ ${#written[@]} -ge 4 && -f ${written[0]} ]] || { echo "FAIL: GltfMaterials wrote no GLBs"; exit 1; }
  files+=("${written[@]}")
fi

node "$SRC/tests/tools/gltf/validate.mjs" "${files[@]}"
rc=$?
case $rc in
  0) echo "ok: ${#files[@]} GLBs without validator errors" ;;
  3) echo "FAIL: the glTF-Validator is not installed (tests/tools/gltf/install.sh, run by scripts/deps.sh --test)" ;;
  *) echo "FAIL: validator errors (exit $rc)" ;;
esac
exit $((rc != 0))
