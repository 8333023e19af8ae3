"""In-run gauges (sphcli.measure.inrun.InRunGauges) on synthetic particle arrays."""
import math
import time
import numpy as np
import pytest
from lxml import etree

from sphcli.casedef.gauges import parse_gauges
from sphcli.casedef.xmlutil import Ctx
from sphcli.errors import CaseError, NotSupportedError, UserError
from sphcli.measure.inrun import InRunGauges
from synthetic_particles import lattice_2d

XML = """<gauges>
  <default><computedt value="0.1"/><output value="true"/><outputdt value="0"/></default>
  <swl name="x05"><point0 x="0.5" y="0" z="-0.05"/><point2 x="0.5" y="0" z="0.8"/>
       <pointdp coefdp="0.5"/><masslimit coef="0.5"/></swl>
  <swl name="front"><computedt value="0.05"/><point0 x="-0.05" y="0" z="0.1"/><point2 x="2" y="0" z="0.1"/>
       <pointdp coefdp="0.5"/><masslimit coef="0.5"/></swl>
  <velocity name="v1"><point x="0.4" y="0" z="0.2"/></velocity>
  <maxz name="mz"><point0 x="0.3" y="0" z="0"/><height value="1"/><distlimit coefdp="1"/></maxz>
</gauges>"""


def make(tmp_path, xml=XML):
    d, surf = lattice_2d(lx=1.0, lz=0.5, dp=0.02)
    c = dict(d.constants, timeout=0.1, timemax=1.0)
    return InRunGauges.from_spec(spec(xml), c, tmp_path), d, surf


def spec(xml, file="c.xml"):
    return parse_gauges(etree.fromstring(xml), Ctx(file))


def shuffled(d, vel):
    rng = np.random.default_rng(1)
    p = rng.permutation(d.n)
    return d.pos[p], vel[p], d.rhop[p], np.ones(d.n, bool)


def test_none_without_element(tmp_path):
    assert parse_gauges(None) is None
    assert parse_gauges(etree.fromstring("<special><wavepaddles/></special>")) is None
    assert InRunGauges.from_spec(None, {"dp": 0.01, "h": 0.014, "massfluid": 0.1}, tmp_path) is None


def test_swl_vel_maxz_values_and_csv(tmp_path):
    g, d, surf = make(tmp_path)
    vel = np.zeros((d.n, 3))
    vel[:, 0] = 0.3 + 0.5 * d.pos[:, 2]          # linear in z: interpolates exactly at the lattice-symmetric point
    assert g.next_time() == 0.0
    g.sample(0.0, *shuffled(d, vel))
    g.flush()
    swl = np.loadtxt(tmp_path / "GaugesSWL_x05.csv", delimiter=";", skiprows=1, ndmin=2)
    assert abs(swl[0, 3] - surf) < 0.02 / 10                  # flat surface within dp/10 (coef 0.5)
    front = np.loadtxt(tmp_path / "GaugesSWL_front.csv", delimiter=";", skiprows=1, ndmin=2)
    assert abs(front[0, 1] - (1.0 + 0.01)) < 0.02 / 10        # lattice ends at x = 1 (+ dp/2)
    v = np.loadtxt(tmp_path / "GaugesVel_v1.csv", delimiter=";", skiprows=1, ndmin=2)
    assert v[0, 1] == pytest.approx(0.3 + 0.5 * 0.2, abs=1e-6)
    mz = np.loadtxt(tmp_path / "GaugesMaxZ_mz.csv", delimiter=";", skiprows=1, ndmin=2)
    assert mz[0, 1] == pytest.approx(0.5)
    head = (tmp_path / "GaugesSWL_x05.csv").read_text().splitlines()[0]
    assert head.startswith("time [s];swlx [m];swly [m];swlz [m]")


def test_schedule_and_truncate(tmp_path):
    g, d, surf = make(tmp_path)
    arrs = shuffled(d, np.zeros((d.n, 3)))
    t, dt, n = 0.0, 0.013, 0
    while t <= 0.5:
        if t >= g.next_time():
            g.sample(t, *arrs)
            n += 1
        t += dt
    g.flush()
    f = np.loadtxt(tmp_path / "GaugesSWL_front.csv", delimiter=";", skiprows=1, ndmin=2)
    x = np.loadtxt(tmp_path / "GaugesSWL_x05.csv", delimiter=";", skiprows=1, ndmin=2)
    # computedt 0.05 and 0.1: one sample at the first step at or after each multiple
    assert len(f) == 10 and len(x) == 5        # steps end at t = 0.494
    assert np.all(np.diff(np.floor(f[:, 0] / 0.05 + 1e-6)) == 1)
    # resume at t = 0.3: a fresh object reloads what was written and continues after 0.3
    g2, _, _ = make(tmp_path)
    g2.truncate_after(0.3)
    assert 0.3 < g2.next_time() <= 0.35 + 1e-9
    g2.flush()
    f2 = np.loadtxt(tmp_path / "GaugesSWL_front.csv", delimiter=";", skiprows=1, ndmin=2)
    assert np.all(f2[:, 0] <= 0.3 + 1e-9) and len(f2) == np.sum(f[:, 0] <= 0.3)


