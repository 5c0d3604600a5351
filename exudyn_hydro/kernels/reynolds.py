"""Finite-volume Reynolds equation (paper eqs. (8), (9), (22), (23)) on a cell-centred grid.

The equation is solved as a mass balance of every cell (i, j): net mass outflow = 0, with

    index i: periodic direction (journal: circumference; thrust: angle), n1 cells
    index j: open direction (journal: axial; thrust: radial), n2 cells, faces j = 0..n2

           face j+1 (g2, c2 at [i, j+1])
              +-----------+
   face i     |  cell i,j |   face i+1 (g1, c1 at [i+1, j])
  (g1,c1[i,j])+-----------+
              face j (g2, c2 at [i, j])

    R_ij = sum_faces g (p_ij - p_nb)                      Poiseuille, g = rho h^3 / (12 eta) * area/distance
         + c_out F_upwind - c_in F_upwind                 Couette (index i) and centrifugal (index j)
                                                          mass flow, first-order upwind in F
         + a_ij (F_ij hdot_ij + h_ij (F_ij - F_old_ij) / dt)   storage, a = rho * cell area

in kg/s. p is the absolute pressure (Pa); F the lubricant fraction: 1 for the full-film
models, F(p, T) of eq. (20) for the two-phase model (so that c F = c p F_D as in eq. (22)).
The storage term splits d(h F)/dt into the kinematic squeeze F dh/dt, which uses the exact
gap rate of the kinematics, and h dF/dt taken against the last accepted state F_old.
Cells with fixed[i, j] >= 0 are held at their pressure (supply features, feature id = value).
The boundary faces j = 0 and j = n2 connect to the boundary pressures pb_lo[i], pb_hi[i]
through g2[:, 0] and g2[:, n2] (zero for a sealed edge); fluid entering through them has
fraction Fb_lo / Fb_hi.

The smoother is a non-linear zebra line Gauss-Seidel: one Newton step on every line of
index i (a periodic tridiagonal system), even j first, then odd j; then on every line of
index j (tridiagonal), even i, then odd i. Upwinding puts the Couette coupling on the
tridiagonal band, so each line step is an exact Newton step of that line. The lines of one
colour are independent, so they are eliminated in lockstep (the inner loops run across
lines), which hides the latency of the tridiagonal recurrences. film_solve.solve_smooth alternates it with the multigrid correction of
multigrid.py until the largest pressure update is below tol times the pressure span.
"""
import math

from .._jit import jit
from .two_phase import fraction_and_slope, saturation_pressure

MODEL_NONE = 0
MODEL_HALF_SOMMERFELD = 1
MODEL_REYNOLDS = 2
MODEL_TWO_PHASE = 3
MODEL_JFO = 4

#: A two-phase Newton step from a filled cell (F = 1) that would cross the saturation
#: pressure stops just below it (relative margin KINK_EPS, so that the next step
#: linearises on the degassed branch). On the filled side dF/dp = 0, so the step ignores
#: that the Couette flux drops with F below saturation and overshoots: at a re-forming
#: front a warm start 5e-3 off became 8e-2 off after the first sweep (the iterations at
#: orbit step 0.126 rad, 64x16: 17.7 -> 12.1 with the stop).
KINK_EPS = 1e-9


@jit
def update_fraction_field(p, T, F, dF, r0, alpha_b, p0, T0):
    """F and dF/dp of the two-phase model on every cell (in place)."""
    n1, n2 = p.shape
    for i in range(n1):
        for j in range(n2):
            f, s = fraction_and_slope(p[i, j], T[i, j], r0, alpha_b, p0, T0)
            F[i, j] = f
            dF[i, j] = s


