"""gencase: a :class:`~sphcli.casedef.CaseDef` -> the particles and the processed case, as DualSPHysics's GenCase.

Writes, in ``outdir`` (everything is built in memory first; each file is written atomically, the case XML last, so
an interrupted run never leaves a case that :func:`sphcli.casedef.load_resolved_case` would accept):

* ``<Name>.h5``: the particles (:mod:`sphcli.io.partio`): float64 positions, zero velocities, the initial density
  (``rhopgradient``), ids numbered fixed boundary first, then moving, floating, fluid; inside a type by mk, inside an
  mk in lattice order (x slowest, z fastest), which is GenCase's numbering;
* ``<Name>_All.vtk``, ``<Name>_Bound.vtk``, ``<Name>_Fluid.vtk``: the same particles for ParaView;
* ``<Name>_<file>_Actual.vtk`` for each mainlist ``<shapeout file>``: the drawn shapes (:mod:`.shapeout`);
* ``<Name>.xml``: the case with ``#expr`` values evaluated, plus ``<execution><particles>`` (mk blocks) and
  ``<constants>`` as GenCase writes them, plus sphcli's extras: ``<constants>`` also holds ``speedsound``, ``hswl``,
  ``coefh`` and ``speedsystem``, and ``<execution><domain><posmin/><posmax/></domain>`` holds the resolved
  ``<simulationdomain>``.

Initial density (``rhopgradient``): 1 rhop0 everywhere; 2 hydrostatic per water column (depth below the highest
fluid particle of the same x, y lattice column); 3 hydrostatic below the highest fluid particle of the case.
Hydrostatic: rho = rhop0 (1 + rhop0 |g| depth / B)^(1/gamma). Boundary particles start at rhop0.
"""
from __future__ import annotations

import datetime as _dt
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from sphcli.casedef.constantsdef import CaseConstants, hydrostatic_density
from sphcli.casedef.floatings import resolve_floatings, write_floating_children
from sphcli.casedef.initials import apply_initials
from sphcli.casedef.mk import refmotion_order
from sphcli.casedef.model import CaseDef
from sphcli.casedef.resolved import ResolvedCase
from sphcli.errors import CaseError, UserError
from sphcli.gencase import checks
from sphcli.io.atomic import atomic_path
from sphcli.io.partio import (TYPE_FIXED, TYPE_FLOATING, TYPE_FLUID, TYPE_MOVING, TYPE_NAMES, MkBlock, PartData, list_parts,
                              write_particles)
from sphcli.io.vtk import particles_vtk_bytes

GENERATED = ("particles", "constants", "domain")      # execution children gencase (re)writes


@dataclass
class GenResult:
    name: str
    outdir: Path
    xml_path: Path
    particles_path: Path
    vtk_paths: list
    data: PartData
    constants: dict                 # see CaseDef.constantsdef.compute (dp, h, b, cs0, hswl, coefh, ...)
    counts: dict
    mkblocks: list                  # partio.MkBlock
    domain: tuple                   # ((xmin, ymin, zmin), (xmax, ymax, zmax))
    particle_min: tuple = ()
    particle_max: tuple = ()
    files: list = field(default_factory=list)
    normals: dict = field(default_factory=dict)     # mDBC only: {normal source: boundary particle count}
    case: ResolvedCase | None = None                # what sph run will load from xml_path (typed sections of the Def)
    warnings: list = field(default_factory=list)    # from the checks against the particles


@dataclass
class Built:
    """Everything gencase writes, in memory (:func:`build`)."""
    data: PartData
    constants: dict                 # ConstantsDef.compute
    mkblocks: list
    domain: tuple
    xml: bytes
    extent: tuple                   # (particle min xyz, particle max xyz)
    mk: np.ndarray                  # mk per particle (id order)
    case: ResolvedCase
    warnings: list


def _fmt(v) -> str:
    return repr(float(v))


def _initial_density(pos, lattice, keys, fluid, c) -> np.ndarray:
    rhop = np.full(len(pos), c["rhop0"], dtype=np.float64)
    if c["rhopgradient"] == 1 or not fluid.any():
        return rhop
    g = float(np.sqrt(np.sum(np.square(c["gravity"]))))
    z = pos[fluid, 2]
    if c["rhopgradient"] == 3:
        top = np.full(len(z), z.max())
    else:
        i, j, _ = lattice.unkey(keys[fluid])
        col = (i - lattice.lo[0]) * int(lattice.shape[1]) + (j - lattice.lo[1])
        ucol, inv = np.unique(col, return_inverse=True)
        ztop = np.full(len(ucol), -np.inf)
        np.maximum.at(ztop, inv, z)
        top = ztop[inv]
    rhop[fluid] = hydrostatic_density(top - z, c["rhop0"], g, c["b"], c["gamma"])
    if c.get("rhopgradient_bound"):
        # sphcli extension (<rhopgradient value="2" bound="true"/>): a boundary particle within the kernel support
        # (2h) of the fluid starts at the hydrostatic density of its nearest fluid particle's water column, so a
        # DBC wall holds still water from the first step instead of letting it fall in and ring acoustically.
        # GenCase starts every boundary particle at rhop0 (the default here too).
        from scipy.spatial import cKDTree
        bound = ~fluid
        dist, near = cKDTree(pos[fluid]).query(pos[bound], distance_upper_bound=2.0 * c["h"])
        wet = np.isfinite(dist)
        depth = np.clip(top[near[wet]] - pos[bound][wet, 2], 0.0, None)
        rb = rhop[bound]
        rb[wet] = hydrostatic_density(depth, c["rhop0"], g, c["b"], c["gamma"])
        rhop[bound] = rb
    return rhop


