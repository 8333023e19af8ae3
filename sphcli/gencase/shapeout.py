"""``<shapeout>``: the drawn shapes as VTK files, ``<Case>_<file>_Actual.vtk``, as GenCase names them.

Each ``<shapeout file="NAME">`` of the mainlist (queued by :func:`sphcli.gencase.draw._shapeout` with the paints
since the start or the last ``reset="true"``) becomes one ASCII legacy VTK POLYDATA file in the output folder: a
box as its quads (a solid box its six faces, a face list its faces), a mesh file or a solid primitive as its
triangles (and a mesh file's lines), a ``drawpoint`` as nothing (it has no shape). Cell data ``mk`` (the mk each
shape was drawn with) and ``line`` (its command's line in the case XML) say which command drew what. These are the
shapes as given (GenCase's "actual" mode); the files are what mDBC's ``<normals><geometryfile>`` of a DualSPHysics
case names (``[CaseName]_hdp_Actual.vtk``).
"""
from __future__ import annotations

import numpy as np

from sphcli.gencase.draw import FACES

# corner indices of each box face (corners numbered by bits: x = bit 0, y = bit 1, z = bit 2), outward winding
_BOX_QUADS = {"bottom": (0, 2, 3, 1), "top": (4, 5, 7, 6), "left": (0, 4, 6, 2), "right": (1, 3, 7, 5),
              "front": (0, 1, 5, 4), "back": (2, 6, 7, 3)}


def _box(sh) -> tuple[np.ndarray, list]:
    lo, hi = np.asarray(sh["lo"], float), np.asarray(sh["hi"], float)
    corners = np.array([[hi[0] if b & 1 else lo[0], hi[1] if b & 2 else lo[1], hi[2] if b & 4 else lo[2]]
                        for b in range(8)])
    faces = list(FACES) if isinstance(sh["fill"], str) else sh["fill"]
    return corners, [_BOX_QUADS[f] for f in faces]


def polydata(title: str, paints) -> bytes:
    """An ASCII legacy VTK POLYDATA of the paints' shapes (module doc)."""
    pts, polys, lines = [], [], []
    poly_data, line_data = [], []          # (mk, line) per cell
    base = 0
    for p in paints:
        sh = p.get("shape") or {}
        if sh.get("kind") == "box":
            v, cells = _box(sh)
            segs = []
        elif sh.get("kind") == "mesh":
            g = sh["geom"]
            v, cells, segs = g.vertices, [tuple(f) for f in g.faces], [tuple(s) for s in g.lines]
        else:
            continue
        pts.append(np.asarray(v, float))
        polys += [tuple(base + i for i in c) for c in cells]
        lines += [tuple(base + i for i in s) for s in segs]
        poly_data += [(p["mk"], p["line"] or 0)] * len(cells)
        line_data += [(p["mk"], p["line"] or 0)] * len(segs)
        base += len(v)
    v = np.vstack(pts) if pts else np.zeros((0, 3))
    out = ["# vtk DataFile Version 3.0", title.replace("\n", " ")[:250], "ASCII", "DATASET POLYDATA",
           f"POINTS {len(v)} double"]
    out += [f"{x!r} {y!r} {z!r}" for x, y, z in v.tolist()]
    if polys:
        out.append(f"POLYGONS {len(polys)} {sum(len(c) + 1 for c in polys)}")
        out += [" ".join(map(str, (len(c), *c))) for c in polys]
    if lines:
        out.append(f"LINES {len(lines)} {sum(len(c) + 1 for c in lines)}")
        out += [" ".join(map(str, (len(c), *c))) for c in lines]
    cell_data = line_data + poly_data      # legacy VTK orders a POLYDATA's cells: lines before polygons
    if cell_data:
        out.append(f"CELL_DATA {len(cell_data)}")
        for col, name in enumerate(("mk", "line")):
            out += [f"SCALARS {name} int 1", "LOOKUP_TABLE default", " ".join(str(c[col]) for c in cell_data)]
    return ("\n".join(out) + "\n").encode()


def shape_files(case_name: str, paints) -> dict:
    """{file name: VTK bytes} for every ``<shapeout>`` of the mainlist (``paints``: ``CaseDef.draw_shapes``)."""
    files = {}
    for line, name, shapes, _modes in getattr(paints, "shapeouts", []):
        files[f"{case_name}_{name}_Actual.vtk"] = polydata(f"{case_name} shapes of <shapeout> line {line}", shapes)
    for name, data in getattr(paints, "files", {}).items():      # e.g. drawbathymetry's savepoints / savegrid
        files[f"{case_name}_{name}"] = data
    return files
