"""The tolerance bounds the error a warm-started iterative solve leaves.

The line-multigrid (two-phase; full film without the CG) and complementarity (JFO)
solves stop when the largest relative pressure update falls below the tolerance: the
update of an iteration is about the error of the iterate before it, so the one returned
is better than the tolerance. Along a whirl orbit each solve is compared with a solve
of the same step from the same accepted history at 1e-13: the error, relative to the
pressure span, must stay below the tolerance. It can fail: stopping instead when the
error estimated from the contraction of the last two updates, d_k q / (1 - q), was below
the tolerance (session 11) left 2e-7 (two-phase), 7.6e-7 (JFO: its test runs after the
point sweep, mid-iteration) and 1.5e-7 (full film) here, measured 3.1e-8, 6.9e-8 and
2.8e-8 with the update test.
"""
import numpy as np
import pytest

from exudyn_hydro.kernels.reynolds import pressure_span

from orbits import grooved_film, orbit_steps

TOL = 1e-7


@pytest.mark.parametrize("model", ["two-phase", "jfo", "half-sommerfeld"])
def test_tolerance_bounds_the_error_left(model):
    f = grooved_film(model, 32, 8)
    f.separable = False     # the line multigrid (the CG stops on its own error bound)
    worst = 0.0
    for k, (kin, dt) in enumerate(orbit_steps(f, 0.03, 40)):
        if k >= 10:
            f.tolerance = 1e-13
            f.solve_kin(kin, dt)
            ref = f._p.copy()
        f.tolerance = TOL
        f.solve_kin(kin, dt)
        if k >= 10:
            worst = max(worst, np.abs(f._p - ref).max() / pressure_span(ref, 1.0))
        f.commit()
    assert worst < TOL, worst


def test_solve_tolerance_serves_one_solve():
    """``solve_tolerance`` loosens the next solve only: that solve's error is within the
    loose tolerance and its iterations fewer; the solve after it is back at the film's
    own tolerance (the same field as a solve that was never loosened), and the film's
    iteration count (``iterations_total``) adds up the solves' own counts."""
    f = grooved_film("two-phase", 32, 8)
    steps = list(orbit_steps(f, 0.03, 12))
    for kin, dt in steps[:10]:
        f.tolerance = TOL
        f.solve_kin(kin, dt)
        f.commit()
    kin, dt = steps[10]
    f.solve_kin(kin, dt)
    tight, n_tight = f._p.copy(), int(f.out[f._OUT_ITER])
    n0 = f.iterations_total
    f.solve_tolerance(1e-4)
    f.solve_kin(kin, dt)
    loose, n_loose = f._p.copy(), int(f.out[f._OUT_ITER])
    f.solve_kin(kin, dt)
    again = int(f.out[f._OUT_ITER])
    assert n_loose < n_tight
    assert np.abs(loose - tight).max() < 1e-4 * pressure_span(tight, 1.0)
    np.testing.assert_array_equal(f._p, tight)
    assert f.iterations_total - n0 == n_loose + again
