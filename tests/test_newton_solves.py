"""Film solves of Newton's residual evaluations inside time integration.

Inside ``held_differences`` (SolveRotor, the run-up driver) a rotor coupling solves the
first residual of a step (the integrator's predictor) to PREDICTOR_FACTOR times the film
tolerance and the following ones to RESIDUAL_FACTOR times it, each started from the
step's last base solve when that lies nearer than the history's extrapolation; the
Jacobian's columns and their base keep the film tolerance. References:

* the loads of every call against a solve of the same state at tolerance 1e-12 from the
  accepted history (a second film with the same committed state): within the tolerance
  used, scaled by the load;
* a retried step (a new t without a commit) starts from the accepted history: bit for
  bit the loads of a step that was never tried before;
* the Jacobian after a loose base solve against the one from a tight base: the columns
  are differences over 1e-5 of the clearance, so a base solved to 1e-5 would spoil them;
* a short Jeffcott run against the same run with every solve at the film tolerance from
  the history (CHAIN_BASE_SOLVES off, factors 1).
"""
import math

import numpy as np
import pytest
import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.elements import _coupling as CPL
from exudyn_hydro.elements import (CreateRotor, CreateLinearBearing, CreateJournalBearing,
                                   RotorSimulationSettings, SolveRotor, AddStepFunction)
from exudyn_hydro.rotor import Rotor, Disk, ConstantSpeed

C_J = 20e-6
G = 9.81
LUB = eh.Lubricant.isoviscous(0.005, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=C_J)
DT = 5e-5
OMEGA = 600.0


def _film(model="two-phase"):
    return eh.JournalFilm(GEO, LUB, n_circ=32, n_axial=8, cavitation=model)


def _bearing(model="two-phase"):
    """A rigid rotor on one journal film (no Exudyn solve): (mbs, coupling)."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, 1.0, 1e-3, 1e-3),))
    it = CreateRotor(mbs, rot, ConstantSpeed(OMEGA), gravity=[0, -G, 0])
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6, tiltStiffness=1e3)
    b = CreateJournalBearing(mbs, it, 0, _film(model))
    mbs.Assemble()
    return SC, mbs, b["bearing"].coupling


def _state(t):
    """Rotor coordinates and velocities on a whirl orbit of 0.4 c about (0.3 c, -0.4 c)."""
    w = 0.5 * OMEGA
    q = np.zeros(5)
    v = np.zeros(5)
    q[0] = 0.3 * C_J + 0.4 * C_J * math.cos(w * t)
    q[1] = -0.4 * C_J + 0.4 * C_J * math.sin(w * t)
    v[0] = -0.4 * C_J * w * math.sin(w * t)
    v[1] = 0.4 * C_J * w * math.cos(w * t)
    return q, v


def _settle(mbs, c, steps=5):
    """Accepted steps along the orbit, as the integrator makes them."""
    with CPL.held_differences(mbs):
        for k in range(1, steps + 1):
            t = k * DT
            q, v = _state(t)
            c.force(t, q, v)
            c.post_step(mbs, t)
    return steps * DT


def _reference_loads(c, q, v, t):
    """Loads of the coupling's film at (q, v), tolerance 1e-12, from its accepted
    history (a fresh film given the same committed state)."""
    f = _film(c.film.cavitation)
    f.set_state(c.film.get_state())
    f.tolerance = 1e-12
    kin = c._kin.copy()
    c._set_kin(t, q, v)
    out = f.solve_kin(c._kin, c.dt(t))[:2].copy()
    c._kin[:] = kin
    return out


def _newton_calls(t0):
    """States of a step's Newton iterations: predictor 1 % off in velocity, then
    converging by a factor 30 per iteration."""
    t = t0 + DT
    q, v = _state(t)
    calls = []
    for k in range(4):
        off = 0.01 / 30.0 ** k
        calls.append((q + off * 1e-2 * C_J, v * (1.0 + off)))
    return t, calls


@pytest.mark.parametrize("model", ["two-phase", "half-sommerfeld"])
def test_residual_loads_within_their_tolerance(model):
    SC, mbs, c = _bearing(model)
    t0 = _settle(mbs, c)
    t, calls = _newton_calls(t0)
    tol = c.film.tolerance
    with CPL.held_differences(mbs):
        for k, (q, v) in enumerate(calls):
            c.force(t, q, v)
            got = c._f_base[:2].copy()
            used = tol * (CPL.PREDICTOR_FACTOR if k == 0 else CPL.RESIDUAL_FACTOR)
            ref = _reference_loads(c, q, v, t)
            err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
            # the update criterion leaves a pressure error of about the update times
            # rho / (1 - rho), rho ~ 0.2 - 0.3; the loads average it (measured: 1e-8 ..
            # 8e-10 two-phase, 4e-7 .. 4e-8 half-Sommerfeld, for tolerances 1e-5, 1e-6)
            assert err < 3.0 * used, (k, err, used)


def test_chained_solves_take_fewer_iterations(monkeypatch):
    """Newton's later residuals start from the step's previous solve when that is nearer.
    With the linear time extrapolation of the history start (the two-phase default before
    the filled-cell gate of _warm_start) the chain saves iterations on this bearing: the
    history is then the worse start. (With the gated quadratic default both starts are
    about as good here -- 8 against 9 iterations the other way round --, while on the
    semi-floating-ring bench the chain still saves a fifth: 5.04 -> 4.06 per solve.)"""
    def iterations(chain):
        monkeypatch.setattr(CPL, "CHAIN_BASE_SOLVES", chain)
        SC, mbs, c = _bearing()
        c.film.extrapolate = 1
        t0 = _settle(mbs, c)
        t, calls = _newton_calls(t0)
        its = []
        with CPL.held_differences(mbs):
            for q, v in calls:
                c.force(t, q, v)
                its.append(int(c.film.out[c.film._OUT_ITER]))
        return its
    free, chained = iterations(False), iterations(True)
    assert chained[0] == free[0]                     # the predictor: from the history
    assert sum(chained[2:]) < sum(free[2:]), (free, chained)


def test_chain_is_not_taken_from_a_farther_state():
    """A call back near the history's trajectory after one far off starts from the
    history, not from the far state's solve."""
    SC, mbs, c = _bearing()
    t0 = _settle(mbs, c)
    t = t0 + DT
    q, v = _state(t)
    with CPL.held_differences(mbs):
        c.force(t, q + 0.2 * C_J, v * 3.0)          # far off
        c._set_kin(t, q, v)
        assert not c._chain_is_nearer(t)
        c._set_kin(t, q + 0.2 * C_J, v * 3.0 * (1 + 1e-6))
        assert c._chain_is_nearer(t)


