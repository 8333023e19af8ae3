"""DualSPHysics .bi4 reader: real DualSPHysics 5.4 output (tests/data/dualsphysics_dambreak2d, Dominguez et al. 2022)."""
from pathlib import Path

import numpy as np
import pytest

from sphcli.io.bi4 import open_parts, read_bi4, read_head
from sphcli.errors import UserError
from sphcli.io.partio import TYPE_FLUID, part_path, write_particles

DATA = Path(__file__).parent / "data" / "dualsphysics_dambreak2d"


def test_read_part_constants_counts():
    d = read_bi4(DATA / "Part_0030.bi4")
    assert d.part == 30 and d.step == 9500
    assert d.time == pytest.approx(0.3000047520391506)
    assert d.n == 21001
    assert d.counts == dict(casenp=21001, casenfixed=1001, casenmoving=0, casenfloat=0, casenfluid=20000)
    c = d.constants
    # the processed case XML says h = 0.014142135624, B = 1115537.1429, mass 0.1 (float32 in the file)
    assert c["dp"] == pytest.approx(0.01)
    assert c["h"] == pytest.approx(0.014142135624, rel=1e-7)
    assert c["b"] == pytest.approx(1115537.1429, rel=1e-7)
    assert c["massfluid"] == pytest.approx(0.1, rel=1e-7) and c["rhop0"] == 1000.0 and c["gamma"] == 7.0
    assert c["data2d"] is True
    assert np.all(np.diff(d.idp.astype(np.int64)) > 0)          # sorted by id
    assert (d.type == TYPE_FLUID).sum() == 20000
    assert [(b.mk, b.type, b.begin, b.count) for b in d.mkblocks] == [(10, 0, 0, 1001), (1, 3, 1001, 20000)]
    assert np.all(d.mk[d.idp < 1001] == 10) and np.all(d.mk[d.idp >= 1001] == 1)
    # t = 0: fluid column 0..1 x 0..2 (the lattice nodes on the floor and left wall became boundary)
    d0 = read_bi4(DATA / "Part_0000.bi4")
    fl = d0.pos[d0.type == TYPE_FLUID]
    assert fl[:, 0].min() == pytest.approx(0.01) and fl[:, 2].max() == pytest.approx(2.0)
    assert np.allclose(d0.pos[:, 1], 0.0)


def test_head_file():
    vals, blocks = read_head(DATA / "Part_Head.ibi4")
    assert vals["CaseName"] == "CaseDambreakVal2D"
    assert len(blocks) == 2 and blocks[1].begin == 1001


def test_open_parts_both_formats(tmp_path):
    pairs = open_parts(DATA)
    assert [k for k, _ in pairs] == [0, 30, 50]
    assert open_parts(DATA, first=10, last=40)[0][0] == 30
    d = pairs[1][1]()
    write_particles(part_path(tmp_path, 30), d)
    p2 = open_parts(tmp_path)
    assert [k for k, _ in p2] == [30]
    e = p2[0][1]()
    assert np.allclose(e.pos, d.pos) and e.counts == d.counts
    with pytest.raises(UserError, match="no part in the range"):
        open_parts(DATA, first=60)
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match="no part files"):
        open_parts(tmp_path / "empty")


@pytest.mark.parametrize("cut", [10, 64, 200, 5000])
def test_malformed_file_names_file_and_offset(tmp_path, cut):
    raw = (DATA / "Part_0030.bi4").read_bytes()
    bad = tmp_path / "Part_0001.bi4"
    bad.write_bytes(raw[:cut])
    with pytest.raises(UserError) as e:
        read_bi4(bad)
    msg = str(e.value)
    assert "Part_0001.bi4" in msg and "offset" in msg


def test_corrupt_marker(tmp_path):
    raw = bytearray((DATA / "Part_0030.bi4").read_bytes())
    raw[72:78] = b"XXXXXX"            # inside the "\nITEM\n" marker of the root item
    bad = tmp_path / "Part_0002.bi4"
    bad.write_bytes(bytes(raw))
    with pytest.raises(UserError, match=r"offset \d+"):
        read_bi4(bad)


def test_a_part_file_is_written_in_id_order_block_by_block(tmp_path, monkeypatch):
    """write_particles sorts by id through blocks of WRITE_BLOCK rows (no full-size copies: the part write was a
    run's memory peak). With blocks of 997 rows, the 21 001 particles of DualSPHysics's part, shuffled as the
    solver's cell order leaves them, come back in id order with their own positions, velocities (float32) and
    densities, and the checksums hold (read_particles verifies them)."""
    from sphcli.io import partio
    from sphcli.io.partio import read_particles
    d = read_bi4(DATA / "Part_0030.bi4")
    shuffle = np.random.default_rng(1).permutation(d.n)
    d.idp, d.pos, d.vel, d.rhop = d.idp[shuffle], d.pos[shuffle], d.vel[shuffle], d.rhop[shuffle]
    monkeypatch.setattr(partio, "WRITE_BLOCK", 997)
    write_particles(part_path(tmp_path, 1), d)
    e = read_particles(part_path(tmp_path, 1))
    back = np.argsort(d.idp)
    assert np.array_equal(e.idp, d.idp[back])
    assert np.array_equal(e.pos, d.pos[back])
    assert np.array_equal(e.vel, d.vel[back].astype(np.float32))
    assert np.array_equal(e.rhop, d.rhop[back].astype(np.float32))


def test_the_id_order_of_a_part_write_is_numpys_stable_argsort():
    """partio.id_order (int32, 4 B per id instead of np.argsort's 8): unique ids with gaps (excluded particles) in
    any order give np.argsort's order; ids that repeat, are negative or sparse fall back to np.argsort itself."""
    from sphcli.io.partio import id_order
    rng = np.random.default_rng(5)
    for n in (0, 1, 7, 1000):
        ids = rng.permutation(n + n // 3)[:n].astype(np.uint32)          # gaps: a third of the ids are gone
        got = id_order(ids)
        assert got.dtype == (np.int32 if n else np.int64) and np.array_equal(got, np.argsort(ids, kind="stable"))
    for ids in (np.array([3, 1, 3, 0]), np.array([-1, 2, 0]), np.array([10 ** 9, 0])):
        assert np.array_equal(id_order(ids), np.argsort(ids, kind="stable"))
