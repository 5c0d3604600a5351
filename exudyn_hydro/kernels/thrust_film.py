"""One thrust-film evaluation: kinematics -> gap -> Reynolds -> loads -> flows, in one numba call.

Mirrors journal_film.py: the trial field (p, F) starts from the accepted field (p_acc, F_acc)
frozen at the last accepted time step, so within a time step the loads are a deterministic
function of the kinematics. Nothing here allocates. The equation is eq. (9) / (23) in the
finite-volume form of reynolds.py with the polar coefficients of thrust_gap.py.

Parameter vector ``prm``:
    0-15 as in film_solve.py (j = 0 is the inner edge, j = n2 the outer), 16 centrifugal term on (1) / off (0), 17 h_floor (m), 18 inner edge open,
    19 outer edge open, 20 mean cell angle (rad, informative; the kernels take the cell
    angles dphi), 21 scale (segments per modelled domain)
"""
import math

from .._jit import jit
from .thrust_gap import thrust_coefficients
from .thrust_loads import thrust_loads
from .reynolds import MODEL_HALF_SOMMERFELD
from .film_solve import solve_film, balance_outputs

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
def thrust_step(kin, prm, dphi, dpc, rc, rf, wp, wt, qa, nqa, qb, nqb, qc, nqc, fmode, face,
                cs, eta, T, p, F, dF, p_acc, F_acc, fixed, pfix, pb_lo, pb_hi, g1, c1,
                g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out, out, m1, m2, off,
                first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc, sb, sc, sw, sv, sch, dw, p_prev, ext,
                cscr):
    """Solve the film for the kinematics ``kin``; loads and diagnostics into ``out``.

    dphi, dpc (n1,): cell angles and angles between the centres of each cell's two
    neighbours (rad); rc, rf (m): cell-centre and face radii; wp, wt (n2,) the radial
    load weights (m^2) of thrust_loads; face: thrust_gap.face_factors of the viscosity eta;
    cscr (thrust_gap.COEF_ROWS, n2 + 1) scratch of the coefficient assembly.
    Flows, force and torques are multiplied by prm[21] (whole ring from one segment).
    """
    for k in range(kin.shape[0]):
        if not math.isfinite(kin[k]):
            out[OUT_STATUS] = -1.0
            return
    hmin = thrust_coefficients(kin, prm[0], prm[17], prm[16] != 0.0, dphi, rc, rf, qa, nqa,
                               qb, nqb, qc, nqc, fmode, face, g1, c1, g2, c2, a_st, h, hdot,
                               cscr)
    flows = w1[0, :5]
    solve_film(prm, prm[18] != 0.0, prm[19] != 0.0, T, p, F, dF, p_acc, F_acc, fixed, pfix,
               pb_lo, pb_hi, g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out,
               flows,
               m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc, sb, sc, sw, sv, sch,
               dw, p_prev, ext)
    model = int(prm[7])
    scale = prm[21]
    thrust_loads(p, F, h, eta, kin, rc, wp, wt, cs, dphi, dpc, prm[1], prm[2],
                 model == MODEL_HALF_SOMMERFELD, scale, out)
    if ext[7] == 0.0:
        balance_outputs(flows, scale, supply_out, out, OUT_FLOW_IN)
    out[OUT_HMIN] = hmin
    out[OUT_CONTACT] = 1.0 if hmin < prm[17] else 0.0
    out[OUT_ITER] = stats[0]
    out[OUT_UPDATE] = stats[1]
    out[OUT_RESIDUAL] = stats[2]
    out[OUT_STATUS] = stats[3]
