"""Exclusion codes that the particle updates write per particle (one int8 each), the same for every backend.

``0`` kept; fluid: ``1`` density outside [RhopOutMin, RhopOutMax], ``2`` left the domain, ``3`` moved more than 0.9
of a cell in one step, ``4`` NaN or infinite value (fatal); boundary: ``5`` density above RhopOutMax (fatal).
An excluded fluid particle gets the sentinel cell and drops out of the run at the next sort.
"""
OK, RHOP_OUT, OUT_OF_DOMAIN, MOVED_TOO_FAR, NOT_FINITE, BOUND_OUT = 0, 1, 2, 3, 4, 5
REASONS = {RHOP_OUT: "density out of range", OUT_OF_DOMAIN: "left the domain",
           MOVED_TOO_FAR: "moved too far in one step", NOT_FINITE: "NaN or infinite value",
           BOUND_OUT: "boundary density out of range"}
