"""The straightforward (cell-by-cell) thrust-film coefficient assembly, kept as the reference
that kernels/thrust_gap.thrust_coefficients (radius loop innermost, vectorised) must equal
bit for bit (tests/test_thrust.py). Not used by the package."""
import math

from exudyn_hydro._jit import jit


@jit
def node_gap(hp, c, s, r, kin):
    """Gap (m) at a node of profile depth hp, cos/sin of its angle, radius r (no floor)."""
    return hp + kin[0] + r * (kin[1] * s - kin[2] * c)


@jit
def _inverse_gap_moments(quad, n, i, r, z, tx, ty, h_floor):
    """Quadrature sums of h^-2 and h^-3 (rad m^-2, rad m^-3) over the rule quad[i, :n]."""
    i2 = 0.0
    i3 = 0.0
    for q in range(n):
        hn = quad[i, q, 1] + z + r * (tx * quad[i, q, 3] - ty * quad[i, q, 2])
        hn = hn if hn > h_floor else h_floor
        # one division per node (h^-2 and h^-3 from 1/h)
        u = 1.0 / hn
        v = u * u * quad[i, q, 0]
        i2 += v
        i3 += v * u
    return i2, i3


@jit
def thrust_coefficients(kin, rho, h_floor, centrifugal, dphi, rc, rf, redge, qa, nqa, qb, nqb,
                        qc, nqc, fmode, gmul2, eta, g1, c1, g2, c2, a_st, h, hdot):
    """Fill the face coefficients of reynolds.py for a thrust film (see module docstring).

    dphi (n1,): cell angles (rad), uniform or with faces on the profile's breaks
    (films.thrust, ``angular='aligned'``). eta (n1, n2) cell viscosity (Pa s). redge (2,):
    radii (m) where the edge pressures act: rf[0], rf[n2] for cell-centred radii; the film
    edges themselves for edge nodes (films.thrust, ``radial='nodes'``). Returns the smallest
    geometric gap (m) at the quadrature nodes (negative where the surfaces overlap); the
    film itself uses max(h, h_floor) at every node. Loops run radius-outer so that the per-
    radius constants (ln of the face radii, the centre distances, r dr) are computed once
    per radius, not once per cell.
    """
    n1, n2 = h.shape
    om = kin[6] - kin[7]
    wS = kin[6]
    wH = kin[7]
    cf = (wS * wS / 40.0 + wS * wH / 30.0 + wH * wH / 40.0) if centrifugal else 0.0
    # kinematics in locals: the output arrays could alias kin as far as the compiler
    # knows, so reading kin[k] in the loops would reload it after every store
    z = kin[0]
    tx = kin[1]
    ty = kin[2]
    vz = kin[3]
    wx = kin[4]
    wy = kin[5]
    hmin = 1e300
    for jf in range(n2 + 1):
        # radial face jf at rf[jf]: g2 = gmul2 rho r / (12 eta drf) int_cell h^3 dphi
        r = rf[jf]
        if jf == 0:
            drf = rc[0] - redge[0]
        elif jf == n2:
            drf = redge[1] - rc[n2 - 1]
        else:
            drf = rc[jf] - rc[jf - 1]
        kg2 = rho * r / (12.0 * drf)
        kc2 = rho * rho * cf * r * r
        jlo = jf - 1 if jf > 0 else 0
        jhi = jf if jf < n2 else n2 - 1
        for i in range(n1):
            i3 = 0.0
            for q in range(nqc[i]):
                hn = qc[i, q, 1] + z + r * (tx * qc[i, q, 3] - ty * qc[i, q, 2])
                hmin = hn if hn < hmin else hmin
                hn = hn if hn > h_floor else h_floor
                i3 += qc[i, q, 0] * hn * hn * hn
            e = 0.5 * (eta[i, jlo] + eta[i, jhi])
            ie = i3 / e
            g2[i, jf] = gmul2[i, jf] * kg2 * ie
            c2[i, jf] = kc2 * ie
        if jf == n2:
            continue
        j = jf
        r = rc[j]
        dr = rf[j + 1] - rf[j]
        kg1 = rho * math.log(rf[j + 1] / rf[j]) / 6.0    # 2 rho ln / 12: e is twice the mean
        kc1 = rho * 0.5 * om * r * dr
        ka = rho * r * dr
        for i in range(n1):
            im = i - 1 if i > 0 else n1 - 1
            # cell averages of h and dh/dt
            sh = 0.0
            shd = 0.0
            for q in range(nqc[i]):
                cq = qc[i, q, 2]
                sq = qc[i, q, 3]
                hn = qc[i, q, 1] + z + r * (tx * sq - ty * cq)    # node_gap
                hn = hn if hn > h_floor else h_floor
                sh += qc[i, q, 0] * hn
                shd += qc[i, q, 0] * (vz + r * (wx * sq - wy * cq))
            h[i, j] = sh / dphi[i]
            hdot[i, j] = shd / dphi[i]
            a_st[i, j] = ka * dphi[i]
            # i-face: exact 1-D integrals between the centres i-1 and i
            i3 = 0.0
            i2 = 0.0
            mode = fmode[i, j]
            if mode != 1:
                a2, a3 = _inverse_gap_moments(qa, nqa[i], i, r, z, tx, ty, h_floor)
                i2 += a2
                i3 += a3
            if mode != 2:
                a2, a3 = _inverse_gap_moments(qb, nqb[i], i, r, z, tx, ty, h_floor)
                i2 += a2
                i3 += a3
            inv = 1.0 / ((eta[i, j] + eta[im, j]) * i3)    # 1 / (2 eta_face I_3)
            g1[i, j] = kg1 * inv
            c1[i, j] = kc1 * i2 * (eta[i, j] + eta[im, j]) * inv
    return hmin
