"""Stage 1, ``sph gencase``: a case model (:mod:`sphcli.casedef`) -> particles on GenCase's lattice.

* :mod:`.draw`        the mainlist command registry (drawbox, fillbox, setmk*...) painting lattice nodes
* :mod:`.draw_mesh`   drawfilestl / drawfileply / drawfilevtk
* :mod:`.mesh`, :mod:`.mesh_kernels`, :mod:`.lattice`   mesh files, transforms and the nodes a mesh covers
* :mod:`.normals`, :mod:`.case_normals`   mDBC boundary normals and interface distances
* :mod:`.shapes`      which mainlist command owns each particle (the gencase report)
* :mod:`.build`       :func:`~sphcli.gencase.build.gencase`: writes Case.h5, Case.xml and the VTK files

Kept free of imports here: :mod:`sphcli.casedef` draws through :mod:`.draw` while parsing.
"""
