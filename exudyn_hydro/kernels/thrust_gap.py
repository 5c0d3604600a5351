"""Thrust film gap h(phi, r, t), its rate, and the finite-volume face coefficients on a polar grid.

Frame (right-handed, attached to the pad carrier): z is the bearing axis pointing from the
carrier surface towards the runner surface; phi is measured from x towards y, which is the
direction in which the runner moves for omega_runner > 0; r is the radius. The runner face is
turned by the small angles (tilt_x, tilt_y) about the carrier's x and y axes, so that

    h(phi, r) = h_p(phi) + z + r (tilt_x sin(phi) - tilt_y cos(phi))
    dh/dt     =            vz + r (w_x   sin(phi) - w_y   cos(phi))

with h_p the pad profile (depth below the land: groove, taper, land = 0) and z the land gap at
the axis. A tilt about +x opens the gap at +y (Rx turns the point (0, y, 0) to z = +y tilt_x).

Finite-volume coefficients for reynolds.py (index i = angle, periodic; j = radius):

    i-face at phi_i between the centres phi_{i-1}, phi_i (1-D Reynolds integrated exactly
    across the interval, so that a step or taper anywhere inside is captured):
        I_n = int_{phi_{i-1}}^{phi_i} h^-n dphi       (Gauss points on each smooth piece)
        g1 = rho ln(r_{j+1/2} / r_{j-1/2}) / (12 eta I_3)                  (kg/(s Pa))
        c1 = rho (Omega / 2) r_j dr (I_2 / I_3)       Omega = omega_runner - omega_carrier
    The Couette term is exact for h independent of r: int r dr = r_j dr.
    j-face at r_f (parallel conductances of the cell's angular span):
        g2 = rho r_f / (12 eta dr_f) int_cell h^3 dphi      (dr_f: centre to centre; at
             an edge, centre to the radius redge where the edge pressure acts)
        c2 = rho^2 / eta int_cell h^3 dphi (u_S^2/40 + u_S u_H/30 + u_H^2/40),
             u_S = omega_runner r_f, u_H = omega_carrier r_f
    which is rho q_r r_f dphi with the centrifugal radial mass flux of eq. (9),
    q_r = rho h^3 / (eta r) (u_S^2/40 + u_S u_H/30 + u_H^2/40) (derived from
    eta d^2v/dz^2 = -rho u_phi(z)^2 / r with u_phi linear across the gap, v = 0 at the walls).
    cell: h, hdot = cell averages over its angle dphi_i (the film mass is exact for a step
    inside the cell), a_st = rho r_j dr dphi_i (the exact annulus area).

The Couette velocity is relative to the carrier because the grid (and the profile) is fixed
to it; the centrifugal flow uses the absolute surface speeds, as eq. (9). Coriolis terms of
a rotating carrier frame are neglected (thin film, as the paper).

Supply regions (cells held at supply pressure) start at their cell faces, not at their
centres: an i-face between a fed and a free cell integrates only over the free half
interval, and the radial conductance of a face between a fed and a free cell uses the
distance from the face to the free centre (``gmul2``, 2 for a uniform grid). The fed area
then carries the supply pressure over its whole extent, as a groove or pocket does.

Quadrature arrays (built once by the film class, see films.thrust):
    qa, qb (n1, nq, 4): for the half intervals of i-face i, from the centre of cell i-1 to the
    face and from the face to the centre of cell i: weight (rad), h_p (m), cos, sin at each
    node; nqa, nqb (n1,) int64: numbers of used nodes; qc, nqc the same for cell i itself
    (face i to face i+1). Each interval is split at the profile's steps and kinks. fmode (n1, n2) int64: 0 both half intervals of
    i-face (i, j), 1 only qb (cell i-1 is fed), 2 only qa (cell i is fed).
    Radii: rc (n2,) cell centres, rf (n2 + 1,) faces (m).

Kinematics vector ``kin`` (SI):
    0 z, 1 tilt_x, 2 tilt_y, 3 vz, 4 wx, 5 wy, 6 omega_runner, 7 omega_carrier
"""
import math

