"""Many mesh files as one batch: :func:`remesh_many` (also ``Client.remesh_many``).

Every input file is one job; ``jobs`` of them are in flight at once. The server target is one
address, a DNS name that resolves to several replicas (balanced per call with gRPC's
``round_robin``), or a comma list ``HOST1:PORT1,HOST2:PORT2`` (one channel per replica; attempt
k of a job goes to the replica after the one of attempt k-1).

A job is tried again, on another replica, only when its failure is transient: UNAVAILABLE,
ABORTED, UNKNOWN, CANCELLED (not cancelled by the batch itself) and RESOURCE_EXHAUSTED with the
server's ``retry-after-ms`` trailer (its queue is full). At most ``attempts`` attempts in all,
100 ms apart, doubling, at most 2 s. The server's refusals of an input (INVALID_ARGUMENT,
FAILED_PRECONDITION, OUT_OF_RANGE, RESOURCE_EXHAUSTED without retry-after: a size or memory
limit, DEADLINE_EXCEEDED, INTERNAL, UNIMPLEMENTED, PERMISSION_DENIED, UNAUTHENTICATED) are final.

Outputs are written atomically (``OUT.tmp.<pid>.<n>``, then renamed). Each job that ends
appends one JSON line to ``OUT_DIR/manifest.jsonl`` (flushed and fsync'd); the latest line of
an input wins::

    {"input": "/abs/in/a.obj", "output": "/abs/out/a.obj", "status": "ok", "code": "OK",
     "message": "", "attempts": 1, "replica": "10.0.0.7:50051", "seconds": 0.8,
     "summary": {...the final mesh's metrics...}}

``status`` is "ok", "refused" (the server refused the input: a final code) or "failed"
(transient failures until the attempts ran out, or a local error: the input unreadable or of
an unknown extension, the output not writable). ``replica`` is the target of the last attempt
(one replica of a comma list, or the one target). A later batch into the same ``OUT_DIR``
resumes: an input whose latest record is "ok" (and whose output file exists) or "refused" is
not submitted again; every other input is.
"""
from __future__ import annotations

import concurrent.futures as cf
import itertools
import json
import os
import sys
import threading
import time
from dataclasses import dataclass
from typing import IO, Any, Callable, Dict, Iterable, List, Optional, Union

import grpc

from .client import _FORMATS, _INPUT_FORMATS, Client, RemeshError, _input_format

__all__ = ["remesh_many", "Batch", "plan", "read_manifest", "MANIFEST", "Job", "Record"]

#: The manifest's file name in the output directory.
MANIFEST = "manifest.jsonl"
#: Backoff before the next attempt of a job: first wait, cap (seconds).
BACKOFF_S = 0.1
MAX_BACKOFF_S = 2.0

_C = grpc.StatusCode
#: Failures worth another attempt on another replica (RESOURCE_EXHAUSTED: see classify()).
TRANSIENT = frozenset({_C.UNAVAILABLE, _C.ABORTED, _C.UNKNOWN, _C.CANCELLED})
#: The server's final refusals of an input.
REFUSED = frozenset({_C.INVALID_ARGUMENT, _C.FAILED_PRECONDITION, _C.OUT_OF_RANGE,
                     _C.RESOURCE_EXHAUSTED, _C.DEADLINE_EXCEEDED, _C.INTERNAL,
                     _C.UNIMPLEMENTED, _C.PERMISSION_DENIED, _C.UNAUTHENTICATED})

Record = Dict[str, Any]
PathLike = Union[str, "os.PathLike[str]"]


def classify(err: RemeshError) -> str:
    """'retry', 'refused' or 'failed' (final, not the input's fault) for a job's error."""
    if err.code == _C.RESOURCE_EXHAUSTED:
        return "retry" if err.retry_after_ms > 0 else "refused"
    if err.code in TRANSIENT:
        return "retry"
    if err.code in REFUSED:
        return "refused"
    return "failed"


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


