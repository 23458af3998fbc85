"""Every error class of the Python client against real remesh-server processes: each one a
RemeshError with the right grpc.StatusCode and the server's message; retries on a full queue;
deadlines and KeyboardInterrupt cancel the job on the server (its log line says so)."""
import json
import os
import shutil
import socket
import tempfile
import threading
import time
import unittest

import grpc

import support
import remesh_client
from remesh_client import RemeshError

SERVERS = {}
TMP = None
BAD_OBJ = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"


def long_job():
    """A job that runs for many seconds (mean-curvature flow on 2562 vertices)."""
    v, f = support.icosphere(4)
    return (v, f), dict(evolve=0.2)


def setUpModule():
    global TMP
    TMP = tempfile.mkdtemp(prefix="remesh-pyerr-")
    token = os.path.join(TMP, "token")
    with open(token, "w") as fh:
        fh.write("s3cret\n")
    SERVERS["main"] = support.Server("--workers", "2").start()
    SERVERS["small"] = support.Server("--workers", "1", "--max-vertices", "100").start()
    SERVERS["busy"] = support.Server("--workers", "1", "--max-queue", "0").start()
    SERVERS["auth"] = support.Server("--workers", "1", "--auth-token-file", token).start()


def tearDownModule():
    for s in SERVERS.values():
        s.stop()
    shutil.rmtree(TMP, ignore_errors=True)


