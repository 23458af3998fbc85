#!/usr/bin/env python3
"""An independent client of remesh.v1.Remesher, written only from proto/remesh/v1/remesh.proto.

It shares no code with the C++ client: the message classes are generated here from the proto
(python3 -m grpc_tools.protoc, into a temporary folder) and the RPCs are called by their full
method names. It sends one job (an icosphere of 162 vertices as OBJ, one optimize iteration)
in several chunks, checks the event order (Accepted, metrics, result header, result chunks,
summary), decodes the result as OBJ and checks its counts; then a broken OBJ must come back as
INVALID_ARGUMENT naming the line, and GetServerInfo must answer.

Usage: python_client.py HOST:PORT [--proto FILE] [--timeout S]
Exit status: 0 all checks passed, 1 a check failed, 77 the grpc / grpc_tools modules are missing.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

try:
    import grpc
    import grpc_tools  # noqa: F401  (only its protoc is used)
except ImportError as e:
    print(f"python_client: skip: {e} (install python3-grpcio python3-grpc-tools)", file=sys.stderr)
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_PROTO = os.path.join(HERE, "..", "..", "proto", "remesh", "v1", "remesh.proto")
SERVICE = "/remesh.v1.Remesher/"


class CheckFailed(Exception):
    pass


def check(cond, what):
    if not cond:
        raise CheckFailed(what)


def compile_proto(proto, out_dir):
    """Generates remesh/v1/remesh_pb2.py under out_dir with grpc_tools' protoc.

    Only message classes are generated (--python_out): the stubs of grpc_tools' plugin follow
    its own version, while channel.stream_stream / unary_unary are stable across grpcio
    releases. Debian's python3-grpc-tools 1.14 bundles protoc 3.5, which predates proto3
    `optional` (protoc 3.15); for it a copy with the labels removed is compiled. Dropping the
    label changes presence tracking in the generated class only, not the wire format.
    """
    src_root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(proto))))
    rel = os.path.relpath(os.path.abspath(proto), src_root)

    def protoc(root):
        return subprocess.run(
            [sys.executable, "-m", "grpc_tools.protoc", "-I" + root, "--python_out=" + out_dir, rel],
            cwd=root, capture_output=True, text=True)

    r = protoc(src_root)
    if r.returncode != 0 and "optional" in r.stderr:
        copy_root = os.path.join(out_dir, "proto-src")
        copy = os.path.join(copy_root, rel)
        os.makedirs(os.path.dirname(copy), exist_ok=True)
        with open(proto, encoding="utf-8") as f:
            text = f.read()
        with open(copy, "w", encoding="utf-8") as f:
            f.write(re.sub(r"^(\s*)optional\s+", r"\1", text, flags=re.M))
        print("python_client: grpc_tools' protoc predates proto3 optional; compiling a copy "
              "without the labels", file=sys.stderr)
        r = protoc(copy_root)
    if r.returncode != 0:
        raise CheckFailed(f"grpc_tools.protoc failed on {proto}: {r.stderr.strip()}")
    sys.path.insert(0, out_dir)
    from remesh.v1 import remesh_pb2  # noqa: E402  (generated above)
    return remesh_pb2


def icosphere_obj(level):
    """The icosahedron subdivided `level` times, on the unit sphere, as OBJ text."""
    t = (1 + math.sqrt(5)) / 2
    pts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
           (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

    def unit(p):
        n = math.sqrt(sum(c * c for c in p))
        return tuple(c / n for c in p)

    pts = [unit(p) for p in pts]
    for _ in range(level):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                mid[key] = len(pts)
                pts.append(unit(tuple((x + y) / 2 for x, y in zip(pts[a], pts[b]))))
            return mid[key]

        nxt = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            nxt += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = nxt
    lines = ["# icosphere level %d written by python_client.py" % level]
    lines += ["v %.17g %.17g %.17g" % p for p in pts]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode(), len(pts), len(faces)


def parse_obj(data):
    """(vertex count, triangle count) of OBJ bytes; checks every face index is in range."""
    nv, tris = 0, []
    for raw in data.decode("utf-8").splitlines():
        tok = raw.split()
        if not tok:
            continue
        if tok[0] == "v":
            check(len(tok) >= 4 and all(math.isfinite(float(x)) for x in tok[1:4]),
                  f"bad vertex line: {raw!r}")
            nv += 1
        elif tok[0] == "f":
            idx = [int(x.split("/")[0]) for x in tok[1:]]
            check(len(idx) >= 3, f"bad face line: {raw!r}")
            tris += [(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)]
    for tri in tris:
        check(all(1 <= i <= nv for i in tri), f"face index out of range: {tri} (of {nv} vertices)")
    return nv, len(tris)


def requests(pb, spec, mesh, chunk):
    yield pb.RemeshRequest(spec=spec)
    for off in range(0, len(mesh), chunk):
        yield pb.RemeshRequest(mesh_chunk=mesh[off:off + chunk])


def good_job(pb, remesh, timeout):
    mesh, nv, nf = icosphere_obj(2)
    chunk = 4096
    spec = pb.JobSpec(input_format=pb.MESH_FORMAT_OBJ, output_format=pb.MESH_FORMAT_OBJ,
                      total_bytes=len(mesh), client_tag="python_client.py")
    spec.options.optimize_iterations = 1
    spec.options.degree = 2
    check(len(mesh) > 2 * chunk, "the test mesh must span several chunks")
    kinds, metrics, header, summary, accepted = [], [], None, None, None
    result = bytearray()
    for ev in remesh(requests(pb, spec, mesh, chunk), timeout=timeout):
        kind = ev.WhichOneof("event")
        check(kind is not None, "an event with nothing set")
        if not kinds or kinds[-1] != kind:
            kinds.append(kind)
        if kind == "accepted":
            accepted = ev.accepted
        elif kind == "metrics":
            metrics.append(ev.metrics)
        elif kind == "result_header":
            header = ev.result_header
        elif kind == "result_chunk":
            result += ev.result_chunk
        elif kind == "summary":
            summary = ev.summary
    want = ["accepted", "metrics", "result_header", "result_chunk", "summary"]
    check(kinds == want, f"event order {kinds}, want {want}")
    check(accepted.job_id != "", "Accepted without a job id")
    check(metrics[0].stage == "input" and metrics[0].iteration == 0,
          f"first metrics: stage {metrics[0].stage!r} iteration {metrics[0].iteration}")
    check(metrics[0].vertices == nv and metrics[0].faces == nf,
          f"input metrics: {metrics[0].vertices} vertices / {metrics[0].faces} faces, "
          f"want {nv} / {nf}")
    check(any(m.stage == "optimize" for m in metrics),
          f"no optimize metrics: stages {[m.stage for m in metrics]}")
    check(all(0 < m.min_angle_deg <= m.max_angle_deg < 180 for m in metrics), "bad angles")
    check(header.format == pb.MESH_FORMAT_OBJ, f"result format {header.format}")
    check(len(result) == header.total_bytes,
          f"result: {len(result)} bytes received, header says {header.total_bytes}")
    check(summary.status == "ok", f"summary status {summary.status!r}")
    got_nv, got_nf = parse_obj(bytes(result))
    # Optimization without adapt moves vertices and flips edges but keeps the counts.
    check(got_nv == nv and got_nf == nf,
          f"result OBJ: {got_nv} vertices / {got_nf} triangles, want {nv} / {nf}")
    check(header.vertices == nv and summary.metrics.vertices == nv,
          f"header / summary vertices {header.vertices} / {summary.metrics.vertices}, want {nv}")
    check(summary.metrics.stage == "summary", f"summary stage {summary.metrics.stage!r}")
    check(any(t.stage == "optimize" and t.iterations == 1 for t in summary.timings),
          f"timings {[(t.stage, t.iterations) for t in summary.timings]}")
    print(f"python_client: job {accepted.job_id}: {len(metrics)} metrics events, "
          f"{len(result)} result bytes, {got_nv} vertices, min angle "
          f"{metrics[0].min_angle_deg:.2f} -> {summary.metrics.min_angle_deg:.2f} deg")


def bad_job(pb, remesh, timeout):
    mesh = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"
    spec = pb.JobSpec(input_format=pb.MESH_FORMAT_OBJ, total_bytes=len(mesh))
    try:
        for _ in remesh(requests(pb, spec, mesh, 1024), timeout=timeout):
            pass
    except grpc.RpcError as e:
        check(e.code() == grpc.StatusCode.INVALID_ARGUMENT, f"bad OBJ: {e.code()}: {e.details()}")
        check("line 4" in e.details(), f"bad OBJ: the message does not name line 4: {e.details()}")
        print(f"python_client: bad OBJ -> {e.code().name}: {e.details()}")
        return
    raise CheckFailed("the bad OBJ was accepted")


def server_info(pb, channel, timeout):
    call = channel.unary_unary(SERVICE + "GetServerInfo",
                               request_serializer=pb.GetServerInfoRequest.SerializeToString,
                               response_deserializer=pb.ServerInfo.FromString)
    info = call(pb.GetServerInfoRequest(), timeout=timeout)
    check(info.version != "" and info.workers >= 1, f"server info: {info}")
    check("obj" in info.input_formats, f"input formats {list(info.input_formats)}")
    print(f"python_client: server {info.version}, {info.workers} workers, "
          f"max mesh {info.limits.max_mesh_bytes} bytes")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("server", help="HOST:PORT of remesh-server")
    ap.add_argument("--proto", default=DEFAULT_PROTO, help="path of remesh/v1/remesh.proto")
    ap.add_argument("--timeout", type=float, default=60, help="deadline per call, s")
    args = ap.parse_args()
    out_dir = tempfile.mkdtemp(prefix="remesh-pyclient-")
    try:
        pb = compile_proto(args.proto, out_dir)
        with grpc.insecure_channel(args.server) as channel:
            grpc.channel_ready_future(channel).result(timeout=args.timeout)
            remesh = channel.stream_stream(SERVICE + "Remesh",
                                           request_serializer=pb.RemeshRequest.SerializeToString,
                                           response_deserializer=pb.RemeshEvent.FromString)
            server_info(pb, channel, args.timeout)
            good_job(pb, remesh, args.timeout)
            bad_job(pb, remesh, args.timeout)
    except CheckFailed as e:
        print(f"python_client: FAIL: {e}", file=sys.stderr)
        return 1
    except grpc.RpcError as e:
        print(f"python_client: FAIL: RPC error {e.code()}: {e.details()}", file=sys.stderr)
        return 1
    except grpc.FutureTimeoutError:
        print(f"python_client: FAIL: no connection to {args.server} within {args.timeout} s",
              file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(out_dir, ignore_errors=True)
    print("python_client: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
