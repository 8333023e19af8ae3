"""The resolved configuration the solver runs on: model choices (compile-time) and numbers (run-time).

The split matters for speed and for compile time. *Choices* (kernel, viscosity model, density diffusion, boundary
model, dimension, integrator) select which small term functions are inlined into the pair loop, so each scene
compiles its own loop with no per-pair branch on those choices. *Numbers* (h, c0, alpha, ...) are passed at run
time in :class:`Constants`, so a new dp or a new alpha reuses the cached compiled loop.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

from .boundary import BOUNDARY_MODELS

KERNELS = {1: "cubic", 2: "wendland"}
VISCO = {1: "artificial", 2: "laminar_sps", 3: "laminar"}
DDT = {0: "none", 1: "molteni", 2: "fourtakas", 3: "fourtakas_full"}
STEP = {1: "verlet", 2: "symplectic"}
BOUNDARY = {code: name for name, (code, _) in BOUNDARY_MODELS.items()}   # {1: "dbc", 2: "mdbc"}


@dataclass(frozen=True)
class Choices:
    """Model choices that shape the compiled pair loop (the compile-time specialisation key)."""
    dim: int = 2                    # 2 or 3
    kernel: str = "wendland"        # "wendland" | "cubic"
    visco: str = "artificial"       # "artificial" | "laminar" | "laminar_sps"
    ddt: str = "none"               # "none" | "molteni" | "fourtakas" | "fourtakas_full"
    boundary: str = "dbc"           # "dbc" | "mdbc" (solver.boundary.BOUNDARY_MODELS)
    step: str = "verlet"            # "verlet" | "symplectic"
    cell_div: int = 2               # cells of size 2h/cell_div: 1 (2h) or 2 (h, the default: fewer distance checks)
    periodic: tuple = (False, False, False)   # periodic axes x, y (z is not supported): the pair loop's wrap windows
    periodic_incz: bool = False     # a z offset across a periodic side (XPeriodicIncZ / YPeriodicIncZ != 0)
    shifting: str = "none"          # "none" | "nobound" | "nofixed" | "full" (DualSPHysics's Shifting 0-3)
    slip: str = "dbc"               # mDBC boundary velocity: "dbc" (SlipMode 1, prescribed) | "noslip" (2)


class Constants(NamedTuple):
    """Run-time numbers used inside the compiled loops (a namedtuple of floats: no recompilation per value)."""
    h: float
    four_h2: float       # (2h)^2: support radius squared
    kw: float            # kernel normalisation a (2D/3D)
    kg: float            # kernel-gradient constant (Wendland: -5a/h^2)
    c0: float
    rhop0: float
    inv_rhop0: float
    b: float
    gamma: float
    eta2: float          # 0.01 h^2, keeps singular denominators finite
    massf: float
    massb: float
    visco: float         # alpha (artificial) or kinematic viscosity (laminar)
    visco_bound: float   # visco * ViscoBoundFactor (fluid-boundary pairs)
    ddt_kh: float        # 2 * delta * h * c0 (density diffusion prefactor)
    ddt_gx: float        # -rhop0 g / B: hydrostatic density term coefficient (Fourtakas)
    ddt_gy: float
    ddt_gz: float
    inv_gamma: float
    sps_smag: float      # (Cs dp)^2, Smagorinsky
    sps_blin: float      # (2/3) CI dp^2, Yoshizawa
    gx: float
    gy: float
    gz: float


@dataclass
class SolverConfig:
    """Everything the solver needs, already resolved from the case (no XML, no paths)."""
    choices: Choices
    dp: float
    h: float
    c0: float
    rhop0: float
    gamma: float
    b: float
    gravity: tuple
    massfluid: float
    massbound: float
    cflnumber: float = 0.2
    visco: float = 0.01
    visco_bound_factor: float = 1.0
    ddt_value: float = 0.1
    verlet_steps: int = 40
    dtini: float = 0.0            # 0: h/c0
    dtmin: float = 0.0            # 0: CoefDtMin h/c0
    coef_dtmin: float = 0.05
    dtfixed: float = 0.0
    dt_all_particles: bool = False
    rhopout_min: float = 700.0
    rhopout_max: float = 1300.0
    parts_out_max: float = 1.0    # fraction of the fluid particles that may be excluded before the run stops
    domain_min: tuple = (0.0, 0.0, 0.0)
    domain_max: tuple = (1.0, 1.0, 1.0)
    data2dposy: float = 0.0
    sps_cs: float = 0.12          # Smagorinsky constant (Dalrymple & Rogers 2006)
    sps_ci: float = 0.0066        # Yoshizawa constant
    damping: tuple = ()           # solver.features.damping.DampingZone, one per zone (none: no damping feature)
    accinputs: tuple = ()         # solver.features.accinput.AccInput, one per fluid group (none: no feature)
    floatings: tuple = ()         # solver.features.floating.FloatingBody, one per body (none: no feature)
    ftpause: float = 0.0          # FtPause: the floating bodies are held until this time
    period: tuple = (0.0, 0.0, 0.0)   # periodic lengths (choices.periodic axes); domain_min + period is the far side
    period_incz: tuple = (0.0, 0.0)   # z offsets across the x and y sides (DualSPHysics's XPeriodicIncZ, YPeriodicIncZ):
    #                                   a particle leaving through the far side comes back at the near one this much higher
    shift_coef: float = -2.0      # ShiftCoef (Lind et al. 2012's A, negative: down the concentration gradient)
    shift_tfs: float = 0.0        # ShiftTFS: free-surface threshold of div(r) (0: no free-surface detection)
    extra: dict = field(default_factory=dict)

    @property
    def dtini_value(self) -> float:
        return self.dtini if self.dtini > 0 else self.h / self.c0

    @property
    def dtmin_value(self) -> float:
        return self.dtmin if self.dtmin > 0 else self.coef_dtmin * self.h / self.c0

    @property
    def cell_size(self) -> float:
        return 2.0 * self.h / self.choices.cell_div

    def constants(self) -> Constants:
        """The loops' numbers, every one a Python float: numba types a namedtuple field by field, so an int (a case's
        ``gravity x="0"``) would be a new signature, a second compilation of every loop and a second cache entry."""
        from .kernels import kernel_constants
        kw, kg = kernel_constants(self.choices.kernel, self.choices.dim, self.h)
        gx, gy, gz = self.gravity
        rg = -self.rhop0 / self.b
        return Constants._make(float(v) for v in Constants(
            h=self.h, four_h2=4.0 * self.h * self.h, kw=kw, kg=kg, c0=self.c0, rhop0=self.rhop0,
            inv_rhop0=1.0 / self.rhop0, b=self.b, gamma=self.gamma, eta2=0.01 * self.h * self.h,
            massf=self.massfluid, massb=self.massbound, visco=self.visco,
            visco_bound=self.visco * self.visco_bound_factor,
            ddt_kh=2.0 * self.ddt_value * self.h * self.c0,
            ddt_gx=rg * gx, ddt_gy=rg * gy, ddt_gz=rg * gz, inv_gamma=1.0 / self.gamma,
            sps_smag=(self.sps_cs * self.dp) ** 2, sps_blin=(2.0 / 3.0) * self.sps_ci * self.dp ** 2,
            gx=gx, gy=gy, gz=gz))

