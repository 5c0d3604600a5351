"""Journal film gap h(theta, z, t), its rate, and the finite-volume face coefficients.

Bore (outer surface) profile of n_lobes lobes, lobe k spanning
[theta_s + k s, theta_s + (k + 1) s), s = 2 pi / n_lobes, with its centre offset by
e_p = m c_l towards the angle theta_pk = theta_s + (k + alpha) s (preload m, offset alpha):

    c(theta) = c_l - e_p cos(theta - theta_pk)         (plain bore: e_p = 0, c = c_l)

The profile turns with the bore at angle phi_b(t). The journal (inner surface) centre
sits at (ex, ey) at the centre plane z = 0 and its axis is turned by the small angles
(phi_x, phi_y) about the bore's x and y axes, so that at axial position z

    ex(z) = ex + z phi_y,      ey(z) = ey - z phi_x
    h = c(theta - phi_b) - ex(z) cos(theta) - ey(z) sin(theta)
    dh/dt = -omega_b c'(theta - phi_b) - (vx + z wy) cos(theta) - (vy - z wx) sin(theta)

theta is measured from the x axis towards y, z along the bearing axis from the centre plane.
All lengths in m, angles in rad, rates in m/s and rad/s.

Kinematics vector ``kin`` (SI):
    0 ex, 1 ey, 2 phi_x, 3 phi_y, 4 vx, 5 vy, 6 wx, 7 wy,
    8 omega_journal, 9 omega_bore, 10 phi_bore
Geometry vector ``geo``:
    0 R, 1 L, 2 c_l, 3 e_p, 4 n_lobes, 5 theta_s, 6 alpha, 7 h_floor
"""
import math

from .._jit import jit

TWO_PI = 2.0 * math.pi
#: Angles between exact evaluations of cos and sin in the assembly loops (rotation
#: recurrences in between, accurate to ~TRIG_RESEED ulp).
TRIG_RESEED = 16


@jit
def bore_clearance(theta, c_l, e_p, n_lobes, theta_s, alpha):
    """Bore clearance c(theta) (m) and dc/dtheta (m/rad) of the lobed profile."""
    if e_p == 0.0:
        return c_l, 0.0
    s = TWO_PI / n_lobes
    t = (theta - theta_s) % TWO_PI
    k = math.floor(t / s)
    tp = theta_s + (k + alpha) * s
    return c_l - e_p * math.cos(theta - tp), e_p * math.sin(theta - tp)


@jit
def gap(theta, z, kin, geo):
    """Film thickness h (m) and its rate dh/dt (m/s) at (theta, z), without the floor."""
    c, dc = bore_clearance(theta - kin[10], geo[2], geo[3], int(geo[4]), geo[5], geo[6])
    ct = math.cos(theta)
    st = math.sin(theta)
    exz = kin[0] + z * kin[3]
    eyz = kin[1] - z * kin[2]
    h = c - exz * ct - eyz * st
    hd = -kin[9] * dc - (kin[4] + z * kin[7]) * ct - (kin[5] - z * kin[6]) * st
    return h, hd


@jit
def _step_face(hm, hp):
    """h^3 and Couette gap of a face between gaps hm (before) and hp (after) it.

    Two half-cells in series: the conductance goes with the harmonic mean of h^3, and the
    Couette gap (hm^-2 + hp^-2) / (hm^-3 + hp^-3) makes the full-film flux across a step
    exact; both reduce to h^3 and h where the gap is continuous.
    """
    if hm == hp:
        return hm * hm * hm, hm
    am = 1.0 / (hm * hm)
    ap = 1.0 / (hp * hp)
    bm = am / hm
    bp = ap / hp
    return 2.0 / (bm + bp), (am + ap) / (bm + bp)


@jit
def face_fluidity(eta, fl1, fl2):
    """Face fluidities 1/eta (1/(Pa s)) of the journal grid from the cell viscosity eta.

    fl1[i, j]: circumferential face i-1/2 (mean of the two cells' viscosities), fl2[i, j]:
    axial face j-1/2, the edge faces j = 0 and j = n2 taking their cell's viscosity. Called
    when the viscosity changes, so that the per-step assembly needs no division.
    """
    n1, n2 = eta.shape
    for i in range(n1):
        im = i - 1 if i > 0 else n1 - 1
        for j in range(n2):
            fl1[i, j] = 2.0 / (eta[i, j] + eta[im, j])
            fl2[i, j] = 1.0 / eta[i, 0] if j == 0 else 2.0 / (eta[i, j] + eta[i, j - 1])
        fl2[i, n2] = 1.0 / eta[i, n2 - 1]


@jit
def bore_profile(phi_b, geo, prof):
    """The lobed bore's clearance at the grid's angles for the bore angle phi_b (rad):
    prof[0, i], prof[1, i] <- c (m), dc/dtheta (m/rad) at the centre of angle i, prof[2, i],
    prof[3, i] <- c just before and just after its face i - 1/2 (m); prof[4, 0] <- phi_b,
    the angle they hold (journal_coefficients reuses them while the bore has not turned).
    """
    n1 = prof.shape[1]
    dth = TWO_PI / n1
    side = 1e-9 * dth
    c_l = geo[2]
    e_p = geo[3]
    n_lobes = int(geo[4])
    th_s = geo[5]
    alpha = geo[6]
    for i in range(n1):
        th_c = (i + 0.5) * dth
        th_f = i * dth
        prof[0, i], prof[1, i] = bore_clearance(th_c - phi_b, c_l, e_p, n_lobes, th_s,
                                                alpha)
        prof[2, i], _ = bore_clearance(th_f - side - phi_b, c_l, e_p, n_lobes, th_s, alpha)
        prof[3, i], _ = bore_clearance(th_f + side - phi_b, c_l, e_p, n_lobes, th_s, alpha)
    prof[4, 0] = phi_b