@jit
def cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                  a_st, h, hdot, F_old, inv_dt):
    """Net mass outflow (kg/s) of cell (i, j); see the module docstring."""
    n1, n2 = p.shape
    im = i - 1 if i > 0 else n1 - 1
    ip = i + 1 if i < n1 - 1 else 0
    pij = p[i, j]
    Fi = F[i, j]
    # selects rather than if-blocks: numba/LLVM compiles the if-block form of these
    # neighbour reads ~30x slower (measured), the select form stays branch-free
    jm = j - 1 if j > 0 else 0
    jp = j + 1 if j < n2 - 1 else n2 - 1
    p_lo = p[i, jm] if j > 0 else pb_lo[i]
    p_hi = p[i, jp] if j < n2 - 1 else pb_hi[i]
    f_lo = F[i, jm] if j > 0 else Fb_lo
    f_hi = F[i, jp] if j < n2 - 1 else Fb_hi
    r = (g1[i, j] * (pij - p[im, j]) + g1[ip, j] * (pij - p[ip, j])
         + g2[i, j] * (pij - p_lo) + g2[i, j + 1] * (pij - p_hi))
    c = c1[ip, j]
    r += c * (Fi if c > 0.0 else F[ip, j])
    c = c1[i, j]
    r -= c * (F[im, j] if c > 0.0 else Fi)
    c = c2[i, j + 1]
    r += c * (Fi if c > 0.0 else f_hi)
    c = c2[i, j]
    r -= c * (f_lo if c > 0.0 else Fi)
    r += a_st[i, j] * (Fi * hdot[i, j] + h[i, j] * (Fi - F_old[i, j]) * inv_dt)
    return r


@jit
def _own_slope_coefficient(i, j, c1, c2, a_st, h, hdot, inv_dt):
    """d(residual)/dF_ij from the cell's own upwinded faces and storage (kg/s)."""
    n1 = c1.shape[0]
    ip = i + 1 if i < n1 - 1 else 0
    k = 0.0
    if c1[ip, j] > 0.0:
        k += c1[ip, j]
    if c1[i, j] < 0.0:
        k -= c1[i, j]
    if c2[i, j + 1] > 0.0:
        k += c2[i, j + 1]
    if c2[i, j] < 0.0:
        k -= c2[i, j]
    k += a_st[i, j] * (hdot[i, j] + h[i, j] * inv_dt)
    return k


@jit
def own_slope_field(c1, c2, a_st, h, hdot, inv_dt, K):
    """K <- _own_slope_coefficient of every cell (kg/s): fixed during a solve, so the
    two-phase line sweeps read it instead of re-deriving it from the upwind signs."""
    n1, n2 = K.shape
    for i in range(n1):
        for j in range(n2):
            K[i, j] = _own_slope_coefficient(i, j, c1, c2, a_st, h, hdot, inv_dt)


@jit
def _sum_conductance(i, j, g1, g2):
    n1 = g1.shape[0]
    ip = i + 1 if i < n1 - 1 else 0
    return g1[i, j] + g1[ip, j] + g2[i, j] + g2[i, j + 1]


@jit
def _apply_update(p, F, dF, i, j, delta, two_phase, T, r0, alpha_b, p0, T0):
    pn = p[i, j] + delta
    if two_phase:
        # positivity: a Newton step from the full-film side overshoots deep into the
        # cavitated range; allow at most a tenfold drop of the absolute pressure per step
        if pn < 0.1 * p[i, j]:
            pn = 0.1 * p[i, j]
        f, s = fraction_and_slope(pn, T[i, j], r0, alpha_b, p0, T0)
        if f < 1.0 and F[i, j] >= 1.0 and alpha_b > 0.0:
            ps = (1.0 - KINK_EPS) * saturation_pressure(T[i, j], r0, alpha_b, p0, T0)
            if pn < ps:
                pn = ps if ps < p[i, j] else p[i, j]
                f, s = fraction_and_slope(pn, T[i, j], r0, alpha_b, p0, T0)
        F[i, j] = f
        dF[i, j] = s
    change = abs(pn - p[i, j])
    p[i, j] = pn
    return change


@jit
def _newton_row(i, j, p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                F_old, inv_dt, fixed, two_phase, Ks, g_lo, g_hi, u_lo, u_hi):
    """Row of cell (i, j) in a line-Newton system: (rhs, diagonal, lower, upper).

    g_lo, g_hi: the conductances to the line's previous and next cell (0 at an edge);
    u_lo, u_hi: two-phase, the upwinded Couette couplings c dF of those neighbours (kg/s
    per Pa, 0 where the flow does not come from them). Supply cells: identity rows.
    """
    if fixed[i, j] >= 0:
        return 0.0, 1.0, 0.0, 0.0
    rr = -cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                        hdot, F_old, inv_dt)
    dd = _sum_conductance(i, j, g1, g2)
    ll = -g_lo
    uu = -g_hi
    if two_phase:
        dd += dF[i, j] * Ks[i, j]
        ll -= u_lo
        uu += u_hi
        # a closing gap can make the storage slope negative; keep the line diagonally
        # dominant so the Newton step stays a contraction
        dmin = abs(ll) + abs(uu)
        dd = dd if dd >= dmin else dmin + 1e-30
    return rr, dd, ll, uu


