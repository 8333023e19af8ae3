"""Optional solver features, each one module with one :class:`.base.Feature` subclass (the interface is in
:mod:`.base`). :class:`solver.simulation.Simulation` builds, from this registry, those its scene has (each class's
``build`` decides) plus the scene's boundary model (:mod:`solver.boundary`), and runs their hooks by ``order``.
A new feature is one new file here plus one line in :data:`FEATURES`.
"""
from __future__ import annotations

import importlib

FEATURES = (
    "solver.features.motion:MovingBoundaries",
    "solver.features.sps:SubParticleStress",
    "solver.features.damping:Damping",
    "solver.features.accinput:AccInputs",
    "solver.features.shifting:Shifting",
    "solver.features.floating:FloatingBodies",
)


def feature_classes() -> list:
    out = []
    for ref in FEATURES:
        module, cls = ref.split(":")
        out.append(getattr(importlib.import_module(module), cls))
    return out
