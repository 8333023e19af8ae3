"""The case model: expressions, constants, parameters, domain, drawbox/layers/fillbox, and bad input with lines."""
import math

import numpy as np
import pytest

from sphcli.casedef import load_case_def
from sphcli.casedef.expr import ExprError, evaluate
from sphcli.errors import CaseError, NotSupportedError

PARAMS = """
        <parameter key="TimeMax" value="1"/>
        <parameter key="TimeOut" value="0.1"/>
        <parameter key="Visco" value="0.01"/>"""


def case_xml(mainlist, *, constants='<coefh value="1.0"/>', params=PARAMS, definition=None, pre="",
             domain="", casedef_extra="", execution_extra="", mkconfig='<mkconfig boundcount="240" fluidcount="9"/>'):
    definition = definition or """<definition dp="0.1">
                <pointref x="0" y="0" z="0"/><pointmin x="-1" y="0" z="-1"/><pointmax x="5" y="0" z="5"/>
            </definition>"""
    return f"""<?xml version="1.0" encoding="UTF-8"?>
    <case>
    <casedef>
        {pre}
        <constantsdef>{constants}</constantsdef>
        {mkconfig}
        <geometry>
            {definition}
            <commands><mainlist>
    {mainlist}
            </mainlist></commands>
        </geometry>
        {casedef_extra}
    </casedef>
    <execution>
        {execution_extra}
        <parameters>{params}
        {domain}
        </parameters>
    </execution>
    </case>
    """


