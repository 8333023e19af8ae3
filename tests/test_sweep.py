"""``sph sweep``: spec checks (one error line naming the key), grid expansion, the Pareto front, and a real sweep of
tiny dam breaks on a LocalCluster of two worker processes: DONE / FAILED files, sweep.csv, the plot, a resumed run,
a re-run that runs nothing, a run killed by its time limit. The runs are the conftest's dam break scene (dp 0.04
and 0.05, one thread; TimeMax 0.2 s reaches the first experimental front points), compiled once for the suite."""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import pytest

from sphcli.sweep import engine, task
from sphcli.sweep.report import pareto_front
from sphcli.sweep.spec import load_spec
from sphcli.validation.cases import template

DAMBREAK = template("dambreak2d").as_posix()


def write_spec(folder: Path, body: str, name="s.toml") -> Path:
    path = folder / name
    path.write_text(body)
    return path


BASE = f'case = "{DAMBREAK}"\ndrop = ["execution/special"]\n'


@pytest.mark.parametrize("body, key, expected", [
    (BASE + "metric = []\n", "metric", "did you mean 'metrics'"),
    (BASE + "[grid]\nViscosity = [0.01]\n", "grid.Viscosity", "did you mean 'Visco'"),
    (BASE + "[grid]\nCFLnumber = [0.1]\n", "grid.CFLnumber", "did you mean 'cflnumber'"),
    (BASE + "[set]\nDensityDT = 5\n", "set.DensityDT", "not one of 0, 1, 2, 3"),
    (BASE + "[grid]\ndp = [0.04, \"fine\"]\n", "grid.dp", "takes a number"),
    (BASE + "[grid]\ndp = [-0.04]\n", "grid.dp", "must be positive"),
    (BASE + "[grid]\ndp = []\n", "grid.dp", "empty list"),
    (BASE + "[set]\ngravity = 9.81\n", "set.gravity", "cannot be swept"),
    (BASE + "[set]\nTimeMax = 1\n[grid]\nTimeMax = [1, 2]\n", "grid.TimeMax", "also in [set]"),
    (BASE + "metrics = [\"front\"]\n", "metrics[0]", "unknown metric 'front'"),
    (BASE + "metrics = [\"ciem_Ev_measured\"]\n", "metrics[0]", "not shipped"),
    (BASE + "metrics = [\"dambreak_front_ko\"]\npareto = \"dambreak_front_mm\"\n", "pareto", "not one of"),
    (BASE + "threads = 0\n", "threads", ">= 1"),
    (BASE + "time_limit = -1\n", "time_limit", "seconds > 0"),
    ('drop = []\n', "case", "exactly one base case"),
    (BASE.replace("CaseDambreak2D_Def.xml", "Nothing_Def.xml"), "case", "does not exist"),
    (BASE + "[grid\ndp = 1\n", None, "not valid TOML"),
    (f'case = "{DAMBREAK}"\ndrop = ["execution/nothing"]\n', "drop[0]", "has no element execution/nothing"),
])
def test_bad_spec_is_one_error_line_naming_the_key(tmp_path, sph_main, body, key, expected):
    spec = write_spec(tmp_path, body)
    code, out, err = sph_main("sweep", spec, "--list")
    assert code == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {spec}"), err
    if key is not None:
        assert f": {key}: " in lines[0], err
    assert expected in lines[0], err
    assert "Traceback" not in err
    assert not (tmp_path / "s").exists()            # nothing written


