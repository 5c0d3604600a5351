"""Operating point analysis (exudyn_hydro.films.analysis) against closed forms.

Every expected value comes from a formula written out below, never from the code under
test. Conventions: journal centre (ex, ey) relative to the bore, theta from x towards y,
journal speed omega > 0 counter-clockwise, forces on the journal, load along -y.

Short (Ocvirk) bearing, pi film
-------------------------------
For L/D -> 0 the Reynolds equation loses its circumferential Poiseuille term,

    d/dz (h^3 / (12 eta) dp/dz) = G(theta),   G = omega/2 dh/dtheta + dh/dt,

with p = 0 at z = +-L/2, so p = 6 eta G (z^2 - L^2/4) / h^3, positive where G < 0 (the
pi film; the negative half is dropped). With h = c (1 + eps cos t), t measured from the
thickest film, a line of centres turning at psi_dot and eps_dot = d eps / dt:

    G = -c eps (omega/2 - psi_dot) sin t + c eps_dot cos t.

Integrating p over z (int (z^2 - L^2/4) dz = -L^3/6) and over 0 < t < pi with Booker's
integrals int sin^2/(1+e cos)^3 = pi / (2 (1-e^2)^1.5), int sin cos/(1+e cos)^3 =
-2 e / (1-e^2)^2, int cos^2/(1+e cos)^3 = pi (1+2e^2) / (2 (1-e^2)^2.5) gives the force on
the journal along (r: the line of centres, t: 90 deg ahead of it in the sense of rotation)

    F_r = -(eta R L^3 / c^2) [(omega - 2 psi_dot) eps^2 / (1-eps^2)^2
                              + pi eps_dot (1 + 2 eps^2) / (2 (1-eps^2)^2.5)]
    F_t =  (eta R L^3 / c^2) [pi (omega - 2 psi_dot) eps / (4 (1-eps^2)^1.5)
                              + 2 eps eps_dot / (1-eps^2)^2]

(cf. Childs, "Turbomachinery Rotordynamics", Wiley 1993, ch. 3). Statically this is
Ocvirk's result (F. W. Ocvirk, NACA TN 2808, 1952):

    W = eta omega R L^3 / (4 c^2) * eps / (1-eps^2)^2 * sqrt(16 eps^2 + pi^2 (1-eps^2)),
    tan(phi) = pi sqrt(1-eps^2) / (4 eps).

Differentiating in Cartesian coordinates about the equilibrium (load W along -y) gives
the dimensionless coefficients k_ij = K_ij c / W, c_ij = C_ij c omega / W, with
h0 = 1 / (pi^2 (1-eps^2) + 16 eps^2)^1.5 and s = sqrt(1 - eps^2):

    k_xx = 4 h0 (2 pi^2 + (16 - pi^2) eps^2)
    k_xy = pi h0 (pi^2 - 2 pi^2 eps^2 - (16 - pi^2) eps^4) / (eps s)
    k_yx = -pi h0 (pi^2 + (32 + pi^2) eps^2 + (32 - 2 pi^2) eps^4) / (eps s)
    k_yy = 4 h0 (pi^2 + (32 + pi^2) eps^2 + (32 - 2 pi^2) eps^4) / s^2
    c_xx = 2 pi s (pi^2 + 2 (pi^2 - 8) eps^2) h0 / eps
    c_xy = c_yx = -8 h0 (pi^2 + 2 (pi^2 - 8) eps^2)
    c_yy = 2 pi h0 (pi^2 + 2 (24 - pi^2) eps^2 + pi^2 eps^4) / (eps s)

(the short-bearing coefficients as tabulated e.g. in Friswell, Penny, Garvey & Lees,
"Dynamics of Rotating Machines", CUP 2010, ch. 5; the signs here are for this x-y frame).
``test_reference_formulas`` checks them against central differences of F(ex, ey, vx, vy)
above and that force against direct quadrature of the pi-film pressure, so the references
are verified independently of the film solver.

Petroff: a concentric journal shears a full film, T = 2 pi eta omega R^3 L / c, so with
S = eta N L D / W (R/c)^2, N = omega / (2 pi): mu = T / (W R) = 2 pi^2 S c / R.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.films.analysis import operating_point, OperatingPoint

PI = math.pi
ETA = 0.01
RHO = 850.0
R = 0.02
C = 20e-6
OMEGA = 1000.0
LUB = eh.Lubricant.isoviscous(ETA, RHO)


# ---------------------------------------------------------------------- references
def ocvirk_load(eps, L):
    return (ETA * OMEGA * R * L ** 3 / (4 * C ** 2) * eps / (1 - eps ** 2) ** 2
            * math.sqrt(16 * eps ** 2 + PI ** 2 * (1 - eps ** 2)))


def ocvirk_attitude(eps):
    return math.atan2(PI * math.sqrt(1 - eps ** 2), 4 * eps)


def short_force(ex, ey, vx, vy, L):
    """Closed-form dynamic pi-film force (N) on the journal (module docstring)."""
    e = math.hypot(ex, ey)
    psi = math.atan2(ey, ex)
    eps = e / C
    er = np.array([math.cos(psi), math.sin(psi)])
    et = np.array([-math.sin(psi), math.cos(psi)])
    eps_dot = (vx * er[0] + vy * er[1]) / C
    psi_dot = (vx * et[0] + vy * et[1]) / e
    k = ETA * R * L ** 3 / C ** 2
    q = 1 - eps ** 2
    w = OMEGA - 2 * psi_dot
    Fr = -k * (w * eps ** 2 / q ** 2 + PI * eps_dot * (1 + 2 * eps ** 2) / (2 * q ** 2.5))
    Ft = k * (PI * w * eps / (4 * q ** 1.5) + 2 * eps * eps_dot / q ** 2)
    return Fr * er + Ft * et


def quadrature_force(ex, ey, vx, vy, L, n=200):
    """Pi-film force by Gauss quadrature of -int int p (cos, sin) R dtheta dz.

    int p dz = -eta L^3 G / h^3 with G = a sin(theta) - b cos(theta), a = omega ex/2 - vy,
    b = omega ey/2 + vx; G < 0 on the half circle beta + pi < theta < beta + 2 pi.
    """
    a = OMEGA * ex / 2 - vy
    b = OMEGA * ey / 2 + vx
    beta = math.atan2(b, a)
    x, wt = np.polynomial.legendre.leggauss(n)
    th = beta + PI + (x + 1) * PI / 2
    wt = wt * PI / 2
    G = math.hypot(a, b) * np.sin(th - beta)
    h = C - ex * np.cos(th) - ey * np.sin(th)
    f = ETA * R * L ** 3 * G / h ** 3
    return np.array([np.sum(wt * f * np.cos(th)), np.sum(wt * f * np.sin(th))])


def short_coefficients(eps):
    """Closed-form dimensionless short-bearing k_ij, c_ij (module docstring)."""
    h0 = 1 / (PI ** 2 * (1 - eps ** 2) + 16 * eps ** 2) ** 1.5
    s = math.sqrt(1 - eps ** 2)
    e2, e4 = eps ** 2, eps ** 4
    k = np.array([
        [4 * h0 * (2 * PI ** 2 + (16 - PI ** 2) * e2),
         PI * h0 * (PI ** 2 - 2 * PI ** 2 * e2 - (16 - PI ** 2) * e4) / (eps * s)],
        [-PI * h0 * (PI ** 2 + (32 + PI ** 2) * e2 + (32 - 2 * PI ** 2) * e4) / (eps * s),
         4 * h0 * (PI ** 2 + (32 + PI ** 2) * e2 + (32 - 2 * PI ** 2) * e4) / s ** 2]])
    cxy = -8 * h0 * (PI ** 2 + 2 * (PI ** 2 - 8) * e2)
    c = np.array([
        [2 * PI * s * (PI ** 2 + 2 * (PI ** 2 - 8) * e2) * h0 / eps, cxy],
        [cxy, 2 * PI * h0 * (PI ** 2 + 2 * (24 - PI ** 2) * e2 + PI ** 2 * e4) / (eps * s)]])
    return k, c


def fd_coefficients(force, eps, L):
    """k_ij, c_ij by central differences of a force function at the Ocvirk equilibrium."""
    psi = -PI / 2 + ocvirk_attitude(eps)
    ex, ey = eps * C * math.cos(psi), eps * C * math.sin(psi)
    W = np.hypot(*force(ex, ey, 0.0, 0.0, L))
    d = 1e-6 * C
    dv = d * OMEGA
    K = np.empty((2, 2))
    Cm = np.empty((2, 2))
    for j in range(2):
        u = np.eye(2)[j]
        K[:, j] = -(force(ex + d * u[0], ey + d * u[1], 0, 0, L)
                    - force(ex - d * u[0], ey - d * u[1], 0, 0, L)) / (2 * d)
        Cm[:, j] = -(force(ex, ey, dv * u[0], dv * u[1], L)
                     - force(ex, ey, -dv * u[0], -dv * u[1], L)) / (2 * dv)
    return K * C / W, Cm * C * OMEGA / W


def film(L, n_circ, n_axial, cavitation="half-sommerfeld", supply=()):
    g = eh.JournalGeometry(radius=R, length=L, clearance=C)
    return eh.JournalFilm(g, LUB, n_circ=n_circ, n_axial=n_axial, cavitation=cavitation,
                          supply=supply)


# ---------------------------------------------------------------------- the references
def test_reference_formulas():
    """Ocvirk's W, phi and the coefficient table against the pi-film force itself."""
    L = 0.1 * 2 * R
    for eps in (0.1, 0.3, 0.6, 0.8):
        psi = -PI / 2 + ocvirk_attitude(eps)
        ex, ey = eps * C * math.cos(psi), eps * C * math.sin(psi)
        Fq = quadrature_force(ex, ey, 0.0, 0.0, L)
        # the force at the Ocvirk attitude points straight up with magnitude W
        assert Fq[1] == pytest.approx(ocvirk_load(eps, L), rel=1e-10)
        assert abs(Fq[0]) < 1e-10 * Fq[1]
        np.testing.assert_allclose(short_force(ex, ey, 0, 0, L), Fq, rtol=0,
                                   atol=1e-10 * Fq[1])
        k, c = short_coefficients(eps)
        for force, tol in ((short_force, 1e-6), (quadrature_force, 1e-5)):
            kf, cf = fd_coefficients(force, eps, L)
            np.testing.assert_allclose(kf, k, rtol=tol, atol=tol * np.abs(k).max())
            np.testing.assert_allclose(cf, c, rtol=tol, atol=tol * np.abs(c).max())


