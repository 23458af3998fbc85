"""Mesh encodings with numpy: what the client uploads and what it decodes from the server.

* :func:`encode_ply` builds a compact binary little-endian PLY (``double x y z``, optional
  per-vertex ``red green blue [alpha]`` (uchar or float), ``double u v``, ``double nx ny nz``,
  ``list uchar int vertex_indices``) as a few large buffers, without a Python loop over
  vertices or faces.
* :func:`decode_ply` reads binary (either byte order) and ASCII PLY with any scalar property
  types, e.g. what the server writes (OpenMesh's writer: ``float x y z`` and
  ``list uchar int vertex_indices``), by ``np.frombuffer`` on one structured dtype per element.
* :func:`decode_obj` and :func:`decode_off` read the server's OBJ and OFF output (triangles).
* :func:`decode_msh` (Gmsh 4.1 ASCII) and :func:`decode_vtu` (VTK XML, ASCII data arrays)
  read the refined (6-/10-node) output into nodes and elements.

All decoders return float64 ``(n, 3)`` points and int64, 0-based index arrays, and raise
``ValueError`` on anything they cannot read.

The per-vertex attributes of PLY and OBJ (colours, texture coordinates, normals; OBJ's
per-corner texture coordinates) come with :func:`decode_mesh_data` (also
:func:`decode_ply_data`, :func:`decode_obj_data`) as a :class:`MeshData`; ``decode_ply``,
``decode_obj`` and ``decode_mesh`` keep returning ``(vertices, faces)``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Bytes the decoders read.
Buffer = Union[bytes, bytearray, memoryview]
#: (vertices float64 (n, 3), faces int64 (m, 3)), or (nodes, elements) of refined output.
Mesh = Tuple[NDArray[np.float64], NDArray[np.int64]]

#: Optional per-vertex float64 arrays.
_Floats = Optional[NDArray[np.float64]]

__all__ = ["encode_ply", "decode_ply", "decode_obj", "decode_off", "decode_msh", "decode_vtu",
           "decode_mesh", "as_arrays", "as_attributes", "MeshData", "decode_mesh_data",
           "decode_ply_data", "decode_obj_data"]


@dataclass
class MeshData:
    """A decoded triangle mesh with its attributes (None where the file has none).

    Attributes:
        vertices: float64 ``(n, 3)``.
        faces: int64 ``(m, 3)``, 0-based.
        colors: float64 ``(n, 4)`` RGBA in [0, 1] (alpha 1 where the file has none); 8-bit
            channels are divided by 255 (``colors_8bit`` is then True).
        uv: float64 ``(n, 2)`` per-vertex texture coordinates.
        normals: float64 ``(n, 3)`` per-vertex normals.
        corner_uv: float64 ``(m, 3, 2)`` per-corner texture coordinates (OBJ ``f a/t`` whose
            ``t`` is not the vertex's own: UV seams); ``uv`` is then None.
        colors_8bit: whether the colours were stored as 8-bit integers.
    """
    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]
    colors: _Floats = None
    uv: _Floats = None
    normals: _Floats = None
    corner_uv: _Floats = None
    colors_8bit: bool = False


_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def as_arrays(vertices: Any, faces: Optional[ArrayLike] = None) -> Mesh:
    """Checks and converts a mesh to (float64 (n,3) C-contiguous, int32-safe int (m,3)).

    ``vertices`` may be an object with ``.vertices`` and ``.faces`` (e.g. a ``trimesh.Trimesh``)
    when ``faces`` is None. Raises ValueError on bad shapes, non-finite coordinates or face
    indices out of range.
    """
    if faces is None:
        if hasattr(vertices, "vertices") and hasattr(vertices, "faces"):
            vertices, faces = vertices.vertices, vertices.faces
        else:
            raise ValueError("remesh: give vertices and faces, or one object with .vertices "
                             "and .faces (e.g. a trimesh.Trimesh)")
    v = np.ascontiguousarray(np.asarray(vertices, dtype=np.float64))
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"vertices: expected an (n, 3) array, got shape {v.shape}")
    if f.ndim != 2 or f.shape[1] != 3:
        raise ValueError(f"faces: expected an (m, 3) array of triangles, got shape {f.shape}")
    if f.size and not np.issubdtype(f.dtype, np.integer):
        if not np.all(np.mod(f, 1) == 0):
            raise ValueError("faces: indices must be integers")
    f = f.astype(np.int64, copy=False)
    if len(v) == 0 or len(f) == 0:
        raise ValueError(f"mesh: {len(v)} vertices and {len(f)} faces; both must be > 0")
    if not np.all(np.isfinite(v)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(v), axis=1))[0])
        raise ValueError(f"vertices: vertex {bad} has a non-finite coordinate")
    lo, hi = int(f.min()), int(f.max())
    if lo < 0 or hi >= len(v):
        raise ValueError(f"faces: vertex index {lo if lo < 0 else hi} out of range "
                         f"({len(v)} vertices)")
    return v, f


def _attributes_of(mesh: Any) -> Dict[str, Any]:
    """Per-vertex arrays of a trimesh-like object: ``visual.vertex_colors`` when its visual is
    vertex colours, ``visual.uv`` when it is a texture (trimesh splits vertices at UV seams,
    so its UVs are per vertex). Anything else gives nothing."""
    out: Dict[str, Any] = {}
    visual = getattr(mesh, "visual", None)
    if visual is None:
        return out
    try:
        kind = getattr(visual, "kind", None)
        if kind == "vertex":
            c = getattr(visual, "vertex_colors", None)
            if c is not None:
                out["colors"] = np.asarray(c)
        elif kind == "texture":
            uv = getattr(visual, "uv", None)
            if uv is not None:
                out["uv"] = np.asarray(uv)
    except Exception:  # a visual that cannot give its arrays: send positions only
        return {}
    return out


def as_attributes(n: int, colors: Optional[ArrayLike] = None, uv: Optional[ArrayLike] = None,
                  normals: Optional[ArrayLike] = None) -> Dict[str, NDArray[Any]]:
    """Checks the per-vertex arrays of a mesh of ``n`` vertices; returns those given.

    ``colors``: ``(n, 3)`` or ``(n, 4)``, uint8 (0-255) or float in [0, 1]; ``uv``: ``(n, 2)``
    float; ``normals``: ``(n, 3)`` float; all finite. Raises ValueError otherwise (other
    integer colour types are refused: give uint8 or floats in [0, 1]).
    """
    out: Dict[str, NDArray[Any]] = {}
    if colors is not None:
        c = np.asarray(colors)
        if c.ndim != 2 or c.shape[0] != n or c.shape[1] not in (3, 4):
            raise ValueError(f"colors: expected an ({n}, 3) or ({n}, 4) array, got shape "
                             f"{c.shape}")
        if c.dtype == np.uint8:
            out["colors"] = c
        elif np.issubdtype(c.dtype, np.floating):
            if not np.all(np.isfinite(c)):
                raise ValueError("colors: non-finite values")
            if c.size and (c.min() < 0 or c.max() > 1):
                raise ValueError("colors: float colours must be in [0, 1] (or give uint8 "
                                 "0-255)")
            out["colors"] = c.astype(np.float32)
        else:
            raise ValueError(f"colors: dtype {c.dtype} (give uint8 0-255 or floats in [0, 1])")
    for name, value, width in (("uv", uv, 2), ("normals", normals, 3)):
        if value is None:
            continue
        try:
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: not an array of numbers") from None
        if a.ndim != 2 or a.shape != (n, width):
            raise ValueError(f"{name}: expected an ({n}, {width}) array, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            bad = int(np.flatnonzero(~np.all(np.isfinite(a), axis=1))[0])
            raise ValueError(f"{name}: vertex {bad} has a non-finite value")
        out[name] = a
    return out


def encode_ply(vertices: Any, faces: Optional[ArrayLike], *,
               colors: Optional[ArrayLike] = None, uv: Optional[ArrayLike] = None,
               normals: Optional[ArrayLike] = None) -> List[Union[bytes, NDArray[np.uint8]]]:
    """Binary little-endian PLY of a triangle mesh as a list of buffers (header, vertices, faces).

    Vertices are written as ``double`` (no precision lost), faces as ``list uchar int``. The
    optional per-vertex arrays (see :func:`as_attributes`) are vertex properties after
    ``x y z``: ``red green blue [alpha]`` (``uchar`` for uint8 colours, else ``float``),
    ``double u v``, ``double nx ny nz``. When ``vertices`` is a trimesh-like object (``faces``
    None) and no array is given, its vertex colours (or texture UVs) are sent. The buffers
    (bytes, then two flat uint8 numpy arrays that view the packed records: no copy of the whole
    file is made) are meant to be sent one after the other; their concatenation, e.g.
    ``b"".join(encode_ply(v, f))``, is the file.
    """
    given = {k: a for k, a in (("colors", colors), ("uv", uv), ("normals", normals))
             if a is not None}
    if faces is None and not given:
        given = _attributes_of(vertices)
    v, f = as_arrays(vertices, faces)
    if len(v) > np.iinfo(np.int32).max:
        raise ValueError("vertices: more than 2^31-1 vertices do not fit PLY int indices")
    attrs = as_attributes(len(v), **given)
    props: List[Tuple[str, str]] = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    c = attrs.get("colors")
    if c is not None:
        ct = "u1" if c.dtype == np.uint8 else "<f4"
        props += [(ch, ct) for ch in ("red", "green", "blue", "alpha")[:c.shape[1]]]
    if "uv" in attrs:
        props += [("u", "<f8"), ("v", "<f8")]
    if "normals" in attrs:
        props += [("nx", "<f8"), ("ny", "<f8"), ("nz", "<f8")]
    header = ("ply\nformat binary_little_endian 1.0\ncomment remesh_client\n"
              f"element vertex {len(v)}\n"
              + "".join(f"property {'double' if t == '<f8' else 'float' if t == '<f4' else 'uchar'}"
                        f" {name}\n" for name, t in props)
              + f"element face {len(f)}\n"
              "property list uchar int vertex_indices\nend_header\n").encode("ascii")
    if len(props) == 3:
        vbuf = np.ascontiguousarray(v, dtype="<f8").reshape(-1).view(np.uint8)
    else:
        vrec = np.empty(len(v), dtype=np.dtype(props))  # packed records, as in the file
        for k, name in enumerate("xyz"):
            vrec[name] = v[:, k]
        if c is not None:
            for k, name in enumerate(("red", "green", "blue", "alpha")[:c.shape[1]]):
                vrec[name] = c[:, k]
        for key, names in (("uv", ("u", "v")), ("normals", ("nx", "ny", "nz"))):
            if key in attrs:
                for k, name in enumerate(names):
                    vrec[name] = attrs[key][:, k]
        vbuf = vrec.view(np.uint8)
    rec = np.empty(len(f), dtype=np.dtype([("n", "u1"), ("i", "<i4", (3,))]))  # packed, 13 B
    rec["n"] = 3
    rec["i"] = f
    return [header, vbuf, rec.view(np.uint8)]


#: A PLY element: (name, count, [(property, list count type or None, value type)]).
_Element = Tuple[str, int, List[Tuple[str, Optional[str], str]]]


def _ply_header(data: bytes) -> Tuple[Optional[str], List[_Element], int]:
    end = data.find(b"end_header", 0, 1 << 16)
    if not data.startswith(b"ply") or end < 0:
        raise ValueError("PLY: no 'ply' magic or no end_header within 64 KiB")
    eol = data.find(b"\n", end)
    if eol < 0:
        raise ValueError("PLY: input ends after end_header")
    fmt: Optional[str] = None
    elements: List[_Element] = []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        t = line.split()
        if not t or t[0] in ("comment", "obj_info"):
            continue
        if t[0] == "format":
            fmt = t[1]
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property":
            if not elements:
                raise ValueError("PLY: property before any element")
            try:
                if t[1] == "list":
                    elements[-1][2].append((t[4], _PLY_TYPES[t[2]], _PLY_TYPES[t[3]]))
                else:
                    elements[-1][2].append((t[2], None, _PLY_TYPES[t[1]]))
            except (KeyError, IndexError):
                raise ValueError(f"PLY: bad property line {line!r}") from None
        else:
            raise ValueError(f"PLY: unknown header line {line!r}")
    if fmt not in ("binary_little_endian", "binary_big_endian", "ascii"):
        raise ValueError(f"PLY: unknown format {fmt!r}")
    return fmt, elements, eol + 1


def _ply_binary(data: Buffer, pos: int, elements: List[_Element],
                endian: str) -> Dict[str, Any]:
    """Reads every element; a face list is read as fixed-size triangles (checked)."""
    out: Dict[str, Any] = {}
    view = memoryview(data)
    for name, count, props in elements:
        fields: List[Any] = []
        for pname, count_t, t in props:
            if count_t is None:
                fields.append((pname, endian + t))
            else:  # every row must have 3 entries: checked below
                fields.append((pname + "#n", endian + count_t))
                fields.append((pname, endian + t, (3,)))
        dt = np.dtype(fields)  # packed: no alignment padding, as in the file
        size = dt.itemsize * count
        if pos + size > len(data):
            raise ValueError(f"PLY: element '{name}' needs {size} bytes, "
                             f"{len(data) - pos} left")
        arr = np.frombuffer(view[pos:pos + size], dtype=dt, count=count)
        for pname, count_t, _ in props:
            if count_t is not None and count and not np.all(arr[pname + "#n"] == 3):
                raise ValueError(f"PLY: element '{name}' has non-triangle lists")
        out[name] = arr
        pos += size
    return out


def _ply_ascii(data: bytes, pos: int, elements: List[_Element]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    lines = data[pos:].decode("ascii").split("\n")
    li = 0
    for name, count, props in elements:
        rows = lines[li:li + count]
        li += count
        if len(rows) < count:
            raise ValueError(f"PLY: element '{name}' has {len(rows)} of {count} rows")
        table = np.array(" ".join(rows).split(), dtype=np.float64) if count else np.zeros(0)
        width = sum(1 if c is None else 4 for _, c, _ in props)
        if table.size != width * count:
            raise ValueError(f"PLY: element '{name}': rows are not all of {width} values "
                             "(only triangles are supported)")
        table = table.reshape(count, width)
        cols: Dict[str, NDArray[np.float64]] = {}
        k = 0
        for pname, count_t, _ in props:
            if count_t is None:
                cols[pname] = table[:, k]
                k += 1
            else:
                if count and not np.all(table[:, k] == 3):
                    raise ValueError(f"PLY: element '{name}' has non-triangle lists")
                cols[pname] = table[:, k + 1:k + 4]
                k += 4
        out[name] = cols
    return out


def _ply_colors(vx: Any, names: Tuple[str, ...]) -> Tuple[_Floats, bool]:
    """RGBA float64 (n, 4) in [0, 1] of the vertex element's colour properties, and whether
    they are 8-bit; (None, False) without red, green and blue."""
    for prefix in ("", "diffuse_"):
        keys = [prefix + ch for ch in ("red", "green", "blue", "alpha")]
        if all(k in names for k in keys[:3]):
            break
    else:
        return None, False
    cols = [np.asarray(vx[k]) for k in keys if k in names]
    dtypes = {c.dtype for c in cols}
    eight = all(d == np.uint8 for d in dtypes)
    n = len(cols[0])
    out = np.ones((n, 4), dtype=np.float64)
    for k, col in enumerate(cols):
        if np.issubdtype(col.dtype, np.integer):
            out[:, k] = col / float(np.iinfo(col.dtype).max)
        else:
            out[:, k] = col
    return out, eight


def _columns(vx: Any, names: Tuple[str, ...], *options: Tuple[str, ...]) -> _Floats:
    for keys in options:
        if all(k in names for k in keys):
            return np.column_stack([np.asarray(vx[k], dtype=np.float64) for k in keys])
    return None


def decode_ply_data(data: Buffer) -> MeshData:
    """:class:`MeshData` of PLY bytes (binary or ASCII triangles): positions, faces and the
    vertex properties ``red green blue [alpha]`` (also ``diffuse_*``), ``u v`` (also ``s t``,
    ``texture_u texture_v``), ``nx ny nz``."""
    data = bytes(data) if not isinstance(data, (bytes, bytearray, memoryview)) else data
    fmt, elements, pos = _ply_header(bytes(data[:1 << 16]))
    if fmt == "ascii":
        els = _ply_ascii(bytes(data), pos, elements)
    else:
        els = _ply_binary(data, pos, elements, "<" if fmt == "binary_little_endian" else ">")
    if "vertex" not in els:
        raise ValueError("PLY: no vertex element")
    vx = els["vertex"]
    vnames: Tuple[str, ...] = tuple(vx.dtype.names) if hasattr(vx, "dtype") else tuple(vx)
    try:
        v = np.column_stack([np.asarray(vx[c], dtype=np.float64) for c in ("x", "y", "z")])
    except (KeyError, ValueError):
        raise ValueError("PLY: the vertex element has no x, y and z") from None
    if "face" in els:
        fx = els["face"]
        names = fx.dtype.names if hasattr(fx, "dtype") else tuple(fx)
        key = next((k for k in ("vertex_indices", "vertex_index") if k in names), None)
        if key is None:
            raise ValueError("PLY: the face element has no vertex_indices list")
        f = np.asarray(fx[key], dtype=np.int64).reshape(-1, 3)
    else:
        f = np.zeros((0, 3), dtype=np.int64)
    colors, eight = _ply_colors(vx, vnames)
    uv = _columns(vx, vnames, ("u", "v"), ("s", "t"), ("texture_u", "texture_v"),
                  ("texture_s", "texture_t"))
    normals = _columns(vx, vnames, ("nx", "ny", "nz"))
    return MeshData(vertices=v.reshape(-1, 3), faces=f, colors=colors, uv=uv, normals=normals,
                    colors_8bit=eight)


def decode_ply(data: Buffer) -> Mesh:
    """(vertices float64 (n,3), faces int64 (m,3)) of PLY bytes (binary or ASCII triangles);
    :func:`decode_ply_data` also gives the vertex attributes."""
    d = decode_ply_data(data)
    return d.vertices, d.faces


_OBJ_V = re.compile(rb"^v[ \t]+([^\r\n]*)", re.M)
_OBJ_VT = re.compile(rb"^vt[ \t]+(\S+)[ \t]+(\S+)", re.M)
_OBJ_VN = re.compile(rb"^vn[ \t]+(\S+)[ \t]+(\S+)[ \t]+(\S+)", re.M)
_OBJ_F = re.compile(rb"^f[ \t]+([^\r\n]*)", re.M)


def _obj_vertices(data: bytes) -> Tuple[NDArray[np.float64], _Floats]:
    """Positions of the ``v`` records and their colours (``v x y z r g b``, every record)."""
    lines = _OBJ_V.findall(data)
    n = len(lines)
    tok = b" ".join(lines).split()
    if len(tok) in (3 * n, 6 * n):
        table = np.array(tok, dtype=np.float64).reshape(n, -1)
    else:  # records of different widths (e.g. `v x y z w`): by line
        rows = [ln.split() for ln in lines]
        if any(len(r) < 3 for r in rows):
            raise ValueError("OBJ: a v record has fewer than 3 coordinates")
        wide = all(len(r) in (6, 7) for r in rows)
        table = np.array([r[:6] if wide else r[:3] for r in rows],
                         dtype=np.float64).reshape(n, -1)
    v = np.ascontiguousarray(table[:, :3])
    if table.shape[1] < 6:
        return v, None
    colors = np.ones((n, 4), dtype=np.float64)
    colors[:, :3] = table[:, 3:6]
    return v, colors


def _obj_faces(face_lines: List[bytes]) -> NDArray[np.int64]:
    """(m, 3, 3) 1-based (vertex, texcoord, normal) indices of each triangle corner (0 = not
    given); polygons are fanned."""
    m = len(face_lines)
    text = b"\n".join(face_lines)
    corners = text.split()
    if len(corners) == 3 * m:  # fast path: all triangles, every corner of one form
        if b"/" not in text:
            idx = np.zeros((m, 3, 3), dtype=np.int64)
            idx[:, :, 0] = np.array(corners, dtype=np.int64).reshape(m, 3)
            return idx
        slashes = np.char.count(np.array(corners, dtype=np.bytes_), b"/")
        k = int(slashes[0])
        if k in (1, 2) and np.all(slashes == k) and not text.endswith(b"/") \
                and b"/ " not in text and b"/\n" not in text:
            flat = np.array(text.replace(b"//", b"/0/").replace(b"/", b" ").split(),
                            dtype=np.int64)
            if flat.size == 3 * m * (k + 1):
                idx = np.zeros((m, 3, 3), dtype=np.int64)
                idx[:, :, :k + 1] = flat.reshape(m, 3, k + 1)
                return idx
    tris: List[List[Tuple[int, int, int]]] = []
    for ln in face_lines:
        cs: List[Tuple[int, int, int]] = []
        for c in ln.split():
            parts = c.split(b"/")
            if not parts[0] or len(parts) > 3:
                raise ValueError(f"OBJ: bad face corner {c.decode('ascii', 'replace')!r}")
            vals = [int(x) if x else 0 for x in parts] + [0] * (3 - len(parts))
            cs.append((vals[0], vals[1], vals[2]))
        if len(cs) < 3:
            raise ValueError("OBJ: a face with fewer than 3 corners")
        tris += [[cs[0], cs[i], cs[i + 1]] for i in range(1, len(cs) - 1)]
    return np.array(tris, dtype=np.int64).reshape(-1, 3, 3)


def _per_vertex(values: NDArray[np.float64], corner_index: NDArray[np.int64],
                fv: NDArray[np.int64], n: int) -> Tuple[_Floats, _Floats]:
    """(per-vertex values, None) when every vertex is in a face and all its corners have the
    same value, else (None, per-corner values (m, 3, w)). ``corner_index`` 0-based."""
    if np.array_equal(corner_index, fv) and len(values) == n:
        return values.copy(), None
    corner = values[corner_index]
    out = np.full((n, values.shape[1]), np.nan)
    out[fv] = corner
    if not np.isnan(out).any() and np.array_equal(out[fv], corner):
        return out, None
    return None, corner


def decode_obj_data(data: Buffer) -> MeshData:
    """:class:`MeshData` of OBJ bytes: ``v`` records (with ``r g b`` colours when every record
    has them), triangle ``f`` records (1-based, ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners;
    polygons are fanned into triangles), ``vt`` (per vertex when each vertex's corners agree,
    else ``corner_uv``) and ``vn`` (per vertex when each vertex's corners agree, else none)."""
    data = bytes(data)
    v, colors = _obj_vertices(data)
    face_lines = _OBJ_F.findall(data)
    if not face_lines:
        return MeshData(vertices=v, faces=np.zeros((0, 3), dtype=np.int64), colors=colors)
    idx = _obj_faces(face_lines)
    f = np.ascontiguousarray(idx[:, :, 0])
    if f.size and f.min() < 1:
        raise ValueError("OBJ: only positive (absolute) face indices are supported")
    f -= 1
    if f.size and f.max() >= len(v):
        raise ValueError(f"OBJ: face index {int(f.max()) + 1} out of range ({len(v)} vertices)")
    out = MeshData(vertices=v, faces=f, colors=colors)
    for k, regex, width in ((1, _OBJ_VT, 2), (2, _OBJ_VN, 3)):
        ti = idx[:, :, k]
        if not ti.size or not np.all(ti > 0):  # missing on some corner (or relative): none
            continue
        values = np.array(regex.findall(data), dtype=np.float64).reshape(-1, width)
        if ti.max() > len(values):
            raise ValueError(f"OBJ: {'texture' if k == 1 else 'normal'} index "
                             f"{int(ti.max())} out of range ({len(values)})")
        per_vertex, corner = _per_vertex(values, ti - 1, f, len(v))
        if k == 1:
            out.uv, out.corner_uv = per_vertex, corner
        else:
            out.normals = per_vertex
    return out


def decode_obj(data: Buffer) -> Mesh:
    """(vertices, faces) of OBJ bytes: ``v`` records and triangle ``f`` records (1-based,
    ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners); polygons are fanned into triangles.
    :func:`decode_obj_data` also gives the colours, texture coordinates and normals."""
    d = decode_obj_data(data)
    return d.vertices, d.faces


def decode_off(data: Buffer) -> Mesh:
    """(vertices, faces) of ASCII OFF bytes with triangle faces."""
    text = re.sub(rb"#[^\n]*", b"", bytes(data))
    tok = text.split()
    if not tok or not tok[0].endswith(b"OFF"):
        raise ValueError("OFF: no OFF keyword")
    nv, nf = int(tok[1]), int(tok[2])
    body = tok[4:]
    v = np.array(body[:3 * nv], dtype=np.float64).reshape(nv, 3)
    fl = np.array(body[3 * nv:3 * nv + 4 * nf], dtype=np.int64)
    if fl.size != 4 * nf or not np.all(fl.reshape(-1, 4)[:, 0] == 3):
        raise ValueError("OFF: only triangle faces are supported")
    return v, fl.reshape(-1, 4)[:, 1:].copy()


def decode_msh(data: Buffer) -> Mesh:
    """(nodes float64 (k,3), elements int64 (m,6|10), 0-based) of Gmsh 4.1 ASCII bytes.

    Elements keep Gmsh's node order (corners first, then edge nodes, then a face node)."""
    text = bytes(data).decode("ascii")

    def section(name: str) -> List[str]:
        m = re.search(r"\$" + name + r"\n(.*?)\$End" + name, text, re.S)
        if not m:
            raise ValueError(f"MSH: no ${name} section")
        return m.group(1).split("\n")

    fmt = section("MeshFormat")[0].split()
    if not fmt or not fmt[0].startswith("4"):
        raise ValueError(f"MSH: version {fmt[0] if fmt else '?'} (expected 4.1 ASCII)")
    lines = section("Nodes")
    num_blocks = int(lines[0].split()[0])
    tag_blocks: List[NDArray[np.int64]] = []
    coords: List[NDArray[np.float64]] = []
    i = 1
    for _ in range(num_blocks):
        n = int(lines[i].split()[3])
        i += 1
        tag_blocks.append(np.array(" ".join(lines[i:i + n]).split(), dtype=np.int64))
        i += n
        coords.append(np.array(" ".join(lines[i:i + n]).split(), dtype=np.float64).reshape(n, -1)[:, :3])
        i += n
    tags = np.concatenate(tag_blocks) if tag_blocks else np.zeros(0, np.int64)
    nodes = np.concatenate(coords) if coords else np.zeros((0, 3))
    lines = section("Elements")
    num_blocks = int(lines[0].split()[0])
    blocks: List[NDArray[np.int64]] = []
    i = 1
    for _ in range(num_blocks):
        _, _, etype, n = (int(x) for x in lines[i].split())
        i += 1
        if etype in (2, 9, 21):  # 3-, 6-, 10-node triangles
            rows = np.array(" ".join(lines[i:i + n]).split(), dtype=np.int64).reshape(n, -1)
            blocks.append(rows[:, 1:])
        i += n
    if not blocks:
        raise ValueError("MSH: no triangle elements")
    if len({b.shape[1] for b in blocks}) != 1:
        raise ValueError("MSH: mixed triangle orders")
    elements = np.concatenate(blocks)
    index = np.full(int(tags.max()) + 1 if tags.size else 1, -1, dtype=np.int64)
    index[tags] = np.arange(len(tags))
    if elements.max() >= len(index) or np.any(index[elements] < 0):
        raise ValueError("MSH: an element names an unknown node tag")
    return nodes, index[elements]


def decode_vtu(data: Buffer) -> Mesh:
    """(points float64 (k,3), cells int64 (m,6|10), 0-based) of VTK XML unstructured-grid
    bytes with ASCII data arrays (VTK's node order)."""
    text = bytes(data).decode("utf-8")

    def array(name: str) -> List[str]:
        m = re.search(r'<DataArray[^>]*Name="' + name + r'"[^>]*>(.*?)</DataArray>', text, re.S)
        if not m:
            raise ValueError(f"VTU: no ASCII DataArray {name!r}")
        if 'format="ascii"' not in m.group(0):
            raise ValueError(f"VTU: DataArray {name!r} is not ASCII")
        return m.group(1).split()

    points = np.array(array("Points"), dtype=np.float64).reshape(-1, 3)
    conn = np.array(array("connectivity"), dtype=np.int64)
    offsets = np.array(array("offsets"), dtype=np.int64)
    if offsets.size == 0:
        raise ValueError("VTU: no cells")
    sizes = np.diff(np.concatenate([[0], offsets]))
    if not np.all(sizes == sizes[0]) or offsets[-1] != conn.size:
        raise ValueError("VTU: cells of different sizes")
    return points, conn.reshape(-1, int(sizes[0]))


_DECODERS: Dict[str, Callable[[Buffer], Mesh]] = {"ply": decode_ply, "obj": decode_obj, "off": decode_off}


def decode_mesh_data(data: Buffer, fmt: str) -> MeshData:
    """:class:`MeshData` of linear-mesh bytes in format ``fmt``: 'ply' and 'obj' with their
    attributes, 'off' positions and faces only."""
    if fmt == "ply":
        return decode_ply_data(data)
    if fmt == "obj":
        return decode_obj_data(data)
    v, f = decode_mesh(data, fmt)
    return MeshData(vertices=v, faces=f)


def decode_mesh(data: Buffer, fmt: str) -> Mesh:
    """(vertices, faces) of linear-mesh bytes in format ``fmt`` ('ply', 'obj', 'off')."""
    if fmt not in _DECODERS:
        raise ValueError(f"cannot decode {fmt!r} output (decodable: ply, obj, off)")
    return _DECODERS[fmt](data)