def _sample_until(g, arrs, t, t_end, dt, flush_every):
    """Step from t to t_end, sampling when due and flushing every ``flush_every`` steps (as at each part)."""
    k = 0
    while t <= t_end:
        if t >= g.next_time():
            g.sample(t, *arrs)
        k += 1
        if k % flush_every == 0:
            g.flush()
        t += dt
    g.flush()
    return t


def test_flushes_append_and_a_resume_drops_a_partial_last_row(tmp_path):
    """Each flush appends the rows sampled since the last one (it rewrote every gauge's whole file, 0.3-0.5 s per part
    for the CIEM case's 337 gauges): the files equal one flush at the end, byte for byte. A run killed while
    appending leaves half a row; the resume drops it with the rows after its time, and the continued record equals
    the straight one."""
    d, _ = lattice_2d(lx=1.0, lz=0.5, dp=0.02)
    arrs = shuffled(d, np.zeros((d.n, 3)))
    once, parts, resumed = tmp_path / "once", tmp_path / "parts", tmp_path / "resumed"
    for folder, every in ((once, 10 ** 6), (parts, 7), (resumed, 7)):
        folder.mkdir()
        g, _, _ = make(folder)
        _sample_until(g, arrs, 0.0, 0.5 if folder != resumed else 0.3, 0.013, every)
    names = sorted(p.name for p in once.glob("*.csv"))
    assert len(names) == 4
    for name in names:
        assert (parts / name).read_text() == (once / name).read_text()
    for name in names:                          # the kill, in the middle of an append
        with open(resumed / name, "a") as f:
            f.write("0.29;0.4")                 # (its time is before the restart: only its length tells)
    g, _, _ = make(resumed)
    g.truncate_after(0.3)
    t = 0.0
    while t <= 0.3:
        t += 0.013
    _sample_until(g, arrs, t, 0.5, 0.013, 7)
    for name in names:
        assert (resumed / name).read_text() == (once / name).read_text(), name


def test_a_damaged_row_inside_a_gauge_file_is_one_error(tmp_path):
    g, d, _ = make(tmp_path)
    g.sample(0.0, *shuffled(d, np.zeros((d.n, 3))))
    g.sample(0.1, *shuffled(d, np.zeros((d.n, 3))))
    g.flush()
    path = tmp_path / "GaugesSWL_x05.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join([lines[0], "garbage"] + lines[1:]) + "\n")
    with pytest.raises(UserError, match="GaugesSWL_x05.csv.*|line 2"):
        make(tmp_path)[0].truncate_after(0.1)


def test_xml_errors(tmp_path):
    with pytest.raises(NotSupportedError):
        make(tmp_path, "<gauges><force name='f'><mkbound value='10'/></force></gauges>")
    with pytest.raises(CaseError, match="same point"):
        make(tmp_path, "<gauges><swl name='a'><point0 x='1' y='0' z='0'/><point2 x='1' y='0' z='0'/></swl></gauges>")
    with pytest.raises(CaseError, match="number"):
        make(tmp_path, "<gauges><velocity name='v'><point x='a' y='0' z='0'/></velocity></gauges>")


@pytest.mark.parametrize("body, message, line", [
    ("<swl name='a'>\n<point0 x='0' y='0' z='0'/><pont2 x='0' y='0' z='1'/></swl>", "'point2'", 2),
    ("<swl name='a'><point0 x='0' y='0' z='0'/>\n<point2 x='0' y='0' z='1'/>\n<pointdp coefdp='-1'/></swl>",
     "pointdp must be positive", 3),
    ("<swl name='a'><point0 x='0' y='0' z='0'/><point2 x='0' y='0' z='1'/></swl>\n<swl name='a'>"
     "<point0 x='1' y='0' z='0'/><point2 x='1' y='0' z='1'/></swl>", "duplicate gauge name", 2),
    ("<velocity name='v'>\n<point x='0' y='0' z='nan'/></velocity>", "finite", 2),
    ("<maxz name='m'><point0 x='0' y='0' z='0'/></maxz>", "height", 1),
    ("<default>\n<output value='maybe'/></default>", "true or false", 2),
    ("\n<swll name='a'/>", "'swl'", 2),
])
def test_xml_errors_name_file_and_line(body, message, line):
    with pytest.raises(CaseError, match=message) as ei:
        spec(f"<gauges>{body}</gauges>", file="Case_Def.xml")
    assert ei.value.file == "Case_Def.xml" and ei.value.line == line, str(ei.value)


def test_typed_spec_inherits_timing():
    s = spec("<gauges><default><computedt value='0.1'/><output value='true'/></default>"
             "<swl name='a'><computedt value='0.05'/><point0 x='0' y='0' z='0'/><point2 x='0' y='0' z='1'/>"
             "<pointdp value='0.01'/><masslimit coef='0.3'/></swl><maxz name='m'><point0 x='1' y='0' z='0'/>"
             "<height value='2'/></maxz></gauges>")
    a, m = s.gauges
    assert s.default.computedt == 0.1 and s.default.output is True and s.default.outputdt is None
    assert a.timing.computedt == 0.05 and a.timing.output is None and a.step(0.02) == 0.01
    assert a.mass_limit(0.4, True) == pytest.approx(0.12) and m.distlimit(0.02) == 0.02 and m.height == 2.0


