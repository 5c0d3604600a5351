"""Solve a film whose face coefficients are assembled: the step shared by every film type.

Seals the closed edges, warm-starts the trial field (p, F) from the accepted one
(p_acc, F_acc) with supply cells at their pressure, dispatches on the cavitation model
(two-phase line-Newton, Swift-Stieber / JFO complementarity, or full film) and computes the
mass flows. Journal and thrust films differ only in how they assemble the coefficients
and integrate the loads, so they call this between the two.

Common part of the parameter vector ``prm`` (film kernels append their own entries):
    0 rho (kg/m^3), 1 p_amb (Pa), 2 p_cav (Pa), 3 r0, 4 alpha_B, 5 p0 (Pa), 6 T0 (K),
    7 model code, 8 omega full film, 9 omega two-phase, 10 omega point sweeps,
    11 tol, 12 max_iter, 13 1/dt (1/s, 0 for steady), 14 F at the j=0 edge, 15 F at j=n2
"""
from .._jit import jit
from .reynolds import (sweep_lines, factor_lines, sweep_linear, linear_source, residual_field,
                       linear_source_residual, own_slope_field, linear_residual_field,
                       all_filled, filled_source_residual,
                       pressure_span, update_fraction_field, mass_flows, MODEL_REYNOLDS,
                       MODEL_TWO_PHASE, MODEL_JFO)
from .complementarity import solve_complementarity
from .two_phase import saturation_pressure
from .multigrid import build_coarse, apply_coarse, OVER
from .direct import solve_direct, workspace_fits, DIRECT_MAX_ITER
from . import separable as SEP

#: Iterations after which a two-phase solve that has not converged is restarted with half
#: the relaxation (warm solves take 5-10, cold starts of large films a few hundred); the
#: last attempt may use all of max_iter.
TWO_PHASE_STALL = 1000
#: Iterations without the best update halving after which a two-phase solve counts as
#: stalled (a converging solve halves it every few iterations).
TWO_PHASE_NO_PROGRESS = 100
#: Restarts with the relaxation halved each time before a two-phase solve gives up.
TWO_PHASE_RETRIES = 3
#: Iterations allowed to a full-film solve with the operator frozen at an earlier accepted
#: state before it is restarted with an operator built for its own state (warm solves
#: take 2-7 iterations with either; a frozen operator that no longer fits converges slowly).
FROZEN_MAX_ITER = 40
#: Largest relative change of a face conductance (rho h^3 / 12 eta) since the operator was
#: frozen for which it still serves: the iteration error then contracts by about the line
#: and multigrid factor plus 0.2 / 0.8 per iteration, so that the update-based stopping
#: test stays a bound on the error. Beyond it (a jump of the state, a gap closing) a
#: slowly contracting iteration would take small updates for convergence.
FROZEN_FIT = 0.2


@jit
def _filled_set_changed(F, snap):
    """Compare the set of fully filled cells (F == 1) with the snapshot; update it."""
    n1, n2 = F.shape
    changed = False
    for i in range(n1):
        for j in range(n2):
            v = 1.0 if F[i, j] >= 1.0 else 0.0
            if v != snap[i, j]:
                changed = True
                snap[i, j] = v
    return changed


@jit
def build_full_film_operator(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, w1, m1,
                             m2, off, first, ratio, A, wl, Li, Si, Lj):
    """Factor the full-film line matrices and build the multigrid hierarchy of the current
    face coefficients: in every full-film solve without a frozen operator, and at commit()
    to freeze the accepted state's for the solves of the following time steps."""
    factor_lines(g1, g2, fixed, Li, Si, Lj, w1)
    build_coarse(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, False,
                 m1.shape[0], m1, m2, off, first, ratio, A, wl)