# ---------------------------------------------------------------------- 1. short bearing
@pytest.mark.parametrize("eps", [0.3, 0.6, 0.8])
def test_short_bearing_equilibrium(eps):
    """Load from Ocvirk's formula at eps -> equilibrium eps and attitude within 2 %."""
    L = 0.1 * 2 * R
    f = film(L, 128, 12)
    op = operating_point(f, OMEGA, load=ocvirk_load(eps, L), coefficients=False)
    assert isinstance(op, OperatingPoint)
    assert op.eccentricity == pytest.approx(eps, rel=0.02)
    assert op.attitude_angle == pytest.approx(ocvirk_attitude(eps), rel=0.02)
    # journal below and ahead (in the sense of rotation) of the load line
    assert op.ey < 0 and op.ex > 0


# ---------------------------------------------------------------------- 2. K and C
@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_short_bearing_coefficients(eps):
    """The 8 dimensionless coefficients within 3 % of the closed-form short bearing."""
    L = 0.05 * 2 * R
    f = film(L, 128, 12)
    op = operating_point(f, OMEGA, eccentricity=eps)
    assert op.eccentricity == pytest.approx(eps, rel=1e-12)
    k, c = short_coefficients(eps)
    np.testing.assert_allclose(op.k_dimless, k, rtol=0.03)
    np.testing.assert_allclose(op.c_dimless, c, rtol=0.03)
    # dimensional and dimensionless forms agree with the stated definitions
    np.testing.assert_allclose(op.K * C / op.load, op.k_dimless, rtol=1e-12)
    np.testing.assert_allclose(op.C * C * OMEGA / op.load, op.c_dimless, rtol=1e-12)


