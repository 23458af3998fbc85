"""Round trips of the Python client against a real remesh-server: numpy arrays (a generated
icosphere, the vendored spot.obj parsed here) and files (remesh_file), the result's arrays,
metrics, summary and warnings, refined output, callbacks, chunking and the PLY codec."""
import os
import shutil
import tempfile
import unittest

import numpy as np

import support
import remesh_client
from remesh_client import meshfile
from remesh_client.remesh.v1 import remesh_pb2

SPOT = os.path.join(support.REAL_DATA, "spot.obj")
SERVER = None
METRIC_FIELDS = ({f.name for f in remesh_pb2.IterationMetrics.DESCRIPTOR.fields}
                 - {"ref", "evolve", "faceted_dist_max", "self_intersections"})  # optional groups and fields


def setUpModule():
    global SERVER
    SERVER = support.Server("--workers", "2").start()


def tearDownModule():
    SERVER.stop()


class RoundTrip(unittest.TestCase):
    def setUp(self):
        self.client = remesh_client.Client(SERVER.address, timeout=60)
        self.tmp = tempfile.mkdtemp(prefix="remesh-pyrt-")

    def tearDown(self):
        self.client.close()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check_result(self, r, nv, nf, stages=None):
        self.assertEqual(r.summary["status"], "ok")
        self.assertEqual((r.num_vertices, r.num_faces), (nv, nf))
        self.assertEqual(r.vertices.dtype, np.float64)
        self.assertEqual(r.faces.dtype, np.int64)
        self.assertEqual(r.vertices.shape, (nv, 3))
        self.assertEqual(r.faces.shape, (nf, 3))
        self.assertGreaterEqual(r.faces.min(), 0)
        self.assertLess(r.faces.max(), nv)
        self.assertEqual(r.metrics[0]["stage"], "input")
        self.assertEqual(r.metrics[0]["iteration"], 0)
        for m in r.metrics:
            self.assertTrue(METRIC_FIELDS <= set(m), METRIC_FIELDS - set(m))
            self.assertIsInstance(m["vertices"], int)
            self.assertTrue(0 < m["min_angle_deg"] <= m["max_angle_deg"] < 180, m)
        if stages is not None:
            self.assertEqual([m["stage"] for m in r.metrics], stages)
        s = r.summary["metrics"]
        self.assertEqual(s["stage"], "summary")
        self.assertEqual((s["vertices"], s["faces"]), (nv, nf))
        # Measured on the input and the output only (a 0 is sent, not dropped as a default).
        for m in (r.metrics[0], s):
            self.assertIn("self_intersections", m)
            self.assertIsInstance(m["self_intersections"], int)
            self.assertGreaterEqual(m["self_intersections"], 0)
        for m in r.metrics[1:]:
            self.assertNotIn("self_intersections", m)
        self.assertIsInstance(r.warnings, list)
        self.assertTrue(r.job_id)

    def test_info_and_health(self):
        self.assertEqual(self.client.health(), "SERVING")
        self.assertEqual(self.client.health(""), "SERVING")
        info = self.client.info()
        self.assertTrue(info["version"])
        self.assertIn("obj", info["input_formats"])
        self.assertIn("ply", info["input_formats"])
        self.assertEqual(info["workers"], 2)
        self.assertIsInstance(info["limits"]["max_mesh_bytes"], int)
        self.assertFalse(info["auth_required"])

    def test_sphere_arrays(self):
        v, f = support.icosphere(3)
        seen = []
        r = self.client.remesh(v, f, optimize=2, reference="sphere:r=1", on_metrics=seen.append)
        self.check_result(r, len(v), len(f))
        self.assertEqual(seen, r.metrics)
        self.assertEqual([m["stage"] for m in r.metrics[1:]], ["optimize"] * (len(r.metrics) - 1))
        self.assertIn("ref", r.metrics[0])
        self.assertLess(r.metrics[0]["ref"]["ref_dist_max"], 1e-12)
        self.assertNotIn("evolve", r.metrics[0])
        self.assertLess(np.abs(np.linalg.norm(r.vertices, axis=1) - 1).max(), 1e-2)
        self.assertEqual(r.format, "ply")
        self.assertIn("optimize", [t["stage"] for t in r.summary["timings"]])

    def test_sphere_optimize_improves_a_jittered_mesh(self):
        v, f = support.jittered_sphere(3)
        r = self.client.remesh(v, f, optimize=5)
        self.check_result(r, len(v), len(f))
        self.assertGreater(r.summary["metrics"]["min_angle_deg"], r.metrics[0]["min_angle_deg"])

    def test_self_intersections_of_crossing_spheres(self):
        v, f = support.icosphere(2)
        r = self.client.remesh(v, f, optimize=1)
        self.check_result(r, len(v), len(f))
        self.assertEqual(r.metrics[0]["self_intersections"], 0)
        self.assertEqual(r.summary["metrics"]["self_intersections"], 0)
        # A second sphere moved by half a radius crosses the first along a circle.
        v2 = np.vstack([v, v + [0.5, 0.0, 0.0]])
        f2 = np.vstack([f, f + len(v)])
        r = self.client.remesh(v2, f2, optimize=1)
        self.check_result(r, len(v2), len(f2))
        self.assertGreater(r.metrics[0]["self_intersections"], 0)
        self.assertGreater(r.summary["metrics"]["self_intersections"], 0)

    def test_identity_job_is_exact_in_obj(self):
        # No stage: the input comes back; OBJ keeps doubles, the server's PLY is float32.
        v, f = support.icosphere(2)
        r = self.client.remesh(v, f, output_format="obj")
        self.check_result(r, len(v), len(f), stages=["input"])
        np.testing.assert_array_equal(r.vertices, v)
        np.testing.assert_array_equal(r.faces, f)
        r = self.client.remesh(v, f)
        np.testing.assert_array_equal(r.faces, f)
        np.testing.assert_allclose(r.vertices, v, atol=1e-7)
        self.assertEqual(r.metrics[0]["max_displacement"], 0.0)

    def test_explicit_features_and_feature_angle(self):
        v, f = support.icosphere(2)
        edges = sorted({tuple(sorted((int(t[i]), int(t[(i + 1) % 3])))) for t in f[:6]
                        for i in range(3)})
        r = self.client.remesh(v, f, optimize=1, feature_angle=0, feature_edges=edges)
        self.check_result(r, len(v), len(f))
        self.assertEqual(r.metrics[0]["feature_edges"], len(edges))
        r = self.client.remesh(v, f, optimize=1)
        self.assertEqual(r.metrics[0]["feature_edges"], 0)  # a smooth sphere has no crease
        with self.assertRaises(remesh_client.RemeshError) as cm:
            self.client.remesh(v, f, optimize=1, feature_edges=[(0, len(v) + 5)])
        self.assertEqual(cm.exception.code.name, "INVALID_ARGUMENT")
        self.assertIn("feature_edges", str(cm.exception))

    def test_spot_arrays(self):
        v, f = support.read_obj(SPOT)
        self.assertEqual((len(v), len(f)), (2930, 5856))
        r = self.client.remesh(v, f, optimize=1)
        self.check_result(r, 2930, 5856)
        self.assertEqual(r.metrics[0]["repaired"], 0)

    def test_spot_file(self):
        out = os.path.join(self.tmp, "spot.ply")
        r = self.client.remesh_file(SPOT, out, optimize=1)
        self.check_result(r, 2930, 5856)
        with open(out, "rb") as fh:
            data = fh.read()
        self.assertEqual(data, r.data)
        v, f = meshfile.decode_ply(data)
        np.testing.assert_array_equal(v, r.vertices)
        out_obj = os.path.join(self.tmp, "spot.obj")
        r2 = self.client.remesh_file(SPOT, out_obj, optimize=1)
        self.assertEqual(r2.format, "obj")
        v2, f2 = support.read_obj(out_obj)
        self.assertEqual((len(v2), len(f2)), (2930, 5856))
        np.testing.assert_array_equal(v2, r2.vertices)
        np.testing.assert_array_equal(f2, r2.faces)
        self.assertIn('"tag":"spot.obj"', SERVER.log())

    def test_glb_and_report(self):
        out = os.path.join(self.tmp, "spot.glb")
        page = os.path.join(self.tmp, "spot.html")
        # Without its UVs, so that the GLB is Draco-compressed (a mesh with attributes is
        # written plain: Draco output carries positions only).
        r = self.client.remesh_file(SPOT, out, optimize=1, report=page, attributes="drop")
        self.assertEqual(r.format, "glb")
        with open(out, "rb") as fh:
            self.assertEqual(fh.read(4), b"glTF")
        with open(page, encoding="utf-8") as fh:
            html = fh.read()
        self.assertEqual(html, r.report)
        self.assertIn('id="report-data"', html)
        self.assertIn('"title":"spot.obj"', html)
        self.assertGreater(len(html), 500_000)  # three.js inlined: no network needed
        plain = self.client.remesh_file(out, os.path.join(self.tmp, "plain.glb"), glb_plain=True)
        self.assertEqual((plain.num_vertices, plain.num_faces), (2930, 5856))
        self.assertIsNone(plain.report)
        self.assertGreater(len(plain.data), len(r.data))  # no Draco compression
        textured = self.client.remesh_file(SPOT, os.path.join(self.tmp, "textured.glb"), optimize=1)
        self.assertIn(b"TEXCOORD_0", bytes(textured.data))
        self.assertNotIn(b"KHR_draco_mesh_compression", bytes(textured.data))

    def test_duck_typed_mesh_object(self):
        class Mesh:  # what trimesh.Trimesh offers: .vertices and .faces
            def __init__(self, v, f):
                self.vertices, self.faces = v, f

        v, f = support.icosphere(2)
        r = self.client.remesh(Mesh(v, f), optimize=1)
        self.check_result(r, len(v), len(f))
        r = self.client.remesh(Mesh(v.tolist(), f.astype(np.int32)))
        self.check_result(r, len(v), len(f))

    def test_refined_output(self):
        v, f = support.icosphere(1)
        r = self.client.remesh(v, f, refine="quadratic")
        self.assertEqual(r.format, "msh")
        self.assertTrue(r.data.startswith(b"$MeshFormat"))
        self.assertEqual(r.elements.shape, (len(f), 6))
        self.assertEqual(r.nodes.dtype, np.float64)
        n_edges = len(f) * 3 // 2
        self.assertEqual(r.nodes.shape, (len(v) + n_edges, 3))
        self.assertLess(np.abs(np.linalg.norm(r.nodes, axis=1) - 1).max(), 0.05)
        self.assertEqual(r.vertices.shape, (len(v), 3))
        self.assertEqual(r.faces.shape, (len(f), 3))
        r = self.client.remesh(v, f, refine="cubic", output_format="vtu")
        self.assertEqual(r.format, "vtu")
        self.assertTrue(r.data.startswith(b"<?xml"))
        self.assertEqual(r.elements.shape, (len(f), 10))
        self.assertEqual(r.nodes.shape, (len(v) + 2 * n_edges + len(f), 3))
        path = os.path.join(self.tmp, "ico.msh")
        r = self.client.remesh_file(self._write_obj(v, f), path, refine="cubic")
        self.assertEqual(r.elements.shape, (len(f), 10))
        self.assertTrue(os.path.getsize(path) > 0)

    def _write_obj(self, v, f):
        path = os.path.join(self.tmp, "in.obj")
        with open(path, "w") as fh:
            fh.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
            fh.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f.tolist())
        return path

    def test_multi_chunk_upload(self):
        v, f = support.icosphere(6)  # 40962 vertices: about 2 MB of PLY, 2+ chunks
        parts = meshfile.encode_ply(v, f)
        total = sum(len(p) for p in parts)
        self.assertGreater(total, remesh_client.CHUNK_BYTES)
        r = self.client.remesh(v, f, tag="multi-chunk")
        self.check_result(r, len(v), len(f), stages=["input"])
        self.assertIn(f'"tag":"multi-chunk","input_format":"ply","output_format":"ply",'
                      f'"input_bytes":{total}', SERVER.log())

    def test_progress_bar(self):
        v, f = support.icosphere(2)
        r = self.client.remesh(v, f, optimize=1, progress=True)
        self.check_result(r, len(v), len(f))


