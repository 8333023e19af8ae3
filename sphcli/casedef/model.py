"""The case model: :func:`load_case_def` parses and validates a DualSPHysics ``*_Def.xml`` into a :class:`CaseDef`.

Structure (DualSPHysics's): ``<case><casedef>`` with ``<predefinition>``, ``<constantsdef>`` (see constantsdef.py),
``<mkconfig>``, ``<geometry>`` (``<definition>`` see geometry.py, ``<commands><mainlist>`` see commands.py),
``<motion>``, ``<normals>``; and ``<execution>`` with ``<special>`` and ``<parameters>`` (see parameters.py).

``<motion>`` (:class:`~sphcli.casedef.wavepaddles.MotionDef`), ``<execution><special><wavepaddles>``
(:class:`~sphcli.casedef.wavepaddles.WavePaddles`) and ``<execution><special><gauges>``
(:class:`~sphcli.casedef.gauges.GaugesSpec`) are parsed here, by the same functions that read them back from the
resolved case, so their mistakes name this file and line at ``sph gencase``. A boundary mk referenced by a
``<motion><objreal ref="mkbound">`` is a moving boundary (ids after the fixed ones, as in DualSPHysics).
``<normals>`` stays an lxml element (:mod:`sphcli.gencase.case_normals` reads it). ``<floatings>`` is read by
:mod:`sphcli.casedef.floatings`, ``<initials>`` by :mod:`sphcli.casedef.initials`. ``<properties>`` changes the
generated particles and is not supported yet: it raises NotSupportedError rather than being ignored.

Every element's attributes are checked first against :mod:`sphcli.casedef.attributes` (a misspelled attribute is an
error with "did you mean", one DualSPHysics reads and we do not is refused by name). Loading also runs the mainlist,
so every error (an unknown element, a fillbox seed outside any void region...) is
raised here, before gencase writes anything; so is a dp that would need more nodes than memory holds (estimated
per draw command before it allocates, :func:`sphcli.gencase.nodes.check_node_budget`). The checks that need the
particles (a paddle's mk, depth, excursion, AWAS gauge; the domain, the density range, gravity) and the physics
warnings run in :func:`sphcli.gencase.build.build` (:mod:`sphcli.gencase.checks`), still before anything is written.
``CaseDef.warnings`` holds the ``warning:`` lines found while loading (a y range thinner than dp but not zero, a box
clipped by pointmin/pointmax).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from sphcli.errors import CaseError, NotSupportedError
from sphcli.gencase.draw import DrawState, run_mainlist
from sphcli.casedef.attributes import check_attributes
from sphcli.casedef.constantsdef import ConstantsDef, gravity_abs, parse_constantsdef
from sphcli.casedef.expr import ExprError, evaluate
from sphcli.casedef.gauges import GaugesSpec, parse_gauges
from sphcli.casedef.geometry import Definition, Lattice, definition_warnings, parse_definition
from sphcli.casedef.mk import MkConfig
from sphcli.casedef.parameters import DomainSpec, parse_parameters
from sphcli.casedef.wavepaddles import MotionDef, WavePaddles, parse_motion, parse_wavepaddles
from sphcli.casedef.xmlutil import Ctx, children, nearest, parse_xml
from sphcli.casedef.special import check_special
from sphcli.casedef.accinputs import parse_accinputs
from sphcli.casedef.damping import parse_damping
from sphcli.casedef.floatings import parse_floatings
from sphcli.casedef.initials import parse_initials

CASEDEF_CHILDREN = {"predefinition", "constantsdef", "mkconfig", "geometry", "motion", "normals", "initials",
                    "floatings", "properties"}
CASEDEF_NOT_SUPPORTED = {"properties"}
MAX_MK = 65535          # mk numbers are stored as int32 with room to spare; DualSPHysics's are 16-bit
EXECUTION_CHILDREN = {"special", "parameters", "particles", "constants", "motion", "vtkout", "domain"}


@dataclass
class CaseDef:
    path: Path
    name: str
    tree: etree._ElementTree
    names: dict                       # <predefinition><newvarcte> constants
    constantsdef: ConstantsDef
    mkconfig: MkConfig
    definition: Definition
    lattice: Lattice
    parameters: dict                  # key -> typed value, defaults applied
    domain_spec: DomainSpec
    node_keys: np.ndarray             # drawn lattice nodes (sorted keys) ...
    node_mk: np.ndarray               # ... and their mk (void nodes removed)
    lattice2: Lattice | None = None   # lattice bound="2": the bcc boundary sublattice (its keys offset, see below)
    motion: MotionDef = field(default_factory=MotionDef)
    wavepaddles: WavePaddles = field(default_factory=WavePaddles)
    gauges: GaugesSpec | None = None
    damping: tuple = ()               # solver.features.damping.DampingZone per <dampingzone>
    accinputs: tuple = ()             # sphcli.casedef.accinputs.AccInputSpec per <accinput>
    floatings: tuple = ()             # sphcli.casedef.floatings.FloatingSpec per <floating>
    initials: tuple = ()              # sphcli.casedef.initials.InitialOp per <initials> child, in order
    draw_shapes: list = field(default_factory=list)   # DrawState.shapes: per paint (line, tag, mk, keys, shape)
    warnings: list = field(default_factory=list)      # 'warning: ...' lines (definition, clipped boxes)

    @property
    def root(self):
        return self.tree.getroot()

    @property
    def ctx(self) -> Ctx:
        return Ctx(self.path, self.names)

    def _find(self, path: str):
        found = [e for e in self.root.iterfind(path)]
        return found[0] if found else None

    @property
    def normals(self):
        return self._find("casedef/normals")

    @property
    def moving_mkbounds(self) -> set:
        """mkbounds with an ``<objreal ref>``: the moving boundaries."""
        return {o.ref for o in self.motion.objects}

    @property
    def data2d(self) -> bool:
        return self.definition.data2d

    def node_positions(self, keys) -> np.ndarray:
        """Coordinates of node keys; with a bcc boundary (``lattice2``), keys from ``prod(lattice.shape)`` on are
        the second sublattice's (key - that offset)."""
        keys = np.asarray(keys, np.int64)
        if self.lattice2 is None:
            return self.lattice.positions(keys)
        off = int(np.prod(self.lattice.shape))
        second = keys >= off
        pos = np.empty((len(keys), 3))
        pos[~second] = self.lattice.positions(keys[~second])
        pos[second] = self.lattice2.positions(keys[second] - off)
        return pos


