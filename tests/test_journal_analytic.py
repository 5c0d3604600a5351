"""Physics validation of the journal film solver against closed-form lubrication theory.

Every expected number below is computed from a closed form written out in this file; the
derivations are summarised in the docstrings (signs in the code's conventions). Nothing is
copied from the solver's own output. ``test_reference_*`` checks the closed forms themselves
against direct quadrature of the analytic pressure fields, so that a wrong reference cannot
hide a wrong solver (or fail a right one).

Conventions used throughout (those of ``exudyn_hydro.kernels.journal_gap``): the journal
centre sits at (ex, ey) = e (cos psi, sin psi), eps = e / c, and with alpha = theta - psi

    h = c (1 - eps cos alpha)            (minimum gap at alpha = 0)

The film obeys the Reynolds equation (U = R (omega_journal + omega_bore), x = R theta)

    d/dx (h^3/(12 eta) dp/dx) + d/dz (h^3/(12 eta) dp/dz) = S,   S = (U/2) dh/dx + dh/dt,

the force on the journal is F = -int (p - p_amb) (cos theta, sin theta) R dtheta dz, and it
is reported here in its radial (along e) and tangential (90 deg ahead of e, towards +theta)
components F_r = F . (cos psi, sin psi), F_t = F . (-sin psi, cos psi). With psi = 0,
F_r = Fx and F_t = Fy.

General references: O. Pinkus & B. Sternlicht, "Theory of Hydrodynamic Lubrication",
McGraw-Hill 1961, ch. 3-4; B. J. Hamrock, S. R. Schmid, B. O. Jacobson, "Fundamentals of
Fluid Film Lubrication", 2nd ed., Dekker 2004, ch. 10 (infinitely long and short journal
bearings, Petroff); J. M. Vance, "Rotordynamics of Turbomachinery", Wiley 1988, ch. 6
(short squeeze-film damper forces); F. W. Ocvirk, NACA TN 2808 (1952).
"""
import math

import numpy as np
import pytest
from scipy.integrate import quad

import exudyn_hydro as eh

ETA = 0.01          # Pa s
RHO = 850.0         # kg/m^3
R = 0.02            # m
C = 20e-6           # m (c/R = 1e-3)
OMEGA = 100.0       # rad/s, journal speed of the rotating cases
P_AMB = 1e5         # Pa, the solver's default ambient pressure
LUB = eh.Lubricant.isoviscous(ETA, RHO)
EPS = (0.1, 0.3, 0.5, 0.7, 0.9)


def make_film(l_over_d, n_circ, n_axial, cavitation, **kw):
    g = eh.JournalGeometry(radius=R, length=2.0 * R * l_over_d, clearance=C)
    return eh.JournalFilm(g, LUB, n_circ=n_circ, n_axial=n_axial, cavitation=cavitation, **kw)


def solve(film, **kin):
    r = film.solve(**kin)
    assert r.converged, (r.iterations, r.update)
    return r


