"""``<execution><special><gauges>``: the in-run gauges of a case, parsed into frozen dataclasses.

DualSPHysics's names. ``<default>`` and each gauge may give the timing: ``computedt value``, ``computetime start
end``, ``output value``, ``outputdt value``, ``outputtime start end`` (``savevtkpart`` is accepted and ignored: we
write no gauge VTK). A value a gauge does not give comes from ``<default>``, and one neither gives from the run:
computedt and outputdt TimeOut, the time ranges the whole run, output false (see :mod:`sphcli.measure.inrun`, which
samples them). Gauges:

* ``<swl name>``: ``point0``, ``point2`` (a line, not one point), ``pointdp`` (``value`` [m] or ``coefdp``, default
  coefdp 0.5), ``masslimit`` (``value`` [kg] or ``coef``, default coef 0.4 in 2D, 0.5 in 3D, times massfluid);
* ``<velocity name>``: ``point``;
* ``<maxz name>``: ``point0``, ``height value`` (required), ``distlimit`` (``value`` [m] or ``coefdp``, default
  coefdp 1);
* ``<force>``: not supported yet (NotSupportedError).

As in the previous reader, a ``value`` of 0 in pointdp / distlimit means "not given" (the coefdp applies).
Every mistake is a :class:`sphcli.errors.CaseError` naming the file, line and element (via
:class:`sphcli.casedef.xmlutil.Ctx`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from sphcli.errors import CaseError, NotSupportedError
from sphcli.casedef.xmlutil import Ctx, children, nearest

TIMING_KEYS = ("computedt", "computetime", "output", "outputdt", "outputtime", "savevtkpart")
GAUGE_KEYS = {"swl": ("point0", "point2", "pointdp", "masslimit"), "velocity": ("point",),
              "maxz": ("point0", "height", "distlimit")}
NOT_SUPPORTED = ("force",)


@dataclass(frozen=True)
class GaugeTiming:
    """When a gauge computes and writes; None = inherited (from ``<default>``, then from the run)."""
    computedt: float | None = None
    compute_start: float | None = None
    compute_end: float | None = None
    output: bool | None = None
    outputdt: float | None = None
    output_start: float | None = None
    output_end: float | None = None


@dataclass(frozen=True)
class SwlGauge:
    """Free-surface level on the line point0 -> point2 by the mass-threshold rule."""
    name: str
    point0: tuple
    point2: tuple
    pointdp_value: float | None = None      #: [m]; None (or 0): coefdp * dp
    pointdp_coefdp: float = 0.5
    masslimit_value: float | None = None    #: [kg]; None: coef * massfluid
    masslimit_coef: float | None = None     #: None: 0.4 in 2D, 0.5 in 3D
    timing: GaugeTiming = field(default_factory=GaugeTiming)
    file: str | None = None
    line: int | None = None
    kind = "swl"

    def step(self, dp: float) -> float:
        """Spacing of the sample points along the line [m]."""
        return self.pointdp_value or (self.pointdp_coefdp * dp)

    def mass_limit(self, massfluid: float, data2d: bool) -> float:
        """The mass threshold [kg] (divided by dp^dim where it is compared with a kernel sum)."""
        if self.masslimit_value is not None:
            return self.masslimit_value
        coef = self.masslimit_coef if self.masslimit_coef is not None else (0.4 if data2d else 0.5)
        return coef * massfluid


@dataclass(frozen=True)
class VelocityGauge:
    """Shepard-interpolated fluid velocity at a point."""
    name: str
    point: tuple
    timing: GaugeTiming = field(default_factory=GaugeTiming)
    file: str | None = None
    line: int | None = None
    kind = "velocity"


@dataclass(frozen=True)
class MaxzGauge:
    """Highest fluid particle near the vertical segment point0 .. point0 + height."""
    name: str
    point0: tuple
    height: float
    distlimit_value: float | None = None    #: [m]; None (or 0): coefdp * dp
    distlimit_coefdp: float = 1.0
    timing: GaugeTiming = field(default_factory=GaugeTiming)
    file: str | None = None
    line: int | None = None
    kind = "maxz"

    def distlimit(self, dp: float) -> float:
        return self.distlimit_value or self.distlimit_coefdp * dp


Gauge = SwlGauge | VelocityGauge | MaxzGauge


@dataclass(frozen=True)
class GaugesSpec:
    """``<gauges>``: the ``<default>`` timing and the gauges in document order."""
    default: GaugeTiming = field(default_factory=GaugeTiming)
    gauges: tuple = ()


def _timing(el, ctx: Ctx) -> GaugeTiming:
    def one(tag):
        return ctx.child(el, tag)

    def num(e, attr):
        return ctx.float_attr(e, attr) if e is not None else None
    ct, ot, out = one("computetime"), one("outputtime"), one("output")
    return GaugeTiming(computedt=num(one("computedt"), "value"), compute_start=num(ct, "start"),
                       compute_end=num(ct, "end"),
                       output=ctx.bool_attr(out, "value") if out is not None else None,
                       outputdt=num(one("outputdt"), "value"), output_start=num(ot, "start"),
                       output_end=num(ot, "end"))


def _point(el, tag: str, ctx: Ctx) -> tuple:
    e = ctx.child(el, tag)
    if e is None:
        raise CaseError(f"missing point <{tag} x= y= z=>", file=ctx.file, line=el.sourceline,
                        element=f"{el.tag}/{tag}")
    return ctx.point(e)


def _value_or_coef(el, tag: str, coef: str, ctx: Ctx):
    e = ctx.child(el, tag)
    if e is None:
        return None, None
    return ctx.float_attr(e, "value"), ctx.float_attr(e, coef)


def parse_gauge(el, ctx: Ctx):
    """One gauge element (swl, velocity, maxz) -> its dataclass."""
    tag = el.tag
    name = el.get("name")
    if not name:
        raise ctx.error(el, "gauge needs a name attribute")
    ctx.check_children(el, set(TIMING_KEYS) | set(GAUGE_KEYS[tag]), where=f"{tag} name=\"{name}\"")
    timing = _timing(el, ctx)
    where = dict(timing=timing, file=ctx.file, line=el.sourceline)
    if tag == "swl":
        p0, p2 = _point(el, "point0", ctx), _point(el, "point2", ctx)
        pd_value, pd_coef = _value_or_coef(el, "pointdp", "coefdp", ctx)
        pd_coef = 0.5 if pd_coef is None else pd_coef
        if (pd_value or pd_coef) <= 0:
            raise CaseError("pointdp must be positive", file=ctx.file, line=ctx.child(el, "pointdp").sourceline,
                            element="swl/pointdp")
        if p0 == p2:
            raise ctx.error(el, f"swl gauge {name!r}: point0 and point2 are the same point; a free-surface gauge "
                                "needs a line (one point would return a constant)")
        ml_value, ml_coef = _value_or_coef(el, "masslimit", "coef", ctx)
        return SwlGauge(name, p0, p2, pd_value, pd_coef, ml_value, ml_coef, **where)
    if tag == "velocity":
        return VelocityGauge(name, _point(el, "point", ctx), **where)
    p0 = _point(el, "point0", ctx)
    h = ctx.child(el, "height")
    height = ctx.float_attr(h, "value") if h is not None else None
    if height is None:
        raise ctx.error(el, f"maxz gauge {name!r} needs <height value>")
    dl_value, dl_coef = _value_or_coef(el, "distlimit", "coefdp", ctx)
    return MaxzGauge(name, p0, height, dl_value, 1.0 if dl_coef is None else dl_coef, **where)


def parse_gauges(elem, ctx: Ctx | None = None) -> GaugesSpec | None:
    """``<gauges>`` (or a ``<special>`` holding it) -> :class:`GaugesSpec`; None when there is no ``<gauges>``."""
    if elem is None:
        return None
    ctx = ctx or Ctx()
    if elem.tag == "special":
        elem = ctx.child(elem, "gauges")
        if elem is None:
            return None
    default = ctx.child(elem, "default")
    if default is not None:
        ctx.check_children(default, set(TIMING_KEYS), where="gauges/default")
    gauges, seen = [], {}
    for el in children(elem):
        if el.tag == "default":
            continue
        if el.tag in NOT_SUPPORTED:
            raise NotSupportedError(f"{el.tag} gauges are not supported yet", file=ctx.file, line=el.sourceline,
                                    element=f"gauges/{el.tag}")
        if el.tag not in GAUGE_KEYS:
            raise CaseError(f"unknown gauge type <{el.tag}> (swl, velocity, maxz, force)"
                            f"{nearest(el.tag, list(GAUGE_KEYS) + ['default'])}", file=ctx.file,
                            line=el.sourceline, element="gauges")
        name = el.get("name")
        if name and (el.tag, name) in seen:
            raise ctx.error(el, f"duplicate gauge name {name!r} (first at line {seen[el.tag, name]})")
        g = parse_gauge(el, ctx)
        seen[el.tag, g.name] = el.sourceline
        gauges.append(g)
    return GaugesSpec(_timing(default, ctx) if default is not None else GaugeTiming(), tuple(gauges))
