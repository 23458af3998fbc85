"""Many mesh files as one batch: :func:`remesh_many` (also ``Client.remesh_many``).

Every input file is one job; ``jobs`` of them are in flight at once. The server target is one
address, a DNS name that resolves to several replicas (balanced per call with gRPC's
``round_robin``), or a comma list ``HOST1:PORT1,HOST2:PORT2`` (one channel per replica; attempt
k of a job goes to the replica after the one of attempt k-1).

A job is tried again, on another replica, only when its failure is transient: UNAVAILABLE
(replica down, draining, stream broken), ABORTED, UNKNOWN, DATA_LOSS (result cut short),
CANCELLED (not cancelled by the batch itself) and RESOURCE_EXHAUSTED with the server's
``retry-after-ms`` trailer (its queue is full). At most ``attempts`` attempts in all, 100 ms
apart, doubling, at most 2 s (plus jitter; a full queue's retry-after when longer); waits for a
full queue do not count as attempts (up to 100 of them). Every other code is the server's
verdict on the input (INVALID_ARGUMENT, FAILED_PRECONDITION, OUT_OF_RANGE, RESOURCE_EXHAUSTED
without retry-after: a size or memory limit, DEADLINE_EXCEEDED, INTERNAL, UNIMPLEMENTED,
PERMISSION_DENIED, UNAUTHENTICATED, ...): "refused", final.

Outputs are written atomically (``OUT.tmp.<pid>.<n>``, then renamed). Each job that ends
appends one JSON line to ``OUT_DIR/manifest.jsonl`` (flushed and fsync'd); the latest line of
an input wins::

    {"input": "/abs/in/a.obj", "output": "/abs/out/a.obj", "status": "ok", "code": "OK",
     "message": "", "attempts": 1, "replica": "10.0.0.7:50051", "seconds": 0.8,
     "job": "9c0d5e1f2a3b4c5d", "summary": {...the final mesh's metrics, "status": "ok",
                                            "timings": [...]}}

``status`` is "ok", "refused" (the server refused the input: a final code) or "failed"
(transient failures until the attempts ran out, or a local error: the input unreadable or of
an unknown extension, the output not writable). ``replica`` is the target of the last attempt
(one replica of a comma list, or the one target). ``job`` is a fingerprint of the job options
(:func:`job_fingerprint`). A later batch into the same ``OUT_DIR`` resumes: an input whose latest record is "ok" (and whose output file exists)
or "refused", for the same job fingerprint, is not submitted again; every other input is.
"""
from __future__ import annotations

import concurrent.futures as cf
import itertools
import json
import os
import random
import sys
import threading
import time
from dataclasses import dataclass
from typing import IO, Any, Callable, Dict, Iterable, List, Optional, Tuple, Union

import grpc

from .client import _FORMATS, _INPUT_FORMATS, Client, RemeshError, _input_format

__all__ = ["remesh_many", "Batch", "plan", "read_manifest", "job_fingerprint", "classify",
           "MANIFEST", "Job", "Record"]

#: The manifest's file name in the output directory.
MANIFEST = "manifest.jsonl"
#: Backoff before the next attempt of a job: first wait, cap (seconds).
BACKOFF_S = 0.1
MAX_BACKOFF_S = 2.0

_C = grpc.StatusCode
#: Failures worth another attempt on another replica (RESOURCE_EXHAUSTED: see classify()).
TRANSIENT = frozenset({_C.UNAVAILABLE, _C.ABORTED, _C.UNKNOWN, _C.DATA_LOSS, _C.CANCELLED})
#: Waits for a full queue that do not count as attempts, per job.
MAX_QUEUE_WAITS = 100

Record = Dict[str, Any]
PathLike = Union[str, "os.PathLike[str]"]
#: What a batch takes: a directory or a list file, or the input files themselves.
Paths = Union[PathLike, Iterable[PathLike]]


def classify(err: RemeshError) -> str:
    """'retry' (transient: another attempt, on another replica) or 'refused' (final) for
    the error of a job that the batch did not cancel itself."""
    if err.code == _C.RESOURCE_EXHAUSTED:
        return "retry" if err.retry_after_ms > 0 else "refused"
    return "retry" if err.code in TRANSIENT else "refused"


