"""The DualSPHysics XML case model (``*_Def.xml``) and the resolved case that gencase writes.

Public API: :func:`load_case_def` -> :class:`CaseDef` (parse, validate, draw), :func:`load_resolved_case` ->
:class:`ResolvedCase` (read gencase's output). Both carry the same typed sections, parsed by the same functions
through the one XML reader (``xmlutil.Ctx``: file:line:element errors, ``#expr`` numbers, "did you mean"):
``wavepaddles`` (``<motion>`` -> MotionDef, ``<wavepaddles>`` -> WavePaddles with AWAS), ``gauges``
(``<gauges>`` -> GaugesSpec), ``parameters`` (execution parameters, simulation domain), ``constantsdef``
(constants, GenCase's computed ones, CaseConstants of a generated case), ``mk`` (the mk <-> mkbound/mkfluid
mapping); ``geometry`` (definition, lattice) and ``expr`` (safe ``#expr`` arithmetic). The mainlist handlers are
:mod:`sphcli.gencase.draw`.
"""
__all__ = ["CaseDef", "ResolvedCase", "load_case_def", "load_resolved_case"]


def __getattr__(name):
    # lazy: the case model draws through sphcli.gencase.draw, which reads XML through sphcli.casedef.xmlutil, so an
    # eager import here would be circular for whoever imports the drawing code first
    if name in ("CaseDef", "load_case_def"):
        from sphcli.casedef import model
        return getattr(model, name)
    if name in ("ResolvedCase", "load_resolved_case"):
        from sphcli.casedef import resolved
        return getattr(resolved, name)
    raise AttributeError(f"module 'sphcli.casedef' has no attribute {name!r}")
