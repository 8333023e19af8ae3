"""drawbathymetry, redrawnear and redraw (sphcli.gencase.draw_bathymetry; DualSPHysics's 18_Bathymetry tutorial).

GenCase 5.0 rejects these elements, so there are no GenCase counts to compare with: the tests check what the
module doc promises against geometry computed here (a plane bed, its ramps, a closed bed under a fill), and that
DualSPHysics's own 2D tutorial generates unchanged with a fluid that sits on the bed and is as deep at the paddle
as the tutorial's <depth>."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sphcli.casedef import load_case_def
from sphcli.errors import CaseError
from sphcli.gencase.draw_bathymetry import periodic_y
from tests.cli_helpers import sph
from tests.test_gencase_language import case_xml, nodes_by_mk, write

DATA = Path(__file__).resolve().parent / "data" / "dsph_examples"
FLUIDCOUNT = 9
BED, FLUID, UPPER = 10, 1, 11        # mk of mkbound 0, mkfluid 0, mkbound 1 (mkconfig fluidcount 9)


def _columns(case, mk):
    """{(i, j): sorted k} of the nodes of one mk."""
    ijk = case.lattice.key_ijk(case.node_keys[case.node_mk == mk])
    out = {}
    for i, j, k in ijk:
        out.setdefault((int(i), int(j)), []).append(int(k))
    return {c: sorted(v) for c, v in out.items()}


def _plane_xyz(tmp_path, fn, x=(0, 4), y=(0, 2), step=0.25, name="plane.xyz"):
    xs, ys = np.arange(x[0], x[1] + 1e-9, step), np.arange(y[0], y[1] + 1e-9, step)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel(), fn(X, Y).ravel()])
    np.savetxt(tmp_path / name, pts, fmt="%.6f", delimiter="\t")
    return name


def _bathy(file, grid="", extra="", zpoints=""):
    return f"""<setmkbound mk="0"/>
<drawbathymetry><zpoints file="{file}">{zpoints}</zpoints>
<grid dp="0.5"><initdomain><point x="0" y="0"/><size x="4" y="2"/></initdomain>{grid}</grid>
</drawbathymetry>{extra}"""


def test_plane_bed_is_the_plane_and_closed_under_a_fill(tmp_path):
    """A sloping plane z = 0.1 x + 0.05 y - 0.5 (3D, dp 0.1): each lattice column's bed nodes bracket the plane's
    height there (to the nearest node), no column over the grid is empty, and water filled from above holds no
    node at or below the bed in any column."""
    plane = lambda x, y: 0.1 * x + 0.05 * y - 0.5        # noqa: E731
    f = _plane_xyz(tmp_path, plane)
    water = """<setmkfluid mk="0"/><fillbox x="2" y="1" z="0.3"><modefill>void</modefill>
<point x="0" y="0" z="-1"/><size x="4" y="2" z="1.5"/></fillbox>"""
    c = load_case_def(write(tmp_path, case_xml(_bathy(f, extra=water), dp=0.1, pmin=(0, 0, -1), pmax=(4.15, 2.15, 1))))
    lat, bed, fluid = c.lattice, _columns(c, BED), _columns(c, FLUID)
    assert len(bed) == 41 * 21                            # every column over x 0..4, y 0..2
    for (i, j), ks in bed.items():
        zc = plane(lat.ref[0] + i * lat.dp, lat.ref[1] + j * lat.dp)
        k_near = int(np.floor((zc - lat.ref[2]) / lat.dp + 0.5))
        assert ks[0] <= k_near <= ks[-1] and ks[-1] - ks[0] <= 1, ((i, j), ks, zc)
        if (i, j) in fluid:
            assert min(fluid[(i, j)]) > ks[-1], ((i, j), fluid[(i, j)], ks)
    # fillbox fills nodes whose whole cell is in its box: every column but the box's edge ones has water
    assert len(fluid) == 39 * 19


def test_expands_ramp_and_flat_strip(tmp_path):
    """<xmin size="1" z="0.5" size2="1" z2="0.5">: a flat bed at z 0 grows 1 m to the left rising linearly to 0.5,
    then a flat 1 m strip at 0.5 (2D, dp 0.05): the bed's top node per column follows that profile."""
    f = _plane_xyz(tmp_path, lambda x, y: 0 * x)
    ex = '<expands><xmin size="1" z="0.5" size2="1" z2="0.5"/></expands>'
    c = load_case_def(write(tmp_path, case_xml(_bathy(f, grid=ex), dp=0.05, pmin=(-2.5, 1, -0.5),
                                               pmax=(4.5, 1, 1))))
    lat = c.lattice
    for (i, _j), ks in _columns(c, BED).items():
        x = lat.ref[0] + i * lat.dp
        want = 0.5 if x <= -1 else (-x * 0.5 if x < 0 else 0.0)
        k_near = int(np.floor((want - lat.ref[2]) / lat.dp + 0.5))
        assert ks[0] <= k_near <= ks[-1], (x, ks, want)
    xs = [lat.ref[0] + i * lat.dp for (i, _j) in _columns(c, BED)]
    assert min(xs) == pytest.approx(-2.0) and max(xs) == pytest.approx(4.0)