def test_grid_and_run_lists_expand(tmp_path):
    spec = load_spec(write_spec(tmp_path, BASE + """
[set]
TimeMax = 0.5
[grid]
dp = [0.04, 0.02]
Visco = [0.01, 0.02]
[[runs]]
dp = [0.04, 0.02]
ViscoTreatment = 3
Visco = 1e-6
[[runs]]
dp = 0.04
Visco = 0.01
coefh = 1.8
[[runs]]
dp = 0.04
Visco = 0.02
"""))
    got = [r.params for r in spec.runs]
    assert got[:4] == [{"TimeMax": 0.5, "dp": 0.04, "Visco": 0.01}, {"TimeMax": 0.5, "dp": 0.04, "Visco": 0.02},
                       {"TimeMax": 0.5, "dp": 0.02, "Visco": 0.01}, {"TimeMax": 0.5, "dp": 0.02, "Visco": 0.02}]
    assert got[4:6] == [{"TimeMax": 0.5, "dp": d, "ViscoTreatment": 3, "Visco": 1e-6} for d in (0.04, 0.02)]
    assert got[6] == {"TimeMax": 0.5, "dp": 0.04, "Visco": 0.01, "coefh": 1.8}
    assert len(got) == 7                            # the last [[runs]] repeats a grid point: one run
    assert spec.varied == ["dp", "Visco", "ViscoTreatment", "coefh"]
    assert spec.threads == 1 and spec.time_limit is None and spec.out == tmp_path / "s"
    # each run's case file carries its values; ids differ
    tasks = engine.prepare(spec)
    assert len({t["run_id"] for t in tasks}) == 7
    xml = (Path(tasks[4]["run_dir"]) / "CaseDambreak2D_Def.xml").read_text()
    assert 'key="ViscoTreatment" value="3"' in xml and 'key="Visco" value="1e-06"' in xml and 'dp="0.04"' in xml
    assert "<special" not in xml
    assert '<coefh value="1.8"' in (Path(tasks[6]["run_dir"]) / "CaseDambreak2D_Def.xml").read_text()


def test_a_spec_that_varies_one_more_parameter_finds_the_runs_already_made(tmp_path):
    """Adding coefh runs to a dp x Visco spec renames every run id (the readable part lists the varied parameters);
    the runs whose case file is unchanged must keep their folders, or the sweep would run them again."""
    first = BASE + "[set]\nTimeMax = 0.2\n[grid]\ndp = [0.05]\ncoefh = [1.3]\nVisco = [0.01, 0.02]\n"
    tasks1 = engine.prepare(load_spec(write_spec(tmp_path, first)))
    (Path(tasks1[0]["run_dir"]) / task.DONE).write_text("{}")
    more = first + "[[runs]]\ndp = 0.05\nVisco = 0.01\ncoefh = 1.8\n"
    tasks2 = engine.prepare(load_spec(write_spec(tmp_path, more)))
    assert [t["run_id"] for t in tasks2[:2]] == [t["run_id"] for t in tasks1]
    assert tasks2[2]["run_id"].startswith("coefh1.8_Visco0.01-")
    assert sorted(p.name for p in (tmp_path / "s" / engine.RUNS).iterdir() if p.is_dir()) == \
        sorted(t["run_id"] for t in tasks2)


def test_report_writes_the_table_of_the_finished_runs_and_runs_nothing(tmp_path, sph_main):
    """`sph sweep --report`: a stopped (or running) sweep is tabled from its DONE records; the others are pending
    rows, and no run is started (no dask cluster, no run folder gains a part file)."""
    spec_path = write_spec(tmp_path, BASE + "[set]\nTimeMax = 0.2\n[grid]\ndp = [0.05, 0.04]\n")
    tasks = engine.prepare(load_spec(spec_path))
    done = {"run_id": tasks[0]["run_id"], "params": tasks[0]["params"], "status": "done", "particles": 100,
            "steps": 50, "wall_s": 2.0, "particle_steps_per_s": 2500.0, "metrics": {}}
    (Path(tasks[0]["run_dir"]) / task.DONE).write_text(json.dumps(done))
    code, out, err = sph_main("sweep", spec_path, "--report", "--quiet")
    assert code == 0, (out, err)
    assert "1 not finished (--report: not run)" in out
    rows = list(csv.DictReader(open(tmp_path / "s" / "sweep.csv")))
    assert [(r["run_id"], r["status"]) for r in rows] == [(tasks[0]["run_id"], "done"), (tasks[1]["run_id"], "pending")]
    assert rows[0]["particles"] == "100" and rows[1]["particles"] == ""
    assert not list(Path(tasks[1]["run_dir"]).glob("data/*"))


