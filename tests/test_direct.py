"""Direct Newton for two-phase films with few cells across (kernels/direct.py).

The block elimination is checked against a dense solve (numpy) of the same periodic
block-tridiagonal matrix; the film solved by direct Newton against the same film solved
by the line sweeps and multigrid (``film.direct = False``) and against a tight reference,
along a whirl orbit (transient, history-dependent two-phase solves).
"""

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro._jit import jit_slp
from exudyn_hydro.kernels import direct as D

from orbits import grooved_film, orbit_steps, whirl_orbit


def _periodic_block_matrix(Ld, Ud, Dg, Sd, Nd):
    n1, n2 = Dg.shape
    J = np.zeros((n1 * n2, n1 * n2))
    for i in range(n1):
        for j in range(n2):
            k = i * n2 + j
            J[k, k] += Dg[i, j]
            J[k, ((i - 1) % n1) * n2 + j] += Ld[i, j]
            J[k, ((i + 1) % n1) * n2 + j] += Ud[i, j]
            if j > 0:
                J[k, k - 1] += Sd[i, j]
            if j < n2 - 1:
                J[k, k + 1] += Nd[i, j]
    return J


@pytest.mark.parametrize("n1,n2", [(3, 1), (3, 2), (5, 3), (4, 4), (24, 6), (16, 8),
                                   (7, 14), (6, 15), (5, 16)])
def test_block_elimination_solves_the_periodic_system(n1, n2):
    rng = np.random.default_rng(n1 * 10 + n2)
    Ld, Ud, Sd, Nd = (-rng.random((n1, n2)) for _ in range(4))
    Sd[:, 0] = 0.0
    Nd[:, -1] = 0.0
    # an upwinded film row: not diagonally dominant everywhere
    Dg = 0.8 * (np.abs(Ld) + np.abs(Ud) + np.abs(Sd) + np.abs(Nd)) + rng.random((n1, n2))
    r = rng.standard_normal((n1, n2))
    x = np.zeros((n1, n2))
    dw = np.zeros(D.workspace_shape(n1, n2))[0]
    D._solve_blocks(r, Ld, Ud, Dg, Sd, Nd, dw, x, np.zeros((8, n2)))
    J = _periodic_block_matrix(Ld, Ud, Dg, Sd, Nd)
    xe = np.linalg.solve(J, r.ravel()).reshape(n1, n2)
    assert np.abs(x - xe).max() < 1e-12 * np.abs(xe).max()
    # the stored factors solve it again (the chord steps)
    r2 = rng.standard_normal((n1, n2))
    x2 = np.zeros((n1, n2))
    D._resolve(r2, dw, x2, np.zeros((8, n2)))
    xe2 = np.linalg.solve(J, r2.ravel()).reshape(n1, n2)
    assert np.abs(x2 - xe2).max() < 1e-12 * np.abs(xe2).max()


# the products as the solver compiles them: inlined into a caller built with the SLP
# vectoriser (which numba keeps off for its miscompilations)
@jit_slp("void(float64[:, ::1], float64[::1], float64[::1], int64, float64, boolean)")
def _gemv16_slp(WT, t, y, n, s, scaled):
    D._gemv16(WT, t, y, n, s, scaled)


@pytest.mark.parametrize("n", [D.GEMV16_MIN_N2, 7, 14, 15, 16])
def test_block_products_sum_in_row_order_bit_for_bit(n):
    """The 16-wide products, SLP-vectorised, against the same sums in plain Python,
    exactly; what lies past a row's n entries (here NaN) must not reach the result."""
    rng = np.random.default_rng(n)
    WT = np.full((n, max(n + 2, 16)), np.nan)
    WT[:, :n] = rng.standard_normal((n, n))
    WT[:, n + 1] = rng.standard_normal(n)      # the row scales (scaled=True)
    t = rng.standard_normal(n)
    for scaled in (False, True):
        for s in (1.0, -1.0):
            y0 = rng.standard_normal(n)
            y = y0.copy()
            _gemv16_slp(WT, t, y, n, s, scaled)
            ref = [float(v) for v in y0]
            for b in range(n):
                v = s * float(t[b])
                c = float(WT[b, n + 1])
                for a in range(n):
                    m = float(WT[b, a])
                    ref[a] += ((m * c) if scaled else m) * v
            assert y.tolist() == ref, (scaled, s)


