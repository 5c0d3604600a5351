"""JFO (Elrod-Adams) cavitation against a closed-form 1-D pocket slider.

Derivation (infinitely wide slider, no side flow, lower surface moving at U, upper surface at
rest, flux per unit width q = U h theta / 2 - h^3/(12 eta) dp/dx, both ends at p_a > p_cav):

    land 1  0 < x < x1      gap h0        full film, p falls linearly from p_a to p_cav at x1
    pocket  x1 < x < x_r    gap H = h0+d  cavitated: p = p_cav, theta = 2 q / (U H)
    pocket  x_r < x < x2    gap H         full film, p rises linearly from p_cav to p2
    land 2  x2 < x < L      gap h0        full film, p falls linearly from p2 to p_a

Land 1 gives q = U h0/2 + h0^3 (p_a - p_cav) / (12 eta x1). Land 2 carries the same q:
q = U h0/2 - h0^3 (p_a - p2) / (12 eta (L - x2))  =>  p2 = p_a + (p_a - p_cav)(L - x2)/x1.
The full-film part of the pocket carries q as well:
q = U H/2 - H^3 (p2 - p_cav) / (12 eta (x2 - x_r))  =>  x_r = x2 - H^3 (p2 - p_cav) / (12 eta (U H/2 - q)).
Rupture at the diverging step x1, reformation at x_r inside the pocket, peak pressure p2 at x2.

The case runs through the shared finite-volume core (kernels.reynolds / complementarity) with
the slider along the core's open index j: that is the direction the thrust film uses for
radius, so it also checks the upwinded convective flux of that direction.
"""
import numpy as np
import pytest

from exudyn_hydro.kernels.complementarity import solve_complementarity
from exudyn_hydro.kernels import multigrid as MG

U, ETA, RHO = 1.0, 0.01, 850.0
H0, D, L, X1, X2 = 10e-6, 10e-6, 10e-3, 2e-3, 8e-3
PA, PC = 2e5, 1e5


def closed_form():
    H = H0 + D
    q = U * H0 / 2 + H0 ** 3 * (PA - PC) / (12 * ETA * X1)
    p2 = PA + (PA - PC) * (L - X2) / X1
    xr = X2 - H ** 3 * (p2 - PC) / (12 * ETA * (U * H / 2 - q))
    return p2, xr, 2 * q / (U * H)


def mg_workspace(n1, n2):
    plan = MG.plan_levels(n1, n2)
    return (plan["m1"], plan["m2"], plan["off"], plan["first"], plan["ratio"],
            MG.allocate(plan), np.zeros((8, n1)), np.zeros((8, n2)), np.zeros((n1, n2)))


def solve_pocket(n2):
    n1 = 4  # the periodic index carries nothing here: no flow, all columns equal
    dx = L / n2
    xf = np.arange(n2 + 1) * dx
    xc = (np.arange(n2) + 0.5) * dx
    in_pocket = lambda x: (x > X1) & (x < X2)
    hm = H0 + D * in_pocket(xf - 1e-12)   # gap just before each face
    hp = H0 + D * in_pocket(xf + 1e-12)   # and just after
    # half-cells in series (exact for a step at a face): harmonic mean of h^3; the Couette
    # gap that makes a full-film step flux exact
    h3 = 2.0 / (hm ** -3 + hp ** -3)
    heff = (hm ** -2 + hp ** -2) / (hm ** -3 + hp ** -3)
    g1 = np.zeros((n1, n2))
    c1 = np.zeros((n1, n2))
    g2 = np.tile(RHO * h3 / (12 * ETA) / dx, (n1, 1))
    g2[:, 0] *= 2.0
    g2[:, -1] *= 2.0
    c2 = np.tile(RHO * U / 2 * heff, (n1, 1))
    a = np.full((n1, n2), RHO * dx)
    h = np.tile(H0 + D * in_pocket(xc), (n1, 1))
    hdot = np.zeros((n1, n2))
    p = np.full((n1, n2), PC)
    F = np.ones((n1, n2))
    dF = np.zeros((n1, n2))
    F_old = np.ones((n1, n2))
    fixed = np.full((n1, n2), -1, np.int64)
    mask = np.zeros((n1, n2), np.int64)
    pb = np.full(n1, PA)
    T = np.full((n1, n2), 300.0)
    stats = np.zeros(4)
    solve_complementarity(p, F, dF, g1, c1, g2, c2, pb, pb, 1.0, 1.0, a, h, hdot, F_old, 0.0,
                          fixed, mask, PC, True, 1.6, 1.5, 1e-10, 200000, T,
                          np.zeros((8, n1)), np.zeros((8, n2)), stats,
                          np.zeros((4, n1, n2)), np.zeros((n2, 2)), np.zeros((3, n1, n2)),
                          *mg_workspace(n1, n2))
    assert stats[3] == 1.0, stats
    cav = np.where(F[0] < 1 - 1e-9)[0]
    return dict(p_max=p[0].max(), rupture=xc[cav[0]] - dx / 2, reform=xc[cav[-1]] + dx / 2,
                theta=F[0, cav].min(), p=p[0], F=F[0], x=xc, dx=dx,
                complementarity=np.max(np.abs((p[0] - PC) * (1 - F[0]))))


@pytest.fixture(scope="module")
def pockets():
    return {n: solve_pocket(n) for n in (100, 200, 400)}


def test_peak_pressure_and_fraction(pockets):
    p2, xr, theta = closed_form()
    r = pockets[400]
    # p2 depends on x1 only through the land-1 flux; 0.1 % is 40x below the first-order
    # cell-size effect on the positions, so a wrong flux treatment would show
    assert r["p_max"] - PC == pytest.approx(p2 - PC, rel=1e-3)
    assert r["theta"] == pytest.approx(theta, rel=2e-3)
    assert r["complementarity"] == 0.0


def test_rupture_and_reformation_positions(pockets):
    p2, xr, theta = closed_form()
    for n, r in pockets.items():
        # the cell-wise active set resolves a boundary to within a cell or two
        assert abs(r["rupture"] - X1) <= 1.01 * r["dx"], n
        assert abs(r["reform"] - xr) <= 2.0 * r["dx"], n
    # and the error shrinks with the grid (first order: the boundary is located by cells)
    e = [abs(pockets[n]["reform"] - xr) + abs(pockets[n]["rupture"] - X1) for n in (100, 200, 400)]
    assert e[2] < e[1] < e[0]


def test_pressure_profile_linear_segments(pockets):
    """Away from the boundaries the pressure is the piecewise-linear closed form."""
    p2, xr, theta = closed_form()
    r = pockets[400]
    x, p = r["x"], r["p"]
    exact = np.where(x < X1, PA + (PC - PA) * x / X1,
             np.where(x < xr, PC,
             np.where(x < X2, PC + (p2 - PC) * (x - xr) / (X2 - xr),
                      p2 + (PA - p2) * (x - X2) / (L - X2))))
    away = (np.abs(x - X1) > 3 * r["dx"]) & (np.abs(x - xr) > 3 * r["dx"])
    # 3 cells of a 2e5 Pa ramp over ~3 mm is ~1.5 % of the span at the boundary: 1 % away from it
    assert np.max(np.abs(p[away] - exact[away])) < 0.01 * (p2 - PC)