@jit
def sweep_lines(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                F_old, inv_dt, fixed, two_phase, T, r0, alpha_b, p0, T0, omega, w2, Li, Lj):
    """One zebra line-Newton sweep: i-lines of even then odd j, j-lines of even then odd i.

    Returns the largest |dp| (Pa). On every line one Newton step of the line's balance
    (the couplings to other lines frozen) is solved as a tridiagonal (i-lines: periodic)
    system, assembled at the current (p, F, dF). Lines of one colour couple only to the
    other colour, so the i-lines are assembled and eliminated in lockstep (inner loops
    across lines, along contiguous rows): one line alone is a chain of dependent divisions
    (~30 cycles per row), independent lines overlap. The short j-lines go one at a time
    along their contiguous row. Li (4, n1, n2) and Lj (3, n1, n2) are scratch here
    (elimination factors, right-hand sides and the Sherman-Morrison vector), w2 (8, n2);
    two-phase: Li[3] holds own_slope_field on entry (read only).
    Cells with fixed >= 0 are held (identity rows).
    """
    n1, n2 = p.shape
    big = 0.0
    cp = Li[0]
    x = Li[1]
    z = Li[2]
    Ks = Li[3]
    gam = w2[0]
    alp = w2[1]
    fac = w2[2]
    for c in range(2):
        for i in range(n1):
            im = i - 1 if i > 0 else n1 - 1
            ip = i + 1 if i < n1 - 1 else 0
            last = i == n1 - 1
            for j in range(c, n2, 2):
                cw = c1[i, j]
                ce = c1[ip, j]
                rr, dd, ll, uu = _newton_row(
                    i, j, p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                    hdot, F_old, inv_dt, fixed, two_phase, Ks, g1[i, j], g1[ip, j],
                    cw * dF[im, j] if cw > 0.0 else 0.0, ce * dF[ip, j] if ce < 0.0 else 0.0)
                # periodic Thomas elimination (Sherman-Morrison): gamma = -d[0],
                # alpha = lo[0], beta = up[n1-1]
                if i == 0:
                    g = -dd
                    gam[j] = g
                    alp[j] = ll
                    b = 1.0 / (dd - g)
                    cp[0, j] = uu * b
                    x[0, j] = rr * b
                    z[0, j] = g * b
                else:
                    if last:
                        dd -= alp[j] * uu / gam[j]
                    b = 1.0 / (dd - ll * cp[i - 1, j])
                    cp[i, j] = uu * b
                    x[i, j] = (rr - ll * x[i - 1, j]) * b
                    z[i, j] = ((uu if last else 0.0) - ll * z[i - 1, j]) * b
        for i in range(n1 - 2, -1, -1):
            for j in range(c, n2, 2):
                x[i, j] -= cp[i, j] * x[i + 1, j]
                z[i, j] -= cp[i, j] * z[i + 1, j]
        for j in range(c, n2, 2):
            a = alp[j] / gam[j]
            fac[j] = (x[0, j] + a * x[n1 - 1, j]) / (1.0 + z[0, j] + a * z[n1 - 1, j])
        for i in range(n1):
            for j in range(c, n2, 2):
                if fixed[i, j] < 0:
                    d = _apply_update(p, F, dF, i, j, omega * (x[i, j] - fac[j] * z[i, j]),
                                      two_phase, T, r0, alpha_b, p0, T0)
                    if d > big:
                        big = d
    cp = Lj[0]
    x = Lj[1]
    # the j-lines one at a time, each assembled, eliminated and updated while its row is
    # in cache: in lockstep their inner loop strode across rows, one cache line per cell
    # and array (sweep 21 % faster on 64x16, the same field bit for bit)
    for c in range(2):
        for i in range(c, n1, 2):
            for j in range(n2):
                jm = j - 1 if j > 0 else 0
                jp = j + 1 if j < n2 - 1 else n2 - 1
                cs = c2[i, j]
                cn = c2[i, j + 1]
                rr, dd, ll, uu = _newton_row(
                    i, j, p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h,
                    hdot, F_old, inv_dt, fixed, two_phase, Ks,
                    g2[i, j] if j > 0 else 0.0, g2[i, j + 1] if j < n2 - 1 else 0.0,
                    cs * dF[i, jm] if (j > 0 and cs > 0.0) else 0.0,
                    cn * dF[i, jp] if (j < n2 - 1 and cn < 0.0) else 0.0)
                if j == 0:
                    b = 1.0 / dd
                    cp[i, 0] = uu * b
                    x[i, 0] = rr * b
                else:
                    b = 1.0 / (dd - ll * cp[i, j - 1])
                    cp[i, j] = uu * b
                    x[i, j] = (rr - ll * x[i, j - 1]) * b
            for j in range(n2 - 2, -1, -1):
                x[i, j] -= cp[i, j] * x[i, j + 1]
            for j in range(n2):
                if fixed[i, j] < 0:
                    d = _apply_update(p, F, dF, i, j, omega * x[i, j], two_phase,
                                      T, r0, alpha_b, p0, T0)
                    if d > big:
                        big = d
    return big


