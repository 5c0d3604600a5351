"""Mass conservation of the mass-conserving models and the online (warm start / commit) semantics."""
import math

import numpy as np
import pytest

import exudyn_hydro as eh

LUB = eh.Lubricant.isoviscous(0.02, 850.0, alpha_b=0.085, r0=0.01, p0=1e5, T0=353.15)
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
GROOVE = eh.AxialGroove(angle=math.pi / 2, width=math.radians(20), pressure=2e5,
                        z_start=-0.004, z_end=0.004)


def film(model, **kw):
    return eh.JournalFilm(GEO, LUB, n_circ=48, n_axial=12, cavitation=model,
                          supply=(GROOVE,), **kw)


def balance(r):
    total = abs(r.flow_edges).sum() + abs(r.flow_supply).sum() + abs(r.storage_rate)
    net = r.flow_edges.sum() + r.storage_rate - r.flow_supply.sum()
    return net / total, total


@pytest.mark.parametrize("model", ["two-phase", "jfo"])
def test_mass_balance_steady_and_transient(model):
    f = film(model)
    r = f.solve(ex=6e-6, ey=-5e-6, omega_journal=1500.0)
    err, total = balance(r)
    assert r.converged and total > 0
    assert abs(err) < 1e-6
    assert r.fraction_min < 0.99            # the case does cavitate
    f.commit()
    # a transient step: moved and moving journal, history term against the committed field
    r = f.solve(dt=2e-5, ex=7e-6, ey=-3e-6, vx=0.05, vy=0.08, omega_journal=1500.0)
    err, total = balance(r)
    assert abs(err) < 1e-6
    assert abs(r.storage_rate) > 1e-3 * total   # the storage term really takes part


def test_two_phase_history_changes_transient_load():
    """The time term d(rho h F)/dt uses the committed fraction: another history, another load."""
    f = film("two-phase")
    f.solve(ex=8e-6, omega_journal=1500.0)
    f.commit()
    a = f.solve(dt=1e-5, ex=8e-6, vy=0.02, omega_journal=1500.0).force
    f.reset()
    b = f.solve(dt=1e-5, ex=8e-6, vy=0.02, omega_journal=1500.0).force
    assert np.linalg.norm(a - b) > 1e-3 * np.linalg.norm(a)


@pytest.mark.parametrize("model", ["half-sommerfeld", "two-phase", "jfo"])
def test_trial_solves_do_not_leak_into_history(model):
    f = film(model)
    f.solve(ex=5e-6, omega_journal=1500.0)
    f.commit()
    kin = dict(dt=1e-5, ex=6e-6, ey=1e-6, vx=0.01, omega_journal=1500.0)
    first = f.solve(**kin)
    f.solve(dt=1e-5, ex=-9e-6, ey=4e-6, vy=0.2, omega_journal=1500.0)  # another Newton trial
    again = f.solve(**kin)
    # same start field, same kinematics: identical loads (deterministic for Newton)
    assert np.array_equal(first.force, again.force)
    assert np.array_equal(first.pressure, again.pressure)


def test_warm_start_saves_iterations():
    f = film("half-sommerfeld")
    f.separable = False     # line relaxation (CG solves this separable film at once)
    cold = f.solve(ex=6e-6, omega_journal=1500.0)
    f.commit()
    warm = f.solve(ex=6.01e-6, omega_journal=1500.0)
    # line relaxation converges linearly: a 1e-3 head start saves a third of the sweeps
    assert warm.iterations <= 0.8 * cold.iterations


def test_solve_kin_hot_path_matches_keyword_solve():
    f = film("two-phase")
    r = f.solve(ex=4e-6, ey=2e-6, omega_journal=1200.0)
    out = f.solve_kin(f.kinematics(ex=4e-6, ey=2e-6, omega_journal=1200.0))
    assert out[0] == r.force[0] and out[1] == r.force[1]


def test_state_roundtrip():
    f = film("two-phase")
    f.solve(ex=6e-6, omega_journal=1500.0)
    f.commit()
    s = f.get_state()
    a = f.solve(dt=1e-5, ex=6.5e-6, omega_journal=1500.0).force
    g = film("two-phase")
    g.set_state(s)
    b = g.solve(dt=1e-5, ex=6.5e-6, omega_journal=1500.0).force
    assert np.array_equal(a, b)
