"""The remesh.v1.Remesher client: :class:`Client`, :class:`Result` and :class:`RemeshError`.

One job is one bidirectional ``Remesh`` stream (proto/remesh/v1/remesh.proto): a ``JobSpec``,
then the mesh bytes in chunks of at most 1 MiB, then half-close; the server answers
``Accepted``, one ``IterationMetrics`` per iteration, a ``ResultHeader``, the result bytes and a
``JobSummary``. Behaviour follows the C++ client (client/remesh_client.cc): a deadline per
attempt, ``authorization: Bearer <token>`` metadata, TLS with given root certificates, and
retries with exponential backoff (and the server's ``retry-after-ms`` trailing metadata) on
UNAVAILABLE and on RESOURCE_EXHAUSTED "queue full" rejections; size limits are not retried.
"""
from __future__ import annotations

import os
import random
import sys
import time
from typing import (TYPE_CHECKING, Any, Callable, Dict, Iterable, Iterator, List, Optional,
                    Sequence, Tuple, Union)

import grpc
import numpy as np
from google.protobuf.message import Message
from numpy.typing import ArrayLike, NDArray

from . import meshfile, options as job_options
from .errors import RemeshError, invalid as _invalid
from .remesh.v1 import remesh_pb2 as pb
from .remesh.v1 import remesh_pb2_grpc as pb_grpc

if TYPE_CHECKING:
    from . import batch

__all__ = ["Client", "Result", "RemeshError", "message_to_dict", "CHUNK_BYTES"]

#: Upload chunk size: the proto allows at most 1 MiB of mesh bytes per message.
CHUNK_BYTES = 1 << 20

_FORMATS: Dict[str, pb.MeshFormat] = {
    "obj": pb.MESH_FORMAT_OBJ, "drc": pb.MESH_FORMAT_DRACO, "draco": pb.MESH_FORMAT_DRACO,
    "ply": pb.MESH_FORMAT_PLY, "off": pb.MESH_FORMAT_OFF, "stl": pb.MESH_FORMAT_STL,
    "glb": pb.MESH_FORMAT_GLB,
    "msh": pb.MESH_FORMAT_GMSH, "gmsh": pb.MESH_FORMAT_GMSH, "vtu": pb.MESH_FORMAT_VTU,
}
_FORMAT_NAMES: Dict[int, str] = {
    pb.MESH_FORMAT_OBJ: "obj", pb.MESH_FORMAT_DRACO: "drc", pb.MESH_FORMAT_PLY: "ply",
    pb.MESH_FORMAT_OFF: "off", pb.MESH_FORMAT_STL: "stl", pb.MESH_FORMAT_GMSH: "msh",
    pb.MESH_FORMAT_VTU: "vtu", pb.MESH_FORMAT_GLB: "glb"}
_INPUT_FORMATS = ("obj", "drc", "draco", "ply", "off", "stl", "glb")
_HEALTH_STATUS = {0: "UNKNOWN", 1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}

#: A path argument.
PathLike = Union[str, "os.PathLike[str]"]
#: A metrics record: one IterationMetrics as a dict (see :func:`message_to_dict`).
Metrics = Dict[str, Any]
#: Decoded points and index arrays (None for output this client does not decode).
_Arrays = Tuple[Optional[NDArray[np.float64]], Optional[NDArray[np.int64]]]


def message_to_dict(msg: Message) -> Dict[str, Any]:
    """A protobuf message as a dict of plain Python values, keyed by the proto's field names.

    Like ``json_format.MessageToDict(msg, preserving_proto_field_name=True,
    including_default_value_fields=True)`` but with int64 fields as ``int`` (not JSON strings)
    and enums as their names; sub-messages and ``optional`` fields appear only when set (e.g.
    ``ref`` only with a reference surface, ``evolve`` only in the evolve stage).
    """
    out: Dict[str, Any] = {}
    for field in msg.DESCRIPTOR.fields:
        name = field.name
        value = getattr(msg, name)
        is_enum = field.type == field.TYPE_ENUM
        is_msg = field.type == field.TYPE_MESSAGE
        if field.label == field.LABEL_REPEATED:
            if is_msg:
                out[name] = [message_to_dict(v) for v in value]
            elif is_enum:
                out[name] = [field.enum_type.values_by_number[v].name for v in value]
            else:
                out[name] = list(value)
            continue
        if (is_msg or field.containing_oneof is not None) and not msg.HasField(name):
            continue
        if is_msg:
            out[name] = message_to_dict(value)
        elif is_enum:
            ev = field.enum_type.values_by_number.get(value)
            out[name] = ev.name if ev else value
        else:
            out[name] = value
    return out


