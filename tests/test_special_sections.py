"""<execution><special>: sections sphcli does not read are refused by name (DualSPHysics's 09_WavesPiston
CasePistonDamping_REG has a <damping> zone that gencase once accepted and sph run silently left out; damping zones
are read now, tests/test_damping.py; <inout> stands for the sections still refused)."""
from __future__ import annotations

from pathlib import Path

import pytest

from sphcli.casedef import load_case_def
from sphcli.errors import CaseError, NotSupportedError

PISTON_CASE = Path(__file__).resolve().parents[1] / "cases" / "piston_flume" / "CasePistonFlume_Def.xml"

DAMPING = """<damping>
                <dampingzone>
                    <limitmin x="11" y="0" z="0" />
                    <limitmax x="15.5" y="0" z="0" />
                    <overlimit value="1" />
                    <redumax value="10" />
                </dampingzone>
            </damping>
            """


def _with_special_child(tmp_path, xml):
    text = PISTON_CASE.read_text()
    assert "<wavepaddles>" in text
    src = tmp_path / "Special_Def.xml"
    src.write_text(text.replace("<wavepaddles>", xml + "<wavepaddles>", 1))
    return src


INOUT = """<inout>
                <inoutzone />
            </inout>
            """


def test_inout_is_refused_by_name(tmp_path):
    src = _with_special_child(tmp_path, INOUT)
    with pytest.raises(NotSupportedError) as e:
        load_case_def(src)
    msg = str(e.value)
    assert "<inout>" in msg and "not supported" in msg
    line = next(n for n, t in enumerate(src.read_text().splitlines(), 1) if "<inout>" in t)
    assert f"Special_Def.xml:{line}" in msg


def test_misspelled_section_gets_did_you_mean(tmp_path):
    src = _with_special_child(tmp_path, "<gauge></gauge>\n")
    with pytest.raises(CaseError) as e:
        load_case_def(src)
    assert "unknown element <gauge> in <special>" in str(e.value) and "gauges" in str(e.value)


def test_commented_out_section_is_fine(tmp_path):
    src = _with_special_child(tmp_path, "<!-- " + DAMPING.replace("--", "") + " -->\n")
    assert load_case_def(src).wavepaddles is not None


def _with_mkorient(tmp_path, orient):
    old = '<mkconfig boundcount="240" fluidcount="9" />'
    text = PISTON_CASE.read_text()
    assert old in text
    src = tmp_path / "Orient_Def.xml"
    src.write_text(text.replace(old, '<mkconfig boundcount="240" fluidcount="9">'
                                     f'<mkorientfluid mk="0" orient="{orient}" /></mkconfig>'))
    return src


def test_mkorient_other_than_identity_is_refused_by_name(tmp_path):
    # GenCase's <mkorientfluid> under <mkconfig> was once accepted and never read; "Xyz" (the identity, what
    # DualSPHysics's 09_WavesPiston writes) is what sphcli generates, any other orientation is refused
    with pytest.raises(NotSupportedError) as e:
        load_case_def(_with_mkorient(tmp_path, "Yxz"))
    assert "<mkorientfluid orient=\"Yxz\">" in str(e.value) and "not supported" in str(e.value)
    assert load_case_def(_with_mkorient(tmp_path, "Xyz")).mkconfig.fluidcount == 9


def test_hash_and_underscore_parameter_keys_are_off(tmp_path):
    # DualSPHysics switches a parameter off with a leading '#' (its own examples do) or '_'; a misspelled key
    # without either is still an error
    text = PISTON_CASE.read_text()
    anchor = '<parameter key="TimeMax"'
    assert anchor in text
    src = tmp_path / "Keys_Def.xml"
    src.write_text(text.replace(anchor, '<parameter key="#Visco" value="nonsense" />\n'
                                        '<parameter key="_Shifting" value="3" />\n' + anchor, 1))
    assert load_case_def(src).parameters["Visco"] != "nonsense"
    src.write_text(text.replace(anchor, '<parameter key="Visko" value="0.1" />\n' + anchor, 1))
    with pytest.raises(CaseError, match="unknown parameter 'Visko'"):
        load_case_def(src)
