"""mDBC on real geometry: the 3D dam break with an obstacle (cases/dambreak3d, DualSPHysics's CaseDambreak layout)
and the 2D case with a VTK bed polyline and an STL body (cases/mdbc_bed2d) through the CLI (sph gencase, sph run):
no NaN, no exclusion, particle counts and wall times printed."""
import shutil
import time

import numpy as np
from click.testing import CliRunner

from sphcli.cli import cli
from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import CASES_DIR, prepare


def test_dambreak3d_mdbc_runs(tmp_path):
    out = prepare("dambreak3d", tmp_path, "d3", dp=0.05, parameters={"TimeMax": 0.3, "TimeOut": 0.1})
    run = Run(out, threads=1, progress=False, log=lambda *a: None)
    t0 = time.perf_counter()
    s = run.run()
    wall = time.perf_counter() - t0
    sim = run.sim
    print(f"\ndambreak3d dp 0.05 to 0.3 s: {sim.ntotal} particles ({sim.nbound} boundary, {sim.ntotal - sim.nbound} "
          f"fluid), {s['steps']} steps, wall {wall:.1f} s, excluded {sim.ntotal - sim.n}")
    assert sim.n == sim.ntotal
    last = read_particles(list_parts(out)[-1][1])
    assert np.all(np.isfinite(last.pos)) and np.all(np.isfinite(last.rhop))
    fluid = last.type == TYPE_FLUID
    assert last.pos[fluid, 0].max() > 0.6                   # the column has collapsed and moves on


def test_mdbc_bed2d_cli(tmp_path):
    src = tmp_path / "case"
    shutil.copytree(CASES_DIR / "mdbc_bed2d", src)
    r = CliRunner()
    res = r.invoke(cli, ["gencase", str(src / "CaseMdbcBed2D_Def.xml"), str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert "bed.vtk" in res.output and "body.stl" in res.output and "mDBC normals" in res.output
    t0 = time.perf_counter()
    res = r.invoke(cli, ["run", str(tmp_path / "out"), "--tmax", "0.4", "--quiet"])
    wall = time.perf_counter() - t0
    assert res.exit_code == 0, res.output
    last = read_particles(list_parts(tmp_path / "out")[-1][1])
    print(f"\nmdbc_bed2d dp 0.02 to 0.4 s (CLI): {last.n} particles, wall {wall:.1f} s")
    assert last.n == last.counts["casenp"] and np.all(np.isfinite(last.rhop))
