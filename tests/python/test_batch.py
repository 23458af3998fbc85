"""Client.remesh_many against real remesh-server processes: a batch over two replicas, one of
them killed (SIGKILL) in the middle; outputs byte-identical to single-server jobs, refusals in
the manifest with the server's message, resuming submits nothing again, transient failures
exhausted are "failed" and done again, colliding outputs refused before any job."""
import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import unittest

import grpc

import support
import remesh_client
from remesh_client import RemeshError, batch

TMP = None
IN = None
VALID = []    # input paths relative to IN
INVALID = {}  # input path relative to IN -> what is wrong with it
JOB = dict(optimize=2)


def client_binary():
    path = os.path.join(os.path.dirname(support.server_binary()), "remesh-client")
    if not os.access(path, os.X_OK):
        raise RuntimeError(f"no remesh-client binary at {path} (next to the server binary)")
    return path


def generate(shape, rel, n):
    out = os.path.join(IN, rel)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    subprocess.run([client_binary(), "generate", shape, out, "--n", str(n)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=60)
    VALID.append(rel)


def setUpModule():
    global TMP, IN
    TMP = tempfile.mkdtemp(prefix="remesh-pybatch-")
    IN = os.path.join(TMP, "in")
    for n in range(8, 15):
        generate("latlong-sphere", f"round/sphere-{n:02d}.obj", n)
    for n in (8, 10):
        generate("latlong-ellipsoid", f"oval/ellipsoid-{n:02d}.obj", n)
    generate("icosphere", "ico-2.obj", 2)
    os.makedirs(os.path.join(IN, "bad"))
    with open(os.path.join(IN, "bad", "garbage.obj"), "wb") as fh:
        fh.write(bytes(range(256)) * 4)
    INVALID["bad/garbage.obj"] = "garbage bytes"
    with open(os.path.join(IN, "bad", "range.obj"), "w") as fh:
        fh.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 7\n")
    INVALID["bad/range.obj"] = "face index out of range"
    with open(os.path.join(IN, "README.txt"), "w") as fh:
        fh.write("not a mesh: not an input of the batch\n")


def tearDownModule():
    shutil.rmtree(TMP, ignore_errors=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def job_count(server):
    """The jobs the server ran (its log's "job" lines)."""
    n = 0
    for line in server.log().splitlines():
        try:
            n += json.loads(line).get("event") == "job"
        except ValueError:
            pass
    return n


def manifest_lines(out_dir):
    with open(os.path.join(out_dir, batch.MANIFEST), encoding="utf-8") as fh:
        return [json.loads(line) for line in fh]


def read(path):
    with open(path, "rb") as fh:
        return fh.read()


class Batch(unittest.TestCase):
    def test_two_replicas_one_killed_then_resume(self):
        a = support.Server("--workers", "1").start()
        b = support.Server("--workers", "1").start()
        self.addCleanup(a.stop)
        self.addCleanup(b.stop)
        # The same jobs on one server alone: the reference outputs and refusals.
        ref_dir = os.path.join(TMP, "ref")
        ref_error = {}
        with remesh_client.Client(b.address, timeout=60) as c:
            for rel in VALID:
                os.makedirs(os.path.dirname(os.path.join(ref_dir, rel)), exist_ok=True)
                c.remesh_file(os.path.join(IN, rel), os.path.join(ref_dir, rel), **JOB)
            for rel in INVALID:
                with self.assertRaises(RemeshError, msg=rel) as cm:
                    c.remesh_file(os.path.join(IN, rel), os.path.join(ref_dir, rel), **JOB)
                ref_error[rel] = cm.exception

        out = os.path.join(TMP, "out")
        killed = threading.Event()
        ended = []
        lock = threading.Lock()

        def on_record(rec):
            with lock:
                ended.append(rec)
                if sum(r["status"] == "ok" for r in ended) >= 3 and not killed.is_set():
                    a.proc.send_signal(signal.SIGKILL)  # jobs in flight there go elsewhere
                    killed.set()

        target = f"{a.address},{b.address}"
        with remesh_client.Client(target, timeout=60) as c:
            recs = c.remesh_many(IN, out, jobs=3, on_record=on_record, **JOB)
        self.assertTrue(killed.is_set())
        a.proc.wait(timeout=10)

        by_input = {r["input"]: r for r in recs}
        expected = sorted(os.path.join(IN, rel) for rel in VALID + list(INVALID))
        self.assertEqual(sorted(by_input), expected, "one record per mesh file, README.txt out")
        self.assertEqual(len(ended), len(expected))
        for rel in VALID:
            r = by_input[os.path.join(IN, rel)]
            self.assertEqual((r["status"], r["code"], r["skipped"]), ("ok", "OK", False), r)
            self.assertEqual(r["output"], os.path.join(out, rel))
            self.assertIn(r["replica"], (a.address, b.address))
            self.assertGreater(r["summary"]["vertices"], 0, r)
            self.assertEqual((r["summary"]["stage"], r["summary"]["status"]), ("summary", "ok"))
            self.assertTrue(r["summary"]["timings"], r)
            self.assertEqual(read(r["output"]), read(os.path.join(ref_dir, rel)), rel)
        for rel, what in INVALID.items():
            r = by_input[os.path.join(IN, rel)]
            e = ref_error[rel]
            self.assertEqual((r["status"], r["code"], r["message"]),
                             ("refused", e.code.name, e.message), (what, r))
            self.assertEqual(r["summary"], {})
            self.assertFalse(os.path.exists(r["output"]), r)
        self.assertEqual(ref_error["bad/range.obj"].code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("out of range", ref_error["bad/range.obj"].message)
        # Jobs sent to the killed replica went to the other one.
        moved = [r for r in recs if r["attempts"] >= 2]
        self.assertTrue(moved, recs)
        for r in moved:
            self.assertEqual(r["replica"], b.address, r)
        leftovers = [f for _, _, files in os.walk(out) for f in files if ".tmp." in f]
        self.assertEqual(leftovers, [])
        lines = manifest_lines(out)
        self.assertEqual(len(lines), len(expected))
        for line in lines:
            self.assertEqual(set(line), {"input", "output", "status", "code", "message",
                                         "attempts", "replica", "seconds", "job", "summary"})
            self.assertEqual(line["job"], batch.job_fingerprint(**JOB))
            self.assertEqual(line, {k: v for k, v in by_input[line["input"]].items()
                                    if k != "skipped"})
            self.assertGreaterEqual(line["seconds"], 0)

        # Again into the same directory: nothing is submitted, the same statuses come back.
        # (B ran the reference jobs and every batch job whose last attempt went to it.)
        jobs_before = len(VALID) + len(INVALID) + sum(r["replica"] == b.address for r in recs)
        self.assertTrue(support.wait_until(lambda: job_count(b) == jobs_before),
                        (job_count(b), jobs_before))
        with remesh_client.Client(target, timeout=60) as c:
            again = c.remesh_many(IN, out, jobs=3, **JOB)
        self.assertEqual([(r["input"], r["status"]) for r in again],
                         [(r["input"], r["status"]) for r in recs])
        self.assertTrue(all(r["skipped"] for r in again), again)
        self.assertEqual(job_count(b), jobs_before)
        self.assertEqual(len(manifest_lines(out)), len(expected))

        # An ok input whose output is gone is done again, and only that one.
        gone = os.path.join(out, VALID[0])
        os.unlink(gone)
        with remesh_client.Client(b.address, timeout=60) as c:
            third = c.remesh_many(IN, out, jobs=3, **JOB)
        redone = [r for r in third if not r["skipped"]]
        self.assertEqual([r["output"] for r in redone], [gone])
        self.assertEqual(redone[0]["status"], "ok")
        self.assertTrue(support.wait_until(lambda: job_count(b) == jobs_before + 1),
                        (job_count(b), jobs_before))
        self.assertEqual(read(gone), read(os.path.join(ref_dir, VALID[0])))
        self.assertEqual(manifest_lines(out)[-1]["input"], os.path.join(IN, VALID[0]))

    def test_transient_failures_exhausted_are_failed_and_done_again(self):
        dead = f"127.0.0.1:{free_port()},127.0.0.1:{free_port()}"
        out = os.path.join(TMP, "out-dead")
        src = [os.path.join(IN, VALID[0]), os.path.join(IN, VALID[1])]
        with remesh_client.Client(dead, timeout=10) as c:
            recs = c.remesh_many(src, out, jobs=2, attempts=3, **JOB)
        for r in recs:
            self.assertEqual((r["status"], r["code"], r["attempts"]),
                             ("failed", "UNAVAILABLE", 3), r)
            self.assertTrue(r["message"].startswith("gave up after 3 attempts: "), r)
            self.assertIn(r["replica"], dead.split(","))
            self.assertFalse(os.path.exists(r["output"]))
        # The replica rotates per attempt: job 0 went to replicas 0, 1, 0; job 1 to 1, 0, 1.
        self.assertEqual(recs[0]["replica"], dead.split(",")[0])
        self.assertEqual(recs[1]["replica"], dead.split(",")[1])
        with support.Server("--workers", "1") as s:
            with remesh_client.Client(s.address, timeout=60) as c:
                again = c.remesh_many(src, out, jobs=2, output_format="ply", **JOB)
                self.assertTrue(support.wait_until(lambda: job_count(s) == 2), s.log())
                for r in again:
                    self.assertEqual((r["status"], r["skipped"], r["attempts"]),
                                     ("ok", False, 1), r)
                    self.assertTrue(r["output"].endswith(".ply"), r)
                    self.assertTrue(os.path.getsize(r["output"]) > 0)
                # Other job options: the earlier results are not theirs, both are done again.
                other = c.remesh_many(src, out, jobs=2, output_format="ply", optimize=3)
                self.assertTrue(support.wait_until(lambda: job_count(s) == 4), s.log())
                self.assertEqual([r["skipped"] for r in other], [False, False])

    def test_refused_before_any_job(self):
        nowhere = f"127.0.0.1:{free_port()}"
        out = os.path.join(TMP, "out-never")
        twins = [os.path.join(IN, "round", "sphere-08.obj"), os.path.join(TMP, "x", "sphere-08.obj")]
        listing = os.path.join(TMP, "list.txt")
        with open(listing, "w") as fh:
            fh.write("# two files\nin/round/sphere-08.obj\n\nin/README.txt\n")
        with remesh_client.Client(nowhere) as c:
            with self.assertRaisesRegex(ValueError, "would both be written to"):
                c.remesh_many(twins, out)
            with self.assertRaisesRegex(ValueError, "overwritten by its own output"):
                c.remesh_many(IN, IN)
            with self.assertRaisesRegex(ValueError, "output_format"):
                c.remesh_many(IN, out, output_format="xyz")
            with self.assertRaisesRegex(ValueError, "no such directory or list file"):
                c.remesh_many(os.path.join(IN, "missing"), out)
            with self.assertRaisesRegex(ValueError, r"list.txt line 4: 'in/README.txt' is not"):
                c.remesh_many(listing, out)
            with self.assertRaises(RemeshError) as cm:
                c.remesh_many(IN, out, projection="nope")
            self.assertEqual(cm.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
            with self.assertRaisesRegex(ValueError, "jobs"):
                c.remesh_many(IN, out, jobs=0)
        self.assertFalse(os.path.exists(out))

    def test_plan_of_a_list_file_and_of_a_directory(self):
        listing = os.path.join(IN, "round", "list.txt")
        with open(listing, "w") as fh:
            fh.write("# relative to the list's directory\nsphere-09.obj\n\n  ../ico-2.obj  \n")
        self.addCleanup(os.unlink, listing)
        out = os.path.join(TMP, "planned")
        jobs = batch.plan(listing, out, "PLY")
        self.assertEqual([(j.index, j.input, j.output) for j in jobs],
                         [(0, os.path.join(IN, "round", "sphere-09.obj"),
                           os.path.join(out, "sphere-09.ply")),
                          (1, os.path.join(IN, "ico-2.obj"), os.path.join(out, "ico-2.ply"))])
        # A directory: sorted, subdirectories kept, the output directory inside it left out.
        self.assertEqual([os.path.relpath(j.input, IN) for j in batch.plan(IN, out)],
                         sorted(VALID + list(INVALID), key=lambda r: r.split("/")))
        inner = os.path.join(IN, "oval", "out")
        os.makedirs(inner)
        self.addCleanup(shutil.rmtree, inner)
        shutil.copy(os.path.join(IN, "ico-2.obj"), inner)
        rels = [os.path.relpath(j.output, inner) for j in batch.plan(os.path.join(IN, "oval"), inner)]
        self.assertEqual(rels, ["ellipsoid-08.obj", "ellipsoid-10.obj"])

    def test_classification(self):
        C = grpc.StatusCode
        cases = {(C.UNAVAILABLE, 0): "retry", (C.ABORTED, 0): "retry", (C.UNKNOWN, 0): "retry",
                 (C.CANCELLED, 0): "retry", (C.RESOURCE_EXHAUSTED, 250): "retry",
                 (C.DATA_LOSS, 0): "retry", (C.NOT_FOUND, 0): "refused",
                 (C.RESOURCE_EXHAUSTED, 0): "refused", (C.INVALID_ARGUMENT, 0): "refused",
                 (C.FAILED_PRECONDITION, 0): "refused", (C.OUT_OF_RANGE, 0): "refused",
                 (C.DEADLINE_EXCEEDED, 0): "refused", (C.INTERNAL, 0): "refused",
                 (C.UNIMPLEMENTED, 0): "refused", (C.PERMISSION_DENIED, 0): "refused",
                 (C.UNAUTHENTICATED, 0): "refused"}
        for (code, retry_after), kind in cases.items():
            self.assertEqual(batch.classify(RemeshError(code, "m", retry_after)), kind,
                             (code, retry_after))


if __name__ == "__main__":
    unittest.main()
