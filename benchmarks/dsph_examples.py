"""Probe: `sph gencase` on every DualSPHysics example XML of a folder, against GenCase 5.0's counts.

    python benchmarks/dsph_examples.py EXAMPLES_DIR [--counts gencase_counts.csv] [--timeout 300] [--only SUBSTR]
                                                    [--run STEPS]

For each ``*_Def.xml`` under EXAMPLES_DIR (sorted), runs our gencase in a child process (so one case that takes
too long or crashes cannot stop the table) into a temporary folder, and prints one row: the example, the result
(``ok`` or the first error line), the wall time, our particle count against GenCase's where ``gencase_counts.csv``
has the case, and the mk numbers whose counts differ (``mk:ours/gencase``). The counts file defaults to
``EXAMPLES_DIR/../gencase_counts.csv``; its ``case`` column is the XML's path relative to EXAMPLES_DIR's parent
(``main/01_DamBreak/CaseDambreak_Def.xml``). ``--run STEPS``: each case that generates is also started as
``sph run`` does (the run's own checks, every feature built) and advanced STEPS time steps; the row then ends with
``run: STEPS steps, S s`` or the run's error.

Why a probe and not a test: the examples are large (up to a million particles) and live outside the project; this
measures how much of DualSPHysics's tutorial set we generate, for the issue's table.
"""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:          # run as a script from a checkout: the project is importable
    sys.path.insert(0, str(REPO))


def _one(xml: str, steps: int = 0) -> dict:
    """Run gencase on one XML in this process: {'result': 'ok' | error line, 'total', 'per_mk'}."""
    import warnings as _w

    import numpy as np

    from sphcli.casedef import load_case_def
    from sphcli.errors import UserError
    from sphcli.gencase.build import gencase
    out: dict = {"result": "ok", "total": None, "per_mk": {}, "warnings": 0}
    try:
        with _w.catch_warnings(record=True) as caught, tempfile.TemporaryDirectory() as tmp:
            _w.simplefilter("always")
            case = load_case_def(xml)
            res = gencase(case, Path(tmp) / "out")
            out["total"] = int(res.counts["casenp"])
            out["per_mk"] = {int(b.mk): int(b.count) for b in res.mkblocks}
            out["warnings"] = len(res.warnings) + len(caught)
            if steps:
                from sphcli.run.runner import Run
                t0 = time.perf_counter()
                try:
                    run = Run(Path(tmp) / "out", progress=False, log=lambda *a: None)
                    for _ in range(steps):
                        run.sim.step()
                    out["run"] = f"run: {steps} steps, {time.perf_counter() - t0:.1f} s"
                except UserError as exc:
                    out["run"] = "run error: " + " ".join(exc.format().split())
                except Exception as exc:
                    out["run"] = f"run failed: {type(exc).__name__}: {exc}"
    except UserError as exc:
        out["result"] = "error: " + " ".join(exc.format().split())
    except MemoryError:
        out["result"] = "MemoryError"
    except Exception as exc:           # a bug: say which, the table goes on
        out["result"] = f"internal error: {type(exc).__name__}: {exc}"
    del np
    return out


def _read_counts(path: Path) -> dict:
    if not path.exists():
        return {}
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            per = {}
            for item in (r.get("per_mk") or "").split():
                mk, n = item.split(":")
                per[int(mk)] = int(n)
            rows[r["case"]] = {"total": int(r["total"]), "per_mk": per}
    return rows


def _short(text: str, root: Path) -> str:
    return text.replace(str(root) + "/", "")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("examples", nargs="?")
    ap.add_argument("--counts")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--only", default="")
    ap.add_argument("--run", type=int, default=0, metavar="STEPS")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(_one(args.one, args.run)))
        return 0
    if not args.examples:
        ap.error("EXAMPLES_DIR is required")
    root = Path(args.examples).resolve()
    counts = _read_counts(Path(args.counts) if args.counts else root.parent / "gencase_counts.csv")
    xmls = sorted(p for p in root.rglob("*_Def.xml") if args.only in str(p))
    n_ok = n_match = n_ref = n_run = 0
    print(f"{'example':<52} {'time':>6}  {'ours':>8} {'gencase':>8}  result / mk differences")
    for xml in xmls:
        rel = xml.relative_to(root.parent).as_posix()
        t0 = time.perf_counter()
        try:
            # in the case's folder, as a user runs it (sph run looks for motion files there too)
            p = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--one", str(xml), "--run",
                                str(args.run)], capture_output=True, text=True, timeout=args.timeout, cwd=xml.parent)
            lines = p.stdout.strip().splitlines()
            res = json.loads(lines[-1]) if lines and lines[-1].startswith("{") else {
                "result": f"crash (exit {p.returncode}): " + (p.stderr.strip().splitlines() or [""])[-1],
                "total": None, "per_mk": {}}
        except subprocess.TimeoutExpired:
            res = {"result": f"timeout ({args.timeout:g} s)", "total": None, "per_mk": {}}
        dt = time.perf_counter() - t0
        ref = counts.get(rel)
        ours = res.get("total")
        detail = _short(res["result"], xml.parent)
        if res["result"] == "ok":
            n_ok += 1
            if ref is not None:
                n_ref += 1
                mine = {int(k): v for k, v in res["per_mk"].items()}
                diffs = [f"{mk}:{mine.get(mk, 0)}/{ref['per_mk'].get(mk, 0)}"
                         for mk in sorted(set(mine) | set(ref["per_mk"]))
                         if mine.get(mk, 0) != ref["per_mk"].get(mk, 0)]
                if not diffs and ours == ref["total"]:
                    n_match += 1
                    detail = "ok, counts equal"
                else:
                    detail = "ok, mk ours/gencase " + " ".join(diffs)
            else:
                detail = "ok (no GenCase count)"
        if res.get("run"):
            detail += "; " + _short(res["run"], xml.parent)
            n_run += res["run"].startswith("run: ")
        print(f"{rel:<52} {dt:6.1f}  {ours if ours is not None else '-':>8} "
              f"{ref['total'] if ref else '-':>8}  {detail}", flush=True)
    print(f"\n{len(xmls)} XMLs: {n_ok} generate, {n_match} of {n_ref} with GenCase counts give equal counts per mk"
          + (f", {n_run} start sph run and take {args.run} steps" if args.run else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
