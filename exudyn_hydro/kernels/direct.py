"""Direct Newton solve of the two-phase balance (paper eq. (22)) for films with few cells across.

The line sweeps and multigrid correction of film_solve.solve_smooth contract the error by
~0.25 per iteration. On films with few cells in the open direction (n2 <= DIRECT_MAX_N2,
the coarse grids of the run-ups) the Newton Jacobian of the whole field is cheap to
solve exactly: ordered line by line along the periodic index i, it is block tridiagonal
and periodic, with dense n2 x n2 diagonal blocks (the tridiagonal couplings along j
fill in) and diagonal coupling blocks (the neighbours along i). One block elimination
with the last block row as the border (the periodic closure) costs ~6 n2^3 per line.
Newton then converges quadratically, except where cells cross the saturation kink of
F(p), where the same limited update as the sweeps (reynolds._apply_update) applies.
Per film (FilmHistory.direct): off by default for journal films (films._base.DIRECT_DEFAULT
says why), on for two-phase thrust films (films.thrust.ThrustFilm._DIRECT_DEFAULT).
Measured on warm-started 24x6 journal solves along a whirl orbit (orbit step 0.1 / 0.03
rad), full Newton at every iteration: 3.6 / 2.3 iterations against 6.8 / 4.9 multigrid
iterations, the same field to 2e-8 of its span; with the chord steps below 5.0 / 4.2
(cheaper) iterations and 0.67 / 0.62 of the multigrid solve's time. On a 64x16 journal
film (orbit step 0.1 rad) it is twice the multigrid's time: its cavitation fronts move
cells across the kink and force factorings (~0.25 ms each, session 20). A thrust film's cavitated
zones are small (the bench's 160 x 14 films: ~150 of 2240 cells): there the chord steps
(23 us a step against 165 us a line-multigrid iteration) carry nearly every solve, and
a factoring comes every ~11 solves.

Matrix entries are those of reynolds._newton_row in both directions (kg/s per Pa):
Poiseuille conductances plus the upwinded Couette couplings c dF of the neighbours the
flow comes from, and the cell's own slope dF K on the diagonal; supply cells are
identity rows. A row whose diagonal would not be positive (a closing gap's storage
slope) gets the sum of its couplings instead.
"""
from .._jit import jit, jit_inline, jit_slp
from .reynolds import residual_field, span_of, _apply_update

#: Films with at most this many cells in the open direction can be solved by direct
#: Newton (a factoring costs ~6 n2^3 per line, a chord step ~6 n2^2; 16 takes the thrust
#: bench's 14 radial nodes and the 64x16 journal grid).
DIRECT_MAX_N2 = 16
#: Newton iterations before a direct solve gives up (the caller then falls back to the
#: iterative solver); warm solves take 2-5.
DIRECT_MAX_ITER = 30
#: An iteration reuses the factors of the last factored one (a chord step) when the last
#: update fell below CHORD_RATE times the one before and no cell crossed the saturation
#: kink in it; else it factors its own Jacobian. A solve starts with chord steps on the
#: factors kept at the film's last commit (none before the first: workspace zero).
CHORD_RATE = 0.1
#: Bookkeeping cells in the last block of each half of the workspace, [2 n1, 0, k]:
#: the factors are valid; factored since the last commit (working half); the 1/dt (1/s)
#: of that factoring.
VALID, FACTORED, INV_DT = 0, 1, 2
#: The block products run through _gemv16 (which reads 16 entries of every row, those
#: past a row's end from the next row or block) for films with at least this many cells
#: across, where those reads stay inside the workspace half.
GEMV16_MIN_N2 = 4


def workspace_shape(n1, n2):
    """Shape of the direct solver's scratch for an (n1, n2) film ((1, 1, 1, 1): none):
    [0] the factors of the solve in progress, [1] those the last commit kept; each half
    holds 2 n1 + 1 blocks (n2, n2 + 2), see _solve_blocks."""
    if n2 > DIRECT_MAX_N2 or n1 < 3:
        return (1, 1, 1, 1)
    return (2, 2 * n1 + 1, n2, n2 + 2)


@jit
def workspace_fits(dw, n1):
    """True if dw (one of the film's scratch arrays) is a direct workspace of
    workspace_shape for a film of n1 lines (else the film is not solved directly)."""
    return dw.shape[1] == 2 * n1 + 1


