"""Full-film solves with the line factors and multigrid hierarchy frozen at accepted steps.

FilmHistory.commit freezes the operator of the accepted state for the full-film models
(films/_base.py, kernels/film_solve.py); later solves correct the current residual with
it, so they must converge to the same fields as solves that build their own operator --
along an orbit, after a jump of the state, and across a checkpoint.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh

LUB = eh.Lubricant.isoviscous(0.015, 850.0, alpha_b=0.085, r0=0.0, p0=1e5, T0=353.15)
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
TOL = 1e-8


def film(freeze, model="half-sommerfeld", n=(64, 16)):
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    f = eh.JournalFilm(GEO, LUB, n_circ=n[0], n_axial=n[1], cavitation=model,
                       supply=(groove,), tol=TOL)
    f.freeze = freeze
    f.separable = False     # the frozen operator serves the line-multigrid solver
    return f


def orbit_kin(f, a, e=0.6 * 15e-6, whirl=1000.0):
    return f.kinematics(ex=e * math.cos(a), ey=e * math.sin(a), vx=-e * whirl * math.sin(a),
                        vy=e * whirl * math.cos(a), omega_journal=2000.0)


@pytest.mark.parametrize("model", ["half-sommerfeld", "none"])
def test_frozen_and_fresh_operators_give_the_same_loads_along_an_orbit(model):
    frozen, fresh = film(True, model), film(False, model)
    dt = 2e-3 / 1000.0      # 2 mrad of orbit per step
    worst = 0.0
    iters = [[], []]
    for k in range(120):
        a = 1000.0 * k * dt
        for n, f in enumerate((frozen, fresh)):
            out = f.solve_kin(orbit_kin(f, a), dt)
            iters[n].append(out[10])
        scale = np.abs(fresh.out[:2]).max()
        worst = max(worst, np.abs(frozen.out[:4] - fresh.out[:4]).max() / scale)
        assert np.abs(frozen.pressure - fresh.pressure).max() < 10 * TOL * np.ptp(fresh.pressure)
        frozen.commit()
        fresh.commit()
    assert frozen._ext[1] == 1.0 and fresh._ext[1] == 0.0   # the frozen one was used
    assert worst < 10 * TOL
    # the frozen operator costs no extra iterations on a smooth orbit
    assert np.mean(iters[0][20:]) <= np.mean(iters[1][20:]) + 0.25


@pytest.mark.parametrize("eps", [0.3, 0.85, 0.99])
def test_frozen_operator_survives_a_jump_of_the_state(eps):
    """Operator frozen at eps = 0.1, then a solve far from it with a fast squeeze (up to
    nearly closing the gap, where the conductances change a thousandfold and a solve
    with the stale operator would stop on small updates far from the solution):
    converged, and equal to a solve with its own operator."""
    f, ref = film(True), film(False)
    for g in (f, ref):
        g.solve_kin(g.kinematics(ex=1.5e-6, omega_journal=2000.0), 1e-4)
        g.commit()
        g.solve_kin(g.kinematics(ex=1.5e-6, omega_journal=2000.0), 1e-4)
        g.commit()
    assert f._ext[1] == 1.0
    kin = f.kinematics(ex=-eps * 15e-6, ey=0.0, vy=0.05, omega_journal=2000.0)
    out = f.solve_kin(kin, 1e-4).copy()
    out_ref = ref.solve_kin(kin.copy(), 1e-4)
    assert out[13] == 1.0
    assert np.abs(out[:4] - out_ref[:4]).max() < 10 * TOL * np.abs(out_ref[:2]).max()


def test_checkpoint_restores_the_frozen_operator():
    """A film restored from get_state solves the next step bit for bit like the original."""
    a = film(True)
    dt = 1e-6
    for k in range(30):
        a.solve_kin(orbit_kin(a, 1000.0 * k * dt), dt)
        a.commit()
    state = a.get_state()
    assert state["operator"] is not None
    b = film(True)
    b.set_state(state)
    kin = orbit_kin(a, 1000.0 * 30 * dt)
    out_a = a.solve_kin(kin.copy(), dt).copy()
    out_b = b.solve_kin(kin.copy(), dt)
    np.testing.assert_array_equal(out_a, out_b)
    np.testing.assert_array_equal(a.pressure, b.pressure)


def test_models_with_cavitation_do_not_freeze():
    f = film(True, "two-phase", (24, 6))
    for k in range(3):
        f.solve_kin(orbit_kin(f, 0.01 * k), 1e-5)
        f.commit()
    assert f._ext[1] == 0.0


@pytest.mark.parametrize("eps0", [0.5, 0.9, 0.97])
def test_frozen_operator_is_not_used_far_from_its_state(eps0):
    """Steady solves around the circle at eps = 0.99 after commits at eps0: the frozen
    operator no longer fits the nearly closed gap (conductances change up to a
    thousandfold), where line sweeps with it take small steps and would stop far from the
    solution (measured without the fit test: forces 100 % off, flagged converged). The
    forces must equal those of solves with their own operator."""
    f, ref = film(True, n=(32, 8)), film(False, n=(32, 8))
    for g in (f, ref):
        for _ in range(3):
            g.solve(ex=eps0 * 15e-6 * math.cos(-1.4), ey=eps0 * 15e-6 * math.sin(-1.4),
                    omega_journal=2000.0)
            g.commit()
    assert f._ext[1] == 1.0
    for psi in np.linspace(-math.pi, math.pi, 7):
        kw = dict(ex=0.99 * 15e-6 * math.cos(psi), ey=0.99 * 15e-6 * math.sin(psi),
                  omega_journal=2000.0)
        a, b = f.solve(**kw), ref.solve(**kw)
        assert a.converged
        assert np.abs(a.force - b.force).max() < 10 * TOL * np.abs(b.force).max()
