"""Read DualSPHysics part files (``Part_XXXX.bi4`` with ``Part_Head.ibi4``) into :class:`sphcli.io.partio.PartData`.

The container is DualSPHysics's "JBinaryData" format (little-endian), written here from its description in the
project's conventions notes, not from DualSPHysics code:

* a 64-byte header: 60 bytes of title text (``#FileJBD <class>``), a byte-order byte, an "si64" byte (0: sizes are
  32-bit), two pad bytes;
* then one item, recursively: u32 size of its definition; string ``"\\nITEM\\n"``; name; i32 hide; i32 hidevalues;
  fmtfloat; fmtdouble; u32 number of arrays; u32 number of sub-items; u32 byte size of its values block. If that block
  is not empty: string ``"\\nVALUES"``, u32 count, then per value: name, i32 type, payload. Then each array: u32 size;
  string ``"\\nARRAY"``; name; i32 hide; i32 type; u32 count; u32 byte size; the raw data. Then the sub-items.
  A string is a u32 length and its bytes.

A part file's root item carries the case values (CaseNp, CaseNfixed..., Dp, H, B, Rhop0, Gamma, MassBound,
MassFluid, Data2d, Data2dPosY) and its sub-item ``PART_XXXX`` the part values (TimeStep, Step, Npok...) and the
arrays Idp, Pos (or Posd), Vel, Rhop in the solver's cell order; we sort them by id. ``Part_Head.ibi4`` holds the
mk blocks (``MkBlocks/MkBlock_NNN`` with Type, Mk, MkType, Count; blocks follow each other in id order).

:func:`open_parts` lists the parts of either an sphcli output folder (``outdir/data/Part_NNNN.h5``) or a folder of
DualSPHysics ``.bi4`` files, so every post tool reads both. Each loaded part carries the case's SPH kernel in
``constants["kernel"]`` (:func:`case_kernel`): the resolved case's ``Kernel`` parameter where ``sph gencase`` output
sits next to the parts, else Wendland -- DualSPHysics's default; ``Part_Head.ibi4`` and the part files do not store
the kernel (their head holds ViscoType and ViscoValue, no kernel).
"""
from __future__ import annotations

import re
import struct
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from sphcli.errors import UserError
from sphcli.io.partio import (TYPE_FIXED, TYPE_FLOATING, TYPE_FLUID, TYPE_MOVING, MkBlock, PartData, list_parts,
                     read_particles)

_SCALAR = {2: ("<i4", 4), 3: ("<i1", 1), 4: ("<u1", 1), 5: ("<i2", 2), 6: ("<u2", 2), 7: ("<i4", 4), 8: ("<u4", 4),
           9: ("<i8", 8), 10: ("<u8", 8), 11: ("<f4", 4), 12: ("<f8", 8),
           20: ("<i4", 12), 21: ("<u4", 12), 22: ("<f4", 12), 23: ("<f8", 24)}
_TYPE_NAMES = {"fixed": TYPE_FIXED, "moving": TYPE_MOVING, "floating": TYPE_FLOATING, "fluid": TYPE_FLUID}


@dataclass
class JItem:
    """One item of a JBinaryData file: named values, named arrays and sub-items."""
    name: str
    values: dict = field(default_factory=dict)
    arrays: dict = field(default_factory=dict)
    items: list = field(default_factory=list)

    def item(self, name: str) -> "JItem | None":
        for it in self.items:
            if it.name == name:
                return it
        return None


