"""Stage 2, ``sph run``: a resolved case -> the solver -> part files.

* :mod:`.config`   the resolved case and command-line overrides -> :class:`solver.config.SolverConfig`
* :mod:`.motion`   moving boundaries, wave paddles and AWAS coupled to the solver
* :mod:`.runner`   :class:`~sphcli.run.runner.Run`: the time loop, part/restart files, statistics, resume
* :mod:`.bench`    ``sph bench``
"""
