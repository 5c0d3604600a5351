"""The journal-film solver against a published design table: Raimondi and Boyd (1958).

A. A. Raimondi, J. Boyd, "A solution for the finite journal bearing and its application to
analysis and design", ASLE Transactions 1 (1958), part III; the full (360 deg) bearing,
L/D = 1, as tabulated in Shigley's Mechanical Engineering Design (chapter "Lubrication and
journal bearings"). Their assumptions: isoviscous, Swift-Stieber (Reynolds) boundary
condition p >= 0, and the film starting at the position of maximum film thickness at
ambient pressure (the oil enters there). Here: the ``reynolds`` cavitation model with a
narrow axial groove at ambient pressure at the maximum gap (without it the attitude angle
is 4 deg larger at eps = 0.1: the film's start moves).

Dimensionless groups (named as in the table): Sommerfeld number S = (R/c)^2 mu N / P with
N in rev/s and P = W / (2 R L); friction variable (R/c) f with f = T_journal / (W R); side
flow variable Q_s / (R c N L) (m^3/s); attitude angle phi between the load line and the
line of centres.
"""
import math

import pytest

import exudyn_hydro as eh

#: eps: (S, phi in deg, (R/c) f, Q/(RcNL), Q_s/Q) from the table.
RAIMONDI_BOYD_LD1 = {
    0.1: (1.33, 79.5, 26.4, 3.37, 0.150),
    0.2: (0.631, 74.02, 12.8, 3.59, 0.280),
    0.4: (0.264, 63.10, 5.79, 3.99, 0.497),
    0.6: (0.121, 50.58, 3.22, 4.33, 0.680),
    0.8: (0.0446, 36.24, 1.70, 4.62, 0.842),
    0.9: (0.0188, 26.45, 1.05, 4.74, 0.919),
}
MU, RHO = 0.01, 850.0            # Pa s, kg/m^3
R, L, C = 0.02, 0.04, 20e-6      # m: L/D = 1
OMEGA = 200.0                    # rad/s


@pytest.fixture(scope="module")
def film():
    geo = eh.JournalGeometry(radius=R, length=L, clearance=C)
    n_circ = 128
    # a groove of ~1 cell at the maximum gap (the journal is displaced along +x)
    groove = eh.AxialGroove(angle=math.pi, width=1.01 * 2 * math.pi / n_circ, pressure=0.0)
    return eh.JournalFilm(geo, eh.Lubricant.isoviscous(MU, RHO), n_circ=n_circ, n_axial=32,
                          cavitation="reynolds", supply=[groove])


@pytest.mark.parametrize("eps", sorted(RAIMONDI_BOYD_LD1))
def test_raimondi_boyd_full_bearing_ld1(film, eps):
    S_t, phi_t, f_t, Q_t, qs_t = RAIMONDI_BOYD_LD1[eps]
    r = film.solve(ex=eps * C, ey=0.0, omega_journal=OMEGA)
    W = math.hypot(*r.force)
    N = OMEGA / (2 * math.pi)
    S = (R / C) ** 2 * MU * N / (W / (2 * R * L))
    # the film force on the journal is opposite to the load; the journal sits along +x
    phi = math.degrees(math.atan2(abs(r.force[1]), -r.force[0]))
    friction = abs(r.torque_journal) / (W * R) * (R / C)
    side_flow = sum(abs(q) for q in r.flow_edges) / RHO / (R * C * N * L)
    assert S == pytest.approx(S_t, rel=0.02)
    assert abs(phi - phi_t) < 1.0
    assert friction == pytest.approx(f_t, rel=0.01)
    assert side_flow == pytest.approx(qs_t * Q_t, rel=0.03)
