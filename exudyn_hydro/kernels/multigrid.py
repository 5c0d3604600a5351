"""Aggregation multigrid correction for the Newton-linearised finite-volume balance.

The line sweeps of reynolds.py damp errors that vary quickly across a line in a few
iterations, but smooth errors only slowly (factor ~0.9 per sweep on 64x16). After each
non-linear sweep this module removes the smooth part of the error of the linearised
balance  J dp = -R  with a V-cycle on a hierarchy of coarser grids:

* aggregates of 2 x 2 cells (or 2 x 1 / 1 x 2 where one index can no longer be halved),
  piecewise-constant prolongation, and Galerkin coarse operators A_c = P^T J P, so that a
  five-point stencil stays a five-point stencil (periodic in i, open in j);
* cells held at a fixed pressure take no correction and belong to no aggregate;
* one line-Gauss-Seidel sweep in each direction before and after the coarse correction,
  several on the coarsest grid.

Levels are stored in flat arrays with an offset per level (kernels allocate nothing):
cell (i, j) of level l is entry off[l] + i * m2[l] + j, with m1[l] x m2[l] cells;
r1[l], r2[l] (1 or 2) are the coarsening ratios from level l to l + 1.
Stencil arrays D (diagonal), W (coupling to i-1), E (i+1), S (j-1), N (j+1); inactive
coarse cells (no free fine cell) are identity rows (ACT = 0).
"""
import numpy as np

from .._jit import jit
from .reynolds import _own_slope_coefficient, _sum_conductance, _apply_update


#: Over-correction of the piecewise-constant prolongation. Aggregation coarse spaces
#: under-represent smooth errors (a constant per aggregate cannot follow a slope), so the
#: plain correction is too small; with lexicographic line sweeps 1.6 halved the iterations
#: on 64x16 journal films (1.0: 26, 1.3: 17, 1.6: 9-10, 1.9: 9-11 warm-started, full film).
#: With the zebra sweeps and V(1,1): 1.6 everywhere gives 5 / 5 warm iterations (full film
#: / two-phase, 64x16) and 7 / 6 on 128x32; 1.8 saves one on 128x32 but diverged on the
#: cold-started 120x9 thrust segment (1-D coarsening): do not raise it. The
#: energy-minimising step along the correction is ~1 (Galerkin) and doubled the
#: iterations: the over-shoot is what the next smoothing sweep needs.
OVER = 1.6
#: Extra over-correction (a factor on OVER) of the two-phase coarse correction in the filled
#: cells next to a degassed cell along i (the cavitation fronts). The aggregates there are
#: cut by the front, and even with the degassed cells following (_held_face) the correction
#: of the front cells stays too small. Warm-started iterations at tol 1e-7, orbit step
#: 0.126 rad (iters_study), 64x16 / 128x32: 1.0: 9.4 / 11.5, 1.2: 9.0 / 11.0, 1.5: 8.7 /
#: 10.6, 2.0: 9.7 / 11.2 (and at 0.8 / 0.95 eccentricity 1.0: 11.6 / 14.3 and 14.6 / 21.7,
#: 1.5: 10.8 / 12.7 and 13.5 / 18.8); on the front upstream only or on both sides: the same.
FRONT_OVER = 1.5
#: Line sweeps per level going down / coming up the V-cycle, and on the coarsest grid.
#: With the lexicographic sweeps V(1,0) with 4 coarsest sweeps needed the same iterations
#: as V(1,1); with the zebra sweeps V(1,1) saves one to two iterations of the fine cycle
#: (warm-started 64x16 full film 6 -> 5, jfo 8 -> 7; 128x32 two-phase 8 -> 6), and the
#: coarse sweeps cost little once the lines run in lockstep.
PRE_SWEEPS = 1
POST_SWEEPS = 1
COARSE_SWEEPS = 4


