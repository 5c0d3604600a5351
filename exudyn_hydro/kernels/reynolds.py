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

The smoother is a non-linear line Gauss-Seidel: one Newton step on every line of index i
(a periodic tridiagonal system), then on every line of index j (tridiagonal). Upwinding puts
the Couette coupling on the tridiagonal band, so each line step is an exact Newton step of
that line. film_solve.solve_smooth alternates it with the multigrid correction of
multigrid.py until the largest pressure update is below tol times the pressure span.
"""
from .._jit import jit
from .tridiag import (thomas, thomas_periodic, thomas_factor, thomas_apply, periodic_factor,
                      periodic_apply)
from .two_phase import fraction_and_slope

MODEL_NONE = 0
MODEL_HALF_SOMMERFELD = 1
MODEL_REYNOLDS = 2
MODEL_TWO_PHASE = 3
MODEL_JFO = 4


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
        F[i, j] = f
        dF[i, j] = s
    change = abs(pn - p[i, j])
    p[i, j] = pn
    return change


@jit
def sweep_lines(p, F, dF, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot,
                F_old, inv_dt, fixed, two_phase, T, r0, alpha_b, p0, T0, omega, w1, w2,
                Li, Si, Lj, factored):
    """One line-Newton sweep over all i-lines then all j-lines; returns the largest |dp| (Pa).

    w1: scratch (8, n1), w2: scratch (8, n2). With ``factored`` the full-film line
    matrices factored by factor_lines into Li, Si, Lj are used for every line on which
    they are the Newton matrix (all lines of a full-film solve; the fully filled lines,
    dF = 0, of a two-phase solve); other lines are assembled and solved here.
    """
    n1, n2 = p.shape
    big = 0.0
    lo = w1[0]
    di = w1[1]
    up = w1[2]
    rhs = w1[3]
    x = w1[4]
    for j in range(n2):
        nfree = 0
        use_f = factored
        if two_phase and use_f:
            for i in range(n1):
                if dF[i, j] != 0.0:
                    use_f = False
                    break
        for i in range(n1):
            if fixed[i, j] >= 0:
                lo[i] = 0.0
                up[i] = 0.0
                di[i] = 1.0
                rhs[i] = 0.0
                continue
            nfree += 1
            im = i - 1 if i > 0 else n1 - 1
            ip = i + 1 if i < n1 - 1 else 0
            rhs[i] = -cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                                    a_st, h, hdot, F_old, inv_dt)
            if use_f:
                continue
            dd = _sum_conductance(i, j, g1, g2)
            ll = -g1[i, j]
            uu = -g1[ip, j]
            if two_phase:
                dd += dF[i, j] * _own_slope_coefficient(i, j, c1, c2, a_st, h, hdot, inv_dt)
                if c1[i, j] > 0.0:
                    ll -= c1[i, j] * dF[im, j]
                if c1[ip, j] < 0.0:
                    uu += c1[ip, j] * dF[ip, j]
                # a closing gap can make the storage slope negative; keep the line
                # diagonally dominant so the Newton step stays a contraction
                dmin = abs(ll) + abs(uu)
                if dd < dmin:
                    dd = dmin + 1e-30
            lo[i] = ll
            di[i] = dd
            up[i] = uu
        if nfree == 0:
            continue
        if use_f:
            periodic_apply(n1, Li[0, j], Li[1, j], Li[2, j], Li[3, j], Si[j], rhs, x)
        else:
            thomas_periodic(n1, lo, di, up, rhs, x, w1[5], w1[6], w1[7])
        for i in range(n1):
            if fixed[i, j] < 0:
                c = _apply_update(p, F, dF, i, j, omega * x[i], two_phase,
                                  T, r0, alpha_b, p0, T0)
                if c > big:
                    big = c
    lo = w2[0]
    di = w2[1]
    up = w2[2]
    rhs = w2[3]
    x = w2[4]
    for i in range(n1):
        nfree = 0
        use_f = factored
        if two_phase and use_f:
            for j in range(n2):
                if dF[i, j] != 0.0:
                    use_f = False
                    break
        for j in range(n2):
            if fixed[i, j] >= 0:
                lo[j] = 0.0
                up[j] = 0.0
                di[j] = 1.0
                rhs[j] = 0.0
                continue
            nfree += 1
            rhs[j] = -cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                                    a_st, h, hdot, F_old, inv_dt)
            if use_f:
                continue
            dd = _sum_conductance(i, j, g1, g2)
            ll = -g2[i, j] if j > 0 else 0.0
            uu = -g2[i, j + 1] if j < n2 - 1 else 0.0
            if two_phase:
                dd += dF[i, j] * _own_slope_coefficient(i, j, c1, c2, a_st, h, hdot, inv_dt)
                if j > 0 and c2[i, j] > 0.0:
                    ll -= c2[i, j] * dF[i, j - 1]
                if j < n2 - 1 and c2[i, j + 1] < 0.0:
                    uu += c2[i, j + 1] * dF[i, j + 1]
                dmin = abs(ll) + abs(uu)
                if dd < dmin:
                    dd = dmin + 1e-30
            lo[j] = ll
            di[j] = dd
            up[j] = uu
        if nfree == 0:
            continue
        if use_f:
            thomas_apply(n2, Lj[0, i], Lj[1, i], Lj[2, i], rhs, x)
        else:
            thomas(n2, lo, di, up, rhs, x, w2[5])
        for j in range(n2):
            if fixed[i, j] < 0:
                c = _apply_update(p, F, dF, i, j, omega * x[j], two_phase,
                                  T, r0, alpha_b, p0, T0)
                if c > big:
                    big = c
    return big


@jit
def factor_lines(g1, g2, fixed, Li, Si, Lj, w1):
    """Factor the full-film line matrices of sweep_lines once per solve.

    Li (4, n2, n1): lo, cp, 1/beta, z of every periodic i-line, Si (n2, 2) its
    Sherman-Morrison scalars; Lj (3, n1, n2): lo, cp, 1/beta of every j-line.
    Supply cells are identity rows.
    """
    n1, n2 = g1.shape
    di = w1[1]
    up = w1[2]
    for j in range(n2):
        lo = Li[0, j]
        for i in range(n1):
            ip = i + 1 if i < n1 - 1 else 0
            if fixed[i, j] >= 0:
                lo[i] = 0.0
                di[i] = 1.0
                up[i] = 0.0
            else:
                lo[i] = -g1[i, j]
                di[i] = _sum_conductance(i, j, g1, g2)
                up[i] = -g1[ip, j]
        periodic_factor(n1, lo, di, up, Li[1, j], Li[2, j], Li[3, j], w1[5], Si[j])
    for i in range(n1):
        lo = Lj[0, i]
        for j in range(n2):
            if fixed[i, j] >= 0:
                lo[j] = 0.0
                di[j] = 1.0
                up[j] = 0.0
            else:
                lo[j] = -g2[i, j] if j > 0 else 0.0
                di[j] = _sum_conductance(i, j, g1, g2)
                up[j] = -g2[i, j + 1] if j < n2 - 1 else 0.0
        thomas_factor(n2, lo, di, up, Lj[1, i], Lj[2, i])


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
def linear_source(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
                  inv_dt, fixed, b):
    """Right-hand side b of the full-film system A p = b (kg/s).

    With F fixed the balance is linear: R = A p - b, where A holds the Poiseuille
    conductances and b the Couette, squeeze and edge terms; supply cells get b = p_fix
    (identity rows). Evaluated as b = A p - R(p) at the current p, so it is consistent
    with cell_residual by construction.
    """
    n1, n2 = p.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                b[i, j] = p[i, j]
                continue
            ap = (_sum_conductance(i, j, g1, g2) * p[i, j] - g1[i, j] * p[im, j]
                  - g1[ip, j] * p[ip, j])
            if j > 0:
                ap -= g2[i, j] * p[i, j - 1]
            if j < n2 - 1:
                ap -= g2[i, j + 1] * p[i, j + 1]
            b[i, j] = ap - cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo,
                                         Fb_hi, a_st, h, hdot, F_old, inv_dt)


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
            jm = j - 1 if j > 0 else 0
            jp = j + 1 if j < n2 - 1 else n2 - 1
            wlo = g2[i, j] if j > 0 else 0.0
            whi = g2[i, j + 1] if j < n2 - 1 else 0.0
            R[i, j] = (_sum_conductance(i, j, g1, g2) * p[i, j] - g1[i, j] * p[im, j]
                       - g1[ip, j] * p[ip, j] - wlo * p[i, jm] - whi * p[i, jp] - b[i, j])


@jit
def sweep_linear(p, b, g1, g2, fixed, Li, Si, Lj, omega, w1, w2):
    """One factored line-Gauss-Seidel sweep of A p = b (i-lines, then j-lines).

    Each line is solved for the new pressures directly, the couplings to the other lines
    moved to the right-hand side; only p, b, the coupling conductances and the factors are
    read, which keeps the strided i-line pass in cache. Returns the largest |dp| (Pa).
    """
    n1, n2 = p.shape
    big = 0.0
    rhs = w1[3]
    x = w1[4]
    for j in range(n2):
        for i in range(n1):
            if fixed[i, j] >= 0:
                rhs[i] = p[i, j]
                continue
            r = b[i, j]
            if j > 0:
                r += g2[i, j] * p[i, j - 1]
            if j < n2 - 1:
                r += g2[i, j + 1] * p[i, j + 1]
            rhs[i] = r
        periodic_apply(n1, Li[0, j], Li[1, j], Li[2, j], Li[3, j], Si[j], rhs, x)
        for i in range(n1):
            if fixed[i, j] < 0:
                d = omega * (x[i] - p[i, j])
                p[i, j] += d
                d = abs(d)
                if d > big:
                    big = d
    rhs = w2[3]
    x = w2[4]
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        ip = i + 1 if i < n1 - 1 else 0
        for j in range(n2):
            if fixed[i, j] >= 0:
                rhs[j] = p[i, j]
            else:
                rhs[j] = b[i, j] + g1[i, j] * p[im, j] + g1[ip, j] * p[ip, j]
        thomas_apply(n2, Lj[0, i], Lj[1, i], Lj[2, i], rhs, x)
        for j in range(n2):
            if fixed[i, j] < 0:
                d = omega * (x[j] - p[i, j])
                p[i, j] += d
                d = abs(d)
                if d > big:
                    big = d
    return big


@jit
def pressure_span(p, floor):
    lo = p[0, 0]
    hi = p[0, 0]
    n1, n2 = p.shape
    for i in range(n1):
        for j in range(n2):
            v = p[i, j]
            if v < lo:
                lo = v
            if v > hi:
                hi = v
    s = hi - lo
    # a nearly uniform field (e.g. a half-frequency whirl) has no span to measure updates
    # against; round-off of the absolute pressure (~1e-16 * p) then sets the floor
    a = 1e-3 * max(abs(hi), abs(lo))
    if a > floor:
        floor = a
    return s if s > floor else floor


@jit
def mass_flows(p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi, a_st, h, hdot, F_old,
               inv_dt, fixed, p_skip, supply_out, flows):
    """Mass flows (kg/s) and the normalised residual of a solved field, in one pass.

    flows[0] outflow through the j = 0 edge, flows[1] through the j = n2 edge,
    flows[2] storage rate of all cells, flows[3] sum of the free-cell residuals
    (the balance error: edges + storage - supply), flows[4] the largest |R_ij| of a free
    cell normalised by the largest total face flow of a cell (-); cells with
    p <= p_skip are left out of flows[4] (the cavitated cells of the Swift-Stieber model,
    whose balance is an inequality).
    supply_out[k] <- mass flow fed into the film by supply feature k.
    """
    n1, n2 = p.shape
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
            r = cell_residual(i, j, p, F, g1, c1, g2, c2, pb_lo, pb_hi, Fb_lo, Fb_hi,
                              a_st, h, hdot, F_old, inv_dt)
            k = fixed[i, j]
            if k >= 0:
                supply_out[k] += r
                continue
            err += r
            if p[i, j] > p_skip:
                ar = abs(r)
                if ar > rmax:
                    rmax = ar
            sc = (abs(c1[i, j]) + abs(c1[ip, j]) + abs(c2[i, j]) + abs(c2[i, j + 1])
                  + abs(a_st[i, j] * hdot[i, j]) + abs(a_st[i, j] * h[i, j] * inv_dt)
                  + _sum_conductance(i, j, g1, g2) * abs(p[i, j]) * 1e-3)
            if sc > scale:
                scale = sc
    flows[0] = lo_out
    flows[1] = hi_out
    flows[2] = stor
    flows[3] = err
    flows[4] = rmax / scale
