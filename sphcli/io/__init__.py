"""Files: sphcli's HDF5 part files (:mod:`.partio`), DualSPHysics ``.bi4`` (:mod:`.bi4`), VTK for ParaView
(:mod:`.vtk`, :mod:`.vtk_parts`) and atomic writes (:mod:`.atomic`: a temporary name, then rename)."""