@jit
def solve_smooth(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                 F_old, inv_dt, fixed, two_phase, T, r0, alpha_b, p0, T0, omega, tol,
                 max_iter, w1, w2, stats, m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc,
                 over, frozen):
    """Iterate line sweeps + multigrid corrections to convergence (full film or two-phase).

    The full-film problem is linear with a fixed matrix: its line factorisations and
    coarse operators are built once per solve -- or, ``frozen``, taken as they are
    (build_full_film_operator built them at an earlier accepted state: the sweeps and the
    coarse
    correction act on the current residual, so they still converge to this A p = b) --
    and R doubles as the scratch of the zebra line solves (reynolds.sweep_linear). The two-phase Jacobian changes with F(p):
    the line-Newton matrices are assembled at every sweep (reynolds.sweep_lines, with
    Li, Lj as its scratch) and the coarse operators are rebuilt when the filled set changed.
    m1 ... wm: multigrid level hierarchy (multigrid.py; m1 empty: no coarse correction);
    Li, Si, Lj: line factor scratch (reynolds.factor_lines); R, bsrc: (n1, n2) scratch
    for the residual and the full-film right-hand side (two-phase: the filled-set snapshot).
    over: over-correction of the coarse correction (multigrid.OVER; 1.0 after a divergence).
    Two-phase, ``frozen``: the coarse hierarchy in the workspace (built by the previous
    solve of this film, for the filled set in bsrc) serves as long as the filled set is
    the same, also in the first iteration (a held start, whose state lies a Newton update
    or a difference step from that solve's); else it is built in the first iteration.
    A diverging iteration (the update 1000 times its best, or NaN) stops early, as does a
    stalled two-phase one, so that solve_film can restart it; returns True then.
    stats[0] <- iterations, stats[1] <- last relative pressure update,
    stats[2] <- normalised residual, stats[3] <- 1 if converged else 0.
    """
    nl = m1.shape[0]
    if two_phase:
        own_slope_field(c1, c2, a_st, h, hdot, inv_dt, Li[3])
    else:
        if not frozen:
            build_full_film_operator(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed,
                                     w1, m1, m2, off, first, ratio, A, wl, Li, Si, Lj)
        linear_source(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                      F_old, inv_dt, fixed, bsrc)
    it = 0
    rel = 1.0
    floor = 1.0
    early = False
    best = 1e300       # smallest relative update so far
    best_d = 1e300     # smallest absolute update so far (Pa): a divergence grows p, the
    mark = 1e300       # relative update alone stays O(1); best at its last halving
    it_mark = 0
    while it < max_iter:
        it += 1
        if two_phase:
            d = sweep_lines(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                            hdot, F_old, inv_dt, fixed, True, T, r0, alpha_b, p0, T0,
                            omega, w2, Li, Lj)
            # the coarse operator only sees fully filled cells, where the Newton matrix is
            # the fixed full-film one, and the slopes of the degassed cells at the fronts
            # (multigrid._held_face): rebuild it only when the filled set has changed
            changed = _filled_set_changed(F, bsrc)
            if changed or (it == 1 and not frozen):
                build_coarse(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, True,
                             nl, m1, m2, off, first, ratio, A, wl)
            residual_field(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                           F_old, inv_dt, fixed, R)
        else:
            d = sweep_linear(p, bsrc, g1, g2, fixed, Li, Si, Lj, omega, w2, R)
            linear_residual_field(p, bsrc, g1, g2, fixed, R)
        dc = apply_coarse(p, F, dF, R, fixed, two_phase, T, r0, alpha_b, p0, T0,
                          nl, m1, m2, off, first, ratio, A, wl, wm, over)
        if dc > d:
            d = dc
        rel = d / pressure_span(p, floor)
        if rel < tol:
            break
        # a diverging (or, two-phase, stalled) iteration: stop early, solve_film restarts it
        # from the warm start with less relaxation / over-correction
        best = rel if rel < best else best
        best_d = d if d < best_d else best_d
        if not rel == rel or (it >= 20 and (rel > 1e3 * best or d > 1e3 * best_d)):
            early = True
            break
        if two_phase:
            if best < 0.5 * mark:
                mark = best
                it_mark = it
            if it - it_mark > TWO_PHASE_NO_PROGRESS:
                early = True
                break
    stats[0] = it
    stats[1] = rel
    stats[2] = 0.0   # filled in with the mass balance (reynolds.mass_flows)
    stats[3] = 1.0 if rel < tol else 0.0
    return early


@jit
def _frozen_fits(g1, g2, fixed, Li, Lj):
    """True if every free cell's face conductances are within FROZEN_FIT of the frozen
    ones, which the frozen line factors keep as their off-diagonals (-Li[0], -Lj[0])."""
    n1, n2 = g1.shape
    lo_i = Li[0]
    lo_j = Lj[0]
    for i in range(n1):
        for j in range(n2):
            if fixed[i, j] >= 0:
                continue
            gf = -lo_i[i, j]
            if abs(g1[i, j] - gf) > FROZEN_FIT * gf:
                return False
            if j > 0:
                gf = -lo_j[i, j]
                if abs(g2[i, j] - gf) > FROZEN_FIT * gf:
                    return False
    return True


