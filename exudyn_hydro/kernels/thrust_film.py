"""One thrust-film evaluation: kinematics -> gap -> Reynolds -> loads -> flows, in one numba call.

Mirrors journal_film.py: the trial field (p, F) starts from the accepted field (p_acc, F_acc)
frozen at the last accepted time step, so within a time step the loads are a deterministic
function of the kinematics. Nothing here allocates. The equation is eq. (9) / (23) in the
finite-volume form of reynolds.py with the polar coefficients of thrust_gap.py.

Parameter vector ``prm``:
    0 rho (kg/m^3), 1 p_amb (Pa), 2 p_cav (Pa), 3 r0, 4 alpha_B, 5 p0 (Pa), 6 T0 (K),
    7 model code, 8 omega full film, 9 omega two-phase, 10 omega point sweeps,
    11 tol, 12 max_iter, 13 1/dt (1/s, 0 for steady), 14 F at the inner edge, 15 F at the
    outer edge, 16 centrifugal term on (1) / off (0), 17 h_floor (m), 18 inner edge open,
    19 outer edge open, 20 dphi (rad), 21 scale (segments per modelled domain)
"""
import math

from .._jit import jit
from .thrust_gap import thrust_coefficients
from .thrust_loads import thrust_loads
from .reynolds import (solve_smooth, update_fraction_field, mass_flows, MODEL_HALF_SOMMERFELD,
                       MODEL_REYNOLDS, MODEL_TWO_PHASE, MODEL_JFO)
from .complementarity import solve_complementarity

PRM_SIZE = 22

# output vector layout
OUT_FZ = 0
OUT_MX = 1
OUT_MY = 2
OUT_TR = 3
OUT_TC = 4
OUT_PMAX = 5
OUT_FMIN = 6
OUT_HMIN = 7
OUT_CONTACT = 8
OUT_ITER = 9
OUT_UPDATE = 10
OUT_RESIDUAL = 11
OUT_STATUS = 12  # 1 converged, 0 not converged, -1 non-finite kinematics
OUT_FLOW_IN = 13
OUT_FLOW_OUT = 14
OUT_STORAGE = 15
OUT_BALANCE = 16
OUT_SIZE = 17


@jit
def thrust_step(kin, prm, rc, rf, qa, nqa, qb, nqb, qc, nqc, fmode, gmul2, cs, eta, T, p, F, dF, p_acc, F_acc, fixed,
                pfix, pb_lo, pb_hi, g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats,
                supply_out, out):
    """Solve the film for the kinematics ``kin``; loads and diagnostics into ``out``.

    Flows, force and torques are multiplied by prm[21] (whole ring from one segment).
    """
    for k in range(kin.shape[0]):
        if not math.isfinite(kin[k]):
            out[OUT_STATUS] = -1.0
            return
    dphi = prm[20]
    hmin = thrust_coefficients(kin, prm[0], prm[17], prm[16] != 0.0, dphi, rc, rf, qa, nqa,
                               qb, nqb, qc, nqc, fmode, gmul2, eta, g1, c1, g2, c2, a_st, h,
                               hdot)
    n1, n2 = p.shape
    for i in range(n1):
        if prm[18] == 0.0:
            g2[i, 0] = 0.0
            c2[i, 0] = 0.0
        if prm[19] == 0.0:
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
    scale = prm[21]
    thrust_loads(p, F, h, eta, kin, rc, rf, cs, dphi, prm[1], prm[2],
                 model == MODEL_HALF_SOMMERFELD, scale, out)
    flows = w1[0, :4]
    mass_flows(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_acc,
               inv_dt, fixed, supply_out, flows)
    for k in range(supply_out.shape[0]):
        supply_out[k] *= scale
    out[OUT_FLOW_IN] = flows[0] * scale
    out[OUT_FLOW_OUT] = flows[1] * scale
    out[OUT_STORAGE] = flows[2] * scale
    out[OUT_BALANCE] = flows[3] * scale
    out[OUT_HMIN] = hmin
    out[OUT_CONTACT] = 1.0 if hmin < prm[17] else 0.0
    out[OUT_ITER] = stats[0]
    out[OUT_UPDATE] = stats[1]
    out[OUT_RESIDUAL] = stats[2]
    out[OUT_STATUS] = stats[3]
