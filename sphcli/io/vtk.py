"""The particle VTK writer: legacy VTK (binary, big-endian), an UNSTRUCTURED_GRID of one VTK_VERTEX cell per point,
with point data (scalars and 3-vectors). ParaView, VisIt and meshio read it.

Every particle file goes through here: gencase's ``<Case>_All/_Bound/_Fluid.vtk``, ``sph partvtk``,
``sph analyse vorticity`` and gencase's ``<Case>_NormalsBad.vtk``. :func:`particles_vtk_bytes` builds a file in
memory (so gencase can build every output before writing any), :func:`write_particles_vtk` writes one atomically.

Why legacy binary and not VTU through meshio (measured 2026-12-16 on the 2-core development machine, best of 3,
five fields as gencase writes them: idp u32, mk i32, type u8, rhop f32, vel 3 x f32; points as float32):

=========================  ==============================  ==============================
n particles                1e5: write time, size           1e6: write time, size
=========================  ==============================  ==============================
legacy binary (this)       9 ms, 4.5 MB                    139-206 ms, 45.0 MB
meshio VTU, zlib           299-430 ms, 1.0-4.0 MB          4.1-4.5 s, 9.8-39.7 MB
meshio VTU, uncompressed   24-35 ms, 8.1 MB                0.49-0.67 s, 81.3 MB
=========================  ==============================  ==============================

(ranges: a gencase-like lattice at rest, which zlib shrinks 4.6 times, and noisy run-like values, which it shrinks
1.1 times). Compressed VTU is 20-30 times slower to write (4.5 s per 1e6-particle part: 7.5 min for 100 parts of
``sph partvtk``, against 14-20 s) and saves little on run output; uncompressed VTU (base64, 64-bit connectivity) is
1.8 times larger and 3 times slower. So the legacy binary format stays, written here without meshio.
"""
from __future__ import annotations

import numpy as np

from sphcli.io.atomic import atomic_path

_VTK_TYPES = {np.dtype(np.float32): ("float", ">f4"), np.dtype(np.float64): ("double", ">f8"),
              np.dtype(np.int32): ("int", ">i4"), np.dtype(np.uint32): ("unsigned_int", ">u4"),
              np.dtype(np.uint8): ("unsigned_char", ">u1"), np.dtype(np.int16): ("short", ">i2"),
              np.dtype(np.uint16): ("unsigned_short", ">u2")}
VTK_VERTEX = 1


def particles_vtk_bytes(pos: np.ndarray, fields: dict, title: str = "sphcli particles") -> bytes:
    """Bytes of a legacy VTK file: ``pos`` (n, 3) as float32 points; ``fields`` name -> (n,) scalars or (n, 3)
    vectors (dtypes float32/float64/int32/uint32/uint8/int16/uint16, written as they are)."""
    pos = np.asarray(pos).reshape(-1, 3)
    n = len(pos)
    out = [f"# vtk DataFile Version 3.0\n{title[:255]}\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS {n} float\n"
           .encode(), np.ascontiguousarray(pos, dtype=">f4").tobytes()]
    cells = np.empty((n, 2), dtype=">i4")
    cells[:, 0] = 1
    cells[:, 1] = np.arange(n)
    out += [f"\nCELLS {n} {2 * n}\n".encode(), cells.tobytes(), f"\nCELL_TYPES {n}\n".encode(),
            np.full(n, VTK_VERTEX, dtype=">i4").tobytes(), b"\n"]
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
    """:func:`particles_vtk_bytes` to ``path`` atomically (a temporary name, then rename)."""
    data = particles_vtk_bytes(pos, fields, title)
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
