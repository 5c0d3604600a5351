"""One journal-film evaluation: kinematics -> gap -> Reynolds -> loads, in one numba call.

The trial field (p, F) starts from the accepted field (p_acc, F_acc) -- the warm start
frozen at the last accepted time step -- so that within a time step the loads are a
deterministic function of the kinematics. Nothing here allocates.

Parameter vector ``prm``:
    0 rho (kg/m^3), 1 p_amb (Pa), 2 p_cav (Pa), 3 r0, 4 alpha_B, 5 p0 (Pa), 6 T0 (K),
    7 model code, 8 omega full film, 9 omega two-phase, 10 omega point sweeps,
    11 tol, 12 max_iter, 13 1/dt (1/s, 0 for steady), 14 F at the j=0 edge, 15 F at j=n2
"""
import math

from .._jit import jit
from .journal_gap import journal_coefficients
from .journal_loads import journal_loads
from .reynolds import (solve_smooth, update_fraction_field, mass_flows, MODEL_HALF_SOMMERFELD,
                       MODEL_REYNOLDS, MODEL_TWO_PHASE, MODEL_JFO)
from .complementarity import solve_complementarity

# output vector layout
OUT_FX = 0
OUT_FY = 1
OUT_MX = 2
OUT_MY = 3
OUT_TJ = 4
OUT_TB = 5
OUT_PMAX = 6
OUT_FMIN = 7
OUT_HMIN = 8
OUT_CONTACT = 9
OUT_ITER = 10
OUT_UPDATE = 11
OUT_RESIDUAL = 12
OUT_STATUS = 13  # 1 converged, 0 not converged, -1 non-finite kinematics
OUT_FLOW_LO = 14
OUT_FLOW_HI = 15
OUT_STORAGE = 16
OUT_BALANCE = 17
OUT_SIZE = 18


@jit
def journal_step(kin, geo, prm, eta, T, p, F, dF, p_acc, F_acc, fixed, pfix, pb_lo, pb_hi,
                 g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out, out,
                 open_lo, open_hi):
    """Solve the film for the kinematics ``kin``; loads and diagnostics into ``out``.

    open_lo / open_hi: the j = 0 / j = n2 edge is open to pb_lo / pb_hi, else sealed.
    """
    for k in range(kin.shape[0]):
        if not math.isfinite(kin[k]):
            out[OUT_STATUS] = -1.0
            return
    hmin = journal_coefficients(kin, geo, prm[0], eta, g1, c1, g2, c2, a_st, h, hdot)
    n1, n2 = p.shape
    for i in range(n1):
        if not open_lo:
            g2[i, 0] = 0.0
            c2[i, 0] = 0.0
        if not open_hi:
            g2[i, n2] = 0.0
            c2[i, n2] = 0.0
    for i in range(n1):
        for j in range(n2):
            if fixed[i, j] >= 0:
                p[i, j] = pfix[i, j]
            else:
                p[i, j] = p_acc[i, j]
            F[i, j] = F_acc[i, j]
            dF[i, j] = 0.0
    model = int(prm[7])
    inv_dt = prm[13]
    tol = prm[11]
    max_iter = int(prm[12])
    Fb_lo = prm[14]
    Fb_hi = prm[15]
    if model == MODEL_TWO_PHASE:
        update_fraction_field(p, T, F, dF, prm[3], prm[4], prm[5], prm[6])
        solve_smooth(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                     F_acc, inv_dt, fixed, True, T, prm[3], prm[4], prm[5], prm[6], prm[9],
                     tol, max_iter, w1, w2, stats)
    elif model == MODEL_REYNOLDS or model == MODEL_JFO:
        solve_complementarity(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                              hdot, F_acc, inv_dt, fixed, mask, prm[2], model == MODEL_JFO,
                              prm[10], prm[8], tol, max_iter, T, w1, w2, stats)
    else:
        solve_smooth(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                     F_acc, inv_dt, fixed, False, T, 0.0, 0.0, 1.0, 1.0, prm[8], tol,
                     max_iter, w1, w2, stats)
    journal_loads(p, F, h, eta, kin, geo, prm[1], prm[2], model == MODEL_HALF_SOMMERFELD, out)
    flows = w1[0, :4]
    mass_flows(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_acc,
               inv_dt, fixed, supply_out, flows)
    out[OUT_FLOW_LO] = flows[0]
    out[OUT_FLOW_HI] = flows[1]
    out[OUT_STORAGE] = flows[2]
    out[OUT_BALANCE] = flows[3]
    out[OUT_HMIN] = hmin
    out[OUT_CONTACT] = 1.0 if hmin < geo[7] else 0.0
    out[OUT_ITER] = stats[0]
    out[OUT_UPDATE] = stats[1]
    out[OUT_RESIDUAL] = stats[2]
    out[OUT_STATUS] = stats[3]
