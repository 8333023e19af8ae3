"""Issue 14, the case side: bad case XML, extreme settings and misplaced measure points get one clear ``error:`` line
(exit 2, nothing written) or a ``warning:`` line, never a traceback or a silently different case.

Tiny cases (a 2D tank at dp 0.05, a 2D piston flume at dp 0.05), the CLI called in-process.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from lxml import etree

from sphcli.cli import main

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "dualsphysics_dambreak2d"

TANK = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" comment="m/s^2" units_comment="m/s^2" />
            <rhop0 value="1000" />
            <coefsound value="20" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.2" y="0" z="-0.2" />
                <pointmax x="1.2" y="0" z="1" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="0.4" y="2" z="0.3" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox cmt="tank">
                        <boxfill>bottom | left | right</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="1" y="2" z="0.8" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="Kernel" value="2" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Visco" value="0.1" />
            <parameter key="TimeMax" value="0.01" />
            <parameter key="TimeOut" value="0.01" />
        </parameters>
    </execution>
</case>
"""

PISTON = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
    <casedef>
        <constantsdef>
            <coefsound value="20" />
            <coefh value="1.2" />
        </constantsdef>
        <geometry>
            <definition dp="0.05">
                <pointmin x="-0.6" y="0" z="-0.3" />
                <pointmax x="3.5" y="0" z="1.2" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | right</boxfill>
                        <point x="-0.3" y="-1" z="0" />
                        <size x="3.3" y="2" z="0.8" />
                        <layers vdp="0,1" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.1" y="-1" z="0.001" />
                        <size x="0.1" y="2" z="0.799" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <fillbox x="1.5" y="0" z="0.25">
                        <modefill>void</modefill>
                        <point x="0" y="-1" z="0" />
                        <size x="3" y="2" z="0.5" />
                    </fillbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="1"><begin mov="1" start="0" /><mvnull id="1" /></objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <wavepaddles>
                <piston>
                    <mkbound value="1" />
                    <depth value="0.5" />
                    <waveheight value="0.25" />
                    <waveperiod value="2" />
                    <waveorder value="1" />
                    <ramp value="1" />
                </piston>
            </wavepaddles>
        </special>
        <parameters>
            <parameter key="Visco" value="0.01" />
            <parameter key="TimeMax" value="1" />
            <parameter key="TimeOut" value="0.5" />
            <simulationdomain>
                <posmin x="default - 1" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
