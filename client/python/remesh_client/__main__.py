"""python -m remesh_client IN OUT --server HOST:PORT [job options]

A thin CLI over :meth:`remesh_client.Client.remesh_file`. The job options are the fields of
the proto's JobOptions, one flag each, ``--name-with-dashes`` (made from the descriptor by
:func:`remesh_client.options.add_arguments`; the earlier ``--optimize``, ``--feature-angle``,
``--evolve`` and ``--dt`` stay as aliases); an option not given is not sent. Prints one metrics line per iteration and the job's warnings on
stderr; exit status 0 ok, 1 the job or the call failed (``remesh_client: error: CODE: message``
on stderr), 2 bad usage, 130 interrupted (the job is cancelled on the server).
"""
from __future__ import annotations

import argparse
import json
import sys
from typing import IO, Any, Dict, List, Optional

from . import options as job_options
from .client import Client, RemeshError


def _line(m: Dict[str, Any]) -> str:
    s = (f"[{m['stage']:<8} {m['iteration']:4d}] V {m['vertices']}  min "
         f"{m['min_angle_deg']:.2f} deg  max {m['max_angle_deg']:.2f} deg  folds {m['folded']}")
    ref = m.get("ref")
    if ref:
        s += (f"  ref dist {ref['ref_dist_max']:.3e}  normal {ref['ref_normal_err_max']:.3e}  "
              f"H {ref['ref_mean_curv_err_max']:.3e}")
    if m.get("evolve"):
        s += f"  t {m['evolve']['time']:.4g}"
    return s


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m remesh_client",
        description="remesh IN into OUT on a remesh-server (formats from the extensions: "
                    ".obj .drc .ply .off .stl .glb; .msh .vtu for refined output)")
    ap.add_argument("input", metavar="IN", help="input mesh (.obj .drc .ply .off .stl .glb)")
    ap.add_argument("output", metavar="OUT", help="output mesh (.obj .drc .ply .off .stl .glb .msh .vtu)")
    c = ap.add_argument_group("connection")
    c.add_argument("--server", default="127.0.0.1:50051", help="HOST:PORT of remesh-server")
    c.add_argument("--auth-token-file", help="send 'authorization: Bearer <token>'")
    c.add_argument("--tls-ca", help="use TLS with this root certificate (PEM)")
    c.add_argument("--timeout", type=float, default=0, help="deadline per attempt, s (0 = none)")
    c.add_argument("--retries", type=int, default=3, help="retries on UNAVAILABLE / queue full")
    j = ap.add_argument_group(
        "job options (the fields of remesh.v1.JobOptions; not given = the server's default; "
        "ranges and defaults: docs/OPTIONS.md)")
    job_options.add_arguments(j)
    o = ap.add_argument_group("output and reporting")
    o.add_argument("--draco-bits", type=int, default=0,
                   help="Draco (.drc, .glb) output quantization bits (0 = lossless)")
    o.add_argument("--glb-plain", action="store_true", help=".glb output without Draco compression")
    o.add_argument("--report", metavar="FILE",
                   help="also write the job's self-contained HTML report")
    o.add_argument("--time-limit", type=float, default=0,
                   help="job time limit on the server, s (0 = the server's)")
    o.add_argument("--metrics", metavar="FILE",
                   help="JSON Lines: one object per iteration, then the summary")
    o.add_argument("--progress", action="store_true", help="a tqdm bar instead of lines")
    o.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return ap


def main(argv: Optional[List[str]] = None) -> int:
    a = parser().parse_args(argv)
    metrics_file: Optional[IO[str]] = None
    try:
        token = None
        if a.auth_token_file:
            with open(a.auth_token_file, encoding="utf-8") as f:
                token = f.read().strip()
        if a.metrics:
            metrics_file = open(a.metrics, "w", encoding="utf-8")

        def on_metrics(m: Dict[str, Any]) -> None:
            if metrics_file:
                metrics_file.write(json.dumps(m) + "\n")
                metrics_file.flush()
            if not a.quiet and not a.progress:
                print(_line(m), file=sys.stderr, flush=True)

        with Client(a.server, token=token, tls_root_cert=a.tls_ca, timeout=a.timeout or None,
                    retries=a.retries) as client:
            r = client.remesh_file(
                a.input, a.output, draco_bits=a.draco_bits, glb_plain=a.glb_plain,
                report=a.report, time_limit=a.time_limit, on_metrics=on_metrics,
                progress=a.progress and not a.quiet, **job_options.from_namespace(a))
        if not a.quiet:
            for w in r.warnings:
                print(f"remesh_client: warning: {w}", file=sys.stderr)
        if metrics_file:
            s = dict(r.summary["metrics"], status=r.summary["status"],
                     timings=r.summary["timings"])
            metrics_file.write(json.dumps(s) + "\n")
        return 0
    except RemeshError as e:
        msg = str(e).replace("\n", " ").replace("\r", " ")
        print(f"remesh_client: error: {msg}", file=sys.stderr)
        if metrics_file:
            metrics_file.write(json.dumps({"stage": "summary", "status": "error: " + msg}) + "\n")
        return 1
    except OSError as e:
        print(f"remesh_client: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("remesh_client: error: CANCELLED: interrupted; the job was cancelled",
              file=sys.stderr)
        return 130
    finally:
        if metrics_file:
            metrics_file.close()


if __name__ == "__main__":
    sys.exit(main())
