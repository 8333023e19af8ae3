"""Analysis library: closed-form answers on a synthetic linear (Airy) wave, rigid rotation, known signals.

Airy wave: depth h = 0.5 m, period T = 2 s, height H = 0.02 m (ka = 0.025), sampled at 40 Hz like the paper's gauges.
Tolerances: 2 % for the wave quantities (discretisation and O(ka) nonlinearity of the sampled field are below 0.5 %).
"""
import math

import numpy as np
import pytest

from solver.waves import theory
from sphcli.analysis import averaging, depth, fields, waves
from sphcli.errors import UserError
from sphcli.measure import core
from sphcli.io.partio import MkBlock, PartData

H, T, HD = 0.02, 2.0, 0.5
A = H / 2
SIG = 2 * math.pi / T
K = waves.wavenumber(T, HD)
RHO, G = 1000.0, 9.81


def airy(x, z, t):
    th = K * x - SIG * t
    eta = A * np.cos(th)
    u = A * SIG * np.cosh(K * (z + HD)) / np.sinh(K * HD) * np.cos(th)
    w = A * SIG * np.sinh(K * (z + HD)) / np.sinh(K * HD) * np.sin(th)
    return eta, u, w


def test_dispersion():
    assert SIG ** 2 == pytest.approx(G * K * math.tanh(K * HD), rel=1e-12)


def test_wave_height_envelopes_from_gauge_series():
    t = np.arange(0, 12 * T, 1 / 40)
    xs = np.linspace(0, 3, 7)
    eta = np.stack([airy(x, 0, t)[0] for x in xs], axis=1)
    st = waves.wave_height_stats(t, eta, t0=2 * T)
    assert np.all(np.abs(st["H_mean"] / H - 1) < 0.02)
    assert np.all(st["H_std"] < 0.02 * H)
    assert np.all(np.abs(st["T_mean"] / T - 1) < 0.02)
    assert np.all(np.abs(st["crest"] / A - 1) < 0.02) and np.all(np.abs(st["trough"] / A + 1) < 0.02)


def _column_lattice(x_of_cols, t, dp, hd, a_eta):
    """Particles filling -hd..eta(x,t) in columns dp apart; each column's spacing is stretched so its top particle
    sits half a spacing below eta (a smooth surface, not quantised to dp)."""
    pos = []
    for x in x_of_cols:
        eta = a_eta(x, t)
        n = int(round((eta + hd) / dp))
        dz = (eta + hd) / n
        z = -hd + dz * (np.arange(n) + 0.5)
        pos.append(np.column_stack([np.full(n, x), np.zeros(n), z]))
    pos = np.vstack(pos)
    n = len(pos)
    m = RHO * dp * dp
    return PartData(idp=np.arange(n, dtype=np.uint32), pos=pos, vel=np.zeros((n, 3), np.float32),
                    rhop=np.full(n, RHO), constants=dict(dp=dp, h=1.4142 * dp, b=1e5, rhop0=RHO, gamma=7.0,
                                                         massbound=m, massfluid=m, data2d=True),
                    counts=dict(casenp=n, casenfixed=0, casenmoving=0, casenfloat=0, casenfluid=n),
                    mkblocks=[MkBlock(1, 3, 0, n)])


def test_wave_height_from_particles_by_gauge():
    """Airy surface (H = 0.1 m, L about 2.2 m at h = 0.5 m) represented by particles (dp = 0.01); mass-threshold
    gauges (coef 0.5) every 0.05 T over two periods; H(x) within 2 % at three gauges."""
    Hp = 0.1
    eta_f = lambda x, t: Hp / 2 * np.cos(K * x - SIG * t)        # noqa: E731
    xs = np.arange(0.0, 3.0, 0.01)
    gx = np.array([1.0, 1.5, 2.0])
    zc = np.arange(-0.3, 0.2, 0.005)
    cols = [np.column_stack([np.full(len(zc), x), np.zeros(len(zc)), zc]) for x in gx]
    ts = np.arange(0, 2 * T + 1e-9, 0.05 * T * 0.5)
    el = np.array([core.elevation_columns(_column_lattice(xs, t, 0.01, HD, eta_f), cols, coefmass=0.5)
                   for t in ts])
    Hm = el.max(axis=0) - el.min(axis=0)
    assert np.all(np.abs(Hm / Hp - 1) < 0.02), Hm


def test_phase_and_time_average():
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 12 * T, 12 * 80))                 # irregular part times
    sig = lambda tt: 0.1 + A * np.cos(SIG * tt) + 0.4 * A * np.sin(2 * SIG * tt + 0.3)   # noqa: E731
    ph, ua, N = averaging.phase_average(t, sig(t), T, t0=2 * T, nphase=50)
    assert N == 9
    assert np.max(np.abs(ua - sig(ph))) < 0.02 * A
    assert averaging.time_average(t, sig(t), T, t0=2 * T) == pytest.approx(0.1, abs=0.02 * A)
    tp, up = averaging.fluctuation(t, sig(t), T, t0=2 * T)
    assert np.max(np.abs(up)) < 0.02 * A
    with pytest.raises(UserError, match="whole periods"):
        averaging.phase_average(t, sig(t), T, t0=2 * T, nwaves=20)


def _columns_for_terms(xs, dz):
    t = np.arange(0, 6 * T, 1 / 40)
    z = np.arange(-HD, A + 2 * dz, dz)
    res = []
    for x in xs:
        eta, _, _ = airy(x, 0, t)
        _, u, w = airy(x, z[None, :], t[:, None])
        res.append(depth.column_terms(t, z, u, w, eta, HD, T=T, t0=T, nwaves=4))
    return res