def test_periodicy_joins_the_y_edges():
    """periodic_y: both edge rows on their mean, rows beyond flatwidth + rampwidth untouched, linear between."""
    ys = np.arange(0, 10.5, 0.5)
    z = np.tile(ys, (3, 1)) * 0.1 + np.arange(3)[:, None]
    out = periodic_y(ys, z, rampwidth=2.0, flatwidth=1.0)
    np.testing.assert_allclose(out[:, 0], out[:, -1])
    np.testing.assert_allclose(out[:, 0], 0.5 * (z[:, 0] + z[:, -1]))
    mid = (ys >= 3.0) & (ys <= 7.0)
    np.testing.assert_allclose(out[:, mid], z[:, mid])
    w = 1.0 - (2.0 - 1.0) / 2.0                          # y = 2: halfway through the ramp
    np.testing.assert_allclose(out[:, 4], w * 0.5 * (z[:, 0] + z[:, -1]) + (1 - w) * z[:, 4])


def test_redrawnear_bottom_times_and_redraw(tmp_path):
    """A one-node-thick bed row (2D) thickened by redrawnear void->bound, bottom, times 3: 4 rows; then a fill of
    mkbound 1 above, redrawnear bound mk 1 next to mkbound 0 (26-neighbourhood) times 2 repaints the 2 rows above
    the bed with mkbound 0, and redraw mkbound 1 under setmkvoid erases the rest of the fill."""
    row = """<setmkbound mk="0"/><drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0"/>
<size x="1" y="0" z="0"/></drawbox>"""
    near = """<redrawnear targettp="void" bordertp="bound" times="3"><dirfilter>bottom</dirfilter></redrawnear>"""
    c = load_case_def(write(tmp_path, case_xml(row + near, dp=0.1, pmin=(-1, 0, -1), pmax=(2, 0, 2))))
    assert nodes_by_mk(c) == {BED: 11 * 4}
    up = """<setmkbound mk="1"/><fillbox x="0.5" y="0" z="0.5"><modefill>void</modefill>
<point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></fillbox>
<setmkbound mk="0"/><redrawnear targettp="bound" targetmk="1" bordertp="bound" bordermk="0" times="2"/>
<setmkvoid/><redraw mkbound="1"/>"""
    c = load_case_def(write(tmp_path, case_xml(row + up, dp=0.1, pmin=(-1, 0, -1), pmax=(2, 0, 2))))
    counts = nodes_by_mk(c)
    assert UPPER not in counts
    # fillbox fills the nodes whose whole cell is inside: x 0.1..0.9 (9 columns), z 0.1..0.9; two rows of them
    assert counts[BED] == 11 + 9 * 2


@pytest.mark.parametrize("bad,msg", [
    ('<redrawnear targettp="air" bordertp="bound"/>', "targettp"),
    ('<redrawnear targettp="void" bordertp="bound"><dirfilter>down</dirfilter></redrawnear>', "dirfilter"),
    ('<redraw/>', "exactly one of mkbound"),
    ('<redrawnear targettp="void" bordertp="bound" times="0"/>', "times=0"),
])
def test_redraw_errors_name_the_element(tmp_path, bad, msg):
    with pytest.raises(CaseError, match=msg):
        load_case_def(write(tmp_path, case_xml('<setmkbound mk="0"/>' + bad)))


def test_bad_soundings_file_is_one_error_with_its_line(tmp_path):
    (tmp_path / "bad.xyz").write_text("0 0 1\n1 0 1\n1 1 oops\n")
    code, _out, err = sph("gencase", write(tmp_path, case_xml(_bathy("bad.xyz"), pmin=(0, 0, -1),
                                                                pmax=(4, 2, 1))), tmp_path / "out")
    assert code != 0 and "bad.xyz:3" in err and "three numbers" in err and "Traceback" not in err
    f = _plane_xyz(tmp_path, lambda x, y: 0 * x)
    sel = '<selection><point x="50" y="50"/><size x="1" y="1"/></selection>'
    with pytest.raises(CaseError, match="no sounding"):
        load_case_def(write(tmp_path, case_xml(_bathy(f, zpoints=sel), pmin=(0, 0, -1), pmax=(4, 2, 1))))


def test_dualsphysics_bathymetry2d_tutorial_generates_unchanged(tmp_path):
    """DualSPHysics's CaseBathymetry2D_Def.xml, unchanged, with the soundings it needs (tests/data: the tutorial's
    Bathymetry.xyz rows within 12 m of its 2D plane; the full file gives the same particles): the bed is 4 nodes
    thick (redrawnear bottom, times 3), the fluid sits on it in every column and is as deep at the paddle as the
    tutorial's <depth> 5.5 m within sph run's paddle check (max(2 dp, 5 %)); mkbound 10 is the piston."""
    code, out, err = sph("gencase", DATA / "CaseBathymetry2D_Def.xml", tmp_path / "out")
    assert code == 0, err
    c = load_case_def(DATA / "CaseBathymetry2D_Def.xml")
    bed, fluid = _columns(c, BED), _columns(c, FLUID)
    thick = [ks[-1] - ks[0] + 1 for ks in bed.values()]
    assert np.median(thick) >= 4
    for col, ks in fluid.items():
        if col in bed:
            assert min(ks) > max(bed[col]), col
    lat = c.lattice
    front = [ks for (i, _j), ks in fluid.items() if 1.0 < lat.ref[0] + i * lat.dp < 2.0]
    depth = np.mean([(max(k) - min(k) + 1) * lat.dp for k in front])
    assert abs(depth - 5.5) <= max(2 * lat.dp, 0.05 * 5.5), depth
    assert (tmp_path / "out" / "CaseBathymetry2D_Bathymetry_Grid.vtk").is_file()
