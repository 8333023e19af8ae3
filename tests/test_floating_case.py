"""Floating bodies through the pipeline: <floatings> parsed and checked at gencase, the bodies' mass, centre and
inertia in the resolved case (GenCase's format), and the floating box (cases/floating_box) run to equilibrium.

The physics check: a 2D box of relative weight 0.5 released at the still-water level settles where its weight is
the buoyancy, so its centre sits at the water surface (draft = 0.5 (H + dp), the body's particle height). The
tolerance is one dp: DBC keeps a fluid-boundary gap of about dp/2 under a body, which lifts it (measured: 0.5 dp at
dp 0.02; documented in the README). Heave must decay (radiation and viscosity) and no particle may be lost.
"""
from __future__ import annotations

import numpy as np
import pytest

from sphcli.casedef import load_case_def, load_resolved_case
from sphcli.errors import CaseError, NotSupportedError
from sphcli.io.partio import read_particles
from sphcli.validation.cases import prepare, template

DP = 0.02


def _def_with(tmp_path, floating_xml, extra=""):
    text = template("floating_box").read_text()
    old = '<floating mkbound="50" relativeweight="0.5" />'
    assert old in text
    src = tmp_path / "Fl_Def.xml"
    src.write_text(text.replace(old, floating_xml + extra))
    return src


def _line_of(src, needle):
    return next(n for n, t in enumerate(src.read_text().splitlines(), 1) if needle in t)


@pytest.mark.parametrize("xml, words", [
    ('<floating mkbound="50" />', "exactly one of relativeweight, <massbody> or <rhopbody>"),
    ('<floating mkbound="50" relativeweight="0.5"><massbody value="3" /></floating>',
     "got relativeweight, massbody"),
    ('<floating mkbound="50"><massbody value="-3" /></floating>', "massbody must be a number > 0"),
    ('<floating mkbound="50-52" relativeweight="0.5" />', "one mkbound number per <floating>"),
    ('<floating mkbound="50" relativeweight="0.5"><inertia x="1" y="-1" z="1" /></floating>',
     "not positive definite"),
    ('<floating mkbound="50" relativeweight="0.5" /><floating mkbound="50" relativeweight="0.7" />',
     "floating twice"),
    ('<floating mkbound="50" relativeweigth="0.5" />', "did you mean 'relativeweight'"),
])
def test_floating_mistakes_name_the_line(tmp_path, xml, words):
    src = _def_with(tmp_path, xml)
    with pytest.raises(CaseError) as e:
        load_case_def(src)
    assert words in str(e.value)
    assert f"Fl_Def.xml:{_line_of(src, '<floating mkbound')}" in str(e.value) or "line" in str(e.value)


@pytest.mark.parametrize("xml, words", [
    ('<floating mkbound="50" relativeweight="0.5"><translationDOF x="1" y="0" z="1" /></floating>',
     "<translationDOF> (restricted degrees of freedom)"),
    ('<floating mkbound="50" relativeweight="0.5" property="steel" />', "DEM/Chrono"),
])
def test_unsupported_floating_options_are_refused_by_name(tmp_path, xml, words):
    with pytest.raises(NotSupportedError) as e:
        load_case_def(_def_with(tmp_path, xml))
    assert words in str(e.value)


def test_a_floating_mk_without_particles_stops_gencase(tmp_path, sph_main):
    src = _def_with(tmp_path, '<floating mkbound="51" relativeweight="0.5" />')
    code, out, err = sph_main("gencase", src, tmp_path / "out")
    assert code == 2 and "draws no boundary particles with mkbound 51" in err
    assert not (tmp_path / "out" / "Fl.h5").exists()


def test_gencase_writes_the_bodies_mass_centre_and_inertia(tmp_path):
    out = prepare("floating_box", tmp_path, "fb", dp=DP)
    case = load_resolved_case(out)
    (body,) = case.floatings
    assert case.counts["casenfloat"] == body.count == 11 * 6            # 0.2 x 0.1 m solid box at dp 0.02
    assert body.massbody == pytest.approx(0.5 * 1000.0 * body.count * DP ** 2, rel=1e-12)
    data = read_particles(out / "CaseFloatingBox.h5")
    p = data.pos[body.begin:body.begin + body.count]
    assert np.all(data.type[body.begin:body.begin + body.count] == 2)    # floating, between moving and fluid
    np.testing.assert_allclose(body.center, [0.6, 0.0, 0.45], atol=1e-12)
    # point masses M/N on the 11 x 6 lattice: I_yy = M/N sum (x^2 + z^2) about the centre, in closed form
    ix = (np.arange(11) - 5) * DP
    iz = (np.arange(6) - 2.5) * DP
    iyy = body.massbody / 66 * (6 * (ix ** 2).sum() + 11 * (iz ** 2).sum())
    assert np.reshape(body.inertia, (3, 3))[1, 1] == pytest.approx(iyy, rel=1e-10)
    assert np.reshape(body.inertia, (3, 3))[1, 1] == pytest.approx(
        body.massbody / body.count * ((p[:, 0] - 0.6) ** 2 + (p[:, 2] - 0.45) ** 2).sum(), rel=1e-10)