@jit
def _assemble(F, dF, g1, c1, g2, c2, fixed, Ks, Ld, Ud, Dg, Sd, Nd):
    """Newton Jacobian entries per cell: diagonal Dg, couplings to (i-1, j) Ld, (i+1, j)
    Ud, (i, j-1) Sd, (i, j+1) Nd (kg/s per Pa)."""
    n1, n2 = F.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                Dg[i, j] = 1.0
                Ld[i, j] = 0.0
                Ud[i, j] = 0.0
                Sd[i, j] = 0.0
                Nd[i, j] = 0.0
                continue
            c = c1[i, j]
            lw = -g1[i, j] - (c * dF[im, j] if c > 0.0 else 0.0)
            c = c1[ip, j]
            le = -g1[ip, j] + (c * dF[ip, j] if c < 0.0 else 0.0)
            ls = 0.0
            ln = 0.0
            if j > 0:
                c = c2[i, j]
                ls = -g2[i, j] - (c * dF[i, j - 1] if c > 0.0 else 0.0)
            if j < n2 - 1:
                c = c2[i, j + 1]
                ln = -g2[i, j + 1] + (c * dF[i, j + 1] if c < 0.0 else 0.0)
            dd = g1[i, j] + g1[ip, j] + g2[i, j] + g2[i, j + 1] + dF[i, j] * Ks[i, j]
            # a closing gap can make the storage slope negative: keep the pivot positive
            # (a filled cell next to degassed ones is not diagonally dominant, and must
            # not be made so: that is no longer Newton's matrix)
            Dg[i, j] = dd if dd > 0.0 else abs(lw) + abs(le) + abs(ls) + abs(ln) + 1e-30
            Ld[i, j] = lw
            Ud[i, j] = le
            Sd[i, j] = ls
            Nd[i, j] = ln


@jit_inline
def _matvec_t(WT, t, y, n):
    """y <- W t from the transpose WT of W (n x n): a sum of the contiguous rows of WT,
    all n entries of y advancing together. As n dependent chains of additions (one
    row of W at a time) the chord step was latency-bound."""
    for a in range(n):
        y[a] = 0.0
    _add_product(WT, t, y, n, 1.0, False)


@jit_inline
def _add_product(WT, t, y, n, s, scaled):
    """y <- y + s W D t as _gemv16 (the same sums), by _gemv16 where it applies, else
    row by row."""
    if GEMV16_MIN_N2 <= n <= 16:
        _gemv16(WT, t, y, n, s, scaled)
        return
    for b in range(n):
        v = s * t[b]
        row = WT[b]
        c = row[n + 1] if scaled else 1.0
        for a in range(n):
            y[a] += (row[a] * c) * v


@jit_inline
def _gemv16(WT, t, y, n, s, scaled):
    """y <- y + s W D t for n <= 16, from the transpose WT of W (rows of at least
    n + 2 and 16 entries; those from n on are read and dropped); s = +-1; D = diag(c)
    with c[b] = WT[b, n + 1] if ``scaled`` (a line's couplings U kept beside its inverse
    block, see _solve_blocks) else 1. Exact: the sum is that of y[a] += (W[a, b] c[b])
    (s t[b]) row by row, the rounding of a stored W D. Sixteen named sums, which the SLP
    vectoriser turns into four 4-wide ones where it is inlined (_resolve, _solve_blocks:
    jit_slp; 6.5 against 12.7 us for 160 products of 14 x 14 called, less inlined): a
    loop over y's entries would go through memory at every row of WT."""
    y0 = y[0] if n > 0 else 0.0
    y1 = y[1] if n > 1 else 0.0
    y2 = y[2] if n > 2 else 0.0
    y3 = y[3] if n > 3 else 0.0
    y4 = y[4] if n > 4 else 0.0
    y5 = y[5] if n > 5 else 0.0
    y6 = y[6] if n > 6 else 0.0
    y7 = y[7] if n > 7 else 0.0
    y8 = y[8] if n > 8 else 0.0
    y9 = y[9] if n > 9 else 0.0
    y10 = y[10] if n > 10 else 0.0
    y11 = y[11] if n > 11 else 0.0
    y12 = y[12] if n > 12 else 0.0
    y13 = y[13] if n > 13 else 0.0
    y14 = y[14] if n > 14 else 0.0
    y15 = y[15] if n > 15 else 0.0
    for b in range(n):
        v = s * t[b]
        row = WT[b]
        c = row[n + 1] if scaled else 1.0
        y0 += (row[0] * c) * v
        y1 += (row[1] * c) * v
        y2 += (row[2] * c) * v
        y3 += (row[3] * c) * v
        y4 += (row[4] * c) * v
        y5 += (row[5] * c) * v
        y6 += (row[6] * c) * v
        y7 += (row[7] * c) * v
        y8 += (row[8] * c) * v
        y9 += (row[9] * c) * v
        y10 += (row[10] * c) * v
        y11 += (row[11] * c) * v
        y12 += (row[12] * c) * v
        y13 += (row[13] * c) * v
        y14 += (row[14] * c) * v
        y15 += (row[15] * c) * v
    if n > 0:
        y[0] = y0
    if n > 1:
        y[1] = y1
    if n > 2:
        y[2] = y2
    if n > 3:
        y[3] = y3
    if n > 4:
        y[4] = y4
    if n > 5:
        y[5] = y5
    if n > 6:
        y[6] = y6
    if n > 7:
        y[7] = y7
    if n > 8:
        y[8] = y8
    if n > 9:
        y[9] = y9
    if n > 10:
        y[10] = y10
    if n > 11:
        y[11] = y11
    if n > 12:
        y[12] = y12
    if n > 13:
        y[13] = y13
    if n > 14:
        y[14] = y14
    if n > 15:
        y[15] = y15