class _Reader:
    def __init__(self, path: Path):
        self.path = path
        self.buf = path.read_bytes()
        self.off = 0

    def fail(self, what: str, off: int | None = None):
        raise UserError(f"not a valid DualSPHysics binary file: {what} at byte offset {self.off if off is None else off}",
                        file=str(self.path))

    def take(self, n: int) -> bytes:
        if n < 0 or self.off + n > len(self.buf):
            self.fail(f"truncated (needs {n} more bytes)")
        b = self.buf[self.off:self.off + n]
        self.off += n
        return b

    def u32(self) -> int:
        return struct.unpack("<I", self.take(4))[0]

    def i32(self) -> int:
        return struct.unpack("<i", self.take(4))[0]

    def string(self) -> str:
        n = self.u32()
        if n > 1 << 20:
            self.fail(f"implausible string length {n}", self.off - 4)
        return self.take(n).decode("latin-1")

    def expect(self, tag: str):
        at = self.off
        s = self.string()
        if s != tag:
            self.fail(f"expected marker {tag!r}, found {s[:20]!r}", at)

    def value(self, typ: int):
        if typ == 1:
            return self.string()
        if typ not in _SCALAR:
            self.fail(f"unknown value type {typ}", self.off - 4)
        dt, size = _SCALAR[typ]
        arr = np.frombuffer(self.take(size), dtype=dt)
        if typ == 2:
            return bool(arr[0])
        return arr.copy() if typ >= 20 else arr[0].item()

    def item(self, depth: int = 0) -> JItem:
        if depth > 32:
            self.fail("items nested too deeply")
        self.u32()   # size of the definition
        self.expect("\nITEM\n")
        it = JItem(self.string())
        self.i32(), self.i32()
        self.string(), self.string()
        narrays, nitems, valsize = self.u32(), self.u32(), self.u32()
        if valsize:
            end = self.off + valsize
            self.expect("\nVALUES")
            for _ in range(self.u32()):
                name = self.string()
                it.values[name] = self.value(self.i32())
            if self.off != end:
                self.fail(f"values block of item {it.name!r} ends at {self.off}, expected {end}")
        for _ in range(narrays):
            self.u32()
            self.expect("\nARRAY")
            name = self.string()
            self.i32()
            typ, count, nbytes = self.i32(), self.u32(), self.u32()
            if typ not in _SCALAR or typ == 2:
                self.fail(f"unsupported array type {typ} for {name!r}")
            dt, size = _SCALAR[typ]
            if size * count != nbytes:
                self.fail(f"array {name!r}: {count} values of {size} bytes do not make {nbytes} bytes")
            arr = np.frombuffer(self.take(nbytes), dtype=dt)
            if typ >= 20:
                arr = arr.reshape(count, 3)
            it.arrays[name] = arr
        for _ in range(nitems):
            it.items.append(self.item(depth + 1))
        return it


def read_jbinary(path) -> tuple[str, JItem]:
    """Parse a JBinaryData file; returns (title, root item). Malformed files raise UserError with the offset."""
    path = Path(path)
    if not path.is_file():
        raise UserError("file not found", file=str(path))
    r = _Reader(path)
    head = r.take(64) if len(r.buf) >= 64 else r.fail("file shorter than the 64-byte header", 0)
    title = head[:60].decode("latin-1")
    if not title.startswith("#FileJBD"):
        r.fail("missing '#FileJBD' title", 0)
    if head[61] != 0:
        r.fail("64-bit sizes (si64) are not supported", 61)
    root = r.item()
    return title[8:].strip(), root


def read_head(path) -> tuple[dict, list[MkBlock]]:
    """``Part_Head.ibi4``: (root values, mk blocks with their first id)."""
    _, root = read_jbinary(path)
    blocks = []
    mkb = root.item("MkBlocks")
    begin = 0
    if mkb is not None:
        for b in mkb.items:
            typ = _TYPE_NAMES.get(str(b.values.get("Type", "")).lower())
            if typ is None:
                raise UserError(f"mk block {b.name!r} has unknown type {b.values.get('Type')!r}", file=str(path))
            count = int(b.values.get("Count", 0))
            blocks.append(MkBlock(int(b.values.get("Mk", 0)), typ, int(b.values.get("Begin", begin)), count))
            begin = blocks[-1].begin + count
    return root.values, blocks


def _constants(v: dict, path) -> tuple[dict, dict]:
    try:
        consts = {"dp": float(v["Dp"]), "h": float(v["H"]), "b": float(v["B"]),
                  "rhop0": float(v.get("Rhop0", v.get("RhopZero"))), "gamma": float(v["Gamma"]),
                  "massbound": float(v["MassBound"]), "massfluid": float(v["MassFluid"]),
                  "data2d": bool(v.get("Data2d", False)), "data2dposy": float(v.get("Data2dPosY", 0.0))}
        counts = {"casenp": int(v["CaseNp"]), "casenfixed": int(v["CaseNfixed"]),
                  "casenmoving": int(v["CaseNmoving"]), "casenfloat": int(v["CaseNfloat"]),
                  "casenfluid": int(v["CaseNfluid"])}
    except (KeyError, TypeError) as exc:
        raise UserError(f"case value {exc} missing from the root item", file=str(path)) from None
    return consts, counts