@jit
def _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, two_phase, p_floor, T, prm,
                extrapolated=True):
    """Trial field from the accepted ones, extrapolated in time:
    p = p_acc + ext[0] (p_acc - p_prev[0]) + ext[2] (p_prev[0] - p_prev[1])
        + ext[4] (p_prev[1] - p_prev[2])
    (p_prev[0], [1], [2]: the fields accepted one, two and three steps earlier; ext from
    FilmHistory._prepare_step), supply cells at their pressure, F = F_acc (two-phase: a
    negative extrapolated pressure is replaced by half the accepted one). p_floor > -inf
    (the complementarity models' cavitation pressure): only cells pressurised in every
    accepted field the extrapolation uses are extrapolated, and not below p_floor, so the
    trial's cavitated set is the accepted one. Two-phase with ext[5] != 0 (the linear
    weight, set when the order is above 1): only cells fully filled (p above the
    saturation pressure at their temperature T, prm[3:7] the gas parameters) in every
    accepted field the extrapolation uses take the full order, the others the linear
    one: across the saturation kink of F(p) a higher order overshoots. extrapolated
    False: the accepted field itself (the weights taken as 0)."""
    n1, n2 = p.shape
    c1 = ext[0] if extrapolated else 0.0
    c2 = ext[2] if extrapolated else 0.0
    c3 = ext[4] if extrapolated else 0.0
    c_lin = ext[5] if (extrapolated and two_phase) else 0.0
    p1 = p_prev[0]
    p2 = p_prev[1]
    p3 = p_prev[2]
    if not two_phase and p_floor == -1e300:
        # the full-film models: every cell extrapolated, no floor -- the same arithmetic
        # as below without its branches, so that the loop vectorises (64x16: 7.8 -> ~4 us)
        for i in range(n1):
            pi = p[i]
            ai = p_acc[i]
            bi = p1[i]
            ci = p2[i]
            di = p3[i]
            for j in range(n2):
                pa = ai[j]
                pb = bi[j]
                pc = ci[j]
                pi[j] = pa + (c1 * (pa - pb) + c2 * (pb - pc) + c3 * (pc - di[j]))
            fi = fixed[i]
            for j in range(n2):
                if fi[j] >= 0:
                    pi[j] = pfix[i, j]
                F[i, j] = F_acc[i, j]
                dF[i, j] = 0.0
        return
    for i in range(n1):
        for j in range(n2):
            if fixed[i, j] >= 0:
                p[i, j] = pfix[i, j]
            else:
                pa = p_acc[i, j]
                pb = p1[i, j]
                pc = p2[i, j]
                pd = p3[i, j]
                on = (pa > p_floor and pb > p_floor and pc > p_floor
                      and (c3 == 0.0 or pd > p_floor))
                pn = pa + ((c1 * (pa - pb) + c2 * (pb - pc) + c3 * (pc - pd)) if on else 0.0)
                if c_lin != 0.0:
                    ps = saturation_pressure(T[i, j], prm[3], prm[4], prm[5], prm[6])
                    if not (pa > ps and pb > ps and pc > ps and (c3 == 0.0 or pd > ps)):
                        pn = pa + c_lin * (pa - pb)
                p[i, j] = pn if pn > p_floor else p_floor
                if pn < 0.0 and two_phase:
                    p[i, j] = 0.5 * pa
            F[i, j] = F_acc[i, j]
            dF[i, j] = 0.0


