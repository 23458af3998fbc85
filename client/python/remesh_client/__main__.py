"""python -m remesh_client IN OUT --server HOST:PORT [job options]

A thin CLI over :meth:`remesh_client.Client.remesh_file`, with the job option names of
``remesh-client submit``. Prints one metrics line per iteration and the job's warnings on
stderr; exit status 0 ok, 1 the job or the call failed (``remesh_client: error: CODE: message``
on stderr), 2 bad usage, 130 interrupted (the job is cancelled on the server).
"""
import argparse
import json
import sys

from .client import Client, RemeshError


def _line(m):
    s = (f"[{m['stage']:<8} {m['iteration']:4d}] V {m['vertices']}  min "
         f"{m['min_angle_deg']:.2f} deg  max {m['max_angle_deg']:.2f} deg  folds {m['folded']}")
    ref = m.get("ref")
    if ref:
        s += (f"  ref dist {ref['ref_dist_max']:.3e}  normal {ref['ref_normal_err_max']:.3e}  "
              f"H {ref['ref_mean_curv_err_max']:.3e}")
    if m.get("evolve"):
        s += f"  t {m['evolve']['time']:.4g}"
    return s


def parser():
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
    j = ap.add_argument_group("job options (as remesh-client)")
    j.add_argument("--optimize", type=int, default=0, metavar="N",
                   help="variational optimization iterations (with flips)")
    j.add_argument("--untangle", action="store_true", help="force untangling")
    j.add_argument("--adapt", action="store_true",
                   help="split/collapse towards --target-edge or --target-edge-rel")
    j.add_argument("--target-edge", type=float, default=0, metavar="H",
                   help="absolute target edge length")
    j.add_argument("--target-edge-rel", type=float, default=0, metavar="F",
                   help="target edge = F x input mean edge")
    j.add_argument("--refine", choices=("quadratic", "cubic"),
                   help="output 6- or 10-node triangles (.msh or .vtu)")
    j.add_argument("--degree", type=int, default=2, help="fitting degree 1..6")
    j.add_argument("--projection", default="walf", choices=("walf", "linear", "walton", "none"))
    j.add_argument("--surface", default="input", choices=("input", "iteration"),
                   help="points go on the reconstruction of the input or of every iteration")
    j.add_argument("--repair", default="on", choices=("on", "off"),
                   help="repair the input first (on) or refuse what needs it (off)")
    j.add_argument("--feature-angle", type=float, default=60, metavar="DEG",
                   help="creases: edges whose faces turn by more than DEG (0 = only explicit "
                        "and boundary features)")
    j.add_argument("--tolerance", type=float, default=0, metavar="EPS",
                   help="error-driven sizing: triangles within EPS of the surface (implies "
                        "--adapt)")
    j.add_argument("--tolerance-rel", type=float, default=0, metavar="F",
                   help="the same, EPS = F x the bounding-box diagonal")
    j.add_argument("--reference", default="",
                   help="sphere:r=1 | torus:R=1,r=0.3 | ellipsoid:a=1,b=2,c=3 | harmonic:eps=0.5")
    j.add_argument("--evolve", type=float, default=0, metavar="T",
                   help="mean-curvature flow end time")
    j.add_argument("--dt", type=float, default=0, help="mean-curvature flow step (0 = automatic)")
    j.add_argument("--adapt-every", type=int, default=5, metavar="K",
                   help="evolve: adapt/optimize every K steps")
    j.add_argument("--draco-bits", type=int, default=0,
                   help="Draco (.drc, .glb) output quantization bits (0 = lossless)")
    j.add_argument("--glb-plain", action="store_true", help=".glb output without Draco compression")
    j.add_argument("--report", metavar="FILE",
                   help="also write the job's self-contained HTML report")
    j.add_argument("--time-limit", type=float, default=0,
                   help="job time limit on the server, s (0 = the server's)")
    j.add_argument("--metrics", metavar="FILE",
                   help="JSON Lines: one object per iteration, then the summary")
    j.add_argument("--progress", action="store_true", help="a tqdm bar instead of lines")
    j.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    metrics_file = None
    try:
        token = None
        if a.auth_token_file:
            with open(a.auth_token_file, encoding="utf-8") as f:
                token = f.read().strip()
        if a.metrics:
            metrics_file = open(a.metrics, "w", encoding="utf-8")

        def on_metrics(m):
            if metrics_file:
                metrics_file.write(json.dumps(m) + "\n")
                metrics_file.flush()
            if not a.quiet and not a.progress:
                print(_line(m), file=sys.stderr, flush=True)

        with Client(a.server, token=token, tls_root_cert=a.tls_ca, timeout=a.timeout or None,
                    retries=a.retries) as client:
            r = client.remesh_file(
                a.input, a.output, optimize=a.optimize, untangle=a.untangle, adapt=a.adapt,
                target_edge=a.target_edge, target_edge_rel=a.target_edge_rel, refine=a.refine,
                degree=a.degree, projection=a.projection, surface=a.surface,
                reference=a.reference, evolve=a.evolve, dt=a.dt, adapt_every=a.adapt_every,
                repair=a.repair, feature_angle=a.feature_angle, tolerance=a.tolerance,
                tolerance_rel=a.tolerance_rel, draco_bits=a.draco_bits, glb_plain=a.glb_plain,
                report=a.report, time_limit=a.time_limit, on_metrics=on_metrics, progress=a.progress and not a.quiet)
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
