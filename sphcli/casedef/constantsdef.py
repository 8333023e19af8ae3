"""``<casedef><constantsdef>``: the physical constants of a case and GenCase's computed ones.

Elements (DualSPHysics names, ``value`` attribute unless noted; ``auto="true"`` or a missing element means
computed): ``lattice bound= fluid=`` (1 cubic; bound 2, body-centred cubic, in 3D: :mod:`sphcli.gencase.nodes`),
``gravity x y z`` (0,0,-9.81), ``rhop0`` (1000), ``rhopgradient`` (2), ``hswl`` (auto), ``gamma`` (7),
``speedsystem`` (auto), ``coefsound`` (20), ``speedsound`` (auto), ``coefh`` (0.866025) or ``hdp`` (only one of the
two), ``cflnumber`` (0.2), and the computed ``h``, ``b``, ``massbound``, ``massfluid`` (a user value with
``auto="false"`` overrides them, as in GenCase). ``eps`` is accepted and ignored: DualSPHysics deprecated it and its
solver does not use it.

Computed exactly as GenCase does (dim = 2 in 2D, 3 in 3D):

* h = coefh * sqrt(dim) * dp, or h = hdp * dp
* hswl (auto) = vertical extent of the fluid particles (max z - min z)
* speedsystem = sqrt(|g| hswl); speedsound = max(coefsound * speedsystem, 10 sqrt(|g| hswl))
* B = speedsound^2 rhop0 / gamma; massbound = massfluid = rhop0 dp^dim
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace

import numpy as np

from sphcli.errors import NotSupportedError
from sphcli.io.partio import CONSTANT_KEYS
from sphcli.casedef.xmlutil import Ctx, children

KNOWN = {"lattice", "gravity", "rhop0", "rhopgradient", "hswl", "gamma", "speedsystem", "coefsound", "speedsound",
         "coefh", "hdp", "cflnumber", "h", "b", "massbound", "massfluid", "eps"}
DEFAULT_COEFH = 0.866025
MAX_GRAVITY = 1e4          # m/s^2: a sanity bound (centrifuge models reach ~100 g), so |g|^2 never overflows


@dataclass
class ConstantsDef:
    gravity: tuple = (0.0, 0.0, -9.81)
    rhop0: float = 1000.0
    rhopgradient: int = 2
    rhopgradient_bound: bool = False    # sphcli extension: hydrostatic density for boundary particles too
    gamma: float = 7.0
    coefsound: float = 20.0
    coefh: float | None = None          # None: hdp given, or neither (then DEFAULT_COEFH)
    hdp: float | None = None
    cflnumber: float = 0.2
    lattice_bound: int = 1              # 1 cubic; 2 body-centred cubic (GenCase's bcc, boundaries of 3D cases)
    # user values for the auto quantities (None = auto)
    given: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)   # element name -> source line, for later messages

    def compute(self, dp: float, data2d: bool, hswl_auto: float | None) -> dict:
        """All constants GenCase writes, plus cs0/hswl/coefh/speedsystem used by the solver and post tools."""
        dim = 2 if data2d else 3
        if self.hdp is not None:
            h = self.hdp * dp
            coefh = h / (math.sqrt(dim) * dp)
        else:
            coefh = DEFAULT_COEFH if self.coefh is None else self.coefh
            h = coefh * math.sqrt(dim) * dp
        h = self.given.get("h", h)
        g = math.sqrt(sum(c * c for c in self.gravity))
        hswl = self.given.get("hswl", hswl_auto if hswl_auto is not None else 0.0)
        speedsystem = self.given.get("speedsystem", math.sqrt(g * hswl))
        speedsound = self.given.get("speedsound", max(self.coefsound * speedsystem, 10.0 * math.sqrt(g * hswl)))
        b = self.given.get("b", speedsound * speedsound * self.rhop0 / self.gamma)
        mass = self.rhop0 * dp ** dim
        return {
            "dp": dp, "h": h, "coefh": coefh, "hdp": self.hdp, "b": b, "cs0": speedsound, "speedsystem": speedsystem,
            "coefsound": self.coefsound, "hswl": hswl, "rhop0": self.rhop0, "gamma": self.gamma,
            "gravity": tuple(self.gravity), "cflnumber": self.cflnumber, "rhopgradient": self.rhopgradient,
            "rhopgradient_bound": self.rhopgradient_bound,
            "massbound": self.given.get("massbound", mass), "massfluid": self.given.get("massfluid", mass),
            "data2d": bool(data2d),
        }


@dataclass(frozen=True)
class CaseConstants(Mapping):
    """The constants of a generated case: the one source the run, the motion checks, the in-run gauges and the part
    files' attributes take them from (gencase computes them, ``<execution><constants>`` of the resolved case holds
    them). Attributes, or read-only mapping access (``c["dp"]``) for the post tools' dict habits. ``cs0`` is the
    speed of sound (``speedsound``)."""
    dp: float
    h: float
    b: float
    cs0: float
    rhop0: float
    gamma: float
    gravity: tuple
    cflnumber: float
    massbound: float
    massfluid: float
    data2d: bool
    data2dposy: float
    coefh: float
    hswl: float | None

    @classmethod
    def from_computed(cls, c: dict, data2dposy: float) -> "CaseConstants":
        """From :meth:`ConstantsDef.compute`'s dict (gencase)."""
        return cls(**{f.name: c[f.name] for f in fields(cls) if f.name != "data2dposy"},
                   data2dposy=float(data2dposy))

    @property
    def gravity_abs(self) -> float:
        return gravity_abs(self.gravity)

    def part_attributes(self) -> dict:
        """The constants attributes of a particle file: floats, and data2d as 0/1 (what post tools read)."""
        out = {k: float(getattr(self, k)) for k in CONSTANT_KEYS}
        out["data2d"] = int(bool(self.data2d))
        return out

    def replace(self, **changes) -> "CaseConstants":
        return replace(self, **changes)

    # read-only mapping
    def __getitem__(self, key):
        if key not in self._names():
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self):
        return iter(self._names())

    def __len__(self):
        return len(self._names())

    @classmethod
    def _names(cls):
        return [f.name for f in fields(cls)]