class Codec(unittest.TestCase):
    """The numpy PLY codec and the chunker, without a server."""

    def test_ply_round_trip_is_exact(self):
        v, f = support.read_obj(SPOT)
        data = b"".join(meshfile.encode_ply(v, f))
        self.assertTrue(data.startswith(b"ply\nformat binary_little_endian 1.0\n"))
        self.assertIn(b"property double x\n", data)
        self.assertIn(b"property list uchar int vertex_indices\n", data)
        header_len = data.index(b"end_header\n") + len(b"end_header\n")
        self.assertEqual(len(data) - header_len, 24 * len(v) + 13 * len(f))
        v2, f2 = meshfile.decode_ply(data)
        np.testing.assert_array_equal(v2, v)
        np.testing.assert_array_equal(f2, f)

    def test_ply_decoder_reads_float32_big_endian_and_ascii(self):
        v, f = support.icosphere(1)
        head = ("ply\nformat binary_big_endian 1.0\nelement vertex %d\nproperty float x\n"
                "property float y\nproperty float z\nproperty uchar red\nelement face %d\n"
                "property list uint8 uint32 vertex_indices\nend_header\n" % (len(v), len(f)))
        vr = np.zeros(len(v), dtype=[("p", ">f4", (3,)), ("r", "u1")])
        vr["p"] = v
        fr = np.zeros(len(f), dtype=[("n", "u1"), ("i", ">u4", (3,))])
        fr["n"], fr["i"] = 3, f
        v2, f2 = meshfile.decode_ply(head.encode() + vr.tobytes() + fr.tobytes())
        np.testing.assert_allclose(v2, v, atol=1e-7)
        np.testing.assert_array_equal(f2, f)
        text = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
        v3, f3 = meshfile.decode_ply(text.encode())
        np.testing.assert_array_equal(f3, [[0, 1, 2]])
        self.assertEqual(v3.shape, (3, 3))
        with self.assertRaises(ValueError):
            meshfile.decode_ply(text.replace("3 0 1 2", "4 0 1 2 2").encode())

    def test_chunks(self):
        from remesh_client.client import _chunks
        parts = [b"abc", np.arange(10, dtype=np.uint8), b"", np.arange(7, dtype=np.uint8)]
        whole = b"".join(bytes(memoryview(p)) for p in parts)
        for size in (1, 4, 5, 19, 20, 100):
            chunks = list(_chunks(parts, size))
            self.assertEqual(b"".join(chunks), whole)
            self.assertTrue(all(0 < len(c) <= size for c in chunks))
            self.assertTrue(all(len(c) == size for c in chunks[:-1]))

    def test_bad_arrays(self):
        v, f = support.icosphere(1)
        for bad_v, bad_f in [(v[:, :2], f), (v, f[:, :2]), (v, f + len(v)), (v, f - 1),
                             (np.full_like(v, np.nan), f), (v[:0], f)]:
            with self.assertRaises(ValueError):
                meshfile.as_arrays(bad_v, bad_f)


if __name__ == "__main__":
    unittest.main()