def test_radiation_stress_and_mass_transport_linear():
    """Eq. (9) with and without the uw terms and MT on the sampled Airy field vs Eq. (10) and E/(rho c): 2 %."""
    xs = np.array([1.0, 1.2, 1.4])
    terms = _columns_for_terms(xs, A / 25)
    s10 = waves.sxx_linear(H, K, HD)
    assert s10 == pytest.approx(waves.energy(H) * (2 * theory.n_factor(K, HD) - 0.5), rel=1e-12)
    for uw in (True, False):
        s9 = depth.sxx_eq9(xs, terms, np.full(3, HD), include_uw=uw)
        assert np.all(np.abs(s9 / s10 - 1) < 0.02), s9 / s10
    mt_lin = waves.mass_transport_linear(H, T, K)
    assert mt_lin == pytest.approx(G * H ** 2 * T / (8 * (2 * math.pi / K)), rel=1e-12)
    for c in terms:
        mt = depth.mass_transport(c["z"], c["ubar"])
        assert abs(mt / mt_lin - 1) < 0.02, mt / mt_lin


def test_vorticity_rigid_rotation():
    """omega = 2 Omega for v = Omega x (-(z - zc), 0, x - xc). Corrected gradient: exact (1e-10); plain kernel
    gradient: within 1 % in the interior (lattice sum of the gradient moment, measured 0.78 %)."""
    from synthetic_particles import lattice_2d
    d, _ = lattice_2d(lx=0.6, lz=0.4, dp=0.01, hydrostatic=False)
    om = 0.7
    vel = np.column_stack([-om * (d.pos[:, 2] - 0.2), np.zeros(d.n), om * (d.pos[:, 0] - 0.3)])
    vol = d.mass() / d.rhop
    inner = (d.pos[:, 0] > 0.05) & (d.pos[:, 0] < 0.55) & (d.pos[:, 2] > 0.05) & (d.pos[:, 2] < 0.35)
    wc = fields.vorticity_2d(d.pos, vel, vol, d.constants["h"], True, correct=True)
    assert np.max(np.abs(wc[inner] - 2 * om)) < 1e-10
    wp = fields.vorticity_2d(d.pos, vel, vol, d.constants["h"], True)
    assert np.max(np.abs(wp[inner] / (2 * om) - 1)) < 0.01
    # the cubic spline's gradient (Kernel 1): corrected still exact; the plain one has a larger lattice moment error
    # (measured 1.6 %) and differs from Wendland's (by up to 0.033 1/s), so the kernel choice reaches the gradient
    cc = fields.vorticity_2d(d.pos, vel, vol, d.constants["h"], True, correct=True, kernel="cubic")
    assert np.max(np.abs(cc[inner] - 2 * om)) < 1e-10
    cp = fields.vorticity_2d(d.pos, vel, vol, d.constants["h"], True, kernel="cubic")
    assert np.max(np.abs(cp[inner] / (2 * om) - 1)) < 0.02 and np.max(np.abs(cp[inner] - wp[inner])) > 0.01


def test_fft_lowpass():
    t = np.arange(0, 10, 0.01)
    clean = 1000 + 800 * np.sin(2 * math.pi * 0.5 * t)
    noisy = clean + 200 * np.sin(2 * math.pi * 20 * t) + 100 * np.cos(2 * math.pi * 13 * t)
    tt, pf = fields.lowpass_fft(t, noisy, 5.0)
    assert np.max(np.abs(pf - clean)) < 0.02 * 800


def test_spectrum_peak_and_variance():
    t = np.arange(0, 64 * T, 1 / 40)
    f0 = 3.3
    u = A * np.cos(SIG * t) + 0.2 * A * np.sin(2 * math.pi * f0 * t)
    tp, up = averaging.fluctuation(t, u, T, t0=0.0)
    sg, S = fields.spectrum(tp, up)
    dsg = sg[1] - sg[0]
    assert abs(sg[np.argmax(S)] - 2 * math.pi * f0) <= dsg
    assert np.sum(S) * dsg == pytest.approx(np.var(up), rel=0.05)


def test_ev_metric():
    x = np.linspace(49, 64, 16)
    V = -0.1 - 0.05 * np.sin(x)
    assert fields.ev_metric(x, V, x, V) == (0.0, 0.0)
    ev, err = fields.ev_metric(x, V, x, V + 0.01)
    assert err == pytest.approx(0.01)
    assert ev == pytest.approx(0.01 * 15 / np.trapezoid(np.abs(V), x), rel=1e-12)


def test_layer_fluxes_exact_on_a_lattice():
    # particles on a dp lattice, u = 0.2 m/s above z = -0.3 and -0.05 m/s below, depth 1 m: the flux above is
    # 0.2 * 0.3 = 0.06 m^2/s and below -0.05 * 0.7 = -0.035, counted exactly when dx is a multiple of dp
    from sphcli.analysis.depth import layer_fluxes
    dp = 0.01
    xg, zg = np.meshgrid(np.arange(dp / 2, 2, dp), np.arange(-1 + dp / 2, 0, dp), indexing="ij")
    pos = np.column_stack([xg.ravel(), np.zeros(xg.size), zg.ravel()])
    vel = np.zeros_like(pos)
    vel[:, 0] = np.where(pos[:, 2] > -0.3, 0.2, -0.05)
    qa, qb = layer_fluxes(pos, vel, np.full(len(pos), dp * dp), [0.5, 1.0], 0.2, [-0.3, -0.3])
    np.testing.assert_allclose(qa, 0.06, rtol=1e-9)
    np.testing.assert_allclose(qb, -0.035, rtol=1e-9)