def _fnv1a_hex(data: bytes) -> str:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def job_fingerprint(**options: Any) -> str:
    """The fingerprint of a batch's job options (16 hex digits): FNV-1a 64 of the
    deterministically serialized JobSpec holding only the options, draco bits, GLB
    compression, time limit and report flag. Raises RemeshError INVALID_ARGUMENT for bad
    options. (Records with another fingerprint, e.g. from other options, are done again.)"""
    from .remesh.v1 import remesh_pb2 as pb
    opts = {k: v for k, v in options.items() if k not in ("timeout", "on_metrics", "progress")}
    spec = Client._spec(input_format="ply", output_format="ply", total=1, **opts)
    fp = pb.JobSpec(options=spec.options,
                    draco_quantization_bits=spec.draco_quantization_bits,
                    glb_uncompressed=spec.glb_uncompressed, time_limit_s=spec.time_limit_s,
                    report=spec.report)
    return _fnv1a_hex(fp.SerializeToString(deterministic=True))


@dataclass(frozen=True)
class Job:
    """One input of a batch: absolute input and output paths, its place in the batch."""
    index: int
    input: str
    output: str


def _output_name(name: str, output_format: Optional[str]) -> str:
    if output_format is None:
        return name
    return os.path.splitext(name)[0] + "." + output_format


def _output_format(output_format: Optional[str]) -> Optional[str]:
    """``output_format`` as an extension ('PLY', '.ply' -> 'ply'); ValueError when unknown."""
    if output_format is None:
        return None
    fmt = str(output_format).lower().lstrip(".")
    if fmt not in _FORMATS:
        raise ValueError(f"output_format: {output_format!r} is not one of "
                         f"{'|'.join(sorted(_FORMATS))}")
    return fmt


def _is_input(path: str) -> bool:
    return os.path.splitext(path)[1].lower().lstrip(".") in _INPUT_FORMATS


def plan(paths: Paths, out_dir: PathLike,
         output_format: Optional[str] = None) -> List[Job]:
    """The jobs of a batch: one per input file, with its output path.

    ``paths`` is one of
      * a directory: its mesh files (.obj .drc .ply .off .stl .glb), recursively, sorted;
        each output keeps the subdirectory relative to it; ``out_dir`` inside it is left out;
      * a list file: one path per line (relative ones to the list's directory; blank lines and
        ``#`` comments skipped); outputs ``out_dir/<file name>``;
      * a list of paths; outputs ``out_dir/<file name>``.
    The output's extension is ``output_format``, by default the input's own. Raises ValueError
    when two inputs map to one output, an output would overwrite its input, ``paths`` names
    no mesh file, a list file names one of another extension, or for an unknown output format.
    """
    output_format = _output_format(output_format)
    out_root = os.path.abspath(os.fspath(out_dir))
    pairs: List[Tuple[str, str]] = []

    def by_name(src: str) -> None:
        pairs.append((src, os.path.join(out_root,
                                        _output_name(os.path.basename(src), output_format))))

    if isinstance(paths, (str, os.PathLike)):
        top = os.path.abspath(os.fspath(paths))
        if os.path.isdir(top):
            skip = os.path.realpath(out_root)
            found: List[str] = []
            for d, dirs, files in os.walk(top):
                dirs[:] = [x for x in dirs if os.path.realpath(os.path.join(d, x)) != skip]
                found += [os.path.relpath(os.path.join(d, f), top) for f in files
                          if _is_input(f) and os.path.isfile(os.path.join(d, f))]
            for rel in sorted(found, key=lambda r: r.split(os.sep)):
                pairs.append((os.path.join(top, rel),
                              os.path.join(out_root, _output_name(rel, output_format))))
        elif os.path.isfile(top):
            with open(top, encoding="utf-8") as fh:
                for line_no, line in enumerate(fh, 1):
                    entry = line.strip()
                    if not entry or entry.startswith("#"):
                        continue
                    src = os.path.normpath(os.path.join(os.path.dirname(top), entry))
                    if not _is_input(src):
                        raise ValueError(f"{top} line {line_no}: {entry!r} is not a mesh file "
                                         "(.obj .drc .ply .off .stl .glb)")
                    by_name(src)
        else:
            raise ValueError(f"{top}: no such directory or list file")
        if not pairs:
            raise ValueError(f"{top}: no mesh files (.obj .drc .ply .off .stl .glb)")
    else:
        for p in paths:
            by_name(os.path.abspath(os.fspath(p)))
        if not pairs:
            raise ValueError("paths: no input files")
    seen: Dict[str, str] = {}
    for src, out in pairs:
        if os.path.realpath(out) == os.path.realpath(src):
            raise ValueError(f"{src} would be overwritten by its own output (give another "
                             "out_dir or output_format)")
        if out in seen:
            raise ValueError(f"{seen[out]} and {src} would both be written to {out}")
        seen[out] = src
    return [Job(i, src, out) for i, (src, out) in enumerate(pairs)]