def test_direct_newton_is_opt_in_and_only_for_narrow_films():
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    f = eh.JournalFilm(geo, n_circ=24, n_axial=6)
    assert not f.direct
    f.direct = True
    assert f.direct
    wide = eh.JournalFilm(geo, n_circ=64, n_axial=D.DIRECT_MAX_N2 + 2)
    wide.direct = True
    assert not wide.direct


def test_workspace_only_for_narrow_films():
    assert D.workspace_shape(64, D.DIRECT_MAX_N2 + 2) == (1, 1, 1, 1)
    assert D.workspace_shape(24, D.DIRECT_MAX_N2)[:2] == (2, 2 * 24 + 1)


def _film(n_circ=24, n_axial=6, tol=1e-7):
    f = grooved_film("two-phase", n_circ, n_axial)
    f.tolerance = tol
    f.direct = True
    return f


def _orbit(f, step, n=60):
    """(loads per step, mean iterations after the first ten) along the whirl orbit of
    tests/orbits.py (eccentricity 0.5)."""
    its, outs = whirl_orbit(f, step, n)
    assert (outs[:, 13] == 1.0).all()
    return outs[:, 0:2], float(its[10:].mean())


@pytest.mark.parametrize("step", [1e-3, 0.1])
def test_direct_newton_agrees_with_the_iterative_solver_in_fewer_iterations(step):
    fd = _film()
    assert fd.direct
    fm = _film()
    fm.direct = False
    assert not fm.direct
    ref = _film(tol=1e-11)
    ref.direct = False
    Ld, it_d = _orbit(fd, step)
    Lm, it_m = _orbit(fm, step)
    Lr, _ = _orbit(ref, step)
    scale = np.abs(Lr).max()
    # both to the tolerance's accuracy against the tight reference
    assert np.abs(Ld - Lr).max() < 1e-6 * scale
    assert np.abs(Lm - Lr).max() < 1e-6 * scale
    if step > 0.01:
        # Newton's quadratic convergence: measured 4.2-5.0 against 6.9 iterations
        assert it_d < 0.8 * it_m, (it_d, it_m)


def test_direct_newton_conserves_mass_on_the_orbit():
    f = _film()
    for kin, dt in orbit_steps(f, 0.1, 30):
        f.solve_kin(kin, dt)
        r = f.result()
        inflow = abs(r.flow_supply).sum()
        assert abs(r.balance_error) < 1e-6 * inflow
        f.commit()


def test_checkpoint_keeps_the_factors():
    """A film restored from get_state solves the next step exactly as the original."""
    a = _film()
    _orbit(a, 0.05, n=15)
    b = _film()
    b.set_state(a.get_state())
    kin = a.kinematics(ex=3e-6, ey=-5e-6, vx=1e-3, omega_journal=2000.0)
    oa = a.solve_kin(kin, 5e-5).copy()
    ob = b.solve_kin(kin, 5e-5).copy()
    assert np.array_equal(oa, ob)


# ---------------------------------------------------------------- thrust films

def _thrust_film(tol=1e-7, cavitation="two-phase", n_phi=12, n_r=8):
    """The grooved taper-land bench pad of scripts/bench_thrust.py (8 pads, fed grooves at
    3 bar), one film of the double-acting bearing."""
    from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm
    d = np.radians
    geo = ThrustPadGeometry(8, 6e-3, 12e-3, d(9), 100e-6, d(27), 20e-6, d(9),
                            feed_width=d(4.5), feed_radii=(6e-3, 8e-3))
    return ThrustFilm(geo, eh.DEFAULT_OIL, clearance=15e-6, n_phi=n_phi, n_r=n_r,
                      supply_pressure=3e5, temperature=380.0, radial="nodes",
                      cavitation=cavitation, tol=tol)


