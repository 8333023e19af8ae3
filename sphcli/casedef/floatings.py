"""``<casedef><floatings>``: DualSPHysics's floating bodies, and what gencase writes of them into the resolved case.

    <floatings>
        <floating mkbound="50" relativeweight="0.5">    one body: the boundary particles of mkbound 50
            <massbody value="10000" />                  its mass [kg] (or relativeweight, or <rhopbody>)
            <rhopbody value="500" />                    its density [kg/m^3]
            <center x="" y="" z="" />                   centre of mass (default: the particles' mean)
            <inertia x="" y="" z="" />                  principal moments about x, y, z (default: the particles')
            <velini x="" y="" z="" />                   initial velocity [m/s] (default 0)
            <omegaini x="" y="" z="" />                 initial angular velocity [rad/s] (default 0)
        </floating>
    </floatings>

The body's mass comes from exactly one of ``massbody``, ``rhopbody`` or the ``relativeweight`` attribute (density
relative to rhop0). A density is turned into a mass with the particles' volume, N dp^3 (3D) or N dp^2 (2D), the
volume GenCase gives a body of N particles (our reading: GenCase's manual gives no formula). ``center`` and ``inertia``
default to those of N point masses M/N at the particles (GenCase's rule, which reproduces its published values: a
1 m cube of 9^3 particles at dp 0.125 has I = 0.208333 M m^2, the point sum, not M/6). The inertia may also be a full
tensor: ``<inertia><values v11="" v12="" v13=""/><values v21=""/>...</inertia>``, as GenCase writes it.

gencase writes each body into ``<execution><particles>`` as GenCase does (``<floating mkbound mk begin count>`` with
``<massbody>``, ``<masspart>``, ``<center>``, ``<inertia>`` and, when given, ``<velini>``/``<omegaini>``), and the
run reads that back (:func:`read_resolved_floatings`), so the resolved case says what runs.

DualSPHysics's options that restrict or drive a body (``translationDOF``, ``rotationDOF``, ``linearvelini``,
``angularvelini``, imposed ``linearvel``/``angularvel``, the ``property`` of DEM/Chrono contact) are refused by
name, never ignored.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphcli.casedef.xmlutil import Ctx, children, nearest
from sphcli.errors import CaseError, NotSupportedError

FLOATING_CHILDREN = {"massbody", "rhopbody", "center", "inertia", "velini", "omegaini"}
REFUSED = {"translationDOF": "restricted degrees of freedom", "rotationDOF": "restricted degrees of freedom",
           "linearvelini": "an initial linear velocity law", "angularvelini": "an initial angular velocity law",
           "linearvel": "an imposed linear velocity", "angularvel": "an imposed angular velocity",
           "linearforce": "an external linear force", "angularforce": "an external angular force"}


@dataclass(frozen=True)
class FloatingSpec:
    """One ``<floating>`` of the case definition (what the user gave; None where gencase computes it)."""
    mkbound: int
    massbody: float | None = None
    rhopbody: float | None = None
    relativeweight: float | None = None
    center: tuple | None = None
    inertia: tuple | None = None          # 9 values, row-major
    velini: tuple = (0.0, 0.0, 0.0)
    omegaini: tuple = (0.0, 0.0, 0.0)
    line: int | None = None

    def mass(self, count: int, dp: float, dim: int, rhop0: float) -> float:
        """The body's mass for ``count`` particles (the module docstring's rule)."""
        if self.massbody is not None:
            return self.massbody
        volume = count * dp ** dim
        rho = self.rhopbody if self.rhopbody is not None else self.relativeweight * rhop0
        return rho * volume


@dataclass(frozen=True)
class ResolvedFloating:
    """One body as the run takes it: its mk block (mkbound, mk, ids begin..begin + count) and its resolved
    mass [kg], centre, inertia (9, row-major, about the centre), initial velocity and angular velocity."""
    mkbound: int
    mk: int
    begin: int
    count: int
    massbody: float
    center: tuple
    inertia: tuple
    velini: tuple = (0.0, 0.0, 0.0)
    omegaini: tuple = (0.0, 0.0, 0.0)


def _positive(ctx: Ctx, elem, value, what: str):
    if not (value is not None and np.isfinite(value) and value > 0):
        raise ctx.error(elem, f"{what} must be a number > 0, got {value}")
    return value


def _inertia(ctx: Ctx, e) -> tuple:
    """``<inertia x y z/>`` (principal moments) or three ``<values v11 v12 v13/>`` rows."""
    rows = children(e, "values")
    if rows:
        if len(rows) != 3:
            raise ctx.error(e, f"<inertia> needs three <values> rows, got {len(rows)}")
        m = np.array([[ctx.float_attr(r, f"v{i + 1}{j + 1}", required=True) for j in range(3)]
                      for i, r in enumerate(rows)])
    else:
        m = np.diag(ctx.point(e))
    if not np.all(np.isfinite(m)):
        raise ctx.error(e, "<inertia> holds a value that is not a finite number")
    if not np.allclose(m, m.T, rtol=1e-6, atol=1e-12 * max(1.0, abs(m).max())):
        raise ctx.error(e, "<inertia> is not symmetric")
    if np.any(np.linalg.eigvalsh(0.5 * (m + m.T)) <= 0):
        raise ctx.error(e, "<inertia> is not positive definite (every principal moment must be > 0)")
    return tuple(float(v) for v in m.ravel())


def parse_floatings(casedef, ctx: Ctx) -> tuple:
    """The ``<floating>`` bodies of ``<casedef>`` (an empty tuple without ``<floatings>``)."""
    fl = ctx.child(casedef, "floatings")
    if fl is None:
        return ()
    out, seen = [], {}
    for f in children(fl):
        if f.tag != "floating":
            raise ctx.error(f, f"unknown element <{f.tag}> in <floatings>{nearest(f.tag, {'floating'})}")
        for c in children(f):
            if c.tag in REFUSED:
                raise ctx.error(c, f"<{c.tag}> ({REFUSED[c.tag]}) of a floating body is not supported yet",
                                NotSupportedError)
        ctx.check_children(f, FLOATING_CHILDREN)
        text = (f.get("mkbound") or "").strip()
        try:
            mkbound = int(text)
        except ValueError:
            raise ctx.error(f, f"<floating mkbound=\"{text}\">: one mkbound number per <floating> (a list or range "
                               f"of mk numbers is not supported)") from None
        if mkbound in seen:
            raise ctx.error(f, f"mkbound {mkbound} is floating twice (also at line {seen[mkbound]})")
        seen[mkbound] = f.sourceline
        rel = ctx.float_attr(f, "relativeweight")
        mass_e, rhop_e = ctx.child(f, "massbody"), ctx.child(f, "rhopbody")
        given = [n for n, v in (("relativeweight", rel), ("massbody", mass_e), ("rhopbody", rhop_e))
                 if v is not None]
        if len(given) != 1:
            raise ctx.error(f, f"floating mkbound {mkbound}: give its mass by exactly one of relativeweight, "
                               f"<massbody> or <rhopbody>" + (f" (got {', '.join(given)})" if given else ""))
        mass = _positive(ctx, mass_e, ctx.float_attr(mass_e, required=True), "massbody") if mass_e is not None \
            else None
        rhop = _positive(ctx, rhop_e, ctx.float_attr(rhop_e, required=True), "rhopbody") if rhop_e is not None \
            else None
        if rel is not None:
            _positive(ctx, f, rel, "relativeweight")
        c_e, i_e = ctx.child(f, "center"), ctx.child(f, "inertia")
        v_e, w_e = ctx.child(f, "velini"), ctx.child(f, "omegaini")
        out.append(FloatingSpec(mkbound=mkbound, massbody=mass, rhopbody=rhop, relativeweight=rel,
                                center=ctx.point(c_e) if c_e is not None else None,
                                inertia=_inertia(ctx, i_e) if i_e is not None else None,
                                velini=ctx.point(v_e) if v_e is not None else (0.0, 0.0, 0.0),
                                omegaini=ctx.point(w_e) if w_e is not None else (0.0, 0.0, 0.0),
                                line=f.sourceline))
    if not out:
        raise ctx.error(fl, "<floatings> holds no <floating>: remove it, or add a body")
    return tuple(out)


def point_inertia(pos: np.ndarray, mass: float, center) -> tuple:
    """The inertia tensor (9 values, row-major) about ``center`` of len(pos) point masses mass/len(pos)."""
    r = np.asarray(pos, dtype=float) - np.asarray(center, dtype=float)
    m = mass / len(r)
    inertia = m * (np.eye(3) * float((r * r).sum()) - r.T @ r)
    return tuple(float(v) for v in inertia.ravel())


def resolve_floatings(specs, mkblocks, mkconfig, pos, dp: float, dim: int, rhop0: float, file=None) -> tuple:
    """Each spec's :class:`ResolvedFloating` from the generated particles (``pos`` in gencase's id order)."""
    by_mk = mkconfig.bound_blocks(mkblocks)
    out = []
    for s in specs:
        b = by_mk.get(s.mkbound)
        if b is None:
            raise CaseError(f"<floating mkbound=\"{s.mkbound}\">: the mainlist draws no boundary particles with "
                            f"mkbound {s.mkbound}", file=file, line=s.line, element="floating")
        p = pos[b.begin:b.begin + b.count]
        mass = s.mass(b.count, dp, dim, rhop0)
        center = s.center if s.center is not None else tuple(float(v) for v in p.mean(axis=0))
        inertia = s.inertia if s.inertia is not None else point_inertia(p, mass, center)
        if s.inertia is None and dim == 3 and np.any(np.linalg.eigvalsh(np.reshape(inertia, (3, 3))) <= 0):
            raise CaseError(f"floating mkbound {s.mkbound}: its particles lie on a line or a point, so its inertia "
                            f"is singular; give <inertia>", file=file, line=s.line, element="floating")
        if dim == 2 and not np.reshape(inertia, (3, 3))[1, 1] > 0:
            raise CaseError(f"floating mkbound {s.mkbound}: its moment of inertia about y is 0 (one particle?); "
                            f"give <inertia>", file=file, line=s.line, element="floating")
        out.append(ResolvedFloating(s.mkbound, b.mk, b.begin, b.count, float(mass), tuple(map(float, center)),
                                    tuple(inertia), tuple(s.velini), tuple(s.omegaini)))
    return tuple(out)


def read_resolved_floatings(parts, ctx: Ctx) -> tuple:
    """The bodies of a resolved case's ``<execution><particles>`` (``<floating>`` blocks; GenCase's format)."""
    out = []
    for b in children(parts, "floating"):
        def need(tag):
            e = ctx.child(b, tag)
            if e is None:
                raise ctx.error(b, f"<floating> block without <{tag}>: run sph gencase again")
            return e
        mass = _positive(ctx, b, ctx.float_attr(need("massbody"), required=True), "massbody")
        v_e, w_e = ctx.child(b, "velini"), ctx.child(b, "omegaini")
        out.append(ResolvedFloating(
            mkbound=ctx.int_attr(b, "mkbound", required=True), mk=ctx.int_attr(b, "mk", required=True),
            begin=ctx.int_attr(b, "begin", required=True), count=ctx.int_attr(b, "count", required=True),
            massbody=mass, center=ctx.point(need("center")), inertia=_inertia(ctx, need("inertia")),
            velini=ctx.point(v_e) if v_e is not None else (0.0, 0.0, 0.0),
            omegaini=ctx.point(w_e) if w_e is not None else (0.0, 0.0, 0.0)))
    return tuple(out)


def write_floating_children(elem, body: ResolvedFloating, sub, fmt) -> None:
    """GenCase's children of a ``<floating>`` block (``sub(parent, tag, **attrs)``, ``fmt(number)``)."""
    sub(elem, "massbody", value=fmt(body.massbody), units_comment="kg")
    sub(elem, "masspart", value=fmt(body.massbody / body.count), units_comment="kg")
    cx, cy, cz = body.center
    sub(elem, "center", x=fmt(cx), y=fmt(cy), z=fmt(cz), units_comment="metres (m)")
    ine = sub(elem, "inertia", units_comment="kg*m^2")
    m = np.reshape(body.inertia, (3, 3))
    for i in range(3):
        sub(ine, "values", **{f"v{i + 1}{j + 1}": fmt(m[i, j]) for j in range(3)})
    if any(body.velini):
        sub(elem, "velini", x=fmt(body.velini[0]), y=fmt(body.velini[1]), z=fmt(body.velini[2]))
    if any(body.omegaini):
        sub(elem, "omegaini", x=fmt(body.omegaini[0]), y=fmt(body.omegaini[1]), z=fmt(body.omegaini[2]))
