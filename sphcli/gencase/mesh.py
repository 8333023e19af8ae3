"""Mesh files for ``drawfilestl`` / ``drawfileply`` / ``drawfilevtk``: loading, DualSPHysics-style transforms, checks.

A :class:`Geometry` is triangles plus line segments sharing one vertex array (float64, metres):

* ``vertices`` (n, 3), ``faces`` (m, 3) int64 triangles, ``lines`` (k, 2) int64 segments, ``path`` (for messages).

Formats (:func:`load_geometry`):

* ``.stl .ply .obj .off`` -- trimesh (binary and ASCII STL/PLY).
* ``.vtk`` (legacy) -- our own reader for ASCII and binary (big-endian, classic cell layout) ``DATASET POLYDATA``
  with ``POINTS``, ``POLYGONS``, ``TRIANGLE_STRIPS``, ``LINES`` (``VERTICES`` ignored: points make no surface);
  polygons are fan-triangulated (exact for convex polygons, which is what mesh exporters write), strips are split
  with alternating winding so the normals stay consistent, a polyline of n points gives n-1 segments (meshio cannot
  read binary POLYDATA: it exits the process). Anything else (UNSTRUCTURED_GRID, the ASCII 5.1
  OFFSETS/CONNECTIVITY layout) goes to meshio; what meshio cannot read either is one error line.
* ``.vtp .vtu`` -- meshio (triangle, quad, polygon, triangle_strip, line cells).

Coincident vertices are merged (relative tolerance 1e-9 of the bounding-box size) so an STL's triangle soup becomes
a connected mesh and closedness can be tested.

Transforms (:class:`Transform`, children of a ``drawfile*`` element): ``drawscale x y z``, ``drawrotate angx angy
angz`` (degrees), ``drawmove x y z``, ``drawcenter x y z``. We apply them in one fixed order, whatever the order of
the XML children::

    p' = c + move + Rz(angz) Ry(angy) Rx(angx) (S (p - c))

i.e. scale first, then rotate about the x axis, then y, then z (fixed axes, right-handed, positive angle
counter-clockwise looking down the axis), then move; ``c`` (``drawcenter``, default the origin) is the pivot of the
scale and the rotation. NOTE: DualSPHysics's GenCase is closed source and its XML guide does not state the order;
scale -> rotate(x, y, z) -> move is the usual CAD order and the one DualSPHysics examples read naturally with (a
``drawmove`` is always given in final coordinates). An open question, see the module tests for what is checked.

Errors are :class:`GeometryError` (a :class:`sphcli.errors.CaseError`) naming the file: missing, unreadable, no
faces, zero scale, and -- :func:`require_closed` -- an open mesh asked to fill, with the coordinates of a boundary
edge (where the hole is) and the note that only surface particles would be made.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphcli.errors import CaseError

MESH_SUFFIXES = {".stl", ".ply", ".obj", ".off"}
VTK_SUFFIXES = {".vtk", ".vtp", ".vtu"}


class GeometryError(CaseError):
    """A geometry file or its use is wrong (missing, unreadable, empty, open when a fill was asked...)."""


@dataclass
class Geometry:
    vertices: np.ndarray
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.int64))
    lines: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.int64))
    path: str | None = None

    def __post_init__(self):
        self.vertices = np.asarray(self.vertices, dtype=np.float64).reshape(-1, 3)
        self.faces = np.asarray(self.faces, dtype=np.int64).reshape(-1, 3)
        self.lines = np.asarray(self.lines, dtype=np.int64).reshape(-1, 2)

    @property
    def triangles(self) -> np.ndarray:
        """(m, 3, 3) corner coordinates."""
        return self.vertices[self.faces]

    @property
    def segments(self) -> np.ndarray:
        """(k, 2, 3) end coordinates of the line segments."""
        return self.vertices[self.lines]

    @property
    def bounds(self) -> np.ndarray:
        used = np.unique(np.concatenate([self.faces.ravel(), self.lines.ravel()]))
        v = self.vertices[used] if len(used) else self.vertices
        return np.array([v.min(axis=0), v.max(axis=0)])

    def face_normals(self) -> np.ndarray:
        """Unit normals from the winding (right-hand rule); zero for degenerate triangles."""
        t = self.triangles
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        ln = np.linalg.norm(n, axis=1)
        return np.divide(n, ln[:, None], out=np.zeros_like(n), where=ln[:, None] > 0)

    def transformed(self, tf: "Transform") -> "Geometry":
        return Geometry(tf.apply(self.vertices), self.faces.copy(), self.lines.copy(), self.path)

    def is_closed(self) -> bool:
        return len(self.faces) > 0 and len(boundary_edges(self)) == 0

    def to_trimesh(self):
        import trimesh
        return trimesh.Trimesh(self.vertices, self.faces, process=False)

    def describe(self) -> str:
        return f"{self.path or 'geometry'}: {len(self.faces)} triangles, {len(self.lines)} line segments"


def _rot(axis: int, deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == 0:
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@dataclass
class Transform:
    """drawscale / drawrotate (degrees) / drawmove / drawcenter, applied as documented in the module docstring."""
    scale: tuple = (1.0, 1.0, 1.0)
    rotate: tuple = (0.0, 0.0, 0.0)
    move: tuple = (0.0, 0.0, 0.0)
    center: tuple = (0.0, 0.0, 0.0)
    path: str | None = None        # for messages

    def __post_init__(self):
        s = np.asarray(self.scale, dtype=float)
        if s.shape != (3,) or not np.all(np.isfinite(s)) or np.any(s == 0.0):
            raise GeometryError(f"drawscale must be three finite non-zero factors, got {tuple(float(v) for v in s)} "
                                "(a zero factor flattens the geometry)", file=self.path, element="drawscale")

    def matrix(self) -> np.ndarray:
        """3x3 linear part: Rz Ry Rx S."""
        ax, ay, az = self.rotate
        return _rot(2, az) @ _rot(1, ay) @ _rot(0, ax) @ np.diag(np.asarray(self.scale, dtype=float))

    def apply(self, pts: np.ndarray) -> np.ndarray:
        c = np.asarray(self.center, dtype=float)
        return (np.asarray(pts, dtype=float) - c) @ self.matrix().T + c + np.asarray(self.move, dtype=float)

    @property
    def flips(self) -> bool:
        """True when the transform mirrors (negative scale product): face windings are then reversed."""
        return float(np.prod(self.scale)) < 0


def apply_transform(geom: Geometry, tf: Transform) -> Geometry:
    """Transformed copy; a mirroring scale reverses the windings so outward normals stay outward."""
    out = geom.transformed(tf)
    if tf.flips:
        out.faces = out.faces[:, ::-1].copy()
    return out


# ----------------------------------------------------------------------------------------------------------- loading

def load_geometry(path, *, base_dir=None, polyselec=None) -> Geometry:
    """Read a mesh/polyline file into a :class:`Geometry` (merged vertices, degenerate elements dropped).

    ``base_dir``: folder relative paths are resolved against (the case XML's folder). ``polyselec``: for VTK, a set
    of ``{"triangles", "quads", "polygons", "otherpolys", "lines", "points"}`` to keep (None keeps all).
    """
    p = Path(path)
    if base_dir is not None and not p.is_absolute():
        p = Path(base_dir) / p
    name = str(p)
    if not p.is_file():
        raise GeometryError(f"geometry file not found: {name}" + ("" if p.parent.is_dir() else
                            f" (folder {p.parent} does not exist either)"), file=name)
    suffix = p.suffix.lower()
    try:
        if suffix in MESH_SUFFIXES:
            geom = _load_trimesh(p)
        elif suffix == ".vtk":
            geom = _load_legacy_vtk(p, polyselec)
            if geom is None:
                geom = _load_meshio(p, polyselec)
        elif suffix in VTK_SUFFIXES:
            geom = _load_meshio(p, polyselec)
        else:
            raise GeometryError(f"unknown geometry format {suffix!r} (expected one of .stl .ply .obj .off .vtk "
                                ".vtp .vtu)", file=name)
    except GeometryError:
        raise
    except SystemExit:          # meshio calls sys.exit(1) on what it cannot read (binary legacy POLYDATA)
        raise GeometryError(f"cannot read geometry file {name}: its VTK flavour is not readable here (binary legacy "
                            f"POLYDATA?); save it as ASCII legacy VTK, .vtp or .stl", file=name) from None
    except Exception as exc:    # parsers raise anything: report it as the user's file problem
        raise GeometryError(f"cannot read geometry file {name}: {type(exc).__name__}: {exc}", file=name) from None
    geom.path = name
    geom = _clean(geom)
    if len(geom.faces) == 0 and len(geom.lines) == 0:
        raise GeometryError(f"geometry file {name} holds no faces or lines (nothing to draw)", file=name)
    if not np.all(np.isfinite(geom.vertices)):
        raise GeometryError(f"geometry file {name} has non-finite vertex coordinates", file=name)
    return geom


def _load_trimesh(p: Path) -> Geometry:
    import trimesh
    with open(p, "rb") as fh:
        head = fh.read(512)
    if len(head) == 0:
        raise GeometryError(f"geometry file {p} is empty", file=str(p))
    m = trimesh.load(str(p), force="mesh", process=False)
    if isinstance(m, trimesh.Scene):       # force='mesh' on an empty scene
        raise GeometryError(f"geometry file {p} holds no faces", file=str(p))
    v = np.asarray(getattr(m, "vertices", np.zeros((0, 3))), dtype=float)
    f = np.asarray(getattr(m, "faces", np.zeros((0, 3))), dtype=np.int64)
    return Geometry(v, f)


def _fan(poly):
    return [(poly[0], poly[i], poly[i + 1]) for i in range(1, len(poly) - 1)]


def _strip(strip):
    out = []
    for i in range(len(strip) - 2):
        a, b, c = strip[i], strip[i + 1], strip[i + 2]
        out.append((a, b, c) if i % 2 == 0 else (b, a, c))
    return out


def _load_legacy_vtk(p: Path, polyselec) -> Geometry | None:
    """ASCII and binary legacy POLYDATA; returns None for anything else (caller falls back to meshio)."""
    with open(p, "rb") as fh:
        raw = fh.read()
    text = raw.decode("latin-1")
    lines = text.splitlines()
    if len(lines) < 4 or not lines[0].lower().startswith("# vtk"):
        raise GeometryError(f"{p} is not a legacy VTK file (first line must start with '# vtk DataFile')",
                            file=str(p))
    if lines[2].strip().upper() == "BINARY":
        return _load_legacy_vtk_binary(p, raw, polyselec)
    if lines[2].strip().upper() != "ASCII":
        return None
    tokens = " ".join(lines[3:]).split()
    if len(tokens) < 2 or tokens[0].upper() != "DATASET" or tokens[1].upper() != "POLYDATA":
        return None
    sel = None if polyselec is None else {s.lower() for s in polyselec}
    pos = 2
    pts = None
    tris, segs = [], []
    while pos < len(tokens):
        key = tokens[pos].upper()
        if key == "POINTS":
            n = int(tokens[pos + 1])
            vals = np.array(tokens[pos + 3: pos + 3 + 3 * n], dtype=float)
            if len(vals) != 3 * n:
                raise GeometryError(f"{p}: POINTS says {n} points but the file ends early", file=str(p))
            pts = vals.reshape(n, 3)
            pos += 3 + 3 * n
        elif key in ("POLYGONS", "TRIANGLE_STRIPS", "LINES", "VERTICES"):
            ncell, size = int(tokens[pos + 1]), int(tokens[pos + 2])
            arr = np.array(tokens[pos + 3: pos + 3 + size], dtype=np.int64)
            if len(arr) != size:
                raise GeometryError(f"{p}: {key} block is shorter than its declared size {size}", file=str(p))
            if size and arr[0] == 0 and "OFFSETS" in tokens[pos + 3: pos + 4]:
                return None
            pos += 3 + size
            _add_cells(key, arr, ncell, sel, tris, segs)
        elif key in ("POINT_DATA", "CELL_DATA", "FIELD", "METADATA"):
            break
        else:
            raise GeometryError(f"{p}: unexpected keyword {tokens[pos]!r} in legacy VTK POLYDATA", file=str(p))
    return _polydata_geometry(p, pts, tris, segs)



def _add_cells(key, arr, ncell, sel, tris, segs):
    """The cells of a legacy POLYDATA block (``n i0 .. i(n-1)`` per cell in ``arr``) as triangles (polygons fanned,
    strips unrolled) and line segments, keeping the kinds ``sel`` (polyselec) asks for (None: all)."""
    i = 0
    for _ in range(ncell):
        k = int(arr[i])
        cell = [int(x) for x in arr[i + 1: i + 1 + k]]
        i += 1 + k
        if key == "POLYGONS":
            kind = "triangles" if k == 3 else "quads" if k == 4 else "otherpolys"
            if sel is None or kind in sel or "polygons" in sel:
                tris.extend(_fan(cell))
        elif key == "TRIANGLE_STRIPS":
            if sel is None or "triangles" in sel or "polygons" in sel:
                tris.extend(_strip(cell))
        elif key == "LINES":
            if sel is None or "lines" in sel:
                segs.extend(zip(cell[:-1], cell[1:]))


def _polydata_geometry(p, pts, tris, segs) -> Geometry:
    """The Geometry of a legacy POLYDATA file once read, with its point indices checked."""
    if pts is None:
        raise GeometryError(f"{p}: no POINTS block", file=str(p))
    f = np.array(tris, dtype=np.int64).reshape(-1, 3)
    sg = np.array(segs, dtype=np.int64).reshape(-1, 2)
    for arr, what in ((f, "polygon"), (sg, "line")):
        if arr.size and (arr.min() < 0 or arr.max() >= len(pts)):
            raise GeometryError(f"{p}: a {what} refers to point {int(arr.max())} but there are {len(pts)} points",
                                file=str(p))
    return Geometry(pts, f, sg)

_VTK_TYPES = {"float": ">f4", "double": ">f8", "int": ">i4", "vtktypeint32": ">i4", "long": ">i8",
              "vtktypeint64": ">i8", "unsigned_int": ">u4", "short": ">i2", "unsigned_short": ">u2"}


def _load_legacy_vtk_binary(p: Path, raw: bytes, polyselec) -> Geometry | None:
    """Binary legacy POLYDATA (big-endian, the classic cell layout: DualSPHysics's pump example), which meshio
    cannot read; another dataset goes to meshio (None)."""
    pos = 0

    def line() -> str:
        nonlocal pos
        while True:
            end = raw.find(b"\n", pos)
            if end < 0:
                text, pos = raw[pos:], len(raw)
            else:
                text, pos = raw[pos:end], end + 1
            text = text.decode("latin-1").strip()
            if text or pos >= len(raw):
                return text

    def block(count: int, dtype: str) -> np.ndarray:
        nonlocal pos
        size = np.dtype(dtype).itemsize * count
        if pos + size > len(raw):
            raise GeometryError(f"{p}: the file ends inside a binary block of {count} values", file=str(p))
        arr = np.frombuffer(raw, dtype=dtype, count=count, offset=pos)
        pos += size
        return arr

    for _ in range(3):
        line()
    head = line().split()
    if len(head) < 2 or head[0].upper() != "DATASET" or head[1].upper() != "POLYDATA":
        return None
    sel = None if polyselec is None else {s.lower() for s in polyselec}
    pts, tris, segs = None, [], []
    while pos < len(raw):
        words = line().split()
        if not words:
            break
        key = words[0].upper()
        if key == "POINTS":
            n, kind = int(words[1]), words[2].lower()
            if kind not in _VTK_TYPES:
                raise GeometryError(f"{p}: POINTS of type {kind!r} is not readable", file=str(p))
            pts = block(3 * n, _VTK_TYPES[kind]).astype(np.float64).reshape(n, 3)
        elif key in ("POLYGONS", "TRIANGLE_STRIPS", "LINES", "VERTICES"):
            ncell, size = int(words[1]), int(words[2])
            save = pos
            if line().upper().startswith("OFFSETS"):
                raise GeometryError(f"{p}: binary legacy VTK with the 5.1 OFFSETS/CONNECTIVITY layout is not "
                                    f"readable here; save it as ASCII legacy VTK, .vtp or .stl", file=str(p))
            pos = save
            arr = block(size, ">i4").astype(np.int64)
            _add_cells(key, arr, ncell, sel, tris, segs)
        elif key in ("POINT_DATA", "CELL_DATA", "FIELD", "METADATA"):
            break
        else:
            raise GeometryError(f"{p}: unexpected keyword {words[0]!r} in binary legacy VTK POLYDATA", file=str(p))
    return _polydata_geometry(p, pts, tris, segs)


def _load_meshio(p: Path, polyselec) -> Geometry:
    import contextlib
    import io

    import meshio
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        m = meshio.read(str(p))     # meshio prints its own words before failing: ours name the file and element
    sel = None if polyselec is None else {s.lower() for s in polyselec}
    tris, segs = [], []
    for block in m.cells:
        t, data = block.type, np.asarray(block.data)
        if t == "triangle" and (sel is None or sel & {"triangles", "polygons"}):
            tris.append(data)
        elif t == "quad" and (sel is None or sel & {"quads", "polygons"}):
            tris.append(data[:, [0, 1, 2]])
            tris.append(data[:, [0, 2, 3]])
        elif t.startswith("polygon") and (sel is None or sel & {"otherpolys", "polygons"}):
            for poly in data:
                tris.append(np.array(_fan(list(poly)), dtype=np.int64).reshape(-1, 3))
        elif t == "triangle_strip" and (sel is None or sel & {"triangles", "polygons"}):
            for st in data:
                tris.append(np.array(_strip(list(st)), dtype=np.int64).reshape(-1, 3))
        elif t == "line" and (sel is None or "lines" in sel):
            segs.append(data)
    f = np.concatenate(tris) if tris else np.zeros((0, 3), np.int64)
    s = np.concatenate(segs) if segs else np.zeros((0, 2), np.int64)
    return Geometry(np.asarray(m.points, dtype=float)[:, :3] if m.points.shape[1] >= 3 else
                    np.column_stack([m.points, np.zeros(len(m.points))]), f, s)


def _clean(geom: Geometry) -> Geometry:
    """Merge coincident vertices (relative tol 1e-9), drop degenerate triangles/segments and duplicates."""
    v = geom.vertices
    if len(v) == 0:
        return geom
    size = float(np.max(v.max(axis=0) - v.min(axis=0))) or 1.0
    q = np.round((v - v.min(axis=0)) / (size * 1e-9)).astype(np.int64)
    _, first, inv = np.unique(q, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    nv = v[first]
    f = inv[geom.faces] if len(geom.faces) else geom.faces
    s = inv[geom.lines] if len(geom.lines) else geom.lines
    if len(f):
        f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
        t = nv[f]
        area2 = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
        f = f[area2 > (size * 1e-12) ** 2]
    if len(s):
        s = s[s[:, 0] != s[:, 1]]
        if len(s):      # drop duplicates, keep the first one's orientation (it gives a 2D profile its normal side)
            _, keep = np.unique(np.sort(s, axis=1), axis=0, return_index=True)
            s = s[np.sort(keep)]
    return Geometry(nv, f, s, geom.path)


# ------------------------------------------------------------------------------------------------------ closedness

def boundary_edges(geom: Geometry) -> np.ndarray:
    """(e, 2) vertex pairs of edges used by exactly one triangle (the rims of holes); empty for a closed mesh.

    Edges used by three or more triangles (non-manifold) are returned too: a fill is not defined across them.
    """
    if len(geom.faces) == 0:
        return np.zeros((0, 2), np.int64)
    e = np.sort(geom.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return uniq[counts != 2]


def require_closed(geom: Geometry, *, what: str = "fill", element: str | None = None, line: int | None = None):
    """Raise :class:`GeometryError` unless ``geom`` is a closed (watertight) triangle mesh."""
    name = geom.path or "geometry"
    if len(geom.faces) == 0:
        raise GeometryError(f"{name} has no faces, so it cannot be filled ({what}); its lines only make surface "
                            "particles", file=geom.path, element=element, line=line)
    be = boundary_edges(geom)
    if len(be):
        a, b = geom.vertices[be[0, 0]], geom.vertices[be[0, 1]]
        fmt = lambda x: "(" + ", ".join(f"{c:.6g}" for c in x) + ")"   # noqa: E731
        raise GeometryError(
            f"{name} is not a closed mesh ({len(be)} open or non-manifold edges), so it cannot be filled ({what}): "
            f"a hole borders the edge from {fmt(a)} to {fmt(b)}. Close the mesh, or draw it with "
            "setdrawmode mode=\"face\" to make only surface particles.",
            file=geom.path, element=element, line=line)
