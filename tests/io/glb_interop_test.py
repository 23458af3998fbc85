#!/usr/bin/env python3
"""GLB interoperability: the .glb files that remesh-client writes, read by readers that are not
ours. A plain GLB is parsed here from the glTF 2.0 specification alone (header, JSON and BIN
chunks, accessors, buffer views); the Draco-compressed GLB's KHR_draco_mesh_compression buffer
view is handed to Debian's draco_decoder. Both must give the mesh that the same job writes as
OBJ: the same face count and the same positions at float32 (lossless, --draco-bits 0).

Usage: glb_interop_test.py REMESH_CLIENT INPUT.obj WORK_DIR
"""
import json
import shutil
import struct
import subprocess
import sys
from array import array
from pathlib import Path


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def read_obj(path):
    """Vertices and triangles of an OBJ (v / f records only)."""
    verts, faces = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("v "):
            verts.append(tuple(float(t) for t in line.split()[1:4]))
        elif line.startswith("f "):
            idx = [int(t.split("/")[0]) - 1 for t in line.split()[1:]]
            if len(idx) != 3:
                fail(f"{path}: a face with {len(idx)} corners")
            faces.append(tuple(idx))
    return verts, faces


def read_glb(path):
    """(json, bin) chunks of a binary glTF, checked against the specification's layout."""
    data = Path(path).read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        fail(f"{path}: header {magic!r} version {version} length {length} (file {len(data)})")
    pos, chunks = 12, []
    while pos < len(data):
        clen, ctype = struct.unpack_from("<II", data, pos)
        if clen % 4:
            fail(f"{path}: chunk length {clen} not 4-byte aligned")
        chunks.append((ctype, data[pos + 8:pos + 8 + clen]))
        pos += 8 + clen
    if not chunks or chunks[0][0] != 0x4E4F534A:
        fail(f"{path}: the first chunk is not JSON")
    gltf = json.loads(chunks[0][1].decode("utf-8"))
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == 0x004E4942 else b""
    if gltf.get("asset", {}).get("version") != "2.0":
        fail(f"{path}: asset.version is {gltf.get('asset')}")
    return gltf, binary


COMPONENT = {5121: "B", 5123: "H", 5125: "I", 5126: "f"}


def accessor(gltf, binary, index):
    acc = gltf["accessors"][index]
    view = gltf["bufferViews"][acc["bufferView"]]
    n = {"SCALAR": 1, "VEC3": 3}[acc["type"]] * acc["count"]
    values = array(COMPONENT[acc["componentType"]])
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    values.frombytes(binary[start:start + n * values.itemsize])
    if len(values) != n:
        fail(f"accessor {index}: {len(values)} values, expected {n}")
    return values


def position_faces(verts, faces):
    """Faces as sorted triples of positions: independent of vertex order and numbering."""
    return sorted(tuple(sorted(verts[i] for i in f)) for f in faces)


def main():
    client, source, work = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)

    def run(*args):
        r = subprocess.run([client, "run", *map(str, args), "--quiet"], capture_output=True,
                           text=True, timeout=120)
        if r.returncode:
            fail(f"remesh-client run {' '.join(map(str, args))}: {r.stderr.strip()}")

    obj, glb, plain, back = (work / n for n in ("ref.obj", "draco.glb", "plain.glb", "back.obj"))
    job = ["--optimize", "2"]
    run(source, obj, *job)
    run(source, glb, *job, "--draco-bits", "0")
    run(source, plain, *job, "--glb-plain")
    run(glb, back)  # our reader on our Draco GLB

    ref_v, ref_f = read_obj(obj)
    ref_v = [tuple(f32(c) for c in v) for v in ref_v]
    want = position_faces(ref_v, ref_f)
    print(f"reference: {len(ref_v)} vertices, {len(ref_f)} faces")

    # 1. The plain GLB, read from the specification.
    gltf, binary = read_glb(plain)
    prim = gltf["meshes"][0]["primitives"][0]
    if prim.get("mode", 4) != 4:
        fail(f"plain GLB: primitive mode {prim.get('mode')}, expected 4 (triangles)")
    pos = accessor(gltf, binary, prim["attributes"]["POSITION"])
    idx = accessor(gltf, binary, prim["indices"])
    verts = [tuple(pos[3 * i:3 * i + 3]) for i in range(len(pos) // 3)]
    faces = [tuple(idx[3 * i:3 * i + 3]) for i in range(len(idx) // 3)]
    if len(faces) != len(ref_f):
        fail(f"plain GLB: {len(faces)} faces, the OBJ has {len(ref_f)}")
    if position_faces(verts, faces) != want:
        fail("plain GLB: positions or faces differ from the OBJ at float32")
    print(f"plain GLB: {len(verts)} vertices, {len(faces)} faces, float32-identical to the OBJ")

    # 2. The Draco GLB: its compressed buffer view through Debian's draco_decoder.
    gltf, binary = read_glb(glb)
    if "KHR_draco_mesh_compression" not in gltf.get("extensionsRequired", []):
        fail("Draco GLB: KHR_draco_mesh_compression is not in extensionsRequired")
    ext = gltf["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
    view = gltf["bufferViews"][ext["bufferView"]]
    start = view.get("byteOffset", 0)
    (work / "payload.drc").write_bytes(binary[start:start + view["byteLength"]])
    decoder = shutil.which("draco_decoder")
    if decoder is None:
        fail("draco_decoder (Debian package draco) is not installed")
    r = subprocess.run([decoder, "-i", str(work / "payload.drc"), "-o", str(work / "payload.obj")],
                       capture_output=True, text=True, timeout=60)
    if r.returncode:
        fail(f"draco_decoder: {r.stdout} {r.stderr}")
    d_v, d_f = read_obj(work / "payload.obj")
    if len(d_f) != len(ref_f):
        fail(f"Draco GLB: draco_decoder gives {len(d_f)} faces, the OBJ has {len(ref_f)}")
    # draco_decoder prints "%f" (six decimals): our float32 positions printed the same way must
    # give the same faces.
    def printed(verts):
        return [tuple("%.6f" % c for c in v) for v in verts]
    if position_faces(printed(d_v), d_f) != position_faces(printed(ref_v), ref_f):
        fail("Draco GLB: draco_decoder's positions or faces differ from the OBJ")
    print(f"Draco GLB ({glb.stat().st_size} bytes, plain {plain.stat().st_size}): "
          f"draco_decoder reads {len(d_v)} vertices, {len(d_f)} faces, equal to the OBJ's to 6 decimals")

    # 3. Our own reader on the Draco GLB: exact at float32.
    b_v, b_f = read_obj(back)
    b_v = [tuple(f32(c) for c in v) for v in b_v]
    if position_faces(b_v, b_f) != want:
        fail("our reader on the Draco GLB: positions or faces differ from the OBJ at float32")
    print("our reader on the Draco GLB: float32-identical to the OBJ")
    print("ok")


if __name__ == "__main__":
    main()
