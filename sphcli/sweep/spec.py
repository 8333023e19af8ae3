"""The sweep spec (TOML), checked completely before anything runs or is written.

    case = "../dambreak2d/CaseDambreak2D_Def.xml"   # base case, relative to the spec; or:
    # maker = "make_case.py"                        # a script writing the base case to `--out PATH`
    # maker_args = ["--tmax", "36"]                 # its other arguments
    # maker_output = "CaseCIEM_Def.xml"             # the file name it is given (the case's name)
    drop = ["execution/special"]    # elements removed from the base case (e.g. in-run gauges)
    metrics = ["dambreak_front_ko"] # names of sphcli.sweep.metrics.METRICS (`sph sweep --list-metrics`)
    pareto = "dambreak_front_ko"    # the metric of the Pareto plot (default: the first)
    threads = 1                     # numba threads per run (default 1)
    time_limit = 600                # seconds per run, gencase + run (default: none)
    out = "sweep_dambreak"          # the sweep folder, relative to the spec (default: the spec's name)
    reference = {dp = 0.02}         # cross-run metrics (ciem_Ev): the reference run (default: the smallest dp)
    ev = {t0 = 12, x = [49, 64]}    # ciem_Ev's window: period (default the case's piston), t0, nwaves; x range

    [set]                           # every run
    TimeMax = 0.5
    [grid]                          # the cartesian product of the lists
    dp = [0.04, 0.02]
    Visco = [0.01, 0.02]
    [[runs]]                        # more parameter sets; a list inside one is a small grid of its own
    dp = 0.02
    ViscoTreatment = 3
    Visco = 1e-6

A parameter is ``dp`` (``<definition dp>``), an ``<execution><parameters>`` key (DualSPHysics's names, the case
model's table :data:`sphcli.casedef.parameters.PARAMETERS`) or a ``<constantsdef>`` value (``coefh``, ``cflnumber``...,
:data:`sphcli.casedef.constantsdef.KNOWN`). Values are checked against the parameter's type and choices here; the
rest (a coefh with hdp given, TimeOut > TimeMax...) is the case model's check at each run's gencase.
"""
from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from sphcli.casedef.constantsdef import KNOWN as CONSTANT_NAMES
from sphcli.casedef.parameters import BOOL, FLOAT, INT, PARAMETERS, STR
from sphcli.casedef.xmlutil import nearest
from sphcli.errors import UserError

try:
    import tomllib
except ModuleNotFoundError:          # Python 3.10
    import tomli as tomllib

TOP_KEYS = ("case", "maker", "maker_args", "maker_output", "drop", "metrics", "pareto", "threads", "time_limit",
            "out", "set", "grid", "runs", "reference", "ev")
# constants with more than a `value` attribute: not a single number to sweep
_NOT_SWEEPABLE = {"lattice": "bound= and fluid= attributes", "gravity": "x, y and z attributes",
                  "eps": "ignored by the solver (deprecated in DualSPHysics)"}
SWEEP_CONSTANTS = sorted(CONSTANT_NAMES - set(_NOT_SWEEPABLE))


@dataclass
class RunSet:
    """One run: its parameter values (spec order) and where each came from (for messages)."""
    params: dict
    origin: dict = field(default_factory=dict)


@dataclass
class SweepSpec:
    path: Path
    case: Path | None
    maker: Path | None
    maker_args: list
    maker_output: str
    drop: list
    metrics: list
    pareto: str | None
    threads: int
    time_limit: float | None
    out: Path
    runs: list               # list[RunSet]
    reference_index: int | None = None     # the cross-run metrics' reference run (index in runs)
    ev: object = None                      # sphcli.sweep.crossrun.EvWindow when a cross-run metric is asked for

    @property
    def varied(self) -> list[str]:
        """The parameters whose values differ between runs, in spec order."""
        keys = []
        for r in self.runs:
            keys += [k for k in r.params if k not in keys]
        return [k for k in keys if len({repr(r.params.get(k)) for r in self.runs}) > 1]