def case_name(path: Path) -> str:
    stem = path.name[:-4] if path.name.lower().endswith(".xml") else path.stem
    return stem[:-4] if stem.endswith("_Def") else stem


def _predefinition(casedef, ctx: Ctx) -> None:
    pre = ctx.child(casedef, "predefinition")
    if pre is None:
        return
    ctx.check_children(pre, {"newvarcte"})
    for v in children(pre):
        name = v.get("name")
        if not name or not name.isidentifier():
            raise ctx.error(v, f"newvarcte name {name!r} is not a valid name")
        text = v.get("value")
        if text is None:
            raise ctx.error(v, f"newvarcte {name}: missing attribute 'value'")
        t = text.strip()
        try:
            ctx.names[name] = evaluate(t[1:] if t.startswith("#") else t, ctx.names)
        except ExprError as exc:
            raise ctx.error(v, f"newvarcte {name}: {exc}") from None


def _mkconfig(casedef, ctx: Ctx) -> MkConfig:
    e = ctx.child(casedef, "mkconfig")
    if e is None:
        return MkConfig()
    for c in children(e):       # GenCase's <mkorientfluid>/<mkorientbound>: never skipped silently
        if c.tag in ("mkorientfluid", "mkorientbound"):
            # orient="Xyz" is the identity orientation (the mk's axes are the case's), which is what sphcli
            # generates: accepted (DualSPHysics's 09_WavesPiston writes it); any other orientation is refused
            unknown = sorted(set(c.attrib) - {"mk", "orient", "comment", "units_comment", "cmt"})
            if unknown:
                raise ctx.error(c, f"unknown attribute {unknown[0]!r} of <{c.tag}> (it takes mk and orient)")
            if c.get("orient", "Xyz").strip() != "Xyz":
                raise ctx.error(c, f"<{c.tag} orient=\"{c.get('orient')}\"> (GenCase's particle orientation per mk) "
                                   "is not supported yet: only orient=\"Xyz\" (the case's own axes)",
                                NotSupportedError)
            continue
        raise ctx.error(c, f"unknown element <{c.tag}> in <mkconfig>"
                           f"{nearest(c.tag, ('mkorientfluid', 'mkorientbound'))}")
    mc = MkConfig(ctx.int_attr(e, "boundcount", 240), ctx.int_attr(e, "fluidcount", 9))
    if mc.boundcount < 1 or mc.fluidcount < 1:
        raise ctx.error(e, "boundcount and fluidcount must be at least 1")
    if mc.boundcount + mc.fluidcount > MAX_MK:
        raise ctx.error(e, f"boundcount + fluidcount = {mc.boundcount + mc.fluidcount} is more than {MAX_MK} mk "
                           f"numbers (DualSPHysics's default is 240 + 9)")
    return mc