def plan_levels(n1, n2, min_cells=16):
    """Level sizes, offsets and ratios for an (n1, n2) grid (Python, called once)."""
    m1, m2, r1, r2 = [], [], [], []
    a, b = n1, n2
    while True:
        ca = 2 if (a % 2 == 0 and a >= 8) else 1
        cb = 2 if (b % 2 == 0 and b >= 4) else 1
        if (ca == 1 and cb == 1) or a * b <= min_cells:
            break
        a //= ca
        b //= cb
        m1.append(a)
        m2.append(b)
        r1.append(ca)
        r2.append(cb)
    # level 0 of these arrays is the first COARSE grid; ratios are fine -> coarse
    nl = len(m1)
    off = np.zeros(nl + 1, dtype=np.int64)
    for k in range(nl):
        off[k + 1] = off[k] + m1[k] * m2[k]
    ratio_next = np.ones((nl, 2), dtype=np.int64)
    for k in range(nl - 1):
        ratio_next[k, 0] = r1[k + 1]
        ratio_next[k, 1] = r2[k + 1]
    return dict(m1=np.array(m1, dtype=np.int64), m2=np.array(m2, dtype=np.int64), off=off,
                first=np.array([r1[0] if nl else 1, r2[0] if nl else 1], dtype=np.int64),
                ratio=ratio_next, size=int(off[-1]), nlevels=nl)


def allocate(plan):
    """Flat level arrays (16, size): D, W, E, S, N, B, X, ACT, then the line factors.

    Row 8: scratch of the line solves; rows 9-11: cp, 1/beta, z of the periodic i-lines
    (stored like the cells); row 12: the Sherman-Morrison scalars of i-line j at
    off[lv] + 2 j; rows 13-14: cp, 1/beta of the j-lines (stored like the cells).
    """
    return np.zeros((16, max(plan["size"], 1)))


@jit
def _factor_level(lv, m1, m2, off, A, wl):
    """Factor the i-lines and j-lines of level lv once per operator (rows 9-14 of A).

    Rows 9-11: cp, 1/beta, z of the periodic i-lines and rows 13-14: cp, 1/beta of the
    j-lines, all stored like the cells; row 12: the Sherman-Morrison scalars of i-line j
    at off[lv] + 2 j (periodic Thomas, Sherman-Morrison). The lines of one direction are
    eliminated in lockstep, the inner loop across lines (see reynolds.factor_lines).
    wl is unused (kept for the call signature).
    """
    n1 = m1[lv]
    n2 = m2[lv]
    o = off[lv]
    D = A[0]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    icp = A[9]
    iib = A[10]
    iz = A[11]
    sm = A[12]
    jcp = A[13]
    jib = A[14]
    kl = o + (n1 - 1) * n2
    for j in range(n2):
        k = o + j
        gamma = -D[k]
        sm[o + 2 * j] = W[k] / gamma
        iib[k] = 1.0 / (D[k] - gamma)
        icp[k] = E[k] * iib[k]
        iz[k] = gamma * iib[k]
        # modified diagonal of the last row, kept in the second scalar until used
        sm[o + 2 * j + 1] = W[k] * E[kl + j] / gamma
    for i in range(1, n1):
        last = i == n1 - 1
        for j in range(n2):
            k = o + i * n2 + j
            dd = D[k] - (sm[o + 2 * j + 1] if last else 0.0)
            bb = 1.0 / (dd - W[k] * icp[k - n2])
            iib[k] = bb
            icp[k] = E[k] * bb
            iz[k] = ((E[k] if last else 0.0) - W[k] * iz[k - n2]) * bb
    for i in range(n1 - 2, -1, -1):
        for j in range(n2):
            k = o + i * n2 + j
            iz[k] -= icp[k] * iz[k + n2]
    for j in range(n2):
        sm[o + 2 * j + 1] = 1.0 / (1.0 + iz[o + j] + sm[o + 2 * j] * iz[kl + j])
    for j in range(n2):
        for i in range(n1):
            k = o + i * n2 + j
            bb = 1.0 / (D[k] - (S[k] * jcp[k - 1] if j > 0 else 0.0))
            jib[k] = bb
            jcp[k] = N[k] * bb


