"""One-off converter (run by hand, never at test time): DualSPHysics's Part_0000.bi4 of its 2D dam break -> .npz.

Uses sphcli.io.bi4 (the project's JBinaryData reader) and keeps only what tests/test_gencase.py compares against:
ids, positions, densities, the case counts and constants. See PROVENANCE.md next to this file.

    python tests/data/casedef/make_dsph_dambreak2d_npz.py /work/shared/data/dualsphysics_dambreak2d/Part_0000.bi4
"""
import sys
from pathlib import Path

import numpy as np

from sphcli.io.bi4 import read_bi4


def main(src, dst):
    p = read_bi4(src)
    c, k = p.counts, p.constants
    np.savez_compressed(
        dst, idp=p.idp.astype(np.uint32), pos=p.pos.astype(np.float32), rhop=p.rhop.astype(np.float32),
        counts=np.array([c[n] for n in ("casenp", "casenfixed", "casenmoving", "casenfloat", "casenfluid")],
                        dtype=np.int64),
        consts=np.array([k[n] for n in ("dp", "h", "b", "rhop0", "gamma", "massbound", "massfluid")],
                        dtype=np.float64))
    print(c, k)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else Path(__file__).with_name("dsph_dambreak2d_part0000.npz"))
