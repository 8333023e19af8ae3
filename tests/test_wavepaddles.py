"""XML parsing of <wavepaddles> and <motion> (sphcli.casedef.wavepaddles)."""
import numpy as np
import pytest
from lxml import etree

from sphcli.errors import CaseError, NotSupportedError
from sphcli.casedef.wavepaddles import (check_paddles_move, describe, parse_motion, parse_piston, parse_wavepaddles)
from sphcli.casedef.xmlutil import Ctx

CIEM = """<execution>
  <special>
    <wavepaddles>
      <piston>
        <mkbound value="10"/>
        <waveorder value="2"/>
        <depth value="2.65"/>
        <waveheight value="0.55"/>
        <waveperiod value="6"/>
        <ramp value="2"/>
        <_gainstroke value="5"/>
        <awas_zsurf>
          <swl value="0"/>
          <gaugey value="0"/>
          <gaugex valuedp="5"/>
          <correction coefstroke="1.8" coefperiod="1" powerfunc="3"/>
        </awas_zsurf>
      </piston>
    </wavepaddles>
  </special>
</execution>"""


def xml(text):
    return etree.fromstring(text)


def test_piston_defaults_and_values():
    wp = parse_wavepaddles(xml(CIEM), Ctx("case.xml"))
    assert len(wp.pistons) == 1
    p = wp.pistons[0]
    assert (p.mkbound, p.waveorder, p.depth, p.waveheight, p.waveperiod, p.ramp) == (10, 2, 2.65, 0.55, 6.0, 2.0)
    # DualSPHysics defaults
    assert (p.start, p.duration, p.gainstroke, p.phase, p.pistondir) == (0.0, 0.0, 1.0, 0.0, (1.0, 0.0, 0.0))
    a = p.awas
    assert a.startawas is None and a.elevation == 2 and a.gaugedp == 0.1 and a.limitace == 2.0
    assert a.savedata == 0 and a.gaugezmin is None and a.coefmasslimit is None
    assert a.mass_limit_coef(True) == 0.4 and a.mass_limit_coef(False) == 0.5
    assert a.gauge_x_offset(dp=0.01) == pytest.approx(0.05)
    assert (a.coefstroke, a.coefperiod, a.powerfunc) == (1.8, 1.0, 3.0)
    c = p.awas_controller(dp=0.01)
    assert c.start_awas == pytest.approx(12.0) and c.gauge_x == pytest.approx(0.05)
    assert p.motion().amp2 == pytest.approx(0.04413, abs=1e-5)


def test_attribute_form_and_phase_units():
    p = parse_piston(xml('<piston mkbound="3" depth="1" waveheight="0.1" waveperiod="2" phase="0.5" '
                         'gainstroke="1.2"><pistondir x="2" y="0" z="0"/></piston>'))
    assert p.mkbound == 3 and p.phase_rad == pytest.approx(np.pi / 2) and p.pistondir == (1.0, 0.0, 0.0)
    assert p.motion().amp1 == pytest.approx(1.2 * 0.5 * p.facts().stroke)


def test_expressions_use_the_case_constants():
    p = parse_piston(xml('<piston><mkbound value="1"/><depth value="#Depth"/><waveheight value="0.3"/>'
                         '<waveperiod value="6"/></piston>'), Ctx("c.xml", {"Depth": 2.65}))
    assert p.depth == 2.65
    with pytest.raises(CaseError, match="newvarcte"):
        parse_piston(xml('<piston><mkbound value="1"/><depth value="#Depth"/><waveheight value="0.3"/>'
                         '<waveperiod value="6"/></piston>'))


def _err(text, **kw):
    with pytest.raises(CaseError) as ei:
        parse_wavepaddles(xml(text), Ctx("c.xml"), **kw)
    return ei.value


def test_missing_required_has_line():
    e = _err('<wavepaddles>\n<piston>\n<mkbound value="1"/>\n<depth value="1"/>\n<waveperiod value="2"/>\n'
             '</piston>\n</wavepaddles>')
    assert "waveheight" in e.message and e.line == 2 and e.file == "c.xml" and e.element == "piston"


def test_wave_the_paddle_cannot_make():
    # Miche: T = 2 s in 50 m -> L = 6.245 m, H_max = 0.887 m
    e = _err('<wavepaddles>\n<piston>\n<mkbound value="1"/>\n<depth value="50"/>\n<waveheight value="1.2"/>\n'
             '<waveperiod value="2"/>\n</piston>\n</wavepaddles>')
    assert "Miche" in e.message and e.line == 5 and e.element == "waveheight"
    e = _err('<wavepaddles><piston mkbound="1" depth="1" waveheight="0.85" waveperiod="20"/></wavepaddles>')
    assert "0.78" in e.message          # below Miche (0.889 m) but H/h = 0.85
    e = _err('<wavepaddles><piston mkbound="1" depth="1" waveheight="0.1" waveperiod="-2"/></wavepaddles>')
    assert "waveperiod" in e.message
    e = _err('<wavepaddles><piston mkbound="1" depth="1" waveheight="0.1" waveperiod="2" waveorder="3"/>'
             '</wavepaddles>')
    assert "waveorder" in e.message


