"""``<execution><special><damping>``: DualSPHysics's damping zones, read into the solver's
:class:`solver.features.damping.DampingZone` (the law and its source are there).

    <damping>
        <dampingzone>
            <limitmin x="11" y="0" z="0" />       where the reduction starts (required)
            <limitmax x="15.5" y="0" z="0" />     where it reaches redumax (required; gives the direction)
            <overlimit value="1" />               metres of full reduction beyond limitmax (default 0)
            <redumax value="10" />                the reduction rate [1/s] (default 10)
            <factorxyz x="1" y="1" z="1" />       per component, each in [0, 1] (default 1)
            <domain zmin="0" zmax="2">            optional: only inside this vertical prism
                <point1 x="" y="" /> ... <point4 x="" y="" />
            </domain>
        </dampingzone>
    </damping>

DualSPHysics clips factorxyz into [0, 1] without a word; here a value outside is an error, so the case says what
runs. Newer DualSPHysics zone kinds (``<dampingbox>``, ``<dampingcylinder>``) are refused by name.
"""
from __future__ import annotations

from solver.features.damping import DampingZone

from sphcli.casedef.xmlutil import Ctx, children, nearest
from sphcli.errors import NotSupportedError

ZONE_CHILDREN = {"limitmin", "limitmax", "overlimit", "redumax", "factorxyz", "domain"}
OTHER_KINDS = {"dampingbox": "box-shaped damping zones", "dampingcylinder": "cylindrical damping zones"}


def parse_damping(special, ctx: Ctx) -> tuple:
    """The damping zones of ``<special>`` (an empty tuple without ``<damping>``)."""
    if special is None:
        return ()
    damping = ctx.child(special, "damping")
    if damping is None:
        return ()
    zones = []
    for z in children(damping):
        if z.tag in OTHER_KINDS:
            raise ctx.error(z, f"<{z.tag}> ({OTHER_KINDS[z.tag]}) is not supported yet; sphcli reads "
                               f"<dampingzone> (a plane zone from limitmin to limitmax)", NotSupportedError)
        if z.tag != "dampingzone":
            raise ctx.error(z, f"unknown element <{z.tag}> in <damping>{nearest(z.tag, {'dampingzone'})}")
        zones.append(_zone(z, ctx))
    if not zones:
        raise ctx.error(damping, "<damping> holds no <dampingzone>: remove it, or add a zone")
    return tuple(zones)


def _zone(z, ctx: Ctx) -> DampingZone:
    ctx.check_children(z, ZONE_CHILDREN)
    lo = ctx.point(ctx.child(z, "limitmin", required=True))
    hi_el = ctx.child(z, "limitmax", required=True)
    hi = ctx.point(hi_el)
    if lo == hi:
        raise ctx.error(hi_el, "limitmax equals limitmin: they must differ (the zone runs from limitmin towards "
                               "limitmax)")
    over, over_el = ctx.setting(z, "overlimit", default=0.0)
    if over < 0:
        raise ctx.error(over_el, f"overlimit = {over:g}: expected 0 or more (metres beyond limitmax)")
    redu, redu_el = ctx.setting(z, "redumax", default=10.0)
    if redu < 0:
        raise ctx.error(redu_el, f"redumax = {redu:g}: expected 0 or more (the reduction rate, 1/s)")
    fe = ctx.child(z, "factorxyz")
    factor = (1.0, 1.0, 1.0) if fe is None else ctx.point(fe, default=1.0)
    if not all(0.0 <= f <= 1.0 for f in factor):
        raise ctx.error(fe, f"factorxyz = {factor}: each component must be in [0, 1]")
    domain = None
    de = ctx.child(z, "domain")
    if de is not None:
        ctx.check_children(de, {f"point{i}" for i in range(1, 5)})
        zmin = ctx.float_attr(de, "zmin", required=True)
        zmax = ctx.float_attr(de, "zmax", required=True)
        pts = []
        for i in range(1, 5):
            pe = ctx.child(de, f"point{i}", required=True)
            pts.append((ctx.float_attr(pe, "x", required=True), ctx.float_attr(pe, "y", required=True)))
        domain = (zmin, zmax, tuple(pts))
    try:
        return DampingZone(limitmin=lo, limitmax=hi, overlimit=over, redumax=redu, factorxyz=factor, domain=domain)
    except ValueError as exc:
        raise ctx.error(de if de is not None else z, str(exc)) from None
