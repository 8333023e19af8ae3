"""From a resolved case (gencase output) and command-line overrides to the solver's :class:`SolverConfig`.

This is where DualSPHysics's parameter numbers (Kernel 2, ViscoTreatment 1, DensityDT 2...) become the solver's
named model choices, and where features we do not support yet are refused by name instead of ignored. Every number
the run takes from the command line or the case is range-checked here, where it is read (:data:`RANGES`): NaN and
infinity are refused everywhere, and the message names the option (``--cfl``) or the parameter and ``Case.xml``.
"""
from __future__ import annotations

import math

from solver.config import BOUNDARY, DDT, KERNELS, STEP, VISCO, Choices, SolverConfig
from solver.grid import periodic_cells_needed

from sphcli.errors import NotSupportedError, UserError

# command-line override name -> parameter key
OVERRIDE_KEYS = {"tmax": "TimeMax", "tout": "TimeOut", "visco": "Visco", "ddt": "DensityDT",
                 "ddtvalue": "DensityDTvalue", "cfl": None, "dtmin": "DtMin", "dtfixed": "DtFixed",
                 "viscobound": "ViscoBoundFactor", "coefdtmin": "CoefDtMin", "verletsteps": "VerletSteps",
                 "kernel": "Kernel", "viscotreatment": "ViscoTreatment", "rhopoutmin": "RhopOutMin",
                 "rhopoutmax": "RhopOutMax"}


# the range of each number the run reads: "positive" (> 0) or "nonnegative" (>= 0), finite in both cases. Keys are
# parameter keys, plus "cflnumber" (a constant). Zero means "computed" for DtIni, DtMin and DtFixed (DualSPHysics).
RANGES = {"TimeMax": "positive", "TimeOut": "positive", "cflnumber": "positive", "Visco": "nonnegative",
          "ViscoBoundFactor": "nonnegative", "DensityDTvalue": "nonnegative", "DtIni": "nonnegative",
          "DtMin": "nonnegative", "CoefDtMin": "nonnegative", "DtFixed": "nonnegative", "RhopOutMin": "nonnegative",
          "RhopOutMax": "positive", "PartsOutMax": "nonnegative", "MdbcThreshold": "nonnegative"}
OPTION_OF = {key: "--" + name for name, key in OVERRIDE_KEYS.items() if key} | {"cflnumber": "--cfl"}

# the largest CFL number each integrator ran stably with in sphcli's stiff validation (sphcli.validation.stiff:
# symplectic finishes at 0.4; Verlet's limit was about 0.25 in the dam break); DualSPHysics's templates use 0.2
CFL_TOLERATED = {"verlet": 0.25, "symplectic": 0.4}


def plain(x) -> str:
    """A number for a message: ``0.2``, ``nan``, ``-1`` (never ``np.float64(0.2)``)."""
    try:
        return f"{float(x):g}"
    except (TypeError, ValueError):
        return str(x)


def check_number(value, what: str, rule: str, file=None) -> float:
    """``value`` as a float, or a UserError when it is not a finite number in ``rule``'s range."""
    expected = {"positive": "a finite number greater than 0", "nonnegative": "a finite number, 0 or more"}[rule]
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UserError(f"{what} = {value}: expected {expected}", file=file) from None
    if not math.isfinite(x) or x < 0 or (rule == "positive" and x == 0):
        raise UserError(f"{what} = {plain(x)}: expected {expected}", file=file)
    return x


def apply_overrides(params: dict, constants, overrides: dict) -> tuple[dict, object]:
    """New (params, constants) with the command-line overrides applied (None means not given). ``constants`` is the
    case's :class:`~sphcli.casedef.constantsdef.CaseConstants` (frozen: ``--cfl`` gives a changed copy). Each number
    is range-checked (:data:`RANGES`) and refused naming its option."""
    params = dict(params)
    for name, value in overrides.items():
        if value is None:
            continue
        key = "cflnumber" if name == "cfl" else OVERRIDE_KEYS.get(name)
        if key in RANGES:
            value = check_number(value, "--" + name, RANGES[key])
        if name == "cfl":
            constants = constants.replace(cflnumber=float(value))
        elif name == "step":
            params["StepAlgorithm"] = {"verlet": 1, "symplectic": 2}[value]
        elif name in OVERRIDE_KEYS:
            params[OVERRIDE_KEYS[name]] = value
        else:
            raise UserError(f"unknown override {name!r}")
    return params, constants


