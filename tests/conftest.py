"""Shared fixtures: small gencase'd cases built from the templates in cases/ (coarse dp, short times)."""
from __future__ import annotations

import pytest

from sphcli.validation.cases import prepare


def no_gauges(root):
    special = root.find("execution/special")
    if special is not None:
        special.getparent().remove(special)


@pytest.fixture
def dambreak_case(tmp_path):
    """A factory: gencase of the 2D dam break at coarse dp into tmp_path/tag; returns the output folder."""
    def make(tag="db", dp=0.04, constants=None, parameters=None, xml_edit=no_gauges):
        params = {"TimeMax": 0.1, "TimeOut": 0.02}
        params.update(parameters or {})
        return prepare("dambreak2d", tmp_path, tag, dp=dp, constants=constants, parameters=params,
                       xml_edit=xml_edit)
    return make


@pytest.fixture
def sph_main():
    """``sph ARGS`` in this process (tests/cli_helpers.py): returns (exit status, stdout, stderr). In-process saves
    the 2-3 s interpreter and import start of a subprocess per call; tests/test_gencase.py::test_cli_unreadable_path
    keeps one real process."""
    from cli_helpers import sph
    return sph


# Tests that compile pair loops of their own (a scene's kernel, viscosity, density diffusion, dimension, periodicity
# or shifting is compiled into its loop: solver/backends/cpu/interaction.py), longest compilation first. From an
# empty numba cache (CI) most of the suite waits on the default scene's loops, and xdist's worksteal hands worker 0
# the first half of the items and worker 1 the second: both started by compiling the default scene (about 75 s of
# one core, twice). These go to the head of the second half, so worker 1 compiles other loops while worker 0
# compiles the default; the cache then serves each worker the other's work. Order only: every test still runs.
OWN_LOOPS = ("test_solver_runs.py::test_other_models_run_clean", "test_periodic.py::", "test_mdbc_bed3d.py::",
             "test_shifting.py::", "test_mdbc.py::test_noslip", "test_floating.py::", "test_pair_loop_2d.py::")


@pytest.hookimpl(trylast=True)          # after `-m "not validation"` has deselected: the halves xdist sees
def pytest_collection_modifyitems(config, items):
    def rank(item):
        return next((k for k, key in enumerate(OWN_LOOPS) if key in item.nodeid), None)

    own = sorted((it for it in items if rank(it) is not None), key=rank)
    rest = [it for it in items if rank(it) is None]
    half = len(items) // 2
    items[:] = rest[:half] + own + rest[half:]
