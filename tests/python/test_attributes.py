"""Per-vertex attributes through the Python client: colours, texture coordinates and normals
given to Client.remesh go up as PLY vertex properties, come back as Result.colors / uv /
normals (PLY and OBJ output) and agree with the smooth fields they were sampled from at the
output positions; 8-bit colours of a job that moves nothing come back exactly;
attributes="drop"; bad arrays are refused before anything is sent; the codecs (encode_ply,
decode_ply_data, decode_obj_data with per-corner UVs) by themselves."""
import os
import shutil
import subprocess
import tempfile
import unittest

import grpc
import numpy as np

import support
import remesh_client
from remesh_client import meshfile

SERVER = None


def setUpModule():
    global SERVER
    SERVER = support.Server("--workers", "2").start()


def tearDownModule():
    SERVER.stop()


def color_field(x):
    """Smooth RGB in [0.05, 0.95] on the unit sphere (not linear: the fit has work to do)."""
    return np.c_[0.5 + 0.4 * np.sin(2 * x[:, 0]), 0.5 + 0.3 * x[:, 1] * x[:, 2] + 0.1 * x[:, 0],
                 0.5 + 0.45 * x[:, 2]]


def uv_field(x):
    return np.c_[x[:, 0] + 0.5 * x[:, 1] ** 2, np.cos(x[:, 1]) + x[:, 2]]


def nearest_distance(points, queries):
    """Distance of each query point to the nearest of `points` (brute force, in blocks)."""
    out = np.empty(len(queries))
    for i in range(0, len(queries), 256):
        q = queries[i:i + 256]
        out[i:i + 256] = np.sqrt(((q[:, None, :] - points[None, :, :]) ** 2).sum(-1).min(1))
    return out