@jit
def factor_lines(g1, g2, fixed, Li, Si, Lj, w1):
    """Factor the full-film line matrices of sweep_lines / sweep_linear once per solve.

    Li (4, n1, n2): lo, cp, 1/beta, z of the periodic i-line through every j (entry
    [., i, j] belongs to cell (i, j)), Si (n2, 2) its Sherman-Morrison scalars
    (periodic Thomas by Sherman-Morrison); Lj (3, n1, n2): lo, cp, 1/beta of every j-line.
    Supply cells are identity rows. All lines of one direction are eliminated in
    lockstep (the inner loop runs across lines): each line's elimination is a chain of
    dependent divisions (~27 cycles per row), independent lines overlap and vectorise.
    w1 is unused (kept for the call signature).
    """
    n1, n2 = g1.shape
    lo = Li[0]
    cp = Li[1]
    ib = Li[2]
    z = Li[3]
    # periodic i-lines: Thomas elimination in the Sherman-Morrison form, with
    # gamma = -d[0], alpha = lo[0], beta = up[n1-1] of each line
    for j in range(n2):
        d0 = 1.0 if fixed[0, j] >= 0 else _sum_conductance(0, j, g1, g2)
        l0 = 0.0 if fixed[0, j] >= 0 else -g1[0, j]
        un = 0.0 if fixed[n1 - 1, j] >= 0 else -g1[0, j]
        gamma = -d0
        Si[j, 0] = l0 / gamma
        lo[0, j] = l0
        u0 = 0.0 if fixed[0, j] >= 0 else -g1[1, j]
        ib[0, j] = 1.0 / (d0 - gamma)
        cp[0, j] = u0 * ib[0, j]
        z[0, j] = gamma * ib[0, j]
        # the last row's modified diagonal, kept in Si[j, 1] until the sweep reaches it
        Si[j, 1] = l0 * un / gamma
    for i in range(1, n1):
        ip = i + 1 if i < n1 - 1 else 0
        last = i == n1 - 1
        for j in range(n2):
            fx = fixed[i, j] >= 0
            dd = 1.0 if fx else _sum_conductance(i, j, g1, g2)
            ll = 0.0 if fx else -g1[i, j]
            uu = 0.0 if fx else -g1[ip, j]
            if last:
                dd -= Si[j, 1]
            lo[i, j] = ll
            b = 1.0 / (dd - ll * cp[i - 1, j])
            ib[i, j] = b
            cp[i, j] = uu * b
            # z = T^-1 (gamma e_0 + beta e_(n1-1)), forward part
            z[i, j] = ((uu if last else 0.0) - ll * z[i - 1, j]) * b
    for i in range(n1 - 2, -1, -1):
        for j in range(n2):
            z[i, j] -= cp[i, j] * z[i + 1, j]
    for j in range(n2):
        Si[j, 1] = 1.0 / (1.0 + z[0, j] + Si[j, 0] * z[n1 - 1, j])
    # j-lines, eliminated in lockstep across i
    lo = Lj[0]
    cp = Lj[1]
    ib = Lj[2]
    for j in range(n2):
        for i in range(n1):
            fx = fixed[i, j] >= 0
            dd = 1.0 if fx else _sum_conductance(i, j, g1, g2)
            ll = 0.0 if (fx or j == 0) else -g2[i, j]
            uu = 0.0 if (fx or j == n2 - 1) else -g2[i, j + 1]
            lo[i, j] = ll
            b = 1.0 / (dd - ll * (cp[i, j - 1] if j > 0 else 0.0))
            ib[i, j] = b
            cp[i, j] = uu * b


