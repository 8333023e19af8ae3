"""Prepare validation cases from the XML templates in ``cases/``: change dp, constants and parameters, run gencase.

The templates are ordinary DualSPHysics-style case files, so every validation case is also a case a user can run.
"""
from __future__ import annotations

from pathlib import Path

from lxml import etree

from sphcli.casedef import load_case_def
from sphcli.errors import UserError
from sphcli.gencase.build import gencase

GEOMETRY_SUFFIXES = {".stl", ".ply", ".obj", ".off", ".vtk", ".vtp", ".vtu", ".csv"}
CASES_DIR = Path(__file__).resolve().parents[2] / "cases"


def template(name: str) -> Path:
    """Path of ``cases/<folder>/<Case>_Def.xml`` for a folder name."""
    folder = CASES_DIR / name
    found = sorted(folder.glob("*_Def.xml"))
    if not found:
        raise UserError(f"validation template {folder}/*_Def.xml not found (run from a clone of sphcli)")
    return found[0]


def edit_case(src: Path, dst: Path, dp: float | None = None, constants: dict | None = None,
              parameters: dict | None = None, xml_edit=None) -> Path:
    """Copy a case XML with dp, ``constantsdef`` values and ``parameter`` values replaced."""
    tree = etree.parse(str(src))
    root = tree.getroot()
    if dp is not None:
        root.find("casedef/geometry/definition").set("dp", repr(float(dp)))
    cdef = root.find("casedef/constantsdef")
    for key, value in (constants or {}).items():
        el = cdef.find(key)
        if el is None:
            el = etree.SubElement(cdef, key)
        el.set("value", str(value))
        el.attrib.pop("auto", None)
    params = root.find("execution/parameters")
    for key, value in (parameters or {}).items():
        el = params.find(f"parameter[@key='{key}']")
        if el is None:
            el = etree.SubElement(params, "parameter", key=key)
        el.set("value", str(value))
    if xml_edit is not None:
        xml_edit(root)
    dst.parent.mkdir(parents=True, exist_ok=True)
    tree.write(str(dst), xml_declaration=True, encoding="UTF-8")
    return dst


def prepare(name: str, workdir: Path, tag: str, **edits) -> Path:
    """gencase of an edited template into ``workdir/tag``; returns that folder."""
    src = template(name)
    case_name = src.name[:-len("_Def.xml")]
    out = Path(workdir) / tag
    xml = edit_case(src, out / f"{case_name}_Def.xml", **edits)
    # geometry files the case draws (drawfilestl/vtk... paths are relative to the XML) go along with it
    import shutil
    for f in src.parent.iterdir():
        if f.is_file() and f.suffix.lower() in GEOMETRY_SUFFIXES:
            shutil.copy2(f, out / f.name)
    gencase(load_case_def(xml), out)
    return out
