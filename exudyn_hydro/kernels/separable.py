"""Full-film Reynolds balance by conjugate gradients with a separable preconditioner.

The full-film balance A p = b (Poiseuille conductances g1 across the faces along the
periodic index i, g2 across those along j; reynolds.linear_source) is symmetric positive
definite on the free cells. Where the gap varies along i only (an aligned journal, an
untilted thrust runner) and the viscosity field is a product of a profile along i and
one along j, the conductances factor as
g1[i, j] = G1[i] a[j] and g2[i, j] = Gz[i] b[j], with a, b fixed by the grid, and

    M = T1 (x) diag(a) + diag(Gz) (x) Lb

(T1 the periodic tridiagonal matrix of G1 along i, Lb the tridiagonal matrix of b along
j). The generalised eigenvectors of Lb v = lambda diag(a) v decouple M into one periodic
tridiagonal system per mode, T1 + lambda_k diag(Gz): M^-1 costs two dense n2 x n2
transforms per line and n2 tridiagonal solves. Supply cells are held (zero correction):
columns j fixed at every i (a circumferential groove) and rows i fixed at every free j
(a full-length axial groove) are left out of the modes exactly; the rims of the
remaining supply features (feed holes, partial grooves: their cells next to a free cell)
enter by the capacitance matrix C = E^T M^-1 E of those cells, so that the
preconditioner is the exact inverse of M restricted to the free cells. A tilt, or a viscosity field of another form, makes A
differ from M; conjugate gradients then take a few more iterations, each one operator
product and one preconditioner application. Each solve therefore applies
S M^-1 S, with the diagonal scaling S = (diag M / diag A)^(1/2) of its own
conductances (1 where M is exact): for a conductance field g = g_M (1 + d) with d
smooth, S M S matches A up to a term of order grad(g_M) . grad(d) p (in 1-D, for d
linear: to first order in d), where M alone is off by d A. It also absorbs the drift of
the conductances from those of a preconditioner kept across solves (``fits``).

``plan`` (Python, at film set-up and when the temperature is set) fits a and b to
reference conductances of the grid and finds the modes and capacitance cells; ``factor``
builds the state's part (G1, Gz fitted to the actual conductances, the mode factors, the
capacitance matrix; film_solve.solve_film calls it when there is none or ``fits`` fails);
``solve`` iterates.
Units: conductances kg/(s Pa), pressures Pa, residuals kg/s.

Array layout (allocated by ``allocate``; kernels allocate nothing):
basis (basis_rows(n1, n2, nm), n2 + 1): [0, k] lambda_k, [0, n2] nm; [1, j] a[j];
    [2, j] b[j] (faces 0 .. n2); from row 3 on, read as one contiguous vector (offset _V_ROW):
    the modes V (n2, nm) (zero rows at held columns), their transpose VT (nm, n2), vmax[k]
    = max_j |V[j, k]|, and ONES (n1, nm), the mode transform of the free cells' indicator
    (V and VT C-contiguous: the transforms are dgemm products, kernels/blas.py).
cells (1 + ns + nd + n1, 3) int64: [0] (ns, nd, 0); [1 + c] (i, j, m) of capacitance
    cell c, m its row's index among the nd distinct rows; [1 + ns + m, 0] that row's i;
    [1 + ns + nd + i, 0] 1 if row i is held at every free j.
work (10 + nd, n1, n2): [0] 1/pivots, [1] upper factors, [2] Sherman-Morrison vector of
    the mode systems ([i, k]); [3] residual, [4] preconditioned residual, [5] search
    direction, [6] operator product, [7] mode-space field (read as a contiguous (n1, nm) array),
    [8] the capacitance correction's mode-space field (contiguous (n1, nm), as [7]);
    [9] the diagonal scaling of the solve (``_scaling``); [10 + m] the mode systems'
    inverse columns at distinct row m (for the capacitance matrix).
vec (9, max(n1, n2, ns, 1)): G1, Gz, the mode systems' lower couplings, Sherman-Morrison
    scalars (two rows), capacitance values and weights, one mode-length scratch row;
    [8, 0] the bound on ||M^-1|| (max norm, Pa s/kg) of the last ``factor`` (-1: not
    computed yet; ``inverse_norm``); [8, 1] 1 if the solve's preconditioner is scaled
    (``_scaling``), else 0.
chol (max(ns, 1) + 2 n2, max(ns, 1)): the upper Cholesky factor U of C = U^T U (dpotrf),
    and U^T below its diagonal (the back substitution runs along its rows); the rows from
    ns on are ``factor``'s scratch for the products that build C.
"""
import numpy as np

