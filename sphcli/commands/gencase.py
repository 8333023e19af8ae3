"""``sph gencase CASE_Def.xml OUTDIR``: DualSPHysics's GenCase step (case XML -> particles + processed case XML).

Prints what GenCase prints that a user checks: particles per mk (type, mk, mkbound/mkfluid, count, id range), dp,
2D/3D, h, speed of sound, B, masses, the particle extent and the simulation domain, the ``warning:`` lines of the
checks (a box clipped by the definition, c0 set by its floor, Mach number, h/dp, H/dp: :mod:`sphcli.gencase.checks`)
and the files written. Any mistake in the case is one ``error: file:line <element>: ...`` line (exit 2) and nothing
is written.

``--check CASE_XML`` lists every problem of the case at once (``error:`` / ``not supported:`` lines with file and
line, then the ``warning:`` lines), writes nothing, and exits 2 when any blocks generation.
"""
from __future__ import annotations

import click

from sphcli.casedef import load_case_def
from sphcli.casedef.wavepaddles import describe
from sphcli.gencase.build import gencase
from sphcli.io.partio import TYPE_NAMES


def _xyz(p) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in p) + ")"


def _check(case_xml: str) -> None:
    """``--check``: every problem at once (:mod:`sphcli.gencase.check_case`), nothing written; exit 2 if any."""
    from sphcli.errors import UserError
    from sphcli.gencase.check_case import check_case
    rep = check_case(case_xml)
    for p in rep.problems:
        click.echo(f"{p.label}: {p.message}")
    for w in rep.warnings:
        click.echo(w)
    n_ns = sum(p.not_supported for p in rep.problems)
    if rep.problems:
        raise UserError(f"{len(rep.problems)} problems block gencase ({n_ns} not supported, "
                        f"{len(rep.problems) - n_ns} errors; listed above), {len(rep.warnings)} warnings",
                        file=case_xml)
    click.echo(f"check: {case_xml}: no problem blocks gencase ({rep.particles} particles), "
               f"{len(rep.warnings)} warnings")


@click.command("gencase")
@click.argument("case_xml", type=click.Path(dir_okay=False, path_type=str))
@click.argument("outdir", required=False, type=click.Path(file_okay=False, path_type=str))
@click.option("--check", "check_only", is_flag=True,
              help="List every unsupported or wrong element of CASE_XML with its line, write nothing; exit 2 when "
                   "any blocks generation.")
def gencase_cmd(case_xml: str, outdir: str | None, check_only: bool):
    """Generate the particles of CASE_XML (a DualSPHysics *_Def.xml) into OUTDIR."""
    if check_only:
        if outdir is not None:
            raise click.UsageError("--check writes nothing: give only CASE_XML")
        _check(case_xml)
        return
    if outdir is None:
        raise click.UsageError("missing argument 'OUTDIR' (or use --check CASE_XML)")
    case = load_case_def(case_xml)
    res = gencase(case, outdir)
    c, mkc = res.constants, case.mkconfig
    echo = click.echo
    echo(f"Case {res.name}: {'2D (y = %g)' % case.definition.data2dposy if c['data2d'] else '3D'}, "
         f"dp = {c['dp']:g} m")
    echo(f"Particles: {res.counts['casenp']}  (fixed {res.counts['casenfixed']}, moving "
         f"{res.counts['casenmoving']}, floating {res.counts['casenfloat']}, fluid {res.counts['casenfluid']})")
    from sphcli.gencase.shapes import shape_report
    echo("Shapes (mainlist order; kept = particles still owned after later commands):")
    for line in shape_report(case, mkc.fluidcount):
        echo(line)
    echo(f"  {'type':<9}{'mk':>5}  {'setmk':<11}{'count':>10}  ids")
    for b in res.mkblocks:
        setmk = mkc.label(b.mk)
        echo(f"  {TYPE_NAMES[b.type]:<9}{b.mk:>5}  {setmk:<11}{b.count:>10}  {b.begin}-{b.begin + b.count - 1}")
    hdef = f"hdp {c['hdp']:g}" if c.get("hdp") is not None else f"coefh {c['coefh']:g}"
    echo(f"h = {c['h']:.7g} m ({hdef}), hswl = {c['hswl']:.6g} m, speedsystem = {c['speedsystem']:.6g} m/s")
    echo(f"c0 (speedsound) = {c['cs0']:.6g} m/s (coefsound {c['coefsound']:g}), B = {c['b']:.8g} Pa, "
         f"gamma = {c['gamma']:g}, rhop0 = {c['rhop0']:g} kg/m^3, rhopgradient = {c['rhopgradient']}")
    echo(f"massbound = {c['massbound']:.6g} kg, massfluid = {c['massfluid']:.6g} kg, cflnumber = {c['cflnumber']:g}")
    if res.normals:
        echo("mDBC normals (normal + bdist in the particle file): " +
             ", ".join(f"{k} {v}" for k, v in res.normals.items()))
    for f in (res.case.floatings if res.case is not None else ()):
        diag = ", ".join(f"{v:.6g}" for v in (f.inertia[0], f.inertia[4], f.inertia[8]))
        echo(f"Floating mkbound {f.mkbound}: {f.count} particles, massbody {f.massbody:.6g} kg (masspart "
             f"{f.massbody / f.count:.6g} kg), center {_xyz(f.center)}, inertia diagonal ({diag}) kg m^2")
    echo(f"Particle extent: {_xyz(res.particle_min)} - {_xyz(res.particle_max)}")
    echo(f"Simulation domain: {_xyz(res.domain[0])} - {_xyz(res.domain[1])}")
    # wave paddles: the theory facts (k, L, celerity, stroke, Ursell, Miche/Madsen warnings), as sph run prints
    # them, from the typed case: a wave the paddle cannot make shows before the run
    for p in case.wavepaddles.pistons:
        for line in describe(p).splitlines():
            echo(line)
    for w in res.warnings:
        echo(w)
    echo("Files written:")
    for p in res.files:
        echo(f"  {p}")


COMMANDS = [gencase_cmd]