def write(tmp_path, text, name="Test_Def.xml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def line_of(text, marker):
    for n, line in enumerate(text.splitlines(), 1):
        if marker in line:
            return n
    raise AssertionError(marker)


def nodes(case):
    pos = case.lattice.positions(case.node_keys)
    return {(round(x / 0.1), round(z / 0.1)): int(m) for (x, _, z), m in zip(pos, case.node_mk)}


TANK = """
    <setmkbound mk="0"/>
    <drawbox><boxfill>bottom | left | right | front | back</boxfill>
        <point x="0" y="-1" z="0"/><size x="2" y="2" z="1"/></drawbox>"""


# -- expressions -------------------------------------------------------------------------------------------------
def test_expressions():
    assert evaluate("2*Dp + 1", {"Dp": 0.5}) == 2.0
    assert evaluate("sqrt(16) + cos(0) - 2**3 + (1+1)*3", {}) == 3.0
    assert evaluate("pi/2") == pytest.approx(math.pi / 2)
    assert evaluate("-H0 % 3", {"H0": 1}) == 2
    for bad in ("__import__('os')", "Dp.real", "[1][0]", "open('x')", "lambda: 1", "1 if 1 else 2", "x"):
        with pytest.raises(ExprError):
            evaluate(bad, {"Dp": 1})


def test_newvarcte_and_hash_values(tmp_path):
    ml = """
    <setmkfluid mk="0"/>
    <drawbox><boxfill>solid</boxfill><point x="#X0" y="0" z="0"/><size x="#2*Dp2" y="0" z="#Dp2"/></drawbox>"""
    pre = '<predefinition><newvarcte name="Dp2" value="0.2"/><newvarcte name="X0" value="#Dp2*5"/></predefinition>'
    case = load_case_def(write(tmp_path, case_xml(ml, pre=pre)))
    assert case.names == {"Dp2": 0.2, "X0": 1.0, "Dp": 0.1}       # Dp: GenCase's built-in, the definition's dp
    assert set(nodes(case)) == {(i, k) for i in range(10, 15) for k in range(0, 3)}


def test_builtin_dp_in_expressions(tmp_path):
    """GenCase's built-in ``Dp`` (the definition's dp) in #expressions of the mainlist: a box one dp up."""
    ml = """
    <setmkfluid mk="0"/>
    <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="#Dp"/><size x="#3*Dp" y="0" z="#Dp"/></drawbox>"""
    case = load_case_def(write(tmp_path, case_xml(ml)))
    assert set(nodes(case)) == {(i, k) for i in range(0, 4) for k in range(1, 3)}


def test_bad_expression_names_line(tmp_path):
    ml = '    <setmkfluid mk="0"/>\n    <drawbox><point x="#Nope*2" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>'
    text = case_xml(ml)
    with pytest.raises(CaseError) as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line == line_of(text, "#Nope") and "Nope" in str(e.value)


# -- constants ----------------------------------------------------------------------------------------------------
def test_constants_defaults_and_hdp(tmp_path):
    ml = '<setmkfluid mk="0"/><drawbox><point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>'
    case = load_case_def(write(tmp_path, case_xml(ml, constants="")))
    c = case.constantsdef.compute(0.1, True, 1.0)
    assert c["h"] == pytest.approx(0.866025 * math.sqrt(2) * 0.1)
    assert c["rhop0"] == 1000 and c["gamma"] == 7 and c["cflnumber"] == 0.2 and c["rhopgradient"] == 2
    assert c["cs0"] == pytest.approx(20 * math.sqrt(9.81)) and c["massfluid"] == pytest.approx(1000 * 0.01)
    c3 = case.constantsdef.compute(0.1, False, 1.0)
    assert c3["h"] == pytest.approx(0.866025 * math.sqrt(3) * 0.1) and c3["massbound"] == pytest.approx(1.0)
    # <_hdp> is commented out (leading underscore); hdp alone sets h = hdp dp
    case = load_case_def(write(tmp_path, case_xml(ml, constants='<coefh value="1.0"/><_hdp value="2"/>')))
    assert case.constantsdef.hdp is None
    case = load_case_def(write(tmp_path, case_xml(ml, constants='<hdp value="2"/><_coefh value="9"/>')))
    assert case.constantsdef.compute(0.1, True, 1.0)["h"] == pytest.approx(0.2)


def test_constants_given_values_override(tmp_path):
    ml = '<setmkfluid mk="0"/><drawbox><point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>'
    cons = '<hswl value="4" auto="false"/><speedsound value="0" auto="true"/><gravity x="0" y="0" z="-10"/>'
    c = load_case_def(write(tmp_path, case_xml(ml, constants=cons))).constantsdef.compute(0.1, True, 1.0)
    assert c["hswl"] == 4 and c["cs0"] == pytest.approx(20 * math.sqrt(40))
    cons = '<speedsound value="50" auto="false"/>'
    c = load_case_def(write(tmp_path, case_xml(ml, constants=cons))).constantsdef.compute(0.1, True, 1.0)
    assert c["cs0"] == 50 and c["b"] == pytest.approx(50 ** 2 * 1000 / 7)


def test_coefh_and_hdp_together_is_an_error(tmp_path):
    text = case_xml("", constants='<coefh value="1"/>\n<hdp value="2"/>')
    with pytest.raises(CaseError, match="only one of <coefh>"):
        load_case_def(write(tmp_path, text))


# -- mk numbering and lattice rule --------------------------------------------------------------------------------
def test_mk_numbers_and_later_command_wins(tmp_path):
    ml = """
    <setmkfluid mk="2"/>
    <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>
    <setmkbound mk="3"/>
    <drawbox><boxfill>bottom</boxfill><point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>
    <setmkvoid/>
    <drawbox><boxfill>solid</boxfill><point x="0.5" y="0" z="0.5"/><size x="0.5" y="0" z="0.5"/></drawbox>"""
    n = nodes(load_case_def(write(tmp_path, case_xml(ml))))
    assert n[(3, 0)] == 3 + 9 + 1          # bound mk = mkbound + fluidcount + 1
    assert n[(3, 1)] == 2 + 1              # fluid mk = mkfluid + 1
    assert (7, 7) not in n and (10, 10) not in n and (4, 4) in n
    assert len(n) == 121 - 36


def test_faces_and_wire(tmp_path):
    n = nodes(load_case_def(write(tmp_path, case_xml(TANK))))
    # 2D: front/back faces (y = -1, y = 1) miss the y = 0 plane; bottom 21 + left 11 + right 11 - 2 corners
    assert len(n) == 41 and set(n.values()) == {10}
    # a box of zero y size lying in the 2D plane: its front face is the plane; wire draws the face's edges only
    ml = TANK.replace("<drawbox>", '<setdrawmode mode="wire"/><drawbox>', 1)
    ml = ml.replace("bottom | left | right | front | back", "front").replace('y="-1"', 'y="0"')
    ml = ml.replace('y="2"', 'y="0"')
    n = nodes(load_case_def(write(tmp_path, case_xml(ml))))
    assert set(n) == {(i, k) for i in range(21) for k in range(11) if i in (0, 20) or k in (0, 10)}


def test_layers_grow_outward(tmp_path):
    ml = TANK.replace("</drawbox>", '<layers vdp="0,1,2"/></drawbox>')
    n = nodes(load_case_def(write(tmp_path, case_xml(ml))))
    # three nested tanks: inner faces where drawn (floor z=0, walls x=0 and x=2); layer d at z=-d dp, x=-d dp...
    expected = set()
    for d in (0, 1, 2):
        expected |= {(i, -d) for i in range(-d, 21 + d)}
        expected |= {(-d, k) for k in range(-d, 11 + d)} | {(20 + d, k) for k in range(-d, 11 + d)}
    assert set(n) == expected and len(n) == 41 + 47 + 53
    # negative layers grow inward
    ml = TANK.replace("</drawbox>", '<layers vdp="-1"/></drawbox>')
    n = nodes(load_case_def(write(tmp_path, case_xml(ml))))
    assert min(k for _, k in n) == 1 and min(i for i, _ in n) == 1 and max(i for i, _ in n) == 19


def test_fillbox_fills_tank_above_bed(tmp_path):
    ml = TANK + """
    <setmkbound mk="1"/>
    <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0"/><size x="0.95" y="2" z="0.3"/></drawbox>
    <setmkfluid mk="0"/>
    <fillbox x="1.5" y="0" z="0.2">
        <modefill>void</modefill>
        <point x="0" y="-1" z="0"/><size x="2" y="2" z="0.6"/>
    </fillbox>"""
    case = load_case_def(write(tmp_path, case_xml(ml)))
    n = nodes(case)
    fluid = {ij for ij, m in n.items() if m == 1}
    bed = {ij for ij, m in n.items() if m == 11}
    # GenCase 5.0's rules (issue 10): a drawbox limit snaps to the nearest node in plain double arithmetic, so the
    # bed's x = 0.95 (0.95 / 0.1 = 9.499999999999998) snaps to 0.9; the bed (drawn after the tank) replaces the
    # tank's floor/wall nodes it covers
    assert bed == {(i, k) for i in range(0, 10) for k in range(0, 4)}
    # fillbox fills the void nodes whose whole dp cell lies in its box: z up to 0.5 (the cell of z = 0.6 sticks out)
    assert fluid == {(i, k) for i in range(1, 20) for k in range(1, 6)} - {(i, k) for i in range(1, 10)
                                                                            for k in range(1, 4)}
    assert len(fluid) == 19 * 5 - 9 * 3


def test_fillbox_leaks_only_inside_its_box(tmp_path):
    # a tank without a right wall: the fill stops at the fillbox's own box
    ml = TANK.replace("| right ", "") + """
    <setmkfluid mk="0"/>
    <fillbox x="1" y="0" z="0.2"><modefill>void</modefill>
        <point x="0" y="0" z="0"/><size x="3" y="0" z="0.55"/></fillbox>"""
    n = nodes(load_case_def(write(tmp_path, case_xml(ml))))
    fluid = {ij for ij, m in n.items() if m == 1}
    # inside the tank up to z 0.5, and beyond its missing right wall up to x = 2.9: the nodes whose dp cell lies in
    # the box (the floor row's cells stick out below z = 0, the cells of x = 3 beyond it)
    assert fluid == {(i, k) for i in range(1, 30) for k in range(1, 6)}


@pytest.mark.parametrize("seed", ['x="1" y="0" z="0"', 'x="4" y="0" z="0.5"'])
def test_fillbox_seed_outside_void_is_error(tmp_path, seed):
    ml = TANK + f"""
    <setmkfluid mk="0"/>
    <fillbox {seed}><modefill>void</modefill>
        <point x="0" y="0" z="0"/><size x="2" y="0" z="1"/></fillbox>"""
    text = case_xml(ml)
    with pytest.raises(CaseError, match="seed") as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line == line_of(text, "<fillbox")


# -- parameters and domain ----------------------------------------------------------------------------------------
def test_parameters_typed_with_defaults(tmp_path):
    params = PARAMS + """
        <parameter key="DensityDT" value="2"/>
        <parameter key="_Shifting" value="99"/>
        <parameter key="DtFixedFile" value="NONE"/>"""
    p = load_case_def(write(tmp_path, case_xml("", params=params))).parameters
    assert p["DensityDT"] == 2 and isinstance(p["DensityDT"], int)
    assert p["Visco"] == 0.01 and p["TimeMax"] == 1.0 and p["TimeOut"] == 0.1
    assert p["Shifting"] == 0 and p["RhopOutMin"] == 700 and p["RhopOutMax"] == 1300
    assert p["CoefDtMin"] == 0.05 and p["DtMin"] == 0 and p["StepAlgorithm"] == 1 and p["VerletSteps"] == 40
    assert p["Kernel"] == 2 and p["ViscoBoundFactor"] == 1 and p["DensityDTvalue"] == 0.1


def test_unknown_parameter_suggests_nearest(tmp_path):
    text = case_xml("", params=PARAMS + '\n        <parameter key="DensityDt" value="2"/>')
    with pytest.raises(CaseError) as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line == line_of(text, "DensityDt") and "'DensityDT'" in str(e.value)


@pytest.mark.parametrize("missing", ["TimeMax", "TimeOut", "Visco"])
def test_required_parameters(tmp_path, missing):
    params = "\n".join(l for l in PARAMS.splitlines() if missing not in l)
    with pytest.raises(CaseError, match=f"missing required parameter {missing}"):
        load_case_def(write(tmp_path, case_xml("", params=params)))


def test_parameter_bad_choice(tmp_path):
    with pytest.raises(CaseError, match="StepAlgorithm"):
        load_case_def(write(tmp_path, case_xml("", params=PARAMS + '<parameter key="StepAlgorithm" value="3"/>')))


def test_simulationdomain_resolution(tmp_path):
    dom = """<simulationdomain><posmin x="default - 0.5" y="default" z="default - 10%"/>
        <posmax x="7" y="default" z="default + 50%"/></simulationdomain>"""
    case = load_case_def(write(tmp_path, case_xml("", domain=dom)))
    lo, hi = case.domain_spec.resolve((0, 0, 0), (4, 0, 3))
    assert lo == pytest.approx((-0.5, 0, -0.3)) and hi == pytest.approx((7, 0, 4.5))
    bad = '<simulationdomain><posmin x="default + 1"/></simulationdomain>'
    text = case_xml("", domain=bad)
    with pytest.raises(CaseError, match="posmin only takes") as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line == line_of(text, "default + 1")


def test_special_motion_normals_are_typed(tmp_path):
    extra = '<motion><objreal ref="0"><begin mov="1" start="0"/><mvnull id="1"/></objreal></motion>' \
            '<normals><norgeometry><distanceh v="2"/></norgeometry></normals>'
    ex = '<special><gauges><swl name="g"><point0 x="0" y="0" z="0"/><point2 x="0" y="0" z="#2*2"/></swl></gauges>' \
         '</special>'
    case = load_case_def(write(tmp_path, case_xml(TANK, casedef_extra=extra, execution_extra=ex)))
    (g,) = case.gauges.gauges
    assert g.name == "g" and g.point2 == (0.0, 0.0, 4.0) and g.kind == "swl"
    assert [o.ref for o in case.motion.objects] == [0] and case.normals is not None
    assert case.moving_mkbounds == {0} and case.wavepaddles.pistons == []


# -- bad input: one CaseError with the right line ------------------------------------------------------------------
def _err(tmp_path, text, marker, cls=CaseError, match=None):
    with pytest.raises(cls, match=match) as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line == line_of(text, marker), str(e.value)
    assert e.value.file.endswith("Test_Def.xml")
    return e.value


def test_malformed_xml_line(tmp_path):
    text = case_xml(TANK).replace('<point x="0" y="-1" z="0"/>', '<point x="0" y="-1" z="0">')
    with pytest.raises(CaseError, match="malformed XML") as e:
        load_case_def(write(tmp_path, text))
    assert e.value.line is not None and e.value.line >= line_of(text, '<point x="0" y="-1"')


def test_unknown_element(tmp_path):
    err = _err(tmp_path, case_xml(TANK + '\n    <drawbax><point/></drawbax>'), "<drawbax>")
    assert "unknown element <drawbax>" in str(err) and "'drawbox'" in str(err)
    _err(tmp_path, case_xml("", constants='<coefh value="1"/>\n<rhopzero value="1000"/>'), "<rhopzero")


@pytest.mark.parametrize("elem", ["drawellipsoid", "drawcone", "drawpyramid", "drawextrude", "fillpoint"])
def test_not_supported_commands(tmp_path, elem):
    err = _err(tmp_path, case_xml(TANK + f'\n    <{elem} radius="1"/>'), f"<{elem}", NotSupportedError)
    assert f"{elem} is not supported yet" in str(err)


def test_missing_dp(tmp_path):
    text = case_xml("", definition='<definition>\n<pointmin x="0" y="0" z="0"/><pointmax x="1" y="0" z="1"/>'
                                   '</definition>')
    _err(tmp_path, text, "<definition>", match="missing attribute 'dp'")


def test_pointmin_above_pointmax(tmp_path):
    text = case_xml("", definition='<definition dp="0.1">\n<pointmin x="2" y="0" z="0"/>\n'
                                   '<pointmax x="1" y="0" z="1"/></definition>')
    _err(tmp_path, text, "<pointmin", match="pointmin.x=2 is above pointmax.x=1")


def test_draw_before_setmk(tmp_path):
    _err(tmp_path, case_xml('    <drawbox><point x="0" y="0" z="0"/><size x="1" y="0" z="1"/></drawbox>'),
         "<drawbox>", match="before any <setmkbound>")


def test_bad_face_name(tmp_path):
    _err(tmp_path, case_xml(TANK.replace("bottom |", "bottm |")), "<boxfill>", match="'bottom'")


def test_unreadable_path(tmp_path):
    from sphcli.errors import UserError
    with pytest.raises(UserError, match="not found"):
        load_case_def(tmp_path / "nope_Def.xml")
    with pytest.raises(UserError, match="folder"):
        load_case_def(tmp_path)


def test_3d_tank_and_fill(tmp_path):
    ml = """
    <setmkbound mk="0"/>
    <drawbox><boxfill>bottom | left | right | front | back</boxfill>
        <point x="0" y="0" z="0"/><size x="1" y="1" z="1"/></drawbox>
    <setmkfluid mk="0"/>
    <fillbox x="0.5" y="0.5" z="0.2"><modefill>void</modefill>
        <point x="0" y="0" z="0"/><size x="1" y="1" z="0.5"/></fillbox>"""
    definition = """<definition dp="0.1"><pointmin x="-1" y="-1" z="-1"/><pointmax x="2" y="2" z="2"/></definition>"""
    case = load_case_def(write(tmp_path, case_xml(ml, definition=definition)))
    assert not case.data2d
    mk = case.node_mk
    assert np.sum(mk == 10) == 11 ** 3 - 9 ** 3 - 9 * 9      # the closed box's surface minus the top's inside
    assert np.sum(mk == 1) == 9 * 9 * 4         # fillbox: the nodes whose dp cell lies in the box, z 0.1..0.4
    c = case.constantsdef.compute(0.1, False, 0.4)
    assert c["h"] == pytest.approx(math.sqrt(3) * 0.1) and c["massfluid"] == pytest.approx(1.0)


@pytest.mark.parametrize("old, new, marker", [
    ('<mkconfig boundcount="240"', '<mkconfig boundcount="nan"', "<mkconfig"),
    ('key="Visco" value="0.01"', 'key="Visco" value="inf"', 'key="Visco"'),
    ('<pointmin x="-1" y="0" z="-1"/>', '<pointmin x="nan" y="0" z="-1"/>', "<pointmin"),
])
def test_non_finite_numbers_refused_with_line(tmp_path, old, new, marker):
    # issue 14: nan/inf went on as numbers (or crashed int()) instead of one error line
    text = case_xml(TANK)
    assert old in text
    text = text.replace(old, new)
    err = _err(tmp_path, text, marker)
    assert "finite" in str(err)


@pytest.mark.parametrize("key", ["Kernel", "VerletSteps"])
def test_non_finite_integer_parameter(tmp_path, key):
    text = case_xml(TANK, params=PARAMS + f'\n<parameter key="{key}" value="nan"/>')
    assert "finite" in str(_err(tmp_path, text, f'key="{key}"'))


def test_paddle_motion_gauge_errors_name_the_def(tmp_path):
    # the typed sections are parsed with the Def: their mistakes name Test_Def.xml and the element's line
    paddle = ('<special><wavepaddles><piston><mkbound value="0"/><depth value="1"/><waveheight value="0.1"/>'
              '\n<waveperiod value="0"/></piston></wavepaddles></special>')
    assert "waveperiod" in str(_err(tmp_path, case_xml(TANK, execution_extra=paddle), "<waveperiod"))
    motion = '<motion><objreal ref="0"><begin mov="1" start="0"/>\n<mvspin id="1"/></objreal></motion>'
    assert "mvspin" in str(_err(tmp_path, case_xml(TANK, casedef_extra=motion), "<mvspin"))
    gauges = '<special><gauges><swl name="g"><point0 x="0" y="0" z="0"/>\n<piont2 x="0" y="0" z="1"/></swl>' \
             '</gauges></special>'
    assert "'point2'" in str(_err(tmp_path, case_xml(TANK, execution_extra=gauges), "<piont2"))


@pytest.mark.parametrize("param, words", [
    ('<parameter key="ZPeriodicIncX" value="0"/>', "periodic boundaries in z are not supported yet"),
    ('<parameter key="XPeriodicIncY" value="0.3"/>', "offset along the other horizontal axis"),
    ('<parameter key="BoundaryMethod" value="2"/>', "ghost-particle boundaries"),
    ('<parameter key="NoPenetration" value="true"/>', "no-penetration"),
    ('<parameter key="ViscoTime" value="visco.csv"/>', "viscosity varying in time"),
    ('<parameter key="DtFixedFile" value="dt.csv"/>', "time steps read from a file"),
    ('<parameter key="IncZ" value="0.5"/>', "IncZ"),
])
def test_parameters_we_cannot_honour_are_refused_by_name(tmp_path, param, words):
    """DualSPHysics parameters that would change the run are refused, with file and line, never ignored."""
    ml = '<setmkfluid mk="0"/><drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.2"/></drawbox>'
    p = write(tmp_path, case_xml(ml, params=PARAMS + param))
    with pytest.raises(NotSupportedError) as e:
        load_case_def(p)
    assert words in str(e.value) and e.value.line == case_xml(ml, params=PARAMS + param).splitlines().index(
        next(ln for ln in case_xml(ml, params=PARAMS + param).splitlines() if param in ln)) + 1


@pytest.mark.parametrize("param", ['<parameter key="DtFixedFile" value="NONE"/>',
                                   '<parameter key="XPeriodicIncZ" value="0"/>',
                                   '<parameter key="BoundaryMethod" value="1"/>',
                                   '<parameter key="NoPenetration" value="false"/>',
                                   '<parameter key="IncZ" value="0"/>'])
def test_those_parameters_at_their_defaults_are_fine(tmp_path, param):
    ml = '<setmkfluid mk="0"/><drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.2"/></drawbox>'
    load_case_def(write(tmp_path, case_xml(ml, params=PARAMS + param)))