from .._jit import jit
from .blas import matmul_into, gemm, cholesky_upper, NO_TRANSPOSE, TRANSPOSE
from .reynolds import pressure_span, linear_residual_field

#: Largest number of capacitance cells (rim cells of supply features outside held rows
#: and columns) for which the solver is offered: the per-solve capacitance matrix costs ~ns^2 n2 + ns^3/6.
MAX_CAPACITANCE = 96
#: Conjugate-gradient iterations before a solve gives up (the caller then falls back to
#: the line-multigrid solver); warm-started solves take 1-4.
MAX_ITER = 40
#: A solve reuses the preconditioner factored by an earlier solve -- of its time step or
#: of an earlier one (film_solve.solve_film; FilmHistory keeps it across commits and in
#: checkpoints) -- while the fitted G1, Gz of its conductances are within FIT of that
#: solve's, for at most FROZEN_MAX_ITER iterations; else it factors its own. Trial
#: states of one step differ by ~1e-3; steps of 0.1 rad of a whirl orbit by ~0.15.
FIT = 0.02
FROZEN_MAX_ITER = 10
#: A solve also stops when the next update as the preconditioned residual estimates it
#: falls below this fraction of the tolerance: exact for a separable film (whose one
#: iteration then suffices), an under-estimate where the preconditioner is approximate
#: (tilted 64x16 journal, 0.03 rad orbit steps, tol 1e-7: load errors 8e-7 with the
#: estimate at the tolerance itself, 4e-8 without the estimate, the same iterations).
ESTIMATE_FACTOR = 0.1
#: The diagonal scaling (``_scaling``) is left out where diag M and diag A agree to this
#: relative difference everywhere (a separable film at its own factors: the scaling
#: would only cost its passes, ~3 us on 64x16).
SCALING_SKIP = 1e-3
#: The recursively updated residual is replaced by the true one every so many iterations
#: (round-off drift at tight tolerances).
TRUE_RESIDUAL_EVERY = 10