@jit
def _line_sweeps(lv, m1, m2, off, A, wl, wm):
    """One zebra line-GS sweep of level lv (in place on X): i-lines, then j-lines.

    Lines of one colour are independent and solved in lockstep (see
    reynolds.sweep_linear); row 8 of A is the scratch of the line solves.
    """
    n1 = m1[lv]
    n2 = m2[lv]
    o = off[lv]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    B = A[5]
    X = A[6]
    T = A[8]
    icp = A[9]
    iib = A[10]
    iz = A[11]
    sm = A[12]
    jcp = A[13]
    jib = A[14]
    fac = wm[0]
    for c in range(2):
        for i in range(n1):
            for j in range(c, n2, 2):
                k = o + i * n2 + j
                r = (B[k] - (S[k] * X[k - 1] if j > 0 else 0.0)
                     - (N[k] * X[k + 1] if j < n2 - 1 else 0.0))
                T[k] = (r - W[k] * T[k - n2]) * iib[k] if i > 0 else r * iib[k]
        for i in range(n1 - 2, -1, -1):
            for j in range(c, n2, 2):
                k = o + i * n2 + j
                T[k] -= icp[k] * T[k + n2]
        for j in range(c, n2, 2):
            fac[j] = (T[o + j] + sm[o + 2 * j] * T[o + (n1 - 1) * n2 + j]) * sm[o + 2 * j + 1]
        for i in range(n1):
            for j in range(c, n2, 2):
                k = o + i * n2 + j
                X[k] = T[k] - fac[j] * iz[k]
    for c in range(2):
        # the j-lines one at a time along their contiguous rows (reynolds.sweep_lines)
        for i in range(c, n1, 2):
            for j in range(n2):
                k = o + i * n2 + j
                km = k - n2 if i > 0 else k + (n1 - 1) * n2
                kp = k + n2 if i < n1 - 1 else k - (n1 - 1) * n2
                r = B[k] - W[k] * X[km] - E[k] * X[kp]
                T[k] = (r - S[k] * T[k - 1]) * jib[k] if j > 0 else r * jib[k]
            for j in range(n2 - 2, -1, -1):
                k = o + i * n2 + j
                T[k] -= jcp[k] * T[k + 1]
            for j in range(n2):
                k = o + i * n2 + j
                X[k] = T[k]


@jit
def _residual_restrict(lv, m1, m2, off, ratio, A):
    """B of level lv+1 <- aggregated residual B - A X of level lv; X of lv+1 <- 0."""
    n1 = m1[lv]
    n2 = m2[lv]
    o = off[lv]
    c2 = m2[lv + 1]
    oc = off[lv + 1]
    q1 = ratio[lv, 0]
    q2 = ratio[lv, 1]
    # ratios are 1 or 2: shifts instead of integer divisions (~30 cycles each)
    s1 = q1 >> 1
    s2 = q2 >> 1
    D = A[0]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    B = A[5]
    X = A[6]
    for k in range(oc, off[lv + 2]):
        B[k] = 0.0
        X[k] = 0.0
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            k = o + i * n2 + j
            r = B[k] - D[k] * X[k] - W[k] * X[o + im * n2 + j] - E[k] * X[o + ip * n2 + j]
            if j > 0:
                r -= S[k] * X[k - 1]
            if j < n2 - 1:
                r -= N[k] * X[k + 1]
            B[oc + (i >> s1) * c2 + (j >> s2)] += r


@jit
def _finish_level(lv, m1, m2, off, A):
    """Make cells without free fine cells identity rows and cut the couplings into them."""
    c1 = m1[lv]
    c2 = m2[lv]
    o = off[lv]
    D = A[0]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    ACT = A[7]
    for k in range(o, off[lv + 1]):
        if ACT[k] == 0.0 or D[k] <= 0.0:
            D[k] = 1.0
            W[k] = 0.0
            E[k] = 0.0
            S[k] = 0.0
            N[k] = 0.0
            ACT[k] = 0.0
    # couplings into inactive cells carry no correction
    for i in range(c1):
        im = i - 1 if i > 0 else c1 - 1
        ip = i + 1 if i < c1 - 1 else 0
        for j in range(c2):
            k = o + i * c2 + j
            if ACT[o + im * c2 + j] == 0.0:
                W[k] = 0.0
            if ACT[o + ip * c2 + j] == 0.0:
                E[k] = 0.0
            if j > 0 and ACT[k - 1] == 0.0:
                S[k] = 0.0
            if j < c2 - 1 and ACT[k + 1] == 0.0:
                N[k] = 0.0


