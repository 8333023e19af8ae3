"""``<execution><special><wavepaddles>`` and ``<casedef><motion>`` of a DualSPHysics case, parsed into dataclasses.

The numerics live in :mod:`solver.waves`; this module only reads XML, applies DualSPHysics's defaults, validates, and
builds the solver-side objects (:meth:`PistonConfig.motion`, :meth:`PistonConfig.awas_controller`,
:meth:`ObjMotion.chain`). It reads through the case model's :class:`~sphcli.casedef.xmlutil.Ctx` (``#expr`` values
with the case's ``newvarcte``, finite numbers), so every mistake raises :class:`sphcli.errors.CaseError` with the
file, the element's source line and its tag: the ``*_Def.xml`` at ``sph gencase`` (:class:`sphcli.casedef.CaseDef`),
the resolved case at ``sph run`` (:class:`sphcli.casedef.ResolvedCase`).

DualSPHysics writes each setting as a child element with a ``value`` attribute::

    <piston>
        <mkbound value="10"/>  <waveorder value="2"/>  <start value="0"/>  <duration value="0"/>
        <depth value="2.65"/>  <pistondir x="1" y="0" z="0"/>  <waveheight value="0.55"/>
        <waveperiod value="6"/>  <gainstroke value="1"/>  <phase value="0"/>  <ramp value="2"/>
        <awas_zsurf> <startawas value="12"/> <swl value="0"/> <elevation value="2"/> <gaugex valuedp="5"/>
                     <gaugey value="0"/> <gaugezmin value="-2.5"/> <gaugezmax value="1"/> <gaugedp value="0.1"/>
                     <coefmasslimit value="0.4"/> <savedata value="0"/> <limitace value="2"/>
                     <correction coefstroke="1.8" coefperiod="1" powerfunc="3"/> </awas_zsurf>
    </piston>

A setting may also be given as an attribute of ``<piston>`` itself (``<piston mkbound="10" .../>``), not both.
Defaults (DualSPHysics): start 0, duration 0 (to the end), pistondir (1,0,0), waveorder 1, gainstroke 1, phase 0
(units of pi), ramp 0 (periods); mkbound, depth, waveheight, waveperiod required. AWAS: swl and gaugey required,
startawas start + ramp*T, elevation 2, gaugex 5 dp, gaugez min/max the domain limits, gaugedp 0.1 (times dp),
coefmasslimit 0.4 in 2D / 0.5 in 3D, savedata 0, limitace 2, correction off (powerfunc 1).
Elements whose name starts with ``_`` are commented out (DualSPHysics convention).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from solver.waves import theory
from solver.waves.awas import AWASController
from solver.waves.motion import MotionChain, MotionError, Segment
from solver.waves.piston import PistonMotion
from solver.waves.flap import FlapMotion, FlapSpectrumMotion
from solver.waves.spectrum import (DISCRETIZATIONS, SPECTRA, SUBHARMONIC_FMIN_COEF, FocusedMotion,
                                   SpectrumMotion)
from solver.waves.solitary import MCCOWAN, THEORIES, SolitaryMotion, solitary_warnings

from sphcli.errors import CaseError, NotSupportedError
from sphcli.casedef.xmlutil import Ctx, children


PISTON_KEYS = ("mkbound", "start", "duration", "depth", "pistondir", "waveorder", "waveheight", "waveperiod",
               "gainstroke", "phase", "ramp", "savemotion", "awas_zsurf")
AWAS_KEYS = ("startawas", "swl", "elevation", "gaugex", "gaugey", "gaugezmin", "gaugezmax", "gaugedp",
             "coefmasslimit", "savedata", "limitace", "correction")
PADDLE_NOT_SUPPORTED = ("flap_focused", "focused")
FLAP_KEYS = ("mkbound", "start", "duration", "depth", "variabledraft", "flapaxis0", "flapaxis1", "waveorder",
             "waveheight", "waveperiod", "gainstroke", "phase", "ramp", "savemotion")
#: gencase's line for a spectrum or focused paddle with discretization cosstretched (our reading of the name)
COSSTRETCHED_WARNING = ("  WARNING: discretization cosstretched is our reading (quarter-cosine bins, a random frequency "
                        "in each: solver.waves.spectrum); DualSPHysics publishes no definition, so its component "
                        "frequencies differ from ours (the spectrum is the same)")
SPECTRUM_KEYS = ("mkbound", "waveorder", "start", "duration", "depth", "pistondir", "spectrum", "discretization",
                 "waveheight", "waveperiod", "peakcoef", "waves", "randomseed", "serieini", "ramptime", "gainstroke",
                 "savemotion", "saveserie", "randomamplitude", "awas_zsurf")
FLAP_SPECTRUM_KEYS = tuple(k for k in SPECTRUM_KEYS if k != "pistondir") + ("variabledraft", "flapaxis0",
                                                                              "flapaxis1")
FOCUSED_KEYS = ("mkbound", "waveorder", "start", "duration", "depth", "pistondir", "spectrum", "discretization",
                "waveheight", "waveperiod", "peakcoef", "waves", "randomseed", "ramptime", "gainstroke", "xf",
                "fphase", "maxwaveh", "fpretime", "fmovtime", "fmovramp", "savemotion")
SOLITARY_KEYS = ("mkbound", "theory", "start", "depth", "waveheight", "durationcoef", "waves", "pistondir",
                 "savemotion")
G_DEFAULT = theory.G        # (SolitaryConfig has a field called theory)
MOTION_TYPES = ("mvnull", "wait", "mvrect", "mvrectace", "mvrectsinu", "mvfile", "mvrot", "mvrotace", "mvrotsinu",
                "mvrotfile")
# DualSPHysics's JMotion reads <mvrectfile> and its older name <mvpredef> as <mvfile> (one motion, three names)
MOTION_ALIASES = {"mvrectfile": "mvfile", "mvpredef": "mvfile"}
MOTION_NOT_SUPPORTED = ("mvcirsinu", "mvpendulum", "mvfiledeg", "mvnullrot")


# ---------------------------------------------------------------------------------------------------------------------
# wave paddles
# ---------------------------------------------------------------------------------------------------------------------
@dataclass
class AwasZsurfConfig:
    """``<awas_zsurf>``: active absorption from the free surface at a gauge (see :mod:`solver.waves.awas`)."""
    swl: float                              #: still water level z [m]
    gaugey: float                           #: gauge y [m]
    startawas: float | None = None          #: None = start + ramp * waveperiod
    elevation: int = 2                      #: target theory order (1, 2)
    gaugex: float | None = None             #: gauge distance in front of the paddle [m] ...
    gaugex_h: float | None = None           #: ... or in multiples of the kernel h (valueh) ...
    gaugex_dp: float | None = None          #: ... or in multiples of dp (valuedp); none given: 5 dp
    gaugezmin: float | None = None          #: None = domain minimum
    gaugezmax: float | None = None          #: None = domain maximum
    gaugedp: float = 0.1                    #: point spacing along the gauge, times dp
    coefmasslimit: float | None = None      #: None = 0.4 (2D) / 0.5 (3D), times the particle mass
    savedata: int = 0                       #: 0 none, 1 by part, 2 more info, 3 by step
    limitace: float = 2.0                   #: acceleration limit factor (0 = off)
    coefstroke: float = 0.0                 #: drift correction (0 = off)
    coefperiod: float = 0.0
    powerfunc: float = 1.0
    file: str | None = None
    line: int | None = None

    def gauge_x_offset(self, dp: float, kernel_h: float | None = None) -> float:
        """Gauge distance in front of the paddle face [m], resolving value / valueh / valuedp (default 5 dp)."""
        if self.gaugex is not None:
            return self.gaugex
        if self.gaugex_h is not None:
            if kernel_h is None:
                raise ValueError("gaugex valueh needs the kernel length h")
            return self.gaugex_h * kernel_h
        return (self.gaugex_dp if self.gaugex_dp is not None else 5.0) * dp

    def mass_limit_coef(self, is2d: bool) -> float:
        if self.coefmasslimit is not None:
            return self.coefmasslimit
        return 0.4 if is2d else 0.5

    def gauge_z_range(self, zmin_domain: float, zmax_domain: float) -> tuple[float, float]:
        zmin = zmin_domain if self.gaugezmin is None else max(self.gaugezmin, zmin_domain)
        zmax = zmax_domain if self.gaugezmax is None else min(self.gaugezmax, zmax_domain)
        return zmin, zmax


@dataclass
class PistonConfig:
    """``<piston>``: a regular-wave piston (first or second order), optionally with AWAS."""
    mkbound: int
    depth: float
    waveheight: float
    waveperiod: float
    start: float = 0.0
    duration: float = 0.0                   #: 0 = to the end of the run
    pistondir: tuple = (1.0, 0.0, 0.0)
    waveorder: int = 1
    gainstroke: float = 1.0
    phase: float = 0.0                      #: in units of pi, as in the XML (phase_rad gives radians)
    ramp: float = 0.0                       #: in wave periods
    awas: AwasZsurfConfig | None = None
    savemotion: dict | None = None          #: <savemotion> attributes, kept for the run driver
    gravity: float = theory.G               #: |g| the wave was checked with
    file: str | None = None
    line: int | None = None

    @property
    def phase_rad(self) -> float:
        return self.phase * np.pi

    def facts(self) -> theory.WaveFacts:
        return theory.wave_facts(self.waveheight, self.waveperiod, self.depth, self.waveorder, self.gravity)

    def motion(self) -> PistonMotion:
        return PistonMotion(self.waveheight, self.waveperiod, self.depth, order=self.waveorder,
                            gainstroke=self.gainstroke, phase=self.phase_rad, ramp=self.ramp, start=self.start,
                            duration=self.duration, direction=self.pistondir, g=self.gravity)

    def awas_controller(self, dp: float, kernel_h: float | None = None, record: bool = False):
        """The :class:`AWASController` for this piston (None without <awas_zsurf>)."""
        return _awas_controller(self, dp, kernel_h, record)


def _awas_controller(cfg, dp: float, kernel_h: float | None, record: bool):
    """The :class:`AWASController` of a piston or a piston_spectrum config (None without <awas_zsurf>)."""
    a = cfg.awas
    if a is None:
        return None
    return AWASController(cfg.motion(), gauge_x=a.gauge_x_offset(dp, kernel_h), start_awas=a.startawas,
                          elevation=a.elevation, limitace=a.limitace, coefstroke=a.coefstroke,
                          coefperiod=a.coefperiod, powerfunc=a.powerfunc, g=cfg.gravity,
                          record=record or a.savedata > 0)


@dataclass
class FlapConfig:
    """``<flap>``: a regular-wave flap rotating about the hinge axis flapaxis0 -> flapaxis1 (first or second
    order, :mod:`solver.waves.flap`). DualSPHysics's defaults as for the piston; variabledraft 0 (hinge on the bed)."""
    mkbound: int
    depth: float
    waveheight: float
    waveperiod: float
    flapaxis0: tuple = (0.0, -1.0, 0.0)
    flapaxis1: tuple = (0.0, 1.0, 0.0)
    variabledraft: float = 0.0              #: hinge below the bed (> 0) or above it (< 0), metres
    start: float = 0.0
    duration: float = 0.0
    waveorder: int = 1
    gainstroke: float = 1.0
    phase: float = 0.0                      #: in units of pi, as in the XML
    ramp: float = 0.0                       #: in wave periods
    savemotion: dict | None = None
    gravity: float = G_DEFAULT
    file: str | None = None
    line: int | None = None
    awas = None

    def motion(self) -> FlapMotion:
        return FlapMotion(self.waveheight, self.waveperiod, self.depth, self.flapaxis0, self.flapaxis1,
                          variabledraft=self.variabledraft, order=self.waveorder, gainstroke=self.gainstroke,
                          phase=self.phase * np.pi, ramp=self.ramp, start=self.start, duration=self.duration,
                          g=self.gravity)

    def describe(self) -> str:
        m = self.motion()
        f = theory.wave_facts(self.waveheight, self.waveperiod, self.depth, self.waveorder, self.gravity)
        lines = [f"Wave paddle mkbound {self.mkbound}: regular flap, order {self.waveorder}, hinge axis "
                 f"({', '.join(f'{c:g}' for c in self.flapaxis0)}) -> ({', '.join(f'{c:g}' for c in self.flapaxis1)}),"
                 f" {m.u0:g} m above the bed (variabledraft {self.variabledraft:g})",
                 f"  H = {f.H:g} m, T = {f.T:g} s, depth = {f.depth:g} m, L = {f.L:.6g} m, kh = {f.kh:.4g}, "
                 f"c = {f.c:.5g} m/s, cg = {f.cg:.5g} m/s",
                 f"  H/S = {m.m1:.5g} (flap, Dean & Dalrymple 1991), stroke at the still-water level S = "
                 f"{m.stroke:.6g} m, gainstroke {self.gainstroke:g} -> largest angle "
                 f"{np.degrees(m.max_angle()):.4g} deg"
                 + (f"; 2nd harmonic at the still-water level {m.s2:.5g} sin 2th + {m.s2c:.5g} cos 2th m "
                    f"(second-order wavemaker theory with evanescent modes, solver.waves.second_order)"
                    if self.waveorder == 2 else ""),
                 f"  Ursell H L^2/h^3 = {f.ursell:.4g}, Miche H_max = {f.miche_hmax:.4g} m",
                 f"  start {self.start:g} s, duration {'to the end' if self.duration == 0 else f'{self.duration:g} s'}, "
                 f"ramp {self.ramp:g} periods, phase {self.phase:g} pi"]
        for w in f.warnings:
            lines.append(f"  WARNING: {w}")
        if self.waveorder == 2 and self.variabledraft < 0.5 * self.depth:
            lines.append("  WARNING: second order on a flap hinged near the bed is not validated: in our SPH check "
                         "(h 0.5 m, T 2.2 s, dp 0.04; docs/results/waves/waves_flapharmonic*.csv) the correction "
                         "lowered the free second harmonic for a hinge 0.5 h below the bed (2.72 -> 0.92 mm) but "
                         "not for a hinge on the bed (1.60 -> 2.56 mm)")
        return "\n".join(lines)


