"""``<casedef><initials>``: GenCase's initial conditions applied to the drawn particles, in document order.

    <initials>
        <velocity mkfluid="0" x="0.5" y="0" z="0" />             a fluid mk's initial velocity [m/s]
        <moverandom mkfluid="0" randomseed="0" dpxyz="0.001" />  a random displacement of a fluid mk
    </initials>

``velocity`` sets the velocity of every particle of the mk (mkfluid, or mkbound for a floating body's start). GenCase
applies ``moverandom`` to break the lattice's symmetry; each coordinate (x and z in 2D) moves by an independent
uniform amount in [-dpxyz, +dpxyz], drawn from numpy's PCG64 with ``randomseed``: the same case gives the same
particles every time, but not GenCase's own random numbers (its generator is not documented), so a run differs
from DualSPHysics's by this noise. Other initial conditions (``<velwave>``, ``<rotate>``...) are refused by name.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sphcli.casedef.xmlutil import Ctx, children, nearest
from sphcli.errors import CaseError, NotSupportedError

KNOWN = ("velocity", "moverandom")


@dataclass(frozen=True)
class InitialOp:
    kind: str               # "velocity" | "moverandom"
    mk_kind: str            # "mkfluid" | "mkbound"
    mk: int
    vector: tuple = (0.0, 0.0, 0.0)     # velocity
    amplitude: tuple = (0.0, 0.0, 0.0)  # moverandom's dpxyz per axis
    seed: int = 0
    line: int | None = None


def _mk(ctx: Ctx, e) -> tuple[str, int]:
    given = [k for k in ("mkfluid", "mkbound") if e.get(k) is not None]
    if len(given) != 1:
        raise ctx.error(e, f"<{e.tag}> needs one of mkfluid or mkbound")
    return given[0], ctx.int_attr(e, given[0], required=True)


def parse_initials(casedef, ctx: Ctx) -> tuple:
    el = ctx.child(casedef, "initials")
    if el is None:
        return ()
    ops = []
    for e in children(el):
        if e.tag not in KNOWN:
            raise ctx.error(e, f"<initials><{e.tag}> is not supported yet (sphcli reads velocity and moverandom)"
                               f"{nearest(e.tag, KNOWN)}", NotSupportedError)
        kind, mk = _mk(ctx, e)
        if e.tag == "velocity":
            ops.append(InitialOp("velocity", kind, mk, vector=ctx.point(e), line=e.sourceline))
        else:
            if kind != "mkfluid":
                raise ctx.error(e, "<moverandom> moves fluid particles only (mkfluid)")
            amp = ctx.float_attr(e, "dpxyz", required=True)
            if not (np.isfinite(amp) and amp >= 0):
                raise ctx.error(e, f"dpxyz must be a number >= 0, got {amp}")
            ops.append(InitialOp("moverandom", kind, mk, amplitude=(amp, amp, amp),
                                 seed=ctx.int_attr(e, "randomseed", 0), line=e.sourceline))
    return tuple(ops)


def apply_initials(ops, mk: np.ndarray, pos: np.ndarray, vel: np.ndarray, mkconfig, dim: int, file=None) -> None:
    """Apply ``ops`` in order to the particles (``mk`` per particle; ``pos`` float64 and ``vel`` changed in
    place); an mk without particles is an error naming its line."""
    for op in ops:
        target = mkconfig.fluid_mk(op.mk) if op.mk_kind == "mkfluid" else mkconfig.bound_mk(op.mk)
        sel = np.nonzero(mk == target)[0]
        if len(sel) == 0:
            raise CaseError(f"<initials><{op.kind} {op.mk_kind}=\"{op.mk}\">: the mainlist draws no particles of "
                            f"{op.mk_kind} {op.mk}", file=file, line=op.line, element=op.kind)
        if op.kind == "velocity":
            v = np.array(op.vector, dtype=float)
            if dim == 2:
                v[1] = 0.0
            vel[sel] = v
        else:
            rng = np.random.default_rng(op.seed)
            d = rng.uniform(-1.0, 1.0, size=(len(sel), 3)) * np.asarray(op.amplitude)
            if dim == 2:
                d[:, 1] = 0.0
            pos[sel] += d