"""


def sph(*args):
    """The CLI in-process: (exit status, stdout, stderr). Anything but a clean exit propagates (a traceback)."""
    runner = CliRunner()
    with runner.isolation() as streams:
        try:
            main([str(a) for a in args])
            code = 0
        except SystemExit as exc:
            code = exc.code
        sys.stdout.flush()
        sys.stderr.flush()
        out, err = streams[0].getvalue().decode(), streams[1].getvalue().decode()
    return code, out, err


def write_case(tmp_path, text, name="Probe"):
    src = tmp_path / f"{name}_Def.xml"
    src.write_text(text)
    return src


def gencase(tmp_path, text, name="Probe"):
    src = write_case(tmp_path, text, name)
    out = tmp_path / f"out_{name}"
    code, stdout, stderr = sph("gencase", src, out)
    return code, stdout, stderr, src, out


def line_of(src: Path, marker: str) -> int:
    return next(n for n, t in enumerate(src.read_text().splitlines(), 1) if marker in t)


def one_error(code, stderr, src=None):
    """Exit 2 and exactly one 'error:' line (naming the case file when given); returns that line."""
    assert code == 2, stderr
    lines = [l for l in stderr.strip().splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in stderr, stderr
    if src is not None:
        assert lines[0].startswith(f"error: {src}:"), lines[0]
    return lines[0]


def error_line_number(line: str, src: Path) -> int:
    return int(re.match(rf"error: {re.escape(str(src))}:(\d+)", line).group(1))


def nothing_written(out: Path) -> bool:
    return not out.exists() or not any(out.iterdir())


def test_tank_and_piston_templates_are_valid(tmp_path):
    code, out, err, *_ = gencase(tmp_path, TANK, "Tank")
    assert code == 0, err
    assert "warning" not in out + err
    code, out, err, *_ = gencase(tmp_path, PISTON, "Piston")
    assert code == 0, err
    assert "warning" not in out + err, out


# --------------------------------------------------------------------------------------------------------------
# 1. unknown and unsupported attributes

def test_misspelled_attribute_is_one_error_with_did_you_mean(tmp_path):
    text = TANK.replace('<point x="0" y="-1" z="0" />', '<point x="0" y="-1" zz="0.5" />', 1)
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert "<point>" in line and 'zz="0.5"' in line and "did you mean 'z'" in line, line
    assert error_line_number(line, src) == line_of(src, 'zz="0.5"')
    assert nothing_written(out)


@pytest.mark.parametrize("old, new, word", [
    ('<parameter key="Visco" value="0.1" />', '<parameter key="Visco" vlaue="0.1" />', "value"),
    ('<mkconfig boundcount="240"', '<mkconfig bouncount="240"', "boundcount"),
    ('<definition dp="0.05"', '<definition dpp="0.05"', "dp"),
    ('<setmkfluid mk="0" />', '<setmkfluid mkk="0" />', "mk"),
    ('<coefsound value="20" />', '<coefsound valeu="20" />', "value"),
])
def test_misspelled_attributes_elsewhere(tmp_path, old, new, word):
    assert old in TANK
    code, _, err, src, out = gencase(tmp_path, TANK.replace(old, new, 1))
    line = one_error(code, err, src)
    assert "unknown attribute" in line and f"did you mean '{word}'" in line, line
    assert nothing_written(out)


def test_attribute_dualsphysics_reads_but_we_do_not_is_refused_by_name(tmp_path):
    text = PISTON.replace('<fillbox x="1.5" y="0" z="0.25">', '<fillbox x="1.5" y="0" z="0.25" mkbound="0">')
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert "mkbound" in line and "not supported" in line, line
    assert nothing_written(out)


def test_informational_attributes_are_accepted(tmp_path):
    text = (TANK.replace('<drawbox>', '<drawbox comment="water" _rem="a remark">', 1)
            .replace('<setmkbound mk="0" />', '<setmkbound mk="0" name="Tank" />')
            .replace('<case>', '<case app="GenCase v5" date="01-01-2024">'))
    code, _, err, *_ = gencase(tmp_path, text)
    assert code == 0, err


def _templates():
    found = sorted((ROOT / "cases").glob("*/*_Def.xml")) + sorted((ROOT / "tests" / "data").glob("*/*.xml"))
    return [p for p in found if p.is_file()]


@pytest.mark.parametrize("path", _templates(), ids=lambda p: p.name)
def test_every_template_passes_the_attribute_check(path):
    from sphcli.casedef.attributes import check_attributes
    from sphcli.casedef.xmlutil import Ctx, parse_xml
    check_attributes(parse_xml(path).getroot(), Ctx(path))


@pytest.mark.parametrize("path", _templates(), ids=lambda p: p.name)
def test_every_template_element_has_an_attribute_entry(path):
    from sphcli.casedef.attributes import FREE, GENERATED, element_key
    from sphcli.casedef.xmlutil import is_active, parse_xml
    root = parse_xml(path).getroot()       # leniently: DualSPHysics's own files need TinyXML's leniency
    missing = set()
    for e in root.iter():
        chain = [e, *e.iterancestors()]
        if not isinstance(e.tag, str) or not all(is_active(a) for a in chain) or e.tag in FREE:
            continue
        if any(a.tag in GENERATED and a.getparent() is not None and a.getparent().tag == "execution" for a in chain):
            continue
        if element_key(e) is None:
            missing.add(f"{e.getparent().tag}/{e.tag}")
    assert not missing


@pytest.mark.parametrize("old, new, words", [
    ('<coefsound value="20" />', '<coefsound value="20" auto="true" />', ("unknown attribute auto",)),
    ('<geometry>', '<geometry dp="0.1">', ("unknown attribute dp", "no attributes")),
    ('<casedef>', '<casedef>\n<normals active="false" />', ("active", "not supported")),
])
def test_attribute_checks_on_containers_and_values(tmp_path, old, new, words):
    code, _, err, src, out = gencase(tmp_path, TANK.replace(old, new, 1))
    line = one_error(code, err, src)
    assert all(w in line for w in words), line
    assert nothing_written(out)


# --------------------------------------------------------------------------------------------------------------
# 2. numbers and sizes checked before any work

@pytest.mark.parametrize("old, new", [
    ('<point x="0" y="-1" z="0" />', '<point x="nan" y="-1" z="0" />'),
    ('<parameter key="Kernel" value="2" />', '<parameter key="Kernel" value="nan" />'),
    ('<parameter key="VerletSteps" value="40" />', '<parameter key="VerletSteps" value="inf" />'),
    ('<mkconfig boundcount="240"', '<mkconfig boundcount="nan"'),
    ('<coefh value="1.0" />', '<coefh value="-inf" />'),
    ('<gravity x="0" y="0" z="-9.81"', '<gravity x="0" y="0" z="1e999"'),
])
def test_nan_and_inf_in_the_xml(tmp_path, old, new):
    assert old in TANK
    code, _, err, src, out = gencase(tmp_path, TANK.replace(old, new, 1))
    line = one_error(code, err, src)
    assert "finite" in line, line
    assert error_line_number(line, src) == line_of(src, new.split()[0] + " " + new.split()[1])
    assert nothing_written(out)


@pytest.fixture
def sixteen_gb(monkeypatch):
    """The memory estimate's limit, fixed so that the refusals do not depend on this machine."""
    from sphcli.gencase import nodes
    monkeypatch.setattr(nodes, "memory_bytes", lambda: 16 * 2 ** 30)