def test_retried_step_starts_from_the_history():
    """An attempt at t that the integrator abandons (a smaller step follows, at another
    t, without a commit) leaves no trace: the retry's loads are bit for bit those of a
    coupling that never made the attempt."""
    def loads(attempt):
        SC, mbs, c = _bearing()
        t0 = _settle(mbs, c)
        with CPL.held_differences(mbs):
            if attempt:
                t, calls = _newton_calls(t0)
                for q, v in calls[:3]:
                    c.force(t, q + 0.3 * C_J, v * 2.0)
            t, calls = _newton_calls(t0 - 0.5 * DT)
            out = []
            for q, v in calls:
                c.force(t, q, v)
                out.append(c._f_base.copy())
        return np.array(out)
    assert np.array_equal(loads(True), loads(False))


def test_jacobian_base_is_solved_at_the_film_tolerance():
    SC, mbs, c = _bearing()
    t0 = _settle(mbs, c)
    t, calls = _newton_calls(t0)
    q, v = calls[0]
    with CPL.held_differences(mbs):
        c.force(t, q, v)                       # the loose predictor solve
        n = c.n_solves
        _, Jq, Jv = c.jacobian(t, q, v)
        assert c.n_solves == n + 1 + 8         # the base again, then 8 columns
    SC2, mbs2, c2 = _bearing()
    _settle(mbs2, c2)
    _, Jq_ref, Jv_ref = c2.jacobian(t, q, v)   # outside: every solve from the history
    # measured: 1.1e-5 (stiffness) and 2.8e-4 (damping) of the largest entry; from the
    # loose predictor solve as base instead, 1.9e-4 and 5.0e-3
    for J, R in ((Jq, Jq_ref), (Jv, Jv_ref)):
        scale = np.max(np.abs(R[:2, :2]))
        assert np.max(np.abs(J[:2, :2] - R[:2, :2])) < 2e-3 * scale


