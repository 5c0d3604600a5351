"""Loads of a journal film: pressure force and tilting moment, friction torques.

Force on the journal (N), moment about the bore centre point on the axis at z = 0 (N m):

    F = -sum (p_eff - p_amb) (cos theta, sin theta) dA,   dA = R dtheta dz
    M_x = -sum z dF_y,   M_y = sum z dF_x

p_eff = max(p, p_cav) for Half-Sommerfeld, p otherwise. Shear stress on the journal
(velocity profile of the Reynolds equation, effective viscosity eta F of eq. (10)):

    tau_j = eta F (u_b - u_j) / h - (h/2) dp/dx,   tau_b = eta F (u_j - u_b) / h - (h/2) dp/dx

torques about the axis T_j = sum R tau_j dA, T_b = sum R tau_b dA (N m, positive about +z).
The bore receives -F and -M.
"""
import math

from .._jit import jit

TWO_PI = 2.0 * math.pi


@jit
def journal_loads(p, F, h, eta, kin, geo, p_amb, p_cav, half_sommerfeld, out):
    """Write Fx, Fy, Mx, My, T_journal, T_bore, p_max_gauge, F_min into out[0:8]."""
    n1, n2 = p.shape
    R = geo[0]
    L = geo[1]
    dth = TWO_PI / n1
    dz = L / n2
    dA = R * dth * dz
    dx = R * dth
    uj = kin[8] * R
    ub = kin[9] * R
    fx = 0.0
    fy = 0.0
    mx = 0.0
    my = 0.0
    tj = 0.0
    tb = 0.0
    pmax = -1e300
    fmin = 1.0
    for i in range(n1):
        th = (i + 0.5) * dth
        ct = math.cos(th)
        st = math.sin(th)
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            z = -0.5 * L + (j + 0.5) * dz
            pc = p[i, j]
            pm = p[im, j]
            pp = p[ip, j]
            if half_sommerfeld:
                if pc < p_cav:
                    pc = p_cav
                if pm < p_cav:
                    pm = p_cav
                if pp < p_cav:
                    pp = p_cav
            pg = pc - p_amb
            if pg > pmax:
                pmax = pg
            if F[i, j] < fmin:
                fmin = F[i, j]
            dfx = -pg * ct * dA
            dfy = -pg * st * dA
            fx += dfx
            fy += dfy
            mx -= z * dfy
            my += z * dfx
            hh = h[i, j]
            dpdx = (pp - pm) / (2.0 * dx)
            shear = eta[i, j] * F[i, j] * (ub - uj) / hh
            tj += R * (shear - 0.5 * hh * dpdx) * dA
            tb += R * (-shear - 0.5 * hh * dpdx) * dA
    out[0] = fx
    out[1] = fy
    out[2] = mx
    out[3] = my
    out[4] = tj
    out[5] = tb
    out[6] = pmax
    out[7] = fmin