@pytest.mark.parametrize("template, dp, what", [
    ("dambreak2d/CaseDambreak2D_Def.xml", "1e-9", "numbered"),
    ("dambreak2d/CaseDambreak2D_Def.xml", "1e-4", "GB"),
    ("dambreak3d/CaseDambreak3D_Def.xml", "5e-4", "GB"),
])
def test_tiny_dp_is_refused_with_an_estimate_before_allocating(tmp_path, sixteen_gb, template, dp, what):
    text = (ROOT / "cases" / template).read_text()
    text, n = re.subn(r'<definition dp="[^"]+"', f'<definition dp="{dp}"', text)
    assert n == 1
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert what in line and "larger dp" in line, line
    assert nothing_written(out)


def test_rhopout_order_refused(tmp_path):
    text = TANK.replace('<parameter key="Visco"', '<parameter key="RhopOutMin" value="1200" />\n'
                                                   '            <parameter key="RhopOutMax" value="800" />\n'
                                                   '            <parameter key="Visco"')
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert "RhopOutMin" in line and "RhopOutMax" in line, line
    assert error_line_number(line, src) == line_of(src, "RhopOutMax")
    assert nothing_written(out)


def test_fluid_box_beyond_pointmax_warns(tmp_path):
    text = TANK.replace('<size x="0.4" y="2" z="0.3" />', '<size x="0.4" y="2" z="1.5" />')
    code, out, err, src, _ = gencase(tmp_path, text)
    assert code == 0, err
    warns = [l for l in out.splitlines() if l.startswith("warning:")]
    assert any("pointmax.z" in w and f"{src}:{line_of(src, '<drawbox>')}" in w and "mkfluid 0" in w
               for w in warns), out


def test_simulationdomain_below_the_fluid_refused(tmp_path):
    text = TANK.replace('<parameter key="Visco"', '<simulationdomain>\n'
                        '                <posmax x="default" y="default" z="0.1" />\n'
                        '            </simulationdomain>\n            <parameter key="Visco"')
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert "posmax.z = 0.1" in line and "fluid" in line, line
    assert error_line_number(line, src) == line_of(src, "<posmax")
    assert nothing_written(out)