def _check_mk_refs(motion: MotionDef, wavepaddles: WavePaddles, mkconfig: MkConfig, ctx: Ctx) -> None:
    """An ``<objreal ref>`` or paddle ``mkbound`` must be an mkbound number (0 .. boundcount - 1); whether it has
    particles is checked against them at gencase (:func:`sphcli.run.motion.check_motion`)."""
    top = mkconfig.boundcount - 1
    for o in motion.objects:
        if not 0 <= o.ref <= top:
            raise CaseError(f"<objreal ref=\"{o.ref}\"> is not an mkbound number (0 .. {top}, <mkconfig "
                            f"boundcount={mkconfig.boundcount}>)", file=ctx.file, line=o.line, element="objreal")
    for p in wavepaddles.pistons:
        if not 0 <= p.mkbound <= top:
            raise CaseError(f"wave paddle mkbound {p.mkbound} is not an mkbound number (0 .. {top}, <mkconfig "
                            f"boundcount={mkconfig.boundcount}>)", file=ctx.file, line=p.line, element="piston")


def _bcc_boundary(definition, lattice, mainlist, ctx: Ctx, mkconfig, keys, mks, parameters):
    """GenCase's ``<lattice bound="2">`` (body-centred cubic boundaries): the mainlist's boundary drawing again on
    the cubic lattice shifted by dp/2 along x, y and z (the cube centres, :meth:`Lattice.bcc_partner`: same index
    bounds, snapping relative to the first lattice); fluid is drawn on the first lattice only. Measured against
    GenCase's counts for DualSPHysics's CaseFloating (every mk equal: a 2 m solid box at dp 0.1 has 2 x 21^3
    particles). Returns (the second lattice, keys and mks of both: the second's keys offset by the first's node
    count, so the keys stay sorted)."""
    if definition.data2d:
        raise ctx.error(mainlist, "lattice bound=2 (body-centred cubic) is for 3D cases; this one is 2D")
    if int(parameters.get("Boundary") or 1) == 2:
        raise NotSupportedError("mDBC (Boundary 2) with lattice bound=2 is not supported yet (its normals are "
                                "computed on the cubic lattice)", file=ctx.file, element="parameter")
    lattice2 = lattice.bcc_partner()
    state2 = DrawState(ctx, lattice2, mkconfig, bound_only=True)
    run_mainlist(mainlist, state2)
    k2, m2 = state2.canvas.resolve()
    bound = (m2 != 0) & ~mkconfig.is_fluid(m2)
    off = int(np.prod(lattice.shape))
    return lattice2, np.concatenate([keys, k2[bound] + off]), np.concatenate([mks, m2[bound]])