def kind_of(name: str) -> str:
    """'dp', 'parameter' or 'constant'; raises KeyError for a name the case model does not know."""
    if name == "dp":
        return "dp"
    if name in PARAMETERS:
        return "parameter"
    if name in SWEEP_CONSTANTS:
        return "constant"
    raise KeyError(name)


def _fail(spec_path, key: str, what: str):
    return UserError(f"{key}: {what}", file=str(spec_path))


def _check_value(spec_path, key: str, name: str, value):
    """A single value of parameter ``name`` (TOML-typed) as the case XML will hold it."""
    try:
        kind = kind_of(name)
    except KeyError:
        if name in _NOT_SWEEPABLE:
            raise _fail(spec_path, key, f"<{name}> cannot be swept ({_NOT_SWEEPABLE[name]})") from None
        known = ["dp", *PARAMETERS, *SWEEP_CONSTANTS]
        raise _fail(spec_path, key, f"unknown parameter {name!r}{nearest(name, known)}: expected dp, an "
                    f"<execution><parameters> key (TimeMax, Visco, DensityDT...) or a <constantsdef> value "
                    f"(coefh, cflnumber...)") from None
    if isinstance(value, (dict, list)):
        raise _fail(spec_path, key, f"expected one value of {name}, got a {type(value).__name__}")
    ptype = PARAMETERS[name].type if kind == "parameter" else FLOAT
    if ptype == STR:
        if not isinstance(value, str):
            raise _fail(spec_path, key, f"{name} takes a string, got {value!r}")
        return value
    if ptype == BOOL:
        if isinstance(value, bool) or value in (0, 1):
            return bool(value)
        raise _fail(spec_path, key, f"{name} takes true/false, got {value!r}")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(spec_path, key, f"{name} takes a number, got {value!r}")
    if not math.isfinite(value):
        raise _fail(spec_path, key, f"{name} must be finite, got {value!r}")
    if ptype == INT:
        if value != int(value):
            raise _fail(spec_path, key, f"{name} takes an integer, got {value!r}")
        value = int(value)
        choices = PARAMETERS[name].choices
        if choices and value not in choices:
            raise _fail(spec_path, key, f"{name} = {value} is not one of {', '.join(map(str, choices))}")
        return value
    if name == "dp" and value <= 0:
        raise _fail(spec_path, key, f"dp must be positive, got {value!r}")
    return float(value)


def _block(spec_path, where: str, table, fixed: dict) -> list[RunSet]:
    """The runs of one [grid] / [[runs]] table: the cartesian product of its list values, over ``fixed``."""
    if not isinstance(table, dict):
        raise _fail(spec_path, where, f"expected a table of parameter = value or [values], got {table!r}")
    axes = []
    for name, value in table.items():
        key = f"{where}.{name}"
        values = value if isinstance(value, list) else [value]
        if not values:
            raise _fail(spec_path, key, "an empty list gives no run: give at least one value")
        checked = [_check_value(spec_path, key, name, v) for v in values]
        if len({repr(v) for v in checked}) < len(checked):
            raise _fail(spec_path, key, f"repeats a value: {values!r}")
        axes.append((name, checked))
    runs = []
    for combo in itertools.product(*[vals for _, vals in axes]):
        params = dict(fixed)
        origin = {k: "set" for k in fixed}
        for (name, _), v in zip(axes, combo):
            params[name] = v
            origin[name] = where
        runs.append(RunSet(params, origin))
    return runs


def _get(spec_path, data, key, types, what, default=None):
    if key not in data:
        return default
    value = data[key]
    if isinstance(value, bool) and bool not in types or not isinstance(value, types):
        raise _fail(spec_path, key, f"expected {what}, got {value!r}")
    return value


