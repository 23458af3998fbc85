"""Mesh encodings with numpy: what the client uploads and what it decodes from the server.

* :func:`encode_ply` builds a compact binary little-endian PLY (``double x y z``,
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
"""
from __future__ import annotations

import re
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Bytes the decoders read.
Buffer = Union[bytes, bytearray, memoryview]
#: (vertices float64 (n, 3), faces int64 (m, 3)), or (nodes, elements) of refined output.
Mesh = Tuple[NDArray[np.float64], NDArray[np.int64]]

__all__ = ["encode_ply", "decode_ply", "decode_obj", "decode_off", "decode_msh", "decode_vtu",
           "decode_mesh", "as_arrays"]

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


def encode_ply(vertices: Any,
               faces: Optional[ArrayLike]) -> List[Union[bytes, NDArray[np.uint8]]]:
    """Binary little-endian PLY of a triangle mesh as a list of buffers (header, vertices, faces).

    Vertices are written as ``double`` (no precision lost), faces as ``list uchar int``. The
    buffers (bytes, then two flat uint8 numpy arrays that view the packed records: no copy of
    the whole file is made) are meant to be sent one after the other; their concatenation,
    e.g. ``b"".join(encode_ply(v, f))``, is the file.
    """
    v, f = as_arrays(vertices, faces)
    if len(v) > np.iinfo(np.int32).max:
        raise ValueError("vertices: more than 2^31-1 vertices do not fit PLY int indices")
    header = ("ply\nformat binary_little_endian 1.0\ncomment remesh_client\n"
              f"element vertex {len(v)}\nproperty double x\nproperty double y\n"
              f"property double z\nelement face {len(f)}\n"
              "property list uchar int vertex_indices\nend_header\n").encode("ascii")
    vbuf = np.ascontiguousarray(v, dtype="<f8").reshape(-1).view(np.uint8)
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


def decode_ply(data: Buffer) -> Mesh:
    """(vertices float64 (n,3), faces int64 (m,3)) of PLY bytes (binary or ASCII triangles)."""
    data = bytes(data) if not isinstance(data, (bytes, bytearray, memoryview)) else data
    fmt, elements, pos = _ply_header(bytes(data[:1 << 16]))
    if fmt == "ascii":
        els = _ply_ascii(bytes(data), pos, elements)
    else:
        els = _ply_binary(data, pos, elements, "<" if fmt == "binary_little_endian" else ">")
    if "vertex" not in els:
        raise ValueError("PLY: no vertex element")
    vx = els["vertex"]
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
    return v.reshape(-1, 3), f


_OBJ_V = re.compile(rb"^v[ \t]+(\S+)[ \t]+(\S+)[ \t]+(\S+)", re.M)
_OBJ_F = re.compile(rb"^f[ \t]+(.*?)[ \t]*\r?$", re.M)


def decode_obj(data: Buffer) -> Mesh:
    """(vertices, faces) of OBJ bytes: ``v`` records and triangle ``f`` records (1-based,
    ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners); polygons are fanned into triangles."""
    data = bytes(data)
    v = np.array(_OBJ_V.findall(data), dtype=np.float64).reshape(-1, 3)
    face_lines = _OBJ_F.findall(data)
    if not face_lines:
        return v, np.zeros((0, 3), dtype=np.int64)
    # Fast path: every face a triangle of plain indices (what the server writes).
    text = b"\n".join(face_lines)
    f: Optional[NDArray[np.int64]]
    if b"/" not in text:
        flat = np.array(text.split(), dtype=np.int64)
        if flat.size == 3 * len(face_lines):
            f = flat.reshape(-1, 3)
        else:
            f = None
    else:
        f = None
    if f is None:
        tris: List[Tuple[int, int, int]] = []
        for ln in face_lines:
            idx = [int(c.split(b"/")[0]) for c in ln.split()]
            tris += [(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)]
        f = np.array(tris, dtype=np.int64).reshape(-1, 3)
    if f.size and f.min() < 1:
        raise ValueError("OBJ: only positive (absolute) face indices are supported")
    f -= 1
    if f.size and f.max() >= len(v):
        raise ValueError(f"OBJ: face index {int(f.max()) + 1} out of range ({len(v)} vertices)")
    return v, f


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


def decode_mesh(data: Buffer, fmt: str) -> Mesh:
    """(vertices, faces) of linear-mesh bytes in format ``fmt`` ('ply', 'obj', 'off')."""
    if fmt not in _DECODERS:
        raise ValueError(f"cannot decode {fmt!r} output (decodable: ply, obj, off)")
    return _DECODERS[fmt](data)
