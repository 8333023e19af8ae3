"""``<execution><parameters>``: every ``<parameter key value/>`` DualSPHysics reads, typed, with its default; and
``<simulationdomain>``.

The table lists the keys of DualSPHysics 5.x's solver (``JSph::LoadConfigParameters``) with the default its solver
applies; ``None`` as default means "not set" (the key only matters when present: periodic boundaries, deprecated
domain keys...). An unknown key is an error naming the nearest known key; keys starting with ``_`` are commented out
(DualSPHysics convention) and ignored. ``TimeMax``, ``TimeOut`` and ``Visco`` are required.

``<simulationdomain><posmin x y z/><posmax x y z/></simulationdomain>`` values, per axis, as DualSPHysics parses
them: ``default`` (the particle extent), ``default - 0.5`` / ``default + 0.5`` (a distance beyond it),
``default - 10%`` / ``default + 50%`` (a percentage of the particle extent in that axis), or a number (a fixed
position). posmin only takes ``-`` and posmax only ``+`` (DualSPHysics rejects the other sign).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from sphcli.casedef.xmlutil import Ctx, children, nearest

INT, FLOAT, STR, BOOL = "int", "float", "str", "bool"


@dataclass(frozen=True)
class ParamSpec:
    type: str
    default: object
    choices: tuple | None = None
    required: bool = False
    deprecated: bool = False


PARAMETERS: dict[str, ParamSpec] = {
    # output
    "SavePosDouble": ParamSpec(INT, 0, (0, 1)),
    "SaveExtraParts": ParamSpec(STR, ""),
    "PosDouble": ParamSpec(INT, None, deprecated=True),
    "FtSaveAce": ParamSpec(INT, 0),
    "FtSaveMotion": ParamSpec(FLOAT, -1.0),
    # boundary conditions
    "Boundary": ParamSpec(INT, 1, (1, 2)),
    "BoundaryMethod": ParamSpec(INT, 1, (1, 2)),   # DualSPHysics 5.0's name: 1 DBC; 2 (Adami ghost) refused
    "SlipMode": ParamSpec(INT, 1, (1, 2, 3)),
    "NoPenetration": ParamSpec(BOOL, False),
    "MdbcThreshold": ParamSpec(FLOAT, 0.0),
    "MdbcFastSingle": ParamSpec(INT, 1, (0, 1)),
    # time integration, kernel, viscosity
    "StepAlgorithm": ParamSpec(INT, 1, (1, 2)),
    "VerletSteps": ParamSpec(INT, 40),
    "Kernel": ParamSpec(INT, 2, (1, 2)),
    "ViscoTreatment": ParamSpec(INT, 1, (1, 2, 3)),
    "Visco": ParamSpec(FLOAT, None, required=True),
    "ViscoBoundFactor": ParamSpec(FLOAT, 1.0),
    "ViscoTime": ParamSpec(STR, ""),
    # density diffusion
    "DensityDT": ParamSpec(INT, 0, (0, 1, 2, 3)),
    "DensityDTvalue": ParamSpec(FLOAT, 0.1),
    "DeltaSPH": ParamSpec(FLOAT, None, deprecated=True),
    # shifting
    "Shifting": ParamSpec(INT, 0, (0, 1, 2, 3, 4)),
    "ShiftCoef": ParamSpec(FLOAT, -2.0),
    "ShiftTFS": ParamSpec(FLOAT, 0.0),
    "ShiftAdvCoef": ParamSpec(FLOAT, -0.01),
    "ShiftAdvALE": ParamSpec(BOOL, False),
    "ShiftAdvNCPress": ParamSpec(BOOL, False),
    "DivCleanKp": ParamSpec(FLOAT, 0.0),
    # floating bodies
    "RigidAlgorithm": ParamSpec(INT, 1, (0, 1, 2, 3)),
    "FtPause": ParamSpec(FLOAT, 0.0),
    "FtIgnoreRadius": ParamSpec(INT, 0, (0, 1)),
    # time step
    "CoefDtMin": ParamSpec(FLOAT, 0.05),
    "DtIni": ParamSpec(FLOAT, 0.0),
    "DtMin": ParamSpec(FLOAT, 0.0),
    "DtFixed": ParamSpec(FLOAT, 0.0),
    "DtFixedFile": ParamSpec(STR, "NONE"),
    "DtAllParticles": ParamSpec(INT, 0, (0, 1)),
    # simulated time and output
    "TimeMax": ParamSpec(FLOAT, None, required=True),
    "TimeOut": ParamSpec(FLOAT, None, required=True),
    "TimeOutExtra": ParamSpec(FLOAT, -1.0),
    # particle exclusion
    "PartsOutMax": ParamSpec(FLOAT, 1.0, deprecated=True),
    "MinFluidStop": ParamSpec(FLOAT, 0.0),
    "WrnPartsOut": ParamSpec(INT, 1, (0, 1)),
    "RhopOutMin": ParamSpec(FLOAT, 700.0),
    "RhopOutMax": ParamSpec(FLOAT, 1300.0),
    # periodic boundaries (only their presence matters)
    "XPeriodicIncY": ParamSpec(FLOAT, None), "XPeriodicIncZ": ParamSpec(FLOAT, None),
    "YPeriodicIncX": ParamSpec(FLOAT, None), "YPeriodicIncZ": ParamSpec(FLOAT, None),
    "ZPeriodicIncX": ParamSpec(FLOAT, None), "ZPeriodicIncY": ParamSpec(FLOAT, None),
    "XYPeriodic": ParamSpec(FLOAT, None), "XZPeriodic": ParamSpec(FLOAT, None), "YZPeriodic": ParamSpec(FLOAT, None),
    # deprecated domain keys (DualSPHysics refuses them together with <simulationdomain>)
    "IncZ": ParamSpec(FLOAT, 0.0, deprecated=True),
    "DomainFixed": ParamSpec(STR, None, deprecated=True),
    **{f"DomainFixed{a}{m}": ParamSpec(FLOAT, None, deprecated=True) for a in "XYZ" for m in ("min", "max")},
}


def defaults() -> dict:
    return {k: s.default for k, s in PARAMETERS.items()}


def _typed(ctx: Ctx, elem, key: str, spec: ParamSpec, text: str):
    if spec.type == STR:
        return text
    if spec.type == BOOL:
        t = text.strip().lower()
        if t in ("true", "1"):
            return True
        if t in ("false", "0"):
            return False
        raise ctx.error(elem, f"parameter {key}: value \"{text}\" must be true/false or 1/0")
    v = ctx.number(elem, key, text)
    if spec.type == INT:
        if v != int(v):
            raise ctx.error(elem, f"parameter {key}: value \"{text}\" must be an integer")
        v = int(v)
    if spec.choices and v not in spec.choices:
        raise ctx.error(elem, f"parameter {key}: value {v} is not one of {', '.join(map(str, spec.choices))}")
    return v


def parse_parameters(elem, ctx: Ctx, *, require: bool = True):
    """Return (parameters dict with defaults applied, DomainSpec)."""
    values = defaults()
    lines: dict[str, int] = {}
    elems: dict[str, object] = {}
    domain = DomainSpec()
    if elem is not None:
        for c in children(elem):
            if c.tag == "simulationdomain":
                domain = parse_simulationdomain(c, ctx)
                continue
            if c.tag != "parameter":
                raise ctx.error(c, f"unknown element <{c.tag}> in <parameters> "
                                   f"(expected <parameter key=... value=...> or <simulationdomain>)")
            key = c.get("key")
            if key is None:
                raise ctx.error(c, "missing attribute 'key'")
            if key.startswith(("_", "#")):
                continue            # switched off: DualSPHysics's conventions ("_Key" and "#Key")
            spec = PARAMETERS.get(key)
            if spec is None:
                raise ctx.error(c, f"unknown parameter {key!r}{nearest(key, PARAMETERS)}")
            if key in lines:
                raise ctx.error(c, f"parameter {key} given twice (first at line {lines[key]})")
            text = c.get("value")
            if text is None:
                raise ctx.error(c, f"parameter {key}: missing attribute 'value'")
            values[key] = _typed(ctx, c, key, spec, text)
            lines[key] = c.sourceline
            elems[key] = c
    if require:
        missing = [k for k, s in PARAMETERS.items() if s.required and k not in lines]
        if missing:
            where = elem if elem is not None else None
            raise ctx.error(where, "missing required parameter" + ("s " if len(missing) > 1 else " ")
                            + ", ".join(missing) + " in <execution><parameters>")
    for k in ("TimeMax", "TimeOut"):
        if k in lines and values[k] <= 0:
            raise ctx.error(elem, f"parameter {k} must be positive (line {lines[k]})")
    _check_ranges(values, elems, ctx)
    return values, domain


#: the keys that make each axis periodic (the presence of a key matters; an Inc key's value is the offset across)
PERIODIC_AXIS_KEYS = ({"XPeriodicIncY", "XPeriodicIncZ", "XYPeriodic", "XZPeriodic"},
                      {"YPeriodicIncX", "YPeriodicIncZ", "XYPeriodic", "YZPeriodic"},
                      {"ZPeriodicIncX", "ZPeriodicIncY", "XZPeriodic", "YZPeriodic"})


def periodic_axes(params: dict) -> tuple:
    """(x, y, z) periodic flags from DualSPHysics's keys (:data:`PERIODIC_AXIS_KEYS`)."""
    given = {k for k in PERIODIC_KEYS if params.get(k) is not None}
    return tuple(bool(given & keys) for keys in PERIODIC_AXIS_KEYS)


