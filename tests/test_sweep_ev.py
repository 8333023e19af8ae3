"""``ciem_Ev`` as a sweep score (Altomare et al. 2023, App. B, against the sweep's reference run): synthetic run
folders with in-run velocity gauge CSVs in the format ``sph run`` writes (``GaugesVel_<name>.csv``), no simulation.
Identical runs score 0, velocities scaled by 1.1 score 0.1 (relative L1), the profiles agree with ``sph analyse ev``,
the reference is the finest run or the named one, a missing gauge file is one error naming the run and the file,
and a sweep whose runs are all DONE writes the scores into sweep.csv and the Pareto plot."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from sphcli.errors import UserError
from sphcli.sweep import crossrun, engine
from sphcli.sweep.crossrun import EvWindow, ev_between, score, select_reference, time_averaged_profiles
from sphcli.sweep.spec import load_spec
from sphcli.validation.cases import template

T = 6.0
POINTS = [(x, z) for x in (49.0, 49.5, 50.0, 50.5) for z in (-1.05, -0.75, -0.45)]
HEADER = "time [s];velx [m/s];vely [m/s];velz [m/s];posx [m];posy [m];posz [m]"


def mean_u(x, z):
    """A time-mean profile that changes sign along x (undertow offshore, onshore flow further in)."""
    return -0.1 + 0.05 * (x - 49.0) + 0.02 * z


def write_run(folder: Path, scale=1.0, tmax=36.0, points=POINTS) -> Path:
    """A run folder with one GaugesVel CSV per point: u = scale * (mean + wave orbital motion), 40 Hz."""
    folder.mkdir(parents=True, exist_ok=True)
    t = np.arange(0.0, tmax + 1e-9, 0.025)
    for x, z in points:
        u = scale * (mean_u(x, z) + 0.4 * np.sin(2 * np.pi * t / T - 0.2 * x))
        w = scale * 0.1 * np.cos(2 * np.pi * t / T - 0.2 * x)
        rows = [HEADER] + [f"{tt:.9g};{uu:.9g};0;{ww:.9g};{x:g};0;{z:g}" for tt, uu, ww in zip(t, u, w)]
        (folder / f"GaugesVel_x{x:05.2f}_z{z:+.2f}.csv").write_text("\n".join(rows) + "\n")
    return folder


WINDOW = EvWindow(period=T, t0=12.0)


def test_identical_runs_score_zero_and_scaled_velocities_score_the_scale(tmp_path):
    ref = time_averaged_profiles(write_run(tmp_path / "ref"), WINDOW)
    assert ref.nwaves == 4 and len(ref.names) == len(POINTS)
    same = time_averaged_profiles(write_run(tmp_path / "same"), WINDOW, ref.names)
    assert ev_between(same, ref) == {"ciem_Ev": 0.0, "ciem_Ev_error": 0.0}
    scaled = time_averaged_profiles(write_run(tmp_path / "scaled", scale=1.1), WINDOW, ref.names)
    got = ev_between(scaled, ref)
    assert got["ciem_Ev"] == pytest.approx(0.1, abs=1e-6)
    V_ref = np.array([np.mean([mean_u(x, z) for xx, z in POINTS if xx == x]) for x in (49.0, 49.5, 50.0, 50.5)])
    assert got["ciem_Ev_error"] == pytest.approx(0.1 * np.mean(np.abs(V_ref)), rel=1e-5)
    # the x range narrows the integral: only x 49.5..50.5 counts (still 0.1 for a uniform scale)
    assert ev_between(scaled, ref, (49.5, 50.5))["ciem_Ev"] == pytest.approx(0.1, abs=1e-6)


def test_profiles_file_gives_what_sph_analyse_ev_gives(tmp_path, sph_main):
    ref = time_averaged_profiles(write_run(tmp_path / "ref"), WINDOW)
    run = time_averaged_profiles(write_run(tmp_path / "run", scale=1.1), WINDOW, ref.names)
    a, b = crossrun.write_profiles(run), crossrun.write_profiles(ref)
    code, out, err = sph_main("analyse", "ev", a, b, "-o", tmp_path / "Ev")
    assert code == 0, err
    ev = float(out.split("E_v = ")[1].split()[0])
    assert ev == pytest.approx(ev_between(run, ref)["ciem_Ev"], rel=1e-5)


def test_missing_gauge_file_is_one_error_naming_the_run_and_the_file(tmp_path):
    ref = time_averaged_profiles(write_run(tmp_path / "ref"), WINDOW)
    run_dir = write_run(tmp_path / "run")
    gone = run_dir / "GaugesVel_x49.50_z-0.75.csv"
    gone.unlink()
    with pytest.raises(UserError) as exc:
        time_averaged_profiles(run_dir, WINDOW, ref.names)
    msg = exc.value.format()
    assert msg.startswith(f"{run_dir}: ") and gone.name in msg and "\n" not in msg
    with pytest.raises(UserError, match="no GaugesVel_"):
        time_averaged_profiles(tmp_path / "empty", WINDOW)
    short = write_run(tmp_path / "short", tmax=20.0)          # 1 period after t0, the reference has 4
    with pytest.raises(UserError, match="whole periods") as exc:
        time_averaged_profiles(short, EvWindow(T, 12.0, ref.nwaves), ref.names)
    assert "short" in exc.value.format()


def test_score_fills_done_runs_and_records_what_it_cannot_score(tmp_path):
    dirs = [write_run(tmp_path / "fine"), write_run(tmp_path / "coarse", scale=1.1), write_run(tmp_path / "broken"),
            tmp_path / "failed"]
    (dirs[2] / "GaugesVel_x50.00_z-0.45.csv").unlink()
    results = [{"run_id": d.name, "status": "done", "metrics": {}} for d in dirs[:3]]
    results.append({"run_id": "failed", "status": "failed", "reason": "run: unstable"})
    notes = score(results, dirs, ["ciem_Ev", "ciem_Ev_error"], 0, WINDOW, log=lambda s: None)
    assert results[0]["metrics"] == {"ciem_Ev": 0.0, "ciem_Ev_error": 0.0}
    assert results[1]["metrics"]["ciem_Ev"] == pytest.approx(0.1, abs=1e-6)
    assert results[2]["metrics"] == {"ciem_Ev": None, "ciem_Ev_error": None}
    assert str(dirs[2]) in results[2]["reason"] and "GaugesVel_x50.00_z-0.45.csv" in results[2]["reason"]
    assert results[3]["reason"] == "run: unstable" and "metrics" not in results[3]
    assert "not measurements" in notes[0] and "reference run fine" in notes[0]
    assert (dirs[1] / "EvProfiles.csv").is_file()
    # a reference that did not finish scores nothing, and says so
    results = [{"run_id": "fine", "status": "failed"}, {"run_id": "coarse", "status": "done", "metrics": {}}]
    notes = score(results, dirs[:2], ["ciem_Ev"], 0, WINDOW, log=lambda s: None)
    assert results[1]["metrics"] == {"ciem_Ev": None} and "FAILED: nothing scored" in notes[0]


def test_reference_is_the_finest_run_or_the_named_one():
    runs = [{"dp": 0.2, "Visco": 0.01}, {"dp": 0.1, "Visco": 0.01}, {"dp": 0.14, "Visco": 0.01}]
    assert select_reference(runs, None) == 1
    assert select_reference(runs, {"dp": 0.14}) == 2
    with pytest.raises(UserError, match="no run has dp = 0.05"):
        select_reference(runs, {"dp": 0.05})
    tied = runs + [{"dp": 0.1, "Visco": 0.028}]
    with pytest.raises(UserError, match="2 runs have the smallest dp 0.1: name one"):
        select_reference(tied, None)
    assert select_reference(tied, {"dp": 0.1, "Visco": 0.028}) == 3
    with pytest.raises(UserError, match="2 runs have dp = 0.1"):
        select_reference(tied, {"dp": 0.1})


def test_the_ciem_appendix_b_spec_expands_and_validates():
    spec = load_spec(Path(__file__).resolve().parents[1] / "cases" / "ciem_flume" / "sweep_appendixB.toml")
    assert len(spec.runs) == 19 and spec.metrics[:2] == ["ciem_Ev", "ciem_Ev_error"]
    ref = spec.runs[spec.reference_index].params
    assert ref["dp"] == 0.1 and ref["Visco"] == 0.028 and ref["ViscoTreatment"] == 1 and ref["coefh"] == 1.3
    assert spec.ev == EvWindow(None, 11.9, None, (49.0, 64.0))


DAMBREAK = template("dambreak2d").as_posix()
BASE = f'case = "{DAMBREAK}"\ndrop = ["execution/special"]\n[grid]\ndp = [0.04, 0.02]\nVisco = [0.01, 0.02]\n'


@pytest.mark.parametrize("top, key, expected", [
    ('metrics = ["ciem_Ev"]\n', "reference", "2 runs have the smallest dp 0.02: name one"),
    ('metrics = ["ciem_Ev"]\nreference = {dp = 0.01}\n', "reference", "no run has dp = 0.01"),
    ('metrics = ["ciem_Ev"]\nreference = {dp = 0.02, Visco = 0.02}\nev = {x = [64, 49]}\n', "ev.x", "xmin < xmax"),
    ('metrics = ["ciem_Ev"]\nreference = {dp = 0.02, Visco = 0.02}\nev = {t00 = 1}\n', "ev.t00", "did you mean"),
    ('metrics = ["dambreak_front_ko"]\nreference = {dp = 0.02}\n', "reference", "only goes with a cross-run"),
    ('metrics = ["ciem_Ev_measured"]\n', "metrics[0]", "not shipped"),
])
def test_bad_crossrun_spec_is_one_error_line(tmp_path, sph_main, top, key, expected):
    spec = tmp_path / "s.toml"
    spec.write_text(top + BASE)
    code, out, err = sph_main("sweep", spec, "--list")
    assert code == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {spec}: {key}: "), err
    assert expected in lines[0], err
    assert not (tmp_path / "s").exists()


def test_a_finished_sweep_writes_the_scores_to_csv_and_plot(tmp_path):
    """All runs DONE (no cluster starts): the engine scores them against dp 0.02 / Visco 0.02 and reports."""
    spec_path = tmp_path / "s.toml"
    spec_path.write_text('metrics = ["ciem_Ev", "ciem_Ev_error"]\nreference = {dp = 0.02, Visco = 0.02}\n'
                         'ev = {period = 6, t0 = 12}\n' + BASE)
    spec = load_spec(spec_path)
    tasks = engine.prepare(spec)
    scale = {(0.04, 0.01): 1.3, (0.04, 0.02): 1.2, (0.02, 0.01): 1.1, (0.02, 0.02): 1.0}
    for t, wall in zip(tasks, (1.0, 2.0, 4.0, 8.0)):
        d = write_run(Path(t["run_dir"]), scale=scale[(t["params"]["dp"], t["params"]["Visco"])])
        (d / "DONE.json").write_text(json.dumps({"run_id": t["run_id"], "params": t["params"], "status": "done",
                                                 "particles": 10, "steps": 5, "wall_s": wall, "metrics": {}}))
    assert all("ciem_Ev" not in t["metrics"] for t in tasks)     # a run's task never computes a cross-run metric
    res = engine.run_sweep(spec, progress=False, log=lambda s: None)
    with open(res["csv"]) as f:
        rows = list(csv.DictReader(f))
    ev = [float(r["ciem_Ev"]) for r in rows]
    assert ev == pytest.approx([0.3, 0.2, 0.1, 0.0], abs=1e-6)
    assert [r["reference"] for r in rows] == ["0", "0", "0", "1"] and [r["pareto"] for r in rows] == ["1"] * 4
    assert res["png"].is_file() and "not measurements" in res["notes"][0]