@jit_inline
def _invert(W, n):
    """W[:, :n] <- its inverse, in place (Gauss-Jordan without pivoting: the film
    matrices' pivots stay positive). Inlined into the SLP-compiled _solve_blocks, its
    plain row loops are as fast as 16-wide named rows (measured: 490 against 548 us per
    160 x 14 factoring)."""
    for k in range(n):
        inv = 1.0 / W[k, k]
        W[k, k] = 1.0
        for c in range(n):
            W[k, c] *= inv
        for r in range(n):
            if r != k:
                f = W[r, k]
                W[r, k] = 0.0
                for c in range(n):
                    W[r, c] -= f * W[k, c]


@jit_inline
def _back_a(i, dw, x):
    """x[i] <- a_i = y_i - C_i a_(i+1) = y_i - M_i^-1 (U_i a_(i+1)) (x[i] holds y_i,
    x[i + 1] a_(i+1); layout of dw as in _solve_blocks)."""
    n1, n2 = x.shape
    _add_product(dw[n1 + i], x[i + 1], x[i], n2, -1.0, True)


@jit_inline
def _border(r, dw, x, wv):
    """x_N from the border line (dw[N]: its inverse, transposed), then x_i = a_i + B_i x_N."""
    n1, n2 = r.shape
    N = n1 - 1
    t = wv[0]
    cN = dw[n1 + N]
    for a in range(n2):
        t[a] = r[N, a] - cN[a, n2] * x[N - 1, a] - cN[a, n2 + 1] * x[0, a]
    _matvec_t(dw[N], t, x[N], n2)
    xN = x[N]
    for i in range(N):
        _add_product(dw[i], xN, x[i], n2, 1.0, False)


@jit_slp("void(float64[:, ::1], float64[:, :, ::1], float64[:, ::1], float64[:, ::1])")
def _resolve(r, dw, x, wv):
    """x <- J^-1 r with the factors of the last _solve_blocks (a chord step)."""
    n1, n2 = r.shape
    N = n1 - 1
    t = wv[0]
    for i in range(N):
        MT = dw[n1 + i]
        for a in range(n2):
            t[a] = r[i, a] - (MT[a, n2] * x[i - 1, a] if i > 0 else 0.0)
        _matvec_t(MT, t, x[i], n2)
    for i in range(N - 2, -1, -1):
        _back_a(i, dw, x)
    _border(r, dw, x, wv)


@jit_slp("void(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], "
         "float64[:, ::1], float64[:, ::1], float64[:, :, ::1], float64[:, ::1], "
         "float64[:, ::1])")
