"""`pip install ./client/python` works offline with the system's grpcio / protobuf / numpy
(pip --no-build-isolation --no-deps --target, setuptools backend), installs the stubs with the
package with its type information (py.typed, the stubs' .pyi), and the installed package runs
(import, the CLI's --help). Skipped without pip."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import support


def have(module):
    return subprocess.run([sys.executable, "-c", f"import {module}"],
                          capture_output=True).returncode == 0


@unittest.skipUnless(have("pip") and have("setuptools"), "pip or setuptools is missing")
class Install(unittest.TestCase):
    def test_pip_install_target(self):
        with tempfile.TemporaryDirectory(prefix="remesh-pyinst-") as tmp:
            src = os.path.join(tmp, "src")  # a copy: pip's in-tree build writes build/ there
            shutil.copytree(support.PACKAGE_ROOT, src,
                            ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
            target = os.path.join(tmp, "site")
            env = dict(os.environ, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
            env.pop("PYTHONPATH", None)
            r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation",
                                "--no-deps", "--target", target, src],
                               capture_output=True, text=True, env=env, cwd=tmp, timeout=120)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            for rel in ("remesh_client/__init__.py", "remesh_client/client.py",
                        "remesh_client/options.py", "remesh_client/meshfile.py",
                        "remesh_client/py.typed",
                        "remesh_client/remesh/v1/remesh_pb2.py",
                        "remesh_client/remesh/v1/remesh_pb2.pyi",
                        "remesh_client/remesh/v1/remesh_pb2_grpc.py",
                        "remesh_client/remesh/v1/remesh_pb2_grpc.pyi",
                        "remesh_client/remesh/v1/remesh_docs.py"):
                self.assertTrue(os.path.exists(os.path.join(target, rel)), rel)
            env["PYTHONPATH"] = target
            code = ("import remesh_client, os; from remesh_client.remesh.v1 import remesh_pb2; "
                    "print(os.path.dirname(remesh_client.__file__)); "
                    "print(remesh_pb2.JobOptions(degree=2).degree)")
            r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               env=env, cwd=tmp, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            where, degree = r.stdout.split()
            self.assertEqual(os.path.realpath(where),
                             os.path.realpath(os.path.join(target, "remesh_client")))
            self.assertEqual(degree, "2")
            r = subprocess.run([sys.executable, "-m", "remesh_client", "--help"],
                               capture_output=True, text=True, env=env, cwd=tmp, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("--target-edge-rel", r.stdout)
            self.assertIn("--optimize-iterations N, --optimize N", r.stdout)


if __name__ == "__main__":
    unittest.main()
