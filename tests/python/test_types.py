"""The package is typed (PEP 561): py.typed, .pyi stubs of the generated modules, and
`mypy --strict` (client/python/pyproject.toml's [tool.mypy]) passes on it; a caller's code is
checked against the annotations. The mypy parts are skipped where mypy is not installed
(Debian: python3-mypy)."""
import os
import subprocess
import sys
import tempfile
import unittest

import support

PACKAGE = os.path.join(support.PACKAGE_ROOT, "remesh_client")


def have_mypy():
    return subprocess.run([sys.executable, "-m", "mypy", "--version"],
                          capture_output=True).returncode == 0


def mypy(*args, cwd):
    """mypy with the package's configuration (client/python/pyproject.toml)."""
    config = os.path.join(support.PACKAGE_ROOT, "pyproject.toml")
    with tempfile.TemporaryDirectory(prefix="remesh-mypy-") as cache:
        env = dict(os.environ, MYPYPATH=support.PACKAGE_ROOT)
        return subprocess.run([sys.executable, "-m", "mypy", "--config-file", config,
                               "--cache-dir", cache, *args],
                              capture_output=True, text=True, cwd=cwd, env=env, timeout=170)


class Typed(unittest.TestCase):
    def test_marker_and_stubs_are_there(self):
        self.assertTrue(os.path.isfile(os.path.join(PACKAGE, "py.typed")))
        for name in ("remesh_pb2.pyi", "remesh_pb2_grpc.pyi"):
            self.assertTrue(os.path.isfile(os.path.join(PACKAGE, "remesh", "v1", name)), name)

    def test_no_module_shadows_meshio(self):
        # remesh_client.meshio would shadow the well-known meshio package in tools that put
        # the package folder on sys.path; the mesh encodings are remesh_client.meshfile.
        self.assertFalse(os.path.exists(os.path.join(PACKAGE, "meshio.py")))
        from remesh_client import meshfile
        self.assertTrue(callable(meshfile.encode_ply))

    @unittest.skipUnless(have_mypy(), "mypy is not installed (python3-mypy)")
    def test_mypy_strict_passes_on_the_package(self):
        r = mypy("--strict", cwd=support.PACKAGE_ROOT)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    @unittest.skipUnless(have_mypy(), "mypy is not installed (python3-mypy)")
    def test_callers_are_checked_against_the_annotations(self):
        with tempfile.TemporaryDirectory(prefix="remesh-mypy-use-") as tmp:
            good = os.path.join(tmp, "good.py")
            with open(good, "w") as fh:
                fh.write(
                    "import numpy as np\n"
                    "from numpy.typing import NDArray\n"
                    "import remesh_client\n"
                    "from remesh_client import meshfile\n"
                    "def run(v: NDArray[np.float64], f: NDArray[np.int64]) -> float:\n"
                    "    with remesh_client.Client('127.0.0.1:1') as c:\n"
                    "        r = c.remesh(v, f, optimize_iterations=2, report=True)\n"
                    "        out: NDArray[np.float64] | None = r.vertices\n"
                    "        v2, f2 = meshfile.decode_ply(bytes(r.data))\n"
                    "        return float(v2[0, 0]) + len(r.metrics) + (0 if out is None else 1)\n")
            bad = os.path.join(tmp, "bad.py")
            with open(bad, "w") as fh:
                fh.write("import remesh_client\n"
                         "c = remesh_client.Client('127.0.0.1:1', retries='3')\n"
                         "c.remesh_file(1, 'out.ply')\n"
                         "n: int = remesh_client.Client('x').health()\n")
            r = mypy("--strict", "--python-version", "3.10", good, cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            r = mypy("--python-version", "3.10", bad, cwd=tmp)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            for line in (2, 3, 4):
                self.assertIn(f"bad.py:{line}: error", r.stdout)


if __name__ == "__main__":
    unittest.main()