def _solve_blocks(r, Ld, Ud, Dg, Sd, Nd, dw, x, wv):
    """x <- J^-1 r for the periodic block-tridiagonal J of _assemble (r, x: (n1, n2)).

    Block rows i = 0 .. n1 - 2 are eliminated in order with x_i = y_i - C_i x_(i+1)
    - E_i x_N (N = n1 - 1, the border line), C_i = M_i^-1 diag(U_i) with M_i line i's
    eliminated diagonal block; back substitution gives x_i = a_i + B_i x_N; block row
    N then yields x_N. Blocks of dw (all transposed in their [:, :n2] part: the
    products then run along contiguous rows, _matvec_t): dw[i] E_i, later B_i (i < N);
    dw[N] the border system's inverse; dw[n1 + i] M_i^-1 (i < N) with line i's couplings
    L_i, U_i in its columns n2, n2 + 1 (i <= N); dw[2 n1] the bookkeeping. C_i is not
    stored: a chord step (_resolve) forms C_i v as M_i^-1 (U_i v), which reads a third
    less memory (a 160 x 14 film's factors outgrow a 512 KB L2 cache; from L3 a chord
    step takes the same ~170 ns a line as from L2, from main memory twice that).
    wv (8, n2) scratch; x doubles as y and a.
    """
    n1, n2 = r.shape
    N = n1 - 1
    W = dw[N]
    t = wv[0]
    u = wv[1]
    for i in range(n1):
        MT = dw[n1 + i]
        for a in range(n2):
            MT[a, n2] = Ld[i, a]
            MT[a, n2 + 1] = Ud[i, a]
    for i in range(N):
        ET = dw[i]
        MT = dw[n1 + i]
        # M = tridiag(S, D, N) - diag(L_i) C_(i-1), inverted (W row-major here)
        for a in range(n2):
            for b in range(n2):
                W[a, b] = 0.0
            W[a, a] = Dg[i, a]
            if a > 0:
                W[a, a - 1] = Sd[i, a]
            if a < n2 - 1:
                W[a, a + 1] = Nd[i, a]
        if i > 0:
            MpT = dw[n1 + i - 1]
            for a in range(n2):
                la = Ld[i, a]
                for b in range(n2):
                    W[a, b] -= la * (MpT[b, a] * Ud[i - 1, b])
        _invert(W, n2)
        for a in range(n2):
            for b in range(n2):
                MT[b, a] = W[a, b]
        # y_i = M^-1 (r_i - L_i y_(i-1))
        for a in range(n2):
            t[a] = r[i, a] - (Ld[i, a] * x[i - 1, a] if i > 0 else 0.0)
        _matvec_t(MT, t, x[i], n2)
        # E_i = M^-1 (diag(L_0) at i = 0, else -diag(L_i) E_(i-1); + diag(U_i) before N):
        # row b of E_i^T sums the rows q of M^-T weighted by E_(i-1)^T[b, q] (-L_i[q])
        last = i == N - 1
        for b in range(n2):
            e = ET[b]
            if i == 0:
                lb = Ld[0, b]
                for a in range(n2):
                    e[a] = MT[b, a] * lb
            else:
                EpT = dw[i - 1]
                for a in range(n2):
                    e[a] = 0.0
                for q in range(n2):
                    t[q] = -EpT[b, q] * Ld[i, q]
                _add_product(MT, t, e, n2, 1.0, False)
            if last:
                ub = Ud[i, b]
                for a in range(n2):
                    e[a] += MT[b, a] * ub
    # back substitution: a_i (into x), B_i (into E_i): B_(N-1) = -E_(N-1),
    # B_i = -C_i B_(i+1) - E_i, i.e. B_i^T = -B_(i+1)^T C_i^T - E_i^T; a_i = y_i - C_i a_(i+1)
    EN = dw[N - 1]
    for a in range(n2):
        for b in range(n2):
            EN[a, b] = -EN[a, b]
    for i in range(N - 2, -1, -1):
        ET = dw[i]
        BnT = dw[i + 1]
        MT = dw[n1 + i]
        _back_a(i, dw, x)
        for b in range(n2):
            e = ET[b]
            for a in range(n2):
                u[a] = -e[a]
            # C_i^T = diag(U_i) M_i^-T: the scales are U_i, kept in column n2 + 1 of M_i^-1
            _add_product(MT, BnT[b], u, n2, -1.0, True)
            for a in range(n2):
                e[a] = u[a]
    # border line: (D_N + diag(L_N) B_(N-1) + diag(U_N) B_0) x_N = r_N - L_N a_(N-1) - U_N a_0
    B0T = dw[0]
    BlT = dw[N - 1]
    for a in range(n2):
        for b in range(n2):
            W[a, b] = Ld[N, a] * BlT[b, a] + Ud[N, a] * B0T[b, a]
        W[a, a] += Dg[N, a]
        if a > 0:
            W[a, a - 1] += Sd[N, a]
        if a < n2 - 1:
            W[a, a + 1] += Nd[N, a]
    _invert(W, n2)
    # kept transposed like the other blocks
    for a in range(n2):
        for b in range(a + 1, n2):
            w = W[a, b]
            W[a, b] = W[b, a]
            W[b, a] = w
    _border(r, dw, x, wv)
    dw[2 * n1, 0, VALID] = 1.0


