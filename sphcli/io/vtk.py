"""Legacy VTK (binary, big-endian) polydata of particles: points, one vertex cell per point, point data.

ParaView and VisIt read these directly. Written in memory by :func:`particles_vtk_bytes` (so callers can build every
output before writing any) and to disk atomically by :func:`write_particles_vtk`.
"""
from __future__ import annotations

import numpy as np

from sphcli.io.atomic import atomic_path

_VTK_TYPES = {np.dtype(np.float32): ("float", ">f4"), np.dtype(np.float64): ("double", ">f8"),
              np.dtype(np.int32): ("int", ">i4"), np.dtype(np.uint32): ("unsigned_int", ">u4"),
              np.dtype(np.uint8): ("unsigned_char", ">u1"), np.dtype(np.int16): ("short", ">i2"),
              np.dtype(np.uint16): ("unsigned_short", ">u2")}


def particles_vtk_bytes(pos: np.ndarray, fields: dict, title: str = "sphcli particles") -> bytes:
    """Bytes of a legacy VTK file: ``pos`` (n, 3) as float32 points; ``fields`` name -> (n,) scalars or (n, 3)
    vectors (dtypes float32/float64/int32/uint32/uint8/int16/uint16)."""
    pos = np.asarray(pos)
    n = len(pos)
    out = [f"# vtk DataFile Version 3.0\n{title[:255]}\nBINARY\nDATASET POLYDATA\nPOINTS {n} float\n".encode(),
           np.ascontiguousarray(pos, dtype=">f4").tobytes(), b"\n"]
    cells = np.empty((n, 2), dtype=">i4")
    cells[:, 0] = 1
    cells[:, 1] = np.arange(n)
    out += [f"VERTICES {n} {2 * n}\n".encode(), cells.tobytes(), b"\n"]
    if fields:
        out.append(f"POINT_DATA {n}\n".encode())
    for name, arr in fields.items():
        arr = np.asarray(arr)
        if len(arr) != n:
            raise ValueError(f"field {name}: {len(arr)} values for {n} points")
        vtype, be = _VTK_TYPES[arr.dtype]
        if arr.ndim == 2 and arr.shape[1] == 3:
            out.append(f"VECTORS {name} {vtype}\n".encode())
        else:
            out.append(f"SCALARS {name} {vtype} 1\nLOOKUP_TABLE default\n".encode())
        out += [np.ascontiguousarray(arr, dtype=be).tobytes(), b"\n"]
    return b"".join(out)


def write_particles_vtk(path, pos, fields: dict, title: str = "sphcli particles") -> None:
    data = particles_vtk_bytes(pos, fields, title)
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
