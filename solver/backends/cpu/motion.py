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


@nb.njit(cache=True)
def rigid_motion(pos, vel, pos0, obj, disp, objvel, rot, centre, omega, nbound):
    """Rotation and translation: pos_i = c_k + R_k (pos0_i - c_k) + disp_k, vel_i = objvel_k + omega_k x (pos_i - c_k
    - disp_k), k = obj_i (objects that do not rotate have R = I, omega = 0)."""
    for i in range(nbound):
        k = obj[i]
        if k >= 0:
            rx = pos0[i, 0] - centre[k, 0]
            ry = pos0[i, 1] - centre[k, 1]
            rz = pos0[i, 2] - centre[k, 2]
            qx = rot[k, 0, 0] * rx + rot[k, 0, 1] * ry + rot[k, 0, 2] * rz
            qy = rot[k, 1, 0] * rx + rot[k, 1, 1] * ry + rot[k, 1, 2] * rz
            qz = rot[k, 2, 0] * rx + rot[k, 2, 1] * ry + rot[k, 2, 2] * rz
            pos[i, 0] = centre[k, 0] + qx + disp[k, 0]
            pos[i, 1] = centre[k, 1] + qy + disp[k, 1]
            pos[i, 2] = centre[k, 2] + qz + disp[k, 2]
            wx, wy, wz = omega[k, 0], omega[k, 1], omega[k, 2]
            vel[i, 0] = objvel[k, 0] + wy * qz - wz * qy
            vel[i, 1] = objvel[k, 1] + wz * qx - wx * qz
            vel[i, 2] = objvel[k, 2] + wx * qy - wy * qx