def _resolve_expressions(root, case: CaseDef) -> None:
    """Replace every '#expr' attribute value by its number, as GenCase's output does."""
    ctx = case.ctx
    for el in root.iter():
        if not isinstance(el.tag, str):
            continue
        for a, v in el.attrib.items():
            if v.strip().startswith("#"):
                el.set(a, _fmt(ctx.number(el, a, v)))


def _sub(parent, tag, **attrs):
    e = etree.SubElement(parent, tag)
    for k, v in attrs.items():
        e.set(k, v)
    return e


def _case_xml(case: CaseDef, c: dict, mkblocks, counts, domain, moving_order, floatings=()) -> bytes:
    root = etree.fromstring(etree.tostring(case.root))      # a deep copy, line numbers irrelevant now
    _resolve_expressions(root, case)
    root.set("app", "sphcli gencase")
    root.set("date", _dt.datetime.now().strftime("%d-%m-%Y %H:%M:%S"))
    ex = root.find("execution")
    if ex is None:
        ex = _sub(root, "execution")
    for tag in GENERATED:
        for old in ex.findall(tag):
            ex.remove(old)
    mkc = case.mkconfig
    nb = counts["casenp"] - counts["casenfluid"]
    parts = _sub(ex, "particles", np=str(counts["casenp"]), nb=str(nb), nbf=str(counts["casenfixed"]),
                 mkboundfirst=str(mkc.mkboundfirst), mkfluidfirst=str(mkc.fluid_mk(0)))
    for b in mkblocks:
        kind, n = mkc.setmk(b.mk)
        attrs = {kind: str(n), "mk": str(b.mk), "begin": str(b.begin), "count": str(b.count)}
        if b.type == TYPE_MOVING:
            attrs["refmotion"] = str(moving_order.index(n))
        e = _sub(parts, TYPE_NAMES[b.type], **attrs)
        if b.type == TYPE_FLOATING:
            write_floating_children(e, next(f for f in floatings if f.begin == b.begin), _sub, _fmt)
    ct = _sub(ex, "constants")
    _sub(ct, "data2d", value="true" if c["data2d"] else "false")
    _sub(ct, "data2dposy", value=_fmt(case.definition.data2dposy))
    gx, gy, gz = c["gravity"]
    _sub(ct, "gravity", x=_fmt(gx), y=_fmt(gy), z=_fmt(gz))
    for k in ("cflnumber", "gamma", "rhop0", "dp", "h", "b", "massbound", "massfluid"):
        _sub(ct, k, value=_fmt(c[k]))
    # sphcli extras (DualSPHysics's solver ignores unknown constants): what the solver and post tools also need.
    for k in ("speedsound", "speedsystem", "hswl", "coefh", "coefsound", "rhopgradient"):
        _sub(ct, k, value=_fmt(c["cs0" if k == "speedsound" else k]))
    dom = _sub(ex, "domain")
    for tag, p in zip(("posmin", "posmax"), domain):
        _sub(dom, tag, x=_fmt(p[0]), y=_fmt(p[1]), z=_fmt(p[2]))
    etree.indent(root, space="    ")
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def build(case: CaseDef, outdir=None) -> Built:
    """Everything gencase writes, in memory, checked: the moving boundaries and wave paddles against the particles
    (:func:`sphcli.run.motion.check_motion`, the run's own checks) before anything is written."""
    keys, mk = case.node_keys, case.node_mk
    if len(keys) == 0:
        shape = [int(n) for n in case.lattice.shape]
        why = "" if all(shape) else (f": the lattice of <definition> holds no node ({shape[0]} x {shape[1]} x "
                                     f"{shape[2]} nodes; GenCase's last node lies at least one dp below pointmax)")
        raise CaseError("the mainlist drew no particles" + why, file=str(case.path))
    mkc = case.mkconfig
    moving_order = refmotion_order(case.moving_mkbounds)
    fluid_mk = mkc.is_fluid(mk)
    ptype = np.where(fluid_mk, TYPE_FLUID, TYPE_FIXED).astype(np.int32)
    if moving_order:
        moving_mk = np.array([mkc.bound_mk(m) for m in moving_order], dtype=np.int32)
        ptype[(~fluid_mk) & np.isin(mk, moving_mk)] = TYPE_MOVING
    if case.floatings:           # floating bodies: after the moving boundaries, before the fluid (DualSPHysics's order)
        float_mk = np.array([mkc.bound_mk(f.mkbound) for f in case.floatings], dtype=np.int32)
        ptype[(~fluid_mk) & np.isin(mk, float_mk)] = TYPE_FLOATING
    order = np.lexsort((keys, mk, ptype))
    keys, mk, ptype = keys[order], mk[order], ptype[order]
    lat = case.lattice
    pos = case.node_positions(keys)
    fluid = ptype == TYPE_FLUID
    hswl_auto = float(pos[fluid, 2].max() - pos[fluid, 2].min()) if fluid.any() else None
    checks.check_gravity(case)
    c = checks.compute_constants(case, hswl_auto)
    if not c["b"] > 0:
        why = ("<hswl> is 0 and no <speedsound> is given" if "hswl" in case.constantsdef.given else
               "no fluid particles and no <hswl>/<speedsound> given" if not fluid.any() else
               "the fluid is one particle high (hswl = 0) and no <speedsound> is given")
        raise CaseError(f"the speed of sound is 0 ({why}), so the equation of state constant B would be 0",
                        file=str(case.path), line=case.constantsdef.lines.get("hswl"),
                        element="hswl" if "hswl" in case.constantsdef.lines else None)
    rhop = _initial_density(pos, lat, keys, fluid, c)
    checks.check_density_range(case, rhop, fluid)

    # mk blocks: consecutive runs of (type, mk)
    change = np.flatnonzero(np.diff(mk) != 0) + 1 if len(mk) > 1 else np.empty(0, np.int64)
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(mk)]])
    mkblocks = [MkBlock(int(mk[s]), int(ptype[s]), int(s), int(e - s)) for s, e in zip(starts, ends)]
    counts = {"casenp": len(mk), "casenfixed": int(np.sum(ptype == TYPE_FIXED)),
              "casenmoving": int(np.sum(ptype == TYPE_MOVING)),
              "casenfloat": int(np.sum(ptype == TYPE_FLOATING)), "casenfluid": int(fluid.sum())}
    vel = np.zeros((len(mk), 3), np.float64)
    if case.initials:            # GenCase's order: initial conditions, then the floating bodies' centre and inertia
        apply_initials(case.initials, mk, pos, vel, mkc, 2 if c["data2d"] else 3, file=str(case.path))
    pmin, pmax = tuple(map(float, pos.min(0))), tuple(map(float, pos.max(0)))
    domain = case.domain_spec.resolve(pmin, pmax)
    checks.check_domain(case, pos, ptype, domain)
    constants = CaseConstants.from_computed(c, case.definition.data2dposy)
    floatings = resolve_floatings(case.floatings, mkblocks, mkc, pos, c["dp"], 2 if c["data2d"] else 3, c["rhop0"],
                                  file=str(case.path))
    data = PartData(idp=np.arange(len(mk), dtype=np.uint32), pos=pos, vel=vel.astype(np.float32),
                    rhop=rhop.astype(np.float32), constants=constants.part_attributes(), counts=counts,
                    mkblocks=mkblocks)
    # the case as sph run will load it, with the Def's typed sections (errors name the *_Def.xml and its line)
    outdir = Path(outdir) if outdir is not None else case.path.parent
    resolved = ResolvedCase(name=case.name, xml_path=outdir / f"{case.name}.xml",
                            particles_path=outdir / f"{case.name}.h5", constants=constants,
                            parameters=case.parameters, domain=domain, counts=counts, mkblocks=mkblocks,
                            mkconfig=mkc, motion=case.motion, wavepaddles=case.wavepaddles, gauges=case.gauges,
                            floatings=floatings)
    warnings = list(getattr(case, "warnings", [])) + checks.physics_warnings(case, c) \
        + checks.gauge_warnings(case, domain)
    from sphcli.run.motion import check_motion
    check_motion(resolved, data, log=warnings.append)
    # mDBC (Boundary = 2) only: per-particle normal and interface distance (zeros for the fluid); DBC stores none
    from sphcli.gencase import case_normals as gencase_normals
    if gencase_normals.wants_mdbc(case):
        normal, bdist, how = gencase_normals.compute(case, pos, keys, ~fluid, c)
        data.extra = {"normal": normal, "bdist": bdist}
        data.extra_how = how
    xml = _case_xml(case, c, mkblocks, counts, domain, moving_order, floatings)
    return Built(data, c, mkblocks, domain, xml, (pmin, pmax), mk, resolved, warnings)