def load_spec(path, out: str | os.PathLike | None = None) -> SweepSpec:
    """Read and check a sweep spec; ``out`` (the command line's ``--out``) replaces the spec's ``out``."""
    from sphcli.sweep.metrics import check_metric
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise UserError("sweep spec not found", file=str(path)) from None
    except IsADirectoryError:
        raise UserError("is a folder: give the sweep spec (a .toml file)", file=str(path)) from None
    except UnicodeDecodeError as exc:
        raise UserError(f"not UTF-8 text ({exc.reason} at byte {exc.start}): a sweep spec is a TOML file",
                        file=str(path)) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"not valid TOML: {exc}", file=str(path)) from None
    for key in data:
        if key not in TOP_KEYS:
            raise _fail(path, key, f"unknown key{nearest(key, TOP_KEYS)}; expected one of {', '.join(TOP_KEYS)}")
    here = path.resolve().parent
    case = _get(path, data, "case", (str,), "a path to a *_Def.xml (relative to the spec)")
    maker = _get(path, data, "maker", (str,), "a path to a case maker script (relative to the spec)")
    if (case is None) == (maker is None):
        raise _fail(path, "case" if case is None else "maker",
                    "give exactly one base case: case = \"..._Def.xml\" or maker = \"make_case.py\"")
    if case is not None:
        case = (here / case).resolve()
        if not case.name.endswith("_Def.xml"):
            raise _fail(path, "case", f"expected a DualSPHysics case file named *_Def.xml, got {case.name}")
        if not case.is_file():
            raise _fail(path, "case", f"{case} does not exist")
    maker_args = _get(path, data, "maker_args", (list,), "a list of strings", [])
    maker_output = _get(path, data, "maker_output", (str,), "a file name ending in _Def.xml", "Case_Def.xml")
    if maker is not None:
        maker = (here / maker).resolve()
        if not maker.is_file():
            raise _fail(path, "maker", f"{maker} does not exist")
        if not all(isinstance(a, (str, int, float)) and not isinstance(a, bool) for a in maker_args):
            raise _fail(path, "maker_args", f"expected a list of strings or numbers, got {maker_args!r}")
        maker_args = [str(a) for a in maker_args]
        if "/" in maker_output or not maker_output.endswith("_Def.xml") or maker_output == "_Def.xml":
            raise _fail(path, "maker_output", f"expected a file name like CaseName_Def.xml, got {maker_output!r}")
    else:
        for key in ("maker_args", "maker_output"):
            if key in data:
                raise _fail(path, key, "only goes with maker = \"...\" (the base case is a case file here)")
    drop = _get(path, data, "drop", (list,), "a list of element paths such as \"execution/special\"", [])
    if not all(isinstance(d, str) and d.strip("/") for d in drop):
        raise _fail(path, "drop", f"expected element paths such as \"execution/special\", got {drop!r}")
    metrics = _get(path, data, "metrics", (list,), "a list of metric names", [])
    for i, name in enumerate(metrics):
        if not isinstance(name, str):
            raise _fail(path, f"metrics[{i}]", f"expected a metric name, got {name!r}")
        problem = check_metric(name)
        if problem:
            raise _fail(path, f"metrics[{i}]", problem)
    if len(set(metrics)) < len(metrics):
        raise _fail(path, "metrics", f"names a metric twice: {metrics!r}")
    pareto = _get(path, data, "pareto", (str,), "one of the spec's metrics")
    if pareto is not None and pareto not in metrics:
        raise _fail(path, "pareto", f"{pareto!r} is not one of the spec's metrics ({', '.join(metrics) or 'none'})")
    threads = _get(path, data, "threads", (int,), "a whole number of threads >= 1", 1)
    if threads < 1:
        raise _fail(path, "threads", f"expected a whole number of threads >= 1, got {threads}")
    time_limit = _get(path, data, "time_limit", (int, float), "seconds > 0")
    if time_limit is not None and not (math.isfinite(time_limit) and time_limit > 0):
        raise _fail(path, "time_limit", f"expected seconds > 0, got {time_limit!r}")
    out_key = _get(path, data, "out", (str,), "a folder path (relative to the spec)")
    out_dir = Path(out) if out is not None else here / (out_key if out_key is not None else path.stem)

    fixed_table = _get(path, data, "set", (dict,), "a table of parameter = value", {})
    fixed = {name: _check_value(path, f"set.{name}", name, v) for name, v in fixed_table.items()}
    blocks = []
    if "grid" in data:
        blocks.append(("grid", _get(path, data, "grid", (dict,), "a table of parameter = [values]")))
    if "runs" in data:
        runs_list = _get(path, data, "runs", (list,), "an array of tables ([[runs]])")
        blocks += [(f"runs[{i}]", t) for i, t in enumerate(runs_list)]
    runs = []
    for where, table in blocks:
        for name in table if isinstance(table, dict) else ():
            if name in fixed:
                raise _fail(path, f"{where}.{name}", f"also in [set]: give {name} in one place")
        runs += _block(path, where, table, fixed)
    if not blocks:
        runs = [RunSet(dict(fixed), {k: "set" for k in fixed})]
    seen, unique = set(), []
    for r in runs:                    # [[runs]] tables that overlap a grid: one run per distinct parameter set
        key = repr(sorted(r.params.items()))
        if key not in seen:
            seen.add(key)
            unique.append(r)
    reference_index, ev = _crossrun(path, data, metrics, unique)
    return SweepSpec(path=path, case=case, maker=maker, maker_args=maker_args, maker_output=maker_output,
                     drop=[d.strip("/") for d in drop], metrics=list(metrics), pareto=pareto or
                     (metrics[0] if metrics else None), threads=threads,
                     time_limit=None if time_limit is None else float(time_limit), out=out_dir, runs=unique,
                     reference_index=reference_index, ev=ev)