@jit
def residual_field(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
                   inv_dt, fixed, R):
    """R <- net outflow of every free cell (kg/s), 0 on supply cells."""
    n1, n2 = p.shape
    for i in range(n1):
        for j in range(n2):
            if fixed[i, j] >= 0:
                R[i, j] = 0.0
            else:
                R[i, j] = cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo,
                                        Fb_hi, a_st, h, hdot, F_old, inv_dt)


@jit
def _cell_operator(i, j, im, ip, p, g1, g2):
    """(A p) of free cell (i, j) in the full-film system (kg/s); neighbours im, ip."""
    n2 = p.shape[1]
    jm = j - 1 if j > 0 else 0
    jp = j + 1 if j < n2 - 1 else n2 - 1
    wlo = g2[i, j] if j > 0 else 0.0
    whi = g2[i, j + 1] if j < n2 - 1 else 0.0
    return (_sum_conductance(i, j, g1, g2) * p[i, j] - g1[i, j] * p[im, j]
            - g1[ip, j] * p[ip, j] - wlo * p[i, jm] - whi * p[i, jp])


@jit
def _cell_source(i, j, im, ip, F, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                 F_old, inv_dt):
    """Right-hand side of free cell (i, j) in A p = b (kg/s); see linear_source."""
    n2 = F.shape[1]
    Fi = F[i, j]
    jm = j - 1 if j > 0 else 0
    jp = j + 1 if j < n2 - 1 else n2 - 1
    f_lo = F[i, jm] if j > 0 else Fb_lo
    f_hi = F[i, jp] if j < n2 - 1 else Fb_hi
    r = (g2[i, j] * pb_lo[i] if j == 0 else 0.0) + (g2[i, n2] * pb_hi[i]
                                                    if j == n2 - 1 else 0.0)
    c = c1[ip, j]
    r -= c * (Fi if c > 0.0 else F[ip, j])
    c = c1[i, j]
    r += c * (F[im, j] if c > 0.0 else Fi)
    c = c2[i, j + 1]
    r -= c * (Fi if c > 0.0 else f_hi)
    c = c2[i, j]
    r += c * (f_lo if c > 0.0 else Fi)
    r -= a_st[i, j] * (Fi * hdot[i, j] + h[i, j] * (Fi - F_old[i, j]) * inv_dt)
    return r


@jit
def linear_source(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
                  inv_dt, fixed, b):
    """Right-hand side b of the full-film system A p = b (kg/s).

    With F fixed the balance is linear: R = A p - b, where A holds the Poiseuille
    conductances between cells and b the edge inflow g2 p_edge, minus the net upwinded
    Couette outflow and the storage of cell_residual; supply cells get b = p_fix
    (identity rows).
    """
    n1, n2 = p.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                b[i, j] = p[i, j]
            else:
                b[i, j] = _cell_source(i, j, im, ip, F, c1, g2, c2, pb_lo, pb_hi, Fb_lo,
                                       Fb_hi, a_st, h, hdot, F_old, inv_dt)


@jit
def linear_source_residual(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                           F_old, inv_dt, fixed, b, R):
    """linear_source and linear_residual_field in one pass: b of A p = b (kg/s) and
    R <- A p - b (kg/s, 0 on supply cells) for the field p as it is."""
    n1, n2 = p.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                b[i, j] = p[i, j]
                R[i, j] = 0.0
                continue
            r = _cell_source(i, j, im, ip, F, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st,
                             h, hdot, F_old, inv_dt)
            b[i, j] = r
            R[i, j] = _cell_operator(i, j, im, ip, p, g1, g2) - r


