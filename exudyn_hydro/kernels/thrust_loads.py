"""Loads of a thrust film: axial force, tilting moments, friction torques, p_max, F_min.

Frame of thrust_gap.py (carrier frame, z from the carrier towards the runner). On the runner,
with p_g = p_eff - p_amb and dA = w_r dphi at the cell centre (x, y) = r (cos phi, sin phi):

    F_z = sum p_g dA                       (pushes the runner away from the carrier, N)
    M_x = sum y p_g dA,  M_y = -sum x p_g dA     (moment about the carrier centre, N m)

so that a tilt about +x (gap opening at +y) gives M_x < 0: restoring. p_eff = max(p, p_cav)
for Half-Sommerfeld, p otherwise. Shear on the surfaces (linear Couette + Poiseuille profile,
effective viscosity eta F of eq. (10)), Omega = omega_runner - omega_carrier:

    tau_runner  = -eta F Omega r / h - (h / 2) dp/(r dphi)
    tau_carrier = +eta F Omega r / h - (h / 2) dp/(r dphi)

torques T = sum r tau dA about the axis in the sense of increasing phi (N m). The carrier
receives -F_z, -M_x, -M_y.

Radial weights w_r (m^2, the integral of r dr that each radius stands for): r dr, the
midpoint rule, for cell-centred radii; for edge nodes (films.thrust, ``radial='nodes'``)
the weights of a piecewise-cubic interpolant through the nodes and the ambient edge
pressure (wp, pressures) or through the nodes alone (wt, shear, whose edge value is not a
boundary condition). ``scale`` multiplies F_z and the torques (a periodic segment
standing for the whole ring); the moments of a ring of identical untilted pads are zero.
"""
from .._jit import jit


@jit
def thrust_loads(p, F, h, eta, kin, rc, wp, wt, cs, dphi, dpc, p_amb, p_cav, half_sommerfeld,
                 scale, out):
    """Write F_z, M_x, M_y, T_runner, T_carrier, p_max_gauge, F_min into out[0:7].

    cs (n1, 2): cos and sin of the cell-centre angles; dphi (n1,) the cell angles and dpc
    (n1,) the angle between the centres of the neighbours i - 1 and i + 1 (rad); wp, wt
    (n2,): radial weights (m^2) of the gauge pressure and of the shear (module docstring).
    """
    n1, n2 = p.shape
    om = kin[6] - kin[7]
    fz = 0.0
    mx = 0.0
    my = 0.0
    tr = 0.0
    tc = 0.0
    pmax = -1e300
    fmin = 1.0
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        c = cs[i, 0]
        s = cs[i, 1]
        for j in range(n2):
            r = rc[j]
            dA = wp[j] * dphi[i]
            pc = p[i, j]
            pm = p[im, j]
            pp = p[ip, j]
            if half_sommerfeld:
                pc = pc if pc > p_cav else p_cav
                pm = pm if pm > p_cav else p_cav
                pp = pp if pp > p_cav else p_cav
            pg = pc - p_amb
            pmax = pg if pg > pmax else pmax
            fmin = F[i, j] if F[i, j] < fmin else fmin
            dfz = pg * dA
            fz += dfz
            mx += r * s * dfz
            my -= r * c * dfz
            hh = h[i, j]
            shear = eta[i, j] * F[i, j] * om * r / hh
            pgrad = 0.5 * hh * (pp - pm) / (dpc[i] * r)
            dAt = wt[j] * dphi[i]
            tr += r * (-shear - pgrad) * dAt
            tc += r * (shear - pgrad) * dAt
    out[0] = fz * scale
    out[1] = mx if scale == 1.0 else 0.0
    out[2] = my if scale == 1.0 else 0.0
    out[3] = tr * scale
    out[4] = tc * scale
    out[5] = pmax
    out[6] = fmin
