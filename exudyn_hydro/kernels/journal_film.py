"""One journal-film evaluation: kinematics -> gap -> Reynolds -> loads, in one numba call.

The trial field (p, F) starts from the accepted field (p_acc, F_acc) -- the warm start
frozen at the last accepted time step -- so that within a time step the loads are a
deterministic function of the kinematics. Nothing here allocates.

Parameter vector ``prm``: entries 0-15 as in film_solve.py.
"""
import math

from .._jit import jit
from .journal_gap import journal_coefficients
from .journal_loads import journal_loads
from .reynolds import MODEL_HALF_SOMMERFELD
from .film_solve import solve_film, balance_outputs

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
def journal_step(kin, geo, prm, eta, fl1, fl2, T, p, F, dF, p_acc, F_acc, fixed, pfix, pb_lo, pb_hi,
                 g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out, out,
                 open_lo, open_hi, prof, m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj, R,
                 bsrc, sb, sc, sw, sv, sch, dw, p_prev, ext):
    """Solve the film for the kinematics ``kin``; loads and diagnostics into ``out``.

    eta: cell viscosity (Pa s); fl1, fl2: its face fluidities (journal_gap.face_fluidity).
    open_lo / open_hi: the j = 0 / j = n2 edge is open to pb_lo / pb_hi, else sealed.
    prof (5, n1): the lobed bore's profile kept between solves (journal_gap.bore_profile).
    """
    for k in range(kin.shape[0]):
        if not math.isfinite(kin[k]):
            out[OUT_STATUS] = -1.0
            return
    hmin = journal_coefficients(kin, geo, prm[0], fl1, fl2, g1, c1, g2, c2, a_st, h, hdot,
                                prof)
    flows = w1[0, :5]
    solve_film(prm, open_lo, open_hi, T, p, F, dF, p_acc, F_acc, fixed, pfix, pb_lo, pb_hi,
               g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out, flows,
               m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc, sb, sc, sw, sv, sch,
               dw, p_prev, ext)
    model = int(prm[7])
    journal_loads(p, F, h, eta, kin, geo, prm[1], prm[2], model == MODEL_HALF_SOMMERFELD, out)
    if ext[7] == 0.0:
        balance_outputs(flows, 1.0, supply_out, out, OUT_FLOW_LO)
    out[OUT_HMIN] = hmin
    out[OUT_CONTACT] = 1.0 if hmin < geo[7] else 0.0
    out[OUT_ITER] = stats[0]
    out[OUT_UPDATE] = stats[1]
    out[OUT_RESIDUAL] = stats[2]
    out[OUT_STATUS] = stats[3]