PERIODIC_KEYS = ("XPeriodicIncY", "XPeriodicIncZ", "YPeriodicIncX", "YPeriodicIncZ", "ZPeriodicIncX", "ZPeriodicIncY",
                 "XYPeriodic", "XZPeriodic", "YZPeriodic")


def _not_supported(values: dict, elems: dict, ctx: Ctx) -> None:
    """Parameters whose DualSPHysics meaning sphcli does not implement yet, refused by name when they would change
    the run (never ignored): periodic boundaries in z or with an offset along the other horizontal axis
    (XPeriodicIncY, YPeriodicIncX), NoPenetration, ViscoTime, DtFixedFile, IncZ."""
    from sphcli.errors import NotSupportedError
    for key in PERIODIC_KEYS:
        if key not in elems:
            continue
        if key in PERIODIC_AXIS_KEYS[2]:
            raise ctx.error(elems[key], f"parameter {key}: periodic boundaries in z are not supported yet (x and y "
                                        f"are)", NotSupportedError)
        if values[key] != 0.0 and key in ("XPeriodicIncY", "YPeriodicIncX"):
            raise ctx.error(elems[key], f"parameter {key} = {values[key]:g}: periodic boundaries with an offset "
                                        f"along the other horizontal axis are not supported yet (only 0; a z "
                                        f"offset, XPeriodicIncZ / YPeriodicIncZ, is)", NotSupportedError)
    checks = (("NoPenetration", lambda v: bool(v), "the mDBC no-penetration correction"),
              ("BoundaryMethod", lambda v: int(v) != 1, "BoundaryMethod 2 (ghost-particle boundaries, Adami et al. "
                                                        "2012)"),
              ("ViscoTime", lambda v: bool(str(v).strip()), "a viscosity varying in time from a file"),
              ("DtFixedFile", lambda v: str(v).strip().upper() not in ("", "NONE"), "time steps read from a file"),
              ("IncZ", lambda v: float(v) != 0.0, "the deprecated domain increase IncZ (use <simulationdomain>)"))
    for key, active, what in checks:
        if key in elems and active(values[key]):
            raise ctx.error(elems[key], f"parameter {key} = {values[key]!r}: {what} is not supported yet",
                            NotSupportedError)