def test_pareto_front_of_known_points():
    cost = [1.0, 2.0, 3.0, 2.0, 4.0, float("nan"), 0.5]
    err = [0.5, 0.3, 0.3, 0.6, 0.1, 0.0, None]
    # (1, .5) (2, .3) (4, .1) are on it; (3, .3) is beaten by (2, .3); (2, .6) by (1, .5); NaN/None never
    assert pareto_front(cost, err) == [True, True, False, False, True, False, False]
    assert pareto_front([1.0, 1.0], [0.2, 0.2]) == [True, True]     # equal points do not beat each other


def test_validate_dambreak_sweep_writes_the_validation_case(tmp_path):
    """The spec `sph validate dambreak --sweep` builds gives the case file run_case gives (same run)."""
    from sphcli.sweep.validation import dambreak_spec_text
    from sphcli.validation.cases import edit_case
    spec = load_spec(write_spec(tmp_path, dambreak_spec_text([0.04, 0.02]), "sweep_dambreak.toml"))
    tasks = engine.prepare(spec)
    import math
    from sphcli.validation import dambreak

    def no_gauges(root):
        s = root.find("execution/special")
        s.getparent().remove(s)
    ref = edit_case(template("dambreak2d"), tmp_path / "ref" / "CaseDambreak2D_Def.xml", dp=0.02,
                    parameters={"TimeMax": dambreak.T_MAX / math.sqrt(2 * dambreak.G / dambreak.L) + 0.01,
                                "TimeOut": 0.01, "StepAlgorithm": 1}, xml_edit=no_gauges)
    assert (Path(tasks[1]["run_dir"]) / "CaseDambreak2D_Def.xml").read_bytes() == ref.read_bytes()
    assert spec.metrics == ["dambreak_front_ko", "dambreak_front_mm"]