class Attributes(unittest.TestCase):
    def setUp(self):
        self.client = remesh_client.Client(SERVER.address, timeout=60)

    def tearDown(self):
        self.client.close()

    def test_smooth_fields_follow_the_moved_vertices(self):
        v, f = support.jittered_sphere(4)  # 2562 vertices, moved along the sphere
        opts = dict(optimize_iterations=3, adapt=True, target_edge_rel=1)
        r = self.client.remesh(v, f, colors=color_field(v), uv=uv_field(v), normals=v, **opts)
        self.assertEqual(r.summary["status"], "ok")
        x = r.vertices
        n = len(x)
        self.assertGreater(n, 2000)
        # The job moved (nearly) every vertex: the values are fits, not copies.
        self.assertGreater(np.mean(nearest_distance(v, x) > 1e-6), 0.9)
        self.assertEqual(r.colors.shape, (n, 4))
        self.assertEqual(r.colors.dtype, np.float64)
        self.assertEqual(r.uv.shape, (n, 2))
        self.assertEqual(r.normals.shape, (n, 3))
        self.assertFalse(r.colors_8bit)
        np.testing.assert_array_equal(r.colors[:, 3], 1.0)  # no alpha in: opaque
        self.assertIsNone(r.corner_uv)
        want_c, want_uv = color_field(x), uv_field(x)
        unit = x / np.linalg.norm(x, axis=1, keepdims=True)
        # Measured: 6.6e-5, 4.2e-5, 1.0e-5 (max); values that are shuffled, zeros or another
        # field's are off by 0.3 or more.
        err_c = np.abs(r.colors[:, :3] - want_c).max()
        err_uv = np.abs(r.uv - want_uv).max()
        err_n = np.abs(r.normals - unit).max()
        self.assertLess(err_c, 1e-3)
        self.assertLess(err_uv, 1e-3)
        self.assertLess(err_n, 1e-3)
        perm = np.random.default_rng(3).permutation(n)
        self.assertGreater(np.abs(r.colors[perm, :3] - want_c).max(), 0.3)
        self.assertGreater(want_c.std(axis=0).min(), 0.05)  # the field is not flat
        # OBJ output: the same values (colours as the float channels, uv and normals double).
        o = self.client.remesh(v, f, colors=color_field(v), uv=uv_field(v), normals=v,
                               output_format="obj", **opts)
        self.assertEqual(o.num_vertices, n)
        np.testing.assert_allclose(o.vertices, x, atol=1e-6)
        np.testing.assert_allclose(o.colors, r.colors, atol=1e-6)
        np.testing.assert_allclose(o.uv, r.uv, atol=1e-12)
        np.testing.assert_allclose(o.normals, r.normals, atol=1e-12)

    def test_float_colours_with_alpha(self):
        v, f = support.jittered_sphere(3)
        rgba = np.c_[color_field(v), 0.25 + 0.5 * (v[:, 0] > 0)]
        r = self.client.remesh(v, f, colors=rgba.astype(np.float32))
        self.assertIsNone(r.uv)
        self.assertIsNone(r.normals)
        np.testing.assert_allclose(r.colors, rgba, atol=1e-7)  # float32 channels

    def test_uint8_colours_are_exact_when_no_vertex_moves(self):
        v, f = support.icosphere(3)
        rng = np.random.default_rng(7)
        for width in (3, 4):
            rgb = rng.integers(0, 256, (len(v), width), dtype=np.uint8)
            if width == 4:
                rgb[0, 3] = 200  # some alpha != 255: alpha is written back
            r = self.client.remesh(v, f, colors=rgb)
            self.assertTrue(r.colors_8bit)
            got = r.colors * 255
            np.testing.assert_array_equal(got, np.rint(got))
            np.testing.assert_array_equal(got[:, :width].astype(np.uint8), rgb)
            if width == 3:
                np.testing.assert_array_equal(r.colors[:, 3], 1.0)

    def test_uint8_colours_stay_8bit_through_optimize(self):
        v, f = support.jittered_sphere(3)
        rgb = np.rint(color_field(v) * 255).astype(np.uint8)
        r = self.client.remesh(v, f, colors=rgb, optimize_iterations=2)
        self.assertTrue(r.colors_8bit)
        got = r.colors[:, :3] * 255
        np.testing.assert_array_equal(got, np.rint(got))
        self.assertLess(np.abs(r.colors[:, :3] - color_field(r.vertices)).max(), 0.02)

    def test_drop(self):
        v, f = support.jittered_sphere(3)
        for fmt in ("ply", "obj"):
            r = self.client.remesh(v, f, colors=color_field(v), uv=uv_field(v), normals=v,
                                   attributes="drop", optimize_iterations=1, output_format=fmt)
            self.assertEqual(r.summary["status"], "ok")
            self.assertIsNone(r.colors)
            self.assertIsNone(r.uv)
            self.assertIsNone(r.normals)
            self.assertIsNone(r.corner_uv)
            self.assertFalse(r.colors_8bit)

    def test_no_attributes_no_arrays(self):
        v, f = support.icosphere(2)
        r = self.client.remesh(v, f, optimize_iterations=1)
        self.assertIsNone(r.colors)
        self.assertIsNone(r.uv)
        self.assertIsNone(r.normals)

    def test_bad_arrays_are_refused_before_sending(self):
        v, f = support.icosphere(1)
        n = len(v)
        ok = np.full((n, 3), 0.5)
        bad = [
            (dict(colors=ok[:-1]), "colors"),
            (dict(colors=np.zeros((n, 2))), "colors"),
            (dict(colors=ok[:, 0]), "colors"),
            (dict(colors=ok * 3), "[0, 1]"),
            (dict(colors=np.where(np.eye(n, 3) > 0, np.nan, ok)), "non-finite"),
            (dict(colors=np.zeros((n, 3), dtype=np.int64)), "uint8"),
            (dict(uv=np.zeros((n, 3))), "uv"),
            (dict(uv=np.r_[[[np.inf, 0]], np.zeros((n - 1, 2))]), "uv: vertex 0"),
            (dict(uv=[["a", "b"]] * n), "uv"),
            (dict(normals=np.zeros((n, 2))), "normals"),
            (dict(normals=np.zeros((n + 1, 3))), "normals"),
        ]
        # Nothing listens at port 1: INVALID_ARGUMENT (not UNAVAILABLE) means nothing was sent.
        with remesh_client.Client("127.0.0.1:1", timeout=5, retries=0) as c:
            for kw, frag in bad:
                with self.subTest(kw=list(kw), frag=frag):
                    with self.assertRaises(remesh_client.RemeshError) as cm:
                        c.remesh(v, f, **kw)
                    self.assertEqual(cm.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
                    self.assertIn(frag, str(cm.exception))

    def test_trimesh_like_vertex_colours_are_sent(self):
        v, f = support.icosphere(2)
        rgba = np.rint(np.c_[color_field(v), np.ones(len(v))] * 255).astype(np.uint8)

        class Visual:
            kind = "vertex"
            vertex_colors = rgba

        class Mesh:
            vertices, faces, visual = v, f, Visual()

        r = self.client.remesh(Mesh())
        self.assertTrue(r.colors_8bit)
        np.testing.assert_array_equal(np.rint(r.colors * 255).astype(np.uint8), rgba)
        Visual.kind = None  # trimesh's visual without colours: nothing is sent
        self.assertIsNone(self.client.remesh(Mesh()).colors)

    def test_corner_uvs_of_obj_output(self):
        # An OBJ with UV seams (every face its own three vt records: every edge a seam)
        # through a job that moves nothing: the output's corner UVs are the input's.
        v, f = support.icosphere(2)
        tmp = tempfile.mkdtemp(prefix="remesh-pyattr-")
        try:
            src = os.path.join(tmp, "in.obj")
            corner = uv_field(v)[f] + np.arange(len(f))[:, None, None] * 1e-3
            with open(src, "w") as fh:
                fh.writelines(f"v {a!r} {b!r} {c!r}\n" for a, b, c in v)
                fh.writelines(f"vt {a!r} {b!r}\n" for a, b in corner.reshape(-1, 2))
                fh.writelines(f"f {a + 1}/{3 * i + 1} {b + 1}/{3 * i + 2} {c + 1}/{3 * i + 3}\n"
                              for i, (a, b, c) in enumerate(f))
            r = self.client.remesh_file(src, os.path.join(tmp, "out.obj"))
            self.assertEqual(r.summary["status"], "ok")
            if any("texture coordinates are not kept" in w for w in r.warnings):
                self.skipTest("this remesh-server does not keep corner UVs (built before them)")
            self.assertIsNone(r.uv)
            self.assertEqual(r.corner_uv.shape, (len(f), 3, 2))
            # Match output faces to input faces by their corner positions.
            key = {tuple(np.round(v[t], 9).ravel()): i for i, t in enumerate(f)}
            for j, t in enumerate(r.faces):
                i = key[tuple(np.round(r.vertices[t], 9).ravel())]
                np.testing.assert_allclose(r.corner_uv[j], corner[i], atol=1e-12)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class Codec(unittest.TestCase):
    def test_corner_uvs_of_the_cli_obj_writer(self):
        # The C++ writer's OBJ with UV seams (remesh-client run, the same pipeline and writer
        # as the server): decode_obj_data gives each output corner its UV.
        cli = os.path.join(os.path.dirname(support.server_binary()), "remesh-client")
        if not os.access(cli, os.X_OK):
            self.skipTest(f"no {cli}")
        v, f = support.icosphere(2)
        corner = uv_field(v)[f] + np.arange(len(f))[:, None, None] * 1e-3
        tmp = tempfile.mkdtemp(prefix="remesh-pyattr-")
        try:
            src, out = os.path.join(tmp, "in.obj"), os.path.join(tmp, "out.obj")
            with open(src, "w") as fh:
                fh.writelines(f"v {a!r} {b!r} {c!r}\n" for a, b, c in v)
                fh.writelines(f"vt {a!r} {b!r}\n" for a, b in corner.reshape(-1, 2))
                fh.writelines(f"f {a + 1}/{3 * i + 1} {b + 1}/{3 * i + 2} {c + 1}/{3 * i + 3}\n"
                              for i, (a, b, c) in enumerate(f))
            p = subprocess.run([cli, "run", src, out], capture_output=True, text=True,
                               timeout=60)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            with open(out, "rb") as fh:
                d = meshfile.decode_obj_data(fh.read())
            if d.corner_uv is None and "not kept" in p.stdout + p.stderr:
                self.skipTest("this remesh-client does not keep corner UVs (built before them)")
            self.assertIsNone(d.uv)
            self.assertEqual(d.corner_uv.shape, (len(f), 3, 2))
            key = {tuple(np.round(v[t], 9).ravel()): i for i, t in enumerate(f)}
            for j, t in enumerate(d.faces):
                i = key[tuple(np.round(d.vertices[t], 9).ravel())]
                np.testing.assert_allclose(d.corner_uv[j], corner[i], atol=1e-12)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_encode_decode_ply_attributes(self):
        v, f = support.icosphere(1)
        n = len(v)
        rng = np.random.default_rng(1)
        c8 = rng.integers(0, 256, (n, 4), dtype=np.uint8)
        cf = rng.random((n, 3)).astype(np.float32)
        uv = rng.random((n, 2))
        for colors, eight in ((c8, True), (cf, False), (None, False)):
            data = b"".join(meshfile.encode_ply(v, f, colors=colors, uv=uv, normals=v))
            head = data[:data.index(b"end_header")].decode()
            self.assertIn("property double u\nproperty double v\n", head)
            self.assertIn("property double nx\nproperty double ny\nproperty double nz\n", head)
            d = meshfile.decode_ply_data(data)
            np.testing.assert_array_equal(d.vertices, v)
            np.testing.assert_array_equal(d.faces, f)
            np.testing.assert_array_equal(d.uv, uv)
            np.testing.assert_array_equal(d.normals, v)
            self.assertEqual(d.colors_8bit, eight)
            if colors is None:
                self.assertIsNone(d.colors)
                self.assertNotIn("red", head)
            elif eight:
                self.assertIn("property uchar red\n", head)
                self.assertIn("property uchar alpha\n", head)
                np.testing.assert_array_equal(d.colors * 255, c8)
            else:
                self.assertIn("property float blue\n", head)
                self.assertNotIn("alpha", head)
                np.testing.assert_array_equal(d.colors[:, :3], cf)
                np.testing.assert_array_equal(d.colors[:, 3], 1.0)
            v2, f2 = meshfile.decode_ply(data)  # the two-array form still works
            np.testing.assert_array_equal(v2, v)
        # Positions only: the layout is unchanged (x y z double then faces).
        plain = b"".join(meshfile.encode_ply(v, f))
        self.assertEqual(len(plain) - plain.index(b"end_header\n") - 11, 24 * n + 13 * len(f))
        self.assertIsNone(meshfile.decode_ply_data(plain).colors)

    def test_decode_obj_attributes(self):
        text = ("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0.5 0.5 0.5\n"
                "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 9 9\n"
                "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
                "f 1/1/1 2/2/2 3/3/3\nf 2/2/2 4/4/4 3/3/3\n")
        d = meshfile.decode_obj_data(text.encode())
        np.testing.assert_array_equal(d.faces, [[0, 1, 2], [1, 3, 2]])
        np.testing.assert_array_equal(d.colors[:, :3], np.r_[np.eye(3), [[0.5] * 3]])
        np.testing.assert_array_equal(d.colors[:, 3], 1.0)
        np.testing.assert_array_equal(d.uv, [[0, 0], [1, 0], [0, 1], [1, 1]])
        np.testing.assert_array_equal(d.normals, np.tile([0, 0, 1], (4, 1)))
        self.assertIsNone(d.corner_uv)
        # A seam: vertex 3 (index 2) has UV (0, 1) in one face and (9, 9) in the other.
        seam = text.replace("f 2/2/2 4/4/4 3/3/3", "f 2/2/2 4/4/4 3/5/3")
        d = meshfile.decode_obj_data(seam.encode())
        self.assertIsNone(d.uv)
        np.testing.assert_array_equal(d.corner_uv, [[[0, 0], [1, 0], [0, 1]],
                                                    [[1, 0], [1, 1], [9, 9]]])
        np.testing.assert_array_equal(d.normals[:, 2], 1.0)
        # Other corner forms, a quad (fanned), no colours; and the two-array form.
        d = meshfile.decode_obj_data(b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                                     b"f 1//1 2//1 3//1 4//1\n")
        np.testing.assert_array_equal(d.faces, [[0, 1, 2], [0, 2, 3]])
        self.assertIsNone(d.colors)
        self.assertIsNone(d.uv)
        np.testing.assert_array_equal(d.normals, np.tile([0, 0, 1], (4, 1)))
        v, f = meshfile.decode_obj(seam.encode())
        self.assertEqual((v.shape, f.shape), ((4, 3), (2, 3)))


if __name__ == "__main__":
    unittest.main()