# ---------------------------------------------------------------------- 3. Petroff
def test_petroff_light_load():
    """eps = 0.01: mu = 2 pi^2 S c / R and T = 2 pi eta omega R^3 L / c within 2 %."""
    L = 0.02
    f = film(L, 64, 16)
    op = operating_point(f, OMEGA, eccentricity=0.01, coefficients=False)
    S = ETA * (OMEGA / (2 * PI)) * L * 2 * R / op.load * (R / C) ** 2
    assert op.sommerfeld == pytest.approx(S, rel=1e-12)
    assert op.friction_coefficient == pytest.approx(abs(op.friction_torque) / (op.load * R),
                                                    rel=1e-12)
    assert op.friction_coefficient == pytest.approx(2 * PI ** 2 * S * C / R, rel=0.02)
    T_petroff = 2 * PI * ETA * OMEGA * R ** 3 * L / C
    assert op.friction_torque == pytest.approx(-T_petroff, rel=0.02)


# ---------------------------------------------------------------------- 4. consistency
def test_equilibrium_force_balance_and_modes():
    """Load along -y -> film force (0, +W); eps and load modes agree; -omega mirrors x."""
    L = 0.02
    f = film(L, 64, 16)
    W = 2000.0
    op = operating_point(f, OMEGA, load=W, load_angle=-PI / 2)
    np.testing.assert_allclose(op.force, [0.0, W], rtol=0, atol=1e-6 * W)
    assert op.load == W
    assert op.force_residual < 1e-6
    assert op.eccentricity == pytest.approx(math.hypot(op.ex, op.ey) / C, rel=1e-12)
    assert 0 < op.attitude_angle < PI / 2
    assert op.h_min == pytest.approx(C * (1 - op.eccentricity), rel=1e-3)
    # the eccentricity mode at the found eps carries the same load at the same place
    op2 = operating_point(f, OMEGA, eccentricity=op.eccentricity, coefficients=False)
    assert op2.load == pytest.approx(W, rel=1e-6)
    assert op2.attitude_angle == pytest.approx(op.attitude_angle, abs=1e-6)
    # reversed rotation: mirror image in x, same eps and attitude
    op3 = operating_point(f, -OMEGA, load=W, coefficients=False)
    assert op3.ex == pytest.approx(-op.ex, rel=1e-5)
    assert op3.ey == pytest.approx(op.ey, rel=1e-5)
    assert op3.attitude_angle == pytest.approx(op.attitude_angle, rel=1e-5)
    # a load in another direction: the whole picture turned with it
    op4 = operating_point(f, OMEGA, load=W, load_angle=0.4, coefficients=False)
    np.testing.assert_allclose(op4.force, -W * np.array([math.cos(0.4), math.sin(0.4)]),
                               rtol=0, atol=1e-6 * W)
    assert op4.eccentricity == pytest.approx(op.eccentricity, rel=2e-3)