@dataclass
class SpectrumConfig:
    """``<piston_spectrum>``: irregular waves from a piston (:mod:`solver.waves.spectrum`), first order or with the
    subharmonic second-order correction. DualSPHysics's defaults: waveorder 1, spectrum jonswap, discretization
    stretched, peakcoef 3.3, waves 50, randomseed 0, serieini 0 (autofit false), ramptime 0, start 0, duration 0,
    gainstroke 1, pistondir (1,0,0)."""
    mkbound: int
    depth: float
    waveheight: float                       #: significant wave height Hs
    waveperiod: float                       #: peak period Tp
    waveorder: int = 1
    spectrum: str = "jonswap"
    discretization: str = "stretched"
    peakcoef: float = 3.3
    waves: int = 50
    randomseed: int = 0
    randomamplitude: bool = False           #: sphcli's extension: Rayleigh amplitudes (Tucker et al. 1984)
    serieini: float = 0.0
    autofit: bool = False
    ramptime: float = 0.0
    start: float = 0.0
    duration: float = 0.0
    gainstroke: float = 1.0
    pistondir: tuple = (1.0, 0.0, 0.0)
    savemotion: dict | None = None
    saveserie: dict | None = None
    gravity: float = G_DEFAULT
    file: str | None = None
    line: int | None = None
    awas: AwasZsurfConfig | None = None     #: <awas_zsurf> (pistons only)

    def awas_controller(self, dp: float, kernel_h: float | None = None, record: bool = False):
        """The :class:`AWASController` for this paddle (None without <awas_zsurf>)."""
        return _awas_controller(self, dp, kernel_h, record)

    def _series_kw(self) -> dict:
        """The settings of the series, as :class:`SpectrumMotion` takes them (shared with the flap's)."""
        return dict(spectrum=self.spectrum, gamma=self.peakcoef, waves=self.waves,
                    discretization=self.discretization, seed=self.randomseed, serieini=self.serieini,
                    autofit=self.autofit, ramptime=self.ramptime, start=self.start, duration=self.duration,
                    gainstroke=self.gainstroke, g=self.gravity, order=self.waveorder,
                    random_amplitude=self.randomamplitude)

    def motion(self) -> SpectrumMotion:
        return SpectrumMotion(self.waveheight, self.waveperiod, self.depth, direction=self.pistondir,
                              **self._series_kw())

    def describe(self) -> str:
        m = self.motion()
        f = theory.wave_facts(self.waveheight, self.waveperiod, self.depth, 1, self.gravity)
        m0 = float((m.amp ** 2).sum() / 2)
        steep = [float(2 * a / (2 * np.pi / k)) for a, k in zip(m.amp, m.k)]
        lines = [f"Wave paddle mkbound {self.mkbound}: irregular {self._paddle_name}, order {self.waveorder}, "
                 f"{self.spectrum} spectrum"
                 + (f" (peakcoef {self.peakcoef:g})" if self.spectrum == "jonswap" else ""),
                 f"  Hs = {self.waveheight:g} m, Tp = {self.waveperiod:g} s, depth = {self.depth:g} m, Lp = "
                 f"{f.L:.5g} m, kp h = {f.kh:.4g}; {self.waves} components ({self.discretization}) "
                 f"{m.f[0]:.4g} .. {m.f[-1]:.4g} Hz, seed {self.randomseed}"
                 + (", random amplitudes (Tucker et al. 1984)" if self.randomamplitude else ""),
                 f"  m0 of the components {m0:.4g} m^2 (Hm0 = 4 sqrt(m0) = {4 * np.sqrt(m0):.4g} m), largest "
                 f"component H/L {max(steep):.3g}, paddle excursion up to {m.max_excursion():.4g} m",
                 f"  series from {m.serieini:g} s{' (autofit)' if self.autofit else ''}, ramp {self.ramptime:g} s, "
                 f"start {self.start:g} s, duration {'to the end' if self.duration == 0 else f'{self.duration:g} s'}"]
        lines += _second_order_facts(m, self.waveperiod)
        if self.discretization == "cosstretched":
            lines.append(COSSTRETCHED_WARNING)
        if self.awas is not None:
            lines.append(_awas_line(self.awas, self.start + self.ramptime))
        hmax = [float(theory.miche_hmax(2 * np.pi / k, k * self.depth)) for k in m.k]
        over = [i for i, (a, hm) in enumerate(zip(m.amp, hmax)) if 2 * a > hm]
        if over:
            lines.append(f"  WARNING: {len(over)} component(s) above Miche's limit")
        if 1.86 * self.waveheight > 0.78 * self.depth:
            lines.append(f"  WARNING: Hmax ~ 1.86 Hs = {1.86 * self.waveheight:.3g} m exceeds the depth-limited "
                         f"breaking height 0.78 h = {0.78 * self.depth:.3g} m: the largest waves break")
        return "\n".join(lines)


    _paddle_name = "piston"


