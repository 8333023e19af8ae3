"""What ``sph gencase`` wrote, read back for the solver: :func:`load_resolved_case` -> :class:`ResolvedCase`.

Every section the run needs is typed here, parsed by the same functions as the ``*_Def.xml`` (so a resolved case
edited by hand is checked as the original was, its errors naming ``OUT/Case.xml``): ``constants``
(:class:`~sphcli.casedef.constantsdef.CaseConstants`, the one source of the constants: the run does not read them
from the particle file), ``parameters`` (key -> typed value, defaults applied), ``domain`` ((posmin xyz), (posmax
xyz)), ``counts`` and ``mkblocks`` (as :mod:`sphcli.io.partio`), ``mkconfig`` (the mk mapping,
:class:`~sphcli.casedef.mk.MkConfig`), ``motion`` (:class:`~sphcli.casedef.wavepaddles.MotionDef`),
``wavepaddles`` (:class:`~sphcli.casedef.wavepaddles.WavePaddles`), ``gauges``
(:class:`~sphcli.casedef.gauges.GaugesSpec` or None), ``damping`` (the zones, :mod:`sphcli.casedef.damping`) and
``floatings`` (the bodies with their mass, centre and inertia, :mod:`sphcli.casedef.floatings`).
gencase builds the same object in memory before it writes anything, to check the case against its particles (:func:`sphcli.run.motion.check_motion`).

It also reads a processed case XML written by DualSPHysics's GenCase (``cs0`` then follows from B, gamma and rhop0,
and the domain from the particles when ``<execution><domain>`` is absent). ``<motion>`` files (mvfile) are looked
for beside the resolved case, then in the working folder.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from sphcli.errors import UserError
from sphcli.io.partio import TYPE_FIXED, TYPE_FLOATING, TYPE_FLUID, TYPE_MOVING, MkBlock
from sphcli.casedef.constantsdef import CaseConstants
from sphcli.casedef.gauges import GaugesSpec, parse_gauges
from sphcli.casedef.mk import MkConfig, refmotion_order
from sphcli.casedef.parameters import parse_parameters
from sphcli.casedef.special import check_special
from sphcli.casedef.accinputs import parse_accinputs
from sphcli.casedef.damping import parse_damping
from sphcli.casedef.floatings import read_resolved_floatings
from sphcli.casedef.wavepaddles import MotionDef, WavePaddles, parse_motion, parse_wavepaddles
from sphcli.casedef.xmlutil import Ctx, children, parse_xml

_BLOCK_TYPES = {"fixed": TYPE_FIXED, "moving": TYPE_MOVING, "floating": TYPE_FLOATING, "fluid": TYPE_FLUID}


@dataclass
class ResolvedCase:
    name: str
    xml_path: Path
    particles_path: Path
    constants: CaseConstants
    parameters: dict
    domain: tuple
    counts: dict
    mkblocks: list
    mkconfig: MkConfig = field(default_factory=MkConfig)
    motion: MotionDef = field(default_factory=MotionDef)
    wavepaddles: WavePaddles = field(default_factory=WavePaddles)
    gauges: GaugesSpec | None = None
    damping: tuple = ()               # solver.features.damping.DampingZone per <dampingzone>
    accinputs: tuple = ()             # sphcli.casedef.accinputs.AccInputSpec per <accinput>
    floatings: tuple = ()             # sphcli.casedef.floatings.ResolvedFloating per floating body

    def bound_blocks(self) -> dict:
        """Boundary mk blocks by mkbound."""
        return self.mkconfig.bound_blocks(self.mkblocks)

    def moving_order(self) -> list[int]:
        """The mkbounds of the ``<motion>`` objects in refmotion (object index) order."""
        return refmotion_order(o.ref for o in self.motion.objects)


def _is_gencase_output(xml: Path) -> bool:
    try:
        head = xml.read_bytes()
    except OSError:
        return False
    return b"<particles" in head and b"<constants" in head


def _find_xml(path: Path) -> Path:
    if path.is_dir():
        found = [p for p in sorted(path.glob("*.xml"))
                 if not p.name.endswith("_Def.xml") and _is_gencase_output(p) and p.with_suffix(".h5").exists()]
        if not found:
            raise UserError(f"{path} holds no gencase output: run `sph gencase CASE_Def.xml {path}` first")
        if len(found) > 1:
            raise UserError(f"{path} holds several cases ({', '.join(p.name for p in found)}): give the case XML")
        return found[0]
    if not path.exists():
        raise UserError(f"{path} does not exist: run `sph gencase CASE_Def.xml OUTDIR` first")
    return path


def load_resolved_case(outdir_or_xml) -> ResolvedCase:
    xml_path = _find_xml(Path(outdir_or_xml))
    root = parse_xml(xml_path).getroot()
    ctx = Ctx(xml_path)
    ex = root.find("execution")
    parts = ex.find("particles") if ex is not None else None
    ct = ex.find("constants") if ex is not None else None
    if parts is None or ct is None:
        raise UserError(f"{xml_path} is not a gencase output (no <execution><particles>/<constants>): "
                        f"run `sph gencase` first")
    h5 = xml_path.with_suffix(".h5")
    if not h5.exists():
        raise UserError(f"{h5} is missing: run `sph gencase` again")

    def val(tag, default=None):
        e = ct.find(tag)
        return ctx.float_attr(e, "value") if e is not None else default

    c = {k: val(k) for k in ("dp", "h", "b", "rhop0", "gamma", "cflnumber", "massbound", "massfluid")}
    missing = [k for k, v in c.items() if v is None]
    if missing:
        raise ctx.error(ct, f"missing constants: {', '.join(missing)}")
    g = ct.find("gravity")
    c["gravity"] = ctx.point(g) if g is not None else (0.0, 0.0, -9.81)
    d2 = ct.find("data2d")
    c["data2d"] = ctx.bool_attr(d2, "value", False) if d2 is not None else False
    c["data2dposy"] = val("data2dposy", 0.0)
    c["cs0"] = val("speedsound", math.sqrt(c["b"] * c["gamma"] / c["rhop0"]))
    dim = 2 if c["data2d"] else 3
    c["coefh"] = val("coefh", c["h"] / (math.sqrt(dim) * c["dp"]))
    gabs = math.sqrt(sum(x * x for x in c["gravity"]))
    coefsound = val("coefsound", 20.0)
    c["hswl"] = val("hswl", (c["cs0"] / coefsound) ** 2 / gabs if gabs else None)
    constants = CaseConstants(**c)

    params, dspec = parse_parameters(ex.find("parameters"), ctx, require=True)

    mkblocks = []
    for b in children(parts):
        if b.tag in _BLOCK_TYPES:
            mkblocks.append(MkBlock(ctx.int_attr(b, "mk"), _BLOCK_TYPES[b.tag], ctx.int_attr(b, "begin"),
                                    ctx.int_attr(b, "count")))
    mkblocks.sort(key=lambda b: b.begin)
    counts = {"casenp": sum(b.count for b in mkblocks)}
    for key, t in (("casenfixed", TYPE_FIXED), ("casenmoving", TYPE_MOVING), ("casenfloat", TYPE_FLOATING),
                   ("casenfluid", TYPE_FLUID)):
        counts[key] = sum(b.count for b in mkblocks if b.type == t)

    dom = ex.find("domain")
    if dom is not None and dom.find("posmin") is not None and dom.find("posmax") is not None:
        domain = (ctx.point(dom.find("posmin")), ctx.point(dom.find("posmax")))
    else:
        from sphcli.io.partio import read_particles
        pos = read_particles(h5).pos
        domain = dspec.resolve(tuple(map(float, pos.min(0))), tuple(map(float, pos.max(0))))

    casedef = ctx.child(root, "casedef")
    special = ctx.child(ex, "special")
    check_special(special, ctx)
    name = xml_path.name[:-4]
    return ResolvedCase(name=name, xml_path=xml_path, particles_path=h5, constants=constants, parameters=params,
                        domain=domain, counts=counts, mkblocks=mkblocks, mkconfig=_mkconfig(root, parts, ctx),
                        motion=parse_motion(casedef, ctx, base_dir=[xml_path.parent, Path.cwd()]),
                        wavepaddles=parse_wavepaddles(ex, ctx, gravity=constants.gravity_abs),
                        gauges=parse_gauges(special, ctx), damping=parse_damping(special, ctx),
                        accinputs=parse_accinputs(special, ctx, [xml_path.parent, Path.cwd()]),
                        floatings=read_resolved_floatings(parts, ctx))


def _mkconfig(root, parts, ctx: Ctx) -> MkConfig:
    """The mk mapping: fluidcount from ``<particles mkboundfirst>`` (GenCase writes fluidcount + 1), else from the
    copied ``<casedef><mkconfig>``, else DualSPHysics's default."""
    e = root.find("casedef/mkconfig")
    base = MkConfig() if e is None else MkConfig(ctx.int_attr(e, "boundcount", 240), ctx.int_attr(e, "fluidcount", 9))
    first = ctx.int_attr(parts, "mkboundfirst")
    return base if first is None else MkConfig(base.boundcount, first - 1)
