"""Two-phase solver at the cavitation fronts: kink-limited Newton update, the coarse
correction with following degassed cells, and warm-started iterations at run-up steps."""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.kernels.reynolds import _apply_update, KINK_EPS
from exudyn_hydro.kernels.two_phase import fraction_and_slope
from exudyn_hydro.kernels.multigrid import _held_face, FOLLOW_TWO_PHASE, FOLLOW_NONE

from orbits import whirl_orbit

R0, ALPHA, P0, T0 = 0.0, 0.085, 1e5, 353.15
P_SAT = (R0 + ALPHA) * P0 / ALPHA


def _film(n1=64, n2=16):
    lub = eh.Lubricant.isoviscous(0.015, 850.0, alpha_b=ALPHA, r0=R0, p0=P0, T0=T0)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    return eh.JournalFilm(geo, lub, n_circ=n1, n_axial=n2, cavitation="two-phase",
                          supply=(groove,))


def _one(p, F=None):
    p = np.array([[p]])
    T = np.full((1, 1), T0)
    f, s = fraction_and_slope(p[0, 0], T0, R0, ALPHA, P0, T0)
    F = np.array([[f if F is None else F]])
    return p, F, np.array([[s]]), T


def test_newton_step_from_filled_side_stops_at_saturation():
    """A step from F = 1 that would cross p_sat lands just below it, on the degassed branch."""
    p, F, dF, T = _one(1.2 * P_SAT)
    assert F[0, 0] == 1.0
    _apply_update(p, F, dF, 0, 0, -0.7 * P_SAT, True, T, R0, ALPHA, P0, T0)
    assert p[0, 0] == pytest.approx(P_SAT * (1.0 - KINK_EPS), rel=1e-15)
    assert F[0, 0] < 1.0 and dF[0, 0] > 0.0
    # from the degassed side (or staying filled) the step is taken as it is
    _apply_update(p, F, dF, 0, 0, -0.2 * P_SAT, True, T, R0, ALPHA, P0, T0)
    assert p[0, 0] == pytest.approx(P_SAT * (0.8 - KINK_EPS), rel=1e-12)
    p, F, dF, T = _one(1.2 * P_SAT)
    _apply_update(p, F, dF, 0, 0, -0.1 * P_SAT, True, T, R0, ALPHA, P0, T0)
    assert p[0, 0] == pytest.approx(1.1 * P_SAT, rel=1e-15) and F[0, 0] == 1.0


def test_degassed_neighbour_follows_at_reformation_only():
    """The face to a degassed upstream cell adds less than its conductance to the coarse
    diagonal (Couette flux into the filled cell follows); a supply cell or the
    full-film mode keep the Dirichlet g; no Couette inflow keeps about g."""
    n1, n2 = 3, 1
    g1 = np.full((n1, n2), 1e-12)
    g2 = np.full((n1, n2 + 1), 5e-12)
    c1 = np.full((n1, n2), 4e-11 / 8.5e-7)     # c dF ~ 4e-11 at saturation
    c2 = np.zeros((n1, n2 + 1))
    a = np.full((n1, n2), 1e-6)
    h = np.full((n1, n2), 1e-5)
    hdot = np.zeros((n1, n2))
    inv_dt = 3e3
    F = np.array([[1.0], [0.99], [1.0]])
    dF = np.array([[0.0], [8.5e-7], [0.0]])
    fixed = np.full((n1, n2), -1, dtype=np.int64)
    g = g1[2, 0]
    args = (fixed, F, dF, g1, c1, g2, c2, a, h, hdot, inv_dt)
    gk = _held_face(g, c1[2, 0], 1, 0, *args, FOLLOW_TWO_PHASE)
    assert 0.0 <= gk < 0.8 * g
    assert _held_face(g, 0.0, 1, 0, *args, FOLLOW_TWO_PHASE) > 0.9 * g
    assert _held_face(g, c1[2, 0], 1, 0, *args, FOLLOW_NONE) == g
    fixed[1, 0] = 0
    assert _held_face(g, c1[2, 0], 1, 0, *args, FOLLOW_TWO_PHASE) == g


def _orbit(f, step, n, tol):
    f.tolerance = tol
    its, outs = whirl_orbit(f, step, n)
    assert np.all(outs[:, 13] == 1.0)
    return its, outs[:, :2]


def test_warm_two_phase_iterations_at_run_up_steps():
    """Orbit step 0.126 rad (a run-up time step), tol 1e-7, 64x16: 17.7 iterations per
    solve before the front treatment, ~8.7 with it; the orbit's loads agree with a
    tight-tolerance run."""
    its, forces = _orbit(_film(), 0.126, 60, 1e-7)
    assert its[20:].mean() < 11.0
    _, ref = _orbit(_film(), 0.126, 60, 1e-11)
    scale = np.abs(ref).max()
    assert np.abs(forces - ref).max() < 1e-5 * scale


def test_restart_from_the_accepted_field_near_contact():
    """A trial state of the fine-grid V2 turbocharger run-up in whip (inner film of the
    turbine-side ring, eps 0.95 and tilted, h_min 0.46 um; state saved at the failure,
    tests/data/v2_whip_inner_film.npz): from the linearly extrapolated start the two-phase
    iteration stalls whatever the relaxation (the run-up stopped there: 468 iterations,
    update 0.29), from the accepted field it converges in 9. The retries must take that
    start; the result is the one the accepted field's start gives."""
    import os
    from models import turbocharger as tc
    from exudyn_hydro.elements._coupling import set_supply_pressure
    d = dict(np.load(os.path.join(os.path.dirname(__file__), "data",
                                  "v2_whip_inner_film.npz")))
    kin, dt, tol = d.pop("kin"), float(d.pop("dt")), float(d.pop("tolerance"))
    state = {k: (v.item() if v.ndim == 0 else v) for k, v in d.items()}

    def film(extrapolate):
        f = tc.ring_films("two-phase", coarse=False)[0]
        set_supply_pressure(f, tc.SUPPLY_PRESSURE)
        f.set_state(state)
        f.tolerance = tol
        f.extrapolate = extrapolate
        f.on_fail = "flag"
        return f
    f = film(True)
    out = f.solve_kin(kin, dt)
    ref = film(0).solve_kin(kin, dt)
    assert ref[13] == 1.0 and ref[10] < 20
    assert out[13] == 1.0, (out[10], out[11])
    assert np.abs(out[:2] - ref[:2]).max() < 1e-5 * np.abs(ref[:2]).max()