def read_manifest(path: PathLike) -> Dict[str, Record]:
    """The latest record of each input in a manifest (JSON Lines); {} when there is none.
    Lines that are not a JSON object with an "input" (e.g. one cut by a crash) are ignored."""
    latest: Dict[str, Record] = {}
    try:
        fh = open(path, encoding="utf-8")
    except FileNotFoundError:
        return latest
    with fh:
        for line in fh:
            try:
                rec = json.loads(line)
            except ValueError:
                continue
            if isinstance(rec, dict) and isinstance(rec.get("input"), str):
                latest[rec["input"]] = rec
    return latest


class _Manifest:
    """Appends records, one line each, flushed and fsync'd; safe across threads."""

    def __init__(self, path: str) -> None:
        self._lock = threading.Lock()
        self._fh: IO[str] = open(path, "a+", encoding="utf-8")
        self._fh.seek(0, os.SEEK_END)
        if self._fh.tell() > 0:  # a line cut by a crash must not swallow the next one
            self._fh.seek(self._fh.tell() - 1)
            if self._fh.read(1) != "\n":
                self._fh.write("\n")

    def append(self, rec: Record) -> None:
        line = json.dumps(rec, sort_keys=False) + "\n"
        with self._lock:
            self._fh.write(line)
            self._fh.flush()
            os.fsync(self._fh.fileno())

    def close(self) -> None:
        self._fh.close()


class _Stopped(Exception):
    """Raised from a job's metrics callback when the batch stops: cancels the call."""