@pytest.mark.parametrize("old, new, words", [
    ('</motion>', '<objreal ref="5"><begin mov="1" start="0" /><mvnull id="1" /></objreal></motion>',
     ("objreal ref=\"5\"", "no boundary mk")),
    ('<mkbound value="1" />', '<mkbound value="7" />', ("mkbound 7",)),
    ('<depth value="0.5" />', '<depth value="2" />', ("<depth>", "deep")),
])
def test_motion_and_paddle_mks_and_depth_refused_at_gencase(tmp_path, old, new, words):
    assert old in PISTON
    code, _, err, src, out = gencase(tmp_path, PISTON.replace(old, new, 1))
    line = one_error(code, err, src)
    assert all(w in line for w in words), line
    assert "np.float64" not in line
    assert nothing_written(out)


def test_nearly_2d_definition_is_3d_and_says_so(tmp_path):
    text = TANK.replace('<pointmax x="1.2" y="0" z="1" />', '<pointmax x="1.2" y="1e-12" z="1" />')
    code, out, err, *_ = gencase(tmp_path, text)
    # GenCase's lattice ends one dp inside pointmax: a y range thinner than dp holds no node, so nothing is drawn;
    # definition_warnings says why
    assert code != 0 and "drew no particles" in err and " x 0 x " in err and "holds no node" in err, err
    from sphcli.casedef.geometry import Definition, definition_warnings
    from types import SimpleNamespace
    (w,) = definition_warnings(Definition(0.05, (0, 0, 0), (0, 0, 0), (1.2, 1e-12, 1), 3), SimpleNamespace(file="P"))
    assert w.startswith("warning:") and "3D case" in w and "2D only when" in w and "no node in y" in w, w


@pytest.mark.parametrize("old, new, msg", [
    ('<waveperiod value="2" />', '<waveperiod value="0" />', "waveperiod must be positive"),
    ('<waveheight value="0.25" />', '<waveheight value="-0.1" />', "waveheight must be positive"),
    ('<waveorder value="1" />', '<waveorder value="3" />', "waveorder must be 1 or 2"),
])
def test_paddle_errors_before_writing_keep_a_valid_out(tmp_path, old, new, msg):
    code, _, err, _, out = gencase(tmp_path, PISTON, "Flume")
    assert code == 0, err
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    src = write_case(tmp_path, PISTON.replace(old, new), "Flume2")
    code, _, err = sph("gencase", src, out)
    line = one_error(code, err, src)
    assert msg in line and error_line_number(line, src) == line_of(src, new)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_zero_gravity_is_blamed_on_gravity(tmp_path):
    code, _, err, src, out = gencase(tmp_path, TANK.replace('z="-9.81"', 'z="0"'))
    line = one_error(code, err, src)
    assert "gravity is zero" in line and "no fluid" not in line, line
    assert nothing_written(out)


def test_zero_gravity_with_a_given_speed_of_sound_is_fine(tmp_path):
    text = TANK.replace('z="-9.81"', 'z="0"').replace('<coefsound value="20" />',
                                                     '<coefsound value="20" />\n<speedsound value="30" auto="false" />')
    code, _, err, *_ = gencase(tmp_path, text)
    assert code == 0, err


# --------------------------------------------------------------------------------------------------------------
# 3. physics sanity warnings

def _warnings(out):
    return [l for l in out.splitlines() if l.startswith("warning:")]


def test_coefsound_below_the_floor_says_which_c0(tmp_path):
    code, out, err, *_ = gencase(tmp_path, TANK.replace('<coefsound value="20" />', '<coefsound value="5" />'))
    assert code == 0, err
    (w,) = [w for w in _warnings(out) if "floor" in w]
    c0 = 10 * np.sqrt(9.81 * 0.25)           # fluid nodes z 0 .. 0.25
    assert f"c0 = {c0:.6g} m/s" in w and "coefsound 5" in w, w
    assert f"c0 (speedsound) = {c0:.6g} m/s" in out


