"""lxml helpers shared by the case model: parsing with line numbers, typed attributes, ``#expr`` values, errors.

Every error names the file, the element's source line (``element.sourceline``) and the element, via
:class:`sphcli.errors.CaseError`. DualSPHysics's convention that an element whose name starts with ``_`` is commented
out (``<_hdp value="2"/>``) is applied by :func:`children`.
"""
from __future__ import annotations

import difflib
import math
from pathlib import Path

from lxml import etree

from sphcli.errors import CaseError, UserError
from sphcli.casedef.expr import ExprError, evaluate


#: 'warning: ...' lines of files read leniently, per file path, until a :class:`Ctx` of that file takes them
_PARSE_WARNINGS: dict[str, list[str]] = {}


def _tinyxml_repairs(text: str) -> tuple[str, dict[str, int]]:
    """Repair, in place and keeping every line where it was, the three defects DualSPHysics's own example XMLs have
    that its TinyXML parser reads and a conforming parser refuses: an ``<?xml?>`` declaration after a comment, ``--``
    inside a comment, an unescaped ``<`` in an attribute value. Returns the text and {defect: first line}.

    Why a pre-pass and not lxml's recover mode: recovery guesses (it may drop an element or an attribute in silence);
    these three repairs change no element and no attribute, so the file reads as TinyXML reads it."""
    out: list[str] = []
    fixes: dict[str, int] = {}
    i, n, line = 0, len(text), 1
    seen_markup = False

    def fix(kind):
        fixes.setdefault(kind, line)

    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
        if c != "<":
            out.append(c)
            i += 1
            continue
        if text.startswith("<!--", i):
            end = text.find("-->", i + 4)
            if end < 0:
                out.append(text[i:])
                break
            body = text[i + 4:end]
            if "--" in body or body.endswith("-"):
                fix("'--' inside a comment")
                body = body.replace("--", "- ")
                if body.endswith("-"):
                    body = body[:-1] + " "
            out.append("<!--" + body + "-->")
            line += body.count("\n")
            i = end + 3
            seen_markup = True
            continue
        if text.startswith("<?xml", i) and seen_markup:
            end = text.find("?>", i)
            if end >= 0:
                fix("an XML declaration after a comment")
                decl = text[i:end + 2]
                out.append("".join(ch if ch == "\n" else " " for ch in decl))
                line += decl.count("\n")
                i = end + 2
                continue
        if text.startswith("<![CDATA[", i) or text.startswith("<?", i) or text.startswith("<!", i):
            close = "]]>" if text.startswith("<![CDATA[", i) else ("?>" if text[i + 1] == "?" else ">")
            end = text.find(close, i)
            end = n if end < 0 else end + len(close)
            out.append(text[i:end])
            line += text[i:end].count("\n")
            i = end
            seen_markup = True
            continue
        # a tag: copy it, escaping '<' and '>' inside quoted attribute values
        seen_markup = True
        out.append(c)
        i += 1
        quote = None
        while i < n:
            c = text[i]
            if c == "\n":
                line += 1
            if quote:
                if c == quote:
                    quote = None
                elif c == "<":
                    fix("an unescaped '<' in an attribute value")
                    c = "&lt;"
            elif c in "\"'":
                quote = c
            elif c == ">":
                out.append(c)
                i += 1
                break
            out.append(c)
            i += 1
    return "".join(out), fixes


def parse_xml(path) -> etree._ElementTree:
    """Parse a case XML with line numbers. A file that is not well-formed only through the defects TinyXML (the
    parser of DualSPHysics) accepts is read after :func:`_tinyxml_repairs`, with one ``warning:`` line naming the
    file, the line of each defect and what was wrong (handed to the file's :class:`Ctx`: ``Ctx.warnings``)."""
    path = Path(path)
    if not path.exists():
        raise UserError(f"case file not found: {path}")
    if path.is_dir():
        raise UserError(f"expected a case XML file, got a folder: {path}")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror}") from None
    parser = etree.XMLParser(remove_blank_text=False, resolve_entities=False, no_network=True)
    _PARSE_WARNINGS.pop(str(path), None)
    try:
        root = etree.fromstring(data, parser, base_url=str(path))
    except etree.XMLSyntaxError as exc:
        root = _lenient(data, parser, path)
        if root is None:
            line = exc.lineno if exc.lineno else None
            msg = exc.msg or str(exc)
            # lxml appends ", line N, column M" to its message; we report the line ourselves.
            msg = msg.split(", line ")[0]
            raise CaseError(f"malformed XML: {msg}", file=str(path), line=line) from None
    return etree.ElementTree(root)