def _second_order_facts(m, Tp: float) -> list:
    """Lines on the subharmonic correction of a spectrum motion (order 2), else none."""
    if getattr(m, "order", 1) != 2:
        return []
    so = getattr(m, "swl", m).second_order            # a flap_spectrum's signal is its still-water level's
    fmax = so.W.max() / (2 * np.pi) if len(so.W) else 0.0
    return [f"  2nd order: subharmonic correction (Barthel et al. 1983, Schaffer 1996) over {so.pairs_kept} of "
            f"{so.pairs_total} component pairs ({100 * so.kept_share:.4g} % of their power), difference "
            f"frequencies {SUBHARMONIC_FMIN_COEF / Tp:.3g} ({SUBHARMONIC_FMIN_COEF:g} fp) .. {fmax:.3g} Hz; "
            f"largest subharmonic paddle displacement ~ {so.max_estimate(200.0 * Tp):.4g} m"]


@dataclass
class FlapSpectrumConfig(SpectrumConfig):
    """``<flap_spectrum>``: irregular waves from a flap: the spectrum's settings (no pistondir) and the flap's
    hinge (variabledraft, flapaxis0, flapaxis1), :class:`solver.waves.flap.FlapSpectrumMotion`."""
    variabledraft: float = 0.0
    flapaxis0: tuple = (0.0, -1.0, 0.0)
    flapaxis1: tuple = (0.0, 1.0, 0.0)
    _paddle_name = "flap"

    def motion(self) -> FlapSpectrumMotion:
        return FlapSpectrumMotion(self.depth, self.flapaxis0, self.flapaxis1, variabledraft=self.variabledraft,
                                  Hs=self.waveheight, Tp=self.waveperiod, **self._series_kw())


@dataclass
class FocusedConfig(SpectrumConfig):
    """``<piston_focused>``: a focused wave group (first order, :class:`solver.waves.spectrum.FocusedMotion`).
    DualSPHysics's defaults: discretization regular, waves 128, fphase 0 (degrees), maxwaveh nwaves 1000, fpretime
    5 s, fmovtime 0 (no end), fmovramp 0; several <savemotion> allowed."""
    xf: float = 0.0
    fphase: float = 0.0
    nwaves: int = 1000
    fpretime: float = 5.0
    fmovtime: float = 0.0
    fmovramp: float = 0.0

    def motion(self) -> FocusedMotion:
        return FocusedMotion(self.waveheight, self.waveperiod, self.depth, self.xf, fphase_deg=self.fphase,
                             nwaves=self.nwaves, fpretime=self.fpretime, fmovtime=self.fmovtime,
                             fmovramp=self.fmovramp, spectrum=self.spectrum, gamma=self.peakcoef, waves=self.waves,
                             discretization=self.discretization, seed=self.randomseed, ramptime=self.ramptime,
                             start=self.start, duration=self.duration, direction=self.pistondir,
                             gainstroke=self.gainstroke, g=self.gravity, order=self.waveorder)

    def describe(self) -> str:
        m = self.motion()
        f = theory.wave_facts(self.waveheight, self.waveperiod, self.depth, 1, self.gravity)
        lines = [f"Wave paddle mkbound {self.mkbound}: focused wave group, order {self.waveorder}, "
                 f"{self.spectrum} spectrum"
                 + (f" (peakcoef {self.peakcoef:g})" if self.spectrum == "jonswap" else ""),
                 f"  Hs = {self.waveheight:g} m, Tp = {self.waveperiod:g} s, depth = {self.depth:g} m, Lp = "
                 f"{f.L:.5g} m; {self.waves} components ({self.discretization}) {m.f[0]:.4g} .. {m.f[-1]:.4g} Hz",
                 f"  focus at x = {self.xf:g} m in front of the paddle, t = {m.t_focus:.4g} s, phase "
                 f"{self.fphase:g} deg; linear crest A = sqrt(2 m0 ln {self.nwaves}) = {m.crest:.4g} m (NewWave)",
                 f"  paddle excursion up to {m.max_excursion():.4g} m, ramp {self.ramptime:g} s"
                 + (f", motion ends at {self.fmovtime:g} s (ramp {self.fmovramp:g} s)" if self.fmovtime > 0 else "")]
        lines += _second_order_facts(m, self.waveperiod)
        if self.discretization == "cosstretched":
            lines.append(COSSTRETCHED_WARNING)
        if m.crest > 0.78 * self.depth / 1.5:
            lines.append(f"  WARNING: the focused crest {m.crest:.3g} m is large for {self.depth:g} m of water: the "
                         f"group may break before the focus")
        return "\n".join(lines)


@dataclass
class SolitaryConfig:
    """``<piston_solitary>``: one or several solitary waves from a piston (:mod:`solver.waves.solitary`).
    DualSPHysics's defaults: theory 2 (Boussinesq), start 0, durationcoef 1, waves 1, pistondir (1,0,0); for wave
    i > 1 waveheight<i> defaults to the previous wave's height and startcoef<i> to 1."""
    mkbound: int
    depth: float
    heights: tuple                          #: one per wave
    theory: int = 2
    start: float = 0.0
    durationcoef: float = 1.0
    startcoefs: tuple = ()                  #: startcoef2.. (one per wave after the first)
    pistondir: tuple = (1.0, 0.0, 0.0)
    savemotion: dict | None = None
    gravity: float = G_DEFAULT
    file: str | None = None
    line: int | None = None
    awas = None                             #: no absorption for solitary waves

    @property
    def waveheight(self) -> float:
        """The smallest wave of the series (what the H/dp resolution check must look at)."""
        return min(self.heights)

    def motion(self) -> SolitaryMotion:
        return SolitaryMotion(self.heights, self.depth, theory=self.theory, start=self.start,
                              durationcoef=self.durationcoef, startcoefs=self.startcoefs, direction=self.pistondir,
                              g=self.gravity)

    def describe(self) -> str:
        m = self.motion()
        lines = [f"Wave paddle mkbound {self.mkbound}: solitary piston, {len(m.waves)} wave(s), theory {self.theory} "
                 f"{THEORIES[self.theory]}, depth = {self.depth:g} m, direction "
                 f"({', '.join(f'{c:g}' for c in self.pistondir)})"]
        for i, w in enumerate(m.waves, 1):
            lines.append(f"  wave {i}: H = {w.H:g} m (H/h = {w.H / self.depth:.3g}, McCowan limit {MCCOWAN}), "
                         f"k = {w.k:.5g} 1/m, c = {w.c:.5g} m/s, stroke {w.stroke:.5g} m, motion {w.start:.4g} .. "
                         f"{w.t_end:.4g} s (duration {w.duration:.4g} s), crest leaves the paddle at "
                         f"{w.t_crest:.4g} s")
            for text in solitary_warnings(w.H, self.depth, self.theory):
                lines.append(f"  WARNING: wave {i}: {text}")
        lines.append(f"  total stroke {m.max_excursion():.5g} m, peak paddle velocity {m.peak_velocity():.4g} m/s")
        return "\n".join(lines)


