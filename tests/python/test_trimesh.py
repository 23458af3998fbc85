"""A trimesh.Trimesh as the input of Client.remesh (skipped when trimesh is not installed)."""
import unittest

import numpy as np

import support
import remesh_client

try:
    import trimesh
except ImportError:
    trimesh = None


@unittest.skipIf(trimesh is None, "trimesh is not installed")
class Trimesh(unittest.TestCase):
    def test_trimesh_object_in_and_out(self):
        mesh = trimesh.creation.icosphere(subdivisions=2)
        with support.Server("--workers", "1") as server:
            with remesh_client.Client(server.address) as c:
                r = c.remesh(mesh, optimize=1)
        self.assertEqual(r.summary["status"], "ok")
        self.assertEqual(r.vertices.shape, mesh.vertices.shape)
        self.assertEqual(r.faces.shape, mesh.faces.shape)
        out = trimesh.Trimesh(r.vertices, r.faces, process=False)
        self.assertTrue(out.is_watertight)
        self.assertAlmostEqual(out.area, mesh.area, delta=0.05 * mesh.area)
        np.testing.assert_array_less(np.abs(np.linalg.norm(r.vertices, axis=1) - 1), 2e-2)


if __name__ == "__main__":
    unittest.main()
