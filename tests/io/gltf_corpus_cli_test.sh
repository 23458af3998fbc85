#!/usr/bin/env bash
# remesh-client on glTF files it did not write (tests/data/gltf): a job per file, as a user
# runs it (`run IN OUT.obj --optimize 3`), exits 0 and writes the mesh; the refused files exit 1
# with one error line naming the cause.
# Usage: gltf_corpus_cli_test.sh REMESH_CLIENT SOURCE_DIR WORK_DIR
set -uo pipefail
CLIENT=$1
CORPUS=$(cd "$2/tests/data/gltf" && pwd)
WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for f in textured_cube.glb hierarchy_multi_mesh.glb draco.glb quantized.glb sparse.glb \
         strip_fan.glb mirrored.glb embedded.gltf points_lines_mixed.glb webxr_pico_neo3_left.glb; do
  out=${f%.*}.obj
  if "$CLIENT" run "$CORPUS/$f" "$out" --optimize 3 --quiet 2>"$f.err" && [[ -s $out ]]; then
    echo "ok:   $f -> $out ($(grep -c '^f ' "$out") faces)"
  else
    fail "$f: exit $?: $(cat "$f.err")"
  fi
done
"$CLIENT" run "$CORPUS/points_lines_mixed.glb" warned.obj 2>warned.err
grep -q "warning: glTF: 4 point or line primitives skipped" warned.err \
  || fail "points_lines_mixed.glb: no warning about the skipped primitives: $(cat warned.err)"

# refuse FILE PATTERN: exit 1 and exactly one stderr line matching PATTERN.
refuse() {
  "$CLIENT" run "$CORPUS/$1" x.obj --quiet 2>"$1.err"
  local rc=$?
  if [[ $rc -ne 1 || $(wc -l <"$1.err") -ne 1 ]] || ! grep -qE "$2" "$1.err"; then
    fail "$1: exit $rc, want 1 and one line matching '$2': $(cat "$1.err")"
  else
    echo "ok:   $1 refused: $(cat "$1.err")"
  fi
}
refuse external.gltf "external file 'external_1.bin'"
refuse points_lines_only.glb "no triangles"
exit $((failures != 0))