def plan(paths: Union[PathLike, Iterable[PathLike]], out_dir: PathLike,
         output_format: Optional[str] = None) -> List[Job]:
    """The jobs of a batch: one per input file, with its output path.

    ``paths`` is a list of mesh files (each output is ``out_dir/<basename>``) or a directory
    (its mesh files, recursively, by extension; each output keeps the subdirectory relative
    to it; ``out_dir`` inside it is left out). The output's extension is ``output_format``, by
    default the input's own. Raises ValueError when two inputs map to one output, when the
    directory holds no mesh file, or for an unknown output format.
    """
    output_format = _output_format(output_format)
    out_root = os.path.abspath(os.fspath(out_dir))
    pairs: List[tuple] = []
    if isinstance(paths, (str, os.PathLike)):
        top = os.path.abspath(os.fspath(paths))
        if not os.path.isdir(top):
            raise ValueError(f"{top}: not a directory (give a directory or a list of mesh "
                             "files)")
        skip = os.path.realpath(out_root)
        for d, dirs, files in os.walk(top):
            dirs[:] = sorted(x for x in dirs
                             if os.path.realpath(os.path.join(d, x)) != skip)
            for f in sorted(files):
                if os.path.splitext(f)[1].lower().lstrip(".") not in _INPUT_FORMATS:
                    continue
                src = os.path.join(d, f)
                rel = os.path.relpath(src, top)
                pairs.append((src, os.path.join(out_root, _output_name(rel, output_format))))
        if not pairs:
            raise ValueError(f"{top}: no mesh files (.obj .drc .ply .off .stl .glb) in it")
    else:
        for p in paths:
            src = os.path.abspath(os.fspath(p))
            pairs.append((src, os.path.join(out_root, _output_name(os.path.basename(src),
                                                                   output_format))))
    seen: Dict[str, str] = {}
    for src, out in pairs:
        if out in seen:
            raise ValueError(f"{seen[out]} and {src} both map to the output {out}")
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
    are :meth:`Client.remesh`'s job keywords (not ``output_format``, ``progress``, ``report``).
    ``on_record`` is called with each record as its job ends (from the job's thread).
    """

    def __init__(self, client: Client, out_dir: PathLike, *, jobs: int = 4, attempts: int = 4,
                 output_format: Optional[str] = None, progress: bool = False,
                 on_record: Optional[Callable[[Record], None]] = None,
                 **options: Any) -> None:
        if int(jobs) < 1:
            raise ValueError(f"jobs: {jobs} must be at least 1")
        if int(attempts) < 1:
            raise ValueError(f"attempts: {attempts} must be at least 1")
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
                    "seconds": round(time.monotonic() - t0, 6), "summary": summary or {}}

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
        backoff = BACKOFF_S
        attempt, replica = 0, targets[job.index % n]
        while True:
            attempt += 1
            k = (job.index + attempt - 1) % n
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
                kind = classify(e)
                if kind == "retry" and attempt < self.attempts:
                    wait = backoff
                    if n == 1 and e.retry_after_ms > 0:  # the same server: as it asks
                        wait = max(wait, e.retry_after_ms / 1000.0)
                    backoff = min(backoff * 2, MAX_BACKOFF_S)
                    if self._stop.wait(wait):
                        return record("failed", _C.CANCELLED.name, "the batch was stopped",
                                      attempt, replica)
                    continue
                status = "refused" if kind == "refused" else "failed"
                return record(status, e.code.name, e.message, attempt, replica)
            try:
                self._write(job.output, bytes(result.data))
            except OSError as e:
                return record("failed", _C.UNKNOWN.name,
                              f"{job.output}: cannot write: {e.strerror}", attempt, replica)
            return record("ok", "OK", "", attempt, replica,
                          result.summary.get("metrics", {}))

    # -- the batch --

    def run(self, paths: Union[PathLike, Iterable[PathLike]]) -> List[Record]:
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
            if rec is not None and (rec.get("status") == "refused" or (
                    rec.get("status") == "ok" and rec.get("output") == job.output
                    and os.path.isfile(job.output))):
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


def remesh_many(client: Client, paths: Union[PathLike, Iterable[PathLike]], out_dir: PathLike,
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
        **options: the job options of :meth:`Client.remesh` (optimize, adapt, ...).

    Raises ValueError (two inputs to one output, ...) and RemeshError INVALID_ARGUMENT (bad
    job options) before any job runs. KeyboardInterrupt stops the jobs in flight (they are
    recorded "failed", so a later batch does them again) and propagates.
    """
    return Batch(client, out_dir, jobs=jobs, attempts=attempts, output_format=output_format,
                 progress=progress, on_record=on_record, **options).run(paths)
