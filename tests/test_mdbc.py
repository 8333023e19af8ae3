"""mDBC: the ghost-node kernel (first-order exact on a linear field, Shepard/rho0 fallbacks), what a scene allocates,
normals following the sort, gencase normals only for Boundary 2 (never in run part files), SlipMode 3 refusal, and
the normals validation error with its VTK."""
import numpy as np
import pytest

from solver.config import Choices, SolverConfig
from solver.simulation import Simulation
from sphcli.errors import NotSupportedError, UserError
from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

DP = 0.02


def _cfg(boundary="mdbc", step="symplectic", visco="artificial", dim=2, dmin=(-0.2, 0, -0.2), dmax=(1.2, 0, 1.2),
         slip="dbc"):
    h = 1.0 * np.sqrt(2) * DP
    b = 20.0 ** 2 * 9.81 * 1.0 * 1000 / 7
    return SolverConfig(choices=Choices(dim=dim, boundary=boundary, step=step, visco=visco, slip=slip), dp=DP, h=h,
                        c0=float(np.sqrt(7 * b / 1000)), rhop0=1000.0, gamma=7.0, b=b, gravity=(0, 0, -9.81),
                        massfluid=1000 * DP ** 2, massbound=1000 * DP ** 2, domain_min=dmin, domain_max=dmax)


GRAD = 1000 * 9.81 / (20.0 ** 2 * 9.81)        # hydrostatic: rho0 |g| / c0^2 per metre (c0 of _cfg)


def _floor_scene(nx=40, nz=15, layers=4, grad=GRAD):
    """Fluid on a lattice above a flat floor of `layers` layers (interface at z = -dp/2... fluid from z = dp)."""
    x = np.arange(nx) * DP
    fz = np.arange(1, nz + 1) * DP
    bz = -np.arange(layers) * DP
    F = np.array([(a, 0.0, c) for a in x for c in fz])
    B = np.array([(a, 0.0, c) for a in x for c in bz])
    pos = np.vstack([B, F])
    is_bound = np.r_[np.ones(len(B), bool), np.zeros(len(F), bool)]
    rho = np.where(is_bound, 1000.0, 1000.0 + grad * (1.0 - pos[:, 2]))
    normals = np.zeros((len(pos), 3))
    normals[is_bound, 2] = 1.0
    bdist = np.where(is_bound, DP / 2 - pos[:, 2], 0.0)
    return pos, rho, is_bound, normals, bdist


def test_mdbc_kernel_first_order_exact_on_linear_density():
    pos, rho, is_bound, normals, bdist = _floor_scene()
    n = len(pos)
    rng = np.random.default_rng(1)
    perm = rng.permutation(n)                 # any input order
    sim = Simulation(_cfg(), pos[perm], np.zeros((n, 3)), rho[perm], perm, is_bound[perm],
                     normals=normals[perm], bdist=bdist[perm])
    sim._interact()
    nb = sim.nbound
    p = sim.pos[:nb]
    mid = (p[:, 0] > 0.2) & (p[:, 0] < 0.55)          # full kernel support at the ghost node
    exact = 1000.0 + GRAD * (1.0 - p[mid, 2])
    assert np.allclose(sim.rho[:nb][mid], exact, rtol=0, atol=1e-6 * 1000)
    # the normals followed the boundary sort: each particle still has its own (by id)
    assert np.allclose(sim.bound_bdist, bdist[sim.idp[:nb]])
    assert np.allclose(sim.bound_normal, normals[sim.idp[:nb]])


def test_noslip_mirrors_a_linear_shear_flow_through_the_interface():
    """SlipMode 2: v_b = 2 v_wall - v_g with v_g the first-order velocity at the ghost node. For a shear flow
    u = S (z - z_w) over a fixed floor (layers at z = 0, -dp, ...; interface z_w = dp/2) the ghost of a
    particle at z_b lies at 2 z_w - z_b, so v_b = -S (z_w - z_b) = S (z_b - z_w): the same line continued through the
    wall, exactly (the first-order system is exact on a linear field). A Shepard velocity at the ghost would not
    be (the wall cuts the ghost's support): this test fails with it."""
    pos, rho, is_bound, normals, bdist = _floor_scene()
    n = len(pos)
    zw = DP / 2
    S = 3.0
    vel = np.zeros((n, 3))
    vel[~is_bound, 0] = S * (pos[~is_bound, 2] - zw)
    vel[~is_bound, 2] = 0.0
    sim = Simulation(_cfg(slip="noslip"), pos, vel, rho, np.arange(n), is_bound, normals=normals, bdist=bdist)
    sim._interact()
    nb = sim.nbound
    p = sim.pos[:nb]
    mid = (p[:, 0] > 0.2) & (p[:, 0] < 0.55)          # full kernel support at the ghost node
    assert np.allclose(sim.vel[:nb][mid, 0], S * (p[mid, 2] - zw), rtol=0, atol=1e-9)
    assert np.allclose(sim.vel[:nb][mid, 2], 0.0, atol=1e-9)
    # the fixed wall's own velocity stays 0: a second interaction gives the same mirror, not a mirror of a mirror
    sim._interact()
    assert np.allclose(sim.vel[:nb][mid, 0], S * (sim.pos[:nb][mid, 2] - zw), rtol=0, atol=1e-9)