@jit
def all_filled(F, F_old):
    """True if every cell is full of liquid now and at the last accepted step (F = 1)."""
    n1, n2 = F.shape
    bad = 0
    for i in range(n1):
        for j in range(n2):
            bad += (F[i, j] != 1.0) + (F_old[i, j] != 1.0)
    return bad == 0


@jit
def filled_source_residual(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                           F_old, inv_dt, fixed, b, R):
    """linear_source_residual for a film full of liquid (F = F_old = 1 in every cell).

    The upwinded Couette flows are then the coefficients themselves and the storage is
    a_st dh/dt, so the inner cells (0 < j < n2 - 1) need no branch: their loops
    vectorise (64x16: 15.9 -> 11.8 us with the call). Same operations in the same order
    as _cell_source and _cell_operator, so the same b and R; the edge cells go through
    those helpers.
    """
    n1, n2 = p.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in (0, n2 - 1):
            r = _cell_source(i, j, im, ip, F, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                             a_st, h, hdot, F_old, inv_dt)
            b[i, j] = r
            R[i, j] = _cell_operator(i, j, im, ip, p, g1, g2) - r
        bi = b[i]
        Ri = R[i]
        pi = p[i]
        pm = p[im]
        pp = p[ip]
        g1i = g1[i]
        g1p = g1[ip]
        g2i = g2[i]
        c1i = c1[i]
        c1p = c1[ip]
        c2i = c2[i]
        ai = a_st[i]
        hdi = hdot[i]
        # (two loops of few arrays each: both vectorise)
        for j in range(1, n2 - 1):
            r = 0.0 - c1p[j]
            r += c1i[j]
            r -= c2i[j + 1]
            r += c2i[j]
            bi[j] = r - ai[j] * hdi[j]
        for j in range(1, n2 - 1):
            s = g1i[j] + g1p[j] + g2i[j] + g2i[j + 1]
            Ri[j] = (s * pi[j] - g1i[j] * pm[j] - g1p[j] * pp[j] - g2i[j] * pi[j - 1]
                     - g2i[j + 1] * pi[j + 1]) - bi[j]
        fi = fixed[i]
        for j in range(n2):
            if fi[j] >= 0:
                bi[j] = pi[j]
                Ri[j] = 0.0


@jit
def linear_residual_field(p, b, g1, g2, fixed, R):
    """R <- A p - b of the full-film system (kg/s), 0 on supply cells."""
    n1, n2 = p.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                R[i, j] = 0.0
                continue
            R[i, j] = _cell_operator(i, j, im, ip, p, g1, g2) - b[i, j]


