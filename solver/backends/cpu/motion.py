"""Rigid translation of the moving boundary particles on the CPU (numba); the feature is
:mod:`solver.features.motion`."""
import numba as nb


@nb.njit(cache=True)
def rigid_translation(pos, vel, pos0, obj, disp, objvel, nbound):
    """pos_i = pos0_i + disp[obj_i], vel_i = objvel[obj_i] for the boundary particles of an object (obj_i >= 0)."""
    for i in range(nbound):
        k = obj[i]
        if k >= 0:
            for a in range(3):
                pos[i, a] = pos0[i, a] + disp[k, a]
                vel[i, a] = objvel[k, a]
