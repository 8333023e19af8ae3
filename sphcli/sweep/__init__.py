"""``sph sweep SPEC.toml``: many runs of one case with parameters changed, on dask.distributed, scored by named
metrics and reported as error against wall time.

| module | content |
|---|---|
| ``spec`` | the TOML spec: base case (a ``*_Def.xml`` or a case maker script), parameter grid / list, metrics, threads, time limit; every mistake one line naming the file and the key |
| ``metrics`` | the registration table of metric functions (they call the validation modules' own functions) |
| ``task`` | one run in its folder: gencase -> run (``--resume`` when it was interrupted) -> metrics, in subprocesses with the run's numba threads and time limit; ``DONE.json`` or ``FAILED.json`` |
| ``engine`` | prepares the run folders, submits one dask task per run (LocalCluster by default, or ``--scheduler``), the progress bar |
| ``crossrun`` | metrics of a run against the sweep's reference run (E_v, Altomare et al. 2023 App. B), scored by the engine once the runs are done |
| ``report`` | ``sweep.csv``, the Pareto front, ``sweep_pareto.png`` |
"""