def load_case_def(path, *, require_parameters: bool = True) -> CaseDef:
    """Parse, validate and draw a case definition; raises CaseError (file, line, element) on any mistake."""
    path = Path(path)
    tree = parse_xml(path)
    root = tree.getroot()
    ctx = Ctx(path)
    if root.tag != "case":
        raise ctx.error(root, f"the root element must be <case>, got <{root.tag}>")
    check_attributes(root, ctx)
    ctx.check_children(root, {"casedef", "execution"})
    casedef = ctx.child(root, "casedef", required=True)
    execution = ctx.child(root, "execution")
    ctx.check_children(casedef, CASEDEF_CHILDREN)
    for c in children(casedef):
        if c.tag in CASEDEF_NOT_SUPPORTED and len(children(c)):
            raise ctx.error(c, f"{c.tag} is not supported yet", NotSupportedError)
    if execution is not None:
        ctx.check_children(execution, EXECUTION_CHILDREN)

    _predefinition(casedef, ctx)
    constants = parse_constantsdef(ctx.child(casedef, "constantsdef"), ctx)
    mkconfig = _mkconfig(casedef, ctx)
    geometry = ctx.child(casedef, "geometry", required=True)
    ctx.check_children(geometry, {"definition", "commands"})
    definition = parse_definition(geometry, ctx)
    ctx.names.setdefault("Dp", definition.dp)      # GenCase's built-in variable, for #expressions after <definition>
    params_elem = ctx.child(execution, "parameters") if execution is not None else None
    if params_elem is None and require_parameters:
        raise ctx.error(execution if execution is not None else root,
                        "missing <execution><parameters> (TimeMax, TimeOut and Visco are required)")
    parameters, domain = parse_parameters(params_elem, ctx, require=require_parameters)
    motion = parse_motion(ctx.child(casedef, "motion"), ctx, base_dir=path.parent)
    special = ctx.child(execution, "special") if execution is not None else None
    check_special(special, ctx)
    wavepaddles = parse_wavepaddles(special, ctx, gravity=gravity_abs(constants.gravity))
    gauges = parse_gauges(special, ctx)
    damping = parse_damping(special, ctx)
    accinputs = parse_accinputs(special, ctx, [path.parent])

    floatings = parse_floatings(casedef, ctx)
    initials = parse_initials(casedef, ctx)
    _check_mk_refs(motion, wavepaddles, mkconfig, ctx)
    for fl in floatings:
        if not 0 <= fl.mkbound < mkconfig.boundcount:
            raise CaseError(f"<floating mkbound=\"{fl.mkbound}\"> is not an mkbound number (0 .. "
                            f"{mkconfig.boundcount - 1})", file=ctx.file, line=fl.line, element="floating")
        if fl.mkbound in {o.ref for o in motion.objects}:
            raise CaseError(f"mkbound {fl.mkbound} is floating and also has a <motion> (<objreal ref>): a body is "
                            f"one or the other", file=ctx.file, line=fl.line, element="floating")
        if fl.mkbound in {p.mkbound for p in wavepaddles.pistons}:
            raise CaseError(f"mkbound {fl.mkbound} is floating and also a wave paddle", file=ctx.file,
                            line=fl.line, element="floating")
    lattice = Lattice(definition)
    commands = ctx.child(geometry, "commands", required=True)
    ctx.check_children(commands, {"mainlist", "list"})
    mainlist = ctx.child(commands, "mainlist", required=True)
    state = DrawState(ctx, lattice, mkconfig)
    run_mainlist(mainlist, state)
    keys, mks = state.canvas.resolve()
    keep = mks != 0
    lattice2 = None
    if constants.lattice_bound == 2:
        lattice2, keys, mks = _bcc_boundary(definition, lattice, mainlist, ctx, mkconfig, keys[keep], mks[keep],
                                            parameters)
        keep = np.ones(len(keys), dtype=bool)
    for a in accinputs:          # a group must have particles: an accinput on nothing is a mistake, not a no-op
        for m in a.mkfluids:
            if not np.any(mks[keep] == mkconfig.fluid_mk(m)):
                raise CaseError(f"<accinput mkfluid>: the mainlist draws no fluid with mkfluid {m}", file=ctx.file,
                                line=a.line, element="accinput")
    return CaseDef(path=path, name=case_name(path), tree=tree, names=dict(ctx.names), constantsdef=constants,
                   mkconfig=mkconfig, definition=definition, lattice=lattice, parameters=parameters,
                   domain_spec=domain, node_keys=keys[keep], node_mk=mks[keep], lattice2=lattice2, motion=motion,
                   wavepaddles=wavepaddles, gauges=gauges, damping=damping, accinputs=accinputs,
                   floatings=floatings, initials=initials, draw_shapes=state.shapes,
                   warnings=definition_warnings(definition, ctx) + state.warnings)
