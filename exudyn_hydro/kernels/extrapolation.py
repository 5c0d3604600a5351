"""Warm-start extrapolation in time: Lagrange weights on the accepted history.

The trial field of a time step (film_solve._warm_start) is

    p = p_n + c1 (p_n - p_n-1) + c2 (p_n-1 - p_n-2) + c3 (p_n-2 - p_n-3),

the polynomial through the accepted fields at t_n, t_n - h1, t_n - h1 - h2 and
t_n - h1 - h2 - h3 (s) evaluated at t_n + dt. A kernel rather than Python because every
film computes it once per time step (Python: ~12 us, a tenth of a warm full-film solve).
``shift_history`` moves the accepted fields one place back at a commit, so that they are
the p_n, p_n-1, ... the next warm start extrapolates from, and measures their third
difference in the same pass; ``predicted_start`` and ``field_sensitivity`` extrapolate a
Jacobian column's start from the previous Jacobian's field derivatives, ``moved_start`` a
chained Newton residual's start from the previous residual's field.
"""
import math

from .._jit import jit

INF = float("inf")


@jit
def extrapolation_weights(order, n_commits, dt, h1, h2, h3):
    """(c1, c2, c3) of the warm start of the given polynomial order (3, 2, 1, or 0: none),
    lowered to what the history holds (n_commits accepted fields) and to where
    neighbouring steps differ by at most a factor 2; none where a step is infinite
    (steady) or where dt is more than twice the last step (a guess, not an
    extrapolation). Steps dt, h1, h2, h3 in s. Equal steps: (1, 0, 0) at order 1,
    (2, -1, 0) at order 2, (3, -3, 1) at order 3."""
    order = min(order, n_commits - 1)
    if order < 1 or dt == INF or h1 == INF or dt > 2.0 * h1:
        return 0.0, 0.0, 0.0
    # nodes t_k - t_n (tau[0] = 0) of the steps that qualify
    t1 = -h1
    t2 = 0.0
    t3 = 0.0
    n = 1
    if order >= 2 and h2 != INF and not (h2 > 2.0 * h1 or h1 > 2.0 * h2):
        t2 = t1 - h2
        n = 2
        if order >= 3 and h3 != INF and not (h3 > 2.0 * h2 or h2 > 2.0 * h3):
            t3 = t2 - h3
            n = 3
    tau = (0.0, t1, t2, t3)
    L1 = 0.0
    L2 = 0.0
    L3 = 0.0
    for k in range(1, n + 1):
        w = 1.0
        for m in range(n + 1):
            if m != k:
                w *= (dt - tau[m]) / (tau[k] - tau[m])
        if k == 1:
            L1 = w
        elif k == 2:
            L2 = w
        else:
            L3 = w
    c3 = -L3
    c2 = c3 - L2
    c1 = c2 - L1
    return c1, c2, c3


@jit
def shift_history(p, F, p_acc, F_acc, p_prev, fixed, third):
    """Commit the trial fields: the accepted pressures move one place back in the history
    (p_prev[2] <- p_prev[1] <- p_prev[0] <- p_acc), then p_acc <- p and F_acc <- F
    (Pa, -). One call instead of five numpy copies at every film's commit.

    ``third``: also return, from the same pass, max |p_n - 3 p_n-1 + 3 p_n-2 - p_n-3|
    over the free cells (fixed < 0) relative to the span of p_n (-), the new history's
    third difference: the error a quadratic warm start leaves, which a cubic one
    removes (at equal steps); near the solve tolerance it is noise, which the cubic
    amplifies (FilmHistory's cubic gate). Else 0."""
    n1, n2 = p.shape
    h0 = p_prev[0]
    h1 = p_prev[1]
    h2 = p_prev[2]
    big = 0.0
    lo = p[0, 0]
    hi = lo
    for i in range(n1):
        for j in range(n2):
            pd = h1[i, j]
            pc = h0[i, j]
            pb = p_acc[i, j]
            pa = p[i, j]
            h2[i, j] = pd
            h1[i, j] = pc
            h0[i, j] = pb
            p_acc[i, j] = pa
            F_acc[i, j] = F[i, j]
            if third:
                lo = pa if pa < lo else lo
                hi = pa if pa > hi else hi
                if fixed[i, j] < 0:
                    d = abs(pa - 3.0 * pb + 3.0 * pc - pd)
                    big = d if d > big else big
    if not third:
        return 0.0
    return big / (hi - lo) if hi > lo else 0.0


@jit
def predicted_start(base, sens, h, start):
    """start <- base + h sens (Pa): a Jacobian column's start from the base solve's field
    and the field's derivative with respect to the column's kinematics entry (sens, Pa
    per unit of the entry; h the entry's step), except where that would be at or below
    zero absolute pressure (the two-phase F(p) has no slope to leave it by): there the
    base itself, for every model alike (elements._coupling)."""
    n1, n2 = base.shape
    for i in range(n1):
        for j in range(n2):
            b = base[i, j]
            s = sens[i, j] * h + b
            start[i, j] = s if s > 0.0 else b


@jit
def field_sensitivity(p, base, inv_h, sens):
    """sens <- (p - base) inv_h, the field's difference quotient of a Jacobian column
    (Pa per unit of its kinematics entry; inv_h = 1 / step); returns True if every
    value is finite."""
    n1, n2 = p.shape
    finite = True
    for i in range(n1):
        for j in range(n2):
            s = (p[i, j] - base[i, j]) * inv_h
            sens[i, j] = s
            finite = finite and math.isfinite(s)
    return finite


@jit
def moved_start(base, start, sens, known, kin, kin_from, dk):
    """start <- base + sum_k dk_k sens[k] (Pa), dk = kin - kin_from on the entries whose
    field derivative is known (``known``; dk: scratch of kin's size): a field solved at
    the kinematics kin_from carried to kin to first order, with the derivatives sens (Pa
    per unit of each kinematics entry) of the last Jacobian's columns. A cell that would
    fall to zero absolute pressure or below keeps the base value (see predicted_start)."""
    n1, n2 = base.shape
    for i in range(n1):
        for j in range(n2):
            start[i, j] = base[i, j]
    for k in range(kin.shape[0]):
        d = kin[k] - kin_from[k] if known[k] else 0.0
        dk[k] = d
        if d == 0.0:
            continue
        sk = sens[k]
        for i in range(n1):
            for j in range(n2):
                start[i, j] += d * sk[i, j]
    for i in range(n1):
        for j in range(n2):
            if not start[i, j] > 0.0:
                start[i, j] = base[i, j]