def plan(g1_ref, g2_ref, fixed):
    """Basis and capacitance cells of a film (Python, once per film and temperature).

    g1_ref (n1, n2), g2_ref (n1, n2 + 1): conductances (kg/(s Pa)) of a reference state of
    the grid (sealed edges zero), from which the grid factors a[j], b[j] are fitted;
    fixed (n1, n2): supply feature per cell, -1 free. Returns (basis, cells) or None when
    the solver is not offered (too many capacitance cells, no free cell, a degenerate
    reference).
    """
    n1, n2 = fixed.shape
    held = fixed >= 0
    col_held = held.all(axis=0)
    free_cols = np.flatnonzero(~col_held)
    if free_cols.size == 0 or n1 < 3:
        return None
    row_held = held[:, free_cols].all(axis=1)
    if row_held.all():
        return None
    free = ~held
    touches = np.roll(free, 1, axis=0) | np.roll(free, -1, axis=0)
    touches[:, 1:] |= free[:, :-1]
    touches[:, :-1] |= free[:, 1:]
    # only supply cells next to a free cell: the five-point stencil couples the free cells
    # to none behind them, so holding the rim holds the feature
    cap = held & touches & ~col_held[None, :] & ~row_held[:, None]
    ci, cj = np.nonzero(cap)
    if ci.size > MAX_CAPACITANCE:
        return None
    # the grid factors from the lines clear of supply features: a feature's faces carry
    # their own conductances (a fed region that starts at its cell faces doubles them,
    # films.thrust), which would bias the factors of every line through the feature
    # (thrust bench, 2 x 8 fed pads: 4.2 CG iterations per solve with them, 3.3 without)
    feat = held & ~col_held[None, :]
    clear = ~feat.any(axis=1)
    clear &= np.roll(clear, 1)       # i-face i lies between cells i - 1 and i
    if not clear.any():
        clear[:] = True
    a = g1_ref[clear].mean(axis=0)
    b = g2_ref[clear].mean(axis=0)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))) or a[free_cols].min() <= 0:
        return None
    scale_a = a[free_cols].mean()
    inner = b[1:n2][b[1:n2] > 0]
    if inner.size == 0:
        return None
    scale_b = inner.mean()
    a = a / scale_a
    b = b / scale_b
    a[col_held] = 0.0            # held columns take no part in the fits and modes
    side = np.concatenate([[True], col_held, [True]])
    b[side[:-1] & side[1:]] = 0.0     # faces with no free cell on either side
    nm = free_cols.size
    # the axial operator on the free columns: a held column is a Dirichlet neighbour
    L = np.zeros((nm, nm))
    for q, j in enumerate(free_cols):
        L[q, q] = b[j] + b[j + 1]
        if q + 1 < nm and free_cols[q + 1] == j + 1:
            L[q, q + 1] = L[q + 1, q] = -b[j + 1]
    s = 1.0 / np.sqrt(a[free_cols])
    lam, U = np.linalg.eigh(s[:, None] * L * s[None, :])
    if lam.min() <= 1e-12 * lam.max():
        # sealed at both ends with no held column: the constant mode along j has no
        # Dirichlet condition, and without a held row neither has T1 (M singular)
        if not row_held.any():
            return None
        lam = np.maximum(lam, 0.0)
    V = np.zeros((n2, nm))
    V[free_cols] = s[:, None] * U
    ones = (~held).astype(float) @ V
    flat = np.concatenate([V.ravel(), V.T.ravel(), np.abs(V).max(axis=0), ones.ravel()])
    basis = np.zeros((basis_rows(n1, n2, nm), n2 + 1))
    basis[3:].reshape(-1)[:flat.size] = flat
    basis[0, :nm] = lam
    basis[0, n2] = nm
    basis[1, :n2] = a
    basis[2, :] = b
    rows = np.unique(ci)
    nd = rows.size
    cells = np.zeros((1 + ci.size + nd + n1, 3), dtype=np.int64)
    cells[0] = (ci.size, nd, 0)
    m_of = {int(r): m for m, r in enumerate(rows)}
    for c, (i, j) in enumerate(zip(ci, cj)):
        cells[1 + c] = (i, j, m_of[int(i)])
    cells[1 + ci.size:1 + ci.size + nd, 0] = rows
    cells[1 + ci.size + nd:, 0] = row_held.astype(np.int64)
    return basis, cells


