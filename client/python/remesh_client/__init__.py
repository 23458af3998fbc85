"""Python client of the remesh service (remesh.v1.Remesher, proto/remesh/v1/remesh.proto).

    import numpy as np, remesh_client
    with remesh_client.Client("127.0.0.1:50051") as c:
        r = c.remesh(vertices, faces, optimize_iterations=10, reference="sphere:r=1")
        print(r.metrics[-1]["min_angle_deg"], r.vertices.shape, r.summary["status"])
        c.remesh_file("in.obj", "out.ply", optimize_iterations=5, adapt=True,
                      target_edge_rel=0.8)

The job options are the fields of the proto's JobOptions, by their names
(:mod:`remesh_client.options`; listed in docs/OPTIONS.md and by ``remesh-client options
--json``).

`Client` (``info()``, ``health()``, ``remesh()``, ``remesh_file()``, ``remesh_many()``: a
batch of files over one or more servers, see ``remesh_client.batch``), `Result`, and one
exception type, `RemeshError` (``.code`` a ``grpc.StatusCode``, ``.message`` the server's).
``python -m remesh_client IN OUT --server HOST:PORT [job options]`` is a CLI over the same API.
"""
from .client import CHUNK_BYTES, Client, RemeshError, Result, message_to_dict
from .options import ALIASES, OPTIONS

__version__ = "0.1.0"
__all__ = ["Client", "Result", "RemeshError", "message_to_dict", "CHUNK_BYTES", "OPTIONS",
           "ALIASES", "__version__"]