@jit
def sweep_linear(p, b, g1, g2, fixed, Li, Si, Lj, omega, w2, S):
    """One factored zebra line-Gauss-Seidel sweep of A p = b; returns the largest |dp| (Pa).

    i-lines (along the periodic index) of even j, then of odd j; then j-lines of even i,
    then of odd i. Lines of one colour couple only to lines of the other colour, so they
    are independent: they are solved in lockstep (inner loops across lines), which hides
    the latency of the Thomas recurrences (one line alone runs at ~20 cycles per row).
    Each line is corrected by its factored line matrix applied to the current residual
    b - A p: with the factors of this A that is the exact line solve; with factors frozen
    at an earlier state (film_solve.build_full_film_operator at commit) an approximate one
    whose fixed point is still A p = b. w2: (8, n2), S: (n1, n2) scratch. With an odd
    number of lines around the circumference lines 0 and n1-1 share a colour (a Jacobi
    pair at the seam).
    """
    n1, n2 = p.shape
    big = 0.0
    lo = Li[0]
    cp = Li[1]
    ib = Li[2]
    z = Li[3]
    fac = w2[0]
    for c in range(2):
        # the i-lines run along the outer index: all lanes j (both colours) are eliminated,
        # contiguous and vectorisable, and only colour c is applied (measured ~15 % faster
        # than eliminating the lanes of one colour alone)
        for i in range(n1):
            im = i - 1 if i > 0 else n1 - 1
            ip = i + 1 if i < n1 - 1 else 0
            for j in range(n2):
                jm = j - 1 if j > 0 else 0
                jp = j + 1 if j < n2 - 1 else n2 - 1
                gs = g2[i, j]
                gn = g2[i, j + 1]
                r = (b[i, j] - (g1[i, j] + g1[ip, j] + gs + gn) * p[i, j]
                     + g1[i, j] * p[im, j] + g1[ip, j] * p[ip, j]
                     + (gs * p[i, jm] if j > 0 else 0.0) + (gn * p[i, jp] if j < n2 - 1 else 0.0))
                S[i, j] = 0.0 if fixed[i, j] >= 0 else r
        for j in range(n2):
            S[0, j] = S[0, j] * ib[0, j]
        for i in range(1, n1):
            for j in range(n2):
                S[i, j] = (S[i, j] - lo[i, j] * S[i - 1, j]) * ib[i, j]
        for i in range(n1 - 2, -1, -1):
            for j in range(n2):
                S[i, j] -= cp[i, j] * S[i + 1, j]
        for j in range(n2):
            fac[j] = (S[0, j] + Si[j, 0] * S[n1 - 1, j]) * Si[j, 1]   # Sherman-Morrison
        for i in range(n1):
            for j in range(c, n2, 2):
                d = 0.0 if fixed[i, j] >= 0 else omega * (S[i, j] - fac[j] * z[i, j])
                p[i, j] += d
                d = abs(d)
                big = d if d > big else big
    lo = Lj[0]
    cp = Lj[1]
    ib = Lj[2]
    for c in range(2):
        # the j-lines one at a time along their contiguous rows (see sweep_lines)
        for i in range(c, n1, 2):
            im = i - 1 if i > 0 else n1 - 1
            ip = i + 1 if i < n1 - 1 else 0
            for j in range(n2):
                jm = j - 1 if j > 0 else 0
                jp = j + 1 if j < n2 - 1 else n2 - 1
                gs = g2[i, j]
                gn = g2[i, j + 1]
                r = (b[i, j] - (g1[i, j] + g1[ip, j] + gs + gn) * p[i, j]
                     + g1[i, j] * p[im, j] + g1[ip, j] * p[ip, j]
                     + (gs * p[i, jm] if j > 0 else 0.0) + (gn * p[i, jp] if j < n2 - 1 else 0.0))
                r = 0.0 if fixed[i, j] >= 0 else r
                S[i, j] = (r - lo[i, j] * S[i, j - 1]) * ib[i, j] if j > 0 else r * ib[i, 0]
            for j in range(n2 - 2, -1, -1):
                S[i, j] -= cp[i, j] * S[i, j + 1]
            for j in range(n2):
                d = 0.0 if fixed[i, j] >= 0 else omega * S[i, j]
                p[i, j] += d
                d = abs(d)
                big = d if d > big else big
    return big


@jit
def pressure_span(p, floor):
    """max(p) - min(p) (Pa), at least ``floor`` and 1e-3 max |p|; NaN for a field that
    holds inf or NaN, so that no relative update of a diverged solve counts as converged."""
    lo = p[0, 0]
    hi = p[0, 0]
    total = 0.0     # NaN and inf propagate into the sum; the comparisons skip NaN
    n1, n2 = p.shape
    for i in range(n1):
        for j in range(n2):
            v = p[i, j]
            total += v
            if v < lo:
                lo = v
            if v > hi:
                hi = v
    return span_of(lo, hi, total, floor)


@jit
def span_of(lo, hi, total, floor):
    """pressure_span from a field's smallest and largest value and its sum (Pa), for
    loops that pass over the field anyway (direct.solve_direct's update)."""
    s = hi - lo
    if not abs(total) < 1e300:
        return math.nan
    # a nearly uniform field (e.g. a half-frequency whirl) has no span to measure updates
    # against; round-off of the absolute pressure (~1e-16 * p) then sets the floor
    a = 1e-3 * max(abs(hi), abs(lo))
    if a > floor:
        floor = a
    return s if s > floor else floor