def _vtk(data: PartData, mk, sel, title) -> bytes:
    return particles_vtk_bytes(data.pos[sel], {
        "idp": data.idp[sel].astype(np.uint32), "mk": mk[sel].astype(np.int32),
        "type": data.type[sel].astype(np.uint8), "rhop": data.rhop[sel].astype(np.float32),
        "vel": data.vel[sel].astype(np.float32)}, title)


def _publish_mode(paths) -> None:
    # atomic_path's temporary files are created 0600 (mkstemp); outputs should get the user's usual mode.
    mask = os.umask(0)
    os.umask(mask)
    for p in paths:
        try:
            os.chmod(p, 0o666 & ~mask)
        except OSError:
            pass


def _data_files(case_def: CaseDef) -> dict:
    """The time-series files the case reads at run time (``<motion>`` mvfile/mvrotfile ``<file name>``,
    ``<accinput><acctimesfile value>``), relative name -> the file beside the ``*_Def.xml``; gencase copies them
    into OUT, so that the resolved case finds them beside it wherever ``sph run`` starts (absolute names and files
    that do not exist are left to the run's own lookup and message)."""
    from sphcli.casedef.xmlutil import is_active
    root, base = case_def.root, case_def.path.parent
    names = [e.get("name") for e in root.iterfind("casedef/motion//file") if is_active(e)]
    names += [e.get("value") for e in root.iterfind("execution/special/accinputs//acctimesfile") if is_active(e)]
    out = {}
    for n in names:
        if n and not Path(n).is_absolute() and (base / n).is_file():
            out[n] = base / n
    return out