def rot(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


# ====================================================================== closed forms
def ocvirk_pi_film(eps, L, omega=OMEGA):
    """Short (Ocvirk) bearing, Guembel pi-film: (F_r, F_t) on the journal (N).

    For L/D -> 0 the Reynolds equation reduces to h^3/(12 eta) p_zz = S with
    S = (omega R / 2)(1/R) dh/dtheta = omega c eps sin(alpha) / 2, and p = p_amb at
    z = +-L/2, so

        p - p_amb = -(3 eta omega c eps sin(alpha) / h^3) (L^2/4 - z^2),

    positive on alpha in (-pi, 0) (converging gap ahead of the minimum). Integrating over z
    (int (L^2/4 - z^2) dz = L^3/6) and over the positive half with
    int_{-1}^{1} u/(1 - eps u)^3 du = 2 eps/(1 - eps^2)^2 and
    int_{-pi}^{0} sin^2/(1 - eps cos)^3 = pi / (2 (1 - eps^2)^{3/2}):

        F_r = -eta omega R L^3/c^2 * eps^2 / (1 - eps^2)^2          (towards the centre)
        F_t = +eta omega R L^3/c^2 * pi eps / (4 (1 - eps^2)^{3/2})

    (Hamrock et al. eqs. for the short-width bearing; Ocvirk 1952). Attitude angle
    phi = atan(F_t / -F_r) = atan(pi sqrt(1 - eps^2) / (4 eps)).
    """
    k = ETA * omega * R * L ** 3 / C ** 2
    return -k * eps ** 2 / (1 - eps ** 2) ** 2, k * math.pi * eps / (4 * (1 - eps ** 2) ** 1.5)


def ocvirk_peak_pressure(eps, L, omega=OMEGA):
    """Largest gauge pressure of the short bearing (Pa): z = 0 and
    cos(alpha*) = (sqrt(1 + 24 eps^2) - 1) / (4 eps), the root of
    d/dalpha [sin(alpha)/(1 - eps cos alpha)^3] = 0 on the pressurised side."""
    u = (math.sqrt(1 + 24 * eps ** 2) - 1) / (4 * eps)
    s = math.sqrt(1 - u * u)
    return 3 * ETA * omega * eps * L ** 2 / (4 * C ** 2) * s / (1 - eps * u) ** 3


def sommerfeld_pressure(alpha, eps, omega=OMEGA):
    """Infinitely long bearing, full Sommerfeld gauge pressure (Pa).

    Classical form (Sommerfeld 1904) with h = c (1 + eps cos phi), phi from the *maximum*
    gap: p = 6 eta omega (R/c)^2 eps sin phi (2 + eps cos phi)/((2 + eps^2)(1 + eps cos phi)^2).
    Here phi = alpha + pi (cos phi = -cos alpha, sin phi = -sin alpha), giving the form
    below; it satisfies h^3 dp/dtheta = 6 eta omega R^2 (h - h*), h* = 2c(1-eps^2)/(2+eps^2)
    (checked in test_reference_sommerfeld_pressure_solves_reynolds).
    """
    ca = np.cos(alpha)
    return (-6 * ETA * omega * (R / C) ** 2 * eps * np.sin(alpha) * (2 - eps * ca)
            / ((2 + eps ** 2) * (1 - eps * ca) ** 2))


def sommerfeld_full(eps, omega=OMEGA):
    """Full Sommerfeld (2 pi film) infinitely long bearing, force per unit length (N/m).

    F_r = 0 (p odd in alpha), F_t = 12 pi eta omega R^3 eps / (c^2 (2 + eps^2) sqrt(1 - eps^2))
    (Hamrock et al. ch. 10; = 12 pi eta U R^2 eps/(...) with U = omega R).
    """
    return 0.0, 12 * math.pi * ETA * omega * R ** 3 * eps / (
        C ** 2 * (2 + eps ** 2) * math.sqrt(1 - eps ** 2))


def guembel_half(eps, omega=OMEGA):
    """Half-Sommerfeld (Guembel) infinitely long bearing, force per unit length (N/m).

    The Sommerfeld pressure clipped at p >= p_amb integrated over alpha in (-pi, 0):
        F_r = -12 eta omega R^3 eps^2 / (c^2 (2 + eps^2)(1 - eps^2)),
        F_t = 6 pi eta omega R^3 eps / (c^2 (2 + eps^2) sqrt(1 - eps^2))
    (Hamrock et al. ch. 10; checked by quadrature in test_reference_long_bearing_loads).
    """
    k = ETA * omega * R ** 3 / C ** 2
    return (-12 * k * eps ** 2 / ((2 + eps ** 2) * (1 - eps ** 2)),
            6 * math.pi * k * eps / ((2 + eps ** 2) * math.sqrt(1 - eps ** 2)))


def sommerfeld_torques(eps, omega=OMEGA):
    """Friction torques per unit length (N m/m) of the full Sommerfeld long bearing,
    journal turning at omega, bore at rest.

    Journal shear tau_j = eta (u_b - u_j)/h - (h/2) dp/dx. The Couette part integrates with
    int dtheta/h = 2 pi/(c sqrt(1 - eps^2)); the Poiseuille part, by parts,
    -(R/2) int h dp/dtheta dtheta = (R/2) int p dh/dtheta = -(e/2) F_t. With Sommerfeld's F_t:

        T_j = -(2 pi eta omega R^3/c) (2 + 4 eps^2) / ((2 + eps^2) sqrt(1 - eps^2)),
        T_b = +(4 pi eta omega R^3/c) sqrt(1 - eps^2) / (2 + eps^2)

    (the classical Sommerfeld friction: journal friction force 4 pi (1 + 2 eps^2) eta U R/
    (c (2 + eps^2) sqrt(1 - eps^2)) per unit length; Pinkus & Sternlicht ch. 3).
    """
    k = 2 * math.pi * ETA * omega * R ** 3 / C
    s = math.sqrt(1 - eps ** 2)
    return -k * (2 + 4 * eps ** 2) / ((2 + eps ** 2) * s), 2 * k * s / (2 + eps ** 2)


def squeeze_short(eps, L, whirl):
    """Short squeeze-film damper, circular centred whirl, (F_r, F_t) on the journal (N).

    Journal at (eps c, 0) moving with (vx, vy) = (0, eps c Omega): dh/dt = -vy sin(theta),
    no rotation. Short-bearing Reynolds h^3/(12 eta) p_zz = dh/dt gives

        p - p_amb = (6 eta eps c Omega sin(theta) / h^3) (L^2/4 - z^2),

    positive on theta in (0, pi) where the gap closes. With the integrals of ocvirk_pi_film:

        pi film : F_r = -(eta R L^3/c^2) eps Omega 2 eps/(1 - eps^2)^2,
                  F_t = -(eta R L^3/c^2) eps Omega pi / (2 (1 - eps^2)^{3/2})
        2pi film: F_r = 0, F_t = -(eta R L^3/c^2) eps Omega pi / (1 - eps^2)^{3/2}

    F_t < 0: the tangential force opposes the whirl velocity (Vance 1988, ch. 6).
    Returns the pi-film pair; the 2pi film is (0, 2 F_t).
    """
    k = ETA * R * L ** 3 / C ** 2 * eps * whirl
    return -k * 2 * eps / (1 - eps ** 2) ** 2, -k * math.pi / (2 * (1 - eps ** 2) ** 1.5)


def finite_first_harmonic_load(L, source):
    """Exact finite-length load of a centred film with the source S = source * sin(theta) (N).

    For h = c (constant, eps -> 0) the Reynolds equation is linear with constant
    coefficients: (c^3/(12 eta)) (p_thth/R^2 + p_zz) = source sin(theta). p = g(z) sin(theta)
    with g'' - g/R^2 = 12 eta source / c^3, g(+-L/2) = 0:

        g = -(12 eta source R^2 / c^3) (1 - cosh(z/R)/cosh(L/(2R))),
        F_y = -pi R int g dz = (12 pi eta source R^3 / c^3) (L - 2R tanh(L/(2R))),  F_x = 0.

    Rotation with eccentricity e along x: S = (omega/2) dh/dtheta = (omega e / 2) sin(theta)
    (the small-eps limit; O(eps^2) relative corrections); pure squeeze vy of a centred
    journal: S = dh/dt = -vy sin(theta) (exact). Limits: L >> R gives 6 pi eta omega R^3 eps
    L/c^2, Sommerfeld's small-eps value; L << R gives pi eta omega R L^3 eps/(2 c^2),
    Ocvirk's 2pi-film value.
    """
    a = L / (2 * R)
    return 12 * math.pi * ETA * source * R ** 3 / C ** 3 * (L - 2 * R * math.tanh(a))


def tilt_moment_exact(L, rate):
    """Exact moment M_x (N m) of a centred, untilted film with S = rate * z * sin(theta).

    Pure tilt rate wx of a centred journal: dh/dt = -(vy - z wx) sin(theta) = wx z sin(theta),
    so rate = wx; constant h = c makes the problem linear. p = f(z) sin(theta),
    f'' - f/R^2 = 12 eta rate z / c^3, f(+-L/2) = 0:

        f = K ((L/2) sinh(z/R)/sinh(a) - z),  K = 12 eta rate R^2 / c^3,  a = L/(2R),
        M_x = -int z dF_y = pi R int z f dz = pi R K ((L^2 R/2) coth(a) - L R^2 - L^3/12).

    Short limit (a -> 0): M_x = -pi eta R L^5 rate / (60 c^3) (tilt_moment_short).
    A rotating journal with a small static tilt phi_y has S = (omega/2) dh/dtheta
    = (omega phi_y / 2) z sin(theta) to first order in the tilt: rate = omega phi_y / 2.
    """
    a = L / (2 * R)
    K = 12 * ETA * rate * R ** 2 / C ** 3
    return math.pi * R * K * (L ** 2 * R / 2 / math.tanh(a) - L * R ** 2 - L ** 3 / 12)


def tilt_moment_short(L, rate):
    """Short-bearing tilting squeeze moment: with S = rate z sin(theta),
    p - p_amb = (2 eta rate sin(theta)/c^3)(z^3 - L^2 z/4) and
    M_x = pi R (2 eta rate/c^3) int (z^4 - L^2 z^2/4) dz = -pi eta R L^5 rate/(60 c^3)."""
    return -math.pi * ETA * R * L ** 5 * rate / (60 * C ** 3)


def petroff_torque(L, omega):
    """Petroff (1883): centred journal, uniform gap c, no pressure gradient:
    tau_j = eta (u_b - u_j)/c, T_j = R tau_j 2 pi R L = -2 pi eta omega R^3 L / c for the
    journal turning at omega; the bore receives the opposite torque."""
    return -2 * math.pi * ETA * omega * R ** 3 * L / C


# ====================================================================== reference checks
@pytest.mark.parametrize("eps", EPS)
def test_reference_short_bearing_loads(eps):
    """The Ocvirk and squeeze closed forms equal quadrature of their own pressure fields."""
    L = 1e-3
    pz = L ** 3 / 6  # int (L^2/4 - z^2) dz

    def p_rot(a):   # z-integrated gauge pressure, rotation
        return -3 * ETA * OMEGA * C * eps * math.sin(a) / (C * (1 - eps * math.cos(a))) ** 3 * pz

    def p_sq(a):    # z-integrated gauge pressure, squeeze with whirl OMEGA
        return 6 * ETA * eps * C * OMEGA * math.sin(a) / (C * (1 - eps * math.cos(a))) ** 3 * pz

    def load(p, lo, hi):
        fr = -R * quad(lambda a: max(p(a), 0.0) * math.cos(a), lo, hi, limit=200)[0]
        ft = -R * quad(lambda a: max(p(a), 0.0) * math.sin(a), lo, hi, limit=200)[0]
        return fr, ft

    fr, ft = load(p_rot, -math.pi, math.pi)
    er, et = ocvirk_pi_film(eps, L)
    assert fr == pytest.approx(er, rel=1e-8) and ft == pytest.approx(et, rel=1e-8)
    fr, ft = load(p_sq, -math.pi, math.pi)
    er, et = squeeze_short(eps, L, OMEGA)
    assert fr == pytest.approx(er, rel=1e-8) and ft == pytest.approx(et, rel=1e-8)
    # peak pressure: z = 0 value of the rotation field
    peak = max(-3 * ETA * OMEGA * C * eps * math.sin(a) / (C * (1 - eps * math.cos(a))) ** 3
               * L ** 2 / 4 for a in np.linspace(-math.pi, 0, 200001))
    assert peak == pytest.approx(ocvirk_peak_pressure(eps, L), rel=1e-6)


@pytest.mark.parametrize("eps", EPS)
def test_reference_long_bearing_loads(eps):
    """Sommerfeld / Guembel / friction closed forms equal quadrature of the Sommerfeld p."""
    p = lambda a: float(sommerfeld_pressure(a, eps))
    # each half separately (the radial halves cancel; quad cannot resolve a zero integral)
    full = [-R * sum(quad(lambda a: p(a) * f(a), lo, hi, limit=200)[0]
                     for lo, hi in ((-math.pi, 0.0), (0.0, math.pi)))
            for f in (math.cos, math.sin)]
    half = [-R * quad(lambda a: max(p(a), 0.0) * f(a), -math.pi, math.pi, limit=200)[0]
            for f in (math.cos, math.sin)]
    fr, ft = sommerfeld_full(eps)
    assert abs(full[0]) < 1e-9 * ft and full[1] == pytest.approx(ft, rel=1e-8)
    assert half == pytest.approx(list(guembel_half(eps)), rel=1e-8)
    # friction: journal and bore shear with dp/dx from the analytic field
    h = lambda a: C * (1 - eps * math.cos(a))
    dp = lambda a: (p(a + 1e-6) - p(a - 1e-6)) / 2e-6   # dp/dtheta
    tj = R * quad(lambda a: (-ETA * OMEGA * R / h(a) - 0.5 * h(a) * dp(a) / R) * R, -math.pi,
                  math.pi, limit=200)[0]
    tb = R * quad(lambda a: (ETA * OMEGA * R / h(a) - 0.5 * h(a) * dp(a) / R) * R, -math.pi,
                  math.pi, limit=200)[0]
    ej, eb = sommerfeld_torques(eps)
    assert tj == pytest.approx(ej, rel=1e-6) and tb == pytest.approx(eb, rel=1e-6)


@pytest.mark.parametrize("eps", (0.3, 0.9))
def test_reference_sommerfeld_pressure_solves_reynolds(eps):
    """p(alpha) solves h^3 dp/dtheta = 6 eta omega R^2 (h - h*) and vanishes at alpha = 0, pi."""
    a = np.linspace(-3.0, 3.0, 61)
    d = 1e-6
    dp = (sommerfeld_pressure(a + d, eps) - sommerfeld_pressure(a - d, eps)) / (2 * d)
    h = C * (1 - eps * np.cos(a))
    hs = 2 * C * (1 - eps ** 2) / (2 + eps ** 2)
    lhs = h ** 3 * dp
    rhs = 6 * ETA * OMEGA * R ** 2 * (h - hs)
    assert np.allclose(lhs, rhs, rtol=0, atol=1e-6 * np.abs(rhs).max())
    assert abs(sommerfeld_pressure(0.0, eps)) < 1e-6 and abs(sommerfeld_pressure(math.pi, eps)) < 1e-3


def test_reference_finite_length_forms():
    """The exact finite-length forms reduce to the short and long limits."""
    L = 1e-4
    src = OMEGA * 0.01 * C / 2
    short = 2 * ocvirk_pi_film(0.01, L)[1]            # 2pi film, small eps
    assert finite_first_harmonic_load(L, src) == pytest.approx(short, rel=1e-3)
    L = 100 * R
    assert finite_first_harmonic_load(L, src) / L == pytest.approx(
        sommerfeld_full(0.01)[1] * (1 - 2 * R / L), rel=1e-4)
    L = 2e-3
    assert tilt_moment_exact(L, 3.0) == pytest.approx(tilt_moment_short(L, 3.0), rel=1e-3)


# ====================================================================== 1. short bearing
SHORT_LD = 0.025   # L/D; the O((L/D)^2) finite-length correction is ~0.6 % at eps = 0.9
SHORT_GRID = (512, 64)


@pytest.fixture(scope="module")
def short_films():
    return {cav: make_film(SHORT_LD, *SHORT_GRID, cav)
            for cav in ("half-sommerfeld", "none", "reynolds")}


@pytest.mark.parametrize("eps", EPS)
def test_short_bearing_half_sommerfeld(short_films, eps):
    """Half-Sommerfeld film vs Ocvirk's pi-film short bearing within 2 %.

    Tolerance: the short-bearing closed form neglects the circumferential Poiseuille flow,
    a relative error O((L/D)^2 / (1 - eps)) that at L/D = 0.025 stays below 1 % up to
    eps = 0.9 (at L/D = 0.05 it reaches ~2.7 % at eps = 0.9, hence the choice). The
    discretisation error on 512 x 64 cells is ~0.2 % (second order; axial 32 -> 64 cells
    changes the loads by 0.15 %). Radial, tangential, attitude angle and peak pressure.
    """
    L = 2 * R * SHORT_LD
    r = solve(short_films["half-sommerfeld"], ex=eps * C, omega_journal=OMEGA)
    fr, ft = ocvirk_pi_film(eps, L)
    assert r.force[0] == pytest.approx(fr, rel=0.02)
    assert r.force[1] == pytest.approx(ft, rel=0.02)
    att = math.atan2(r.force[1], -r.force[0])
    assert att == pytest.approx(math.atan(math.pi * math.sqrt(1 - eps ** 2) / (4 * eps)), rel=0.02)
    assert r.p_max == pytest.approx(ocvirk_peak_pressure(eps, L), rel=0.02)


@pytest.mark.parametrize("eps", EPS)
def test_short_bearing_full_sommerfeld(short_films, eps):
    """Full film ('none'): zero radial force, twice Ocvirk's pi-film tangential force (2 %).

    F_r vanishes exactly in the discrete problem too (h even, the Couette source odd about
    alpha = 0 on the symmetric cell-centred grid), so only the solver tolerance (1e-9
    relative update) remains: |F_r| < 1e-6 |F_t|. Attitude angle 90 deg. The tangential
    tolerance is that of the half-Sommerfeld case.
    """
    L = 2 * R * SHORT_LD
    r = solve(short_films["none"], ex=eps * C, omega_journal=OMEGA)
    ft = 2 * ocvirk_pi_film(eps, L)[1]
    assert abs(r.force[0]) < 1e-6 * abs(r.force[1])
    assert r.force[1] == pytest.approx(ft, rel=0.02)
    assert math.degrees(math.atan2(r.force[1], -r.force[0])) == pytest.approx(90.0, abs=1e-3)


@pytest.mark.parametrize("eps", EPS)
def test_short_bearing_reynolds_condition(short_films, eps):
    """Swift-Stieber ('reynolds') in the short limit equals the pi-film closed form (2 %).

    For L/D -> 0 the complementarity problem decouples into independent axial lines
    (h^3/(12 eta) p_zz = S, p >= p_cav): lines with S < 0 carry the positive Ocvirk
    parabola, lines with S > 0 have p = p_cav. So the Reynolds and Guembel conditions
    coincide at leading order in L/D; same tolerance argument as the half-Sommerfeld test.
    """
    L = 2 * R * SHORT_LD
    r = solve(short_films["reynolds"], ex=eps * C, omega_journal=OMEGA)
    fr, ft = ocvirk_pi_film(eps, L)
    assert r.force[0] == pytest.approx(fr, rel=0.02)
    assert r.force[1] == pytest.approx(ft, rel=0.02)


@pytest.mark.parametrize("cav", ("half-sommerfeld", "none"))
def test_short_bearing_length_extrapolation(cav):
    """Richardson extrapolation in L/D removes the O((L/D)^2) finite-length term: 0.5 %.

    The short-bearing closed form is the leading term of an expansion
    F/F_Ocvirk = 1 + a(eps) (L/D)^2 + O((L/D)^4). Solving at L/D = 0.05 and 0.025 on the
    same grid (whose relative discretisation error d is then the same, the solution shape
    only scaling with L) and extrapolating (4 F(L/2)/F_O(L/2) - F(L)/F_O(L))/3 leaves
    d + O((L/D)^4) ~ 0.2 %. Tolerance 0.5 %: four times tighter than the raw 2 % test, and
    a solver whose short-bearing limit were off would fail it.
    """
    fa = make_film(0.05, *SHORT_GRID, cav)
    fb = make_film(0.025, *SHORT_GRID, cav)
    for eps in (0.5, 0.9):
        ra = solve(fa, ex=eps * C, omega_journal=OMEGA).force
        rb = solve(fb, ex=eps * C, omega_journal=OMEGA).force
        fra, fta = ocvirk_pi_film(eps, 2 * R * 0.05)
        frb, ftb = ocvirk_pi_film(eps, 2 * R * 0.025)
        if cav == "none":
            fta, ftb = 2 * fta, 2 * ftb
        else:
            assert (4 * rb[0] / frb - ra[0] / fra) / 3 == pytest.approx(1.0, abs=0.005)
        assert (4 * rb[1] / ftb - ra[1] / fta) / 3 == pytest.approx(1.0, abs=0.005)


# ====================================================================== 2. long bearing
LONG_LD = (20.0, 40.0)
LONG_DZ = 2.5 * R      # same axial cell size for both lengths
LONG_NC = 256


@pytest.fixture(scope="module")
def long_results():
    """Solves of L/D = 20 and 40 for both models and all eps (same axial cell size)."""
    out = {}
    for cav in ("none", "half-sommerfeld"):
        films = [make_film(ld, LONG_NC, int(round(2 * R * ld / LONG_DZ)), cav) for ld in LONG_LD]
        for eps in EPS:
            out[cav, eps] = [(f, solve(f, ex=eps * C, omega_journal=OMEGA)) for f in films]
    return out


@pytest.mark.parametrize("cav", ("none", "half-sommerfeld"))
@pytest.mark.parametrize("eps", EPS)
def test_long_bearing_load_per_length(long_results, cav, eps):
    """Infinitely long bearing: Sommerfeld (full film) and Guembel (half) within 0.5 %.

    A finite bearing of L/D = 20 carries 2.5-5 % less than L times the infinitely long one:
    the pressure falls to ambient in edge layers of width ~R (first-harmonic decay
    exp(-|z - z_edge|/R)), so F(L) = w_inf L - 2 delta with an edge deficit delta that does
    not depend on L once L >> R (corrections ~exp(-L/(2R)) = exp(-20)). Differencing two
    lengths on the *same* axial cell size, w = (F(L2) - F(L1)) / (L2 - L1), cancels the edge
    deficit of the discrete solution exactly as well (dz = 2.5 R does not resolve the edge
    layer, and need not) and isolates the load per unit length of the infinitely long
    bearing. What remains is the circumferential discretisation error
    O(dtheta^2), < 0.1 % on 256 cells even at eps = 0.9; tolerance 0.5 %, tighter than the
    2 % requested (the edge-corrected comparison has no modelling error left).
    """
    (fa, ra), (fb, rb) = long_results[cav, eps]
    w = (rb.force - ra.force) / (fb.geometry.length - fa.geometry.length)
    fr, ft = (sommerfeld_full if cav == "none" else guembel_half)(eps)
    assert w[1] == pytest.approx(ft, rel=0.005)
    if cav == "none":
        assert abs(w[0]) < 1e-6 * ft
    else:
        assert w[0] == pytest.approx(fr, rel=0.005)
    # and the finite bearings themselves carry less than the infinite one (edge leakage)
    for f, r in ((fa, ra), (fb, rb)):
        assert 0 < r.force[1] < ft * f.geometry.length


@pytest.mark.parametrize("eps", EPS)
def test_long_bearing_centre_plane_pressure(long_results, eps):
    """Mid-plane pressure of L/D = 40 vs Sommerfeld's p(theta); peak pressure (0.5 %).

    At the cells next to z = 0 (39 R from the edges) the edge layer has decayed to
    exp(-39) and the field is the 1D long-bearing solution up to the O(dtheta^2)
    discretisation error: max |p - p_S| < 0.5 % of the peak, p_max within 0.5 % of the
    closed-form peak at cos(phi*) = -3 eps/(2 + eps^2) (phi from the maximum gap,
    i.e. cos(alpha*) = 3 eps/(2 + eps^2), on the pressurised side alpha* < 0).
    """
    f, r = long_results["none", eps][1]
    j = f.n_axial // 2
    pc = r.pressure[:, j] - P_AMB
    ps = sommerfeld_pressure(f.theta, eps)
    peak = float(sommerfeld_pressure(-math.acos(3 * eps / (2 + eps ** 2)), eps))
    assert np.abs(pc - ps).max() < 0.005 * peak
    assert r.p_max == pytest.approx(peak, rel=0.005)
    # half-Sommerfeld solves the same full film; its loads only clip the field
    fh, rh = long_results["half-sommerfeld", eps][1]
    assert rh.p_max == pytest.approx(peak, rel=0.005)


@pytest.mark.parametrize("eps", EPS)
def test_long_bearing_friction_torque(long_results, eps):
    """Sommerfeld friction of the eccentric long journal (journal and bore), 1 %.

    Same length differencing as the load test (the edge layers carry a length-independent
    share of the torque). Tolerance 1 %: discretisation of the shear (1/h at cell centres,
    central dp/dx) is second order; the Poiseuille share is ~eps^2 of the total.
    """
    (fa, ra), (fb, rb) = long_results["none", eps]
    dl = fb.geometry.length - fa.geometry.length
    tj = (rb.torque_journal - ra.torque_journal) / dl
    tb = (rb.torque_bore - ra.torque_bore) / dl
    ej, eb = sommerfeld_torques(eps)
    assert tj == pytest.approx(ej, rel=0.01)
    assert tb == pytest.approx(eb, rel=0.01)


@pytest.mark.parametrize("l_over_d, grid", [(0.25, (64, 32)), (1.0, (64, 32)),
                                            (4.0, (64, 64)), (20.0, (64, 64))])
def test_finite_length_small_eccentricity(l_over_d, grid):
    """Exact finite-length first-harmonic solution (any L/D), rotation and squeeze, 1 %.

    See finite_first_harmonic_load: it bridges the short (Ocvirk) and the long (Sommerfeld)
    limits, including the edge deficit 2R tanh(L/(2R)) that the long-bearing test cancels.
    Rotation at eps = 0.01 (linearisation error O(eps^2) = 1e-4); centred squeeze with
    vy (exact: h = c). Tolerance 1 %: second-order discretisation with the edge layer
    (width R) resolved by dz <= 0.63 R; the 2 % of the long test at L/D = 20 without the
    tanh term would fail.
    """
    f = make_film(l_over_d, *grid, "none")
    L = f.geometry.length
    eps = 0.01
    r = solve(f, ex=eps * C, omega_journal=OMEGA)
    ft = finite_first_harmonic_load(L, OMEGA * eps * C / 2)
    assert r.force[1] == pytest.approx(ft, rel=0.01)
    assert abs(r.force[0]) < 1e-6 * ft
    vy = 1e-4
    r = solve(f, vy=vy)
    fy = finite_first_harmonic_load(L, -vy)
    assert r.force[1] == pytest.approx(fy, rel=0.01)
    assert abs(r.force[0]) < 1e-6 * abs(fy)


# ====================================================================== 3. squeeze film
@pytest.mark.parametrize("cav", ("half-sommerfeld", "none"))
@pytest.mark.parametrize("eps", EPS)
def test_short_squeeze_film_damper(short_films, cav, eps):
    """Circular centred whirl, no rotation: short SFD pi film / 2pi film within 2 %.

    Journal at (eps c, 0), velocity (0, eps c Omega). See squeeze_short for the derivation;
    the squeeze source -eps c Omega sin(theta) has the same shape as the rotation source
    (omega/2) eps c sin(alpha) of Ocvirk's bearing, so the L/D and grid error budgets of
    the short-bearing test apply (same L/D = 0.025 and grid). The tangential force opposes
    the whirl (F_y < 0 for vy > 0).
    """
    whirl = 50.0
    L = 2 * R * SHORT_LD
    r = solve(short_films[cav], ex=eps * C, vy=eps * C * whirl)
    fr, ft = squeeze_short(eps, L, whirl)
    assert r.force[1] < 0
    if cav == "none":
        assert abs(r.force[0]) < 1e-6 * abs(r.force[1])
        assert r.force[1] == pytest.approx(2 * ft, rel=0.02)
    else:
        assert r.force[0] == pytest.approx(fr, rel=0.02)
        assert r.force[1] == pytest.approx(ft, rel=0.02)


@pytest.mark.parametrize("cav", ("half-sommerfeld", "none"))
def test_surface_speeds_and_half_frequency_whirl(short_films, cav):
    """Which velocities generate pressure: the Reynolds source is S = (U/2) dh/dx + dh/dt
    with U = R (omega_journal + omega_bore).

    (a) Bore turning at omega, journal at rest: U is the same as for the journal turning,
        so the load is Ocvirk's (2 %, as in the short-bearing test) and equal to the
        journal-turning load up to solver tolerance (1e-6).
    (b) Counter-rotation omega_bore = -omega_journal: U = 0, no wedge action, no load.
    (c) Half-frequency whirl: journal turning at omega while its centre whirls at
        Omega = omega/2 (vy = eps c omega/2): S = (omega/2) eps c sin(theta)
        - eps c Omega sin(theta) = 0, the classical reason for oil whirl at half speed. In
        the discrete problem the Couette face-flux difference carries sin(dtheta/2)/(dtheta/2)
        against the exact cell-centre squeeze rate, a mismatch dtheta^2/24 ~ 6e-6 on
        512 cells: |F| < 1e-4 of the rotation-only load.
    """
    eps = 0.5
    L = 2 * R * SHORT_LD
    f = short_films[cav]
    m = 2.0 if cav == "none" else 1.0
    fr, ft = ocvirk_pi_film(eps, L)
    rj = solve(f, ex=eps * C, omega_journal=OMEGA)
    rb = solve(f, ex=eps * C, omega_bore=OMEGA)
    assert rb.force[1] == pytest.approx(m * ft, rel=0.02)
    if cav != "none":
        assert rb.force[0] == pytest.approx(fr, rel=0.02)
    assert np.linalg.norm(rb.force - rj.force) < 1e-6 * np.linalg.norm(rj.force)
    r0 = solve(f, ex=eps * C, omega_journal=OMEGA, omega_bore=-OMEGA)
    assert np.linalg.norm(r0.force) < 1e-6 * np.linalg.norm(rj.force)
    rw = solve(f, ex=eps * C, vy=eps * C * OMEGA / 2, omega_journal=OMEGA)
    assert np.linalg.norm(rw.force) < 1e-4 * np.linalg.norm(rj.force)


# ====================================================================== 4. grid order
@pytest.mark.parametrize("cav", ("none", "half-sommerfeld"))
def test_grid_convergence_order(cav):
    """Observed order of the load, L/D = 1, eps = 0.6, grids 32x8 ... 256x64: 1.7..2.3.

    The scheme is second order (face gaps evaluated exactly, central Poiseuille fluxes,
    Couette flux of a full film exact in F, midpoint load sums, half-cell edge conductance).
    Richardson: p = log2(|F_h - F_h/2| / |F_h/2 - F_h/4|) from both grid triples, with
    F the load vector (for 'none' F_x = 0 by symmetry, so this is the tangential load).
    The half-Sommerfeld clipping leaves a kink at the rupture line that the midpoint sum
    still integrates to second order.
    """
    grids = [(32, 8), (64, 16), (128, 32), (256, 64)]
    F = []
    for n1, n2 in grids:
        f = make_film(1.0, n1, n2, cav)
        F.append(solve(f, ex=0.6 * C, omega_journal=OMEGA).force)
    F = np.array(F)
    for k in range(len(F) - 2):
        d1 = np.linalg.norm(F[k] - F[k + 1])
        d2 = np.linalg.norm(F[k + 1] - F[k + 2])
        order = math.log2(d1 / d2)
        assert 1.7 < order < 2.3, (k, order)


# ====================================================================== 5. invariance
INV_GRID = (128, 16)
INV_LD = 0.5


@pytest.mark.parametrize("cav", ("none", "half-sommerfeld"))
@pytest.mark.parametrize("k", (5, 37, 90))
def test_rotation_invariance_grid_angles(cav, k):
    """Rotating e (and a tilt) by k cells rotates force and moment by the same angle.

    The grid maps onto itself under a rotation by 2 pi k / n_circ, so the discrete problem
    is exactly the rotated one; only the solver tolerance (1e-9 relative update; the sweep
    order differs) separates the two: 1e-6 relative.
    The tilt vector (phi_x, phi_y) and the moment (M_x, M_y) are axial vectors that rotate
    with the same matrix as (e_x, e_y) and (F_x, F_y).
    """
    f = make_film(INV_LD, *INV_GRID, cav)
    a = 2 * math.pi * k / INV_GRID[0]
    e0 = np.array([0.7 * C, 0.0])
    t0 = np.array([0.1 * C / f.geometry.length, 0.2 * C / f.geometry.length])
    r0 = solve(f, ex=e0[0], ey=e0[1], phi_x=t0[0], phi_y=t0[1], omega_journal=OMEGA)
    e1, t1 = rot(a) @ e0, rot(a) @ t0
    r1 = solve(f, ex=e1[0], ey=e1[1], phi_x=t1[0], phi_y=t1[1], omega_journal=OMEGA)
    nf = np.linalg.norm(r0.force)
    nm = np.linalg.norm(r0.moment)
    assert np.linalg.norm(r1.force - rot(a) @ r0.force) < 1e-6 * nf
    assert np.linalg.norm(r1.moment - rot(a) @ r0.moment) < 1e-6 * nm
    assert r1.torque_journal == pytest.approx(r0.torque_journal, rel=1e-6)


@pytest.mark.parametrize("cav, tol", [("none", 1e-6), ("half-sommerfeld", 5e-3)])
@pytest.mark.parametrize("a", (0.3, 1.0, math.pi / INV_GRID[0], 2.0))
def test_rotation_invariance_off_grid_angles(cav, tol, a):
    """Rotation by angles that are not cell multiples (incl. a half cell).

    half-Sommerfeld: the clipped field has a kink whose position relative to the cell
    centres changes with the angle, an O(dtheta^2) discretisation effect. On 128 cells at
    L/D = 0.5, eps = 0.7 the Richardson estimate of the circumferential load error,
    |F_128 - F_256| * 4/3, is ~0.1 % (0.08 %); two orientations may differ by up to twice
    that. Tolerance 0.5 %, a few times that bound because the kink error is not a smooth
    function of the angle (largest at a half-cell shift, pi/128, included).
    'none': the discrete full-film coefficients are trigonometric polynomials of degree <= 3
    in theta - psi, so a sub-cell rotation alters the solution only through aliasing of its
    harmonics beyond n_circ/2, which decay like (eps/(1 + sqrt(1 - eps^2)))^(n/2) ~ 1e-12:
    the same 1e-6 as on grid angles.
    """
    f = make_film(INV_LD, *INV_GRID, cav)
    r0 = solve(f, ex=0.7 * C, omega_journal=OMEGA)
    r1 = solve(f, ex=0.7 * C * math.cos(a), ey=0.7 * C * math.sin(a), omega_journal=OMEGA)
    assert np.linalg.norm(r1.force - rot(a) @ r0.force) < tol * np.linalg.norm(r0.force)


def test_tilt_rate_squeeze_moment_short():
    """Pure tilt rate of a centred journal, L/D = 0.05: moment opposes the rate (2 %).

    wx > 0 moves the journal at z > 0 towards -y, wy > 0 towards +x (dh/dt of
    journal_gap); the squeeze moment resists: M_x wx < 0, M_y wy < 0, no cross moment and
    no net force. Magnitude vs tilt_moment_short, -pi eta R L^5 w/(60 c^3). Tolerance 2 %:
    the short-bearing error (L/D)^2 / 10.5 ~ 0.02 % (next term of tilt_moment_exact's expansion) plus the
    second-order axial discretisation error (z^2-weighted moment, 64 cells: ~0.3 %).
    """
    f = make_film(0.05, 64, 64, "none")
    L = f.geometry.length
    w = 10.0
    r = solve(f, wx=w)
    assert r.moment[0] * w < 0
    assert r.moment[0] == pytest.approx(tilt_moment_short(L, w), rel=0.02)
    assert abs(r.moment[1]) < 1e-6 * abs(r.moment[0])
    assert np.linalg.norm(r.force) < 1e-6 * abs(r.moment[0]) / L
    r = solve(f, wy=w)
    assert r.moment[1] * w < 0
    assert r.moment[1] == pytest.approx(tilt_moment_short(L, w), rel=0.02)
    assert abs(r.moment[0]) < 1e-6 * abs(r.moment[1])
    # half-Sommerfeld keeps only the positive half of the antisymmetric field: half the moment
    fh = make_film(0.05, 64, 64, "half-sommerfeld")
    rh = solve(fh, wx=w)
    assert rh.moment[0] == pytest.approx(0.5 * tilt_moment_short(L, w), rel=0.02)


@pytest.mark.parametrize("l_over_d", (1.0, 4.0))
def test_tilt_rate_squeeze_moment_finite(l_over_d):
    """Tilt-rate squeeze moment vs the exact finite-length solution (tilt_moment_exact), 1 %.

    h = c exactly (centred, untilted), so the solution is exact for any L/D; 64 x 64 cells
    give a ~0.3 % second-order error. (At L/D = 4 the short-bearing form is off by ~60 %.)
    """
    f = make_film(l_over_d, 64, 64, "none")
    w = 10.0
    r = solve(f, wx=w)
    assert r.moment[0] == pytest.approx(tilt_moment_exact(f.geometry.length, w), rel=0.01)


def test_static_tilt_of_rotating_journal():
    """Rotating centred journal with a small static tilt phi_y ('none'), L/D = 0.5.

    (a) Linearity: M(phi)/M(phi/2) = 2 within 1 %. The film with tilt is odd in phi
    (M(-phi) = -M(phi) by the symmetry z -> -z), so the departure is O(phi^2): the edge
    misalignment phi L/(2c) = 0.05 makes it ~0.1-0.2 %.
    (b) The moment is the cross-coupled one: a tilt about y gives M_x (tilt_moment_exact
    with rate omega phi_y / 2, see its docstring), sign negative for omega, phi_y > 0, and
    M_y = 0 at first order (int sin cos = 0). Magnitude within 2 % (linearisation ~0.2 %,
    discretisation on 64 x 64 cells ~0.3 %).
    (c) A tilt phi_x about x: ey(z) = -z phi_x gives dh/dtheta = z phi_x cos(theta), the
    same field turned by 90 deg, so M_y = -tilt_moment_exact(L, omega phi_x / 2) > 0, M_x = 0.
    """
    f = make_film(0.5, 64, 64, "none")
    L = f.geometry.length
    phi = 0.05 * C / (L / 2)
    m1 = solve(f, phi_y=phi, omega_journal=OMEGA).moment
    m2 = solve(f, phi_y=phi / 2, omega_journal=OMEGA).moment
    assert m1[0] / m2[0] == pytest.approx(2.0, rel=0.01)
    assert m1[0] == pytest.approx(tilt_moment_exact(L, OMEGA * phi / 2), rel=0.02)
    assert abs(m1[1]) < 1e-3 * abs(m1[0])
    m3 = solve(f, phi_x=phi, omega_journal=OMEGA).moment
    assert m3[1] == pytest.approx(-tilt_moment_exact(L, OMEGA * phi / 2), rel=0.02)
    assert abs(m3[0]) < 1e-3 * abs(m3[1])


# ====================================================================== 6. friction torque
@pytest.mark.parametrize("cav", eh.CAVITATION_MODELS)
def test_petroff_torque(cav):
    """Centred journal: Petroff torque on journal and (opposite) on bore, within 1 %.

    h = c uniform, no pressure generated (the Couette flux is divergence-free), so tau is
    the pure Couette shear; the discrete sum is exact and 1 % is a generous bound. Journal
    turning: T_j = -2 pi eta omega R^3 L/c, T_b = -T_j. Bore turning: signs swap.
    """
    f = make_film(0.1, 64, 16, cav)
    L = f.geometry.length
    T = petroff_torque(L, OMEGA)
    r = solve(f, omega_journal=OMEGA)
    assert r.torque_journal == pytest.approx(T, rel=0.01)
    assert r.torque_bore == pytest.approx(-T, rel=0.01)
    r = solve(f, omega_bore=OMEGA)
    assert r.torque_journal == pytest.approx(-T, rel=0.01)
    assert r.torque_bore == pytest.approx(T, rel=0.01)