def _thrust_transient(f, n=40, held=False):
    """Loads (F_z, M_x, M_y) per step along a precessing tilt with an axial oscillation
    (bench_thrust's transient, 0.126 rad per step); ``held``: each step also solves a
    difference trial started from the step's solve (hold_start), as the elements' Newton
    evaluations do, before the step's state is solved again and committed."""
    om = 15708.0
    dt = 0.126 / om
    z0, tau = 13e-6, 2e-5
    out = []
    for k in range(n):
        a = 0.126 * k
        kin = f.kinematics(z=z0 * (1 + 0.05 * np.sin(a)), tilt_x=tau * np.cos(a),
                           tilt_y=tau * np.sin(a), vz=0.05 * z0 * om * np.cos(a),
                           wx=-tau * om * np.sin(a), wy=tau * om * np.cos(a),
                           omega_runner=om)
        f.solve_kin(kin, dt)
        if held:
            f.hold_start()
            k2 = kin.copy()
            k2[0] += 1e-9
            f.solve_kin(k2, dt)
            assert f.out[K_STATUS] == 1.0
            f.release_start()
            f.solve_kin(kin, dt)
        assert f.out[K_STATUS] == 1.0
        out.append(f.out[0:3].copy())
        f.commit()
    return np.array(out)


K_STATUS = 12   # kernels.thrust_film.OUT_STATUS


def test_two_phase_thrust_films_default_to_direct_newton():
    f = _thrust_film()
    assert f.direct
    assert f._ext[11] == 1.0        # held starts too (film_solve.solve_film)
    assert not _thrust_film(cavitation="half-sommerfeld").direct
    j = eh.JournalFilm(eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6),
                       n_circ=24, n_axial=6)
    j.direct = True
    assert j._ext[11] == 0.0        # a journal film's held starts stay with the sweeps
    from exudyn_hydro.kernels import thrust_film as TK
    assert TK.OUT_STATUS == K_STATUS


@pytest.mark.parametrize("held", [False, True])
def test_direct_thrust_film_agrees_with_the_line_sweeps(held):
    """Along the transient, direct Newton (chord steps on kept factors; with ``held`` also
    for the held starts) and the line-multigrid solver give the same loads to the
    tolerance's accuracy against a tight reference."""
    fd = _thrust_film()
    fm = _thrust_film()
    fm.direct = False
    ref = _thrust_film(tol=1e-11)
    ref.direct = False
    Ld = _thrust_transient(fd, held=held)
    Lm = _thrust_transient(fm, held=held)
    Lr = _thrust_transient(ref)
    for col in range(3):
        scale = np.abs(Lr[:, col]).max()
        # measured 5e-8 (direct) and 2e-8 (line sweeps) of the scale at tol 1e-7
        assert np.abs(Ld[:, col] - Lr[:, col]).max() < 5e-7 * scale
        assert np.abs(Lm[:, col] - Lr[:, col]).max() < 5e-7 * scale


def test_direct_thrust_checkpoint_keeps_the_factors():
    a = _thrust_film()
    _thrust_transient(a, n=12)
    b = _thrust_film()
    b.set_state(a.get_state())
    kin = a.kinematics(z=12e-6, tilt_x=1e-5, omega_runner=15708.0)
    oa = a.solve_kin(kin, 8e-6).copy()
    ob = b.solve_kin(kin, 8e-6).copy()
    assert np.array_equal(oa, ob)


def _transient_iterations(f, n=40):
    its = []
    om = 15708.0
    for k in range(n):
        a = 0.126 * k
        kin = f.kinematics(z=13e-6 * (1 + 0.05 * np.sin(a)), tilt_x=2e-5 * np.cos(a),
                           tilt_y=2e-5 * np.sin(a), vz=0.05 * 13e-6 * om * np.cos(a),
                           wx=-2e-5 * om * np.sin(a), wy=2e-5 * om * np.cos(a),
                           omega_runner=om)
        f.solve_kin(kin, 0.126 / om)
        assert f.out[K_STATUS] == 1.0
        its.append(f.out[9])
        f.commit()
    return np.array(its[8:])      # after the history has filled


def test_two_phase_thrust_films_warm_start_cubic():
    """Two-phase thrust films extrapolate their filled cells cubically by default (journal
    films quadratically): along the transient the cubic start is nearer, and the solves
    take fewer iterations than from the quadratic one (measured 3.47 against 4.06 per
    solve)."""
    f = _thrust_film()
    assert f._default_order == 3
    j = eh.JournalFilm(eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6),
                       n_circ=24, n_axial=6)
    assert j._default_order == 2
    assert _thrust_film(cavitation="jfo")._default_order == 2
    q = _thrust_film()
    q.extrapolate = 2
    cubic = _transient_iterations(f)
    quadratic = _transient_iterations(q)
    assert cubic.mean() < quadratic.mean() - 0.3