from .._jit import jit

KIN_SIZE = 8


#: Rows of the (COEF_ROWS, n2 + 1) scratch array of thrust_coefficients.
COEF_ROWS = 16


#: Rows of the (FACE_ROWS, n1, n2 + 1) array of face_factors.
FACE_ROWS = 3


@jit
def face_factors(rho, eta, rc, rf, redge, gmul2, face):
    """The parts of the face coefficients that change only with the viscosity and density:
    face[0, i, jf] = gmul2 rho r_f / (12 dr_f eta_f) of the j-faces (eta_f the mean of the
    face's two cells, the edge cell at an edge), face[1, i, jf] = 1 / eta_f, and
    face[2, i, j] = rho ln(r_{j+1/2} / r_{j-1/2}) / (6 (eta_i + eta_{i-1})) of the i-faces
    (j < n2); face[0] and face[2] in kg/(s Pa m^3) (conductance per gap moment: g2 =
    face[0] int h^3 dphi, g1 = face[2] / int h^-3 dphi), face[1] in 1/(Pa s). Computed
    when the temperature is set (films.thrust), so that an evaluation divides by nothing
    but its gaps (thrust bench: 56 -> 44 us per assembly)."""
    n1, n2 = eta.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        for jf in range(n2 + 1):
            if jf == 0:
                drf = rc[0] - redge[0]
                ef = eta[i, 0]
            elif jf == n2:
                drf = redge[1] - rc[n2 - 1]
                ef = eta[i, n2 - 1]
            else:
                drf = rc[jf] - rc[jf - 1]
                ef = 0.5 * (eta[i, jf - 1] + eta[i, jf])
            face[0, i, jf] = gmul2[i, jf] * rho * rf[jf] / (12.0 * drf * ef)
            face[1, i, jf] = 1.0 / ef
        for j in range(n2):
            face[2, i, j] = rho * math.log(rf[j + 1] / rf[j]) / (6.0 * (eta[i, j] + eta[im, j]))
        face[2, i, n2] = 0.0


@jit
def _inverse_gap_sums(quad, n, i, rc, z, tx, ty, h_floor, s2, s3):
    """s2[j] = sum_q w_q / h_q^2, s3[j] = sum_q w_q / h_q^3 over the n >= 1 quadrature
    nodes quad[i, q] = (weight, h_p, cos, sin) of the half interval, at every cell radius
    rc[j] (the radius innermost: the loop vectorises)."""
    n2 = rc.shape[0]
    for q in range(n):
        w = quad[i, q, 0]
        hz = quad[i, q, 1] + z
        t = tx * quad[i, q, 3] - ty * quad[i, q, 2]
        if q == 0:
            for j in range(n2):
                hn = hz + rc[j] * t
                hn = hn if hn > h_floor else h_floor
                u = 1.0 / hn
                v = u * u * w
                s2[j] = v
                s3[j] = v * u
        else:
            for j in range(n2):
                hn = hz + rc[j] * t
                hn = hn if hn > h_floor else h_floor
                u = 1.0 / hn
                v = u * u * w
                s2[j] += v
                s3[j] += v * u