def test_mdbc_fallbacks_shepard_and_rho0():
    pos, rho, is_bound, normals, bdist = _floor_scene(nx=40, nz=1)
    # one layer of fluid only: the correction matrix is near singular at deep ghosts -> Shepard (no extrapolation)
    far = np.array([[1.0, 0.0, 1.0]])                     # a lone boundary particle far from any fluid
    pos = np.vstack([far, pos])
    rho = np.r_[1234.0, rho]
    is_bound = np.r_[True, is_bound]
    normals = np.vstack([[0, 0, 1.0], normals])
    bdist = np.r_[DP / 2, bdist]
    n = len(pos)
    sim = Simulation(_cfg(), pos, np.zeros((n, 3)), rho, np.arange(n), is_bound, normals=normals, bdist=bdist)
    sim._interact()
    nb = sim.nbound
    lone = np.flatnonzero(sim.idp[:nb] == 0)[0]
    assert sim.rho[lone] == 1000.0                        # no fluid near the ghost: rho0
    mid = (sim.pos[:nb, 0] > 0.2) & (sim.pos[:nb, 0] < 0.55)
    # the single fluid layer's density (Shepard, not extrapolated) where the ghost reaches it, rho0 below that
    r = sim.rho[:nb][mid]
    layer = 1000 + GRAD * (1 - DP)
    shep = np.isclose(r, layer, rtol=0, atol=1e-9)
    assert np.all(shep | (r == 1000.0)) and shep.sum() >= len(r) // 4


def test_scene_allocations_dbc_vs_mdbc():
    pos, rho, is_bound, normals, bdist = _floor_scene(nx=10, nz=5)
    n = len(pos)
    dbc = Simulation(_cfg(boundary="dbc", step="verlet"), pos, np.zeros((n, 3)), rho, np.arange(n), is_bound)
    assert not hasattr(dbc, "bound_normal") and not hasattr(dbc, "bound_bdist")   # no mDBC arrays
    assert not hasattr(dbc, "bound_obj") and not hasattr(dbc, "bound_pos0")       # no motion arrays
    assert not hasattr(dbc, "pospre") and not hasattr(dbc, "velpre") and not hasattr(dbc, "rhopre")
    assert not hasattr(dbc, "tau") and not hasattr(dbc, "gradvel")                # not SPS
    md = Simulation(_cfg(boundary="mdbc", step="verlet"), pos, np.zeros((n, 3)), rho, np.arange(n), is_bound,
                    normals=normals, bdist=bdist)
    assert md.bound_normal.shape == (md.nbound, 3) and md.bound_bdist.shape == (md.nbound,)
    assert md.memory_bytes() - dbc.memory_bytes() == md.nbound * 4 * 8
    with pytest.raises(ValueError, match="normals"):
        Simulation(_cfg(boundary="mdbc"), pos, np.zeros((n, 3)), rho, np.arange(n), is_bound)


def test_gencase_normals_only_for_mdbc_and_not_in_parts(tmp_path):
    out = prepare("hydrostatic2d_mdbc", tmp_path, "m", dp=0.05, parameters={"TimeMax": 0.01, "TimeOut": 0.005})
    init = read_particles(next(out.glob("*.h5")))
    b = init.type != TYPE_FLUID
    assert set(init.extra) == {"normal", "bdist"}
    assert np.allclose(np.linalg.norm(init.extra["normal"][b], axis=1), 1.0) and np.all(init.extra["bdist"][b] > 0)
    floor = b & (init.pos[:, 0] > 0.2) & (init.pos[:, 0] < 0.8)
    assert np.allclose(init.extra["normal"][floor], [0, 0, 1])
    assert np.allclose(init.extra["bdist"][floor], 0.025 - init.pos[floor, 2])   # dp/2 + layer * dp
    Run(out, threads=1, progress=False, log=lambda *a: None).run()
    for _, path in list_parts(out):
        assert read_particles(path).extra == {}                                  # run parts: idp/pos/vel/rhop
    dbc = prepare("hydrostatic2d", tmp_path, "d", dp=0.05)
    assert read_particles(next(dbc.glob("*.h5"))).extra == {}


def test_slipmode_3_free_slip_refused(tmp_path):
    out = prepare("hydrostatic2d_mdbc", tmp_path, "s", dp=0.05, parameters={"SlipMode": 3, "TimeMax": 0.01})
    with pytest.raises(NotSupportedError, match="SlipMode = 3"):
        Run(out, threads=1, progress=False, log=lambda *a: None)


def test_normals_geometry_block_and_validation_error(tmp_path):
    import trimesh
    from lxml import etree

    def with_normals(side):
        def edit(root):
            casedef = root.find("casedef")
            nor = etree.SubElement(casedef, "normals")
            g = etree.SubElement(nor, "norgeometry")
            etree.SubElement(g, "geometryfile", file="interface.stl", fluidside=side)
        return edit

    # the interface of the tank (dp/2 inside the drawn faces) as a closed box around the water, y across the plane
    dp = 0.05
    box = trimesh.creation.box(extents=(1 - dp, 1.0, 2.0))
    box.apply_translation((0.5, 0.0, 1.0 + dp / 2))
    for tag, side in (("ok", "inside"), ("bad", "outside")):
        (tmp_path / tag).mkdir()
        box.export(tmp_path / tag / "interface.stl")
    out = prepare("hydrostatic2d_mdbc", tmp_path, "ok", dp=dp, xml_edit=with_normals("inside"))
    init = read_particles(next(out.glob("*.h5")))
    b = init.type != TYPE_FLUID
    floor = b & (init.pos[:, 0] > 0.2) & (init.pos[:, 0] < 0.8)
    assert np.allclose(init.extra["normal"][floor], [0, 0, 1], atol=1e-9)
    assert np.allclose(init.extra["bdist"][floor], dp / 2 - init.pos[floor, 2])
    with pytest.raises(UserError, match="bad normals") as e:
        prepare("hydrostatic2d_mdbc", tmp_path, "bad", dp=dp, xml_edit=with_normals("outside"))
    vtk = tmp_path / "bad" / "CaseHydrostatic2DMdbc_NormalsBad.vtk"
    assert str(vtk) in str(e.value) and vtk.exists()
