"""mDBC normals: box tank, sloping beds (1:20, 1:3), mesh and particle fallbacks, validation. The 5 degree bound
is the brief's acceptance tolerance; the exact cases are checked far tighter."""
import numpy as np
import pytest
import trimesh

from sphcli.errors import UserError
from sphcli.gencase.lattice import Lattice
from sphcli.gencase.mesh import Geometry
from sphcli.gencase.lattice import profile_region_nodes
from sphcli.gencase.normals import (box_normals, check_normals, ghost_vectors, mesh_normals, particle_normals,
                            polygon_normals, profile_solid, validate_normals)


def _angle_deg(a, b):
    c = np.einsum("ij,ij->i", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    return np.degrees(np.arccos(np.clip(c, -1, 1)))


def _tank2d(dp=0.02, L=1.0, H=0.6, layers=3, hw=0.3):
    """Boundary nodes of a 2D tank [0,L]x[0,H] drawn on lattice planes with `layers` outward layers; fluid inside."""
    lat = Lattice.from_definition(dp, (0, 0, 0), (-layers * dp, 0, -layers * dp), (L + layers * dp, 0, H))
    i = np.arange(lat.lo[0], lat.hi[0] + 1)
    k = np.arange(lat.lo[2], lat.hi[2] + 1)
    I, K = np.meshgrid(i, k, indexing="ij")
    x, z = I.ravel() * dp, K.ravel() * dp
    bound = (x <= 1e-9) | (x >= L - 1e-9) | (z <= 1e-9)
    fluid = ~bound & (z <= hw + 1e-9)
    P = np.column_stack([x, np.zeros_like(x), z])
    return P[bound], P[fluid], L, H


def _true_tank_normal(pb, dp, L):
    """Independent construction: nearest point of the fluid region [dp/2, L-dp/2] x [dp/2, inf)."""
    cx = np.clip(pb[:, 0], dp / 2, L - dp / 2)
    cz = np.maximum(pb[:, 2], dp / 2)
    v = np.column_stack([cx - pb[:, 0], np.zeros(len(pb)), cz - pb[:, 2]])
    return v / np.linalg.norm(v, axis=1)[:, None], np.linalg.norm(v, axis=1)


def test_box_tank_normals_2d():
    dp = 0.02
    pb, pf, L, H = _tank2d(dp)
    n, bd = box_normals(pb, (0, 0, 0), (L, 0, 10.0), dp, fluid_inside=True)
    nt, bt = _true_tank_normal(pb, dp, L)
    err = _angle_deg(n, nt)
    assert err.max() < 5.0 and err.max() < 1e-6
    assert np.allclose(bd, bt)
    # a wall particle k layers out has bdist = dp/2 + k dp
    floor = (pb[:, 0] > 0.2) & (pb[:, 0] < 0.8)
    assert np.allclose(bd[floor], dp / 2 - pb[floor, 2])
    # corner particle (0, 0): towards the interface corner (dp/2, dp/2), 45 degrees
    c = np.flatnonzero((np.abs(pb[:, 0]) < 1e-9) & (np.abs(pb[:, 2]) < 1e-9))[0]
    assert np.allclose(n[c], [np.sqrt(0.5), 0, np.sqrt(0.5)])
    validate_normals(pb, n, bd, pf)
    assert np.allclose(ghost_vectors(n, bd)[floor], np.column_stack([0 * bd[floor], 0 * bd[floor], 2 * bd[floor]]))


def test_solid_block_normals():
    dp = 0.1
    g = np.arange(0, 1.0001, dp)
    X, Z = np.meshgrid(g, g, indexing="ij")
    pb = np.column_stack([X.ravel(), np.zeros(X.size), Z.ravel()])
    n, bd = box_normals(pb, (0, 0, 0), (1, 0, 1), dp, fluid_inside=False)
    top = (pb[:, 2] > 0.999) & (pb[:, 0] > 0.05) & (pb[:, 0] < 0.95)
    assert np.allclose(n[top], [0, 0, 1]) and np.allclose(bd[top], dp / 2)
    corner = (pb[:, 0] > 0.999) & (pb[:, 2] > 0.999)
    assert np.allclose(n[corner], [np.sqrt(0.5), 0, np.sqrt(0.5)])


@pytest.mark.parametrize("slope", [1 / 20, 1 / 3])
def test_sloping_bed_normals(slope):
    dp = 0.01
    lat = Lattice.from_definition(dp, (0, 0, 0), (0, 0, -0.1), (2, 0, 1.0))
    x0, x1 = -0.5, 2.5          # the bed runs past the domain: no side walls in the solid region
    pts = [[x0, 0.05], [x1, 0.05 + slope * (x1 - x0)]]
    ijk = profile_region_nodes(pts, lat, layers=(0, -1, -2, -3, -4))
    pb = lat.node_positions(ijk)
    n, bd = polygon_normals(pb, dp, solid=profile_solid(pts, -1.0))
    true = np.array([-slope, 0, 1]) / np.hypot(slope, 1)
    inner = (pb[:, 0] > 0.1) & (pb[:, 0] < 1.9)
    err = _angle_deg(n[inner], np.repeat(true[None], inner.sum(), 0))
    assert err.max() < 5.0
    assert err.max() < 1e-6            # straight bed: the offset line is parallel, so exact
    # bdist = dp/2 - signed distance to the profile
    sd = ((pb[:, 2] - (0.05 + slope * (pb[:, 0] - x0))) / np.hypot(slope, 1))
    assert np.allclose(bd[inner], dp / 2 - sd[inner], atol=1e-9)
    # fluid above the interface: validation passes
    I, K = np.meshgrid(np.arange(0, 201), np.arange(0, 60), indexing="ij")
    pf = np.column_stack([I.ravel() * dp, np.zeros(I.size), K.ravel() * dp])
    pf = pf[(pf[:, 2] - (0.05 + slope * (pf[:, 0] - x0))) / np.hypot(slope, 1) > dp / 2 + 1e-9]
    validate_normals(pb, n, bd, pf)


def test_mesh_normals_tank_3d():
    dp = 0.05
    box = trimesh.creation.box(extents=(1, 1, 1))
    box.apply_translation((0.5, 0.5, 0.5))
    g = Geometry(box.vertices, box.faces)
    # floor particles (two layers below the floor face), away from the walls
    xs = np.arange(0.2, 0.81, dp)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    pb = np.concatenate([np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, -k * dp)]) for k in range(3)])
    n, bd = mesh_normals(pb, g, dp, fluid_side="inside")
    err = _angle_deg(n, np.repeat([[0, 0, 1.0]], len(n), 0))
    assert err.max() < 5.0
    assert np.allclose(bd, dp / 2 - pb[:, 2])
    # concave corner particle on the surface: mean of the three face normals (direction to the corner)
    nc, _ = mesh_normals(np.array([[0.0, 0.0, 0.0]]), g, dp, fluid_side="inside")
    assert _angle_deg(nc, np.array([[1, 1, 1.0]]))[0] < 1e-6


