"""Synthetic particle snapshots with known answers (hydrostatic lattices) for tests and checks."""
import numpy as np

from sphcli.io.partio import MkBlock, PartData

G = 9.81


def lattice_2d(lx=1.0, lz=0.5, dp=0.02, rho0=1000.0, hydrostatic=True, coefh=1.0, cs_coef=20.0, nbound_layers=0):
    """Fluid lattice x in [0, lx], z in [0, lz] (nodes at multiples of dp); surface at lz + dp/2.

    Density from Tait of rho0 g depth (hydrostatic) or rho0 everywhere. Returns PartData (2D, y = 0).
    """
    h = coefh * np.sqrt(2.0) * dp
    c0 = cs_coef * np.sqrt(G * lz)
    gamma = 7.0
    b = c0 ** 2 * rho0 / gamma
    xs = np.arange(0.0, lx + 1e-9, dp)
    zs = np.arange(0.0, lz + 1e-9, dp)
    zz, xx = np.meshgrid(zs, xs, indexing="ij")
    pos = np.column_stack([xx.ravel(), np.zeros(xx.size), zz.ravel()])
    surf = zs[-1] + dp / 2
    if hydrostatic:
        rho = rho0 * (1.0 + rho0 * G * (surf - pos[:, 2]) / b) ** (1.0 / gamma)
    else:
        rho = np.full(len(pos), rho0)
    n = len(pos)
    mass = rho0 * dp ** 2
    d = PartData(idp=np.arange(n, dtype=np.uint32), pos=pos, vel=np.zeros((n, 3), np.float32),
                 rhop=rho.astype(np.float64), time=0.0, part=0,
                 constants=dict(dp=dp, h=h, b=b, rhop0=rho0, gamma=gamma, massbound=mass, massfluid=mass,
                                data2d=True, data2dposy=0.0),
                 counts=dict(casenp=n, casenfixed=0, casenmoving=0, casenfloat=0, casenfluid=n),
                 mkblocks=[MkBlock(1, 3, 0, n)])
    return d, surf