@dataclass
class WavePaddles:
    pistons: list[PistonConfig] = field(default_factory=list)

    def by_mkbound(self) -> dict[int, PistonConfig]:
        return {p.mkbound: p for p in self.pistons}


def _parse_awas(elem, ctx: Ctx, piston) -> AwasZsurfConfig:
    for c in children(elem):
        if c.tag not in AWAS_KEYS:
            raise ctx.error(c, f"unknown element <{c.tag}> in <awas_zsurf>; expected one of {', '.join(AWAS_KEYS)}")
    swl, _ = ctx.setting(elem, "swl", required=True)
    gaugey, _ = ctx.setting(elem, "gaugey", required=True)
    startawas, e_start = ctx.setting(elem, "startawas")
    elevation, e_el = ctx.setting(elem, "elevation", default=2, kind=int)
    if elevation not in (1, 2):
        raise ctx.error(e_el, f"elevation order must be 1 or 2, not {elevation}")
    gx = children(elem, "gaugex")
    gaugex = gaugex_h = gaugex_dp = None
    if len(gx) > 1:
        raise ctx.error(gx[1], "<gaugex> given more than once")
    if gx:
        g = gx[0]
        gaugex, gaugex_h, gaugex_dp = ctx.float_attr(g, "value"), ctx.float_attr(g, "valueh"), ctx.float_attr(g, "valuedp")
        given = sum(v is not None for v in (gaugex, gaugex_h, gaugex_dp))
        if given > 1:
            raise ctx.error(g, "gaugex must be given only once (value, valueh or valuedp)")
        if given == 0:
            raise ctx.error(g, "gaugex needs value, valueh or valuedp")
        if any(v is not None and v < 0 for v in (gaugex, gaugex_h, gaugex_dp)):
            raise ctx.error(g, "gaugex must not be negative (the gauge is in front of the paddle)")
    gaugezmin, _ = ctx.setting(elem, "gaugezmin")
    gaugezmax, e_zmax = ctx.setting(elem, "gaugezmax")
    if gaugezmin is not None and gaugezmax is not None and gaugezmax <= gaugezmin:
        raise ctx.error(e_zmax, f"gaugezmax ({gaugezmax:g}) must be above gaugezmin ({gaugezmin:g})")
    gaugedp, e_gdp = ctx.setting(elem, "gaugedp", default=0.1)
    if gaugedp <= 0:
        raise ctx.error(e_gdp, "gaugedp must be positive")
    coefmasslimit, e_cm = ctx.setting(elem, "coefmasslimit")
    if coefmasslimit is not None and not (0 < coefmasslimit < 1):
        raise ctx.error(e_cm, "coefmasslimit must be between 0 and 1 (a fraction of the particle mass)")
    savedata, e_sd = ctx.setting(elem, "savedata", default=0, kind=int)
    if savedata not in (0, 1, 2, 3):
        raise ctx.error(e_sd, "savedata must be 0, 1, 2 or 3")
    limitace, e_la = ctx.setting(elem, "limitace", default=2.0)
    if limitace < 0:
        raise ctx.error(e_la, "limitace must not be negative (0 disables the limit)")
    coefstroke = coefperiod = 0.0
    powerfunc = 1.0
    corr = children(elem, "correction")
    if corr:
        c = corr[0]
        coefstroke = ctx.float_attr(c, "coefstroke", 0.0)
        coefperiod = ctx.float_attr(c, "coefperiod", 0.0)
        powerfunc = ctx.float_attr(c, "powerfunc", 1.0)
        if powerfunc < 1:
            raise ctx.error(c, "powerfunc must not be lower than 1")
        if coefstroke or coefperiod:
            if coefstroke < 1:
                raise ctx.error(c, "coefstroke must be at least 1 (times the paddle amplitude)")
            if coefperiod <= 0:
                raise ctx.error(c, "coefperiod must be positive (times the wave period)")
    if abs(piston.pistondir[0] - 1) > 1e-12 or piston.pistondir[1] or piston.pistondir[2]:
        raise ctx.error(elem, "AWAS can only be used with a piston moving in +x (pistondir 1 0 0)")
    if hasattr(piston, "ramptime"):            # a spectrum's ramp is in seconds
        t_ramp_end, what = piston.start + piston.ramptime, "start + ramptime"
    else:
        t_ramp_end, what = piston.start + piston.ramp * piston.waveperiod, "start + ramp*T"
    if startawas is not None and startawas < t_ramp_end - 1e-12:
        raise ctx.error(e_start, f"startawas = {startawas:g} s is before the end of the wave ramp "
                               f"({what} = {t_ramp_end:g} s)")
    return AwasZsurfConfig(swl=swl, gaugey=gaugey, startawas=startawas, elevation=elevation, gaugex=gaugex,
                           gaugex_h=gaugex_h, gaugex_dp=gaugex_dp, gaugezmin=gaugezmin, gaugezmax=gaugezmax,
                           gaugedp=gaugedp, coefmasslimit=coefmasslimit, savedata=savedata, limitace=limitace,
                           coefstroke=coefstroke, coefperiod=coefperiod, powerfunc=powerfunc, file=ctx.file,
                           line=elem.sourceline)


def _regular_wave(elem, ctx: Ctx, gravity: float, keys) -> dict:
    """The settings a regular-wave paddle (<piston>, <flap>) shares, checked: the paddle must be able to make the
    wave (Miche and depth-limited breaking)."""
    for c in children(elem):
        if c.tag not in keys:
            raise ctx.error(c, f"unknown element <{c.tag}> in <{elem.tag}>; expected one of {', '.join(keys)}")
    mkbound, e_mk = ctx.setting(elem, "mkbound", required=True, kind=int)
    if mkbound < 0:
        raise ctx.error(e_mk, "mkbound must not be negative")
    depth, e_depth = ctx.setting(elem, "depth", required=True)
    H, e_H = ctx.setting(elem, "waveheight", required=True)
    T, e_T = ctx.setting(elem, "waveperiod", required=True)
    start, e_start = ctx.setting(elem, "start", default=0.0)
    duration, e_dur = ctx.setting(elem, "duration", default=0.0)
    order, e_ord = ctx.setting(elem, "waveorder", default=1, kind=int)
    gain, e_gain = ctx.setting(elem, "gainstroke", default=1.0)
    phase, _ = ctx.setting(elem, "phase", default=0.0)
    ramp, e_ramp = ctx.setting(elem, "ramp", default=0.0)
    for v, e, name in ((depth, e_depth, "depth"), (H, e_H, "waveheight"), (T, e_T, "waveperiod"),
                       (gain, e_gain, "gainstroke")):
        if not v > 0:
            raise ctx.error(e, f"{name} must be positive, got {v:g}")
    for v, e, name in ((start, e_start, "start"), (duration, e_dur, "duration"), (ramp, e_ramp, "ramp")):
        if v < 0:
            raise ctx.error(e, f"{name} must not be negative, got {v:g}")
    if order not in (1, 2):
        raise ctx.error(e_ord, f"waveorder must be 1 or 2, not {order}")
    if not gravity > 0:
        raise ctx.error(elem, "gravity must point down (|g| > 0) to generate waves")
    # a wave the paddle can make: it must not break at the paddle
    k = theory.wave_number(T, depth, gravity)
    L = 2 * np.pi / k
    hmax = float(theory.miche_hmax(L, k * depth))
    if H > hmax:
        raise ctx.error(e_H, f"waveheight {H:g} m cannot be generated: above the Miche breaking limit "
                           f"0.142 L tanh(kh) = {hmax:.4g} m for T = {T:g} s in {depth:g} m of water (L = {L:.4g} m)")
    if H / depth > 0.78:
        raise ctx.error(e_H, f"waveheight {H:g} m cannot be generated in {depth:g} m of water: H/h = "
                           f"{H / depth:.3g} exceeds the depth-limited breaking ratio 0.78")
    savemotion = _save_attrs(elem, ctx, "savemotion")
    return dict(mkbound=mkbound, depth=depth, waveheight=H, waveperiod=T, start=start, duration=duration,
                waveorder=order, gainstroke=gain, phase=phase, ramp=ramp, savemotion=savemotion,
                gravity=float(gravity), file=ctx.file, line=elem.sourceline), e_ord


