"""From a resolved case (gencase output) and command-line overrides to the solver's :class:`SolverConfig`.

This is where DualSPHysics's parameter numbers (Kernel 2, ViscoTreatment 1, DensityDT 2...) become the solver's
named model choices, and where features we do not support yet are refused by name instead of ignored.
"""
from __future__ import annotations

from solver.config import BOUNDARY, DDT, KERNELS, STEP, VISCO, Choices, SolverConfig

from sphcli.errors import NotSupportedError, UserError

# command-line override name -> parameter key
OVERRIDE_KEYS = {"tmax": "TimeMax", "tout": "TimeOut", "visco": "Visco", "ddt": "DensityDT",
                 "ddtvalue": "DensityDTvalue", "cfl": None, "dtmin": "DtMin", "dtfixed": "DtFixed",
                 "viscobound": "ViscoBoundFactor", "coefdtmin": "CoefDtMin", "verletsteps": "VerletSteps",
                 "kernel": "Kernel", "viscotreatment": "ViscoTreatment", "rhopoutmin": "RhopOutMin",
                 "rhopoutmax": "RhopOutMax"}


def apply_overrides(params: dict, constants, overrides: dict) -> tuple[dict, object]:
    """New (params, constants) with the command-line overrides applied (None means not given). ``constants`` is the
    case's :class:`~sphcli.casedef.constantsdef.CaseConstants` (frozen: ``--cfl`` gives a changed copy)."""
    params = dict(params)
    for name, value in overrides.items():
        if value is None:
            continue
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


def solver_config(case, overrides: dict | None = None, cell_div: int = 2) -> tuple[SolverConfig, dict]:
    """(SolverConfig, the parameters in force) for a :class:`sphcli.casedef.ResolvedCase`."""
    params, c = apply_overrides(case.parameters, case.constants, overrides or {})
    if int(params.get("Shifting") or 0) != 0:
        raise NotSupportedError(f"Shifting = {params['Shifting']}: particle shifting is not supported yet",
                                file=str(case.xml_path), element="parameter")
    boundary = _choice(BOUNDARY, "Boundary", params)
    if boundary == "mdbc" and int(params.get("SlipMode") or 1) != 1:
        raise NotSupportedError(f"SlipMode = {params['SlipMode']} (mDBC {'no-slip' if int(params['SlipMode']) == 2 else 'free-slip'}) "
                                f"is not supported yet; only SlipMode 1 (boundary velocity prescribed, as DBC)",
                                file=str(case.xml_path), element="parameter")
    dim = 2 if c.data2d else 3
    choices = Choices(dim=dim, kernel=_choice(KERNELS, "Kernel", params),
                      visco=_choice(VISCO, "ViscoTreatment", params), ddt=_choice(DDT, "DensityDT", params),
                      boundary=boundary, step=_choice(STEP, "StepAlgorithm", params), cell_div=cell_div)
    for key in ("TimeMax", "TimeOut", "Visco"):
        if params.get(key) is None:
            raise UserError(f"parameter {key} is required", file=str(case.xml_path))
    if float(params["TimeOut"]) <= 0 or float(params["TimeMax"]) <= 0:
        raise UserError("TimeMax and TimeOut must be positive", file=str(case.xml_path))
    g = tuple(float(x) for x in c.gravity)
    if dim == 2 and g[1] != 0.0:
        raise UserError("a 2D case cannot have gravity along y", file=str(case.xml_path))
    # a small margin around the resolved domain (DualSPHysics's cell map also reaches a little beyond it), so a
    # particle sitting exactly on a limit, like a wall at posmax, is inside
    margin = 0.1 * c.h
    lo = [x - margin for x in case.domain[0]]
    hi = [x + margin for x in case.domain[1]]
    cfg = SolverConfig(
        choices=choices, dp=c.dp, h=c.h, c0=c.cs0, rhop0=c.rhop0, gamma=c.gamma, b=c.b,
        gravity=g, massfluid=c.massfluid, massbound=c.massbound, cflnumber=float(c.cflnumber),
        visco=float(params["Visco"]), visco_bound_factor=float(params["ViscoBoundFactor"]),
        ddt_value=float(params["DensityDTvalue"]), verlet_steps=int(params["VerletSteps"]),
        dtini=float(params.get("DtIni") or 0.0), dtmin=float(params.get("DtMin") or 0.0),
        coef_dtmin=float(params.get("CoefDtMin") or 0.05), dtfixed=float(params.get("DtFixed") or 0.0),
        dt_all_particles=bool(int(params.get("DtAllParticles") or 0)),
        rhopout_min=float(params["RhopOutMin"]), rhopout_max=float(params["RhopOutMax"]),
        parts_out_max=float(params.get("PartsOutMax") if params.get("PartsOutMax") is not None else 1.0),
        domain_min=tuple(map(float, lo)), domain_max=tuple(map(float, hi)),
        data2dposy=float(c.data2dposy or 0.0))
    if boundary == "mdbc":       # MdbcThreshold: minimum kernel sum at the ghost node for a correction
        cfg.extra["mdbc_sum_limit"] = float(params.get("MdbcThreshold") or 0.0)
    if cfg.verlet_steps < 1:
        raise UserError("VerletSteps must be at least 1", file=str(case.xml_path))
    return cfg, params