@jit
def _cell_flow_scale(i, j, ip, p, g1, c1, g2, c2, a_st, h, hdot, inv_dt):
    """The largest flow term of cell (i, j) (kg/s, mass_flows' normaliser): its Couette
    and storage terms and 1e-3 of its Poiseuille outflow at its pressure; ip = i + 1."""
    return (abs(c1[i, j]) + abs(c1[ip, j]) + abs(c2[i, j]) + abs(c2[i, j + 1])
            + abs(a_st[i, j] * hdot[i, j]) + abs(a_st[i, j] * h[i, j] * inv_dt)
            + _sum_conductance(i, j, g1, g2) * abs(p[i, j]) * 1e-3)


@jit
def _flow_scales(p, g1, c1, g2, c2, a_st, h, hdot, inv_dt, S):
    """S <- _cell_flow_scale of every cell, in a loop without branches (it vectorises)."""
    n1, n2 = p.shape
    for i in range(n1):
        ip = i + 1 if i < n1 - 1 else 0
        Si = S[i]
        for j in range(n2):
            Si[j] = _cell_flow_scale(i, j, ip, p, g1, c1, g2, c2, a_st, h, hdot, inv_dt)


@jit
def mass_flows(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
               inv_dt, fixed, p_skip, supply_out, flows, R, have_residual, S):
    """Mass flows (kg/s) and the normalised residual of a solved field.

    flows[0] outflow through the j = 0 edge, flows[1] through the j = n2 edge,
    flows[2] storage rate of all cells, flows[3] sum of the free-cell residuals
    (the balance error: edges + storage - supply), flows[4] the largest |R_ij| of a free
    cell normalised by the largest total face flow of a cell (-); cells with
    p <= p_skip are left out of flows[4] (the cavitated cells of the Swift-Stieber model,
    whose balance is an inequality).
    supply_out[k] <- mass flow fed into the film by supply feature k.
    R (n1, n2): the free cells' residuals (kg/s) of p if ``have_residual`` (the full-film
    solve has them from its linear residual), else scratch filled here by residual_field.
    S (n1, n2): scratch for the cells' flow scales, formed first in a loop without
    branches (64x16: 13.4 -> 12.7 us; the same values); or of another
    shape (no scratch at hand): formed cell by cell.
    """
    if not have_residual:
        residual_field(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
                       inv_dt, fixed, R)
    n1, n2 = p.shape
    scaled = S.shape[0] == n1 and S.shape[1] == n2
    if scaled:
        _flow_scales(p, g1, c1, g2, c2, a_st, h, hdot, inv_dt, S)
    for k in range(supply_out.shape[0]):
        supply_out[k] = 0.0
    lo_out = 0.0
    hi_out = 0.0
    stor = 0.0
    err = 0.0
    rmax = 0.0
    scale = 1e-300
    for i in range(n1):
        ip = i + 1 if i < n1 - 1 else 0
        c = c2[i, 0]
        lo_out += g2[i, 0] * (p[i, 0] - pb_lo[i]) - c * (Fb_lo if c > 0.0 else F[i, 0])
        c = c2[i, n2]
        hi_out += g2[i, n2] * (p[i, n2 - 1] - pb_hi[i]) + c * (F[i, n2 - 1] if c > 0.0 else Fb_hi)
        for j in range(n2):
            st = a_st[i, j] * (F[i, j] * hdot[i, j] + h[i, j] * (F[i, j] - F_old[i, j]) * inv_dt)
            stor += st
            k = fixed[i, j]
            if k >= 0:
                supply_out[k] += cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi,
                                               Fb_lo, Fb_hi, a_st, h, hdot, F_old, inv_dt)
                continue
            r = R[i, j]
            err += r
            ar = abs(r) if p[i, j] > p_skip else 0.0
            rmax = ar if ar > rmax else rmax
            if scaled:
                sc = S[i, j]
            else:
                sc = _cell_flow_scale(i, j, ip, p, g1, c1, g2, c2, a_st, h, hdot, inv_dt)
            scale = sc if sc > scale else scale
    flows[0] = lo_out
    flows[1] = hi_out
    flows[2] = stor
    flows[3] = err
    flows[4] = rmax / scale