def test_particle_fallback_normals():
    dp = 0.02
    pb, pf, L, H = _tank2d(dp, hw=0.4)
    n, bd = particle_normals(pb, pf, dp)
    nt, bt = _true_tank_normal(pb, dp, L)
    # wet wall particles away from corners and from the free surface (3 dp)
    away = ((pb[:, 2] < 0.4 - 3 * dp) & (pb[:, 0] > 3 * dp) & (pb[:, 0] < L - 3 * dp)) | \
           ((pb[:, 2] > 3 * dp) & (pb[:, 2] < 0.4 - 3 * dp))
    wet = np.isfinite(bd) & away & (np.linalg.norm(n, axis=1) > 0)
    assert wet.sum() > 50
    err = _angle_deg(n[wet], nt[wet])
    assert err.max() < 5.0
    assert np.allclose(bd[wet & (np.abs(pb[:, 2]) < 1e-9)], dp / 2)


def test_validation_reports_and_writes_vtk(tmp_path):
    dp = 0.02
    pb, pf, L, H = _tank2d(dp)
    n, bd = box_normals(pb, (0, 0, 0), (L, 0, 10.0), dp)
    n[:7] *= -1.0                      # flip 7 normals out of the fluid
    n[10] = np.nan
    code = check_normals(pb, n, bd, pf)
    assert (code == 3).sum() >= 1 and code[10] == 1
    out = tmp_path / "bad_normals.vtk"
    with pytest.raises(UserError) as e:
        validate_normals(pb, n, bd, pf, vtk_path=out)
    nbad = int((code != 0).sum())
    assert f"{nbad} of {len(pb)}" in str(e.value) and str(out) in str(e.value)
    import meshio
    m = meshio.read(out)                      # sphcli.io.vtk's particle file: binary unstructured grid of vertices
    assert m.points.shape == (nbad, 3) and set(m.point_data) == {"normal", "bdist", "reason"}
    assert np.array_equal(m.point_data["reason"].ravel(), code[code != 0])


def test_fluid_side_check_skips_the_dry_face_of_a_body_thinner_than_the_kernel():
    """A vertical plate 5 dp thick (x = 0..4 dp), water on its +x side from x = 5 dp, 2h = 6 dp reaching through it.
    The dry face (x = 0) has the geometric normal -x, away from the water it "sees" through the plate: with
    depth = h it is behind the front layers and not checked; the wet face with its normal inverted is still caught."""
    dp = 1.0
    zs = np.arange(10.0)
    pb = np.array([(x * dp, 0.0, z) for x in range(5) for z in zs])
    pf = np.array([(x * dp, 0.0, z) for x in range(5, 12) for z in zs])
    n = np.zeros_like(pb)
    n[:, 0] = np.where(pb[:, 0] < 0.5 * dp, -1.0, 1.0)      # the dry face -x, the others towards the water
    bd = np.full(len(pb), 0.5 * dp)
    h = 3.0 * dp
    dry = np.flatnonzero(pb[:, 0] == 0.0)
    assert np.array_equal(np.flatnonzero(check_normals(pb, n, bd, pf, radius=2 * h) == 3), dry)   # no depth
    assert not check_normals(pb, n, bd, pf, radius=2 * h, depth=h).any()
    wrong = n.copy()
    wrong[pb[:, 0] == 4 * dp, 0] = -1.0                                          # the wet face inverted
    code = check_normals(pb, wrong, bd, pf, radius=2 * h, depth=h)
    assert np.array_equal(np.flatnonzero(code == 3), np.flatnonzero(pb[:, 0] == 4 * dp))
