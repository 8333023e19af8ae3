"""``sph partvtk``'s point data of a part (:func:`part_fields`, written by :func:`sphcli.io.vtk.write_particles_vtk`)
and quick PNG scatters."""
from __future__ import annotations

import numpy as np

from sphcli.errors import UserError
from sphcli.io.atomic import atomic_path
from sphcli.io.partio import PartData

PVARS = ("idp", "vel", "rhop", "press", "type", "mk")


def part_fields(d: PartData, sel: np.ndarray, vars_) -> dict:
    out = {}
    for v in vars_:
        if v == "idp":
            out["Idp"] = d.idp[sel].astype(np.int32)
        elif v == "vel":
            out["Vel"] = d.vel[sel].astype(np.float32)
        elif v == "rhop":
            out["Rhop"] = d.rhop[sel].astype(np.float32)
        elif v == "press":
            out["Press"] = d.pressure()[sel].astype(np.float32)
        elif v == "type":
            out["Type"] = d.type[sel].astype(np.int32)
        elif v == "mk":
            out["Mk"] = d.mk[sel].astype(np.int32)
        else:
            raise UserError(f"--vars: unknown variable {v!r} (known: {', '.join(PVARS)})")
    return out


def write_png(path, d: PartData, sel, color="vel", title=None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pos = d.pos[sel]
    if color == "vel":
        c, lab = np.linalg.norm(d.vel[sel], axis=1), "|vel| [m/s]"
    elif color in ("velx", "vely", "velz"):
        c, lab = d.vel[sel][:, "xyz".index(color[-1])], f"{color} [m/s]"
    elif color == "rhop":
        c, lab = d.rhop[sel], "rhop [kg/m^3]"
    elif color == "press":
        c, lab = d.pressure()[sel], "press [Pa]"
    elif color == "type":
        c, lab = d.type[sel], "type"
    else:
        raise UserError(f"--color: unknown variable {color!r} (vel, velx, vely, velz, rhop, press, type)")
    horiz = 0
    vert = 2
    span = np.ptp(pos[:, [horiz, vert]], axis=0) if len(pos) else np.ones(2)
    aspect = float(span[1] / span[0]) if span[0] > 0 else 1.0
    fig, ax = plt.subplots(figsize=(10, max(2.5, min(10, 10 * aspect + 1))))
    dp = d.constants.get("dp", 0.01)
    sz = max(0.2, min(20.0, (72 * 10 * dp / max(span[0], 1e-9)) ** 2))
    sc = ax.scatter(pos[:, horiz], pos[:, vert], c=c, s=sz, marker="s", linewidths=0, cmap="viridis")
    fig.colorbar(sc, ax=ax, label=lab)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(title or f"part {d.part}  t = {d.time:.4g} s")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