class Result:
    """What a job returned.

    Attributes:
        vertices: float64 ``(n, 3)`` array of the result mesh (decoded on first access; None
            for output that this client cannot decode: Draco, STL and GLB).
        faces: int64 ``(m, 3)`` triangles, 0-based (same conditions).
        metrics: list of dicts, one per iteration as streamed, stage ``'input'`` first, keyed
            by the proto's IterationMetrics field names (see :func:`message_to_dict`).
        summary: dict of the JobSummary (``status``, ``metrics`` of the final mesh,
            ``timings``, ``warnings``, ``total_seconds``, ``queue_seconds``).
        warnings: list of str, the job's non-fatal warnings (repair actions, ...).
        data: the raw result bytes (a ``bytearray``), in ``format``.
        format: the result encoding: 'ply', 'obj', 'off', 'stl', 'drc', 'glb', 'msh' or 'vtu'.
        report: the job's self-contained HTML report (str) when asked for with
            ``report=True``, else None; :meth:`write_report` saves it.
        num_vertices, num_faces: the counts from the server's ResultHeader.
        colors: float64 ``(n, 4)`` RGBA in [0, 1] of each result vertex (alpha 1 where the
            output has none), or None when the output carries no colours (no colours in,
            ``attributes="drop"``, a format without them). ``colors_8bit`` tells whether they
            were written as 8-bit channels (the server does so for 8-bit input colours; then
            ``colors * 255`` are integers).
        uv: float64 ``(n, 2)`` per-vertex texture coordinates, or None (also when the output
            has per-corner UVs: see ``corner_uv``).
        normals: float64 ``(n, 3)`` per-vertex normals, or None.
        corner_uv: float64 ``(m, 3, 2)`` texture coordinates of each face corner when the
            output has UV seams (OBJ output of an input with corner UVs), else None.
        nodes, elements: refined output ('msh' / 'vtu') only: float64 ``(k, 3)`` nodes and
            int64 ``(m, 6)`` or ``(m, 10)`` elements (0-based, in the file's node order:
            Gmsh's or VTK's; corners first). For refined output ``vertices``/``faces`` are the
            corner nodes and the triangles of their corners.
        job_id, queue_position, attempts: from the server's Accepted event; attempts counts
            retries.

    PLY from the server carries float32 coordinates (its writer's choice); ask for
    ``output_format='obj'`` when the result needs full double precision.
    """

    def __init__(self, *, data: bytearray, fmt: str, header: pb.ResultHeader,
                 metrics: List[Metrics], summary: Dict[str, Any], job_id: str,
                 queue_position: int, attempts: int, report: Optional[str] = None) -> None:
        self.data = data
        self.report = report
        self.format = fmt
        self.num_vertices = int(header.vertices)
        self.num_faces = int(header.faces)
        self.metrics = metrics
        self.summary = summary
        self.warnings = list(summary.get("warnings", []))
        self.job_id = job_id
        self.queue_position = queue_position
        self.attempts = attempts
        self._mesh: Optional[_Arrays] = None
        self._data: Optional[meshfile.MeshData] = None
        self._refined: Optional[_Arrays] = None

    def _decode(self) -> _Arrays:
        if self._mesh is None:
            if self.format in ("msh", "vtu"):
                nodes, elements = self._decode_refined()
                assert nodes is not None and elements is not None
                corners = elements[:, :3]
                n = self.num_vertices
                if corners.size and corners.max() < n <= len(nodes):
                    self._mesh = (nodes[:n], np.ascontiguousarray(corners))
                else:
                    used, faces = np.unique(corners, return_inverse=True)
                    self._mesh = (nodes[used], faces.reshape(-1, 3).astype(np.int64))
            elif self.format in ("ply", "obj", "off"):
                d = self._decode_data()
                assert d is not None
                self._mesh = (d.vertices, d.faces)
            else:
                self._mesh = (None, None)
        return self._mesh

    def _decode_data(self) -> Optional[meshfile.MeshData]:
        """The decoded PLY / OBJ / OFF output with its attributes; None for other formats."""
        if self._data is None and self.format in ("ply", "obj", "off"):
            try:
                self._data = meshfile.decode_mesh_data(self.data, self.format)
            except ValueError as e:
                raise RemeshError(grpc.StatusCode.DATA_LOSS,
                                  f"result {self.format}: {e}") from None
        return self._data

    def _decode_refined(self) -> _Arrays:
        if self._refined is None:
            if self.format not in ("msh", "vtu"):
                self._refined = (None, None)
            else:
                dec = meshfile.decode_msh if self.format == "msh" else meshfile.decode_vtu
                try:
                    self._refined = dec(self.data)
                except ValueError as e:
                    raise RemeshError(grpc.StatusCode.DATA_LOSS,
                                      f"result {self.format}: {e}") from None
        return self._refined

    @property
    def vertices(self) -> Optional[NDArray[np.float64]]:
        return self._decode()[0]

    @property
    def faces(self) -> Optional[NDArray[np.int64]]:
        return self._decode()[1]

    @property
    def colors(self) -> Optional[NDArray[np.float64]]:
        d = self._decode_data()
        return None if d is None else d.colors

    @property
    def colors_8bit(self) -> bool:
        d = self._decode_data()
        return d is not None and d.colors is not None and d.colors_8bit

    @property
    def uv(self) -> Optional[NDArray[np.float64]]:
        d = self._decode_data()
        return None if d is None else d.uv

    @property
    def normals(self) -> Optional[NDArray[np.float64]]:
        d = self._decode_data()
        return None if d is None else d.normals

    @property
    def corner_uv(self) -> Optional[NDArray[np.float64]]:
        d = self._decode_data()
        return None if d is None else d.corner_uv

    @property
    def nodes(self) -> Optional[NDArray[np.float64]]:
        return self._decode_refined()[0]

    @property
    def elements(self) -> Optional[NDArray[np.int64]]:
        return self._decode_refined()[1]

    def write(self, path: PathLike) -> None:
        """Writes the raw result bytes to ``path``."""
        with open(path, "wb") as f:
            f.write(self.data)

    def write_report(self, path: PathLike) -> None:
        """Writes the HTML report (the job must have asked for it: ``report=True``)."""
        if self.report is None:
            raise ValueError("no report: submit the job with report=True")
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.report)

    def __repr__(self) -> str:
        return (f"Result(format={self.format!r}, vertices={self.num_vertices}, "
                f"faces={self.num_faces}, iterations={len(self.metrics)}, "
                f"status={self.summary.get('status')!r})")


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def _health_request(service: str) -> bytes:
    # grpc.health.v1.HealthCheckRequest{string service = 1}, encoded by hand so that the
    # package registers no second copy of health.proto in protobuf's default pool (it may
    # clash with grpcio-health-checking's).
    s = service.encode("utf-8")
    return b"\x0a" + _varint(len(s)) + s if s else b""