def gencase(case_def: CaseDef, outdir) -> GenResult:
    outdir = Path(outdir)
    if outdir.exists() and not outdir.is_dir():
        raise UserError(f"output folder {outdir} exists and is not a folder")
    built = build(case_def, outdir)
    old_parts = list_parts(outdir) if outdir.is_dir() else []
    if old_parts:
        built.warnings.append(f"warning: {outdir / 'data'} holds {len(old_parts)} part files of an earlier run: "
                              f"'sph run' checks that they belong to this case (--resume continues them, --overwrite starts "
                              f"over)")
    data, c, mkblocks, domain, xml, mk = built.data, built.constants, built.mkblocks, built.domain, built.xml, built.mk
    pmin, pmax = built.extent
    name = case_def.name
    fluid = data.type == TYPE_FLUID
    if "normal" in data.extra:
        from sphcli.gencase.case_normals import validate
        bad_vtk = outdir / f"{name}_NormalsBad.vtk"
        try:
            outdir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot write to {outdir}: {exc.strerror or exc}") from None
        validate(data.pos, data.extra["normal"], data.extra["bdist"], ~fluid, data.idp, c["h"], bad_vtk)
        bad_vtk.unlink(missing_ok=True)
    vtks = {outdir / f"{name}_All.vtk": _vtk(data, mk, slice(None), f"{name} all particles"),
            outdir / f"{name}_Bound.vtk": _vtk(data, mk, ~fluid, f"{name} boundary particles"),
            outdir / f"{name}_Fluid.vtk": _vtk(data, mk, fluid, f"{name} fluid particles")}
    from sphcli.gencase.shapeout import shape_files          # <shapeout>: <Name>_<file>_Actual.vtk
    vtks.update({outdir / f: b for f, b in shape_files(name, case_def.draw_shapes).items()})
    try:
        outdir.mkdir(parents=True, exist_ok=True)
        h5 = outdir / f"{name}.h5"
        write_particles(h5, data)
        for p, b in vtks.items():
            with atomic_path(p) as tmp:
                tmp.write_bytes(b)
        copied = []
        for rel, src in _data_files(case_def).items():          # motion and acceleration series go along
            dst = outdir / rel
            if dst.resolve() != src.resolve():
                dst.parent.mkdir(parents=True, exist_ok=True)
                with atomic_path(dst) as tmp:
                    tmp.write_bytes(src.read_bytes())
                copied.append(dst)
        xml_path = outdir / f"{name}.xml"
        with atomic_path(xml_path) as tmp:        # last: its presence means the case is complete
            tmp.write_bytes(xml)
    except OSError as exc:
        raise UserError(f"cannot write to {outdir}: {exc.strerror or exc}") from None
    files = [xml_path, h5, *vtks, *copied]
    _publish_mode(files)
    return GenResult(name=name, outdir=outdir, xml_path=xml_path, particles_path=h5, vtk_paths=list(vtks),
                     data=data, constants=c, counts=data.counts, mkblocks=mkblocks, domain=domain,
                     particle_min=pmin, particle_max=pmax, files=files,
                     normals=getattr(data, "extra_how", {}), case=built.case, warnings=built.warnings)