def test_given_mass_centre_and_inertia_are_kept(tmp_path, sph_main):
    src = _def_with(tmp_path, '<floating mkbound="50"><massbody value="7.5" /><center x="0.61" y="0" z="0.44" />'
                              '<inertia x="0.1" y="0.2" z="0.3" /><velini x="0.1" y="0" z="0" /></floating>')
    code, out, err = sph_main("gencase", src, tmp_path / "out")
    assert code == 0, err
    assert "Floating mkbound 50: 66 particles, massbody 7.5 kg" in out and "center (0.61, 0, 0.44)" in out
    (body,) = load_resolved_case(tmp_path / "out").floatings
    assert body.massbody == 7.5 and body.center == (0.61, 0.0, 0.44) and body.velini == (0.1, 0.0, 0.0)
    assert np.allclose(np.reshape(body.inertia, (3, 3)), np.diag([0.1, 0.2, 0.3]))


def test_other_rigid_algorithms_and_mdbc_are_refused_at_run(tmp_path, sph_main):
    out = prepare("floating_box", tmp_path, "fb", dp=0.04, parameters={"RigidAlgorithm": 2, "TimeMax": 0.01})
    code, _, err = sph_main("run", out)
    assert code == 2 and "RigidAlgorithm = 2 (DEM) is not supported" in err


def _floating_rows(out):
    lines = (out / "data" / "FloatingMotion.csv").read_text().splitlines()
    return np.array([[float(v) for v in r.split(";")] for r in lines[1:]])


@pytest.mark.validation          # 13 s: make validate (the dp 0.04 checks below run in make test)
def test_the_floating_box_settles_at_archimedes_draft(tmp_path, sph_main):
    out = prepare("floating_box", tmp_path, "fb", dp=DP, parameters={"TimeMax": 1.5, "TimeOut": 0.05})
    code, _, err = sph_main("run", out, "--quiet")
    assert code == 0, err
    rows = _floating_rows(out)
    t, zc, wz = rows[:, 1], rows[:, 5], rows[:, 8]
    assert len(rows) == 31 and np.all(rows[:, 2] == 50)
    last = read_particles(out / "data" / "Part_0030.h5")
    assert last.pos.shape[0] == 66 + 441 + 1169                          # nothing excluded
    fluid = last.type == 3
    x, z = last.pos[fluid, 0], last.pos[fluid, 2]
    far = (x < 0.3) | (x > 0.9)                                          # the free surface away from the body
    cols = np.round(x[far] / DP).astype(int)
    surface = np.mean([z[far][cols == c].max() for c in np.unique(cols)]) + 0.5 * DP
    settled = t >= 0.55                                                  # the last heave period (~0.95 s)
    z_mean = zc[settled].mean()
    # relative weight 0.5: the centre of the (H + dp) high particle box is at the water line
    assert abs(z_mean - surface) < DP, (z_mean, surface)
    # the validation's score of the same run (sph validate floating, the sweep's floating_equilibrium_err): the
    # still-water level from the volumes; measured 5.8 % of the box height with DBC at dp 0.02
    from sphcli.sweep.metrics import compute
    assert compute(["floating_equilibrium_err"], out)["floating_equilibrium_err"] < 0.08
    assert np.abs(wz[t >= 1.0]).max() < 0.6 * np.abs(wz[t < 1.0]).max()  # the heave decays
    assert np.abs(rows[:, 3] - 0.6).max() < 1e-9                         # symmetric: no drift, no roll
    assert np.abs(rows[:, 10]).max() < 1e-9


def test_a_resumed_floating_run_continues_bit_for_bit(tmp_path, sph_main):
    a = prepare("floating_box", tmp_path, "a", dp=0.04, parameters={"TimeMax": 0.3, "TimeOut": 0.1})
    b = prepare("floating_box", tmp_path, "b", dp=0.04, parameters={"TimeMax": 0.3, "TimeOut": 0.1})
    assert sph_main("run", a, "--quiet")[0] == 0
    assert sph_main("run", b, "--quiet", "--tmax", "0.2")[0] == 0
    assert sph_main("run", b, "--quiet", "--resume", "--tmax", "0.3")[0] == 0
    ra, rb = _floating_rows(a), _floating_rows(b)
    assert ra.shape == rb.shape == (4, 18)
    np.testing.assert_array_equal(ra, rb)
    pa, pb = read_particles(a / "data" / "Part_0003.h5"), read_particles(b / "data" / "Part_0003.h5")
    np.testing.assert_array_equal(pa.pos, pb.pos)


def _with_initials(tmp_path, initials_xml):
    text = template("floating_box").read_text()
    src = tmp_path / "In_Def.xml"
    src.write_text(text.replace("<floatings>", f"<initials>{initials_xml}</initials>\n        <floatings>", 1))
    return src