def _read_varint(data: bytes, i: int) -> Tuple[int, int]:
    """The varint at data[i:]: (value, index after it)."""
    val, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        val |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return val, i


def _health_response(data: bytes) -> int:
    # grpc.health.v1.HealthCheckResponse{ServingStatus status = 1}: the varint of field 1.
    i, status = 0, 0
    while i < len(data):
        key, i = _read_varint(data, i)
        wire = key & 7
        if wire == 0:
            val, i = _read_varint(data, i)
            if key >> 3 == 1:
                status = val
        elif wire == 2:
            ln, i = _read_varint(data, i)
            i += ln
        elif wire == 5:
            i += 4
        elif wire == 1:
            i += 8
        else:
            break
    return status


def _input_format(path: PathLike) -> str:
    """The input format of a mesh file from its extension; RemeshError when unknown."""
    fmt = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
    if fmt not in _INPUT_FORMATS:
        raise _invalid(f"{path}: unknown mesh file extension (expected .obj .drc .ply "
                       ".off .stl .glb)")
    return fmt


def _read_pem(value: Union[bytes, str, PathLike]) -> bytes:
    if isinstance(value, bytes):
        return value
    if isinstance(value, str) and value.lstrip().startswith("-----BEGIN"):
        return value.encode("ascii")
    with open(os.fspath(value), "rb") as f:
        return f.read()