def _choice(table: dict, key: str, params: dict):
    value = params[key]
    if value not in table:
        raise UserError(f"parameter {key} = {value} is not one of {sorted(table)}")
    return table[value]


def solver_config(case, overrides: dict | None = None, cell_div: int = 2,
                  extent=None) -> tuple[SolverConfig, dict]:
    """(SolverConfig, the parameters in force) for a :class:`sphcli.casedef.ResolvedCase`. ``extent``: (min, max)
    of the initial particles, needed when the case is periodic (the period is the particles' extent plus dp, as
    DualSPHysics's map: dp/2 beyond the outermost particles on each side)."""
    params, c = apply_overrides(case.parameters, case.constants, overrides or {})
    from solver.features.shifting import MODES as SHIFT_MODES
    shift_code = int(params.get("Shifting") or 0)
    if shift_code not in (0, *SHIFT_MODES):
        raise NotSupportedError(f"Shifting = {shift_code} (DualSPHysics 5's advanced shifting) is not supported yet: "
                                f"0 none, 1 ignore boundaries, 2 ignore fixed boundaries, 3 full",
                                file=str(case.xml_path), element="parameter")
    boundary = _choice(BOUNDARY, "Boundary", params)
    slip_mode = int(params.get("SlipMode") or 1)
    if boundary == "mdbc" and slip_mode == 3:
        raise NotSupportedError("SlipMode = 3 (mDBC free slip) is not supported yet; only SlipMode 1 (boundary "
                                "velocity prescribed, as DBC) and 2 (no-slip)",
                                file=str(case.xml_path), element="parameter")
    slip = "noslip" if boundary == "mdbc" and slip_mode == 2 else "dbc"
    dim = 2 if c.data2d else 3
    from sphcli.casedef.parameters import periodic_axes
    periodic = periodic_axes(params)
    if periodic[2]:
        raise NotSupportedError("periodic boundaries in z are not supported yet", file=str(case.xml_path),
                                element="parameter")
    if dim == 2 and periodic[1]:
        raise UserError("a 2D case cannot be periodic in y (DualSPHysics refuses it too)", file=str(case.xml_path))
    if any(periodic) and extent is None:
        raise UserError("a periodic case needs the particles' extent for its period", file=str(case.xml_path))
    # DualSPHysics's XPeriodicIncZ / YPeriodicIncZ: a particle leaving through the far x (y) side comes back at the
    # near one that much higher (a channel down a slope, a cascade)
    incz = tuple(float(params.get(k) or 0.0) if periodic[a] else 0.0
                 for a, k in enumerate(("XPeriodicIncZ", "YPeriodicIncZ")))
    if any(incz):
        for what, active in (("mDBC (Boundary 2)", boundary == "mdbc"), ("floating bodies", bool(case.floatings))):
            if active:
                raise NotSupportedError(f"a periodic z offset (XPeriodicIncZ / YPeriodicIncZ) with {what} is not "
                                        f"supported yet", file=str(case.xml_path), element="parameter")
    choices = Choices(dim=dim, kernel=_choice(KERNELS, "Kernel", params),
                      visco=_choice(VISCO, "ViscoTreatment", params), ddt=_choice(DDT, "DensityDT", params),
                      boundary=boundary, step=_choice(STEP, "StepAlgorithm", params), cell_div=cell_div,
                      periodic=periodic, periodic_incz=any(incz), shifting=SHIFT_MODES.get(shift_code, "none"),
                      slip=slip)
    for key in ("TimeMax", "TimeOut", "Visco"):
        if params.get(key) is None:
            raise UserError(f"parameter {key} is required", file=str(case.xml_path))
    check_ranges(params, c, overrides or {}, str(case.xml_path))
    g = tuple(float(x) for x in c.gravity)
    if dim == 2 and g[1] != 0.0:
        raise UserError("a 2D case cannot have gravity along y", file=str(case.xml_path))
    # a small margin around the resolved domain (DualSPHysics's cell map also reaches a little beyond it), so a
    # particle sitting exactly on a limit, like a wall at posmax, is inside
    margin = 0.1 * c.h
    lo = [x - margin for x in case.domain[0]]
    hi = [x + margin for x in case.domain[1]]
    period = [0.0, 0.0, 0.0]
    for a in range(2):
        if periodic[a]:            # DualSPHysics: the map is the particles +- dp/2, <simulationdomain> ignored
            lo[a] = float(extent[0][a]) - 0.5 * c.dp
            hi[a] = float(extent[1][a]) + 0.5 * c.dp
            period[a] = hi[a] - lo[a]
            cs = 2.0 * c.h / cell_div
            need = periodic_cells_needed(cell_div)
            if int(period[a] / cs) + 1 < need:
                raise UserError(f"the case is periodic in {'xy'[a]} over {period[a]:g} m, {int(period[a] / cs) + 1} "
                                f"cells of {cs:g} m; periodic boundaries need at least {need} ({need * cs:g} m): "
                                f"lengthen the case or lower dp", file=str(case.xml_path))
    cfg = SolverConfig(
        choices=choices, dp=c.dp, h=c.h, c0=_sound_speed(c, case), rhop0=c.rhop0, gamma=c.gamma, b=c.b,
        gravity=g, massfluid=c.massfluid, massbound=c.massbound, cflnumber=float(c.cflnumber),
        visco=float(params["Visco"]), visco_bound_factor=float(params["ViscoBoundFactor"]),
        ddt_value=float(params["DensityDTvalue"]), verlet_steps=int(params["VerletSteps"]),
        dtini=float(params.get("DtIni") or 0.0), dtmin=float(params.get("DtMin") or 0.0),
        coef_dtmin=float(params.get("CoefDtMin") or 0.05), dtfixed=float(params.get("DtFixed") or 0.0),
        dt_all_particles=bool(int(params.get("DtAllParticles") or 0)),
        rhopout_min=float(params["RhopOutMin"]), rhopout_max=float(params["RhopOutMax"]),
        parts_out_max=float(params.get("PartsOutMax") if params.get("PartsOutMax") is not None else 1.0),
        domain_min=tuple(map(float, lo)), domain_max=tuple(map(float, hi)),
        data2dposy=float(c.data2dposy or 0.0), damping=tuple(getattr(case, "damping", ())),
        accinputs=_accinputs(case), period=tuple(period), period_incz=incz,
        floatings=_floatings(case, params, boundary), ftpause=float(params.get("FtPause") or 0.0),
        shift_coef=float(params.get("ShiftCoef") if params.get("ShiftCoef") is not None else -2.0),
        shift_tfs=float(params.get("ShiftTFS") or 0.0))
    if boundary == "mdbc":       # MdbcThreshold: minimum kernel sum at the ghost node for a correction
        cfg.extra["mdbc_sum_limit"] = float(params.get("MdbcThreshold") or 0.0)
    if cfg.verlet_steps < 1:
        raise UserError("VerletSteps must be at least 1", file=str(case.xml_path))
    return cfg, params


