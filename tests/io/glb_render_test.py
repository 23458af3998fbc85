#!/usr/bin/env python3
"""A textured GLB renders the same before and after a remeshing job.

    glb_render_test.py INPUT.glb OUTPUT.glb OUT_DIR

Each GLB is loaded by three.js's GLTFLoader (Debian's libjs-three, the library the report's
viewer uses) in headless Chromium and drawn from the same camera, texture only (the material's
base colour texture, no lighting, so that shading normals do not count); the screenshots are
saved in OUT_DIR (input.png, output.png) and their mean absolute pixel difference must be under
2 % of full scale, with the input's picture not blank. Exit 77 (skipped) without chromium or
three.js (scripts/deps.sh --test installs both). Only the standard library is used; the
Chromium and PNG helpers are those of tests/report/check_report.py.
"""
import base64
import json
import os
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "report"))
import check_report as cr  # noqa: E402

THREE = pathlib.Path("/usr/share/javascript/three")
SIZE = 480

PAGE = """<!doctype html><html><head><meta charset="utf-8">
<style>html,body{margin:0;background:#fff;overflow:hidden}</style>
<script src="%(three)s"></script><script src="%(loader)s"></script></head><body>
<script>
const bytes = Uint8Array.from(atob("%(glb)s"), c => c.charCodeAt(0));
const renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
renderer.setPixelRatio(1);
renderer.setSize(%(size)d, %(size)d);
renderer.setClearColor(0xffffff, 1);
document.body.appendChild(renderer.domElement);
new THREE.GLTFLoader().parse(bytes.buffer, "", (gltf) => {
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  gltf.scene.traverse((o) => {
    if (o.isMesh) o.material = new THREE.MeshBasicMaterial({map: o.material.map || null,
                                                            color: 0xffffff});
  });
  const c = %(centre)s, r = %(radius)r;
  const camera = new THREE.PerspectiveCamera(35, 1, r / 100, r * 100);
  camera.position.set(c[0] + 1.9 * r, c[1] + 1.3 * r, c[2] + 2.4 * r);
  camera.lookAt(c[0], c[1], c[2]);
  const draw = () => renderer.render(scene, camera);
  draw();
  setTimeout(draw, 500);   // textures decode asynchronously
  setTimeout(draw, 2000);
}, (e) => { throw e; });
</script></body></html>
"""


def glb_bounds(path):
    """Centre and radius of the POSITION accessors' min/max (the input's: one camera)."""
    data = pathlib.Path(path).read_bytes()
    n = int.from_bytes(data[12:16], "little")
    doc = json.loads(data[20:20 + n])
    lo, hi = [1e300] * 3, [-1e300] * 3
    for mesh in doc.get("meshes", []):
        for p in mesh.get("primitives", []):
            a = doc["accessors"][p["attributes"]["POSITION"]]
            lo = [min(x, y) for x, y in zip(lo, a["min"])]
            hi = [max(x, y) for x, y in zip(hi, a["max"])]
    centre = [(x + y) / 2 for x, y in zip(lo, hi)]
    radius = max(1e-9, 0.5 * sum((y - x) ** 2 for x, y in zip(lo, hi)) ** 0.5)
    return centre, radius


def render(chromium, glb, centre, radius, png, work):
    page = work / (png.stem + ".html")
    page.write_text(PAGE % {
        "three": (THREE / "three.min.js").as_uri(),
        "loader": (THREE / "examples/js/loaders/GLTFLoader.js").as_uri(),
        "glb": base64.b64encode(pathlib.Path(glb).read_bytes()).decode(),
        "size": SIZE, "centre": json.dumps(centre), "radius": radius})
    _, err, _ = cr.run_chromium(chromium, ["--screenshot=" + str(png),
                                           "--window-size=%d,%d" % (SIZE, SIZE),
                                           "--allow-file-access-from-files"],
                                page.as_uri(), png.stem)
    bad = cr.console_errors(err)
    if bad:
        raise cr.Failure("uncaught errors rendering %s:\n  %s" % (glb, "\n  ".join(bad)))
    return cr.read_png(png)


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    inp, out, out_dir = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
    chromium = cr.find_chromium()
    if not chromium or not (THREE / "examples/js/loaders/GLTFLoader.js").exists():
        print("skip: chromium or three.js not installed (scripts/deps.sh --test)")
        return 77
    out_dir.mkdir(parents=True, exist_ok=True)
    centre, radius = glb_bounds(inp)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            work = pathlib.Path(tmp)
            w0, h0, b0, rows0 = render(chromium, inp, centre, radius, out_dir / "input.png", work)
            w1, h1, b1, rows1 = render(chromium, out, centre, radius, out_dir / "output.png", work)
    except cr.Failure as e:
        print("FAIL:", e)
        return 1
    if (w0, h0) != (w1, h1):
        print("FAIL: screenshots differ in size: %dx%d, %dx%d" % (w0, h0, w1, h1))
        return 1
    total = diff = drawn = 0
    for r0, r1 in zip(rows0, rows1):
        for x in range(w0):
            p0, p1 = r0[x * b0:x * b0 + 3], r1[x * b1:x * b1 + 3]
            diff += sum(abs(a - b) for a, b in zip(p0, p1))
            drawn += p0 != b"\xff\xff\xff"
            total += 3
    mean = diff / total / 255
    covered = drawn / (w0 * h0)
    print("render: %dx%d, input covers %.1f %% of the picture, mean |input - output| = %.3f %% "
          "of full scale (%s, %s)" % (w0, h0, 100 * covered, 100 * mean,
                                      out_dir / "input.png", out_dir / "output.png"))
    if covered < 0.05:
        print("FAIL: the input's picture is (almost) blank")
        return 1
    if mean >= 0.02:
        print("FAIL: the pictures differ by %.3f %% of full scale (>= 2 %%)" % (100 * mean))
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