def _number(spec_path, key, value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(spec_path, key, f"expected {what}, got {value!r}")
    return float(value)


def _crossrun(path, data, metrics, runs):
    """(reference run index, EvWindow) for the cross-run metrics, or (None, None) without any; `reference` and
    `ev` without a cross-run metric are refused (they would be ignored)."""
    from sphcli.sweep.crossrun import EV_KEYS, EV_T0, EvWindow, select_reference
    from sphcli.sweep.metrics import crossrun_names
    cross = crossrun_names(metrics)
    if not cross:
        for key in ("reference", "ev"):
            if key in data:
                raise _fail(path, key, "only goes with a cross-run metric (ciem_Ev, ciem_Ev_error) in metrics")
        return None, None
    table = _get(path, data, "reference", (dict,), "a table of parameter = value, e.g. {dp = 0.1}", {})
    reference = {name: _check_value(path, f"reference.{name}", name, v) for name, v in table.items()}
    index = select_reference([r.params for r in runs], reference, path)
    ev = _get(path, data, "ev", (dict,), "a table such as {t0 = 12, x = [49, 64]}", {})
    for key in ev:
        if key not in EV_KEYS:
            raise _fail(path, f"ev.{key}", f"unknown key{nearest(key, EV_KEYS)}; expected {', '.join(EV_KEYS)}")
    period = None if "period" not in ev else _number(path, "ev.period", ev["period"], "a wave period [s] > 0")
    if period is not None and period <= 0:
        raise _fail(path, "ev.period", f"expected a wave period [s] > 0, got {ev['period']!r}")
    t0 = EV_T0 if "t0" not in ev else _number(path, "ev.t0", ev["t0"], "a start time [s] >= 0")
    if t0 < 0:
        raise _fail(path, "ev.t0", f"expected a start time [s] >= 0, got {ev['t0']!r}")
    nwaves = ev.get("nwaves")
    if nwaves is not None and (isinstance(nwaves, bool) or not isinstance(nwaves, int) or nwaves < 1):
        raise _fail(path, "ev.nwaves", f"expected a whole number of periods >= 1, got {nwaves!r}")
    x = ev.get("x")
    if x is not None:
        if not isinstance(x, list) or len(x) != 2:
            raise _fail(path, "ev.x", f"expected [xmin, xmax] in metres, got {x!r}")
        x = tuple(_number(path, "ev.x", v, "[xmin, xmax] in metres") for v in x)
        if not x[0] < x[1]:
            raise _fail(path, "ev.x", f"expected xmin < xmax, got {list(ev['x'])!r}")
    return index, EvWindow(period, t0, nwaves, x)
