"""cases/mdbc_bed3d through the CLI (sph gencase, sph run): a 3D tank with a VTK bed sheet (flat, then a 1:4 slope;
3 layers under it) and a filled STL box standing on the slope, a fillbox water column released against it, mDBC
(Boundary 2). Checks: exit codes, per-shape particle counts printed at gencase, a finite unit normal and a positive
bdist for every boundary particle, no NaN, no particle excluded, no fluid particle below the bed by more than dp.
Prints the particle counts, steps and wall times."""
import importlib.util
import re
import shutil
import time

import numpy as np
import trimesh
from click.testing import CliRunner

from sphcli.cli import cli
from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.validation.cases import CASES_DIR

CASE = CASES_DIR / "mdbc_bed3d"
TMAX = 0.1            # ~260 steps at dp 0.04: the column collapses and its front runs onto the slope


def _geometry_module():
    spec = importlib.util.spec_from_file_location("mdbc_bed3d_geometry", CASE / "make_geometry.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_mdbc_bed3d_geometry_files_current(tmp_path):
    geo = _geometry_module()
    geo.main(tmp_path)
    assert (tmp_path / "bed.vtk").read_text() == (CASE / "bed.vtk").read_text()
    a, b = trimesh.load(tmp_path / "body.stl"), trimesh.load(CASE / "body.stl")
    assert a.is_watertight and b.is_watertight
    assert np.allclose(a.bounds, b.bounds, atol=1e-6) and np.allclose(b.bounds, [geo.BODY_LO, geo.BODY_HI])


def test_mdbc_bed3d_cli(tmp_path):
    geo = _geometry_module()
    src = tmp_path / "case"
    shutil.copytree(CASE, src, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    out = tmp_path / "out"
    r = CliRunner()
    t0 = time.perf_counter()
    res = r.invoke(cli, ["gencase", str(src / "CaseMdbcBed3D_Def.xml"), str(out)])
    t_gen = time.perf_counter() - t0
    assert res.exit_code == 0, res.output
    assert "3D, dp = 0.04 m" in res.output
    # per-shape counts: the bed (VTK surface), the side walls, the body (STL, filled), the fillbox water
    kept = {}
    for cmd, rest in re.findall(r"^\s+line\s+\d+\s+(\w+)\s+(.*)$", res.output, re.M):
        m = re.search(r"drawn\s+(\d+)\s+kept\s+(\d+)", rest)
        key = "bed" if "bed.vtk" in rest else "body" if "body.stl" in rest else cmd
        kept[key] = int(m.group(2))
    assert set(kept) == {"bed", "drawbox", "body", "fillbox"}, res.output
    assert all(v > 0 for v in kept.values()), kept
    assert "bed.vtk (surface, layers 0,-1,-2)" in res.output and "body.stl (filled" in res.output
    m = re.search(r"^mDBC normals.*$", res.output, re.M)
    assert m and "mesh bed.vtk" in m.group(0) and "mesh body.stl" in m.group(0), res.output

    init = read_particles(out / "CaseMdbcBed3D.h5")
    c = init.counts
    nb = c["casenp"] - c["casenfluid"]
    assert c["casenfluid"] == kept["fillbox"] and nb == kept["bed"] + kept["drawbox"] + kept["body"]
    bound = init.type != TYPE_FLUID
    nrm, bd = init.extra["normal"][bound], init.extra["bdist"][bound]
    assert len(nrm) == nb
    assert np.all(np.isfinite(nrm)) and np.allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-6)
    assert np.all(np.isfinite(bd)) and np.all(bd > 0)
    dp = init.constants["dp"]
    # bed particles (mk 10: mkbound 0): the normals of those under the open sheet's faces are the face normal, up
    bedp = init.mk[bound] == 10
    assert np.all(nrm[bedp, 2] > 0.9)

    t0 = time.perf_counter()
    res = r.invoke(cli, ["run", str(out), "--tmax", str(TMAX), "--tout", "0.05", "--quiet"])
    t_run = time.perf_counter() - t0
    assert res.exit_code == 0, res.output
    m = re.search(r"(\d+) steps in .*?(\d+) particles excluded", res.output)
    assert m, res.output
    steps, excluded = int(m.group(1)), int(m.group(2))
    parts = list_parts(out)
    last = read_particles(parts[-1][1])
    fl = last.type == TYPE_FLUID
    zbed = geo.bed_z(last.pos[fl, 0])
    print(f"\nmdbc_bed3d dp {dp:g} (CLI): {c['casenp']} particles (bed {kept['bed']}, walls {kept['drawbox']}, "
          f"body {kept['body']}, fluid {kept['fillbox']}); gencase {t_gen:.1f} s; run to {last.time:.3f} s: "
          f"{steps} steps, wall {t_run:.1f} s, excluded {excluded}; fluid front x {last.pos[fl, 0].max():.3f} m, "
          f"min height over the bed {np.min(last.pos[fl, 2] - zbed):.4f} m")
    assert excluded == 0 and last.n == c["casenp"]
    assert last.time >= TMAX - 1e-9
    assert np.all(np.isfinite(last.pos)) and np.all(np.isfinite(last.vel)) and np.all(np.isfinite(last.rhop))
    assert np.all(last.pos[fl, 2] >= zbed - dp)                       # no fluid through the bed
    assert last.pos[fl, 0].max() > 0.45                                # the column has started to collapse