class _ProgressBar:
    """tqdm bar when tqdm is importable, else one line per iteration on stderr."""

    def __init__(self, total: Optional[int]) -> None:
        self._bar: Any
        try:
            from tqdm import tqdm  # optional
        except ImportError:
            self._bar = None
        else:
            self._bar = tqdm(total=total, unit="it", desc="remesh", dynamic_ncols=True)

    def __call__(self, m: Metrics) -> None:
        text = (f"{m['stage']} {m['iteration']}  V {m['vertices']}  "
                f"min {m['min_angle_deg']:.2f} deg  max {m['max_angle_deg']:.2f} deg")
        if self._bar is None:
            print("[remesh] " + text, file=sys.stderr, flush=True)
        else:
            self._bar.set_postfix_str(text, refresh=False)
            self._bar.update(1)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _chunks(buffers: Sequence[Union[bytes, NDArray[np.uint8]]],
            chunk_bytes: int) -> Iterator[bytes]:
    """Yields the concatenation of ``buffers`` (bytes or uint8 arrays) as bytes of at most
    ``chunk_bytes``; each chunk is copied out of its buffer only when it is sent."""
    pending: List[memoryview] = []
    size = 0
    for buf in buffers:
        mv = buf.data.cast("B") if isinstance(buf, np.ndarray) else memoryview(buf)
        off = 0
        while off < len(mv):
            take = min(chunk_bytes - size, len(mv) - off)
            pending.append(mv[off:off + take])
            size += take
            off += take
            if size == chunk_bytes:
                yield b"".join(pending)
                pending, size = [], 0
    if size:
        yield b"".join(pending)


def _file_chunks(path: PathLike, chunk_bytes: int) -> Iterator[bytes]:
    with open(path, "rb") as f:
        while True:
            b = f.read(chunk_bytes)
            if not b:
                return
            yield b