def check_ranges(params: dict, constants, overrides: dict, xml: str) -> None:
    """Every number in force in range (:data:`RANGES`); a value from the case names its parameter and the case file,
    one from the command line its option. Also RhopOutMin below RhopOutMax."""
    given = {("cflnumber" if n == "cfl" else OVERRIDE_KEYS.get(n)) for n, v in overrides.items() if v is not None}
    values = dict(params, cflnumber=constants.cflnumber)
    for key, rule in RANGES.items():
        if values.get(key) is None:
            continue
        if key in given:
            check_number(values[key], OPTION_OF[key], rule)
        else:
            what = "<cflnumber>" if key == "cflnumber" else f"parameter {key}"
            check_number(values[key], what, rule, file=xml)
    lo, hi = values.get("RhopOutMin"), values.get("RhopOutMax")
    if lo is not None and hi is not None and float(lo) >= float(hi):
        raise UserError(f"RhopOutMin = {plain(lo)} is not below RhopOutMax = {plain(hi)}: the density range of the "
                        f"fluid is empty", file=xml, element="parameter")


def config_warnings(cfg: SolverConfig) -> list[str]:
    """Settings that run but are outside what the integrator is known to tolerate (warnings, not refusals)."""
    out = []
    limit = CFL_TOLERATED.get(cfg.choices.step)
    if limit is not None and cfg.cflnumber > limit and cfg.dtfixed <= 0:
        out.append(f"warning: CFL number {plain(cfg.cflnumber)} is above {plain(limit)}, the most the "
                   f"{cfg.choices.step} integrator ran stably with in sphcli's validation (DualSPHysics's default "
                   f"is 0.2): expect particles excluded or a DtMin stop; lower --cfl"
                   + (" or use --symplectic" if cfg.choices.step == "verlet" else ""))
    return out