def test_two_phase_groove_flow_balance():
    """Two-phase film fed by an axial groove: supply = side leakage + storage (1e-6).

    The film's mass balance is edge outflow + storage rate = supply inflow. At a steady
    operating point (dt = inf, journal at rest in the bore frame) the storage rate is 0.
    """
    L = 0.02
    groove = eh.AxialGroove(angle=PI / 2, width=0.3, pressure=2e5)
    f = film(L, 48, 12, cavitation="two-phase", supply=(groove,))
    op = operating_point(f, OMEGA, load=1500.0, coefficients=False)
    np.testing.assert_allclose(op.force, [0.0, 1500.0], rtol=0, atol=1e-6 * 1500.0)
    storage = op.result.storage_rate
    assert abs(storage) <= 1e-12 * op.supply_flow
    assert op.supply_flow > 0
    assert op.leakage_flow + storage == pytest.approx(op.supply_flow, rel=1e-6)
    assert op.leakage_flow == pytest.approx(float(np.sum(op.result.flow_edges)), rel=1e-12)
    assert op.leakage_flow_volume == pytest.approx(op.leakage_flow / RHO, rel=1e-12)
    assert op.supply_flow_volume == pytest.approx(op.supply_flow / RHO, rel=1e-12)


# ---------------------------------------------------------------------- 5. bad input
@pytest.mark.parametrize("kw, name", [
    (dict(speed=0.0, load=100.0), "speed"),
    (dict(speed=math.nan, load=100.0), "speed"),
    (dict(speed=math.inf, load=100.0), "speed"),
    (dict(speed="1000", load=100.0), "speed"),
    (dict(speed=OMEGA), "exactly one"),
    (dict(speed=OMEGA, load=100.0, eccentricity=0.5), "exactly one"),
    (dict(speed=OMEGA, eccentricity=-0.1), "eccentricity"),
    (dict(speed=OMEGA, eccentricity=0.995), "eccentricity"),
    (dict(speed=OMEGA, eccentricity=math.nan), "eccentricity"),
    (dict(speed=OMEGA, load=0.0), "load"),
    (dict(speed=OMEGA, load=-5.0), "load"),
    (dict(speed=OMEGA, load=math.inf), "load"),
    (dict(speed=OMEGA, load=math.nan), "load"),
    (dict(speed=OMEGA, load=100.0, load_angle=math.nan), "load_angle"),
])
def test_bad_input(kw, name):
    f = film(0.02, 16, 4)
    with pytest.raises(ValueError, match=name):
        operating_point(f, **kw)


