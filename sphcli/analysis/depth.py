"""Depth-integrated quantities from velocity columns and surface elevation (Altomare et al. 2023, Sect. 4.2, 5.3).

Input per cross-shore position x: velocities u(z_k, t), w(z_k, t) on a vertical column of points (a measure CSV),
the surface eta(t) (a gauge CSV; eta relative to the still-water level swl), the still depth h = swl - z_bed.
A point is wet while z_k < swl + eta(t); dry points carry u = w = 0. Integrals from the bed to the surface use the
trapezoid rule on the wet points plus the last wet value held up to the surface.

Radiation stress, the paper's Eq. (9) (after Mei et al. 2005, eqs. 11.2.25 and 11.2.41; the printed equation is
garbled in our copy of the text, this is its standard form, whose linear limit is Eq. (10))::

    S_xx = rho * mean( int_{-h}^{eta} (u~^2 - w^2) dz ) + rho g / 2 * ( mean((eta + h)^2) - (mean(eta) + h)^2 )
         + rho d/dx mean( int_{-h}^{eta} int_{z}^{eta} u w dz' dz ) - rho (dh/dx) mean( int_{-h}^{eta} u w dz )

with u~ = u - U and U the depth- and time-averaged velocity, U = mean(int u dz) / (mean(eta) + h). The last two are
the "uw terms"; ``include_uw=False`` drops them (the paper's comparison in Fig. 14). For linear waves the first two
terms are E (2kh/sinh 2kh) and E/2, i.e. Eq. (10).

Onshore mass transport (the paper's Fig. 10): MT = int max(u_bar(z), 0) dz with u_bar the time average of the
velocity at fixed z (zero while dry), i.e. the Eulerian flux carried above the undertow; for linear waves
MT = E/(rho c).
"""
from __future__ import annotations

import numpy as np

from sphcli.errors import UserError
from sphcli.analysis.averaging import _whole_periods

G = 9.81


def _window(t, T, t0, nwaves, nsub=None):
    N = _whole_periods(t, T, t0, nwaves)
    sel = (t >= t0 - 1e-9) & (t <= t0 + N * T + 1e-9)
    return sel, N


def _integrals(z, zb, surf, f):
    """int_{zb}^{surf} f dz per time for column samples f (nt, nz) at ascending z, holding the last wet value."""
    nt = f.shape[0]
    out = np.zeros(nt)
    for i in range(nt):
        top = surf[i]
        wet = z < top
        if not np.any(wet):
            continue
        zz = np.concatenate([[zb], z[wet], [top]])
        fw = f[i, wet]
        ff = np.concatenate([[fw[0]], fw, [fw[-1]]])
        out[i] = np.trapezoid(ff, zz) if hasattr(np, "trapezoid") else np.trapz(ff, zz)
    return out


def _cum_from_top(z, zb, surf, f):
    """int_{zb}^{surf} ( int_z^{surf} f dz' ) dz = int_{zb}^{surf} (z - zb) f dz."""
    return _integrals(z, zb, surf, f * (z[None, :] - zb))


def column_terms(t, z, u, w, eta, h, swl=0.0, rho=1000.0, g=G, T=None, t0=0.0, nwaves=None):
    """Time-averaged depth integrals for one column over whole periods. Returns a dict of the Eq. (9) pieces."""
    t = np.asarray(t, float)
    z = np.asarray(z, float)
    order = np.argsort(z)
    z, u, w = z[order], np.asarray(u, float)[:, order], np.asarray(w, float)[:, order]
    eta = np.asarray(eta, float)
    if T is not None:
        sel, _ = _window(t, T, t0, nwaves)
        t, u, w, eta = t[sel], u[sel], w[sel], eta[sel]
    if len(t) < 2:
        raise UserError("too few samples in the averaging window")
    zb = swl - h
    surf = swl + eta
    wet = z[None, :] < surf[:, None]
    u = np.where(wet, u, 0.0)
    w = np.where(wet, w, 0.0)
    mean = lambda a: np.trapezoid(a, t) / (t[-1] - t[0]) if hasattr(np, "trapezoid") else np.trapz(a, t) / (t[-1] - t[0])  # noqa: E731
    q = mean(_integrals(z, zb, surf, u))
    etab = mean(eta)
    U = q / (etab + h)
    ut = np.where(wet, u - U, 0.0)
    kin = rho * mean(_integrals(z, zb, surf, ut * ut - w * w))
    pot = 0.5 * rho * g * (mean((eta + h) ** 2) - (etab + h) ** 2)
    uw = mean(_integrals(z, zb, surf, u * w))
    uw2 = mean(_cum_from_top(z, zb, surf, u * w))
    ubar = np.array([mean(u[:, k]) for k in range(len(z))])
    return {"kin": kin, "pot": pot, "uw": uw, "uwcum": uw2, "q": q, "U": U, "eta_mean": etab, "z": z,
            "ubar": ubar, "wbar": np.array([mean(w[:, k]) for k in range(len(z))])}


def sxx_eq9(x, terms, h, rho=1000.0, include_uw=True):
    """Eq. (9) along x from :func:`column_terms` per column (x ascending); h: still depth per column."""
    x = np.asarray(x, float)
    h = np.asarray(h, float)
    s = np.array([c["kin"] + c["pot"] for c in terms])
    if include_uw and len(x) >= 2:
        uwcum = np.array([c["uwcum"] for c in terms])
        uw = np.array([c["uw"] for c in terms])
        s = s + rho * np.gradient(uwcum, x) - rho * np.gradient(h, x) * uw
    return s


def mass_transport(z, ubar, zb=None):
    """Onshore mass transport MT = int max(u_bar, 0) dz (m^3/(s m)); z ascending."""
    z = np.asarray(z, float)
    up = np.maximum(np.asarray(ubar, float), 0.0)
    return float(np.trapezoid(up, z) if hasattr(np, "trapezoid") else np.trapz(up, z))


def layer_fluxes(pos, vel, vol, xs, dx, z_split):
    """Volume fluxes per unit width through the sections x = xs (2D particles), above and below z_split(x):
    q = sum(u_i V_i) / dx over the particles with |x_i - x| < dx/2 (m^3/(s m)). Time-averaged above the wave trough
    this is the Eulerian onshore mass transport of Altomare et al. (2023), Fig. 10; below it the undertow, which
    balances it in a closed flume. Returns (q_above, q_below), one value per x."""
    x = pos[:, 0]
    qa, qb = np.zeros(len(xs)), np.zeros(len(xs))
    for j, (x0, zs) in enumerate(zip(xs, z_split)):
        sel = np.abs(x - x0) < 0.5 * dx
        flux = vel[sel, 0] * vol[sel]
        up = pos[sel, 2] > zs
        qa[j] = flux[up].sum() / dx
        qb[j] = flux[~up].sum() / dx
    return qa, qb