def job_lines(server, tag):
    out = []
    for line in server.log().splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue
        if rec.get("event") == "job" and rec.get("tag") == tag:
            out.append(rec)
    return out


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Errors(unittest.TestCase):
    def assertRemeshError(self, cm, code, *fragments):
        e = cm.exception
        self.assertIsInstance(e, RemeshError)
        self.assertEqual(e.code, code, str(e))
        for frag in fragments:
            self.assertIn(frag, e.message)
        self.assertEqual(str(e), f"{code.name}: {e.message}")

    def test_bad_mesh_bytes_name_the_obj_line(self):
        path = os.path.join(TMP, "bad.obj")
        with open(path, "wb") as fh:
            fh.write(BAD_OBJ)
        out = os.path.join(TMP, "never.ply")
        with remesh_client.Client(SERVERS["main"].address) as c:
            with self.assertRaises(RemeshError) as cm:
                c.remesh_file(path, out)
        self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "OBJ line 4")
        self.assertFalse(os.path.exists(out))

    def test_bad_parameter_names_it(self):
        v, f = support.icosphere(1)
        with remesh_client.Client(SERVERS["main"].address) as c:
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, degree=9)
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "degree")
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, adapt=True, target_edge=-1)
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "target_edge")
            # degree is proto3 optional: 0 is sent as an explicit 0, not "the default".
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, degree=0)
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "degree")
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, evolve=0.1, adapt_every=0)
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "adapt_every")

    def test_bad_arguments_refused_before_sending(self):
        v, f = support.icosphere(1)
        # No server at all: these never reach the network.
        with remesh_client.Client(f"127.0.0.1:{free_port()}", retries=0) as c:
            cases = [(dict(projection="foo"), "projection"),
                     (dict(surface="x"), "surface"), (dict(refine="quartic"), "refine"),
                     (dict(repair="maybe"), "repair"), (dict(output_format="xyz"), "output_format"),
                     (dict(optimize="many"), "optimize_iterations"),
                     (dict(degree=2.5), "degree"), (dict(smoothness=3), "smoothness")]
            for kw, frag in cases:
                with self.assertRaises(RemeshError) as cm:
                    c.remesh(v, f, **kw)
                self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, frag)
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f[:, :2])
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "faces")
            with self.assertRaises(RemeshError) as cm:
                c.remesh_file(os.path.join(TMP, "x.dae"), os.path.join(TMP, "y.ply"))
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "extension")
            with self.assertRaises(RemeshError) as cm:
                c.remesh_file(os.path.join(TMP, "missing.obj"), os.path.join(TMP, "y.ply"))
            self.assertRemeshError(cm, grpc.StatusCode.INVALID_ARGUMENT, "missing.obj")

    def test_repair_off_refuses_a_defect(self):
        v, f = support.icosphere(1)
        f = f.copy()
        f[0] = f[0, ::-1]  # one face against the others: needs repair
        with remesh_client.Client(SERVERS["main"].address) as c:
            r = c.remesh(v, f)
            self.assertEqual(r.summary["status"], "ok")
            self.assertGreater(r.metrics[0]["repaired"], 0)
            self.assertTrue(r.warnings)
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, repair=False)
        self.assertRemeshError(cm, grpc.StatusCode.FAILED_PRECONDITION)

    def test_over_the_vertex_limit(self):
        v, f = support.icosphere(2)  # 162 vertices > --max-vertices 100
        with remesh_client.Client(SERVERS["small"].address) as c:
            t = time.monotonic()
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f)
            self.assertLess(time.monotonic() - t, 0.9, "a size limit must not be retried")
            self.assertEqual(cm.exception.retry_after_ms, 0)
            self.assertRemeshError(cm, grpc.StatusCode.RESOURCE_EXHAUSTED, "max_vertices")
            r = c.remesh(*support.icosphere(1))  # 42 vertices pass
            self.assertEqual(r.num_vertices, 42)

    def test_timeout_cancels_the_job_on_the_server(self):
        (v, f), kw = long_job()
        with remesh_client.Client(SERVERS["main"].address, timeout=0.5) as c:
            t = time.monotonic()
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f, tag="py-timeout", **kw)
            self.assertLess(time.monotonic() - t, 5)
        self.assertIn(cm.exception.code,
                      (grpc.StatusCode.DEADLINE_EXCEEDED, grpc.StatusCode.CANCELLED))
        self.assertTrue(support.wait_until(lambda: job_lines(SERVERS["main"], "py-timeout")),
                        SERVERS["main"].log()[-2000:])
        rec = job_lines(SERVERS["main"], "py-timeout")[0]
        self.assertIn(rec["status"], ("DEADLINE_EXCEEDED", "CANCELLED"), rec)
        self.assertLess(rec["run_s"], 5, rec)

    def test_keyboard_interrupt_cancels_the_job_on_the_server(self):
        (v, f), kw = long_job()

        def interrupt(m):
            if m["stage"] != "input":
                raise KeyboardInterrupt

        with remesh_client.Client(SERVERS["main"].address, timeout=60) as c:
            with self.assertRaises(KeyboardInterrupt):
                c.remesh(v, f, tag="py-interrupt", on_metrics=interrupt, **kw)
        self.assertTrue(support.wait_until(lambda: job_lines(SERVERS["main"], "py-interrupt")))
        rec = job_lines(SERVERS["main"], "py-interrupt")[0]
        self.assertEqual(rec["status"], "CANCELLED", rec)
        self.assertLess(rec["run_s"], 5, rec)

    def test_callback_error_cancels_and_propagates(self):
        (v, f), kw = long_job()

        def fail(m):
            if m["stage"] != "input":
                raise ZeroDivisionError("from the callback")

        with remesh_client.Client(SERVERS["main"].address, timeout=60) as c:
            with self.assertRaises(ZeroDivisionError):
                c.remesh(v, f, tag="py-callback", on_metrics=fail, **kw)
        self.assertTrue(support.wait_until(lambda: job_lines(SERVERS["main"], "py-callback")))
        self.assertEqual(job_lines(SERVERS["main"], "py-callback")[0]["status"], "CANCELLED")

    def test_server_gone(self):
        v, f = support.icosphere(1)
        address = f"127.0.0.1:{free_port()}"
        with remesh_client.Client(address, retries=0, timeout=10) as c:
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f)
            self.assertRemeshError(cm, grpc.StatusCode.UNAVAILABLE)
            with self.assertRaises(RemeshError) as cm:
                c.info()
            self.assertRemeshError(cm, grpc.StatusCode.UNAVAILABLE)
            with self.assertRaises(RemeshError) as cm:
                c.health()
            self.assertRemeshError(cm, grpc.StatusCode.UNAVAILABLE)
        # UNAVAILABLE is retried with backoff (0.2 s, then 0.4 s, plus jitter) before it is raised.
        with remesh_client.Client(address, retries=2, timeout=10) as c:
            t = time.monotonic()
            with self.assertRaises(RemeshError) as cm:
                c.remesh(v, f)
            self.assertGreaterEqual(time.monotonic() - t, 0.6)
            self.assertEqual(cm.exception.code, grpc.StatusCode.UNAVAILABLE)

    def test_queue_full_is_retried_after_retry_after_ms(self):
        busy = SERVERS["busy"]  # one worker, no queue
        (v, f), kw = long_job()
        blocker_error = []

        def blocker():
            with remesh_client.Client(busy.address, timeout=1.5, retries=0) as c:
                try:
                    c.remesh(v, f, tag="py-blocker", **kw)
                except RemeshError as e:
                    blocker_error.append(e)

        t = threading.Thread(target=blocker)
        t.start()
        try:
            with remesh_client.Client(busy.address, timeout=30) as c:
                self.assertTrue(support.wait_until(lambda: c.info()["running_jobs"] == 1, 10))
                small = support.icosphere(1)
                c.retries = 0
                with self.assertRaises(RemeshError) as cm:
                    c.remesh(*small, tag="py-refused")
                self.assertRemeshError(cm, grpc.StatusCode.RESOURCE_EXHAUSTED, "queue full")
                self.assertEqual(cm.exception.retry_after_ms, 1000)
                c.retries = 4
                started = time.monotonic()
                r = c.remesh(*small, optimize=1, tag="py-retried")
                self.assertEqual(r.summary["status"], "ok")
                self.assertGreaterEqual(r.attempts, 2)
                self.assertGreaterEqual(time.monotonic() - started, 0.9)  # waited retry-after
        finally:
            t.join(30)
        self.assertEqual(len(blocker_error), 1)
        self.assertEqual(blocker_error[0].code, grpc.StatusCode.DEADLINE_EXCEEDED)

    def test_auth_token(self):
        auth = SERVERS["auth"]
        v, f = support.icosphere(1)
        for token in (None, "wrong"):
            with remesh_client.Client(auth.address, token=token) as c:
                with self.assertRaises(RemeshError) as cm:
                    c.remesh(v, f)
                self.assertRemeshError(cm, grpc.StatusCode.UNAUTHENTICATED)
                with self.assertRaises(RemeshError) as cm:
                    c.info()
                self.assertRemeshError(cm, grpc.StatusCode.UNAUTHENTICATED)
        with remesh_client.Client(auth.address, token="s3cret") as c:
            self.assertTrue(c.info()["auth_required"])
            self.assertEqual(c.remesh(v, f).summary["status"], "ok")


if __name__ == "__main__":
    unittest.main()