def test_bad_film_and_overload():
    with pytest.raises(ValueError, match="film"):
        operating_point("not a film", OMEGA, load=100.0)
    f = film(0.02, 32, 8)
    with pytest.raises(ValueError, match="load"):
        operating_point(f, OMEGA, load=1e9, coefficients=False)


def test_jfo_without_supply_is_refused():
    """A mass-conserving JFO film takes oil in only through a supply feature or an edge
    above the cavitation pressure: without either, its steady state is the dry film
    (the iteration approached it without end before this check)."""
    with pytest.raises(ValueError, match="supply"):
        operating_point(film(0.02, 32, 8, cavitation="jfo"), OMEGA, eccentricity=0.5,
                        coefficients=False)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(20), pressure=2e5,
                            z_start=-0.005, z_end=0.005)
    op = operating_point(film(0.02, 32, 8, cavitation="jfo", supply=(groove,)), OMEGA,
                         eccentricity=0.5, coefficients=False)
    assert op.load > 0 and op.supply_flow > 0


# ---------------------------------------------------------------------- 4. stability
def _boundary(gamma2_of_eps, lo, hi):
    """Eccentricity where gamma^2 changes sign (linear interpolation between lo and hi)."""
    g_lo, g_hi = gamma2_of_eps(lo), gamma2_of_eps(hi)
    assert g_lo > 0 > g_hi
    return lo + (hi - lo) * g_lo / (g_lo - g_hi)


def test_short_bearing_stability_boundary():
    """Lund's criterion on the short pi-film bearing: a rigid rotor is stable for every
    mass above eps = 0.756 (closed-form coefficients); the film solver's coefficients at
    L/D = 0.1 put the boundary there too (within 0.01: finite L/D, grid)."""
    from exudyn_hydro.films.analysis import stability_from_coefficients, rigid_rotor_stability
    closed = _boundary(lambda e: stability_from_coefficients(
        *short_coefficients(e)).whirl_ratio_squared, 0.74, 0.78)
    assert closed == pytest.approx(0.756, abs=0.002)
    f = film(0.1 * 2 * R, 256, 16)
    solver = _boundary(lambda e: rigid_rotor_stability(
        operating_point(f, OMEGA, eccentricity=e)).whirl_ratio_squared, 0.74, 0.78)
    assert abs(solver - 0.756) < 0.01
    # below the boundary: critical mass and whirl ratio as from the closed form
    st = rigid_rotor_stability(operating_point(f, OMEGA, eccentricity=0.3))
    ref = stability_from_coefficients(*short_coefficients(0.3))
    assert st.critical_mass_parameter == pytest.approx(ref.critical_mass_parameter, rel=0.03)
    assert st.whirl_ratio == pytest.approx(ref.whirl_ratio, rel=0.01)
    assert math.isinf(rigid_rotor_stability(operating_point(f, OMEGA, eccentricity=0.85))
                      .critical_mass_parameter)