class Client:
    """A connection to a remesh-server (one gRPC channel; thread-safe, reusable).

    Args:
        address: ``HOST:PORT`` of the server (any gRPC target, e.g. ``dns:///name:50051``).
        token: bearer token, sent as ``authorization: Bearer <token>`` on every call.
        tls_root_cert: use TLS: PEM bytes or text of the root certificate(s), a path to a PEM
            file, or True for the system's roots. None (default): plaintext.
        timeout: deadline of each call (each attempt of a job), seconds; None = none. When it
            passes the call is cancelled and the server stops the job (DEADLINE_EXCEEDED).
        retries: extra attempts of a job on UNAVAILABLE or a full queue (default 3).
        tls_target_name: TLS server-name override (test certificates only).
        channel_options: extra gRPC channel arguments, ``(name, value)`` pairs (e.g.
            ``[("grpc.lb_policy_name", "round_robin")]``).

    ``address`` may also be a comma list of replicas, ``HOST1:PORT1,HOST2:PORT2``:
    :meth:`remesh_many` spreads its jobs over them (``replicas``); the other calls use the
    first one.

    Use as a context manager (``with Client(addr) as c: ...``) or call :meth:`close`.
    """

    def __init__(self, address: str, *, token: Optional[str] = None,
                 tls_root_cert: Union[None, bool, bytes, str, PathLike] = None,
                 timeout: Optional[float] = None, retries: int = 3,
                 tls_target_name: Optional[str] = None,
                 channel_options: Optional[Iterable[Tuple[str, Any]]] = None) -> None:
        self.address = address
        self.replicas = [a.strip() for a in str(address).split(",") if a.strip()]
        if not self.replicas:
            raise ValueError(f"address: {address!r} names no server")
        # What remesh_many needs to open one Client per replica with the same settings.
        self._settings: Dict[str, Any] = dict(token=token, tls_root_cert=tls_root_cert, timeout=timeout,
                              tls_target_name=tls_target_name,
                              channel_options=[tuple(o) for o in channel_options or ()])
        self.timeout: Optional[float] = timeout
        self.retries = int(retries)
        self.backoff_s = 0.2
        self.max_backoff_s = 5.0
        self._metadata = (("authorization", "Bearer " + token),) if token else None
        options: List[Tuple[str, Any]] = [("grpc.max_receive_message_length", 8 << 20),
                                          ("grpc.max_send_message_length", 8 << 20),
                                          ("grpc.keepalive_time_ms", 30000),
                                          ("grpc.keepalive_timeout_ms", 20000)]
        options += self._settings["channel_options"]
        self._channel: grpc.Channel
        target = self.replicas[0]
        if tls_root_cert is not None and tls_root_cert is not False:
            pem = None if tls_root_cert is True else _read_pem(tls_root_cert)
            creds = grpc.ssl_channel_credentials(root_certificates=pem)
            if tls_target_name:
                options.append(("grpc.ssl_target_name_override", tls_target_name))
            self._channel = grpc.secure_channel(target, creds, options=options)
        else:
            self._channel = grpc.insecure_channel(target, options=options)
        self._stub = pb_grpc.RemesherStub(self._channel)
        self._health = self._channel.unary_unary(
            "/grpc.health.v1.Health/Check", request_serializer=_health_request,
            response_deserializer=_health_response)

    # -- lifetime --

    def close(self) -> None:
        """Closes the channel (calls in flight are cancelled)."""
        self._channel.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- unary calls --

    def info(self) -> Dict[str, Any]:
        """GetServerInfo as a dict: ``version``, ``input_formats``, ``output_formats``,
        ``limits`` (``max_mesh_bytes``, ``max_vertices``, ``max_iterations``,
        ``job_time_limit_s``, ``max_message_bytes``, ``max_streams``), ``workers``,
        ``queue_capacity``, ``queue_depth``, ``running_jobs``, ``stages``, ``auth_required``,
        ``tls``. Raises RemeshError."""
        try:
            r = self._stub.GetServerInfo(pb.GetServerInfoRequest(), timeout=self.timeout,
                                         metadata=self._metadata)
        except grpc.RpcError as e:
            raise RemeshError.from_rpc(e) from None
        return message_to_dict(r)

    def health(self, service: str = "remesh.v1.Remesher") -> str:
        """grpc.health.v1 Check of ``service`` ('' = the whole server): 'SERVING',
        'NOT_SERVING', 'SERVICE_UNKNOWN' or 'UNKNOWN'. Raises RemeshError when the call fails
        (e.g. UNAVAILABLE: nothing listens)."""
        try:
            status: int = self._health(service, timeout=self.timeout or 10, metadata=self._metadata)
        except grpc.RpcError as e:
            if e.code() == grpc.StatusCode.NOT_FOUND:
                return "SERVICE_UNKNOWN"
            raise RemeshError.from_rpc(e) from None
        return _HEALTH_STATUS.get(status, str(status))

    # -- jobs --

    def remesh(self, vertices: Any, faces: Optional[ArrayLike] = None, *,
               colors: Optional[ArrayLike] = None, uv: Optional[ArrayLike] = None,
               normals: Optional[ArrayLike] = None, draco_bits: int = 0, glb_plain: bool = False, report: bool = False,
               time_limit: float = 0, on_metrics: Optional[Callable[[Metrics], None]] = None,
               progress: bool = False, output_format: Optional[str] = None,
               timeout: Optional[float] = None, tag: str = "remesh_client",
               **options: Any) -> Result:
        """Remeshes a triangle mesh given as numpy arrays; returns a :class:`Result`.

        Args:
            vertices: ``(n, 3)`` float array, or one object with ``.vertices`` and ``.faces``
                (e.g. a ``trimesh.Trimesh``) when ``faces`` is not given.
            faces: ``(m, 3)`` int array of 0-based triangle corners.
            colors: per-vertex colours, ``(n, 3)`` or ``(n, 4)``: uint8 (sent as 8-bit
                channels; the result's colours are then 8-bit too) or floats in [0, 1].
            uv: ``(n, 2)`` per-vertex texture coordinates.
            normals: ``(n, 3)`` per-vertex normals.
                The server carries the given attributes to the output vertices (job option
                ``attributes``: "keep", the default, or "drop"); the result's ``colors``,
                ``uv`` and ``normals`` hold them. With a ``trimesh.Trimesh`` and none of the
                three given, its vertex colours (or texture UVs) are sent.
            **options: the job options: the fields of the proto's ``JobOptions``
                (proto/remesh/v1/remesh.proto) by their names, e.g. ``optimize_iterations=10,
                adapt=True, target_edge_rel=0.8, projection="walton", repair=False,
                feature_edges=[(0, 1)]``. They, their types, ranges and defaults are listed in
                docs/OPTIONS.md (also ``remesh-client options --json``); how each proto type
                is given in Python is in :mod:`remesh_client.options`. An option not given
                (or None) is not sent: the server's default applies. The earlier names are
                aliases: ``optimize`` (optimize_iterations), ``feature_angle``
                (feature_angle_deg), ``evolve`` (evolve_time), ``dt`` (evolve_dt). Values are
                checked for their type here, for their range by the server (its
                INVALID_ARGUMENT names the option).
            draco_bits: Draco (drc, glb) output quantization bits (0 = lossless).
            glb_plain: GLB output without Draco compression.
            report: also return the job's self-contained HTML report (``Result.report``:
                plots per iteration, angle histograms, a 3D before/after viewer).
            time_limit: job time limit on the server, seconds (0 = the server's).
            on_metrics: called with each iteration's metrics dict as it arrives; an exception
                it raises cancels the job and propagates.
            progress: show a tqdm progress bar (when tqdm is installed; else lines on stderr).
            output_format: 'ply' (default; 'msh' with refine), 'obj', 'off', 'stl', 'drc',
                'glb', 'msh' or 'vtu'.
            timeout: this call's deadline, seconds (default: the client's).
            tag: free text for the server's log line.

        The mesh is uploaded as binary little-endian PLY (double coordinates and attributes)
        in 1 MiB chunks. Raises RemeshError (an unknown option, a value of the wrong type, a
        bad mesh or attribute array: INVALID_ARGUMENT before anything is sent). KeyboardInterrupt during the call cancels
        the job on the server and propagates.
        """
        try:
            buffers = meshfile.encode_ply(vertices, faces, colors=colors, uv=uv,
                                          normals=normals)
        except ValueError as e:
            raise _invalid(str(e)) from None
        spec = self._spec(
            input_format="ply", output_format=output_format, total=sum(len(b) for b in buffers),
            draco_bits=draco_bits, glb_plain=glb_plain, report=report, time_limit=time_limit,
            tag=tag, **options)
        return self._run(spec, lambda: _chunks(buffers, CHUNK_BYTES), on_metrics=on_metrics,
                         progress=progress, timeout=timeout)

    def remesh_file(self, in_path: PathLike, out_path: PathLike, **options: Any) -> Result:
        """Remeshes the mesh file ``in_path`` into ``out_path``; returns a :class:`Result`.

        The file's bytes are streamed as they are (no decoding here); the input format comes
        from the extension (.obj .drc .ply .off .stl .glb), the output format from
        ``out_path``'s (also .msh .vtu with ``refine``). ``out_path`` is written only when the
        job succeeded. Takes the keywords of :meth:`remesh` (not ``output_format``): the job
        options are the fields of the proto's ``JobOptions`` by their names (listed in
        docs/OPTIONS.md and by ``remesh-client options --json``; aliases ``optimize``,
        ``feature_angle``, ``evolve``, ``dt``); ``report`` may also be a path, where the
        HTML report is written.
        """
        _input_format(in_path)
        out_fmt = os.path.splitext(os.fspath(out_path))[1].lower().lstrip(".")
        if out_fmt not in _FORMATS:
            raise _invalid(f"{out_path}: unknown output extension (expected .obj .drc .ply "
                           ".off .stl .glb .msh .vtu)")
        if "output_format" in options:
            raise TypeError("remesh_file: the output format comes from out_path's extension")
        report_path = options.get("report")
        if isinstance(report_path, (str, os.PathLike)):
            options["report"] = True
        else:
            report_path = None
        result = self._file_job(in_path, out_fmt, options)
        result.write(out_path)
        if report_path is not None:
            result.write_report(report_path)
        return result

    def remesh_many(self, paths: "batch.Paths", out_dir: "batch.PathLike", *, jobs: int = 4,
                    attempts: int = 4, output_format: Optional[str] = None,
                    progress: bool = False,
                    on_record: Optional[Callable[[Dict[str, Any]], None]] = None,
                    **options: Any) -> List[Dict[str, Any]]:
        """Remeshes many mesh files, ``jobs`` at a time, over this client's server(s); returns
        one record (dict) per input. See :func:`remesh_client.batch.remesh_many`: the outputs,
        the retries on other replicas, ``out_dir/manifest.jsonl`` and resuming from it.
        ``options`` are the job options of :meth:`remesh`: the fields of the proto's
        ``JobOptions`` by their names (listed in docs/OPTIONS.md and by ``remesh-client
        options --json``; aliases ``optimize``, ``feature_angle``, ``evolve``, ``dt``); only
        those given are sent."""
        from . import batch
        return batch.remesh_many(self, paths, out_dir, jobs=jobs, attempts=attempts,
                                 output_format=output_format, progress=progress,
                                 on_record=on_record, **options)

    # -- internals --

    def _file_job(self, in_path: PathLike, out_fmt: str, options: Dict[str, Any]) -> Result:
        """One job on the file ``in_path`` with output format ``out_fmt``: the Result (the
        caller writes it). ``options`` are remesh()'s keywords (also on_metrics, progress,
        timeout; not output_format)."""
        options = dict(options)
        in_fmt = _input_format(in_path)
        try:
            total = os.path.getsize(in_path)
        except OSError as e:
            raise _invalid(f"{in_path}: cannot open for reading: {e.strerror}") from None
        on_metrics = options.pop("on_metrics", None)
        progress = options.pop("progress", False)
        timeout = options.pop("timeout", None)
        options.setdefault("tag", os.path.basename(os.fspath(in_path)))
        spec = self._spec(input_format=in_fmt, output_format=out_fmt, total=total, **options)
        return self._run(spec, lambda: _file_chunks(in_path, CHUNK_BYTES),
                         on_metrics=on_metrics, progress=progress, timeout=timeout)

    @staticmethod
    def _spec(*, input_format: str, output_format: Optional[str], total: int,
              draco_bits: int = 0, glb_plain: bool = False, report: bool = False,
              time_limit: float = 0, tag: str = "", **options: Any) -> pb.JobSpec:
        """The JobSpec: ``options`` are job options (:mod:`remesh_client.options`), only
        those given are set. Unknown names and wrong types raise RemeshError
        (INVALID_ARGUMENT) here."""
        def pick(value: str, what: str) -> pb.MeshFormat:
            key = value.lower() if isinstance(value, str) else value
            if key not in _FORMATS:
                raise _invalid(f"{what}: {value!r} is not one of {'|'.join(_FORMATS)}")
            return _FORMATS[key]

        o = job_options.job_options(options)
        if output_format is None:
            output_format = "msh" if o.refine != pb.REFINE_ORDER_NONE else "ply"
        if total <= 0:
            raise _invalid("mesh: the upload is empty")
        try:
            return pb.JobSpec(
                options=o, input_format=pick(input_format, "input_format"),
                output_format=pick(output_format, "output_format"),
                draco_quantization_bits=int(draco_bits), time_limit_s=float(time_limit),
                total_bytes=int(total), client_tag=str(tag or ""),
                glb_uncompressed=bool(glb_plain), report=bool(report))
        except (TypeError, ValueError) as e:
            raise _invalid(f"job options: {e}") from None

    def _run(self, spec: pb.JobSpec, make_chunks: Callable[[], Iterable[bytes]], *,
             on_metrics: Optional[Callable[[Metrics], None]], progress: bool,
             timeout: Optional[float]) -> Result:
        bar = None
        if progress:
            o = spec.options
            simple = not (o.adapt or o.tolerance > 0 or o.tolerance_rel > 0 or o.evolve_time > 0
                          or o.untangle)
            bar = _ProgressBar(1 + o.optimize_iterations if simple else None)
        backoff = self.backoff_s
        try:
            for attempt in range(1, self.retries + 2):
                try:
                    return self._attempt(spec, make_chunks, on_metrics, bar,
                                         self.timeout if timeout is None else timeout, attempt)
                except RemeshError as e:
                    retryable = (e.code == grpc.StatusCode.UNAVAILABLE or
                                 (e.code == grpc.StatusCode.RESOURCE_EXHAUSTED and
                                  e.retry_after_ms > 0))
                    if attempt > self.retries or not retryable:
                        raise
                    jitter = random.uniform(0, backoff / 2)
                    time.sleep(max(e.retry_after_ms / 1000.0,
                                   min(backoff, self.max_backoff_s) + jitter))
                    backoff = min(backoff * 2, self.max_backoff_s)
        finally:
            if bar is not None:
                bar.close()
        raise AssertionError("unreachable")

    def _attempt(self, spec: pb.JobSpec, make_chunks: Callable[[], Iterable[bytes]],
                 on_metrics: Optional[Callable[[Metrics], None]], bar: Optional[_ProgressBar],
                 timeout: Optional[float], attempt: int) -> Result:
        def requests() -> Iterator[pb.RemeshRequest]:
            yield pb.RemeshRequest(spec=spec)
            for chunk in make_chunks():
                yield pb.RemeshRequest(mesh_chunk=chunk)

        call = self._stub.Remesh(requests(), timeout=timeout, metadata=self._metadata)
        metrics: List[Metrics] = []
        result: Optional[bytearray] = None
        header: Optional[pb.ResultHeader] = None
        summary: Optional[Dict[str, Any]] = None
        report = bytearray()
        job_id, position, received = "", 0, 0
        try:
            for ev in call:
                kind = ev.WhichOneof("event")
                if kind == "metrics":
                    m = message_to_dict(ev.metrics)
                    metrics.append(m)
                    if bar is not None:
                        bar(m)
                    if on_metrics is not None:
                        on_metrics(m)
                elif kind == "result_chunk":
                    chunk = ev.result_chunk
                    if result is None or received + len(chunk) > len(result):
                        raise RemeshError(grpc.StatusCode.DATA_LOSS,
                                          "result bytes beyond the ResultHeader's total_bytes")
                    result[received:received + len(chunk)] = chunk
                    received += len(chunk)
                elif kind == "report_chunk":
                    report += ev.report_chunk
                elif kind == "accepted":
                    job_id, position = ev.accepted.job_id, ev.accepted.queue_position
                elif kind == "result_header":
                    header = h = ev.result_header
                    result = bytearray(h.total_bytes)  # filled in place: no second copy
                elif kind == "summary":
                    summary = message_to_dict(ev.summary)
        except grpc.RpcError as e:
            raise RemeshError.from_rpc(e) from None
        except BaseException:  # KeyboardInterrupt, an on_metrics error, DATA_LOSS: stop the job
            call.cancel()
            raise
        if header is None or summary is None or received != header.total_bytes:
            raise RemeshError(grpc.StatusCode.DATA_LOSS,
                              f"incomplete result: {received} of "
                              f"{header.total_bytes if header else '?'} bytes, summary "
                              f"{'received' if summary else 'missing'}")
        assert result is not None  # made with the header
        return Result(data=result, fmt=_FORMAT_NAMES.get(header.format, "ply"), header=header,
                      metrics=metrics, summary=summary, job_id=job_id, queue_position=position,
                      attempts=attempt,
                      report=report.decode("utf-8") if spec.report else None)