@jit
def _galerkin(lv, m1, m2, off, ratio, A):
    """Stencil of level lv+1 = P^T A P of level lv (piecewise-constant P)."""
    n1 = m1[lv]
    n2 = m2[lv]
    o = off[lv]
    c2 = m2[lv + 1]
    oc = off[lv + 1]
    q1 = ratio[lv, 0]
    q2 = ratio[lv, 1]
    # ratios are 1 or 2: shifts instead of integer divisions (~30 cycles each)
    s1 = q1 >> 1
    s2 = q2 >> 1
    D = A[0]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    ACT = A[7]
    for k in range(oc, off[lv + 2]):
        D[k] = 0.0
        W[k] = 0.0
        E[k] = 0.0
        S[k] = 0.0
        N[k] = 0.0
        ACT[k] = 0.0
    for i in range(n1):
        a1 = i >> s1
        am = (i - 1 if i > 0 else n1 - 1) >> s1
        ap = (i + 1 if i < n1 - 1 else 0) >> s1
        for j in range(n2):
            k = o + i * n2 + j
            if ACT[k] == 0.0:
                continue
            a2 = j >> s2
            kc = oc + a1 * c2 + a2
            ACT[kc] = 1.0
            d = D[k]
            if am == a1:
                d += W[k]
            else:
                W[kc] += W[k]
            if ap == a1:
                d += E[k]
            else:
                E[kc] += E[k]
            if j > 0:
                if (j - 1) >> s2 == a2:
                    d += S[k]
                else:
                    S[kc] += S[k]
            if j < n2 - 1:
                if (j + 1) >> s2 == a2:
                    d += N[k]
                else:
                    N[kc] += N[k]
            D[kc] += d
    _finish_level(lv + 1, m1, m2, off, A)


@jit
def _prolong(lv, m1, m2, off, ratio, A, over):
    """X of level lv += over * X of level lv+1 (piecewise constant, active cells)."""
    n1 = m1[lv]
    n2 = m2[lv]
    o = off[lv]
    c2 = m2[lv + 1]
    oc = off[lv + 1]
    q1 = ratio[lv, 0]
    q2 = ratio[lv, 1]
    # ratios are 1 or 2: shifts instead of integer divisions (~30 cycles each)
    s1 = q1 >> 1
    s2 = q2 >> 1
    X = A[6]
    ACT = A[7]
    for i in range(n1):
        for j in range(n2):
            k = o + i * n2 + j
            if ACT[k] != 0.0:
                X[k] += over * X[oc + (i >> s1) * c2 + (j >> s2)]


@jit
def v_cycle(nl, m1, m2, off, ratio, A, wl, wm, coarse_sweeps, over):
    """Approximately solve level 0 (A[5] right-hand side) into A[6], starting from 0;
    ``over``: over-correction of the prolongations (OVER, or 1 after a divergence)."""
    o = off[0]
    for k in range(o, off[1]):
        A[6, k] = 0.0
    for lv in range(nl - 1):
        for s in range(PRE_SWEEPS):
            _line_sweeps(lv, m1, m2, off, A, wl, wm)
        _residual_restrict(lv, m1, m2, off, ratio, A)
    for s in range(coarse_sweeps):
        _line_sweeps(nl - 1, m1, m2, off, A, wl, wm)
    for lv in range(nl - 2, -1, -1):
        _prolong(lv, m1, m2, off, ratio, A, over)
        for s in range(POST_SWEEPS):
            _line_sweeps(lv, m1, m2, off, A, wl, wm)


@jit
def _takes_correction(fixed, F, i, j, two_phase):
    """Cells the coarse correction acts on: free, and for two-phase fully filled.

    In degassed cells (F < 1) the balance is carried by the upwinded Couette flux, which
    the line sweeps resolve in one pass along the flow; a smooth coarse correction across
    the saturation kink of F(p) only makes Newton cycle there (measured: stalls at 2e-2;
    with the kink-limited update and every free cell in P^T J P, rebuilt when the filled
    set changes: 10.3 warm iterations at orbit step 0.126 rad on 64x16 against 9.4 with
    them left out). They enter the coarse operator only through the faces to the filled
    cells, as cells that follow the correction (_held_face).
    """
    if fixed[i, j] >= 0:
        return False
    if two_phase and F[i, j] < 1.0:
        return False
    return True


@jit
def _couple(D, lo, hi, K, L, g):
    """A fine face of conductance g between aggregate K and its lower neighbour L on the
    coarse stencils (lo, hi: the coupling rows towards the lower and the upper side);
    inside one aggregate it cancels."""
    if K != L:
        D[K] += g
        D[L] += g
        lo[K] -= g
        hi[L] -= g


