"""MeasureTool-layout CSV files: write them atomically, read them back (ours and DualSPHysics's).

Layout (one file per variable, one row per part)::

     ;PosX [m]:;0.2;0.4            (scalar variables: three rows PosX, PosY, PosZ)
     ;PosY [m]:;0;0
     ;PosZ [m]:;0.2;0.2
    Part;Time [s];Press_0 [Pa];Press_1 [Pa]
    0;0;17657.8;17657.8

Vector variables have one row `` ;Pos X/Y/Z [m]:;x0;y0;z0;x1;...`` and columns ``Vel_0.x [m/s]`` etc.
The separator is ``;`` by default (``,`` with ``--csvsep comma``). Numbers use ``%.{precision}g``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphcli.errors import UserError
from sphcli.io.atomic import atomic_write_text

SEPS = {"semicolon": ";", "comma": ",", ";": ";", ",": ","}


def sep_of(name: str) -> str:
    try:
        return SEPS[name]
    except KeyError:
        raise UserError(f"--csvsep must be semicolon or comma, got {name!r}") from None


def numbers_row(line: str, ncol: int, sep: str = ";") -> list[float] | None:
    """The ``ncol`` numbers of a CSV row, or None when the row has another count or a non-number (a row cut short
    by a run killed while appending to its file)."""
    try:
        vals = [float(x) for x in line.split(sep)]
    except ValueError:
        return None
    return vals if len(vals) == ncol else None


def fmt(v, precision=6) -> str:
    v = float(v)
    if v != v:
        return "nan"
    s = f"{v:.{precision}g}"
    return "0" if s == "-0" else s


def write_measure_csv(path, header_rows, columns, parts, times, data, sep=";", precision=6, first_cols=("Part", "Time [s]")):
    """header_rows: list of (label, values); columns: names; data: (nrows, ncols)."""
    lines = []
    for label, vals in header_rows:
        lines.append(sep.join([" ", label] + [fmt(v, precision) for v in vals]))
    lines.append(sep.join(list(first_cols) + list(columns)))
    data = np.asarray(data, dtype=float).reshape(len(times), -1)
    for k, (p, t) in enumerate(zip(parts, times)):
        row = ([str(int(p))] if p is not None else []) + [fmt(t, max(precision, 6))]
        row += [fmt(v, precision) for v in data[k]]
        lines.append(sep.join(row))
    atomic_write_text(path, "\n".join(lines) + "\n")


@dataclass
class MeasureCSV:
    path: Path
    columns: list
    parts: np.ndarray
    time: np.ndarray
    data: np.ndarray                       # (nrows, ncols) without Part/Time
    positions: dict = field(default_factory=dict)   # 'x','y','z' ('zmin','zmax' of gauge lines) -> array per point

    def column(self, name_or_index):
        if isinstance(name_or_index, int):
            return self.data[:, name_or_index]
        for k, c in enumerate(self.columns):
            if c == name_or_index or c.split(" [")[0] == name_or_index:
                return self.data[:, k]
        raise UserError(f"column {name_or_index!r} not in the file (columns: {', '.join(self.columns[:8])}...)",
                        file=str(self.path))


def read_measure_csv(path) -> MeasureCSV:
    """Read a MeasureTool / sphcli CSV (semicolon or comma). Missing file or bad rows -> UserError with the line."""
    path = Path(path)
    if not path.is_file():
        raise UserError("CSV file not found", file=str(path))
    text = path.read_text(errors="replace").splitlines()
    sep = ";" if any(";" in l for l in text[:10]) else ","
    pos, columns, rows, parts, times, has_part = {}, None, [], [], [], False
    for ln, line in enumerate(text, 1):
        if not line.strip():
            continue
        cells = [c.strip() for c in line.split(sep)]
        if columns is None:
            if cells[0] == "" and len(cells) > 1:         # position header row
                label = cells[1].lower().replace(" ", "")
                vals = np.array([float(c) for c in cells[2:] if c != ""])
                if label.startswith("posx/y/z"):
                    pos["x"], pos["y"], pos["z"] = vals[0::3], vals[1::3], vals[2::3]
                elif label.startswith("poszmin") or label.startswith("poszmax"):
                    pos[label[3:7]] = vals                  # an elevation gauge's line: 'zmin', 'zmax'
                elif label.startswith("posx") or label.startswith("posy") or label.startswith("posz"):
                    pos[label[3]] = vals
                continue
            if cells[0].lower().startswith("part") or cells[0].lower().startswith("time"):
                has_part = cells[0].lower().startswith("part")
                columns = cells[2:] if has_part else cells[1:]
                continue
            raise UserError(f"expected a header row starting with Part or Time, found {line[:40]!r}",
                            file=str(path), line=ln)
        try:
            vals = [float(c) for c in cells if c != ""]
        except ValueError:
            raise UserError(f"non-numeric value in row {line[:60]!r}", file=str(path), line=ln) from None
        need = len(columns) + (2 if has_part else 1)
        if len(vals) != need:
            raise UserError(f"row has {len(vals)} values, the header has {need} columns", file=str(path), line=ln)
        if has_part:
            parts.append(int(vals[0]))
            vals = vals[1:]
        times.append(vals[0])
        rows.append(vals[1:])
    if columns is None:
        raise UserError("no header row (Part;Time [s];...)", file=str(path))
    return MeasureCSV(path, columns, np.array(parts, dtype=int), np.array(times),
                      np.array(rows, dtype=float).reshape(len(rows), len(columns)), pos)