def read_bi4(path, head=None) -> PartData:
    """One DualSPHysics part file as PartData (sorted by id). ``head`` is Part_Head.ibi4 (default: next to it)."""
    path = Path(path)
    _, root = read_jbinary(path)
    consts, counts = _constants(root.values, path)
    part_item = next((it for it in root.items if it.name.upper().startswith("PART")), None)
    if part_item is None:
        raise UserError("no PART_XXXX item in the file", file=str(path))
    a = part_item.arrays
    pos = a.get("Posd", a.get("Pos"))
    for name, arr in (("Idp", a.get("Idp")), ("Pos", pos), ("Vel", a.get("Vel")), ("Rhop", a.get("Rhop"))):
        if arr is None:
            raise UserError(f"array {name} missing from item {part_item.name}", file=str(path))
    n = len(a["Idp"])
    if not (len(pos) == len(a["Vel"]) == len(a["Rhop"]) == n):
        raise UserError(f"arrays of item {part_item.name} have different lengths", file=str(path))
    order = np.argsort(a["Idp"], kind="stable")
    head = Path(head) if head is not None else path.parent / "Part_Head.ibi4"
    mkblocks = read_head(head)[1] if head.is_file() else []
    pv = part_item.values
    m = re.search(r"(\d+)$", part_item.name)
    part = int(pv.get("Cpart", int(m.group(1)) if m else 0))
    return PartData(idp=a["Idp"][order].astype(np.uint32), pos=pos[order].astype(np.float64),
                    vel=a["Vel"][order].astype(np.float32), rhop=a["Rhop"][order].astype(np.float32),
                    time=float(pv.get("TimeStep", 0.0)), part=part, step=int(pv.get("Step", 0)),
                    constants=consts, counts=counts, mkblocks=mkblocks)


def list_bi4(folder) -> list[tuple[int, Path]]:
    out = []
    for p in sorted(Path(folder).glob("Part_*.bi4")):
        m = re.fullmatch(r"Part_(\d+)\.bi4", p.name)
        if m:
            out.append((int(m.group(1)), p))
    return sorted(out)


def case_kernel(path) -> str:
    """Kernel name ("wendland" | "cubic", :data:`solver.config.KERNELS`) of the case whose parts are at ``path`` (an
    outdir, its ``data`` folder or a part file): the resolved case's ``Kernel`` parameter (1 cubic spline, 2 Wendland)
    when the folder holds ``sph gencase`` output, Wendland otherwise (DualSPHysics folders, see the module doc)."""
    from solver.config import KERNELS
    from sphcli.casedef.resolved import load_resolved_case
    path = Path(path)
    folder = path.parent if path.is_file() else path
    if folder.name == "data":
        folder = folder.parent
    try:
        case = load_resolved_case(folder)
    except UserError:             # no gencase output here: a DualSPHysics folder, or bare part files
        return "wendland"
    return KERNELS[int(case.parameters["Kernel"])]


def _with_kernel(load, kernel: str) -> PartData:
    d = load()
    d.constants["kernel"] = kernel
    return d


def open_parts(path, first: int | None = None, last: int | None = None) -> list[tuple[int, callable]]:
    """(part number, loader) pairs for an sphcli outdir (``data/Part_NNNN.h5``), its ``data`` folder, or a folder of
    DualSPHysics ``Part_XXXX.bi4`` files (or a single part file). ``loader()`` returns PartData, with the case's
    kernel in ``constants["kernel"]`` (:func:`case_kernel`).

    Raises UserError when nothing is found or the requested range [first, last] selects no part.
    """
    path = Path(path)
    if not path.exists():
        raise UserError("output folder not found", file=str(path))
    if path.is_file():
        if path.suffix == ".bi4":
            m = re.search(r"(\d+)$", path.stem)
            pairs = [(int(m.group(1)) if m else 0, partial(read_bi4, path))]
        else:
            pairs = [(0, partial(read_particles, path))]
    else:
        h5 = list_parts(path)
        if not h5 and path.name == "data":
            h5 = list_parts(path.parent)
        if h5:
            pairs = [(k, partial(read_particles, p)) for k, p in h5]
        else:
            pairs = [(k, partial(read_bi4, p)) for k, p in list_bi4(path)]
            if not pairs:
                bi = path / "data"
                pairs = [(k, partial(read_bi4, p)) for k, p in list_bi4(bi)] if bi.is_dir() else []
        if not pairs:
            raise UserError("no part files found (expected data/Part_NNNN.h5 or Part_XXXX.bi4)", file=str(path))
    sel = [(k, f) for k, f in pairs if (first is None or k >= first) and (last is None or k <= last)]
    if not sel:
        have = f"{pairs[0][0]}..{pairs[-1][0]}"
        raise UserError(f"no part in the range first={first} last={last} (parts available: {have})", file=str(path))
    kernel = case_kernel(path)
    return [(k, partial(_with_kernel, f, kernel)) for k, f in sel]