def basis_rows(n1, n2, nm):
    """Rows of the basis array of an n1 x n2 film with nm modes (layout above)."""
    return 3 + -(-(nm * (2 * n2 + 1 + n1)) // (n2 + 1))


def allocate(n1, n2, cells):
    """Scratch (work, vec, chol) of ``factor`` / ``solve`` for a plan's cells."""
    ns, nd = int(cells[0, 0]), int(cells[0, 1])
    return (np.zeros((10 + nd, n1, n2)), np.zeros((9, max(n1, n2, ns, 1))),
            np.zeros((max(ns, 1) + 2 * n2, max(ns, 1))))


def dummy():
    """Arguments that mark a film the solver does not serve."""
    return (np.zeros((1, 1)), np.zeros((1, 3), dtype=np.int64), np.zeros((1, 1, 1)),
            np.zeros((1, 1)), np.zeros((1, 1)))


#: Offsets into the basis array read as one vector (layout above); numba without its
#: runtime cannot return views, so every kernel takes its own.
_V_ROW = 3


@jit
def _mode_solve(X, n1, nm, work, vec):
    """X[i, k] <- (T1 + lambda_k diag(Gz))^-1 X, every mode k < nm at once (in place);
    vec[7] is scratch."""
    ib = work[0]
    cp = work[1]
    z = work[2]
    lo = vec[2]
    s0 = vec[3]
    s1 = vec[4]
    for k in range(nm):
        X[0, k] *= ib[0, k]
    for i in range(1, n1):
        li = lo[i]
        for k in range(nm):
            X[i, k] = (X[i, k] - li * X[i - 1, k]) * ib[i, k]
    for i in range(n1 - 2, -1, -1):
        for k in range(nm):
            X[i, k] -= cp[i, k] * X[i + 1, k]
    # the periodic closure's factors first, then the correction along contiguous rows
    f = vec[7]
    for k in range(nm):
        f[k] = (X[0, k] + s0[k] * X[n1 - 1, k]) * s1[k]
    for i in range(n1):
        Xi = X[i]
        zi = z[i]
        for k in range(nm):
            Xi[k] -= f[k] * zi[k]


@jit
def _row_dot(x, y, start, stop):
    """Sum of x[k] * y[k] for k in [start, stop), in four partial sums (latency)."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    k = start
    while k + 3 < stop:
        s0 += x[k] * y[k]
        s1 += x[k + 1] * y[k + 1]
        s2 += x[k + 2] * y[k + 2]
        s3 += x[k + 3] * y[k + 3]
        k += 4
    while k < stop:
        s0 += x[k] * y[k]
        k += 1
    return (s0 + s1) + (s2 + s3)


@jit
def _fit(g, w, i, n):
    """sum_j g[i, j] w[j] / sum_j w[j]^2 over j < n: the least-squares factor of line i."""
    s = 0.0
    ww = 0.0
    for j in range(n):
        s += g[i, j] * w[j]
        ww += w[j] * w[j]
    return s / ww


@jit
def fits(g1, g2, basis, vec):
    """True if the conductances' fitted G1, Gz are within FIT of those of the last
    ``factor`` (kept in vec[0], vec[1])."""
    n1, n2 = g1.shape
    a = basis[1]
    b = basis[2]
    for i in range(n1):
        g = _fit(g1, a, i, n2)
        if abs(g - vec[0, i]) > FIT * abs(vec[0, i]):
            return False
        g = _fit(g2, b, i, n2 + 1)
        if abs(g - vec[1, i]) > FIT * abs(vec[1, i]):
            return False
    return True


@jit
def factor(g1, g2, fixed, basis, cells, work, vec, chol):
    """Per-solve part of the preconditioner for the conductances g1, g2 (kg/(s Pa)).

    Returns False if the mode systems or the capacitance matrix are not positive
    definite (the caller then uses the line-multigrid solver)."""
    n1, n2 = g1.shape
    nm = int(basis[0, n2])
    flat = basis.reshape(basis.size)
    o = _V_ROW * (n2 + 1)
    V = flat[o:o + n2 * nm].reshape((n2, nm))
    ns = cells[0, 0]
    nd = cells[0, 1]
    rowfix = 1 + ns + nd
    a = basis[1]
    b = basis[2]
    G1 = vec[0]
    Gz = vec[1]
    # least-squares fits g1[i, j] ~ G1[i] a[j], g2[i, j] ~ Gz[i] b[j] (a = 0 on held
    # columns, b = 0 on faces between them)
    for i in range(n1):
        G1[i] = _fit(g1, a, i, n2)
        Gz[i] = _fit(g2, b, i, n2 + 1)
    # mode systems: row i couples to i-1 by -G1[i] and to i+1 by -G1[i+1]; held rows are
    # identity rows (their right-hand side is zero, so the couplings into them do not act)
    lam = basis[0]
    ib = work[0]
    cp = work[1]
    z = work[2]
    lo = vec[2]
    s0 = vec[3]
    s1 = vec[4]
    fix0 = cells[rowfix, 0] != 0
    fixn = cells[rowfix + n1 - 1, 0] != 0
    for i in range(n1):
        lo[i] = 0.0 if (i == 0 or cells[rowfix + i, 0] != 0) else -G1[i]
    # the periodic closure (T[0, n1 - 1] = alpha, T[n1 - 1, 0] = beta) by Sherman-Morrison;
    # a held row 0 or n1 - 1 cuts it
    alpha = 0.0 if (fix0 or fixn) else -G1[0]
    beta = alpha
    up0 = 0.0 if fix0 else -G1[1]
    for k in range(nm):
        d0 = 1.0 if fix0 else G1[0] + G1[1] + lam[k] * Gz[0]
        gamma = -d0
        dd = d0 - gamma
        if not dd > 0.0:
            return False
        ib[0, k] = 1.0 / dd
        cp[0, k] = up0 * ib[0, k]
        z[0, k] = gamma * ib[0, k]
        s0[k] = alpha / gamma
    for i in range(1, n1):
        ip = i + 1 if i < n1 - 1 else 0
        held = cells[rowfix + i, 0] != 0
        li = lo[i]
        ui = 0.0 if (held or i == n1 - 1) else -G1[ip]
        last = i == n1 - 1
        for k in range(nm):
            dd = 1.0 if held else G1[i] + G1[ip] + lam[k] * Gz[i]
            if last:
                dd -= s0[k] * beta          # alpha beta / gamma
            piv = dd - li * cp[i - 1, k]
            if not piv > 0.0:
                return False
            ib[i, k] = 1.0 / piv
            cp[i, k] = ui * ib[i, k]
            z[i, k] = ((beta if last else 0.0) - li * z[i - 1, k]) * ib[i, k]
    for i in range(n1 - 2, -1, -1):
        for k in range(nm):
            z[i, k] -= cp[i, k] * z[i + 1, k]
    for k in range(nm):
        den = 1.0 + z[0, k] + s0[k] * z[n1 - 1, k]
        if den == 0.0:
            return False
        s1[k] = 1.0 / den
    if ns > 0:
        # inverse columns of the mode systems at the distinct capacitance rows
        for m in range(nd):
            X = work[10 + m]
            im = cells[1 + ns + m, 0]
            for i in range(n1):
                for k in range(nm):
                    X[i, k] = 0.0
            for k in range(nm):
                X[im, k] = 1.0
            _mode_solve(X, n1, nm, work, vec)
        # C[c, d] = sum_k V[j_c, k] Tinv_k[i_c, i_d] V[j_d, k]: for the cells d of one
        # row m (a contiguous run: cells come sorted by row), C[:, d] = U_m P_m^T with
        # P[d, k] = V[j_d, k] and U_m[c, k] = P[c, k] Tinv_k[i_c, i_m], one dgemm per row
        # (scratch: the rows of chol below C)
        ldc = chol.shape[1]
        tail = chol[ns:].reshape(chol[ns:].size)
        P = tail[:ns * nm].reshape((ns, nm))
        U = tail[ns * nm:2 * ns * nm].reshape((ns, nm))
        for c in range(ns):
            Vc = V[cells[1 + c, 1]]
            for k in range(nm):
                P[c, k] = Vc[k]
        d0 = 0
        for m in range(nd):
            d1 = d0
            while d1 < ns and cells[1 + d1, 2] == m:
                d1 += 1
            X = work[10 + m]
            for c in range(ns):
                Xc = X[cells[1 + c, 0]]
                for k in range(nm):
                    U[c, k] = P[c, k] * Xc[k]
            # column-major: C[:, d0:d1]^T (d1 - d0 x ns, ld ldc) = P_m U^T
            if gemm(TRANSPOSE, NO_TRANSPOSE, d1 - d0, ns, nm, P[d0], nm, U, nm,
                    chol[0, d0:], ldc) != 0:
                return False     # no BLAS: the line-multigrid solver serves the film
            d0 = d1
        if cholesky_upper(chol, ns) != 0:
            return False
        # U^T below the diagonal, for the back substitution of _capacitance_correct
        for c in range(ns):
            for d in range(c + 1, ns):
                chol[d, c] = chol[c, d]
    vec[8, 0] = -1.0     # ||M^-1|| not known yet (inverse_norm, when a solve needs it)
    return True


@jit
def inverse_norm(basis, cells, work, vec, chol, n1):
    """Bound on ||M^-1|| in the max norm (Pa s/kg) for the last ``factor``, kept in
    vec[8, 0] (computed at the first call after a factor). M restricted to the free cells
    is an M-matrix (positive diagonal, non-positive couplings, diagonally dominant with
    held or open neighbours), so its inverse is non-negative and the norm is
    max(M^-1 1), bounded from the modes by |sum_k V[j, k] X[i, k]| <= sum_k vmax[k]
    |X[i, k]| without the back transform. Uses work[7] as scratch."""
    if vec[8, 0] >= 0.0:
        return vec[8, 0]
    n2 = basis.shape[1] - 1
    nm = int(basis[0, n2])
    flat = basis.reshape(basis.size)
    o = _V_ROW * (n2 + 1)
    V = flat[o:o + n2 * nm].reshape((n2, nm))
    o += 2 * n2 * nm
    vmax = flat[o:o + nm]
    ones = flat[o + nm:o + nm + n1 * nm].reshape((n1, nm))
    W7 = work[7]
    X = W7.reshape(W7.size)[:n1 * nm].reshape((n1, nm))
    for i in range(n1):
        for k in range(nm):
            X[i, k] = ones[i, k]
    _mode_solve(X, n1, nm, work, vec)
    if cells[0, 0] > 0:
        _capacitance_correct(X, V, n1, nm, cells, work, vec, chol)
    big = 0.0
    for i in range(n1):
        t = 0.0
        for k in range(nm):
            t += vmax[k] * abs(X[i, k])
        big = t if t > big else big
    vec[8, 0] = big
    return big


@jit
def _capacitance_correct(X, V, n1, nm, cells, work, vec, chol):
    """Turn the mode-space field X of M^-1 r into that of the free-cell inverse: X -=
    Tinv E w with C w = (V X) at the capacitance cells, which brings them to zero (the
    supply rims held)."""
    ns = cells[0, 0]
    nd = cells[0, 1]
    y = vec[5]
    w = vec[6]
    for c in range(ns):
        y[c] = _row_dot(V[cells[1 + c, 1]], X[cells[1 + c, 0]], 0, nm)
    # C w = y: U^T v = y (in y), then U w = v (in y, copied to w), both as updates along
    # contiguous rows -- of U, then of the copy of U^T below its diagonal
    for c in range(ns):
        y[c] /= chol[c, c]
        v = y[c]
        uc = chol[c]
        for q in range(c + 1, ns):
            y[q] -= uc[q] * v
    for c in range(ns - 1, -1, -1):
        v = y[c] / chol[c, c]
        w[c] = v
        lc = chol[c]
        for q in range(c):
            y[q] -= lc[q] * v
    # X -= Tinv Z, Z the mode-space field of the weights (nonzero on the nd capacitance
    # rows): one more mode solve, not the sum over the nd inverse columns, which streams
    # nd n1 nm values per call (thrust bench: 16 rows, 75 of 145 us per preconditioning)
    W8 = work[8]
    Z = W8.reshape(W8.size)[:n1 * nm].reshape((n1, nm))
    for i in range(n1):
        for k in range(nm):
            Z[i, k] = 0.0
    for c in range(ns):
        ic = cells[1 + c, 0]
        wc = w[c]
        jc = cells[1 + c, 1]
        for k in range(nm):
            Z[ic, k] += V[jc, k] * wc
    _mode_solve(Z, n1, nm, work, vec)
    for i in range(n1):
        for k in range(nm):
            X[i, k] -= Z[i, k]


@jit
def _scaling(g1, g2, fixed, basis, vec, S):
    """S <- (diag M / diag A)^(1/2) on the free cells, 1 on supply cells (``precondition``),
    M the separable operator of the last ``factor`` (its fitted G1, Gz), A that of the
    conductances g1, g2; returns max S (the scaled preconditioner's norm is at most
    max(S)^2 ||M^-1||, ``inverse_norm``). Where the diagonals agree within SCALING_SKIP
    (a separable film at its own factors) the scaling is left out: vec[8, 1] <- 0
    (else 1) and 1 is returned."""
    n1, n2 = g1.shape
    a = basis[1]
    b = basis[2]
    G1 = vec[0]
    Gz = vec[1]
    qmax = 1.0
    dev = 0.0
    for i in range(n1):
        ip = i + 1 if i < n1 - 1 else 0
        ga = G1[i] + G1[ip]
        gz = Gz[i]
        g1i = g1[i]
        g1p = g1[ip]
        g2i = g2[i]
        fi = fixed[i]
        si = S[i]
        # the ratios in a loop without reductions (it vectorises), their extremes after
        for j in range(n2):
            dm = ga * a[j] + gz * (b[j] + b[j + 1])
            da = g1i[j] + g1p[j] + g2i[j] + g2i[j + 1]
            q = dm / da
            si[j] = q if (fi[j] < 0 and dm > 0.0 and da > 0.0) else 1.0
        for j in range(n2):
            q = si[j]
            qmax = q if q > qmax else qmax
            d = abs(q - 1.0)
            dev = d if d > dev else dev
    if dev < SCALING_SKIP:
        vec[8, 1] = 0.0
        return 1.0
    vec[8, 1] = 1.0
    for i in range(n1):
        si = S[i]
        for j in range(n2):
            si[j] = np.sqrt(si[j])
    return np.sqrt(qmax)


@jit
def precondition(r, fixed, basis, cells, work, vec, chol, out):
    """out <- S M^-1 S r restricted to the free cells (zero on supply cells), M the
    separable operator of the last ``factor``, S the solve's scaling (work[9],
    ``_scaling``; none while vec[8, 1] == 0); r (kg/s, zero on supply cells), out (Pa).
    r and out must differ."""
    n1, n2 = r.shape
    nm = int(basis[0, n2])
    flat = basis.reshape(basis.size)
    o = _V_ROW * (n2 + 1)
    V = flat[o:o + n2 * nm].reshape((n2, nm))
    VT = flat[o + n2 * nm:o + 2 * n2 * nm].reshape((nm, n2))
    W7 = work[7]
    X = W7.reshape(W7.size)[:n1 * nm].reshape((n1, nm))
    S = work[9]
    scaled = vec[8, 1] != 0.0
    if scaled:
        # out <- S r first: out is free until the back transform
        for i in range(n1):
            oi = out[i]
            ri = r[i]
            si = S[i]
            for j in range(n2):
                oi[j] = si[j] * ri[j]
        matmul_into(out, V, X)
    else:
        matmul_into(r, V, X)
    _mode_solve(X, n1, nm, work, vec)
    if cells[0, 0] > 0:
        _capacitance_correct(X, V, n1, nm, cells, work, vec, chol)
    matmul_into(X, VT, out)
    for i in range(n1):
        fi = fixed[i]
        oi = out[i]
        si = S[i]
        if scaled:
            for j in range(n2):
                oi[j] = 0.0 if fi[j] >= 0 else si[j] * oi[j]
        else:
            for j in range(n2):
                if fi[j] >= 0:
                    oi[j] = 0.0


@jit
def _operator(d, g1, g2, fixed, q):
    """q <- A d on the free cells for a correction d that is zero on supply cells."""
    n1, n2 = d.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                q[i, j] = 0.0
                continue
            v = (g1[i, j] + g1[ip, j] + g2[i, j] + g2[i, j + 1]) * d[i, j]
            v -= g1[i, j] * d[im, j] + g1[ip, j] * d[ip, j]
            if j > 0:
                v -= g2[i, j] * d[i, j - 1]
            if j < n2 - 1:
                v -= g2[i, j + 1] * d[i, j + 1]
            q[i, j] = v


@jit
def _dot(x, y):
    """Sum of x * y over the field."""
    n1, n2 = x.shape
    s = 0.0
    for i in range(n1):
        s += _row_dot(x[i], y[i], 0, n2)
    return s


@jit
def _largest(x):
    n1, n2 = x.shape
    big = 0.0
    for i in range(n1):
        for j in range(n2):
            v = abs(x[i, j])
            big = v if v > big else big
    return big


@jit
def solve(p, b, g1, g2, fixed, basis, cells, work, vec, chol, tol, max_iter, stats,
          have_residual=False):
    """Conjugate gradients on A p = b from p as given (supply cells hold their values).

    have_residual: work[3] already holds A p - b (reynolds.linear_source_residual).
    Stops when the largest pressure update falls below ``tol`` times the field's span
    (reynolds.pressure_span), the line-multigrid solver's test, or when the error left
    is below ESTIMATE_FACTOR times that, as bounded by max(S)^2 ||M^-1|| ||r|| (factor's
    bound and the solve's scaling: one max over the residual, so that a separable film
    stops after the one iteration that solves it) or estimated by the next update
    S M^-1 S r. stats[0] <- iterations,
    stats[1] <- last relative update (or its estimate), stats[3] <- 1 converged / 0 not.
    Returns True if converged, work[3] then holding the residual A p - b (kg/s, zero on
    supply cells); False (also on a breakdown: a non-positive curvature, NaN) leaves p
    at the last iterate and the caller restarts another solver.
    """
    n1, n2 = p.shape
    R = work[3]
    Z = work[4]
    D = work[5]
    Q = work[6]
    # R = A p - b: the sign of reynolds.linear_residual_field, so that the film's mass
    # balance can take it as it is
    if not have_residual:
        linear_residual_field(p, b, g1, g2, fixed, R)
    smax = _scaling(g1, g2, fixed, basis, vec, work[9])
    precondition(R, fixed, basis, cells, work, vec, chol, Z)
    for i in range(n1):
        for j in range(n2):
            D[i, j] = Z[i, j]
    rz = _dot(R, Z)
    it = 0
    rel = 1.0
    ok = False
    while it < max_iter:
        it += 1
        if rz == 0.0:
            rel = 0.0
            ok = True
            break
        _operator(D, g1, g2, fixed, Q)
        dq = _dot(D, Q)
        if not dq > 0.0 or not rz > 0.0:
            break
        alpha = rz / dq
        big = 0.0
        rmax = 0.0
        for i in range(n1):
            for j in range(n2):
                dp = alpha * D[i, j]
                p[i, j] -= dp
                rv = R[i, j] - alpha * Q[i, j]
                R[i, j] = rv
                dp = abs(dp)
                big = dp if dp > big else big
                rv = abs(rv)
                rmax = rv if rv > rmax else rmax
        span = pressure_span(p, 1.0)
        rel = big / span
        if rel < tol:
            ok = True
            break
        if not rel == rel:
            break
        if it % TRUE_RESIDUAL_EVERY == 0:
            linear_residual_field(p, b, g1, g2, fixed, R)
            rmax = _largest(R)
        est = inverse_norm(basis, cells, work, vec, chol, n1) * smax * smax * rmax / span
        if est < ESTIMATE_FACTOR * tol:
            rel = est
            ok = True
            break
        precondition(R, fixed, basis, cells, work, vec, chol, Z)
        est = _largest(Z) / span
        if est < ESTIMATE_FACTOR * tol:
            rel = est
            ok = True
            break
        rz_new = _dot(R, Z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n1):
            for j in range(n2):
                D[i, j] = Z[i, j] + beta * D[i, j]
    stats[0] = it
    stats[1] = rel
    stats[3] = 1.0 if ok else 0.0
    return ok
