"""Full-film solves by conjugate gradients with the separable preconditioner (kernels/separable.py).

The preconditioner is checked against a dense solve (numpy) of the free-cell system
assembled here from the film's conductances; the films solved with it against the same
films solved by the line sweeps and multigrid (``film.separable = False``) at tight
tolerances, where the gap or the viscosity varies along the axis (the preconditioner is
then only approximate), for journal and thrust films.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm
from exudyn_hydro.kernels import separable as SEP

LUB = eh.Lubricant.isoviscous(0.015, 850.0)
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)


def _free_system(g1, g2, fixed):
    """Dense matrix of the full-film balance on the free cells (independent assembly)."""
    n1, n2 = fixed.shape
    free = np.flatnonzero(fixed.ravel() < 0)
    pos = -np.ones(n1 * n2, dtype=int)
    pos[free] = np.arange(free.size)
    A = np.zeros((free.size, free.size))
    for i in range(n1):
        for j in range(n2):
            k = pos[i * n2 + j]
            if k < 0:
                continue
            nbrs = [(((i - 1) % n1, j), g1[i, j]), (((i + 1) % n1, j), g1[(i + 1) % n1, j])]
            if j > 0:
                nbrs.append(((i, j - 1), g2[i, j]))
            if j < n2 - 1:
                nbrs.append(((i, j + 1), g2[i, j + 1]))
            A[k, k] = g2[i, j] * (j == 0) + g2[i, j + 1] * (j == n2 - 1)
            for (a, b), g in nbrs:
                A[k, k] += g
                q = pos[a * n2 + b]
                if q >= 0:
                    A[k, q] -= g
    return A, free


def _grooved_film(model="half-sommerfeld", n1=48, n2=12, **kw):
    supply = (eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                             z_start=-0.003, z_end=0.003),
              eh.FeedHole(angle=1.5 * math.pi, z=0.0, diameter=2.5e-3, pressure=2e5),
              eh.AxialGroove(angle=math.pi, width=math.radians(10), pressure=1e5))
    return eh.JournalFilm(GEO, LUB, n_circ=n1, n_axial=n2, cavitation=model, supply=supply,
                          **kw)


def test_preconditioner_is_the_inverse_of_the_free_cell_system():
    """Aligned journal, uniform viscosity: the conductances are separable, so the
    preconditioner (modes, held rows and capacitance cells of a partial groove and a feed
    hole) must equal the free-cell system's inverse."""
    f = _grooved_film()
    assert f.separable
    ns = f._sep[1][0, 0]
    assert ns > 0                           # the partial groove and the hole
    assert f._sep[1][1 + ns + f._sep[1][0, 1]:, 0].any()   # the full-length groove's row
    f.solve(ex=6e-6, ey=-3e-6, vx=0.01, omega_journal=2000.0)
    sb, sc, sw, sv, sch = f._mg[13:18]
    assert SEP.factor(f._g1, f._g2, f._fixed, sb, sc, sw, sv, sch)
    A, free = _free_system(f._g1, f._g2, f._fixed)
    rng = np.random.default_rng(3)
    r = np.zeros(f._fixed.shape)
    r.ravel()[free] = rng.standard_normal(free.size)
    out = np.zeros_like(r)
    SEP.precondition(r, f._fixed, sb, sc, sw, sv, sch, out)
    x = np.linalg.solve(A, r.ravel()[free])
    assert np.abs(out.ravel()[free] - x).max() < 1e-9 * np.abs(x).max()
    assert np.all(out[f._fixed >= 0] == 0.0)


