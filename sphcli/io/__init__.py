"""Files: sphcli's HDF5 part files (:mod:`.partio`), DualSPHysics ``.bi4`` (:mod:`.bi4`), the one particle VTK writer
for ParaView (:mod:`.vtk`; :mod:`.vtk_parts`: sph partvtk's fields and PNGs) and atomic writes (:mod:`.atomic`: a
temporary name, then rename)."""