#: What a cell without correction next to one with it does in the coarse operator
#: (_held_face): held (Dirichlet) or follows as a two-phase degassed cell. (The JFO
#: analogue, a cavitated cell whose film fraction follows, saved 2-4 % of the warm
#: iterations but diverged on the cold-started 1-D pocket of test_jfo_pocket: the
#: fraction is clipped to [0, 1] and updated only by the next point sweep.)
FOLLOW_NONE = 0
FOLLOW_TWO_PHASE = 1
#: Smallest fraction of the face conductance a following degassed cell leaves on the
#: coarse diagonal: keeps the coarse operator of a filled island between re-forming
#: fronts (or a steady film, whose degassed cells have no storage) away from singular.
#: Journal fronts at run-up steps give 0.45-0.55, so it does not act there.
FOLLOW_MIN = 0.25


@jit
def _held_face(g, cin, i, j, fixed, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, follow):
    """Diagonal term of a filled cell's coarse row from its face (conductance g) to the
    neighbour (i, j) that takes no correction.

    A supply cell is held: the face adds g (Dirichlet). A degassed cell (two-phase,
    F < 1) follows: a pressure change e of the filled cell moves it by g e / J with J its
    own Newton diagonal (Poiseuille plus dF times the upwinded Couette outflow and
    storage), which changes its flows into the filled cell by (g + u) g e / J, u = c dF
    if the Couette flow runs from it into the filled cell. Eliminating it (a one-cell Schur
    complement) leaves g (1 - (g + u) / J): about g where the film ruptures (u = 0) but
    much less where it re-forms (the degassed cell delivers a fixed Couette flux, a
    Neumann condition for the filled region). Treating it as Dirichlet there made the
    coarse correction too stiff at the reformation front: the slow mode of the two-phase
    iteration (contraction ~0.4 per iteration vs 0.26 for the full film).
    """
    if follow == FOLLOW_NONE or F[i, j] >= 1.0 or fixed[i, j] >= 0:
        return g
    ks = _own_slope_coefficient(i, j, c1, c2, a_st, h, hdot, inv_dt)
    u = cin * dF[i, j]
    # the coarse correction is smooth, so the degassed cell's neighbours across the flow
    # (j) move with it: its diagonal without the j faces
    jd = g1[i, j] + g1[i + 1 if i < g1.shape[0] - 1 else 0, j] + dF[i, j] * ks
    r = 1.0 - (g + u) / jd if jd > 0.0 else 0.0
    return g * (r if r > FOLLOW_MIN else FOLLOW_MIN)


@jit
def build_coarse(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, two_phase,
                 nl, m1, m2, off, first, ratio, A, wl):
    """build_coarse_follow with the two-phase degassed cells following (two_phase) or
    every cell without correction held."""
    build_coarse_follow(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, two_phase,
                        FOLLOW_TWO_PHASE if two_phase else FOLLOW_NONE,
                        nl, m1, m2, off, first, ratio, A, wl)