@jit
def journal_coefficients(kin, geo, rho, fl1, fl2, g1, c1, g2, c2, a_st, h, hdot, prof):
    """Fill the face coefficients of reynolds.py for a journal film.

    fl1, fl2: face fluidities (1/(Pa s), face_fluidity), rho density (kg/m^3). Returns the
    smallest gap (m) over cell centres and faces, negative where the surfaces overlap; the
    film itself is limited to h >= h_floor = geo[7]. The bore profile is evaluated once per
    angle, on both sides of every circumferential face, so that the steps between lobes
    are treated by _step_face; a lobed profile is kept in prof (5, n1) (bore_profile) and
    evaluated again only when the bore angle kin[10] has changed (three profile
    evaluations per angle were half a lobed film's assembly: 11.6 against 5.2 us on 64x16).
    """
    n1, n2 = h.shape
    R = geo[0]
    L = geo[1]
    c_l = geo[2]
    e_p = geo[3]
    hf = geo[7]
    dth = TWO_PI / n1
    dz = L / n2
    dx = R * dth
    u_mean = 0.5 * R * (kin[8] + kin[9])
    phi_b = kin[10]
    om_b = kin[9]
    hmin = 1e300
    # constant factors of the face coefficients (hoisted: without fastmath the compiler
    # keeps every division of a written-out product)
    k1 = rho / 12.0 * dz / dx
    k2 = rho / 12.0 * dx / dz
    kc = rho * u_mean * dz
    area = rho * dx * dz
    lobed = e_p != 0.0
    z_lo = -0.5 * L                      # first and last axial face
    z_hi = -0.5 * L + n2 * dz
    zc_lo = z_lo + 0.5 * dz              # first and last cell centre
    zc_hi = -0.5 * L + (n2 - 1) * dz + 0.5 * dz
    # cos and sin of the face and centre angles by rotation from one angle to the next
    # (four library calls per angle were half the assembly), re-seeded every
    # TRIG_RESEED angles so that round-off cannot accumulate
    cd = math.cos(dth)
    sd = math.sin(dth)
    cf = sf = cc = sc = 0.0              # set at i = 0
    if lobed and not prof[4, 0] == phi_b:
        bore_profile(phi_b, geo, prof)
    for i in range(n1):
        th_c = (i + 0.5) * dth
        th_f = i * dth
        if i % TRIG_RESEED == 0:
            cc = math.cos(th_c)
            sc = math.sin(th_c)
            cf = math.cos(th_f)
            sf = math.sin(th_f)
        else:
            cc, sc = cc * cd - sc * sd, sc * cd + cc * sd
            cf, sf = cf * cd - sf * sd, sf * cd + cf * sd
        if lobed:
            clc = prof[0, i]
            dclc = prof[1, i]
            clm = prof[2, i]
            clp = prof[3, i]
        else:
            clc = c_l
            dclc = 0.0
            clm = clp = c_l
        hd0 = -om_b * dclc - kin[4] * cc - kin[5] * sc
        hd1 = -kin[7] * cc + kin[6] * sc          # d(hdot)/dz
        h0 = clc - kin[0] * cc - kin[1] * sc      # centre-line gap and its slope along z
        h1 = -kin[3] * cc + kin[2] * sc
        f0 = kin[0] * cf + kin[1] * sf            # journal offset towards the face angle
        f1 = kin[3] * cf - kin[2] * sf
        # every gap of this angle is linear in z: its smallest value is at an end of the
        # axial range (so that the loops below carry no reduction and vectorise)
        for hz in (h0 + z_lo * h1, h0 + z_hi * h1, h0 + zc_lo * h1, h0 + zc_hi * h1,
                   clm - (f0 + zc_lo * f1), clm - (f0 + zc_hi * f1)):
            hmin = hz if hz < hmin else hmin
        if lobed:
            for hz in (clp - (f0 + zc_lo * f1), clp - (f0 + zc_hi * f1)):
                hmin = hz if hz < hmin else hmin
        # axial faces j - 1/2 (j = 0 and n2 are the edges, half a cell away)
        g2i = g2[i]
        fl2i = fl2[i]
        for j in range(n2 + 1):
            hz = h0 + (-0.5 * L + j * dz) * h1
            hz = hz if hz > hf else hf
            g2i[j] = k2 * hz * hz * hz * fl2i[j]
            c2[i, j] = 0.0
        g2i[0] *= 2.0
        g2i[n2] *= 2.0
        # cells
        hi_ = h[i]
        hdi = hdot[i]
        ai = a_st[i]
        for j in range(n2):
            z_c = -0.5 * L + j * dz + 0.5 * dz
            hc = h0 + z_c * h1
            hi_[j] = hc if hc > hf else hf
            hdi[j] = hd0 + z_c * hd1
            ai[j] = area
        # circumferential faces i - 1/2
        g1i = g1[i]
        c1i = c1[i]
        fl1i = fl1[i]
        if lobed:
            for j in range(n2):
                ef_ = f0 + (-0.5 * L + j * dz + 0.5 * dz) * f1
                hm = clm - ef_
                hm = hm if hm > hf else hf
                hp = clp - ef_
                hp = hp if hp > hf else hf
                h3, hu = _step_face(hm, hp)
                g1i[j] = k1 * h3 * fl1i[j]
                c1i[j] = kc * hu
        else:
            for j in range(n2):
                hm = clm - (f0 + (-0.5 * L + j * dz + 0.5 * dz) * f1)
                hm = hm if hm > hf else hf
                g1i[j] = k1 * hm * hm * hm * fl1i[j]
                c1i[j] = kc * hm
    return hmin