def test_initials_set_velocities_and_random_displacements(tmp_path, sph_main):
    src = _with_initials(tmp_path, '<velocity mkfluid="0" x="0.3" y="0.2" z="-0.1" />'
                                   '<moverandom mkfluid="0" randomseed="7" dpxyz="0.001" />')
    base = prepare("floating_box", tmp_path, "base", dp=DP)
    code, _, err = sph_main("gencase", src, tmp_path / "out")
    assert code == 0, err
    a, b = read_particles(base / "CaseFloatingBox.h5"), read_particles(tmp_path / "out" / "In.h5")
    fluid = a.type == 3
    np.testing.assert_array_equal(b.vel[fluid], np.tile(np.float32([0.3, 0.0, -0.1]), (fluid.sum(), 1)))  # 2D: no y
    assert np.all(b.vel[~fluid] == 0)
    d = b.pos - a.pos
    assert np.all(d[~fluid] == 0) and np.all(d[:, 1] == 0)
    assert 0.0009 < np.abs(d[fluid][:, [0, 2]]).max() <= 0.001                # uniform in [-dpxyz, dpxyz]
    assert abs(d[fluid][:, 0].mean()) < 1e-4                                  # zero mean (1169 samples)
    code, _, _ = sph_main("gencase", src, tmp_path / "again")
    np.testing.assert_array_equal(read_particles(tmp_path / "again" / "In.h5").pos, b.pos)   # the seed fixes it


@pytest.mark.parametrize("xml, cls, words", [
    ('<velwave mkfluid="0" />', NotSupportedError, "<initials><velwave> is not supported yet"),
    ('<velocity mkfluid="3" x="1" y="0" z="0" />', CaseError, "draws no particles of mkfluid 3"),
    ('<moverandom mkbound="0" dpxyz="0.001" />', CaseError, "moves fluid particles only"),
])
def test_initials_mistakes(tmp_path, sph_main, xml, cls, words):
    src = _with_initials(tmp_path, xml)
    code, _, err = sph_main("gencase", src, tmp_path / "out")
    assert code == 2 and words in err, err


def test_a_heavy_body_sinks_and_comes_to_rest_on_the_bottom(tmp_path, sph_main):
    # an extreme case: relative weight 2, released at mid-depth. RigidAlgorithm 1's contact (the SPH pressure of
    # the walls, and the body's density raised by their continuity term) must stop it above the bed: no floating
    # particle reaches the wall's top row, it comes to rest, and nothing blows up or is lost
    text = template("floating_box").read_text().replace('relativeweight="0.5"', 'relativeweight="2.0"')
    text = text.replace('<point x="0.5" y="-1" z="0.4" />', '<point x="0.5" y="-1" z="0.2" />')
    dp = 0.04                                                            # coarse: the CI budget
    text = text.replace('<definition dp="0.02">', f'<definition dp="{dp}">')
    src = tmp_path / "Sink_Def.xml"
    src.write_text(text)
    out = tmp_path / "out"
    assert sph_main("gencase", src, out)[0] == 0
    code, _, err = sph_main("run", out, "--quiet", "--tmax", "1.2")
    assert code == 0, err
    rows = _floating_rows(out)
    t, zc, wz, fz = rows[:, 1], rows[:, 5], rows[:, 8], rows[:, 14]
    body = load_resolved_case(out).floatings[0]
    assert zc[-1] < 0.2                                                  # it sank (from 0.25)
    assert np.abs(wz[t >= 1.0]).max() < 0.02                             # and rests
    weight = body.massbody * 9.81
    assert abs(fz[-1] - weight) < 0.05 * weight                          # held: buoyancy + contact = weight
    last = read_particles(sorted((out / "data").glob("Part_*.h5"))[-1])
    floating = last.type == 2
    assert last.pos[floating, 2].min() > 0.5 * dp                        # above the wall's top row (z = 0)
    assert last.pos.shape[0] == read_particles(out / "Sink.h5").pos.shape[0]


@pytest.mark.parametrize("boundary", [1, 2])
def test_the_coarse_floating_box_settles_at_archimedes_draft(tmp_path, boundary):
    # the CI check at dp 0.04 (3 particle rows in the box), DBC and mDBC (Boundary 2, SlipMode 1: the normals turn
    # with the body, the densities come from the ghost nodes): within 0.4 dp (DBC) and 0.3 dp (mDBC) of Archimedes
    # (sph validate floating, 2 s: DBC 0.27 dp, mDBC 0.19 dp; at dp 0.01 0.56 and 0.14 dp), no particle lost
    from sphcli.validation import floating
    r = floating.run_case(0.04, 0.5, tmp_path, threads=None, tmax=1.5, boundary=boundary)
    assert r["excluded"] == 0
    assert abs(r["offset_over_dp"]) < (0.4 if boundary == 1 else 0.3), r["offset_over_dp"]
    t, zc = r["series"]
    assert np.abs(zc[t > 1.0] - r["z_archimedes"]).max() < np.abs(zc[t < 0.5] - r["z_archimedes"]).max()