def test_diagonal_scaling_removes_the_first_order_error_of_a_smooth_modulation():
    """Conductances g (1 + d) with d smooth (a tilt's: linear along the axis, its slope
    turning round the circumference, amplitude 5 %): the separable preconditioner M of g
    inverts them with an error of order d (first order in d: between d / 2 and 2 d), the
    diagonally scaled S M S (S^2 = diag M / diag A) to first order exactly, so its error
    is a small fraction of that; at the film's own conductances the scaling is left out."""
    f = _grooved_film()
    f.solve(ex=6e-6, ey=-3e-6, vx=0.01, omega_journal=2000.0)
    sb, sc, sw, sv, sch = f._mg[13:18]
    assert SEP.factor(f._g1, f._g2, f._fixed, sb, sc, sw, sv, sch)
    assert SEP._scaling(f._g1, f._g2, f._fixed, sb, sv, sw[9]) == 1.0
    assert sv[8, 1] == 0.0
    n1, n2 = f._fixed.shape
    eps = 0.05
    turn = np.cos(2 * np.pi * np.arange(n1) / n1)[:, None]
    g1 = f._g1 * (1 + eps * turn * (2 * (np.arange(n2) + 0.5) / n2 - 1))
    g2 = f._g2 * (1 + eps * turn * (2 * np.arange(n2 + 1) / n2 - 1))
    A, free = _free_system(g1, g2, f._fixed)
    x = np.random.default_rng(5).standard_normal(free.size)
    r = np.zeros((n1, n2))
    r.ravel()[free] = A @ x
    out = np.zeros_like(r)
    errors = []
    for scaled in (False, True):
        SEP._scaling(g1, g2, f._fixed, sb, sv, sw[9])
        assert sv[8, 1] == 1.0
        if not scaled:
            sv[8, 1] = 0.0
        SEP.precondition(r, f._fixed, sb, sc, sw, sv, sch, out)
        errors.append(np.abs(out.ravel()[free] - x).max() / np.abs(x).max())
    plain, scaled = errors
    assert 0.5 * eps < plain < 2.0 * eps
    assert scaled < 0.05 * plain


def test_inverse_norm_bounds_the_free_cell_inverse():
    """The stopping bound ||M^-1|| (max norm) is max(A^-1 1) of the free-cell system (an
    M-matrix, so its inverse is non-negative) bounded from the modes: at least that,
    and close to it."""
    f = _grooved_film()
    f.solve(ex=6e-6, ey=-3e-6, vx=0.01, omega_journal=2000.0)
    sb, sc, sw, sv, sch = f._mg[13:18]
    assert SEP.factor(f._g1, f._g2, f._fixed, sb, sc, sw, sv, sch)
    bound = SEP.inverse_norm(sb, sc, sw, sv, sch, f._fixed.shape[0])
    A, free = _free_system(f._g1, f._g2, f._fixed)
    exact = np.linalg.solve(A, np.ones(free.size))
    assert exact.min() > 0.0
    assert exact.max() <= bound < 1.5 * exact.max()


@pytest.mark.parametrize("edges", [("open", "open"), ("open", "sealed")])
def test_separable_film_converges_in_one_iteration_from_ambient(edges):
    """The first iteration solves a separable film exactly (the preconditioned residual
    after it, the estimate of the next update, is round-off)."""
    f = eh.JournalFilm(GEO, LUB, n_circ=64, n_axial=16, cavitation="none", edges=edges,
                       supply=(eh.FeedHole(angle=0.3, z=0.0, diameter=2e-3, pressure=1e5),))
    assert f.separable
    r = f.solve(ex=7e-6, ey=4e-6, omega_journal=2000.0)
    assert r.converged and r.iterations == 1
    g = eh.JournalFilm(GEO, LUB, n_circ=64, n_axial=16, cavitation="none", edges=edges,
                       supply=(eh.FeedHole(angle=0.3, z=0.0, diameter=2e-3, pressure=1e5),))
    g.separable = False
    rg = g.solve(ex=7e-6, ey=4e-6, omega_journal=2000.0)
    assert rg.iterations > 4
    assert np.allclose(r.force, rg.force, rtol=1e-7, atol=0)


def _pair(make):
    a, b = make(), make()
    b.separable = False
    assert a.separable and not b.separable
    for f in (a, b):
        f.tolerance = 1e-11
    return a, b


