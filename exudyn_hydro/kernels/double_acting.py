"""A double-acting thrust bearing: the runner's kinematics split into its two films' frames,
and the films' loads summed on the runner (films.thrust.DoubleActingThrustBearing).

The turbine-side film's frame is the global one (land gap s/2 + u); the compressor-side
film's is mirrored in z (land gap s/2 - u, tilts and rates reversed). Runner kinematics
``kin`` (at least 7): u, tilt_x, tilt_y (m, rad), their rates (m/s, rad/s), omega (rad/s);
each film's kinematics vector as thrust_gap's (8 entries).
"""
from .._jit import jit
from .thrust_film import OUT_FZ, OUT_MX, OUT_MY, OUT_TR, OUT_HMIN


@jit
def split_runner(kin, half_clearance, omega_carrier, kc, kt):
    """kc, kt <- the compressor- and turbine-side films' kinematics; half_clearance (m):
    half the total axial clearance; omega_carrier (rad/s) of both pad carriers."""
    kt[0] = half_clearance + kin[0]
    kc[0] = half_clearance - kin[0]
    for r in range(1, 6):
        kt[r] = kin[r]
        kc[r] = -kin[r]
    kt[6] = kin[6]
    kc[6] = kin[6]
    kt[7] = omega_carrier
    kc[7] = omega_carrier


@jit
def net_loads(oc, ot, out):
    """out <- (F_z, M_x, M_y, torque, h_min) on the runner (N, N m, m) from the films'
    output vectors oc (compressor side, mirrored frame) and ot (turbine side)."""
    out[0] = ot[OUT_FZ] - oc[OUT_FZ]
    out[1] = ot[OUT_MX] - oc[OUT_MX]
    out[2] = ot[OUT_MY] - oc[OUT_MY]
    out[3] = ot[OUT_TR] + oc[OUT_TR]
    out[4] = min(ot[OUT_HMIN], oc[OUT_HMIN])