@jit
def thrust_coefficients(kin, rho, h_floor, centrifugal, dphi, rc, rf, qa, nqa, qb, nqb,
                        qc, nqc, fmode, face, g1, c1, g2, c2, a_st, h, hdot, scr):
    """Fill the face coefficients of reynolds.py for a thrust film (radius loop innermost).

    Every quadrature node has the same angle at every radius, so its gap is
    (h_p + z) + r (tilt_x sin - tilt_y cos): the two angle-only terms are formed once per
    node and the loops over the radius (contiguous in every (n1, n2) array) run innermost,
    where they vectorise (the reciprocals of the inverse-gap moments dominate). face: the
    viscosity and density factors of ``face_factors``. The sums over the nodes keep the
    order of the cell-by-cell assembly (tests/thrust_reference.py), whose coefficients it
    gives to round-off. scr (COEF_ROWS, n2 + 1) is scratch: per-radius constants and the
    node sums.
    """
    n1, n2 = h.shape
    om = kin[6] - kin[7]
    wS = kin[6]
    wH = kin[7]
    cf = (wS * wS / 40.0 + wS * wH / 30.0 + wH * wH / 40.0) if centrifugal else 0.0
    z = kin[0]
    tx = kin[1]
    ty = kin[2]
    vz = kin[3]
    wx = kin[4]
    wy = kin[5]
    kc2 = scr[1]
    kc1 = scr[3]
    ka = scr[4]
    acc = scr[5]
    hm = scr[6]
    sh = scr[7]
    shd = scr[8]
    a2 = scr[9]
    a3 = scr[10]
    b2 = scr[11]
    b3 = scr[12]
    for jf in range(n2 + 1):
        r = rf[jf]
        kc2[jf] = rho * rho * cf * r * r
        hm[jf] = 1e300
    for j in range(n2):
        r = rc[j]
        dr = rf[j + 1] - rf[j]
        kc1[j] = rho * 0.5 * om * r * dr
        ka[j] = rho * r * dr
    for i in range(n1):
        # radial faces: int_cell h^3 dphi at every face radius; cell sums of h, dh/dt
        for q in range(nqc[i]):
            w = qc[i, q, 0]
            hz = qc[i, q, 1] + z
            t = tx * qc[i, q, 3] - ty * qc[i, q, 2]
            tw = wx * qc[i, q, 3] - wy * qc[i, q, 2]
            first = q == 0
            for jf in range(n2 + 1):
                hn = hz + rf[jf] * t
                hm[jf] = hn if hn < hm[jf] else hm[jf]
                hn = hn if hn > h_floor else h_floor
                acc[jf] = (0.0 if first else acc[jf]) + w * hn * hn * hn
            for j in range(n2):
                hn = hz + rc[j] * t
                hn = hn if hn > h_floor else h_floor
                sh[j] = (0.0 if first else sh[j]) + w * hn
                shd[j] = (0.0 if first else shd[j]) + w * (vz + rc[j] * tw)
        g2i = g2[i]
        c2i = c2[i]
        k2i = face[0, i]
        ei = face[1, i]
        for jf in range(n2 + 1):
            g2i[jf] = k2i[jf] * acc[jf]
            c2i[jf] = kc2[jf] * (ei[jf] * acc[jf])
        # cell averages of h and dh/dt
        d = dphi[i]
        hi = h[i]
        hdi = hdot[i]
        ai = a_st[i]
        for j in range(n2):
            hi[j] = sh[j] / d
            hdi[j] = shd[j] / d
            ai[j] = ka[j] * d
        # i-face: inverse-gap moments over the half intervals before and after face i
        _inverse_gap_sums(qa, nqa[i], i, rc, z, tx, ty, h_floor, a2, a3)
        _inverse_gap_sums(qb, nqb[i], i, rc, z, tx, ty, h_floor, b2, b3)
        # (split in two loops of few arrays each, so that both vectorise)
        fm = fmode[i]
        for j in range(n2):
            mode = fm[j]
            a2[j] = (a2[j] if mode != 1 else 0.0) + (b2[j] if mode != 2 else 0.0)
            a3[j] = (a3[j] if mode != 1 else 0.0) + (b3[j] if mode != 2 else 0.0)
        g1i = g1[i]
        c1i = c1[i]
        k1i = face[2, i]
        for j in range(n2):
            inv = 1.0 / a3[j]
            g1i[j] = k1i[j] * inv
            c1i[j] = kc1[j] * a2[j] * inv
    hmin = 1e300
    for jf in range(n2 + 1):
        hmin = hm[jf] if hm[jf] < hmin else hmin
    return hmin