def test_tilted_journal_with_viscosity_field_matches_multigrid():
    """A tilt and a viscosity that varies along the axis: the preconditioner is only
    approximate; the solution must still be that of the multigrid solver."""
    a, b = _pair(lambda: _grooved_film(n1=64, n2=16))
    T = 353.15 + 20.0 * np.linspace(-1, 1, 16)[None, :] ** 2 + np.zeros((64, 1))
    lub = eh.Lubricant()     # temperature-dependent default oil
    a.lubricant = b.lubricant = lub
    for f in (a, b):
        f.set_temperature(T)
    kin = dict(ex=5e-6, ey=3e-6, phi_x=4e-4, phi_y=-2e-4, vx=0.02, wy=1.0,
               omega_journal=3000.0)
    ra, rb = a.solve(**kin), b.solve(**kin)
    assert ra.converged and rb.converged
    assert ra.iterations < SEP.MAX_ITER       # converged by CG, not by the fallback
    for x, y in ((ra.force, rb.force), (ra.moment, rb.moment)):
        assert np.abs(x - y).max() < 1e-8 * np.abs(y).max()
    assert abs(ra.flow_edges.sum() - rb.flow_edges.sum()) < 1e-8 * abs(rb.flow_edges).sum()


def test_thrust_film_matches_multigrid():
    d = math.radians
    geo = ThrustPadGeometry(8, 6e-3, 12e-3, d(9), 100e-6, d(27), 20e-6, d(9),
                            feed_width=d(4.5), feed_radii=(6e-3, 8e-3))

    def make():
        return ThrustFilm(geo, eh.DEFAULT_OIL, clearance=15e-6, n_phi=20, n_r=8,
                          supply_pressure=3e5, temperature=380.0, cavitation="half-sommerfeld")
    a, b = _pair(make)
    kin = dict(z=13e-6, tilt_x=2e-4, tilt_y=-1e-4, vz=1e-3, omega_runner=15000.0)
    ra, rb = a.solve(**kin), b.solve(**kin)
    assert ra.converged and rb.converged
    assert abs(ra.force - rb.force) < 1e-8 * abs(rb.force)
    assert np.abs(ra.moment - rb.moment).max() < 1e-7 * np.abs(rb.moment).max()


def test_transient_orbit_matches_multigrid():
    """Warm-started solves along a whirl orbit (the time-extrapolated start, commits)."""
    a, b = _pair(lambda: _grooved_film(n1=64, n2=16))
    for f in (a, b):
        f.tolerance = 1e-10
    e, whirl, dt = 6e-6, 1000.0, 1e-4
    worst = 0.0
    for k in range(30):
        t = k * dt
        kin = dict(ex=e * math.cos(whirl * t), ey=e * math.sin(whirl * t),
                   vx=-e * whirl * math.sin(whirl * t), vy=e * whirl * math.cos(whirl * t),
                   phi_x=1e-4, omega_journal=2000.0)
        ra, rb = a.solve(dt=dt, **kin), b.solve(dt=dt, **kin)
        assert ra.converged and rb.converged
        worst = max(worst, np.abs(ra.force - rb.force).max() / np.abs(rb.force).max())
        a.commit()
        b.commit()
    assert worst < 1e-7