@jit
def solve_film(prm, open_lo, open_hi, T, p, F, dF, p_acc, F_acc, fixed, pfix, pb_lo, pb_hi,
               g1, c1, g2, c2, a_st, h, hdot, mask, w1, w2, stats, supply_out, flows,
               m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc, sb, sc, sw, sv, sch,
               dw, p_prev, ext):
    """Warm start, solve and balance one film in place.

    The trial field starts from the accepted one, extrapolated in time from the last
    accepted fields (_warm_start; ext[0] = ext[2] = ext[4] = 0: no extrapolation; ext[5]:
    the linear weight of the two-phase cells not filled throughout). It depends
    on the accepted history and dt only, so every trial of one time step still starts
    from the same field; ext[3] != 0: from p, F as they are (a Jacobian's difference
    solves, FilmHistory.hold_start). A
    two-phase solve that diverges (the update grows 1000-fold over its best) or stalls
    (no halving of the best update in TWO_PHASE_NO_PROGRESS iterations, or more than
    TWO_PHASE_STALL in all) restarts from the accepted field without extrapolation, then
    with the relaxation halved, up to TWO_PHASE_RETRIES times in all; a diverging
    full-film solve restarts once (from the extrapolated field) with the plain
    (not over-) corrected multigrid: the result stays a function of the state alone.

    m1 ... wm: multigrid level hierarchy (see multigrid.py and films._base); dw: the
    direct solver's scratch (direct.workspace_shape; (1, 1, 1, 1) for films it does not
    serve, or when FilmHistory.direct is off, the journal films' default). Two-phase films
    with few cells across and dw sized for them are solved by direct Newton (direct.py)
    first -- held starts (ext[3] != 0: the Jacobian's difference columns and chained
    Newton evaluations) only where ext[11] != 0 (the thrust films: by direct Newton they
    cost a journal film's run-ups more Newton work, see films._base.DIRECT_DEFAULT); one
    that does not converge in DIRECT_MAX_ITER goes on to the iterative solver, restarted
    from the accepted field.
    sb, sc, sw, sv, sch: the separable conjugate-gradient solver's plan and scratch
    (separable.py; sb of shape (1, 1): the film is not served). Full-film solves of films it
    serves go by it first; one that does not converge in separable.MAX_ITER goes on to the
    line-multigrid solver, restarted from the warm start. Its preconditioner is factored
    by a solve that finds none (ext[1] == 0; ext[1] <- 1) and serves the later solves,
    of this time step and the following ones, while its fits hold (separable.fits) and
    they converge in separable.FROZEN_MAX_ITER; else the solve factors its own.
    ext[1] != 0 (films the separable solver does not serve): the full-film line factors
    and multigrid hierarchy in the workspace were frozen at the last accepted state
    (build_full_film_operator) and serve as they are; a solve that has to build its own
    clears the flag.
    stats <- (iterations, relative update, residual, converged); flows <- (outflow at
    j = 0, outflow at j = n2, storage rate, balance error) in kg/s; supply_out[k] <- mass
    flow fed by supply feature k (kg/s) (film_balance). ext[6] != 0: a converged solve
    leaves the balance for later (ext[7] <- 2 if the separable CG converged, else 1;
    0 when the balance was formed here; FilmHistory.flows_on_demand). ext[8] > 0: the
    tolerance of this solve instead of prm[11] (reset to 0; ext[10] <- the tolerance
    used); ext[9] += the iterations; ext[11] != 0: held starts go by direct Newton too.
    """
    n1, n2 = p.shape
    model = int(prm[7])
    # the complementarity models keep the accepted cavitated set (see _warm_start)
    p_floor = prm[2] if (model == MODEL_REYNOLDS or model == MODEL_JFO) else -1e300
    for i in range(n1):
        if not open_lo:
            g2[i, 0] = 0.0
            c2[i, 0] = 0.0
        if not open_hi:
            g2[i, n2] = 0.0
            c2[i, n2] = 0.0
    if ext[3] == 0.0:
        _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, model == MODEL_TWO_PHASE,
                    p_floor, T, prm)
    else:
        # held start (FilmHistory.hold_start): p, F as the caller left them; restarts
        # below still go back to the accepted history's warm start
        for i in range(n1):
            for j in range(n2):
                dF[i, j] = 0.0
    inv_dt = prm[13]
    # ext[8] > 0: this solve's own tolerance (an element's looser residual solves,
    # elements._coupling), used once; ext[10] <- the tolerance used
    tol = ext[8] if ext[8] > 0.0 else prm[11]
    ext[8] = 0.0
    ext[10] = tol
    max_iter = int(prm[12])
    Fb_lo = prm[14]
    Fb_hi = prm[15]
    done = False        # a full-film solve converged by the separable CG
    if model == MODEL_TWO_PHASE:
        omega = prm[9]
        total = 0.0
        first_attempt = 0
        if workspace_fits(dw, n1) and (ext[3] == 0.0 or ext[11] != 0.0):
            update_fraction_field(p, T, F, dF, prm[3], prm[4], prm[5], prm[6])
            own_slope_field(c1, c2, a_st, h, hdot, inv_dt, Li[3])
            lim = DIRECT_MAX_ITER if DIRECT_MAX_ITER < max_iter else max_iter
            ok = solve_direct(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st,
                              h, hdot, F_acc, inv_dt, fixed, T, prm[3], prm[4], prm[5],
                              prm[6], tol, lim, Li, Lj, R, dw, w2, stats)
            total = stats[0]
            first_attempt = TWO_PHASE_RETRIES + 1 if ok else 1
        for attempt in range(first_attempt, TWO_PHASE_RETRIES + 1):
            if attempt > 0:
                # restart from the accepted field itself: near contact the extrapolation
                # can put the start where the iteration diverges whatever the relaxation
                # (turbocharger V2 fine grid, inner film at eps 0.95 in whip: 468
                # iterations from the extrapolated start, 9 from the accepted field);
                # then with the relaxation halved
                if attempt > 1:
                    omega *= 0.5
                _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, True, p_floor,
                            T, prm, False)
            update_fraction_field(p, T, F, dF, prm[3], prm[4], prm[5], prm[6])
            lim = max_iter
            if attempt < TWO_PHASE_RETRIES and lim > TWO_PHASE_STALL:
                lim = TWO_PHASE_STALL
            # a held start keeps the coarse hierarchy of the solve it is held at (while the
            # filled set stays); a restart from the accepted field builds its own
            keep = attempt == 0 and ext[3] != 0.0
            early = solve_smooth(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st,
                                 h, hdot, F_acc, inv_dt, fixed, True, T, prm[3], prm[4],
                                 prm[5], prm[6], omega, tol, lim, w1, w2, stats, m1, m2, off,
                                 first, ratio, A, wl, wm, Li, Si, Lj, R, bsrc, OVER, keep)
            total += stats[0]
            # restart only a diverged or stalled solve, not one that used up max_iter
            if stats[3] == 1.0 or not (early or lim < max_iter):
                break
        stats[0] = total
    elif model == MODEL_REYNOLDS or model == MODEL_JFO:
        solve_complementarity(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                              hdot, F_acc, inv_dt, fixed, mask, prm[2], model == MODEL_JFO,
                              prm[10], prm[8], tol, max_iter, T, w1, w2, stats, Li, Si,
                              Lj, m1, m2, off, first, ratio, A, wl, wm, R)
    else:
        used = 0.0
        if sb.shape[0] > 1:
            # the right-hand side and the warm start's residual (in the CG's workspace)
            if all_filled(F, F_acc):
                filled_source_residual(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                                       a_st, h, hdot, F_acc, inv_dt, fixed, bsrc, sw[3])
            else:
                linear_source_residual(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                                       a_st, h, hdot, F_acc, inv_dt, fixed, bsrc, sw[3])
            fresh = True
            lim = SEP.MAX_ITER if SEP.MAX_ITER < max_iter else max_iter
            if ext[1] != 0.0 and SEP.fits(g1, g2, sb, sv):
                # the preconditioner of an earlier solve (of this step or an earlier
                # one), while its fits still hold
                flim = SEP.FROZEN_MAX_ITER if SEP.FROZEN_MAX_ITER < lim else lim
                done = SEP.solve(p, bsrc, g1, g2, fixed, sb, sc, sw, sv, sch, tol, flim,
                                 stats, True)
                fresh = False
                used = stats[0]
                if not done:
                    _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, False,
                                p_floor, T, prm)
            if not done:
                ext[1] = 0.0
                if SEP.factor(g1, g2, fixed, sb, sc, sw, sv, sch):
                    ext[1] = 1.0
                    done = SEP.solve(p, bsrc, g1, g2, fixed, sb, sc, sw, sv, sch, tol, lim,
                                     stats, fresh)
                    used += stats[0]
            if not done:
                _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, False, p_floor,
                            T, prm)
        # attempts: the frozen operator (if any, with at most FROZEN_MAX_ITER iterations),
        # then one built for this state, then that with the plain (not over-) correction:
        # the over-corrected multigrid diverges on some semi-coarsened grids (an odd radial
        # count); each restarts from the same warm start
        frozen = ext[1] != 0.0 and sb.shape[0] == 1 and _frozen_fits(g1, g2, fixed, Li, Lj)
        for attempt in range(3):
            if done:
                break
            if attempt == 0 and not frozen:
                continue
            if attempt > 0:
                _warm_start(p, F, dF, p_acc, F_acc, p_prev, fixed, pfix, ext, False, p_floor,
                            T, prm)
            lim = max_iter
            if attempt == 0 and lim > FROZEN_MAX_ITER:
                lim = FROZEN_MAX_ITER
            over = 1.0 if attempt == 2 else OVER
            use_frozen = attempt == 0
            early = solve_smooth(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st,
                                 h, hdot, F_acc, inv_dt, fixed, False, T, 0.0, 0.0, 1.0, 1.0,
                                 prm[8], tol, lim, w1, w2, stats, m1, m2, off, first, ratio, A,
                                 wl, wm, Li, Si, Lj, R, bsrc, over, use_frozen)
            used += stats[0]
            if attempt > 0:
                # the workspace now holds this state's operator, not the frozen one
                ext[1] = 0.0
            if stats[3] == 1.0 or not (early or lim < max_iter):
                break
        stats[0] = used
    ext[9] += stats[0]      # the film's iterations so far (FilmHistory.iterations_total)
    if ext[6] == 0.0 or stats[3] != 1.0:
        film_balance(prm, p, F, g1, c1, g2, c2, pb_lo, pb_hi, a_st, h, hdot, F_acc, fixed,
                     supply_out, flows, R, bsrc, sw, stats, done)
        ext[7] = 0.0
    else:
        # the balance on demand (FilmHistory.flows_on_demand): what it needs stays in the
        # workspace until the next solve; a converged CG's residual in sw[3] among it
        ext[7] = 2.0 if done else 1.0


