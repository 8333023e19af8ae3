"""2D dam break (cases/dambreak2d, dp 0.04, 3 wall layers for both): the mDBC surge front stays within 5% of the DBC
front (mean relative difference over 0.4 <= T <= 2.5, the validation window of sphcli.validation.dambreak); both
errors against Koshizuka & Oka are printed."""
import math
import time

import numpy as np
from lxml import etree

from sphcli.run.runner import Run
from sphcli.validation.cases import prepare
from sphcli.validation.dambreak import G, L, T_MAX, front_error, front_series, load_reference

DP = 0.04


def _edit(root):
    special = root.find("execution/special")
    if special is not None:
        special.getparent().remove(special)
    tank = root.findall("casedef/geometry/commands/mainlist/drawbox")[-1]
    etree.SubElement(tank, "layers", vdp="0,1,2")


def _run(tmp_path, boundary):
    tmax = T_MAX / math.sqrt(2 * G / L) + 0.01
    out = prepare("dambreak2d", tmp_path, f"b{boundary}", dp=DP, xml_edit=_edit,
                  parameters={"TimeMax": tmax, "TimeOut": 0.01, "Boundary": boundary})
    run = Run(out, threads=1, progress=False, log=lambda *a: None)
    t0 = time.perf_counter()
    run.run()
    return run, front_series(out), time.perf_counter() - t0


def test_dambreak_mdbc_front_close_to_dbc(tmp_path):
    rd, sd, wd = _run(tmp_path, 1)
    rm, sm, wm = _run(tmp_path, 2)
    T = sd[:, 0] * math.sqrt(2 * G / L)
    sel = (T >= 0.4) & (T <= T_MAX)
    diff = float(np.mean(np.abs(sm[sel, 1] - sd[sel, 1]) / sd[sel, 1]))
    ko = load_reference()["Koshizuka & Oka 1996"]
    print(f"\ndambreak2d dp {DP}: {rd.sim.ntotal} particles; front mDBC vs DBC {100 * diff:.2f}%; vs Koshizuka & "
          f"Oka: DBC {100 * front_error(sd, ko):.1f}%, mDBC {100 * front_error(sm, ko):.1f}%; wall DBC {wd:.1f} s, "
          f"mDBC {wm:.1f} s; excluded DBC {rd.sim.ntotal - rd.sim.n}, mDBC {rm.sim.ntotal - rm.sim.n}")
    assert len(sd) == len(sm)
    assert diff < 0.05
