"""Warm start of trial solves: time extrapolation from the accepted fields.

* ``extrapolation_weights`` is Lagrange extrapolation: polynomials of its order are
  reproduced exactly at uneven steps (an independent check: the polynomial's own value),
  and it falls back to a lower order where the steps are too uneven or the history short.
* The cubic start of the full-film models is gated by the third difference: on a smooth
  orbit at 0.03 rad per step it needs fewer iterations than the quadratic, and at 1e-3
  rad (the difference is solve noise) it is the quadratic, bit for bit.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.films._base import extrapolation_weights

from orbits import whirl_orbit


def _extrapolate(weights, f):
    c1, c2, c3 = weights
    return f[0] + c1 * (f[0] - f[1]) + c2 * (f[1] - f[2]) + c3 * (f[2] - f[3])


@pytest.mark.parametrize("order", [1, 2, 3])
def test_weights_reproduce_polynomials_of_their_order(order):
    rng = np.random.default_rng(order)
    for _ in range(20):
        h = rng.uniform(0.8, 1.5, 3) * 1e-4       # neighbours within 2x
        dt = rng.uniform(0.8, 1.5) * h[0]
        t = np.array([0.0, -h[0], -h[0] - h[1], -h.sum()])
        coef = rng.normal(size=order + 1)
        poly = np.polynomial.Polynomial(coef * (1e4 ** np.arange(order + 1)))
        w = extrapolation_weights(order, 10, dt, *h)
        assert _extrapolate(w, poly(t)) == pytest.approx(poly(dt), rel=1e-9, abs=1e-9)
        if order < 3:       # and not the next order: the test can tell them apart
            bad = np.polynomial.Polynomial(np.r_[coef, 1.0] * (1e4 ** np.arange(order + 2)))
            assert abs(_extrapolate(w, bad(t)) - bad(dt)) > 1e-6


def test_weights_fall_back():
    inf = float("inf")
    assert extrapolation_weights(3, 10, 1.0, 1.0, 1.0, 1.0) == (3.0, -3.0, 1.0)
    assert extrapolation_weights(3, 3, 1.0, 1.0, 1.0, 1.0) == pytest.approx((2.0, -1.0, 0.0))
    assert extrapolation_weights(3, 10, 1.0, 1.0, 1.0, 5.0) == pytest.approx((2.0, -1.0, 0.0))
    assert extrapolation_weights(3, 10, 1.0, 1.0, 5.0, 1.0) == pytest.approx((1.0, 0.0, 0.0))
    assert extrapolation_weights(3, 10, 3.0, 1.0, 1.0, 1.0) == (0.0, 0.0, 0.0)
    assert extrapolation_weights(3, 10, inf, 1.0, 1.0, 1.0) == (0.0, 0.0, 0.0)
    assert extrapolation_weights(0, 10, 1.0, 1.0, 1.0, 1.0) == (0.0, 0.0, 0.0)


def _orbit_iterations(extrapolate, step, n=40):
    lub = eh.Lubricant.isoviscous(0.015, 850.0)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    f = eh.JournalFilm(geo, lub, n_circ=48, n_axial=12, cavitation="half-sommerfeld",
                       supply=(groove,))
    f.separable = False     # the iterative solver (CG solves this separable film at once)
    f.tolerance = 1e-7
    f.extrapolate = extrapolate
    its, outs = whirl_orbit(f, step, n)
    return its[10:], outs


def test_cubic_start_gated_by_the_third_difference():
    it2, _ = _orbit_iterations(2, 0.03)
    it3, _ = _orbit_iterations(3, 0.03)
    assert it3.mean() < 0.85 * it2.mean(), (it3.mean(), it2.mean())
    _, o2 = _orbit_iterations(2, 1e-3)
    _, o3 = _orbit_iterations(3, 1e-3)
    assert np.array_equal(o2, o3)       # gated off: the quadratic start
    _, od = _orbit_iterations(True, 0.03)
    _, o3 = _orbit_iterations(3, 0.03)
    assert np.array_equal(od, o3)       # the full-film default is the gated cubic


def test_moved_start_is_the_first_order_carry():
    """extrapolation.moved_start: base + sum_k (kin_k - kin_from_k) dp/dk_k over the known
    entries, formed here with numpy; a cell that would reach zero absolute pressure
    keeps the base value; an unmoved state returns the base itself."""
    from exudyn_hydro.kernels.extrapolation import moved_start
    rng = np.random.default_rng(3)
    base = 1e5 + 1e5 * rng.random((6, 5))
    sens = rng.normal(size=(4, 6, 5)) * 1e10
    known = np.array([True, False, True, True])
    kin_from = rng.normal(size=4) * 1e-6
    kin = kin_from + np.array([2e-7, 5e-7, -1e-7, 0.0])
    sens[2, 3, 1] = 5e16             # this cell would go below zero: it keeps the base
    ref = base + sum((kin[k] - kin_from[k]) * sens[k] for k in range(4) if known[k])
    assert ref[3, 1] < 0.0
    ref[3, 1] = base[3, 1]
    start = np.zeros_like(base)
    dk = np.zeros(4)
    moved_start(base, start, sens, known, kin, kin_from, dk)
    np.testing.assert_allclose(start, ref, rtol=1e-14)
    assert dk[1] == 0.0 and dk[0] == pytest.approx(2e-7, rel=1e-9)
    moved_start(base, start, sens, known, kin_from, kin_from, dk)
    np.testing.assert_array_equal(start, base)
