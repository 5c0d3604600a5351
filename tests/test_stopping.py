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