def test_output_default_false_like_dualsphysics(tmp_path):
    g, d, _ = make(tmp_path, "<gauges><velocity name='v'><point x='0.4' y='0' z='0.2'/></velocity></gauges>")
    g.sample(0.0, *shuffled(d, np.zeros((d.n, 3))))
    assert g.flush() == [] and not list(tmp_path.glob("Gauges*"))


def test_80_gauges_on_300k_particles(tmp_path):
    """A 40 Hz line of 80 SWL gauges (dp/2 samples over 1.3 m) on 300 k particles finds the flat surface (z = 0.995
    m within 5 mm). The time per sample is printed, not asserted (speed is measured by
    benchmarks on a quiet machine; it was 0.1-0.5 s per sample here, against about a second per solver step on
    300 k particles)."""
    dp = 0.01
    nx, nz = 3000, 100
    xs = np.arange(nx) * dp
    zs = np.arange(nz) * dp
    zz, xx = np.meshgrid(zs, xs, indexing="ij")
    pos = np.column_stack([xx.ravel(), np.zeros(xx.size), zz.ravel()])
    n = len(pos)
    gl = "".join(f"<swl name='g{i}'><point0 x='{1 + 0.35 * i}' y='0' z='-0.1'/><point2 x='{1 + 0.35 * i}' y='0' "
                 f"z='1.2'/><pointdp coefdp='0.5'/></swl>" for i in range(80))
    xml = f"<gauges><default><computedt value='0.025'/></default>{gl}</gauges>"
    c = dict(dp=dp, h=1.4142 * dp, massfluid=0.1, data2d=True)
    g = InRunGauges.from_spec(spec(xml), c, tmp_path)
    args = (pos, np.zeros((n, 3)), np.full(n, 1000.0), np.ones(n, bool))
    g.sample(0.0, *args)                               # compile / warm up
    t0 = time.perf_counter()
    for k in range(1, 4):
        g.sample(0.025 * k, *args)
    per = (time.perf_counter() - t0) / 3
    print(f"in-run gauges: {per * 1e3:.1f} ms per sample")
    z = np.array(g.gauges[5].rows)[:, 2]
    assert np.all(np.abs(z - 0.995) < 0.005)


PERIODIC_XML = """<gauges>
  <default><computedt value="0.1"/><output value="true"/><outputdt value="0"/></default>
  <swl name="edge"><point0 x="0.0" y="0" z="-0.05"/><point2 x="0.0" y="0" z="0.8"/>
       <pointdp coefdp="0.5"/><masslimit coef="0.5"/></swl>
  <swl name="mid"><point0 x="0.5" y="0" z="-0.05"/><point2 x="0.5" y="0" z="0.8"/>
       <pointdp coefdp="0.5"/><masslimit coef="0.5"/></swl>
  <velocity name="vedge"><point x="0.0" y="0" z="0.2"/></velocity>
</gauges>"""


@pytest.mark.parametrize("periodic", [True, False])
def test_gauges_see_across_a_periodic_side(tmp_path, periodic):
    """A channel periodic in x (nodes x = 0 .. 0.98, dp 0.02: period 1.0 m from x = -0.01, DualSPHysics's extent
    plus dp). A gauge on the first column must see the last columns across the side: its surface is the middle's, and
    u = sin(2 pi x / L) interpolates to 0 there. Without the period (a run that is not periodic) the same gauge sees
    half a kernel: the surface comes out lower and u positive; the test checks both, so it can fail."""
    d, surf = lattice_2d(lx=0.98, lz=0.5, dp=0.02)
    c = dict(d.constants, timeout=0.1, timemax=1.0)
    if periodic:
        c.update(periodic_lo=(-0.01, 0.0, 0.0), period=(1.0, 0.0, 0.0))
    g = InRunGauges.from_spec(spec(PERIODIC_XML), c, tmp_path)
    vel = np.zeros((d.n, 3))
    vel[:, 0] = np.sin(2 * np.pi * d.pos[:, 0] / 1.0)
    g.sample(0.0, *shuffled(d, vel))
    g.flush()
    edge = np.loadtxt(tmp_path / "GaugesSWL_edge.csv", delimiter=";", skiprows=1, ndmin=2)[0, 3]
    mid = np.loadtxt(tmp_path / "GaugesSWL_mid.csv", delimiter=";", skiprows=1, ndmin=2)[0, 3]
    u = np.loadtxt(tmp_path / "GaugesVel_vedge.csv", delimiter=";", skiprows=1, ndmin=2)[0, 1]
    if periodic:
        assert edge == pytest.approx(mid, abs=1e-9) and abs(mid - surf) < 0.02 / 10
        assert abs(u) < 1e-6
    else:
        assert edge < mid - 0.002 and u > 0.02        # one-sided: 0.04 from the side x > 0 only