def test_mach_number_above_a_tenth_warns(tmp_path):
    text = TANK.replace('<coefsound value="20" />', '<coefsound value="20" />\n<speedsound value="5" auto="false" />')
    code, out, err, *_ = gencase(tmp_path, text)
    assert code == 0, err
    assert any("Mach number" in w and "> 0.1" in w for w in _warnings(out)), out


def test_small_h_over_dp_warns(tmp_path):
    code, out, err, *_ = gencase(tmp_path, TANK.replace('<coefh value="1.0" />', '<coefh value="0.5" />'))
    assert code == 0, err
    assert any("h/dp = 0.707107" in w and "Wendland" in w for w in _warnings(out)), out


def test_wave_height_below_five_dp_warns(tmp_path):
    code, out, err, *_ = gencase(tmp_path, PISTON.replace('<waveheight value="0.25" />',
                                                          '<waveheight value="0.1" />'))
    assert code == 0, err
    assert any("H/dp = 2 < 5" in w for w in _warnings(out)), out


# --------------------------------------------------------------------------------------------------------------
# 4. measure points and gauges

@pytest.mark.parametrize("text, words", [
    ("POINTSLIST\n0.2 0 0.1\n0.1 0 0.1\nnan 1 1\n", "finite"),
    ("POINTSLIST\n0.2 0 0.1\n0.1 0 0.1\n1.5 1 1\n", "whole number"),
    ("POINTSENDLIST\n0 0 0.1\n1e-12 0 0\n1 0 0.1\n", "larger step"),
    ("POINTS\n0.2 0 nan\n", "finite"),
])
def test_points_files_checked_before_allocating(tmp_path, text, words):
    pf = tmp_path / "pts.txt"
    pf.write_text(text)
    code, _, err = sph("measure", DATA, "--points", pf, "--last", 0, "--savecsv", tmp_path / "m")
    line = one_error(code, err)
    assert words in line and str(pf) in line, line
    assert not list(tmp_path.glob("m_*"))


@pytest.mark.parametrize("args, words", [
    (["--x", 0.2, "--zmin", 0, "--zmax", 2, "--dz", 1e-12], "larger --dz"),
    (["--x", "nan", "--zmin", 0, "--zmax", 2], "finite"),
    (["--x", 0.2, "--zmin", 0, "--zmax", 2, "--dz", "nan"], "positive"),
    (["--x", 0.2, "--zmin", 0, "--zmax", 2, "--coefmass", "nan"], "--coefmass"),
    (["--x", 0.2, "--zmin", 0, "--zmax", 2, "--precision", 0], "--precision"),
])
def test_gauge_options_checked(tmp_path, args, words):
    code, _, err = sph("gauge", DATA, *args, "--last", 0, "-o", tmp_path / "g.csv")
    line = one_error(code, err)
    assert words in line, line
    assert not (tmp_path / "g.csv").exists()


def test_nan_point_option_refused(tmp_path):
    code, _, err = sph("measure", DATA, "--point", "0.2,nan,0.2", "--last", 0, "--savecsv", tmp_path / "m")
    assert "finite" in one_error(code, err)


def test_points_outside_the_particles_get_one_warning(tmp_path):
    code, out, err = sph("measure", DATA, "--point", "0.2,0,0.2", "--point", "100,0,0.2", "--point", "-50,0,1",
                         "--vars", "rhop", "--last", 0, "--savecsv", tmp_path / "m")
    assert code == 0, err
    warns = [l for l in err.splitlines() if l.startswith("warning:")]
    assert len(warns) == 1 and "2 points" in warns[0] and "(100, 0, 0.2)" in warns[0] and "(-50, 0, 1)" in warns[0]
    assert "np.float64" not in err