@jit
def film_balance(prm, p, F, g1, c1, g2, c2, pb_lo, pb_hi, a_st, h, hdot, F_acc, fixed,
                 supply_out, flows, R, bsrc, sw, stats, done):
    """Mass flows and balance of the last solve (reynolds.mass_flows) into ``flows`` and
    ``supply_out`` (kg/s), its normalised residual into stats[2]; ``done``: the solve
    converged by the separable CG, whose residual and scratch (sw[3], sw[4]) are at hand.
    Valid until the workspace's next solve (bsrc, R, F_acc and 1/dt = prm[13] as that
    solve left them)."""
    model = int(prm[7])
    p_skip = prm[2] if model == MODEL_REYNOLDS else -1e300
    full_film = model != MODEL_TWO_PHASE and model != MODEL_REYNOLDS and model != MODEL_JFO
    balances = R
    if full_film:
        # F = 1: the cell balances are the linear residual A p - b, which a converged
        # conjugate-gradient solve leaves in its workspace
        if done:
            balances = sw[3]
        else:
            linear_residual_field(p, bsrc, g1, g2, fixed, R)
    # scratch for the flow scales: the conjugate-gradient solve's, free once it converged
    # (sw[4], its last preconditioned residual); else none
    scales = sw[4] if done else R[:1, :1]
    mass_flows(p, F, g1, c1, g2, c2, pb_lo, pb_hi, prm[14], prm[15], a_st, h, hdot, F_acc,
               prm[13], fixed, p_skip, supply_out, flows, balances, full_film, scales)
    stats[2] = flows[4]


