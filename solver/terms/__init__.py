"""Physical terms of the WCSPH equations, one small inlined function per model.

Each module documents its equation and source. The pair loop of the CPU backend
(:mod:`solver.backends.cpu.interaction`) is assembled from the functions chosen for a scene, so that a scene pays
only for the terms it uses.
"""
