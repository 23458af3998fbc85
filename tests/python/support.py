"""Helpers of the Python client tests: the remesh-server process, test meshes, an OBJ reader.

The server binary comes from $REMESH_SERVER (set by run_tests.sh from ctest's
$<TARGET_FILE:remesh-server>), else build/bin/remesh-server of this checkout. Each server runs
on 127.0.0.1 port 0 with --port-file and dies with the test process, also when ctest kills a
test on its timeout: it is started through util-linux's ``setpriv --pdeathsig KILL``, which sets
PR_SET_PDEATHSIG and execs the server (the same pid). No ``preexec_fn``: with one, Python forks
for real and runs grpcio's pre-fork handler, which can wait for ever for the thread pool of the
test's open channels to idle (grpc/grpc#31885); without one it uses vfork, which runs no fork
handlers.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PACKAGE_ROOT = os.path.join(ROOT, "client", "python")
REAL_DATA = os.path.join(ROOT, "tests", "data")
if PACKAGE_ROOT not in sys.path:
    sys.path.insert(0, PACKAGE_ROOT)


def server_binary():
    path = os.environ.get("REMESH_SERVER") or os.path.join(ROOT, "build", "bin", "remesh-server")
    if not os.access(path, os.X_OK):
        raise RuntimeError(f"no remesh-server binary at {path} (set REMESH_SERVER)")
    return path


SETPRIV = shutil.which("setpriv")


class Server:
    """A remesh-server child process on 127.0.0.1:0; ``address`` once started."""

    def __init__(self, *args):
        self.dir = tempfile.mkdtemp(prefix="remesh-pytest-")
        self.port_file = os.path.join(self.dir, "port")
        self.log_path = os.path.join(self.dir, "server.log")
        self.args = [server_binary(), "--listen", "127.0.0.1:0", "--port-file", self.port_file,
                     "--drain-timeout", "1", "--shutdown-grace", "1", *args]
        self.proc = None
        self.address = None

    def start(self, timeout=20):
        self._log = open(self.log_path, "wb")
        prefix = [SETPRIV, "--pdeathsig", "KILL", "--"] if SETPRIV else []
        self.proc = subprocess.Popen(prefix + self.args, stdout=self._log,
                                     stderr=subprocess.STDOUT)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if os.path.exists(self.port_file) and os.path.getsize(self.port_file) > 0:
                with open(self.port_file) as f:
                    port = f.read().strip()
                if port:
                    self.address = "127.0.0.1:" + port
                    return self
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        self.stop()
        raise RuntimeError(f"remesh-server did not start: {self.log()}")

    def log(self):
        try:
            with open(self.log_path, encoding="utf-8", errors="replace") as f:
                return f.read()
        except OSError:
            return ""

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if getattr(self, "_log", None):
            self._log.close()
        return self.proc.returncode if self.proc else None

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


def icosphere(level):
    """(vertices float64, faces int64) of the icosahedron subdivided `level` times, unit sphere."""
    t = (1 + 5 ** 0.5) / 2
    v = np.array([(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                  (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)],
                 dtype=np.float64)
    f = np.array([(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9),
                  (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2),
                  (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
                  (8, 6, 7), (9, 8, 1)], dtype=np.int64)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(level):
        edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        key = np.sort(edges, axis=1)
        uniq, inv = np.unique(key, axis=0, return_inverse=True)
        mid = v[uniq[:, 0]] + v[uniq[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = inv.reshape(3, -1) + len(v)  # midpoints of edges (a,b), (b,c), (c,a)
        a, b, c = f[:, 0], f[:, 1], f[:, 2]
        ab, bc, ca = m[0], m[1], m[2]
        f = np.concatenate([np.stack([a, ab, ca], 1), np.stack([b, bc, ab], 1),
                            np.stack([c, ca, bc], 1), np.stack([ab, bc, ca], 1)])
        v = np.concatenate([v, mid])
    return v, f


def jittered_sphere(level, amount=0.35, seed=1):
    """An icosphere whose vertices are moved along the surface: optimize has work to do."""
    v, f = icosphere(level)
    rng = np.random.default_rng(seed)
    edge = np.linalg.norm(v[f[0, 0]] - v[f[0, 1]])
    v = v + rng.uniform(-amount, amount, v.shape) * edge
    return v / np.linalg.norm(v, axis=1, keepdims=True), f


def read_obj(path):
    """(vertices, faces) of an OBJ file, written independently of remesh_client.meshfile: `v`
    records and `f` records (corners `i`, `i/t`, `i//n`, `i/t/n`), polygons fanned."""
    verts, tris = [], []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            tok = line.split()
            if not tok:
                continue
            if tok[0] == "v":
                verts.append([float(x) for x in tok[1:4]])
            elif tok[0] == "f":
                idx = [int(c.split("/")[0]) - 1 for c in tok[1:]]
                tris += [[idx[0], idx[i], idx[i + 1]] for i in range(1, len(idx) - 1)]
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64)


def wait_until(pred, timeout=10.0, step=0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(step)
    return pred()
