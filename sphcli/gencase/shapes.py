"""What each mainlist command drew and which particles it owns at the end (last writer wins).

:func:`owners` maps every drawn node of a :class:`~sphcli.casedef.CaseDef` to the index of the paint (an entry of
``case.draw_shapes``, one per draw command) that put its final mk there; :func:`shape_report` gives the per-command
lines ``sph gencase`` prints. The mDBC normals (:mod:`sphcli.gencase.case_normals`) use the owners to pick, for each
boundary particle, the geometry it belongs to.
"""
from __future__ import annotations

import numpy as np


def owners(case, keys: np.ndarray | None = None) -> np.ndarray:
    """Index into ``case.draw_shapes`` of the last paint of each node key (default ``case.node_keys``); -1 if none."""
    keys = case.node_keys if keys is None else np.asarray(keys, np.int64)
    paints = case.draw_shapes
    out = np.full(len(keys), -1, np.int64)
    if not paints or not len(keys):
        return out
    allk = np.concatenate([p["keys"] for p in paints])[::-1]
    idx = np.concatenate([np.full(len(p["keys"]), i, np.int64) for i, p in enumerate(paints)])[::-1]
    uk, first = np.unique(allk, return_index=True)      # first in reversed order = last painted
    pos = np.searchsorted(uk, keys)
    pos = np.minimum(pos, len(uk) - 1)
    hit = uk[pos] == keys
    out[hit] = idx[first][pos[hit]]
    return out


def _describe(p: dict) -> str:
    sh = p.get("shape") or {}
    if sh.get("kind") == "box":
        fill = sh["fill"] if isinstance(sh["fill"], str) else "|".join(sh["fill"])
        lo, hi = sh["lo"], sh["hi"]
        lay = ",".join(f"{d:g}" for d in sh.get("layers") or [0.0])
        return (f"box ({lo[0]:g}, {lo[1]:g}, {lo[2]:g})-({hi[0]:g}, {hi[1]:g}, {hi[2]:g}) {fill}, "
                f"layers {lay}")
    if sh.get("kind") == "mesh":
        lay = ",".join(f"{d:g}" for d in sh["layers"]) if sh.get("layers") else "-"
        return f"{sh.get('file')} ({'filled' if sh['filled'] else 'surface'}, layers {lay})"
    return ""


def shape_report(case, fluidcount: int) -> list[str]:
    """One line per draw command: line, command, mk, nodes drawn, nodes it still owns, what it drew."""
    own = owners(case)
    kept = np.bincount(own[own >= 0], minlength=len(case.draw_shapes)) if len(own) else \
        np.zeros(len(case.draw_shapes), np.int64)
    lines = []
    for i, p in enumerate(case.draw_shapes):
        mk = p["mk"]
        who = case.mkconfig.label(mk)
        lines.append(f"  line {p['line']:>4} {p['tag']:<12} {who:<11} drawn {len(p['keys']):>9}  "
                     f"kept {int(kept[i]) if mk else 0:>9}  {_describe(p)}")
    return lines