def parse_constantsdef(elem, ctx: Ctx) -> ConstantsDef:
    cd = ConstantsDef()
    if elem is None:
        return cd
    ctx.check_children(elem, KNOWN)
    seen = {}
    for c in children(elem):
        if c.tag in seen:
            raise ctx.error(c, f"<{c.tag}> given twice in <constantsdef> (first at line {seen[c.tag]})")
        seen[c.tag] = c.sourceline
        cd.lines[c.tag] = c.sourceline
        tag = c.tag
        if tag == "lattice":
            v = ctx.int_attr(c, "fluid", 1)
            if v != 1:
                raise ctx.error(c, f"lattice fluid={v} is not supported yet (only 1, cubic)", NotSupportedError)
            v = ctx.int_attr(c, "bound", 1)
            if v not in (1, 2):
                raise ctx.error(c, f"lattice bound={v}: GenCase's lattices are 1 (cubic) and 2 (body-centred cubic)")
            cd.lattice_bound = v
        elif tag == "gravity":
            cd.gravity = ctx.point(c)
            if math.hypot(*cd.gravity) > MAX_GRAVITY:
                raise ctx.error(c, f"|gravity| = {math.hypot(*cd.gravity):.3g} m/s^2 is beyond {MAX_GRAVITY:g} "
                                   f"m/s^2 (about 1000 g): give gravity in m/s^2, e.g. z=\"-9.81\"")
        elif tag == "rhopgradient":
            cd.rhopgradient = ctx.int_attr(c, "value", 2)
            cd.rhopgradient_bound = ctx.bool_attr(c, "bound", False)
            if cd.rhopgradient not in (1, 2, 3):
                raise ctx.error(c, f"rhopgradient must be 1 (rhop0), 2 (water column) or 3 (max water height), "
                                   f"got {cd.rhopgradient}")
        elif tag in ("rhop0", "gamma", "coefsound", "cflnumber", "coefh", "hdp"):
            v = ctx.float_attr(c, "value", required=True)
            if v <= 0:
                raise ctx.error(c, f"{tag} must be positive, got {v:g}")
            setattr(cd, tag, v)
        elif tag in ("hswl", "speedsystem", "speedsound", "h", "b", "massbound", "massfluid"):
            if not ctx.bool_attr(c, "auto", False):
                v = ctx.float_attr(c, "value", required=True)
                if v <= 0 and tag != "hswl":
                    raise ctx.error(c, f"{tag} must be positive, got {v:g} (or use auto=\"true\")")
                cd.given[tag] = v
        # eps: deprecated in DualSPHysics and unused by its solver: accepted, ignored on purpose.
    if cd.coefh is not None and cd.hdp is not None:
        raise ctx.error(elem, f"give only one of <coefh> (line {cd.lines['coefh']}) and <hdp> "
                              f"(line {cd.lines['hdp']}) to set h")
    return cd


def gravity_abs(gravity) -> float:
    """|g| as the run computes it (numpy's norm: the wave paddles' g, bit for bit)."""
    with np.errstate(over="ignore"):
        return float(np.linalg.norm(np.asarray(gravity, dtype=float)))


def hydrostatic_density(z_depth, rhop0: float, g: float, b: float, gamma: float):
    """Tait density at a depth below the free surface: rho0 (1 + rho0 g depth / B)^(1/gamma)."""
    return rhop0 * (1.0 + rhop0 * g * z_depth / b) ** (1.0 / gamma)
