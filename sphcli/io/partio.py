"""Particle files in HDF5 (h5py): the initial particles written by gencase and the part files written by the run.

Layout (every file is self-describing, so post tools need nothing else):

``<Case>.h5`` (gencase) and ``data/Part_NNNN.h5`` (run) hold

* datasets ``idp`` (uint32), ``pos`` (float64, n x 3), ``vel`` (n x 3), ``rhop`` (n); optional datasets only for
  features the scene has (``normal`` for mDBC, ...). Rows are sorted by ``idp``.
* attributes ``time``, ``part``, ``step``, the case constants (``dp``, ``h``, ``b``, ``rhop0``, ``gamma``,
  ``massbound``, ``massfluid``, ``data2d``, ``data2dposy``) and the particle blocks:
  ``casenp, casenfixed, casenmoving, casenfloat, casenfluid`` and ``mkblock_mk/type/begin/count``.

As in DualSPHysics, ids are numbered fixed boundary first, then moving, then floating, then fluid, so a particle's
type follows from its id. Type codes: 0 fixed, 1 moving, 2 floating, 3 fluid.

Damage is found, never read as numbers: files are written in HDF5's latest format (its metadata carries checksums)
with a Fletcher-32 checksum on every array (:data:`H5_CHECKED`), and :func:`read_particles` checks sizes and finite
values, so a truncated, overwritten or edited file raises :class:`~sphcli.errors.DamagedFileError` naming it. (In
HDF5's default format about half of single-byte overwrites of a small part file were read back silently as other
numbers; with checksums none.)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numba as nb
import numpy as np

from solver.terms.eos import tait_pressure

from sphcli.errors import DamagedFileError, UserError
from sphcli.io.atomic import atomic_path

TYPE_FIXED, TYPE_MOVING, TYPE_FLOATING, TYPE_FLUID = 0, 1, 2, 3
TYPE_NAMES = {TYPE_FIXED: "fixed", TYPE_MOVING: "moving", TYPE_FLOATING: "floating", TYPE_FLUID: "fluid"}
CONSTANT_KEYS = ("dp", "h", "b", "rhop0", "gamma", "massbound", "massfluid", "data2d", "data2dposy")
# written by a periodic run only: the low side and the length of the periodic domain per axis (0: not periodic),
# so the post tools see the particles across a periodic side (sphcli.measure.kernel.periodic_images)
PERIODIC_KEYS = ("periodic_lo", "period", "period_incz")   # period_incz: XPeriodicIncZ, YPeriodicIncZ
COUNT_KEYS = ("casenp", "casenfixed", "casenmoving", "casenfloat", "casenfluid")


@dataclass
class MkBlock:
    mk: int
    type: int       # TYPE_* code
    begin: int      # first id
    count: int


@dataclass
class PartData:
    """One snapshot of the particles (sorted by id)."""
    idp: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    rhop: np.ndarray
    time: float = 0.0
    part: int = 0
    step: int = 0
    constants: dict = field(default_factory=dict)
    counts: dict = field(default_factory=dict)
    mkblocks: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)     # optional per-particle arrays (normal, ...)

    @property
    def n(self) -> int:
        return len(self.idp)

    def type_of_ids(self, idp: np.ndarray | None = None) -> np.ndarray:
        """Type code per particle from its id (DualSPHysics's numbering)."""
        idp = self.idp if idp is None else idp
        c = self.counts
        edges = np.cumsum([c["casenfixed"], c["casenmoving"], c["casenfloat"]])
        return np.searchsorted(edges, idp, side="right").astype(np.uint8)

    @property
    def type(self) -> np.ndarray:
        return self.type_of_ids()

    @property
    def mk(self) -> np.ndarray:
        mk = np.zeros(self.n, dtype=np.int32)
        for b in self.mkblocks:
            sel = (self.idp >= b.begin) & (self.idp < b.begin + b.count)
            mk[sel] = b.mk
        return mk

    def pressure(self) -> np.ndarray:
        """Tait equation of state p = B((rho/rho0)^gamma - 1), the solver's (:func:`tait_pressures`)."""
        return tait_pressures(self.rhop, self.constants)

    def mass(self) -> np.ndarray:
        fluid = self.type == TYPE_FLUID
        return np.where(fluid, self.constants["massfluid"], self.constants["massbound"])


def tait_pressures(rho, constants: dict) -> np.ndarray:
    """p = B((rho/rho0)^gamma - 1) of each density (float64), through the solver's
    :func:`solver.terms.eos.tait_pressure`, so that post tools get the pressure the run computed for that density.
    ``constants`` holds b, rhop0 and gamma (as :attr:`PartData.constants`)."""
    rho = np.ascontiguousarray(rho, dtype=np.float64)
    return _tait_array(rho.ravel(), float(constants["b"]), 1.0 / float(constants["rhop0"]),
                       float(constants["gamma"])).reshape(rho.shape)


@nb.njit(cache=True)
def _tait_array(rho, b, inv_rhop0, gamma):
    out = np.empty(rho.shape[0])
    for i in range(rho.shape[0]):
        out[i] = tait_pressure(rho[i], b, inv_rhop0, gamma)
    return out


def create_checked(f, name: str, data) -> None:
    """A dataset with a Fletcher-32 checksum (chunked), so that overwritten bytes fail the read; 0-d values and empty
    arrays cannot be chunked and are stored plain."""
    data = np.asarray(data)
    if data.ndim and data.size:
        f.create_dataset(name, data=data, chunks=True, fletcher32=True)
    else:
        f.create_dataset(name, data=data)


#: rows per block when a part file's arrays are written in particle-id order (:func:`_create_checked_in_order`)
WRITE_BLOCK = 1 << 11


@nb.njit(cache=True)
def _ids_in_order(idp, order):
    """order[:m] = the indices that sort the unique non-negative ids ``idp`` (``order``: int32, max id + 1 long,
    the id -> index table first, compacted in place); returns m, which is len(idp) unless ids repeat."""
    order[:] = -1
    for k in range(len(idp)):
        order[idp[k]] = k
    m = 0
    for v in range(len(order)):
        if order[v] >= 0:
            order[m] = order[v]
            m += 1
    return m


def id_order(idp) -> np.ndarray:
    """The stable argsort of unique particle ids, as int32 (4 B per id: np.argsort's int64 index was the largest
    array of a part write); numpy's argsort for ids that repeat, are negative or do not fit."""
    idp = np.asarray(idp)
    if len(idp) == 0 or idp.min() < 0 or idp.max() >= np.iinfo(np.int32).max or idp.max() >= 4 * len(idp) + 1024:
        return np.argsort(idp, kind="stable")
    order = np.empty(int(idp.max()) + 1, dtype=np.int32)
    m = _ids_in_order(idp, order)
    if m != len(idp):
        return np.argsort(idp, kind="stable")
    return order[:m]


def _create_checked_in_order(f, name: str, src, order, dtype) -> None:
    """``create_checked(f, name, src[order].astype(dtype))`` block by block: the write needs WRITE_BLOCK rows of
    scratch, not two copies of the array (issue 11: a run's peak memory per particle is its part write)."""
    src = np.asarray(src)
    n = len(order)
    if n == 0:
        create_checked(f, name, src[order].astype(dtype))
        return
    ds = f.create_dataset(name, shape=(n,) + src.shape[1:], dtype=dtype, chunks=True, fletcher32=True)
    for k0 in range(0, n, WRITE_BLOCK):
        k1 = min(n, k0 + WRITE_BLOCK)
        ds[k0:k1] = src[order[k0:k1]].astype(dtype, copy=False)


def h5_create(path):
    """An HDF5 file for writing in the latest format (checksummed metadata); see :func:`create_checked`."""
    return h5py.File(path, "w", libver="latest")


def write_particles(path, data: PartData, vel_dtype=np.float32, rhop_dtype=np.float32) -> None:
    """Write a snapshot atomically (temporary name, then rename), with checksums (:func:`create_checked`)."""
    order = id_order(data.idp)
    with atomic_path(path) as tmp:
        with h5_create(tmp) as f:
            _create_checked_in_order(f, "idp", data.idp, order, np.uint32)
            _create_checked_in_order(f, "pos", data.pos, order, np.float64)
            _create_checked_in_order(f, "vel", data.vel, order, vel_dtype)
            _create_checked_in_order(f, "rhop", data.rhop, order, rhop_dtype)
            for name, arr in data.extra.items():
                arr = np.asarray(arr)
                _create_checked_in_order(f, name, arr, order, arr.dtype)
            f.attrs["time"] = float(data.time)
            f.attrs["part"] = int(data.part)
            f.attrs["step"] = int(data.step)
            for k in CONSTANT_KEYS + PERIODIC_KEYS:
                if k in data.constants:
                    f.attrs[k] = data.constants[k]
            for k in COUNT_KEYS:
                f.attrs[k] = int(data.counts.get(k, 0))
            f.attrs["mkblock_mk"] = np.array([b.mk for b in data.mkblocks], dtype=np.int32)
            f.attrs["mkblock_type"] = np.array([b.type for b in data.mkblocks], dtype=np.int32)
            f.attrs["mkblock_begin"] = np.array([b.begin for b in data.mkblocks], dtype=np.int64)
            f.attrs["mkblock_count"] = np.array([b.count for b in data.mkblocks], dtype=np.int64)


def h5_reason(exc: BaseException) -> str:
    """HDF5's reason in a few words: ``Unable to synchronously open file (truncated file: eof = 96...)`` gives
    ``truncated file: eof = 96...``; a missing item gives its name."""
    text = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
    inner = text[text.find("(") + 1:text.rfind(")")] if "(" in text and text.endswith(")") else text
    inner = " ".join(inner.split())
    return inner if len(inner) <= 100 else inner[:97] + "..."


def read_particles(path) -> PartData:
    """Read a particle file; a file that is missing, truncated, overwritten, or holds arrays of the wrong size or
    NaN values raises :class:`~sphcli.errors.DamagedFileError` naming it (never a traceback, never wrong numbers)."""
    path = Path(path)
    if not path.is_file():
        raise UserError("particle file not found", file=str(path))
    try:
        with h5py.File(path, "r") as f:
            a = f.attrs
            extra = {k: f[k][()] for k in f.keys() if k not in ("idp", "pos", "vel", "rhop")}
            mkblocks = [MkBlock(int(m), int(t), int(b), int(c)) for m, t, b, c in
                        zip(a["mkblock_mk"], a["mkblock_type"], a["mkblock_begin"], a["mkblock_count"])]
            data = PartData(
                idp=f["idp"][()], pos=f["pos"][()], vel=f["vel"][()], rhop=f["rhop"][()],
                time=float(a["time"]), part=int(a["part"]), step=int(a["step"]),
                constants={**{k: (a[k].item() if hasattr(a[k], "item") else a[k]) for k in CONSTANT_KEYS if k in a},
                           **{k: tuple(float(x) for x in a[k]) for k in PERIODIC_KEYS if k in a}},
                counts={k: int(a[k]) for k in COUNT_KEYS},
                mkblocks=mkblocks, extra=extra)
    except KeyError as exc:
        raise DamagedFileError(f"not a complete particle file: {h5_reason(exc)} is missing; the file is damaged "
                               f"(delete it, or write it again)", file=str(path)) from None
    except (OSError, ValueError, TypeError, IndexError, RuntimeError) as exc:
        raise DamagedFileError(f"not a readable particle file ({h5_reason(exc)}); the file is truncated or damaged "
                               f"(delete it, or write it again)", file=str(path)) from None
    problem = particle_problem(data)
    if problem:
        raise DamagedFileError(f"{problem}; the file is damaged (delete it, or write it again)", file=str(path))
    return data


def particle_problem(data: PartData) -> str | None:
    """What makes a snapshot unusable (arrays of different lengths or shapes, non-finite values, ids beyond the
    case's count), or None. The run never writes such a file: it stops on NaN before writing."""
    n = len(data.idp)
    if data.idp.ndim != 1 or not np.issubdtype(data.idp.dtype, np.integer):
        return f"idp has shape {data.idp.shape} and type {data.idp.dtype}, expected n integers"
    for name, arr, shape in (("pos", data.pos, (n, 3)), ("vel", data.vel, (n, 3)), ("rhop", data.rhop, (n,))):
        if arr.shape != shape:
            return f"{name} has shape {arr.shape}, expected {shape} for {n} particles"
        if not np.issubdtype(arr.dtype, np.floating):
            return f"{name} holds {arr.dtype} values, expected floating point"
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        if bad:
            return f"{name} holds {bad} NaN or infinite value(s)"
    for name, arr in data.extra.items():
        if getattr(arr, "ndim", 0) and len(arr) != n:
            return f"{name} has {len(arr)} rows, expected {n}"
    casenp = data.counts.get("casenp", 0)
    if n and casenp and (n > casenp or int(data.idp.max()) >= casenp):
        return f"{n} particles with ids up to {int(data.idp.max())}, but the case has {casenp} (casenp)"
    if not np.isfinite(data.time):
        return f"time is {data.time}"
    return None


def part_path(outdir, part: int) -> Path:
    return Path(outdir) / "data" / f"Part_{part:04d}.h5"


def list_parts(outdir) -> list[tuple[int, Path]]:
    """Complete part files in ``outdir/data`` (temporary files are never matched), sorted by number."""
    out = []
    for p in sorted((Path(outdir) / "data").glob("Part_[0-9][0-9][0-9][0-9].h5")):
        out.append((int(p.stem.split("_")[1]), p))
    return out
