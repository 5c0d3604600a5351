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
from .journal_gap import TRIG_RESEED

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
    du = ub - uj
    i2dx = 0.5 / dx
    lo = p_cav if half_sommerfeld else -1e300
    # column sums first: the angle's cos/sin multiply once per column (by rotation from
    # the previous angle, as in journal_gap.journal_coefficients)
    cd = math.cos(dth)
    sd = math.sin(dth)
    ct = st = 0.0                        # set at i = 0
    for i in range(n1):
        if i % TRIG_RESEED == 0:
            th = (i + 0.5) * dth
            ct = math.cos(th)
            st = math.sin(th)
        else:
            ct, st = ct * cd - st * sd, st * cd + ct * sd
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        sp = 0.0      # sum of gauge pressures (Pa)
        szp = 0.0     # their first moment along z (Pa m)
        ss = 0.0      # Couette shear stress (Pa)
        sq = 0.0      # Poiseuille shear stress h/2 dp/dx (Pa)
        for j in range(n2):
            z = -0.5 * L + (j + 0.5) * dz
            pc = p[i, j]
            pm = p[im, j]
            pp = p[ip, j]
            pc = pc if pc > lo else lo
            pm = pm if pm > lo else lo
            pp = pp if pp > lo else lo
            pg = pc - p_amb
            pmax = pg if pg > pmax else pmax
            Fc = F[i, j]
            fmin = Fc if Fc < fmin else fmin
            sp += pg
            szp += z * pg
            hh = h[i, j]
            ss += eta[i, j] * Fc * du / hh
            sq += 0.5 * hh * (pp - pm) * i2dx
        fx -= ct * sp
        fy -= st * sp
        mx += st * szp
        my -= ct * szp
        tj += ss - sq
        tb -= ss + sq
    out[0] = fx * dA
    out[1] = fy * dA
    out[2] = mx * dA
    out[3] = my * dA
    out[4] = tj * R * dA
    out[5] = tb * R * dA
    out[6] = pmax
    out[7] = fmin