@jit
def build_coarse_follow(p, F, dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt, fixed, two_phase,
                        follow, nl, m1, m2, off, first, ratio, A, wl):
    """Aggregate the fine Newton Jacobian into the coarse stencils of every level.

    The first coarse level is P^T J P over the cells that take corrections
    (_takes_correction): there the Newton Jacobian is the full-film conductance matrix
    (the two-phase slope dF/dp is zero in filled cells), so P^T J P is a sum over the fine
    faces: a face inside an aggregate cancels, a face between two aggregates couples them,
    a face to a cell without correction (supply, degassed) or an open edge adds its
    conductance to the diagonal only. One pass over the faces, no per-cell branching on
    the neighbours' aggregates.
    """
    if nl == 0:
        return
    n1, n2 = p.shape
    # ratios are 1 or 2: shifts instead of integer divisions (~30 cycles each)
    s1 = first[0] >> 1
    s2 = first[1] >> 1
    cm2 = m2[0]
    o = off[0]
    D = A[0]
    W = A[1]
    E = A[2]
    S = A[3]
    N = A[4]
    ACT = A[7]
    for k in range(o, off[1]):
        D[k] = 0.0
        W[k] = 0.0
        E[k] = 0.0
        S[k] = 0.0
        N[k] = 0.0
        ACT[k] = 0.0
    # one pass, the previous cell's correction test carried along j: with a helper call
    # per face side (_face_sides, _coarse_face: four per cell) it took 46 us on 64x16,
    # 12 now
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        a1 = o + (i >> s1) * cm2
        am = o + (im >> s1) * cm2
        t_prev = False      # cell (i, j - 1) takes corrections
        for j in range(n2):
            tk = _takes_correction(fixed, F, i, j, two_phase)
            tl = _takes_correction(fixed, F, im, j, two_phase)
            K = a1 + (j >> s2)
            # face i-1/2 to the cell (im, j): inside an aggregate it cancels, between two
            # it couples them, to a cell without correction it adds its held part to the
            # diagonal of the side with correction
            g = g1[i, j]
            if tk:
                ACT[K] = 1.0
                if tl:
                    _couple(D, W, E, K, am + (j >> s2), g)
                else:
                    c = c1[i, j]
                    D[K] += _held_face(g, c if c > 0.0 else 0.0, im, j, fixed, F, dF, g1, c1,
                                       g2, c2, a_st, h, hdot, inv_dt, follow)
            elif tl:
                c = c1[i, j]
                D[am + (j >> s2)] += _held_face(g, -c if c < 0.0 else 0.0, i, j, fixed, F,
                                                dF, g1, c1, g2, c2, a_st, h, hdot, inv_dt,
                                                follow)
            # face j-1/2: the open (or sealed, g2 = 0) edge for j = 0, else to (i, j - 1)
            if j == 0:
                if tk:
                    D[K] += g2[i, 0]
            else:
                g = g2[i, j]
                L = a1 + ((j - 1) >> s2)
                if tk:
                    if t_prev:
                        _couple(D, S, N, K, L, g)
                    else:
                        c = c2[i, j]
                        D[K] += _held_face(g, c if c > 0.0 else 0.0, i, j - 1, fixed, F, dF,
                                           g1, c1, g2, c2, a_st, h, hdot, inv_dt, follow)
                elif t_prev:
                    c = c2[i, j]
                    D[L] += _held_face(g, -c if c < 0.0 else 0.0, i, j, fixed, F, dF, g1, c1,
                                       g2, c2, a_st, h, hdot, inv_dt, follow)
            t_prev = tk
        if t_prev:
            D[a1 + ((n2 - 1) >> s2)] += g2[i, n2]
    _finish_level(0, m1, m2, off, A)
    for lv in range(nl - 1):
        _galerkin(lv, m1, m2, off, ratio, A)
    for lv in range(nl):
        _factor_level(lv, m1, m2, off, A, wl)


@jit
def apply_coarse(p, F, dF, R, fixed, two_phase, T, r0, alpha_b, p0, T0,
                 nl, m1, m2, off, first, ratio, A, wl, wm, over):
    """Restrict the fine residual R (kg/s), V-cycle on the built hierarchy, add the correction
    times ``over`` (OVER; 1.0 is the safe plain correction).

    Returns the largest |dp| applied (Pa).
    """
    if nl == 0:
        return 0.0
    n1, n2 = p.shape
    q1 = first[0]
    q2 = first[1]
    # ratios are 1 or 2: shifts instead of integer divisions (~30 cycles each)
    s1 = q1 >> 1
    s2 = q2 >> 1
    cm2 = m2[0]
    o = off[0]
    B = A[5]
    ACT = A[7]
    for k in range(o, off[1]):
        B[k] = 0.0
    for i in range(n1):
        a1 = i >> s1
        for j in range(n2):
            kc = o + a1 * cm2 + (j >> s2)
            if ACT[kc] == 0.0 or not _takes_correction(fixed, F, i, j, two_phase):
                continue
            B[kc] -= R[i, j]
    v_cycle(nl, m1, m2, off, ratio, A, wl, wm, COARSE_SWEEPS, over)
    X = A[6]
    big = 0.0
    for i in range(n1):
        for j in range(n2):
            if ACT[o + (i >> s1) * cm2 + (j >> s2)] != 0.0 and _takes_correction(fixed, F, i, j,
                                                                             two_phase):
                dlt = over * X[o + (i >> s1) * cm2 + (j >> s2)]
                if two_phase:
                    # a filled cell next to a degassed one along the flow: the front
                    im = i - 1 if i > 0 else n1 - 1
                    ip = i + 1 if i < n1 - 1 else 0
                    if F[im, j] < 1.0 or F[ip, j] < 1.0:
                        dlt *= FRONT_OVER
                c = _apply_update(p, F, dF, i, j, dlt, two_phase, T, r0, alpha_b, p0, T0)
                if c > big:
                    big = c
    return big