def test_gauge_outside_the_particles_warns(tmp_path):
    code, out, err = sph("gauge", DATA, "--x", 100, "--zmin", 0, "--zmax", 1, "--last", 0, "-o", tmp_path / "g.csv")
    assert code == 0, err
    (w,) = [l for l in err.splitlines() if l.startswith("warning:")]
    assert "1 gauge" in w and "(100, 0, 0)" in w and "zmin" in w, w


def test_2d_gauge_and_measure_use_the_plane_y(tmp_path):
    text = TANK.replace('<pointmin x="-0.2" y="0" z="-0.2" />', '<pointmin x="-0.2" y="1" z="-0.2" />') \
               .replace('<pointmax x="1.2" y="0" z="1" />', '<pointmax x="1.2" y="1" z="1" />')
    code, _, err, _, out = gencase(tmp_path, text, "Plane")
    assert code == 0, err
    h5 = out / "Plane.h5"
    code, _, err = sph("gauge", h5, "--x", 0.2, "--zmin", -0.1, "--zmax", 0.6, "-o", tmp_path / "g.csv")
    assert code == 0, err
    eta = float((tmp_path / "g.csv").read_text().strip().splitlines()[-1].split(";")[-1])
    assert 0.2 < eta < 0.4, eta                       # the water column's top (z 0 .. 0.25), not zmin
    code, _, err = sph("gauge", h5, "--x", 0.2, "--y", 0, "--zmin", -0.1, "--zmax", 0.6, "-o", tmp_path / "g0.csv")
    line = one_error(code, err)
    assert "y = 0" in line and "plane" in line and "y = 1" in line, line
    code, _, err = sph("measure", h5, "--point", "0.2,0,0.1", "--savecsv", tmp_path / "m")
    assert "plane" in one_error(code, err)
    code, _, err = sph("measure", h5, "--point", "0.2,0.1", "--vars", "rhop", "--savecsv", tmp_path / "m")
    assert code == 0, err
    rho = float((tmp_path / "m_Rhop.csv").read_text().strip().splitlines()[-1].split(";")[-1])
    assert rho > 999, rho


def test_check_messages_print_plain_numbers(tmp_path):
    text = PISTON.replace('<posmin x="default - 1" y="default" z="default" />',
                          '<posmin x="default" y="default" z="default" />').replace(
        '<waveperiod value="2" />', '<waveperiod value="4" />')
    code, _, err, *_ = gencase(tmp_path, text)
    line = one_error(code, err)
    assert "excursion" in line and "np.float64" not in line, line


def test_regenerating_over_an_old_run_says_so(tmp_path):
    code, _, err, src, out = gencase(tmp_path, TANK)
    assert code == 0, err
    (out / "data").mkdir()
    (out / "data" / "Part_0000.h5").write_bytes(b"old")
    code, stdout, err = sph("gencase", src, out)
    assert code == 0, err
    assert any("holds 1 part files of an earlier run" in w for w in _warnings(stdout)), stdout


def test_hswl_zero_names_hswl(tmp_path):
    text = TANK.replace('<coefsound value="20" />', '<coefsound value="20" />\n<hswl value="0" auto="false" />')
    code, _, err, src, out = gencase(tmp_path, text)
    line = one_error(code, err, src)
    assert "<hswl> is 0" in line and error_line_number(line, src) == line_of(src, "<hswl"), line


@pytest.mark.parametrize("point, words", [
    ('x="100" y="0" z="0.1"', ("outside the simulation domain", "(100, 0, 0.1)")),
    ('x="0.2" y="1" z="0.1"', ("off the plane", "y = 1")),
])
def test_in_run_gauge_outside_the_domain_or_the_plane_warns(tmp_path, point, words):
    gauges = (f'<special><gauges><velocity name="v1"><point {point} /></velocity></gauges></special>\n'
              '        <parameters>')
    text = TANK.replace("<parameters>", gauges, 1)
    code, out, err, src, _ = gencase(tmp_path, text)
    assert code == 0, err
    (w,) = [w for w in _warnings(out) if 'name="v1"' in w]
    assert all(x in w for x in words) and f"{src}:{line_of(src, '<velocity')}" in w, w