def _check_ranges(values: dict, elems: dict, ctx: Ctx) -> None:
    """Values that cannot work, refused where they are read (the run would stop at once, or never)."""
    _not_supported(values, elems, ctx)
    lo, hi = values["RhopOutMin"], values["RhopOutMax"]
    if not lo < hi:
        where = elems.get("RhopOutMax", elems.get("RhopOutMin"))
        raise ctx.error(where, f"RhopOutMin ({lo:g}) must be below RhopOutMax ({hi:g}): fluid particles whose "
                               f"density leaves [RhopOutMin, RhopOutMax] are excluded, so every one would be")
    if "VerletSteps" in elems and values["VerletSteps"] < 1:
        raise ctx.error(elems["VerletSteps"], f"parameter VerletSteps must be at least 1 (an Euler step every N "
                                              f"Verlet steps), got {values['VerletSteps']}")
    for key in ("Visco", "ViscoBoundFactor", "DensityDTvalue", "CoefDtMin", "DtIni", "DtMin", "DtFixed"):
        v = values.get(key)
        if key in elems and v is not None and v < 0:
            raise ctx.error(elems[key], f"parameter {key} must not be negative, got {v:g}")


# ---------------------------------------------------------------------------------------------------------------
# <simulationdomain>

_DEF_RE = re.compile(r"^default([+-])(.+?)(%?)$")