def _lenient(data: bytes, parser, path: Path):
    """The root of ``data`` read after the TinyXML repairs, or None when they do not make it well-formed."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return None
    fixed, fixes = _tinyxml_repairs(text)
    if not fixes:
        return None
    try:
        root = etree.fromstring(fixed.encode("utf-8"), parser, base_url=str(path))
    except (etree.XMLSyntaxError, ValueError):
        return None
    what = "; ".join(f"{kind} (line {ln})" for kind, ln in sorted(fixes.items(), key=lambda kv: kv[1]))
    first = min(fixes.values())
    _PARSE_WARNINGS[str(path)] = [
        f"warning: {path}:{first}: not well-formed XML: {what}; read as DualSPHysics (TinyXML) reads it: fix the "
        f"file so that other XML tools read it too"]
    return root


def is_active(elem) -> bool:
    """A real element (not a comment or processing instruction) that is not commented out with a leading '_'."""
    return isinstance(elem.tag, str) and not elem.tag.startswith("_")


def children(elem, tag: str | None = None):
    return [c for c in elem if is_active(c) and (tag is None or c.tag == tag)]


def nearest(name: str, known) -> str:
    m = difflib.get_close_matches(name, list(known), n=1, cutoff=0.5)
    if not m:
        m = difflib.get_close_matches(name.lower(), [k.lower() for k in known], n=1, cutoff=0.5)
        if m:
            m = [k for k in known if k.lower() == m[0]]
    return f" (did you mean {m[0]!r}?)" if m else ""


class Ctx:
    """The one XML reader of the case model: the file's path (for messages; None for an element without a file)
    and the ``newvarcte`` constants for ``#expr`` values. Every number is finite (nan and inf are refused where
    they are read, so a mistake never travels on as a NaN)."""

    def __init__(self, file=None, names: dict | None = None):
        self.file = None if file is None else str(file)
        self.names: dict[str, float] = dict(names or {})
        #: 'warning: ...' lines of reading the file (a TinyXML-only file read leniently: :func:`parse_xml`)
        self.warnings: list[str] = list(_PARSE_WARNINGS.get(self.file, [])) if self.file else []

    def error(self, elem, message: str, cls=CaseError):
        tag = elem.tag if elem is not None and isinstance(elem.tag, str) else None
        line = elem.sourceline if elem is not None else None
        return cls(message, file=self.file, line=line, element=tag)

    # -- values ---------------------------------------------------------------------------------------------
    def number(self, elem, attr: str, text: str) -> float:
        text = text.strip()
        if text.startswith("#"):
            try:
                v = evaluate(text[1:], self.names)
            except ExprError as exc:
                raise self.error(elem, f"{attr}: {exc}") from None
        else:
            try:
                v = float(text)
            except ValueError:
                raise self.error(elem, f"{attr}=\"{text}\" is not a number") from None
        if not math.isfinite(v):
            raise self.error(elem, f"{attr}=\"{text}\" is not a finite number")
        return v

    def float_attr(self, elem, attr: str = "value", default=None, required: bool = False):
        text = elem.get(attr)
        if text is None:
            if required:
                raise self.error(elem, f"missing attribute {attr!r}")
            return default
        return self.number(elem, attr, text)

    def int_attr(self, elem, attr: str = "value", default=None, required: bool = False):
        v = self.float_attr(elem, attr, default, required)
        if v is None:
            return None
        if float(v) != int(v):
            raise self.error(elem, f"{attr}=\"{elem.get(attr)}\" must be an integer")
        return int(v)

    def bool_attr(self, elem, attr: str = "value", default=None):
        text = elem.get(attr)
        if text is None:
            return default
        t = text.strip().lower()
        if t in ("true", "1", "yes"):
            return True
        if t in ("false", "0", "no"):
            return False
        raise self.error(elem, f"{attr}=\"{text}\" must be true or false")

    def point(self, elem, default: float = 0.0) -> tuple[float, float, float]:
        """``x y z`` attributes (a missing coordinate is 0, as in DualSPHysics)."""
        return tuple(self.float_attr(elem, a, default) for a in ("x", "y", "z"))

    def setting(self, parent, key: str, attr: str = "value", default=None, required: bool = False, kind=float):
        """A DualSPHysics setting given as a child ``<key value=.../>`` or as an attribute ``key=...`` of ``parent``
        (one or the other, as in ``<piston>``). Returns (value, the element it came from: for messages)."""
        kids = children(parent, key)
        if len(kids) > 1:
            raise self.error(kids[1], f"<{key}> given more than once in <{parent.tag}>")
        read = self.int_attr if kind is int else self.float_attr
        if kids and parent.get(key) is not None:
            raise self.error(kids[0], f"{key} given both as <{key}> and as an attribute of <{parent.tag}>")
        if kids:
            v = read(kids[0], attr, None, required)
            return (default if v is None else v), kids[0]
        if parent.get(key) is not None:
            return read(parent, key), parent
        if required:
            raise self.error(parent, f"missing <{key} {attr}=...> in <{parent.tag}>")
        return default, parent

    def child(self, elem, tag: str, required: bool = False):
        found = children(elem, tag)
        if len(found) > 1:
            raise self.error(found[1], f"<{tag}> given more than once in <{elem.tag}>")
        if not found:
            if required:
                raise self.error(elem, f"missing <{tag}> in <{elem.tag}>")
            return None
        return found[0]

    def check_children(self, elem, known, where: str | None = None):
        """Every active child of ``elem`` must be one of ``known`` (a set of element names)."""
        for c in children(elem):
            if c.tag not in known:
                raise self.error(c, f"unknown element <{c.tag}> in <{where or elem.tag}>"
                                 f"{nearest(c.tag, known)}")