def test_sweep_runs_records_resumes_and_skips(tmp_path, sph_main, monkeypatch):
    spec_path = write_spec(tmp_path, BASE + """
metrics = ["dambreak_front_ko", "dambreak_front_mm"]
threads = 1
time_limit = 300
out = "sw"
[set]
TimeMax = 0.2
TimeOut = 0.04
[[runs]]
dp = [0.04, 0.05]
[[runs]]
dp = 0.04
DtMin = 0.01
""")
    spec = load_spec(spec_path)
    tasks = engine.prepare(spec)
    # an interrupted run: dp 0.05 generated and run to t = 0.08 s only (parts 0-2 and their restarts)
    interrupted = tasks[1]
    rd = Path(interrupted["run_dir"])
    env = dict(os.environ, NUMBA_NUM_THREADS="1", PYTHONPATH=str(task.PROJECT_ROOT))
    task._call("gencase", ["gencase", "CaseDambreak2D_Def.xml", "."], rd, env, None, None)
    task._call("run", ["run", ".", "--tmax", "0.08", "--threads", "1", "--quiet"], rd, env, None, None)
    assert not task.run_complete(rd, 0.2)

    code, out, err = sph_main("sweep", spec_path, "--workers", "2", "--quiet")
    assert code == 0, err
    assert "3 runs in" in out and "0 finished before, 3 to run" in out
    runs = tmp_path / "sw" / "runs"
    done = sorted(runs.glob("*/DONE.json"))
    failed = sorted(runs.glob("*/FAILED.json"))
    assert len(done) == 2 and len(failed) == 1
    f = json.loads(failed[0].read_text())
    assert f["stage"] == "run" and "DtMin" in f["reason"] and f["params"]["DtMin"] == 0.01
    records = {json.loads(p.read_text())["params"]["dp"]: json.loads(p.read_text()) for p in done}
    assert records[0.05]["resumed"] is True and records[0.04]["resumed"] is False
    for dp, r in records.items():
        assert r["particles"] == {0.04: 1501, 0.05: 1001}[dp]
        assert r["steps"] > 0 and r["wall_s"] > 0 and r["particle_steps_per_s"] > 0
        assert 0 < r["metrics"]["dambreak_front_ko"] < 1 and 0 < r["metrics"]["dambreak_front_mm"] < 1
        assert abs(r["time"] - 0.2) < 1e-3
    with open(tmp_path / "sw" / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["status"] for r in rows] == ["done", "done", "failed"]
    assert rows[0]["dp"] == "0.04" and rows[0]["particles"] == "1501" and float(rows[0]["dambreak_front_ko"]) > 0
    assert "DtMin" in rows[2]["reason"]
    assert any(r["pareto"] == "1" for r in rows[:2]) and rows[2]["pareto"] == "0"
    assert (tmp_path / "sw" / "sweep_pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "2 run now" not in out and "3 run now, 0 finished before, 1 failed" in out

    # the same sweep again: nothing runs (no cluster is even started), the records are untouched
    stamps = {p: p.stat().st_mtime_ns for p in done + failed}
    monkeypatch.setattr(engine, "_connect", lambda *a: pytest.fail("a cluster was started"))
    code, out, err = sph_main("sweep", spec_path, "--quiet")
    assert code == 0, err
    assert "3 finished before, 0 to run" in out and "0 run now, 3 finished before, 1 failed" in out
    assert {p: p.stat().st_mtime_ns for p in done + failed} == stamps
    with open(tmp_path / "sw" / "sweep.csv") as fh:
        assert [r["status"] for r in csv.DictReader(fh)] == ["done", "done", "failed"]


def test_time_limit_kills_the_run_and_records_it(tmp_path):
    spec = load_spec(write_spec(tmp_path, BASE + "time_limit = 0.5\n[set]\nTimeMax = 0.1\nTimeOut = 0.02\n"
                                "dp = 0.04\n"))
    (t,) = engine.prepare(spec)
    r = task.execute_run(dict(t, retry_failed=False))
    assert r["status"] == "failed" and r["reason"].startswith("time limit (0.5 s per run)")
    saved = json.loads((Path(t["run_dir"]) / "FAILED.json").read_text())
    assert saved["reason"] == r["reason"]
    assert task.execute_run(dict(t, retry_failed=False))["skipped"] is True     # not retried unless asked


def test_scheduler_and_workers_exclude_each_other(tmp_path, sph_main):
    spec = write_spec(tmp_path, BASE + "[set]\ndp = 0.04\nTimeMax = 0.1\nTimeOut = 0.02\n")
    code, out, err = sph_main("sweep", spec, "--scheduler", "tcp://127.0.0.1:9", "--workers", "2")
    assert code == 2 and err.count("\n") == 1 and "give one of the two" in err


def test_validate_hydrostatic_sweep_writes_the_validation_case(tmp_path):
    """The spec `sph validate hydrostatic --sweep` builds gives the case file hydrostatic.run_case gives."""
    from sphcli.sweep.validation import hydrostatic_spec_text
    from sphcli.validation.cases import edit_case
    spec = load_spec(write_spec(tmp_path, hydrostatic_spec_text([0.04, 0.02]), "sweep_hydrostatic.toml"))
    tasks = engine.prepare(spec)
    ref = edit_case(template("hydrostatic2d"), tmp_path / "ref" / "CaseHydrostatic2D_Def.xml", dp=0.02,
                    parameters={"TimeMax": 2.0, "TimeOut": 0.1})
    got = sorted(Path(tasks[1]["run_dir"]).glob("*_Def.xml"))
    assert len(got) == 1 and got[0].read_bytes() == ref.read_bytes()
    assert spec.metrics == ["hydrostatic_press_err", "hydrostatic_vmax"]


def test_validate_waves_sweep_spec_is_the_hl_check(tmp_path, sph_main):
    """`sph validate waves --check hl --sweep` scores the template's wave with the piston metrics; --sweep with
    another check is one usage error."""
    from sphcli.sweep.validation import waves_spec_text
    spec = load_spec(write_spec(tmp_path, waves_spec_text([0.04, 0.02]), "sweep_waves.toml"))
    assert spec.metrics == ["piston_H_err", "piston_L_err"]
    tasks = engine.prepare(spec)
    assert len(tasks) == 2 and all(Path(t["run_dir"]).is_dir() for t in tasks)
    code, out, err = sph_main("validate", "waves", "--check", "flap", "--sweep", "--out", str(tmp_path / "v"))
    assert code == 2 and "--check hl" in out + err