def test_offered_only_where_it_serves():
    assert not _grooved_film(model="two-phase").separable
    assert not _grooved_film(model="jfo").separable
    f = _grooved_film()
    f.separable = False
    assert not f.separable
    f.separable = True
    assert f.separable
    # a partial groove's interior takes no capacitance cell, only its rim
    groove = eh.JournalFilm(GEO, LUB, n_circ=128, n_axial=32, cavitation="half-sommerfeld",
                            supply=(eh.AxialGroove(angle=1.0, width=math.radians(40),
                                                   z_start=-0.004, z_end=0.004),))
    held = (groove._fixed >= 0).sum()
    assert groove.separable and held > SEP.MAX_CAPACITANCE
    assert groove._sep[1][0, 0] < 0.5 * held
    # too many rim cells (a dozen feed holes): not offered
    holes = tuple(eh.FeedHole(angle=k * math.pi / 6, z=0.0, diameter=2e-3) for k in range(12))
    big = eh.JournalFilm(GEO, LUB, n_circ=128, n_axial=32, cavitation="half-sommerfeld",
                         supply=holes)
    assert not big.separable
    # sealed at both ends, fed by a hole only: M would be singular, not offered
    sealed = eh.JournalFilm(GEO, LUB, n_circ=32, n_axial=8, cavitation="none",
                            edges=("sealed", "sealed"),
                            supply=(eh.FeedHole(angle=0.1, z=0.0, diameter=4e-3),))
    assert not sealed.separable
    r = sealed.solve(ex=5e-6, omega_journal=1000.0)
    assert r.converged


def test_preconditioner_kept_while_it_fits_and_checkpointed():
    """A factored preconditioner serves later solves, across commits, while the fitted
    conductance profiles stay within separable.FIT (same loads as a fresh factoring, to
    the tolerance); a state that no longer fits factors its own; a checkpoint keeps it,
    so that a restored film repeats the next solve bit for bit."""
    f = _grooved_film(n1=64, n2=16)
    f.tolerance = 1e-9
    e, whirl, dt = 6e-6, 1000.0, 1e-6          # 1e-3 rad of the orbit per step

    def kin(t, d=0.0):
        return f.kinematics(ex=e * math.cos(whirl * t) + d, ey=e * math.sin(whirl * t),
                            vx=-e * whirl * math.sin(whirl * t), phi_x=1e-4,
                            vy=e * whirl * math.cos(whirl * t), omega_journal=2000.0)
    assert f._ext[1] == 0.0
    f.solve_kin(kin(0.0), dt)
    assert f._ext[1] == 1.0
    factors = f._sep[2][:3].copy()
    f.commit()
    for k in range(1, 5):
        f.solve_kin(kin(k * dt), dt)
        f.commit()
    assert f._ext[1] == 1.0
    assert np.array_equal(f._sep[2][:3], factors)     # not factored again
    reused = f.solve_kin(kin(5 * dt, 1e-9), dt)[:4].copy()
    g = _grooved_film(n1=64, n2=16)
    g.tolerance = 1e-9
    state = f.get_state()
    assert state["preconditioner"] is not None
    del state["preconditioner"]
    g.set_state(state)
    assert g._ext[1] == 0.0
    fresh = g.solve_kin(kin(5 * dt, 1e-9), dt)[:4]      # factors at this state
    assert not np.array_equal(g._sep[2][:3], factors)
    assert np.abs(reused - fresh).max() < 1e-7 * np.abs(fresh[:2]).max()
    f.commit()
    h = _grooved_film(n1=64, n2=16)
    h.tolerance = 1e-9
    h.set_state(f.get_state())
    assert np.array_equal(f.solve_kin(kin(6 * dt), dt), h.solve_kin(kin(6 * dt), dt))
    # a jump of the state (eccentricity 0.4 -> 0.7) no longer fits: factored anew
    f.solve_kin(kin(6 * dt, 4.5e-6), dt)
    assert f._ext[1] == 1.0 and not np.array_equal(f._sep[2][:3], factors)


def test_planning_leaves_the_last_solve_in_place():
    """Setting the temperature re-plans the solver from reference conductances of its own;
    the last solve's gap and fields stay what result() reports."""
    f = _grooved_film()
    r0 = f.solve(ex=6e-6, ey=-3e-6, omega_journal=2000.0)
    f.set_temperature(f.lubricant.T0 + 5.0)
    r1 = f.result()
    assert np.array_equal(r0.gap, r1.gap) and np.array_equal(r0.pressure, r1.pressure)
