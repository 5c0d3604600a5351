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
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.kernels.reynolds import pressure_span

C = 15e-6
TOL = 1e-7


def _film(model):
    lub = eh.Lubricant.isoviscous(0.015, 850.0, alpha_b=0.085, r0=0.0, p0=1e5, T0=353.15)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=C)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    f = eh.JournalFilm(geo, lub, n_circ=32, n_axial=8, cavitation=model, supply=(groove,))
    f.separable = False     # the line multigrid (the CG stops on its own error bound)
    return f


@pytest.mark.parametrize("model", ["two-phase", "jfo", "half-sommerfeld"])
def test_tolerance_bounds_the_error_left(model):
    f = _film(model)
    whirl, e, step = 1000.0, 0.5 * C, 0.03
    dt = step / whirl
    kin = f.kinematics(omega_journal=2000.0)
    worst = 0.0
    for k in range(40):
        a = step * k
        kin[0], kin[1] = e * math.cos(a), e * math.sin(a)
        kin[4], kin[5] = -e * whirl * math.sin(a), e * whirl * math.cos(a)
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
