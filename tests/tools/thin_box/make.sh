#!/usr/bin/env bash
# Writes tests/data/thin-box.obj: a thin-walled tray meshed by Gmsh (Debian's gmsh) from
# thin_box.geo, its STL welded (exactly equal corners) into an OBJ.
#   bash tests/tools/thin_box/make.sh
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
gmsh "$HERE/thin_box.geo" -2 -format stl -o "$TMP/thin_box.stl" >"$TMP/gmsh.log"
python3 - "$TMP/thin_box.stl" "$HERE/../../data/thin-box.obj" "$(gmsh --version 2>&1 | head -1)" <<'PY'
import sys
index, verts, faces, tri = {}, [], [], []
for line in open(sys.argv[1]):
    t = line.split()
    if t and t[0] == "vertex":
        key = tuple(t[1:4])
        if key not in index:
            index[key] = len(verts)
            verts.append(key)
        tri.append(index[key])
        if len(tri) == 3:
            if len(set(tri)) == 3:
                faces.append(tri)
            tri = []
with open(sys.argv[2], "w") as out:
    out.write(f"# thin-box.obj: a tray 1 x 0.8 x 0.5 with walls 0.02 thick, triangles of about 0.04, "
              f"meshed by Gmsh {sys.argv[3]} from tests/tools/thin_box/thin_box.geo\n")
    for v in verts:
        out.write("v %.9g %.9g %.9g\n" % tuple(float(x) for x in v))
    for f in faces:
        out.write("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))
print(f"thin-box.obj: {len(verts)} vertices, {len(faces)} faces")
PY