@dataclass(frozen=True)
class AxisSpec:
    mode: str = "default"     # default | offset | percent | fixed
    value: float = 0.0
    text: str = "default"

    def resolve(self, vmin: float, vmax: float, is_min: bool) -> float:
        base = vmin if is_min else vmax
        sign = -1.0 if is_min else 1.0
        if self.mode == "default":
            return base
        if self.mode == "offset":
            return base + sign * self.value
        if self.mode == "percent":
            return base + sign * (vmax - vmin) * self.value / 100.0
        return self.value


@dataclass(frozen=True)
class DomainSpec:
    posmin: tuple = (AxisSpec(), AxisSpec(), AxisSpec())
    posmax: tuple = (AxisSpec(), AxisSpec(), AxisSpec())
    lines: tuple = (None, None)       # source lines of <posmin> and <posmax> (for gencase's domain check)

    def resolve(self, pmin, pmax):
        lo = tuple(self.posmin[i].resolve(pmin[i], pmax[i], True) for i in range(3))
        hi = tuple(self.posmax[i].resolve(pmin[i], pmax[i], False) for i in range(3))
        return lo, hi


def _axis(ctx: Ctx, elem, name: str, axis: str) -> AxisSpec:
    raw = elem.get(axis, "default")
    v = re.sub(r"\s+", "", raw).lower()
    is_min = name == "posmin"
    if v == "default":
        return AxisSpec()
    m = _DEF_RE.match(v)
    if m:
        sign, num, prc = m.groups()
        if (is_min and sign == "+") or (not is_min and sign == "-"):
            raise ctx.error(elem, f"{name}.{axis}=\"{raw}\": {name} only takes 'default {'-' if is_min else '+'} "
                                  f"X' (the domain can only grow beyond the particles)")
        try:
            val = float(num)
        except ValueError:
            raise ctx.error(elem, f"{name}.{axis}=\"{raw}\" is not 'default', 'default {sign} X', "
                                  f"'default {sign} X%' or a number") from None
        if not (math.isfinite(val) and val >= 0):
            raise ctx.error(elem, f"{name}.{axis}=\"{raw}\": X must be a finite number >= 0 (the domain can only "
                                  f"grow beyond the particles)")
        return AxisSpec("percent" if prc else "offset", val, raw)
    if "default" in v or "%" in v:
        raise ctx.error(elem, f"{name}.{axis}=\"{raw}\" is not 'default', 'default - X', 'default + X%' or a number")
    return AxisSpec("fixed", ctx.number(elem, f"{name}.{axis}", raw), raw)


def parse_simulationdomain(elem, ctx: Ctx) -> DomainSpec:
    ctx.check_children(elem, {"posmin", "posmax"})
    out, lines = {}, []
    for name in ("posmin", "posmax"):
        e = ctx.child(elem, name)
        out[name] = tuple(_axis(ctx, e, name, a) for a in "xyz") if e is not None else (AxisSpec(),) * 3
        lines.append(e.sourceline if e is not None else elem.sourceline)
    return DomainSpec(out["posmin"], out["posmax"], tuple(lines))