@jit
def solve_direct(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                 F_old, inv_dt, fixed, T, r0, alpha_b, p0, T0, tol, max_iter, Li, Lj, R,
                 dw, w2, stats):
    """Newton iterations with exact solves of the Jacobian until the largest pressure
    update is below tol times the pressure span. F, dF must hold F(p), dF/dp and Li[3]
    the cells' own slopes (reynolds.own_slope_field) on entry. Returns True if converged;
    stats as in film_solve.solve_smooth (iterations, relative update, -, converged).

    dw (workspace_shape): the solve starts with chord steps on the factors the last
    commit kept (dw[1]; the solve's result then depends on the committed state alone,
    not on the trial solves before it) and factors into dw[0], marking FACTORED and the
    step's 1/dt (INV_DT): keep_factors, at commit, keeps factors made at the accepted
    step's dt (not those of an attempt the integrator abandoned)."""
    Ks = Li[3]
    Ld = Li[0]
    Ud = Li[1]
    Dg = Li[2]
    Sd = Lj[0]
    Nd = Lj[1]
    x = Lj[2]
    n1, n2 = p.shape
    rel = 1.0
    prev = 1e300
    work = dw[0]
    src = dw[1]
    # the factors kept at the last commit (a nearby state) start the solve
    chord = src[2 * n1, 0, VALID] == 1.0
    it = 0
    while it < max_iter:
        it += 1
        # R <- the residual; the Newton step solves J x = -R (the sign goes into the
        # update below)
        residual_field(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                       F_old, inv_dt, fixed, R)
        if chord:
            # the Jacobian of the last factored iterate still serves while the updates
            # shrink fast (CHORD_RATE): the solve costs a few per cent of a factoring
            _resolve(R, src, x, w2)
        else:
            _assemble(F, dF, g1, c1, g2, c2, fixed, Ks, Ld, Ud, Dg, Sd, Nd)
            _solve_blocks(R, Ld, Ud, Dg, Sd, Nd, work, x, w2)
            work[2 * n1, 0, FACTORED] = 1.0
            work[2 * n1, 0, INV_DT] = inv_dt
            src = work
        big = 0.0
        flips = 0
        # the updated field's span (reynolds.pressure_span) is taken in the same pass
        lo = p[0, 0]
        hi = lo
        total = 0.0
        for i in range(n1):
            for j in range(n2):
                if fixed[i, j] < 0:
                    filled = F[i, j] >= 1.0
                    d = _apply_update(p, F, dF, i, j, -x[i, j], True, T, r0, alpha_b, p0,
                                      T0)
                    big = d if d > big else big
                    if (F[i, j] >= 1.0) != filled:
                        flips += 1
                v = p[i, j]
                total += v
                lo = v if v < lo else lo
                hi = v if v > hi else hi
        rel = big / span_of(lo, hi, total, 1.0)
        if not rel == rel:
            break
        # a chord step ends the solve only if it contracted (then the error left is below
        # its update); its first one in a solve has nothing to compare with
        if rel < tol and (not chord or (it > 1 and rel < 0.5 * prev)):
            break
        # a cell that crossed the saturation kink changed its row of the Jacobian (its
        # slope dF/dp): a chord step would treat it on its old branch
        chord = rel < CHORD_RATE * prev and flips == 0
        prev = rel
    stats[0] = it
    stats[1] = rel
    stats[2] = 0.0
    stats[3] = 1.0 if rel < tol else 0.0
    return rel < tol


def keep_factors(dw, inv_dt):
    """At a commit (Python, FilmHistory.commit): factors made since the last commit at the
    accepted step's 1/dt ``inv_dt`` (1/s) start the next step's solves; clears the mark."""
    if dw.ndim != 4 or dw.shape[0] < 2:
        return
    work = dw[0, -1, 0]
    if work[FACTORED] == 1.0:
        if work[INV_DT] == inv_dt:
            dw[1] = dw[0]
        dw[0, -1, 0, FACTORED] = 0.0
        dw[1, -1, 0, FACTORED] = 0.0