def test_bad_elements():
    e = _err('<wavepaddles><piston mkbound="1" depth="1" waveheight="0.1" waveperiod="2">\n'
             '<wavehieght value="1"/></piston></wavepaddles>')
    assert "wavehieght" in e.message and e.line == 2
    # generators still missing are refused by name (flap, spectra, solitary and focused pistons are read now)
    with pytest.raises(NotSupportedError, match="flap_focused"):
        parse_wavepaddles(xml('<wavepaddles><flap_focused/></wavepaddles>'))
    e = _err('<wavepaddles><piston mkbound="1" depth="1" waveheight="0.1" waveperiod="2"/>'
             '<piston mkbound="1" depth="1" waveheight="0.1" waveperiod="2"/></wavepaddles>')
    assert "already" in e.message


def test_awas_errors():
    base = '<wavepaddles><piston mkbound="1" depth="1" waveheight="0.1" waveperiod="2" ramp="2" {dir}>' \
           '<awas_zsurf>\n{body}</awas_zsurf></piston></wavepaddles>'
    ok = '<swl value="0"/><gaugey value="0"/>'
    parse_wavepaddles(xml(base.format(dir="", body=ok)))
    e = _err(base.format(dir="", body='<gaugey value="0"/>'))
    assert "swl" in e.message
    e = _err(base.format(dir="", body=ok + '\n<startawas value="1"/>'))
    assert "ramp" in e.message and e.line == 3 and e.element == "startawas"
    e = _err(base.format(dir="", body=ok + '<gaugex value="0.1" valuedp="3"/>'))
    assert "only once" in e.message
    e = _err(base.format(dir="", body=ok + '<correction coefstroke="0.5" coefperiod="1"/>'))
    assert "coefstroke" in e.message
    e = _err(base.format(dir="", body=ok + '<elevation value="3"/>'))
    assert "elevation" in e.message
    pd = _err(base.format(dir="", body=ok).replace('<awas_zsurf>', '<pistondir x="0" y="1" z="0"/><awas_zsurf>'))
    assert "+x" in pd.message


def test_describe_mentions_facts():
    p = parse_wavepaddles(xml(CIEM)).pistons[0]
    s = describe(p)
    assert "L = 29.076" in s and "stroke S = 0.9626" in s and "Ursell" in s and "AWAS" in s
    assert "12 s" in s                     # default startawas = ramp end
    p2 = parse_piston(xml('<piston mkbound="1" depth="2.65" waveheight="0.6" waveperiod="6" waveorder="2"/>'))
    assert "WARNING" in describe(p2) and "Madsen" in describe(p2)


MOTION = """<casedef><motion>
  <objreal ref="10">
    <begin mov="1" start="0"/>
    <mvnull id="1"/>
  </objreal>
  <objreal ref="11">
    <begin mov="1" start="0.5" finish="20"/>
    <mvrect id="1" duration="2" next="2"><vel x="0.1" y="0" z="0"/></mvrect>
    <wait id="2" duration="1" next="3"/>
    <mvrectsinu id="3" duration="4" next="1" anglesunits="degrees">
      <freq x="0.5" y="0" z="0"/><ampl x="0.2" y="0" z="0"/><phase x="90" y="0" z="0"/>
    </mvrectsinu>
  </objreal>
</motion></casedef>"""


def test_motion_parse_and_chain():
    md = parse_motion(xml(MOTION), Ctx("c.xml"))
    refs = md.by_ref()
    assert set(refs) == {10, 11}
    o = refs[11]
    assert (o.begin_id, o.start, o.finish) == (1, 0.5, 20.0)
    seg3 = [s for s in o.segments if s.id == 3][0]
    assert seg3.phase[0] == pytest.approx(np.pi / 2)
    ch = o.chain()
    assert ch.displacement(2.5)[0] == pytest.approx(0.2)          # 2 s at 0.1 m/s
    assert ch.displacement(3.0)[0] == pytest.approx(0.2)          # waiting
    # sinusoid starting at phase 90 deg: d = A (sin(pi f s + pi/2) - 1)
    s = 1.0
    assert ch.displacement(3.5 + s)[0] == pytest.approx(0.2 + 0.2 * (np.cos(np.pi * s) - 1))
    assert np.all(refs[10].chain().displacement(5.0) == 0)


def test_paddle_must_move():
    wp = parse_wavepaddles(xml(CIEM), Ctx("c.xml"))
    check_paddles_move(wp, parse_motion(xml(MOTION)))
    md = parse_motion(xml(MOTION.replace('ref="10"', 'ref="12"')))
    with pytest.raises(CaseError, match="moving boundary"):
        check_paddles_move(wp, md)


def _merr(text, **kw):
    with pytest.raises(CaseError) as ei:
        parse_motion(xml(text), Ctx("c.xml"), **kw)
    return ei.value


