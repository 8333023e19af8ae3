"""Boundary models: each one module with one :class:`solver.features.base.Feature` subclass, chosen by
``Choices.boundary``. A new model is one new file here plus one line in :data:`BOUNDARY_MODELS` (its name, its number
for the case's ``Boundary`` parameter, :data:`solver.config.BOUNDARY`, and its class).
"""
from __future__ import annotations

import importlib

# Choices.boundary -> (the case's Boundary parameter, "module:class")
BOUNDARY_MODELS = {
    "dbc": (1, "solver.boundary.dbc:DBC"),
    "mdbc": (2, "solver.boundary.mdbc:MDBC"),
}


def boundary_model(name: str):
    """The boundary model class for ``Choices.boundary``."""
    if name not in BOUNDARY_MODELS:
        raise ValueError(f"unknown boundary model {name!r} (known: {', '.join(BOUNDARY_MODELS)})")
    module, cls = BOUNDARY_MODELS[name][1].split(":")
    return getattr(importlib.import_module(module), cls)