@jit
def balance_outputs(flows, scale, supply_out, out, first):
    """out[first:first + 4] <- the edge flows, storage rate and balance error flows[0:4]
    (kg/s) times ``scale`` (a thrust film solved on one segment: the whole ring), and the
    supply features' flows supply_out times it."""
    for k in range(supply_out.shape[0]):
        supply_out[k] *= scale
    for k in range(4):
        out[first + k] = flows[k] * scale


@jit
def balance_on_demand(prm, p, F, g1, c1, g2, c2, pb_lo, pb_hi, a_st, h, hdot, F_acc, F_kept,
                      fixed, w1, stats, supply_out, out, R, bsrc, sw, ext, first, i_residual,
                      scale):
    """The mass balance that the film's last solve left for later (ext[7] != 0,
    film_balance) into ``out`` (balance_outputs at ``first``; the normalised residual at
    ``i_residual``) and ``supply_out``; nothing if there is none pending. ext[7] = 3 or 4:
    a commit came after the solve, and its storage term takes the accepted fraction field
    of that solve from F_kept (FilmHistory.commit kept it there) instead of F_acc."""
    e = ext[7]
    if e == 0.0:
        return
    flows = w1[0, :5]
    F_old = F_kept if e > 2.0 else F_acc
    film_balance(prm, p, F, g1, c1, g2, c2, pb_lo, pb_hi, a_st, h, hdot, F_old, fixed,
                 supply_out, flows, R, bsrc, sw, stats, e == 2.0 or e == 4.0)
    balance_outputs(flows, scale, supply_out, out, first)
    out[i_residual] = stats[2]
    ext[7] = 0.0
