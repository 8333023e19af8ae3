"""Tables and plots for ``sph analyse``: simple delimited tables in, CSV + PNG out (atomic writes)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphcli.errors import UserError
from sphcli.io.atomic import atomic_path, atomic_write_text
from sphcli.measure.csvio import fmt, read_measure_csv


def write_table(path, names, cols, sep=";", precision=7):
    cols = [np.asarray(c, dtype=float).ravel() for c in cols]
    n = len(cols[0])
    lines = [sep.join(names)] + [sep.join(fmt(c[i], precision) for c in cols) for i in range(n)]
    atomic_write_text(path, "\n".join(lines) + "\n")


def read_table(path, need=()):
    """A header row of names then numeric rows (';' or ','). Returns dict name -> array."""
    path = Path(path)
    if not path.is_file():
        raise UserError("table not found", file=str(path))
    rows = [(i + 1, l) for i, l in enumerate(path.read_text().splitlines())
            if l.strip() and not l.lstrip().startswith("#")]
    if not rows:
        raise UserError("empty table", file=str(path))
    sep = ";" if ";" in rows[0][1] else ","
    names = [h.strip().split(" [")[0].lower() for h in rows[0][1].split(sep)]
    data = []
    for ln, l in rows[1:]:
        cells = l.split(sep)
        if len(cells) != len(names):
            raise UserError(f"expected {len(names)} values, found {len(cells)}", file=str(path), line=ln)
        try:
            data.append([float(c) for c in cells])
        except ValueError:
            raise UserError(f"non-numeric value in {l.strip()[:60]!r}", file=str(path), line=ln) from None
    arr = np.array(data, dtype=float).reshape(len(data), len(names))
    out = {n: arr[:, k] for k, n in enumerate(names)}
    for n in need:
        if n not in out:
            raise UserError(f"table needs a column {n!r} (has {', '.join(names)})", file=str(path))
    return out


def vel_columns(path):
    """A measure CSV of Vel: (csv, points (m,3), u (nt,m), w (nt,m))."""
    c = read_measure_csv(path)
    if not c.columns or ".x" not in c.columns[0]:
        raise UserError("expected a velocity CSV (columns Vel_0.x, Vel_0.y, Vel_0.z, ...)", file=str(path))
    if not c.positions:
        raise UserError("the CSV has no point-position header row", file=str(path))
    pts = np.column_stack([c.positions["x"], c.positions["y"], c.positions["z"]])
    return c, pts, c.data[:, 0::3], c.data[:, 2::3]


def group_by_x(pts):
    xs = np.unique(np.round(pts[:, 0], 9))
    return xs, [np.nonzero(np.abs(pts[:, 0] - x) < 1e-8)[0] for x in xs]


def plt_figure(*args, **kw):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt, plt.subplots(*args, **kw)


def save_png(fig, path):
    import matplotlib.pyplot as plt
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