def test_short_run_matches_solves_at_the_film_tolerance(monkeypatch):
    """Jeffcott-like rigid rotor released 0.2 c off centre, 100 steps: the coordinates
    follow the run whose every solve is at the film tolerance from the history within
    1e-4 c (scripts/bench_bearings.py --reference measures 3e-10 m, 1.6e-5 c, against a
    1e-10 reference for both, dominated by Newton's tolerance)."""
    def run(fast):
        if not fast:
            monkeypatch.setattr(CPL, "CHAIN_BASE_SOLVES", False)
            monkeypatch.setattr(CPL, "RESIDUAL_FACTOR", 1.0)
            monkeypatch.setattr(CPL, "PREDICTOR_FACTOR", 1.0)
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, 2.0, 1e-3, 1e-3),))
        it = CreateRotor(mbs, rot, ConstantSpeed(OMEGA), gravity=[0, -G, 0],
                         initialCoordinates=[0.2 * C_J, -0.3 * C_J, 0, 0, 0])
        CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6,
                            tiltStiffness=1e3)
        CreateJournalBearing(mbs, it, 0, _film())
        rec = []
        AddStepFunction(mbs, postStep=lambda m, t: rec.append(
            np.array(m.systemData.GetODE2Coordinates())[:2]) or True)
        mbs.Assemble()
        s = RotorSimulationSettings(100 * DT, DT, absoluteTolerance=1e-5 * 2.0 * G)
        assert SolveRotor(mbs, s)
        return np.array(rec), it["model"]
    qf, mf = run(True)
    qs, ms = run(False)
    assert np.max(np.abs(qf - qs)) < 1e-4 * C_J
    assert np.max(np.abs(qs)) > 0.1 * C_J          # the rotor did move


@pytest.mark.parametrize("model,loose", [("two-phase", True), ("jfo", False),
                                         ("reynolds", False)])
def test_complementarity_films_keep_the_film_tolerance(model, loose):
    """Swift-Stieber and JFO residual solves stop at the film tolerance (their update test
    is no error bound while the cavitated set changes); two-phase predictor solves stop
    at the looser one (update between the two)."""
    SC, mbs, c = _bearing(model)
    t0 = _settle(mbs, c)
    t, calls = _newton_calls(t0)
    tol = c.film.tolerance
    q, v = calls[0]
    with CPL.held_differences(mbs):
        c.force(t, q, v)
    update = c.film.out[c.film._OUT_UPDATE]
    assert c.film.tolerance == tol                 # restored after the solve
    if loose:
        assert tol < update < CPL.PREDICTOR_FACTOR * tol, update
    else:
        assert update < tol, update


def test_moved_chained_starts_take_fewer_iterations(monkeypatch):
    """Two-phase: a chained residual evaluation that starts from the last base field
    carried to its kinematics by the field derivatives of the last Jacobian
    (``PREDICT_CHAIN``) takes fewer film iterations than one held at the last base field,
    and its loads stay within the tolerance used of the accurate loads."""
    def run(moved):
        monkeypatch.setattr(CPL, "PREDICT_CHAIN", moved)
        SC, mbs, c = _bearing("two-phase")
        t0 = _settle(mbs, c)
        t, calls = _newton_calls(t0)
        its, errs = [], []
        used = c.film.tolerance * CPL.RESIDUAL_FACTOR
        with CPL.held_differences(mbs):
            q, v = calls[0]
            c.force(t, q, v)
            c.jacobian(t, q, v)             # the field derivatives of its columns
            for q, v in calls[1:]:
                c.force(t, q, v)
                its.append(int(c.film.out[c.film._OUT_ITER]))
                ref = _reference_loads(c, q, v, t)
                errs.append(np.max(np.abs(c._f_base[:2] - ref)) / np.max(np.abs(ref)))
        return its, max(errs) / used
    # measured: iterations 5, 5, 4 held against 5, 2, 1 moved (the first chained call
    # lies nearer the history's extrapolation and starts from it in both); load errors
    # within 7e-3 of the tolerance used
    held, err_held = run(False)
    moved, err_moved = run(True)
    assert err_moved < 3.0 and err_held < 3.0, (err_held, err_moved)
    assert sum(moved) < 0.8 * sum(held), (held, moved)