def _accinputs(case) -> tuple:
    """The case's <accinput> groups as the solver's id ranges (gencase numbers an mk block's particles
    consecutively), one group per mkfluid; an mkfluid without particles is an error naming its line."""
    from solver.features.accinput import AccInput
    out = []
    for a in getattr(case, "accinputs", ()):
        for m in a.mkfluids:
            mk = case.mkconfig.fluid_mk(m)
            blocks = [b for b in case.mkblocks if b.mk == mk]
            if not blocks:
                raise UserError(f"<accinput mkfluid>: the case has no fluid particles of mkfluid {m}",
                                file=str(case.xml_path), line=a.line)
            b = blocks[0]
            out.append(AccInput(b.begin, b.begin + b.count, a.times, a.acc, a.centre, a.globalgravity, a.start,
                                a.end))
    return tuple(out)


def _floatings(case, params, boundary) -> tuple:
    """The case's floating bodies as the solver's (:class:`solver.features.floating.FloatingBody`), after the
    checks of what we run with them: RigidAlgorithm 1 (SPH contact), DBC or mDBC with SlipMode 1."""
    bodies = getattr(case, "floatings", ())
    if not bodies:
        return ()
    from solver.features.floating import FloatingBody
    xml = str(case.xml_path)
    algo = int(params.get("RigidAlgorithm") if params.get("RigidAlgorithm") is not None else 1)
    if algo != 1:
        what = {0: "collision-free", 2: "DEM", 3: "Chrono"}.get(algo, str(algo))
        raise NotSupportedError(f"RigidAlgorithm = {algo} ({what}) is not supported yet: floating bodies run with "
                                f"RigidAlgorithm 1 (contact through the SPH forces)", file=xml, element="parameter")
    if boundary == "mdbc" and int(params.get("SlipMode") or 1) != 1:
        raise NotSupportedError("floating bodies with mDBC SlipMode 2 (no-slip) are not supported yet: use "
                                "SlipMode 1", file=xml, element="parameter")
    return tuple(FloatingBody(mk=f.mkbound, id_begin=f.begin, id_end=f.begin + f.count, mass=f.massbody,
                              centre=tuple(f.center), inertia=tuple(f.inertia), velocity=tuple(f.velini),
                              omega=tuple(f.omegaini)) for f in bodies)


def _sound_speed(c, case) -> float:
    """The solver's c0 = sqrt(gamma B / rho0), as DualSPHysics's solver computes it from B (JSph::ConfigConstants1):
    a case with zero gravity and a given B (03_MovingSquare) has no speedsound of its own in Case.xml."""
    if c.cs0 and c.cs0 > 0:
        return float(c.cs0)
    b, gamma, rho0 = float(c.b), float(c.gamma), float(c.rhop0)
    if not (b > 0 and gamma > 0 and rho0 > 0):
        raise UserError(f"the speed of sound is zero: B = {b:g} (gravity zero and no <b> or <speedsound> given); "
                        f"set <b value=... auto=\"false\"/> or <speedsound>", file=str(case.xml_path))
    return math.sqrt(gamma * b / rho0)

