"""`python -m remesh_client IN OUT --server ADDR [job options]` against a real remesh-server:
metrics lines, the metrics file, warnings, exit codes and messages, Ctrl-C cancelling the job."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import support
from remesh_client import meshfile

SERVER = None
TMP = None


def setUpModule():
    global SERVER, TMP
    TMP = tempfile.mkdtemp(prefix="remesh-pycli-")
    SERVER = support.Server("--workers", "2").start()


def tearDownModule():
    SERVER.stop()
    shutil.rmtree(TMP, ignore_errors=True)


def cli(*args, **kw):
    env = dict(os.environ, PYTHONPATH=support.PACKAGE_ROOT)
    return subprocess.Popen([sys.executable, "-m", "remesh_client", *args], env=env, cwd=TMP,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def run_cli(*args, timeout=60):
    p = cli(*args)
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def write_ply(name, level):
    path = os.path.join(TMP, name)
    with open(path, "wb") as fh:
        fh.write(b"".join(meshfile.encode_ply(*support.icosphere(level))))
    return path


class Cli(unittest.TestCase):
    def test_job(self):
        spot = os.path.join(support.REAL_DATA, "spot.obj")
        out = os.path.join(TMP, "spot.ply")
        metrics = os.path.join(TMP, "m.jsonl")
        rc, _, err = run_cli(spot, out, "--server", SERVER.address, "--optimize", "2",
                             "--degree", "2", "--metrics", metrics)
        self.assertEqual(rc, 0, err)
        lines = [ln for ln in err.splitlines() if ln.startswith("[")]
        self.assertTrue(lines[0].startswith("[input       0] V 2930  min "), lines)
        self.assertTrue(lines[-1].startswith("[optimize "), lines)
        v, f = meshfile.decode_ply(open(out, "rb").read())
        self.assertEqual((len(v), len(f)), (2930, 5856))
        recs = [json.loads(ln) for ln in open(metrics)]
        self.assertEqual(recs[0]["stage"], "input")
        self.assertEqual(recs[-1]["stage"], "summary")
        self.assertEqual(recs[-1]["status"], "ok")
        self.assertEqual(len(recs), len(lines) + 1)

    def test_warnings_are_printed(self):
        path = os.path.join(TMP, "flipped.obj")
        v, f = support.icosphere(1)
        f = f.copy()
        f[0] = f[0, ::-1]
        with open(path, "w") as fh:
            fh.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
            fh.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f.tolist())
        rc, _, err = run_cli(path, os.path.join(TMP, "fixed.obj"), "--server", SERVER.address)
        self.assertEqual(rc, 0, err)
        self.assertIn("remesh_client: warning: ", err)
        rc, _, err = run_cli(path, os.path.join(TMP, "fixed.obj"), "--server", SERVER.address,
                             "--repair", "off")
        self.assertEqual(rc, 1, err)
        self.assertIn("remesh_client: error: FAILED_PRECONDITION: ", err)

    def test_errors_exit_1_with_the_message(self):
        bad = os.path.join(TMP, "bad.obj")
        with open(bad, "wb") as fh:
            fh.write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
        rc, _, err = run_cli(bad, os.path.join(TMP, "o.ply"), "--server", SERVER.address)
        self.assertEqual(rc, 1)
        self.assertIn("remesh_client: error: INVALID_ARGUMENT: OBJ line 4", err)
        good = write_ply("ico.ply", 1)
        rc, _, err = run_cli(good, os.path.join(TMP, "o.ply"), "--server", SERVER.address,
                             "--degree", "9")
        self.assertEqual(rc, 1)
        self.assertIn("remesh_client: error: INVALID_ARGUMENT: degree", err)
        rc, _, err = run_cli(good, os.path.join(TMP, "o.ply"), "--server", "127.0.0.1:1",
                             "--retries", "0")
        self.assertEqual(rc, 1)
        self.assertIn("remesh_client: error: UNAVAILABLE: ", err)
        rc, _, err = run_cli(good, "o.ply", "--optimize", "x")
        self.assertEqual(rc, 2, err)

    def test_ctrl_c_cancels_the_job(self):
        path = write_ply("long.ply", 4)
        p = cli(path, os.path.join(TMP, "long_out.ply"), "--server", SERVER.address,
                "--evolve", "0.2")
        try:
            seen = []
            for line in p.stderr:  # wait for the first evolve step, then interrupt
                seen.append(line)
                if line.startswith("[evolve"):
                    p.send_signal(signal.SIGINT)
                    break
            rest = p.stderr.read()
            p.wait(timeout=20)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        self.assertEqual(p.returncode, 130, "".join(seen) + rest)
        self.assertIn("CANCELLED", rest)
        self.assertFalse(os.path.exists(os.path.join(TMP, "long_out.ply")))

        def cancelled():
            return any('"tag":"long.ply"' in ln and '"status":"CANCELLED"' in ln
                       for ln in SERVER.log().splitlines())

        self.assertTrue(support.wait_until(cancelled), SERVER.log()[-1500:])


if __name__ == "__main__":
    unittest.main()