def test_motion_errors():
    e = _merr('<motion><objreal ref="1"><begin mov="1"/>\n<mvspin id="1"/></objreal></motion>')
    assert "unknown motion type" in e.message and e.line == 2 and e.element == "mvspin"
    with pytest.raises(NotSupportedError):
        parse_motion(xml('<motion><objreal ref="1"><begin mov="1"/><mvpendulum id="1"/></objreal></motion>'))
    e = _merr('<motion><objreal ref="1"><begin mov="1"/><mvrot id="1"><vel ang="10"/></mvrot></objreal></motion>')
    assert "axisp1" in e.message           # a rotation needs its axis
    e = _merr('<motion><objreal ref="1"><begin mov="2"/><mvnull id="1"/></objreal></motion>')
    assert "mov" in e.message
    e = _merr('<motion><objreal ref="1"><begin mov="1"/>\n<wait id="1" duration="1" next="5"/></objreal></motion>')
    assert "next" in e.message and e.line == 2
    e = _merr('<motion><objreal ref="1"><begin mov="1"/><mvrect id="1" duration="1"/></objreal></motion>')
    assert "vel" in e.message
    e = _merr('<motion><objreal ref="1"><mvnull id="1"/></objreal></motion>')
    assert "begin" in e.message


def test_mvfile(tmp_path):
    (tmp_path / "mov.csv").write_text("time;x\n0;0\n1;0.5\n3;-0.5\n")
    text = ('<motion><objreal ref="1"><begin mov="1" start="0"/><mvfile id="1">'
            '<file name="mov.csv" fields="2" fieldtime="0" fieldx="1"/></mvfile></objreal></motion>')
    ch = parse_motion(xml(text), Ctx(tmp_path / "case.xml")).objects[0].chain()
    d, v = ch.state(2.0)
    assert d[0] == pytest.approx(0.0) and v[0] == pytest.approx(-0.5)
    (tmp_path / "bad.csv").write_text("time;x\n0;0\n1;0.5\n1;0.7\n")
    with pytest.raises(CaseError) as ei:
        parse_motion(xml(text.replace("mov.csv", "bad.csv")), Ctx(tmp_path / "case.xml"))
    assert "repeats with other values" in ei.value.message and ei.value.line == 4
    assert ei.value.file.endswith("bad.csv")
    (tmp_path / "back.csv").write_text("time;x\n0;0\n1;0.5\n0.5;0.7\n")
    with pytest.raises(CaseError) as ei:
        parse_motion(xml(text.replace("mov.csv", "back.csv")), Ctx(tmp_path / "case.xml"))
    assert "must not decrease" in ei.value.message and ei.value.line == 4
    with pytest.raises(CaseError, match="not found"):
        parse_motion(xml(text.replace("mov.csv", "none.csv")), Ctx(tmp_path / "case.xml"))


@pytest.mark.parametrize("tag", ["mvrectfile", "mvpredef"])
def test_mvfile_aliases_and_a_repeated_first_row(tmp_path, tag):
    # DualSPHysics's JMotion reads <mvrectfile> and <mvpredef> as <mvfile>; its 17_WaveRunup piston file
    # (Mov_piston.dat) starts with the row "0 0" twice, which adds nothing and must not stop the case
    (tmp_path / "mov.dat").write_text(" 0.0000\t  0.0000\n 0.0000\t  0.0000\n 1.0\t 0.5\n 3.0\t -0.5\n")
    text = (f'<motion><objreal ref="1"><begin mov="1" start="0"/><{tag} id="1" duration="15">'
            f'<file name="mov.dat" fields="2" fieldtime="0" fieldx="1"/></{tag}></objreal></motion>')
    ch = parse_motion(xml(text), Ctx(tmp_path / "case.xml")).objects[0].chain()
    d, v = ch.state(2.0)            # halfway between (1, 0.5) and (3, -0.5)
    assert d[0] == pytest.approx(0.0) and v[0] == pytest.approx(-0.5)
    d, v = ch.state(0.5)
    assert d[0] == pytest.approx(0.25) and v[0] == pytest.approx(0.5)
    e = _merr(f'<motion><objreal ref="1"><begin mov="1"/><{tag} id="1"/></objreal></motion>')
    assert f"<{tag}>" in e.message and "file" in e.message


def test_gencase_prints_the_wave_facts(tmp_path, monkeypatch):
    # the issue asks for the wave theory facts at gencase and at run start: k, L, celerity, stroke, Ursell. They come
    # from the typed case, not from reading back what gencase wrote
    from pathlib import Path

    from click.testing import CliRunner

    import sphcli.casedef.resolved
    from sphcli.cli import cli

    def no_read_back(*a, **k):
        raise AssertionError("gencase read its own output back")
    monkeypatch.setattr(sphcli.casedef.resolved, "load_resolved_case", no_read_back)
    case = Path(__file__).resolve().parents[1] / "cases" / "piston_flume" / "CasePistonFlume_Def.xml"
    r = CliRunner().invoke(cli, ["gencase", str(case), str(tmp_path / "out")])
    assert r.exit_code == 0, r.output
    # h 0.5 m, T 1.5 s: linear dispersion gives L = 2.8265 m (checked against the dispersion relation elsewhere)
    for text in ("L = 2.8264", "c = 1.884", "stroke S = 0.0924", "Ursell H L^2/h^3 = 6.39"):
        assert text in r.output
