"""Bad input gives a ValueError naming the parameter before any solve; closing gaps are contact."""
import math

import numpy as np
import pytest

import exudyn_hydro as eh

LUB = eh.Lubricant.isoviscous(0.01, 850.0)


@pytest.mark.parametrize("kw, name", [
    (dict(radius=-0.01, length=0.01, clearance=1e-5), "radius"),
    (dict(radius=0.01, length=0.0, clearance=1e-5), "length"),
    (dict(radius=0.01, length=0.01, clearance=-1e-5), "clearance"),
    (dict(radius=0.01, length=0.01, clearance=float("nan")), "clearance"),
    (dict(radius=0.01, length=0.01, clearance=1e-5, preload=1.0), "preload"),
    (dict(radius=0.01, length=0.01, clearance=1e-5, n_lobes=0), "n_lobes"),
])
def test_bad_geometry(kw, name):
    with pytest.raises(ValueError, match=name):
        eh.JournalGeometry(**kw)


def test_bad_grid_model_and_features():
    g = eh.JournalGeometry(radius=0.01, length=0.01, clearance=1e-5)
    with pytest.raises(ValueError, match="n_circ"):
        eh.JournalFilm(g, LUB, n_circ=4)
    with pytest.raises(ValueError, match="n_axial"):
        eh.JournalFilm(g, LUB, n_axial=1)
    with pytest.raises(ValueError, match="cavitation"):
        eh.JournalFilm(g, LUB, cavitation="half-sommerfield")
    with pytest.raises(ValueError, match="too coarse"):
        eh.JournalFilm(g, LUB, n_circ=16, n_axial=4,
                       supply=(eh.FeedHole(angle=0.1, diameter=0.5e-3),))
    with pytest.raises(ValueError, match="viscosity"):
        eh.Lubricant.isoviscous(-0.01, 850.0)


def test_nan_kinematics_rejected_before_solve():
    g = eh.JournalGeometry(radius=0.01, length=0.01, clearance=1e-5)
    f = eh.JournalFilm(g, LUB, n_circ=16, n_axial=4, cavitation="half-sommerfeld")
    with pytest.raises(ValueError, match="vx"):
        f.solve(ex=1e-6, vx=float("nan"), omega_journal=100.0)
    with pytest.raises(ValueError, match="ey"):
        f.solve_kin(f.kinematics(ex=1e-6, ey=float("inf"), omega_journal=100.0))
    with pytest.raises(ValueError, match="unknown"):
        f.solve(eccentricity=0.5)


@pytest.mark.parametrize("model", ["half-sommerfeld", "two-phase", "jfo"])
def test_closing_gap_is_contact_not_error(model):
    g = eh.JournalGeometry(radius=0.01, length=0.01, clearance=1e-5)
    f = eh.JournalFilm(g, LUB, n_circ=32, n_axial=8, cavitation=model, on_fail="flag",
                       supply=(eh.AxialGroove(angle=math.pi / 2, width=0.4, pressure=1e5),))
    r = f.solve(ex=1.2e-5, omega_journal=500.0)   # 20 % overlap
    assert r.contact
    assert r.h_min == pytest.approx(-2e-6, rel=1e-6)
    assert np.all(np.isfinite(r.force)) and np.all(r.gap >= f.h_floor)


def test_non_convergence_raises_with_residual():
    g = eh.JournalGeometry(radius=0.01, length=0.01, clearance=1e-5)
    f = eh.JournalFilm(g, LUB, n_circ=32, n_axial=8, cavitation="half-sommerfeld", max_iter=2)
    f.separable = False
    with pytest.raises(eh.FilmConvergenceError, match="residual") as e:
        f.solve(ex=5e-6, omega_journal=500.0)
    assert e.value.iterations == 2 and np.isfinite(e.value.residual)
    f = eh.JournalFilm(g, LUB, n_circ=32, n_axial=8, cavitation="half-sommerfeld", max_iter=2,
                       on_fail="flag")
    f.separable = False
    r = f.solve(ex=5e-6, omega_journal=500.0)
    assert not r.converged and np.all(np.isfinite(r.force))
    # conjugate gradients that do not converge hand over to the multigrid solver, which
    # has max_iter of its own: a tilted film (not separable) in one iteration of each
    f = eh.JournalFilm(g, LUB, n_circ=32, n_axial=8, cavitation="half-sommerfeld", max_iter=1)
    assert f.separable
    with pytest.raises(eh.FilmConvergenceError, match="residual") as e:
        f.solve(ex=5e-6, phi_x=5e-4, omega_journal=500.0)
    assert e.value.iterations == 2 and np.isfinite(e.value.residual)


@pytest.mark.parametrize("where", [(0, 0), (5, 3)])
@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
def test_diverged_field_has_no_span(bad, where):
    """The relative update of a solve is its update over pressure_span: a field holding
    inf or NaN must give NaN (no convergence test accepts it), not inf (update / inf = 0
    would pass as converged) nor a finite span that skips the NaN cell."""
    from exudyn_hydro.kernels.reynolds import pressure_span
    p = np.full((8, 4), 1e5)
    p[2, 1] = 3e5
    assert pressure_span(p, 1.0) == pytest.approx(2e5)
    p[where] = bad
    assert math.isnan(pressure_span(p, 1.0))


def test_two_phase_restarts_a_stalled_solve_with_less_relaxation():
    """A two-phase relaxation that does not converge (1.9: the line-Newton steps overshoot
    at the saturation kink) is detected and the solve restarts from the same warm start
    with half the relaxation (kernels/film_solve.py): same answer, more iterations."""
    lub = eh.Lubricant.isoviscous(0.01, 850.0, alpha_b=0.085, r0=0.01, p0=1e5, T0=353.15)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=20e-6)
    ref = eh.JournalFilm(geo, lub, n_circ=64, n_axial=16, cavitation="two-phase")
    r0 = ref.solve(ex=12e-6, ey=-6e-6, omega_journal=2000.0)
    bad = eh.JournalFilm(geo, lub, n_circ=64, n_axial=16, cavitation="two-phase")
    bad._prm[9] = 1.9               # the two-phase relaxation (constants.OMEGA_TWO_PHASE)
    r1 = bad.solve(ex=12e-6, ey=-6e-6, omega_journal=2000.0)
    assert r1.iterations > r0.iterations + 100
    np.testing.assert_allclose(r1.force, r0.force, rtol=1e-7)
    assert r1.fraction_min == pytest.approx(r0.fraction_min, abs=1e-7)