def parse_piston(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> PistonConfig:
    """One ``<piston>`` element -> :class:`PistonConfig` (validated: the paddle must be able to make the wave)."""
    ctx = ctx or Ctx()
    common, _ = _regular_wave(elem, ctx, gravity, PISTON_KEYS)
    cfg = PistonConfig(pistondir=_pistondir(elem, ctx, gravity), **common)
    aw = children(elem, "awas_zsurf")
    if len(aw) > 1:
        raise ctx.error(aw[1], "<awas_zsurf> given more than once")
    if aw:
        cfg.awas = _parse_awas(aw[0], ctx, cfg)
    return cfg


def parse_flap(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> FlapConfig:
    """One ``<flap>`` element -> :class:`FlapConfig` (first order; AWAS on a flap is refused by name)."""
    ctx = ctx or Ctx()
    aw = children(elem, "awas_zsurf")
    if aw:
        raise ctx.error(aw[0], "<awas_zsurf> on a <flap> is not supported yet (AWAS drives pistons only)",
                        NotSupportedError)
    common, e_ord = _regular_wave(elem, ctx, gravity, FLAP_KEYS + ("awas_zsurf",))
    return FlapConfig(**_flap_hinge(elem, ctx, common["depth"]), **common)


def _flap_hinge(elem, ctx: Ctx, depth: float) -> dict:
    """variabledraft, flapaxis0 and flapaxis1 of a <flap> or <flap_spectrum>, checked."""
    draft, e_draft = ctx.setting(elem, "variabledraft", default=0.0)
    if not draft > -depth:
        raise ctx.error(e_draft, f"variabledraft = {draft:g} puts the hinge above the still-water level (depth "
                                 f"{depth:g} m): it must be more than -depth")
    a0 = ctx.point(ctx.child(elem, "flapaxis0", required=True))
    e1 = ctx.child(elem, "flapaxis1", required=True)
    a1 = ctx.point(e1)
    if a0 == a1:
        raise ctx.error(e1, "flapaxis1 equals flapaxis0: the two points give the hinge's axis")
    if abs(a0[2] - a1[2]) > 1e-9 * (1.0 + abs(a0[2])):
        raise ctx.error(e1, "the flap's axis must be horizontal: flapaxis0 and flapaxis1 need the same z")
    return dict(variabledraft=draft, flapaxis0=a0, flapaxis1=a1)


def parse_piston_spectrum(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> SpectrumConfig:
    """One ``<piston_spectrum>`` -> :class:`SpectrumConfig` (first or second order)."""
    ctx = ctx or Ctx()
    cfg = SpectrumConfig(**_spectrum_settings(elem, ctx, gravity, SPECTRUM_KEYS, waves=50, discretization="stretched"))
    aw = children(elem, "awas_zsurf")
    if len(aw) > 1:
        raise ctx.error(aw[1], "<awas_zsurf> given more than once")
    if aw:
        cfg.awas = _parse_awas(aw[0], ctx, cfg)
    return cfg


def parse_flap_spectrum(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> "FlapSpectrumConfig":
    """One ``<flap_spectrum>`` -> :class:`FlapSpectrumConfig` (the spectrum's settings and a flap's hinge)."""
    ctx = ctx or Ctx()
    aw = children(elem, "awas_zsurf")
    if aw:
        raise ctx.error(aw[0], "<awas_zsurf> on a <flap_spectrum> is not supported yet (AWAS drives pistons only)",
                        NotSupportedError)
    kw = _spectrum_settings(elem, ctx, gravity, FLAP_SPECTRUM_KEYS, waves=50, discretization="stretched")
    kw.pop("pistondir")
    return FlapSpectrumConfig(**_flap_hinge(elem, ctx, kw["depth"]), **kw)


def parse_piston_focused(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> FocusedConfig:
    """One ``<piston_focused>`` -> :class:`FocusedConfig` (first order, :class:`solver.waves.spectrum.FocusedMotion`)."""
    ctx = ctx or Ctx()
    kw = _spectrum_settings(elem, ctx, gravity, FOCUSED_KEYS, waves=128, discretization="regular")
    kw.pop("serieini"), kw.pop("autofit"), kw.pop("saveserie")
    xf, e_xf = ctx.setting(elem, "xf", required=True)
    if not xf > 0:
        raise ctx.error(e_xf, f"xf (the focus, metres in front of the paddle) must be positive, got {xf:g}")
    fphase, _ = ctx.setting(elem, "fphase", default=0.0)
    fpretime, e_pre = ctx.setting(elem, "fpretime", default=5.0)
    fmovtime, e_mov = ctx.setting(elem, "fmovtime", default=0.0)
    fmovramp, e_mr = ctx.setting(elem, "fmovramp", default=0.0)
    for v, e, name in ((fpretime, e_pre, "fpretime"), (fmovtime, e_mov, "fmovtime"), (fmovramp, e_mr, "fmovramp")):
        if v < 0:
            raise ctx.error(e, f"{name} must not be negative, got {v:g}")
    if fmovtime > 0 and fmovramp > fmovtime:
        raise ctx.error(e_mr, f"fmovramp {fmovramp:g} s is longer than the motion (fmovtime {fmovtime:g} s)")
    nwaves = 1000
    mw = ctx.child(elem, "maxwaveh")
    if mw is not None:
        if mw.get("time") is not None:
            raise ctx.error(mw, "<maxwaveh time=...> is not supported yet: give nwaves (the number of waves the "
                                "largest crest is expected in)", NotSupportedError)
        nwaves = ctx.int_attr(mw, "nwaves", 1000)
        if nwaves < 2:
            raise ctx.error(mw, f"maxwaveh nwaves must be 2 or more, got {nwaves}")
    saves = [_attrs_of(e, ctx) for e in children(elem, "savemotion")]
    kw["savemotion"] = saves or None
    return FocusedConfig(xf=xf, fphase=fphase, nwaves=nwaves, fpretime=fpretime, fmovtime=fmovtime,
                         fmovramp=fmovramp, **kw)


def _spectrum_settings(elem, ctx: Ctx, gravity: float, keys, *, waves: int, discretization: str) -> dict:
    """The settings <piston_spectrum> and <piston_focused> share, checked (DualSPHysics's defaults; their own
    defaults for the number of components and the discretization)."""
    for c in children(elem):
        if c.tag not in keys:
            raise ctx.error(c, f"unknown element <{c.tag}> in <{elem.tag}>; expected one of {', '.join(keys)}")
    if keys is not FOCUSED_KEYS and len(children(elem, "savemotion")) > 1:
        raise ctx.error(children(elem, "savemotion")[1], "<savemotion> given more than once")
    mkbound, e_mk = ctx.setting(elem, "mkbound", required=True, kind=int)
    if mkbound < 0:
        raise ctx.error(e_mk, "mkbound must not be negative")
    order, e_ord = ctx.setting(elem, "waveorder", default=1, kind=int)
    if order not in (1, 2):
        raise ctx.error(e_ord, f"waveorder must be 1 or 2, not {order}")
    depth, e_depth = ctx.setting(elem, "depth", required=True)
    Hs, e_H = ctx.setting(elem, "waveheight", required=True)
    Tp, e_T = ctx.setting(elem, "waveperiod", required=True)
    gamma, e_g = ctx.setting(elem, "peakcoef", default=3.3)
    nw, e_nw = ctx.setting(elem, "waves", default=waves, kind=int)
    seed, e_seed = ctx.setting(elem, "randomseed", default=0, kind=int)
    ramptime, e_ramp = ctx.setting(elem, "ramptime", default=0.0)
    start, e_start = ctx.setting(elem, "start", default=0.0)
    duration, e_dur = ctx.setting(elem, "duration", default=0.0)
    gain, e_gain = ctx.setting(elem, "gainstroke", default=1.0)
    for v, e, name in ((depth, e_depth, "depth"), (Hs, e_H, "waveheight"), (Tp, e_T, "waveperiod"),
                       (gamma, e_g, "peakcoef"), (gain, e_gain, "gainstroke")):
        if not v > 0:
            raise ctx.error(e, f"{name} must be positive, got {v:g}")
    for v, e, name in ((ramptime, e_ramp, "ramptime"), (start, e_start, "start"), (duration, e_dur, "duration")):
        if v < 0:
            raise ctx.error(e, f"{name} must not be negative, got {v:g}")
    if not 1 <= nw <= 100000:
        raise ctx.error(e_nw, f"waves must be 1 to 100000, not {nw}")
    if seed < 0:
        raise ctx.error(e_seed, f"randomseed must not be negative, got {seed}")
    texts = {}
    for key, allowed in (("spectrum", SPECTRA), ("discretization", DISCRETIZATIONS)):
        el = ctx.child(elem, key)
        if el is None:
            continue
        v = (el.get("value") or "").strip().lower()
        if v not in allowed:
            raise ctx.error(el, f"{key} value=\"{el.get('value')}\": expected one of {', '.join(allowed)}")
        texts[key] = v
    if Hs / depth > 0.78:
        raise ctx.error(e_H, f"waveheight {Hs:g} m in {depth:g} m of water: Hs/h = {Hs / depth:.3g} exceeds the "
                             f"depth-limited breaking ratio 0.78")
    serieini, autofit = 0.0, False
    se = ctx.child(elem, "serieini")
    if se is not None:
        serieini = ctx.float_attr(se, "value", 0.0)
        autofit = bool(ctx.bool_attr(se, "autofit", False))
        if serieini < 0:
            raise ctx.error(se, f"serieini must not be negative, got {serieini:g}")
    pdir = (1.0, 0.0, 0.0) if keys is FLAP_SPECTRUM_KEYS else _pistondir(elem, ctx, gravity)
    extra = {}
    if "randomamplitude" in keys:
        ra = ctx.child(elem, "randomamplitude")
        extra["randomamplitude"] = bool(ctx.bool_attr(ra, "value", False)) if ra is not None else False
    return dict(mkbound=mkbound, waveorder=order, depth=depth, waveheight=Hs, waveperiod=Tp, spectrum=texts.get("spectrum", "jonswap"),
                discretization=texts.get("discretization", discretization), peakcoef=gamma, waves=nw,
                randomseed=seed, serieini=serieini, autofit=autofit, ramptime=ramptime, start=start,
                duration=duration, gainstroke=gain, pistondir=pdir, savemotion=_save_attrs(elem, ctx, "savemotion"),
                saveserie=_save_attrs(elem, ctx, "saveserie"), gravity=float(gravity), file=ctx.file,
                line=elem.sourceline, **extra)


def _pistondir(elem, ctx: Ctx, gravity: float) -> tuple:
    """``<pistondir>`` as a unit vector (default (1, 0, 0)); and gravity must point down to make waves."""
    pdir = (1.0, 0.0, 0.0)
    pd = children(elem, "pistondir")
    if pd:
        pdir = ctx.point(pd[0])
        n = float(np.linalg.norm(pdir))
        if not n > 0:
            raise ctx.error(pd[0], "pistondir must be a non-zero vector")
        pdir = tuple(float(c) / n for c in pdir)
    if not gravity > 0:
        raise ctx.error(elem, "gravity must point down (|g| > 0) to generate waves")
    return pdir


def _attrs_of(e, ctx: Ctx) -> dict:
    return {k: ctx.number(e, k, v) for k, v in e.attrib.items()
            if k not in ("comment", "units_comment", "cmt") and not k.startswith("_")}


def _save_attrs(elem, ctx: Ctx, tag: str) -> dict | None:
    sm = children(elem, tag)
    return _attrs_of(sm[0], ctx) if sm else None


def parse_piston_solitary(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> SolitaryConfig:
    """One ``<piston_solitary>`` -> :class:`SolitaryConfig` (every wave below McCowan's breaking limit)."""
    ctx = ctx or Ctx()
    known = set(SOLITARY_KEYS) | {f"{k}{i}" for k in ("waveheight", "startcoef") for i in range(2, 11)}
    for c in children(elem):
        if c.tag not in known:
            raise ctx.error(c, f"unknown element <{c.tag}> in <piston_solitary>; expected one of "
                               f"{', '.join(SOLITARY_KEYS)}, waveheight2.., startcoef2..")
    mkbound, e_mk = ctx.setting(elem, "mkbound", required=True, kind=int)
    if mkbound < 0:
        raise ctx.error(e_mk, "mkbound must not be negative")
    depth, e_depth = ctx.setting(elem, "depth", required=True)
    H, e_H = ctx.setting(elem, "waveheight", required=True)
    th, e_th = ctx.setting(elem, "theory", default=2, kind=int)
    start, e_start = ctx.setting(elem, "start", default=0.0)
    dcoef, e_dc = ctx.setting(elem, "durationcoef", default=1.0)
    nw, e_nw = ctx.setting(elem, "waves", default=1, kind=int)
    if th not in THEORIES:
        raise ctx.error(e_th, f"theory must be 1 (Rayleigh), 2 (Boussinesq) or 3 (KdV), not {th}")
    for v, e, name in ((depth, e_depth, "depth"), (H, e_H, "waveheight"), (dcoef, e_dc, "durationcoef")):
        if not v > 0:
            raise ctx.error(e, f"{name} must be positive, got {v:g}")
    if start < 0:
        raise ctx.error(e_start, f"start must not be negative, got {start:g}")
    if not 1 <= nw <= 10:
        raise ctx.error(e_nw, f"waves must be 1 to 10, not {nw}")
    for i in range(nw + 1, 11):
        for k in ("waveheight", "startcoef"):
            extra = children(elem, f"{k}{i}")
            if extra:
                raise ctx.error(extra[0], f"<{k}{i}> is for wave {i}, but <waves> is {nw}: raise <waves> or "
                                          f"remove it")
    heights, coefs = [H], []
    for i in range(2, nw + 1):
        hi, e_hi = ctx.setting(elem, f"waveheight{i}", default=heights[-1])
        ci, e_ci = ctx.setting(elem, f"startcoef{i}", default=1.0)
        if not hi > 0:
            raise ctx.error(e_hi, f"waveheight{i} must be positive, got {hi:g}")
        if ci < 0:
            raise ctx.error(e_ci, f"startcoef{i} must not be negative, got {ci:g}")
        heights.append(hi)
        coefs.append(ci)
    for i, hi in enumerate(heights, 1):
        if hi / depth > MCCOWAN:
            el = e_H if i == 1 else children(elem, f"waveheight{i}")[0] if children(elem, f"waveheight{i}") else e_H
            raise ctx.error(el, f"wave {i}: H = {hi:g} m cannot be generated in {depth:g} m of water: H/h = "
                                f"{hi / depth:.3g} is above McCowan's breaking limit {MCCOWAN}")
    pdir = _pistondir(elem, ctx, gravity)
    savemotion = _save_attrs(elem, ctx, "savemotion")
    return SolitaryConfig(mkbound=mkbound, depth=depth, heights=tuple(heights), theory=th, start=start,
                          durationcoef=dcoef, startcoefs=tuple(coefs), pistondir=pdir, savemotion=savemotion,
                          gravity=float(gravity), file=ctx.file, line=elem.sourceline)


def parse_wavepaddles(elem, ctx: Ctx | None = None, *, gravity: float = theory.G) -> WavePaddles:
    """``<wavepaddles>`` -> :class:`WavePaddles`. ``elem`` may be <wavepaddles>, <special> or <execution>
    (None -> no paddles). Unsupported generators (flap, spectra, solitary) raise NotSupportedError."""
    if elem is None:
        return WavePaddles()
    ctx = ctx or Ctx()
    if elem.tag in ("execution", "special"):
        if elem.tag == "execution":
            sp = children(elem, "special")
            if not sp:
                return WavePaddles()
            elem = sp[0]
        wp = children(elem, "wavepaddles")
        if not wp:
            return WavePaddles()
        elem = wp[0]
    out = WavePaddles()
    seen = {}
    for c in children(elem):
        if c.tag in GENERATORS:
            p = GENERATORS[c.tag](c, ctx, gravity=gravity)
            if p.mkbound in seen:
                raise ctx.error(c, f"mkbound {p.mkbound} already has a wave paddle (line {seen[p.mkbound]})")
            seen[p.mkbound] = c.sourceline
            out.pistons.append(p)
        elif c.tag in PADDLE_NOT_SUPPORTED:
            raise ctx.error(c, f"<{c.tag}> wave generation is not supported yet (sphcli generates "
                               f"{' and '.join(f'<{g}>' for g in GENERATORS)})", NotSupportedError)
        else:
            raise ctx.error(c, f"unknown wave paddle <{c.tag}>; expected one of "
                               f"{', '.join(f'<{g}>' for g in GENERATORS)}")
    return out


#: Wave generators by XML tag (see docs/how_to/wave_generator.md). A parser takes (element, Ctx, gravity=) and
#: returns a paddle config with ``mkbound``, ``depth``, ``awas`` (or None), ``file``/``line`` and ``motion()``: an
#: object with ``displacement(t)``, ``velocity(t)`` (scalars along ``direction``, a unit 3-vector) and
#: ``max_excursion()``, which is all the run's motion coupling (:mod:`sphcli.run.motion`) uses. Registering a tag
#: here is what makes it supported; the tags in PADDLE_NOT_SUPPORTED are refused by name.
GENERATORS = {"piston": parse_piston, "flap": parse_flap, "piston_spectrum": parse_piston_spectrum,
              "flap_spectrum": parse_flap_spectrum,
              "piston_focused": parse_piston_focused, "piston_solitary": parse_piston_solitary}


def check_paddles_move(paddles: WavePaddles, motion: "MotionDef") -> None:
    """Each paddle's mkbound must be a moving boundary (an ``<objreal ref=mkbound>`` in <motion>), as DualSPHysics
    requires; raises CaseError on the piston element otherwise."""
    refs = motion.by_ref() if motion is not None else {}
    for p in paddles.pistons:
        if p.mkbound not in refs:
            raise CaseError(f"wave paddle mkbound {p.mkbound} is not a moving boundary: add "
                            f"<objreal ref=\"{p.mkbound}\"><begin mov=\"1\" start=\"0\"/><mvnull id=\"1\"/></objreal> "
                            f"to <motion>", file=p.file, line=p.line, element="piston")


def _awas_line(a: AwasZsurfConfig, ramp_end: float) -> str:
    st = a.startawas if a.startawas is not None else ramp_end
    gx = (f"{a.gaugex:g} m" if a.gaugex is not None else f"{a.gaugex_h:g} h" if a.gaugex_h is not None
          else f"{a.gaugex_dp if a.gaugex_dp is not None else 5:g} dp")
    corr = ("off" if not a.coefstroke else
            f"coefstroke {a.coefstroke:g}, coefperiod {a.coefperiod:g}, powerfunc {a.powerfunc:g}")
    return (f"  AWAS-Zsurf from {st:g} s: elevation order {a.elevation}, SWL {a.swl:g} m, gauge {gx} in front of "
            f"the paddle at y = {a.gaugey:g}, limitace {a.limitace:g}, drift correction {corr}")


def describe(p) -> str:
    """Human-readable summary of the wave a paddle makes (for gencase / run start)."""
    if not isinstance(p, PistonConfig):
        return p.describe()
    f = p.facts()
    m = p.motion()
    lines = [f"Wave paddle mkbound {p.mkbound}: regular piston, order {p.waveorder}",
             f"  H = {f.H:g} m, T = {f.T:g} s, depth = {f.depth:g} m, direction ({', '.join(f'{c:g}' for c in p.pistondir)})",
             f"  k = {f.k:.6g} rad/m, L = {f.L:.6g} m, kh = {f.kh:.4g}, c = {f.c:.5g} m/s, cg = {f.cg:.5g} m/s, "
             f"n = {f.n:.4g}",
             f"  H/S = {f.H / f.stroke:.5g}, stroke S = {f.stroke:.6g} m, gainstroke {p.gainstroke:g} -> paddle "
             f"amplitude {m.amp1:.6g} m" + (f", 2nd-order amplitude {m.amp2:.6g} m (Madsen 1971)"
                                             if p.waveorder == 2 else ""),
             f"  peak paddle velocity {m.amp1 * m.omega + 2 * abs(m.amp2) * m.omega:.4g} m/s, peak acceleration "
             f"{m.peak_acceleration():.4g} m/s^2",
             f"  Ursell H L^2/h^3 = {f.ursell:.4g} (Madsen 2nd-order limit 8 pi^2/3 = {theory.MADSEN_URSELL_LIMIT:.4g}), "
             f"Miche H_max = {f.miche_hmax:.4g} m",
             f"  start {p.start:g} s, duration {'to the end' if p.duration == 0 else f'{p.duration:g} s'}, "
             f"ramp {p.ramp:g} periods ({p.ramp * p.waveperiod:g} s), phase {p.phase:g} pi"]
    if p.awas is not None:
        lines.append(_awas_line(p.awas, p.start + p.ramp * p.waveperiod))
    for w in f.warnings:
        lines.append(f"  WARNING: {w}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------------------------------
# motion
# ---------------------------------------------------------------------------------------------------------------------
@dataclass
class ObjMotion:
    """``<objreal ref=mk>``: the motion chain of one boundary mk (mkbound number)."""
    ref: int
    begin_id: int
    start: float
    finish: float | None
    segments: list[Segment]
    file: str | None = None
    line: int | None = None

    def chain(self) -> MotionChain:
        return MotionChain(self.segments, self.begin_id, self.start, self.finish)


@dataclass
class MotionDef:
    objects: list[ObjMotion] = field(default_factory=list)

    def by_ref(self) -> dict[int, ObjMotion]:
        return {o.ref: o for o in self.objects}


def numeric_rows(path: Path):
    """(line number, values) of each data row of a time-series file: numbers separated by ';', ',' or blanks; blank
    and '#' lines skipped, non-numeric rows before the first data row are a header, one after it is an error naming
    the file and line. Shared by mvfile/mvrotfile and accinputs' acctimesfile."""
    seen = False
    with open(path, encoding="utf-8", errors="replace") as fh:
        for lineno, raw in enumerate(fh, start=1):
            s = raw.strip()
            if not s or s.startswith("#"):
                continue
            parts = [p for p in s.replace(";", " ").replace(",", " ").replace("\t", " ").split(" ") if p]
            try:
                vals = [float(p) for p in parts]
            except ValueError:
                if not seen:
                    continue            # header
                raise CaseError(f"row is not numbers: {s[:60]!r}", file=str(path), line=lineno) from None
            seen = True
            yield lineno, vals


def read_motion_file(path, fields: int | None, col_t: int, cols: dict, *, xml_file=None, elem=None):
    """Read an mvfile time series: rows of numbers separated by ';', ',' or blanks; leading non-numeric rows are a
    header. Returns (times, disp (n, 3)). Errors name the data file and its line."""
    path = Path(path)
    if not path.is_file():
        raise CaseError(f"motion file not found: {path}", file=xml_file, line=getattr(elem, "sourceline", None),
                        element="file")
    times, disp = [], []
    lines_of = []
    need = max([col_t] + list(cols.values()))
    for lineno, vals in numeric_rows(path):
        if fields is not None and len(vals) < fields:
            raise CaseError(f"row has {len(vals)} values, fields={fields} expected", file=str(path), line=lineno)
        if len(vals) <= need:
            raise CaseError(f"row has {len(vals)} values, column {need} needed", file=str(path), line=lineno)
        times.append(vals[col_t])
        disp.append([vals[cols[a]] if a in cols else 0.0 for a in "xyz"])
        lines_of.append(lineno)
    if not times:
        raise CaseError("motion file holds no data rows", file=str(path))
    t = np.asarray(times)
    d = np.asarray(disp, dtype=float)
    dt = np.diff(t)
    bad = np.nonzero(dt < 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise CaseError(f"time must not decrease: t = {t[i]:g} follows t = {t[i - 1]:g}", file=str(path),
                        line=lines_of[i])
    # a row that repeats the previous time and values (DualSPHysics's 17_WaveRunup starts with two) adds nothing;
    # the same time with other values would be a jump, which no interpolation can follow
    rep = np.nonzero(dt == 0)[0]
    jump = [i for i in rep if not np.array_equal(d[i], d[i + 1])]
    if jump:
        i = int(jump[0]) + 1
        raise CaseError(f"t = {t[i]:g} repeats with other values than the row before (a jump in the motion)",
                        file=str(path), line=lines_of[i])
    keep = np.ones(len(t), bool)
    keep[rep + 1] = False
    return t[keep], d[keep]


def find_data_file(name: str, base_dirs) -> Path:
    """The first of base_dir / name that exists (the first candidate when none does, for the message); an absolute
    name is itself."""
    cands = [Path(d) / name for d in base_dirs]
    return next((p for p in cands if p.is_file()), cands[0])


def _parse_segment(e, ctx: Ctx, base_dirs) -> Segment:
    kind = MOTION_ALIASES.get(e.tag, e.tag)
    sid = ctx.int_attr(e, "id", required=True)
    duration = ctx.float_attr(e, "duration")
    nxt = ctx.int_attr(e, "next")
    if duration is not None and duration < 0:
        raise ctx.error(e, "duration must not be negative")
    if nxt is not None and duration is None and kind != "mvnull":
        raise ctx.error(e, f"next=\"{nxt}\" needs a duration")
    kw = {}

    def vec(tag, required=False):
        k = children(e, tag)
        if not k:
            if required:
                raise ctx.error(e, f"missing <{tag} x= y= z=> in <{e.tag}>")
            return np.zeros(3)
        return np.array(ctx.point(k[0]))

    def angles_factor():
        units = (e.get("anglesunits") or "degrees").strip().lower()
        if units not in ("degrees", "radians"):
            raise ctx.error(e, f"anglesunits=\"{units}\" must be degrees or radians")
        return math.pi / 180.0 if units == "degrees" else 1.0

    def scalar(tag, attr, required=False):
        k = children(e, tag)
        if not k:
            if required:
                raise ctx.error(e, f"missing <{tag} {attr}=...> in <{e.tag}>")
            return None
        return ctx.float_attr(k[0], attr, required=True)

    def series_file():
        """The <file name fields fieldtime> child of an mvfile/mvrotfile: (element, path, fields, time column)."""
        fl = children(e, "file")
        if not fl:
            raise ctx.error(e, f"missing <file name=...> in <{e.tag}>")
        fe = fl[0]
        name = fe.get("name")
        if not name:
            raise ctx.error(fe, "missing attribute 'name'")
        return fe, find_data_file(name, base_dirs), ctx.int_attr(fe, "fields"), ctx.int_attr(fe, "fieldtime", 0)

    if kind == "mvrect":
        kw["vel"] = vec("vel", required=True)
    elif kind == "mvrectace":
        kw["ace"] = vec("ace", required=True)
        kw["vel"] = vec("velini")
        kw["inherit_vel"] = not children(e, "velini")        # DualSPHysics: the previous segment's final velocity
    elif kind in ("mvrot", "mvrotace", "mvrotsinu", "mvrotfile"):
        f = angles_factor()
        kw["axis_p1"] = vec("axisp1", required=True)
        kw["axis_p2"] = vec("axisp2", required=True)
        if kind == "mvrot":
            kw["angvel"] = f * scalar("vel", "ang", required=True)
        elif kind == "mvrotace":
            kw["angace"] = f * scalar("ace", "ang", required=True)
            v0 = scalar("velini", "ang")
            kw["angvel"] = 0.0 if v0 is None else f * v0
            kw["inherit_vel"] = v0 is None
        elif kind == "mvrotsinu":
            kw["angfreq"] = scalar("freq", "v", required=True)
            kw["angampl"] = f * scalar("ampl", "v", required=True)
            ph = scalar("phase", "v")
            kw["angphase"] = 0.0 if ph is None else f * ph
            if kw["angfreq"] < 0:
                raise ctx.error(e, "freq must not be negative")
        else:
            fe, path, fields, col_t = series_file()
            t, a = read_motion_file(path, fields, col_t, {"x": ctx.int_attr(fe, "fieldang", 1)}, xml_file=ctx.file,
                                    elem=fe)
            a[:, 0] *= f
            kw["times"], kw["disp"] = t, a
    elif kind == "mvrectsinu":
        f = angles_factor()
        kw["freq"] = vec("freq", required=True)
        kw["ampl"] = vec("ampl", required=True)
        ph = vec("phase")
        kw["phase"] = np.deg2rad(ph) if f != 1.0 else ph
        if np.any(kw["freq"] < 0):
            raise ctx.error(e, "freq must not be negative")
    elif kind == "mvfile":
        fe, path, fields, col_t = series_file()
        cols = {a: ctx.int_attr(fe, f"field{a}") for a in "xyz" if fe.get(f"field{a}") is not None}
        if not cols:
            raise ctx.error(fe, "give at least one of fieldx, fieldy, fieldz (column numbers from 0)")
        kw["times"], kw["disp"] = read_motion_file(path, fields, col_t, cols, xml_file=ctx.file, elem=fe)
    try:
        return Segment(id=sid, kind=kind, duration=duration, next=nxt, **kw)
    except MotionError as exc:
        raise ctx.error(e, str(exc)) from None


def parse_motion(elem, ctx: Ctx | None = None, *, base_dir=None) -> MotionDef:
    """``<motion>`` (or <casedef> holding it; None -> empty) -> :class:`MotionDef`. mvfile paths are relative to
    base_dir (default: the case file's folder), which may also be a list of folders tried in order."""
    if elem is None:
        return MotionDef()
    ctx = ctx or Ctx()
    if elem.tag == "casedef":
        m = children(elem, "motion")
        if not m:
            return MotionDef()
        elem = m[0]
    if base_dir is None:
        base_dir = Path(ctx.file).parent if ctx.file else Path(".")
    base_dirs = [base_dir] if isinstance(base_dir, (str, Path)) else list(base_dir)
    out = MotionDef()
    seen = {}
    for obj in children(elem):
        if obj.tag == "objvirt":
            raise ctx.error(obj, "<objvirt> (hierarchical motion) is not supported yet", NotSupportedError)
        if obj.tag != "objreal":
            raise ctx.error(obj, f"unknown element <{obj.tag}> in <motion>; expected <objreal ref=...>")
        ref = ctx.int_attr(obj, "ref", required=True)
        if ref in seen:
            raise ctx.error(obj, f"objreal ref={ref} already defined at line {seen[ref]}")
        seen[ref] = obj.sourceline
        begins = children(obj, "begin")
        if not begins:
            raise ctx.error(obj, "missing <begin mov=... start=...> in <objreal>")
        if len(begins) > 1:
            raise ctx.error(begins[1], "only one <begin> per <objreal> is supported", NotSupportedError)
        b = begins[0]
        mov = ctx.int_attr(b, "mov", required=True)
        start = ctx.float_attr(b, "start", 0.0)
        finish = ctx.float_attr(b, "finish")
        if start < 0:
            raise ctx.error(b, "start must not be negative")
        if finish is not None and finish <= start:
            raise ctx.error(b, f"finish ({finish:g}) must be after start ({start:g})")
        segs, lines = [], {}
        for e in children(obj):
            if e.tag == "begin":
                continue
            if e.tag in MOTION_NOT_SUPPORTED:
                raise ctx.error(e, f"motion type <{e.tag}> is not supported yet (supported: "
                                 f"{', '.join(MOTION_TYPES)})", NotSupportedError)
            if e.tag not in MOTION_TYPES and e.tag not in MOTION_ALIASES:
                raise ctx.error(e, f"unknown motion type <{e.tag}>; expected one of {', '.join(MOTION_TYPES)}")
            seg = _parse_segment(e, ctx, base_dirs)
            if seg.id in lines:
                raise ctx.error(e, f"motion id {seg.id} already defined at line {lines[seg.id]}")
            lines[seg.id] = e.sourceline
            segs.append(seg)
        ids = {s.id for s in segs}
        if mov not in ids:
            raise ctx.error(b, f"begin mov=\"{mov}\" names no motion in this <objreal>")
        for e, s in zip([e for e in children(obj) if e.tag != "begin"], segs):
            if s.next is not None and s.next not in ids:
                raise ctx.error(e, f"next=\"{s.next}\" names no motion in this <objreal>")
        om = ObjMotion(ref=ref, begin_id=mov, start=start, finish=finish, segments=segs, file=ctx.file,
                       line=obj.sourceline)
        try:
            om.chain()                  # the chain's own checks (one kind of motion, one axis) at parse time
        except MotionError as exc:
            raise ctx.error(obj, str(exc), NotSupportedError if "not supported" in str(exc) else CaseError) from None
        out.objects.append(om)
    return out
