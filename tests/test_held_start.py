"""Held start of the finite-difference solves of a Jacobian (FilmHistory.hold_start).

The columns of a film Jacobian are solves a perturbation (1e-5 of the clearance) away from
the base solve. Started from the base solve's fields they need a fraction of the
iterations, and the difference quotient must still be the derivative: it is checked
against one from solves at tolerance 1e-13. The trial solves of the integrator must not
notice: after release (explicitly or by a commit) a solve equals, bit for bit, the same
solve of a film that never held.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm

from orbits import grooved_film

C = 15e-6
DT = 1e-4


def film(model):
    f = grooved_film(model, 48, 12)
    f.tolerance = 1e-7
    return f


def settled(model):
    """A film with a few committed steps and the kinematics of the next trial."""
    f = film(model)
    f.separable = False     # the iterative solvers (CG solves a separable film at once)
    kin = f.kinematics(omega_journal=2000.0)
    kin[0], kin[1], kin[4] = 0.5 * C, 0.1 * C, 1e-3
    for _ in range(4):
        f.solve_kin(kin, DT)
        f.commit()
    kin[0] += 0.01 * C
    return f, kin


def solved_pair(entry, step, model="two-phase"):
    """Two identical settled films, both solved at the trial kinematics kin: (f, g, kin,
    k2), k2 = kin with ``step`` (m) added to entry ``entry``."""
    f, kin = settled(model)
    g, _ = settled(model)
    k2 = kin.copy()
    k2[entry] += step
    for x in (f, g):
        x.solve_kin(kin, DT)
    return f, g, kin, k2


@pytest.mark.parametrize("model", ["half-sommerfeld", "two-phase", "jfo"])
def test_held_difference_is_the_derivative_in_fewer_iterations(model):
    f, kin = settled(model)
    hx = 1e-5 * C
    base = f.solve_kin(kin, DT)[:2].copy()
    it_base = f.out[10]
    f.hold_start()
    kin[0] += hx
    held = f.solve_kin(kin, DT)[:2].copy()
    it_held = f.out[10]
    f.release_start()
    it_free = f.solve_kin(kin, DT)[10]     # the same state from the accepted history
    kin[0] -= hx
    f.tolerance = 1e-13
    ref0 = f.solve_kin(kin, DT)[:2].copy()
    kin[0] += hx
    ref = (f.solve_kin(kin, DT)[:2] - ref0) / hx
    err = np.abs((held - base) / hx - ref).max() / np.abs(ref).max()
    # a held start from an unrelated field would leave errors ~ tol / 1e-5 = 1e-2
    assert err < 2e-3, err
    assert it_held <= 0.5 * it_free and it_free == it_base, (it_held, it_free, it_base)


@pytest.mark.parametrize("release", ["release_start", "commit"])
def test_after_release_solves_are_a_function_of_the_state(release):
    """f holds, solves a perturbed state and releases (or commits); g does the same and
    releases explicitly (or never held): their next solves must be identical."""
    f, g, kin, k2 = solved_pair(1, 1e-3 * C)
    for x in (f, g):
        x.hold_start()
        x.solve_kin(k2, DT)
        getattr(x, release)()
    g.release_start()
    out_f = f.solve_kin(kin, DT).copy()
    out_g = g.solve_kin(kin, DT).copy()
    assert np.array_equal(out_f, out_g)
    assert np.array_equal(f.pressure, g.pressure)
    if release == "release_start":     # and equal to a film that never held
        h, _ = settled("two-phase")
        assert np.array_equal(h.solve_kin(kin, DT), out_f)


def test_held_start_thrust_film():
    d = math.radians
    geo = ThrustPadGeometry(8, 6e-3, 12e-3, d(9), 100e-6, d(27), 20e-6, d(9),
                            feed_width=d(4.5), feed_radii=(6e-3, 8e-3))
    t = ThrustFilm(geo, eh.DEFAULT_OIL, n_phi=12, n_r=6, clearance=15e-6,
                   cavitation="two-phase")
    t.tolerance = 1e-7
    kin = np.array([1e-6, 1e-5, 5e-6, 0.0, 0.0, 0.0, 15000.0, 0.0])
    for _ in range(3):
        t.solve_kin(kin, DT)
        t.commit()
    kin[1] += 1e-6
    t.solve_kin(kin, DT)
    it_free = t.out[t._OUT_ITER]
    t.hold_start()
    kin[0] += 1e-10
    t.solve_kin(kin, DT)
    assert t.out[t._OUT_ITER] <= 0.5 * it_free


@pytest.mark.parametrize("model", ["half-sommerfeld", "two-phase"])
def test_single_use_hold_starts_like_a_held_copy(model):
    """hold_start(reuse=False) (Newton's chained base solves) copies nothing aside: its
    one solve equals, bit for bit, the same solve after a hold_start() that does; a second
    solve from it is refused, and reuse_hold() makes it an ordinary hold again."""
    f, g, kin, k2 = solved_pair(1, 1e-3 * C, model)
    f.hold_start(reuse=False)
    g.hold_start()
    assert np.array_equal(f.solve_kin(k2, DT), g.solve_kin(k2, DT))
    assert np.array_equal(f.pressure, g.pressure)
    with pytest.raises(RuntimeError, match="one solve only"):
        f.solve_kin(kin, DT)
    # taken over by the difference columns: every solve starts from the held fields
    for x in (f, g):
        x.release_start()
        x.solve_kin(kin, DT)
    f.hold_start(reuse=False)
    f.reuse_hold()
    g.hold_start()
    for k in (k2, kin, k2):
        assert np.array_equal(f.solve_kin(k, DT), g.solve_kin(k, DT))


@pytest.mark.parametrize("fresh", [True, False])
def test_moved_start_carries_the_held_field(fresh):
    """move_held_start starts the next solve from the held field plus the kinematics'
    change times the given derivatives -- also after other solves have changed the
    trial fields (a Jacobian's columns): with a zero change the solve equals, bit for
    bit, the held solve without the move; with derivatives of a real difference it
    starts nearer (fewer iterations: measured 5 against 9)."""
    f, g, kin, k2 = solved_pair(0, 2e-3 * C)
    for x in (f, g):
        x.hold_start()
    # the field derivative along kin[0] from a held difference of 1e-4 c
    kd = kin.copy()
    kd[0] += 1e-4 * C
    base = f.pressure.copy()
    f.solve_kin(kd, DT)
    g.solve_kin(kd, DT)
    sens = np.zeros((kin.size,) + base.shape)
    sens[0] = (f.pressure - base) / (1e-4 * C)
    known = np.zeros(kin.size, bool)
    known[0] = True
    if fresh:                        # back to the held fields, as a new hold of the base
        for x in (f, g):
            x.release_start()
            x.solve_kin(kin, DT)
            x.hold_start(reuse=False)
    dk = np.zeros(kin.size)
    f.move_held_start(sens, known, kin, kin, dk)      # no change: the held start itself
    assert np.array_equal(f.solve_kin(kin, DT), g.solve_kin(kin, DT))
    for x in (f, g):
        x.release_start()
        x.solve_kin(kin, DT)
        x.hold_start()
    f.move_held_start(sens, known, k2, kin, dk)
    moved = int(f.solve_kin(k2, DT)[f._OUT_ITER])
    held = int(g.solve_kin(k2, DT)[g._OUT_ITER])
    assert moved < held, (moved, held)


def test_hold_before_a_solve_is_an_error():
    with pytest.raises(RuntimeError, match="before any solve"):
        film("half-sommerfeld").hold_start()


def _element_after_steps(steps=20, h=5e-5):
    """The Jeffcott rotor of tests/jeffcott.py (32x8 films) released 2 um right and 8 um
    low, after ``steps`` time steps: the element of station 0 and the model's state. The
    films take the iterative solver, whose held and predicted starts these tests are
    about (direct Newton converges from either in about the same iterations)."""
    import jeffcott as J
    from exudyn_hydro.elements import RotorSimulationSettings, SolveRotor
    SC, mbs, it, bs = J.build(J.station_offsets(2e-6, -8e-6), direct=False)
    assert SolveRotor(mbs, RotorSimulationSettings(steps * h, h, spectralRadius=0.6))
    return mbs, it["model"], bs[0].couplings[0], mbs.systemData.GetTime() + h


def _second_jacobian(predict, monkeypatch):
    """Iterations of a coupling's second held Jacobian (the first one at a state 1e-3 c
    away) and its (Jq, Jv)."""
    from exudyn_hydro.elements import _coupling as CP
    monkeypatch.setattr(CP, "PREDICT_COLUMNS", predict)
    mbs, model, c, t = _element_after_steps()
    q, v = model.coordinates()
    with CP.held_differences(mbs):
        c.force(t, q, v)
        c.jacobian(t, q, v)
        q2 = q.copy()
        q2[0] += 2e-8
        c.force(t, q2, v)
        n0 = c.iterations
        _, Jq, Jv = c.jacobian(t, q2, v)
        n = c.iterations - n0
    return n, Jq, Jv, (mbs, model, c, t, q2, v)


def test_predicted_columns_are_the_derivative_in_fewer_iterations(monkeypatch):
    """A difference column that starts from the base field plus the previous Jacobian's
    field derivative times its step (``_coupling.PREDICT_COLUMNS``) needs fewer film
    iterations than one held at the base field, and its quotient is still the derivative:
    within 5e-3 of the accurate Jacobian (held columns: 4.5e-4 here), whose columns
    all start from the accepted history."""
    n_pred, Jq, Jv, (mbs, model, c, t, q2, v) = _second_jacobian(True, monkeypatch)
    n_held, Jq_h, Jv_h, _ = _second_jacobian(False, monkeypatch)
    c.force(t, q2, v)                      # outside held_differences: accurate columns
    _, Jq_a, Jv_a = c.jacobian(t, q2, v)
    for J, Ja in ((Jq, Jq_a), (Jv, Jv_a), (Jq_h, Jq_a), (Jv_h, Jv_a)):
        assert np.abs(J - Ja).max() < 5e-3 * np.abs(Ja).max()
    assert n_pred < 0.8 * n_held, (n_pred, n_held)


@pytest.mark.parametrize("lam", [2e3, 0.75 / (0.36 * 5e-5)])
def test_newton_direction_columns_give_newtons_combination_in_half_the_solves(lam):
    """Inside Newton's Jacobian request (``RotorModel.newton_rate`` = fODE2_t / fODE2
    known) a journal coupling differentiates along Newton's directions (x_j + e,
    v_j + lambda e): its df/dq must then be the combination D_x + lambda D_v of the
    separate columns (within 5e-3 of the largest entry, as the held columns above), its
    df/dq_t zero, and it must take 4 film solves fewer (4 columns instead of 8). lambda (1/s): a slow
    rate where the stiffness part dominates, and gamma / (beta h) of a generalized-alpha
    step of 5e-5 s (damping part ~100 times the stiffness part)."""
    from newton_columns import both_jacobians
    mbs, model, c, t = _element_after_steps()
    q, v = model.coordinates()
    Jq, Jv, Cq, Cv, n_sep, n = both_jacobians(mbs, model, c, t, q, v, lam)
    ref = Jq + lam * Jv
    assert np.abs(Cq - ref).max() < 5e-3 * np.abs(ref).max()
    assert not Cv.any()
    # (both with the base solve at the film tolerance that a loose residual needs)
    assert n == n_sep - 4, (n, n_sep)
