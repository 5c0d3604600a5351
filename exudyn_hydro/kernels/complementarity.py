"""Cavitation as a complementarity problem on the finite-volume mass balance of reynolds.py.

Swift-Stieber (Reynolds) condition, p absolute, p_cav the cavitation pressure:
    p >= p_cav,   R(p) >= 0 where p = p_cav,   R(p) = 0 where p > p_cav        (F = 1)

Jakobsson-Floberg-Olsson / Elrod-Adams (p-theta), theta = film fraction in F:
    p >= p_cav,   0 <= theta <= 1,   (p - p_cav) (1 - theta) = 0,   R(p, theta) = 0
with R the residual of reynolds.cell_residual, where theta takes the place of F: Couette
flow carries rho h theta U/2 (upwinded) and storage is d(rho h theta)/dt.

Each iteration is a point sweep that solves every cell's local complementarity problem
exactly given its neighbours (the Ausas et al. 2009 update, with over-relaxation of p), followed by
line-Newton sweeps of reynolds.sweep_lines over the pressurised cells only, which carry the
elliptic part of the problem at the speed of line relaxation. At convergence the point
sweep changes nothing, so the complementarity conditions hold cell by cell.
"""
from .._jit import jit
from .reynolds import cell_residual, _sum_conductance, sweep_lines, own_slope_field
from .reynolds import pressure_span, residual_field
from .multigrid import OVER, build_coarse, apply_coarse


@jit
def point_sweep(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
                inv_dt, fixed, p_cav, jfo, omega, K):
    """One Gauss-Seidel sweep of local complementarity solves; returns (max |dp|, max |dF|).

    K: the cells' own fraction slopes (reynolds.own_slope_field; JFO only), fixed during a
    solve."""
    n1, n2 = p.shape
    dpm = 0.0
    dfm = 0.0
    for i in range(n1):
        for j in range(n2):
            if fixed[i, j] >= 0:
                continue
            r0 = cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                               a_st, h, hdot, F_old, inv_dt)
            gs = _sum_conductance(i, j, g1, g2)
            p_old = p[i, j]
            f_old = F[i, j]
            if not jfo:
                pn = p_old - omega * r0 / gs
                if pn < p_cav:
                    pn = p_cav
                p[i, j] = pn
            else:
                k = K[i, j]
                # full film: theta = 1, solve for p
                p_try = p_old - (r0 + k * (1.0 - f_old)) / gs
                if p_try >= p_cav:
                    pn = p_old + omega * (p_try - p_old)
                    if pn < p_cav:
                        pn = p_cav
                    p[i, j] = pn
                    F[i, j] = 1.0
                else:
                    p[i, j] = p_cav
                    r1 = r0 + gs * (p_cav - p_old)
                    if k > 1e-300:
                        fn = f_old - r1 / k
                        if fn < 0.0:
                            fn = 0.0
                        elif fn > 1.0:
                            fn = 1.0
                    else:
                        fn = 1.0
                    F[i, j] = fn
            d = abs(p[i, j] - p_old)
            if d > dpm:
                dpm = d
            d = abs(F[i, j] - f_old)
            if d > dfm:
                dfm = d
    return dpm, dfm


@jit
def solve_complementarity(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                          hdot, F_old, inv_dt, fixed, mask, p_cav, jfo, omega_point,
                          omega_line, tol, max_iter, T, w1, w2, stats, Li, Si, Lj,
                          m1, m2, off, first, ratio, A, wl, wm, R):
    """Iterate point + restricted line + coarse-grid sweeps to convergence (Swift-Stieber or JFO).

    mask: int scratch (n1, n2). stats as in film_solve.solve_smooth. Li, Si, Lj: line
    factor arrays of reynolds.factor_lines, scratch of reynolds.sweep_lines here (the
    restricted set changes, so the lines are assembled, not factored), Li[3] the own
    fraction slopes of the point sweeps (JFO). m1 ... wm:
    multigrid hierarchy (multigrid.py), built on the pressurised set and rebuilt only when
    that set changed; R: (n1, n2) scratch.
    """
    n1, n2 = p.shape
    it = 0
    rel = 1.0
    floor = 1.0
    built = False   # mask holds the previous solve's set until the first rebuild
    for i in range(n1):
        for j in range(n2):
            dF[i, j] = 0.0
    # the own slopes once per solve (Li[3]: sweep_lines reads it only for two-phase)
    K = Li[3]
    if jfo:
        own_slope_field(c1, c2, a_st, h, hdot, inv_dt, K)
    while it < max_iter:
        it += 1
        dpm, dfm = point_sweep(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                               hdot, F_old, inv_dt, fixed, p_cav, jfo, omega_point, K)
        span = pressure_span(p, floor)
        rel = dpm / span
        if dfm > rel:
            rel = dfm
        if rel < tol:
            break
        # line sweeps and a coarse correction over the pressurised set (theta = 1,
        # p > p_cav): the other cells are held like supply cells for this part
        nfree = 0
        changed = False
        for i in range(n1):
            for j in range(n2):
                m = 0 if (fixed[i, j] >= 0 or p[i, j] <= p_cav or F[i, j] < 1.0) else -1
                if m != mask[i, j]:
                    changed = True
                    mask[i, j] = m
                nfree -= m
        if nfree > 0:
            sweep_lines(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                        F_old, inv_dt, mask, False, T, 0.0, 0.0, 1.0, 1.0, omega_line, w2,
                        Li, Lj)
            nl = m1.shape[0]
            # the coarse operators depend on the pressurised set only (F = 1 there, so the
            # linearised balance is the fixed Poiseuille one): rebuild them when it changed
            if changed or not built:
                build_coarse(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, mask, False,
                             nl, m1, m2, off, first, ratio, A, wl)
                built = True
            residual_field(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                           F_old, inv_dt, mask, R)
            apply_coarse(p, F, dF, R, mask, False, T, 0.0, 0.0, 1.0, 1.0,
                         nl, m1, m2, off, first, ratio, A, wl, wm, OVER)
            for i in range(n1):
                for j in range(n2):
                    if mask[i, j] < 0 and p[i, j] < p_cav:
                        p[i, j] = p_cav
    stats[0] = it
    stats[1] = rel
    stats[2] = 0.0   # filled in with the mass balance (reynolds.mass_flows)
    stats[3] = 1.0 if rel < tol else 0.0
