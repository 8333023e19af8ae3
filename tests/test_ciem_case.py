"""cases/ciem_flume: the case XML is what make_case.py writes, gencase at dp 0.2 (coarsest the Makefile smoke uses),
the wedge is a moving piston with AWAS whose gauge is in the fluid, the gauge lists match the paper's positions, and a
few steps run and convert to MeasureTool-layout CSVs. (The full chain is `make -C cases/ciem_flume smoke`.)"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sphcli.casedef import load_case_def, load_resolved_case
from sphcli.gencase.build import gencase
from sphcli.measure.csvio import read_measure_csv
from sphcli.run.motion import build_motion_driver
from sphcli.io.partio import read_particles
from sphcli.run.runner import Run

CASE = Path(__file__).resolve().parents[1] / "cases" / "ciem_flume"
sys.path.insert(0, str(CASE))
import make_case  # noqa: E402


def test_template_is_reproducible():
    assert (CASE / "CaseCIEM_Def.xml").read_text() == make_case.xml()
    assert sorted(make_case.swl_gauges())[0] == 5.0 and max(make_case.swl_gauges()) == 80.0
    for x in make_case.NAMED + make_case.VEL_X:
        assert x in make_case.swl_gauges()
    pts = make_case.vel_points()
    assert {p[0] for p in pts} == set(make_case.VEL_X)
    assert all(make_case.bed_z(x) < z <= make_case.TROUGH_Z for x, z in pts)


def test_template_setup_is_the_papers():
    root = load_case_def(CASE / "CaseCIEM_Def.xml", require_parameters=True)
    p = root.parameters
    assert p["Kernel"] == 2 and p["StepAlgorithm"] == 2 and p["DensityDT"] == 2
    assert float(p["Visco"]) == 0.028 and float(p["ViscoBoundFactor"]) == 0 and float(p["DensityDTvalue"]) == 0.1
    assert float(p["RhopOutMin"]) == 700 and float(p["RhopOutMax"]) == 1300
    assert root.constantsdef.coefh == 1.3
    assert root.definition.dp == 0.01
    assert p["Boundary"] == 2 and p["SlipMode"] == 1        # mDBC, velocity 0 (paper, sec. 3)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    d = tmp_path_factory.mktemp("ciem")
    xml = d / "CaseCIEM_Def.xml"
    make_case.main(["--dp", "0.2", "--tmax", "0.06", "--tout", "0.03", "--out", str(xml)])
    gencase(load_case_def(xml), d / "out")
    return d / "out"


def test_gencase_coarse_paddle_and_awas(coarse):
    case = load_resolved_case(coarse)
    init = read_particles(case.particles_path)
    drv = build_motion_driver(case, init, coarse)
    assert drv.mks == [1] and (drv.moving_obj == 0).sum() > 50
    cfg, pm = drv.pistons[0]
    assert pm.order == 2 and abs(pm.L - 29.08) < 0.01 and abs(pm.stroke - 0.963) < 0.001
    assert len(drv.awas) == 1 and abs(drv.awas[0].face_x) <= 0.2
    # the bed: fixed particles follow the reconstructed profile (top layer within one dp of it)
    fixed = init.pos[init.type == 0]
    for x in (10.0, 55.9, 58.5, 75.0):
        col = fixed[np.abs(fixed[:, 0] - x) < 0.11]
        assert abs(col[:, 2].max() - make_case.bed_z(x)) <= 0.2 + 1e-9
    fluid = init.pos[init.type == 3]
    assert fluid[:, 2].max() <= 0.0 + 1e-9 and fluid[:, 0].min() > 0.0


def test_few_steps_and_conversion(coarse):
    run = Run(coarse, threads=2, progress=False, log=lambda *a: None)
    run.run()
    assert (coarse / "AWAS_mkbound1.csv").exists()
    r = subprocess.run([sys.executable, str(CASE / "inrun2measure.py"), str(coarse)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    e = read_measure_csv(coarse / "ciem_Elevation.csv")
    assert len(e.columns) == len(make_case.swl_gauges()) and len(e.time) >= 3
    still = e.positions["x"] < 77      # wet gauges read the still water level at the start
    assert np.all(np.abs(e.data[0, still]) < 0.2)
    v = read_measure_csv(coarse / "ciem_Vel.csv")
    assert len(v.columns) == 3 * len(make_case.vel_points())
    n = read_measure_csv(coarse / "ciem_ElevationNamed.csv")
    assert len(n.columns) == len(make_case.NAMED)


def test_make_smoke_pipeline_writes_every_file():
    # the Makefile pipeline end to end at dp 0.2 for 1 s: gencase -> run -> gauges -> measure -> analyse;
    # the smoke target itself checks that each of its CSV and PNG files exists and is not empty
    res = subprocess.run(["make", "-C", str(CASE), "smoke"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "smoke: all" in res.stdout and "files present" in res.stdout


@pytest.mark.parametrize("dp", [0.14, 0.1, 0.05])
def test_gencase_mdbc_normals_valid_at_the_makefile_resolutions(tmp_path, dp):
    # the default main job (dp 0.1), the finer DP=0.05 and Appendix B's dp 0.14 must pass gencase's normal
    # validation (every boundary normal finite, unit, bdist > 0, wet ones facing the fluid): a regression of dp 0.1
    # and 0.05 failed once; dp 0.14 failed on one wedge node 2 dp behind the wet face, within 2h of the water, whose
    # nearest face is the dry back (it now takes the wet-facing normal of its placed neighbours)
    xml = tmp_path / "CaseCIEM_Def.xml"
    make_case.main(["--dp", str(dp), "--tmax", "1", "--out", str(xml)])
    res = gencase(load_case_def(xml), tmp_path / "out")
    n = res.data.extra["normal"]
    bound = res.data.type != 3
    assert np.allclose(np.linalg.norm(n[bound], axis=1), 1.0, atol=1e-6)
    assert (res.data.extra["bdist"][bound] > 0).all()