class _Progress:
    """One updating line on stderr (a terminal only)."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.total = total
        self.enabled = enabled and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
        self.done = 0
        self.failed = 0
        self.in_flight = 0
        self.finished_here = 0
        self._t0 = time.monotonic()
        self._lock = threading.Lock()

    def update(self, *, started: int = 0, ended: Optional[str] = None,
               skipped: Optional[str] = None) -> None:
        with self._lock:
            self.in_flight += started
            for status, here in ((ended, True), (skipped, False)):
                if status is None:
                    continue
                self.done += 1
                self.failed += status != "ok"
                if here:
                    self.in_flight -= 1
                    self.finished_here += 1

    def render(self, final: bool = False) -> None:
        if not self.enabled:
            return
        with self._lock:
            elapsed = max(time.monotonic() - self._t0, 1e-9)
            rate = self.finished_here / elapsed
            left = self.total - self.done
            eta = f"{left / rate:.0f}" if rate > 0 else "?"
            text = (f"batch: {self.done}/{self.total} done, {self.failed} failed, "
                    f"{self.in_flight} in flight, {rate:.2f} jobs/s, ETA {eta} s")
        sys.stderr.write("\r\x1b[K" + text + ("\n" if final else ""))
        sys.stderr.flush()


class Batch:
    """A batch into ``out_dir`` over the server(s) of ``client`` (see the module's doc).

    One Client per replica (a comma list) or one with round_robin (one target) is opened with
    ``client``'s token, TLS and timeout and no retries of its own: the batch decides. ``options``
    are :meth:`Client.remesh`'s keywords (the job options: the proto's JobOptions fields, see
    :func:`remesh_many`; not ``output_format``, ``progress``, ``report``).
    ``on_record`` is called with each record as its job ends (from the job's thread).
    """

    def __init__(self, client: Client, out_dir: PathLike, *, jobs: int = 4, attempts: int = 4,
                 output_format: Optional[str] = None, progress: bool = False,
                 on_record: Optional[Callable[[Record], None]] = None,
                 **options: Any) -> None:
        if not 1 <= int(jobs) <= 1024:
            raise ValueError(f"jobs: {jobs} is out of range (1..1024)")
        if not 1 <= int(attempts) <= 100:
            raise ValueError(f"attempts: {attempts} is out of range (1..100)")
        for bad in ("output_format", "report"):
            if bad in options:
                raise TypeError(f"remesh_many: {bad} is not a job option of a batch")
        self.client = client
        self.out_dir = os.path.abspath(os.fspath(out_dir))
        self.jobs = int(jobs)
        self.attempts = int(attempts)
        self.output_format = output_format = _output_format(output_format)
        self.progress = progress
        self.on_record = on_record
        self._user_on_metrics: Optional[Callable[[Dict[str, Any]], None]] = \
            options.pop("on_metrics", None)
        options.pop("progress", None)  # per-job bars: the batch has its own line
        self.options = options
        # The job options are checked once, before any job runs (RemeshError INVALID_ARGUMENT).
        spec_opts = {k: v for k, v in options.items() if k != "timeout"}
        Client._spec(input_format="ply", output_format=output_format or "ply", total=1,
                     **spec_opts)
        self.fingerprint = job_fingerprint(**spec_opts)
        self._stop = threading.Event()
        self._tmp_counter = itertools.count()
        self._tmp_lock = threading.Lock()

    # -- replicas --

    def _open_clients(self) -> List[Client]:
        settings = dict(self.client._settings)
        extra = list(settings.pop("channel_options"))
        replicas = self.client.replicas
        if len(replicas) > 1:
            return [Client(r, retries=0, channel_options=extra, **settings) for r in replicas]
        return [Client(replicas[0], retries=0,
                       channel_options=extra + [("grpc.lb_policy_name", "round_robin")],
                       **settings)]

    # -- one job --

    def _on_metrics(self, m: Dict[str, Any]) -> None:
        if self._stop.is_set():
            raise _Stopped()
        if self._user_on_metrics is not None:
            self._user_on_metrics(m)

    def _write(self, path: str, data: bytes) -> None:
        with self._tmp_lock:
            n = next(self._tmp_counter)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        tmp = f"{path}.tmp.{os.getpid()}.{n}"
        try:
            with open(tmp, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise

    def _run_job(self, job: Job, clients: List[Client]) -> Record:
        t0 = time.monotonic()
        n = len(clients)
        targets = [c.address for c in clients]

        def record(status: str, code: str, message: str, attempts: int, replica: str,
                   summary: Optional[Dict[str, Any]] = None) -> Record:
            return {"input": job.input, "output": job.output, "status": status, "code": code,
                    "message": message, "attempts": attempts, "replica": replica,
                    "seconds": round(time.monotonic() - t0, 6), "job": self.fingerprint,
                    "summary": summary or {}}

        out_fmt = os.path.splitext(job.output)[1].lower().lstrip(".")
        try:
            _input_format(job.input)
            if out_fmt not in _FORMATS:
                raise RemeshError(_C.INVALID_ARGUMENT,
                                  f"{job.output}: unknown output extension")
            with open(job.input, "rb"):
                pass
        except RemeshError as e:
            return record("failed", e.code.name, e.message, 0, "")
        except OSError as e:
            return record("failed", _C.INVALID_ARGUMENT.name,
                          f"{job.input}: cannot open for reading: {e.strerror}", 0, "")
        options = dict(self.options, on_metrics=self._on_metrics)
        options.setdefault("tag", job.input)
        backoff = BACKOFF_S
        attempt, tries, queue_waits = 0, 0, 0
        while True:
            attempt += 1
            k = (job.index + tries) % n  # the next replica on each try
            tries += 1
            replica = targets[k]
            if self._stop.is_set():
                return record("failed", _C.CANCELLED.name, "the batch was stopped",
                              attempt - 1, replica)
            try:
                result = clients[k]._file_job(job.input, out_fmt, options)
            except _Stopped:
                return record("failed", _C.CANCELLED.name, "the batch was stopped", attempt,
                              replica)
            except RemeshError as e:
                if classify(e) == "refused":
                    return record("refused", e.code.name, e.message, attempt, replica)
                if e.code == _C.RESOURCE_EXHAUSTED and queue_waits < MAX_QUEUE_WAITS:
                    queue_waits += 1  # a full queue: a wait, not a failed attempt
                    attempt -= 1
                if attempt >= self.attempts:
                    return record("failed", e.code.name,
                                  f"gave up after {attempt} attempts: {e.message}", attempt,
                                  replica)
                wait = max(e.retry_after_ms / 1000.0,
                           backoff + random.uniform(0, backoff / 2))
                backoff = min(backoff * 2, MAX_BACKOFF_S)
                if self._stop.wait(wait):
                    return record("failed", _C.CANCELLED.name, "the batch was stopped",
                                  attempt, replica)
                continue
            try:
                self._write(job.output, bytes(result.data))
            except OSError as e:
                return record("failed", _C.INTERNAL.name,
                              f"writing the output: {job.output}: {e.strerror}", attempt,
                              replica)
            summary = dict(result.summary.get("metrics", {}),
                           status=result.summary.get("status", "ok"),
                           timings=result.summary.get("timings", []))
            return record("ok", "OK", "", attempt, replica, summary)

    # -- the batch --

    def run(self, paths: Paths) -> List[Record]:
        """Runs the batch; returns one record per input, in input order, each with
        ``"skipped"``: True when the manifest said it was done (its recorded record)."""
        jobs = plan(paths, self.out_dir, self.output_format)
        os.makedirs(self.out_dir, exist_ok=True)
        manifest_path = os.path.join(self.out_dir, MANIFEST)
        previous = read_manifest(manifest_path)
        results: List[Optional[Record]] = [None] * len(jobs)
        todo: List[Job] = []
        bar = _Progress(len(jobs), self.progress)
        for job in jobs:
            rec = previous.get(job.input)
            if rec is not None and rec.get("job") == self.fingerprint and (
                    rec.get("status") == "refused" or (
                        rec.get("status") == "ok" and os.path.isfile(job.output))):
                results[job.index] = dict(rec, skipped=True)
                bar.update(skipped=str(rec["status"]))
            else:
                todo.append(job)
        if not todo:
            bar.render(final=True)
            return [r for r in results if r is not None]
        manifest = _Manifest(manifest_path)
        clients = self._open_clients()
        self._stop.clear()

        def one(job: Job) -> Record:
            bar.update(started=1)
            rec = self._run_job(job, clients)
            manifest.append(rec)
            bar.update(ended=rec["status"])
            if self.on_record is not None:
                self.on_record(dict(rec))
            return rec

        pool = cf.ThreadPoolExecutor(max_workers=self.jobs, thread_name_prefix="remesh-batch")
        try:
            futures = {pool.submit(one, job): job for job in todo}
            pending = set(futures)
            while pending:
                finished, pending = cf.wait(pending, timeout=0.5,
                                            return_when=cf.FIRST_COMPLETED)
                for fut in finished:
                    results[futures[fut].index] = dict(fut.result(), skipped=False)
                bar.render()
            bar.render(final=True)
        except BaseException:
            self._stop.set()  # KeyboardInterrupt, an on_record error: stop the running jobs
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        finally:
            pool.shutdown(wait=True)
            for c in clients:
                c.close()
            manifest.close()
        return [r for r in results if r is not None]


def remesh_many(client: Client, paths: Paths, out_dir: PathLike,
                *, jobs: int = 4, attempts: int = 4, output_format: Optional[str] = None,
                progress: bool = False, on_record: Optional[Callable[[Record], None]] = None,
                **options: Any) -> List[Record]:
    """Remeshes the mesh files ``paths`` (a list, or a directory) into ``out_dir`` over
    ``client``'s server(s); returns one record per input (see the module's doc).

    Args:
        client: whose target (one address, a DNS name of several replicas or a comma list),
            token, TLS settings and timeout (per attempt) the batch uses.
        paths: mesh files (outputs ``out_dir/<basename>``) or a directory (its mesh files,
            recursively; outputs keep their subdirectories).
        out_dir: the outputs and ``manifest.jsonl``.
        jobs: jobs in flight at once.
        attempts: attempts of a job in all (transient failures only, each on the next replica).
        output_format: the outputs' format and extension (default: each input's own).
        progress: one updating line on stderr (only when it is a terminal).
        on_record: called with each record as its job ends (from the job's thread).
        **options: the job options of :meth:`Client.remesh`: the fields of the proto's
            JobOptions by their names (``optimize_iterations=5, adapt=True, ...``; listed in
            docs/OPTIONS.md and by ``remesh-client options --json``; the aliases ``optimize``,
            ``feature_angle``, ``evolve``, ``dt``), plus ``draco_bits``, ``time_limit``,
            ``tag``, ``timeout``, ``on_metrics``. Options not given are not sent.

    Raises ValueError (two inputs to one output, ...) and RemeshError INVALID_ARGUMENT (bad
    job options) before any job runs. KeyboardInterrupt stops the jobs in flight (they are
    recorded "failed", so a later batch does them again) and propagates.
    """
    return Batch(client, out_dir, jobs=jobs, attempts=attempts, output_format=output_format,
                 progress=progress, on_record=on_record, **options).run(paths)
