"""The one mk mapping: DualSPHysics's ``<mkconfig boundcount fluidcount>`` numbering of particle blocks.

GenCase gives every particle an ``mk``: fluid blocks are ``mk = mkfluid + 1`` (1 .. fluidcount), boundary blocks
``mk = mkbound + fluidcount + 1`` (so ``<particles mkboundfirst>`` = fluidcount + 1); mk 0 is the void. A
``<motion><objreal ref=N>`` and a ``<piston><mkbound value=N>`` name a boundary by its mkbound; the moving
boundaries are numbered in increasing mkbound order (``refmotion`` in the resolved case, the object index of the
run's motion driver).
"""
from __future__ import annotations

from dataclasses import dataclass

from sphcli.io.partio import TYPE_FLUID


@dataclass(frozen=True)
class MkConfig:
    boundcount: int = 240
    fluidcount: int = 9

    @property
    def mkboundfirst(self) -> int:
        return self.fluidcount + 1

    def bound_mk(self, mkbound: int) -> int:
        return mkbound + self.fluidcount + 1

    def fluid_mk(self, mkfluid: int) -> int:
        return mkfluid + 1

    def is_fluid(self, mk):
        """Whether an mk (or each of an array of mks) is a fluid one."""
        return (mk >= 1) & (mk <= self.fluidcount)

    def setmk(self, mk: int) -> tuple[str, int]:
        """("mkfluid", n) or ("mkbound", n) of a (non-void) mk."""
        return ("mkfluid", mk - 1) if mk <= self.fluidcount else ("mkbound", mk - self.fluidcount - 1)

    def label(self, mk: int) -> str:
        """``mkfluid 0``, ``mkbound 3`` or ``void`` (mk 0), as gencase prints it."""
        if mk == 0:
            return "void"
        kind, n = self.setmk(mk)
        return f"{kind} {n}"

    def bound_blocks(self, mkblocks) -> dict:
        """The boundary blocks (:class:`sphcli.io.partio.MkBlock`, any non-fluid type) by mkbound."""
        return {self.setmk(b.mk)[1]: b for b in mkblocks if b.type != TYPE_FLUID}


def refmotion_order(moving_mkbounds) -> list[int]:
    """The moving boundaries (mkbound numbers) in object order: ``refmotion`` k is the k-th of this list."""
    return sorted(set(moving_mkbounds))
