"""Two-phase lubricant fraction F(p, T) of paper eq. (20), including the cap at 1."""

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.kernels.two_phase import fraction, fraction_and_slope


def eq20(p, T, r0, a, p0, T0):
    """Eq. (20) written out by hand, without the cap."""
    return p / ((r0 + a) * p0 * T / T0 + (1 - a) * p)


@pytest.mark.parametrize("p, r0, expected", [
    # values computed outside the project (shared/PHYSICS_NOTES.md), T = T0, p0 = 1e5, alpha_B = 0.08
    (5e4, 0.0, 0.925926), (1e4, 0.0, 0.581395), (1e3, 0.0, 0.112108),
    (1e5, 0.05, 0.952381), (1e4, 0.05, 0.450450),
])
def test_fraction_published_points(p, r0, expected):
    assert fraction(p, 300.0, r0, 0.08, 1e5, 300.0) == pytest.approx(expected, abs=1e-6)


def test_fraction_reference_state_and_cap():
    # F(p0, T0) = 1 / (1 + r0) follows from eq. (11) with r = r0
    assert fraction(1e5, 350.0, 0.05, 0.08, 1e5, 350.0) == pytest.approx(1 / 1.05, rel=1e-12)
    # above the saturation pressure eq. (20) exceeds 1; the model caps it
    p_sat = (0.05 + 0.08) * 1e5 / 0.08
    assert eq20(2 * p_sat, 350.0, 0.05, 0.08, 1e5, 350.0) > 1.0
    assert fraction(2 * p_sat, 350.0, 0.05, 0.08, 1e5, 350.0) == 1.0
    assert fraction(0.999 * p_sat, 350.0, 0.05, 0.08, 1e5, 350.0) < 1.0
    lub = eh.Lubricant.isoviscous(0.01, 850.0, alpha_b=0.08, r0=0.05, p0=1e5, T0=350.0)
    assert lub.saturation_pressure() == pytest.approx(p_sat, rel=1e-12)
    assert fraction(0.0, 350.0, 0.05, 0.08, 1e5, 350.0) == 0.0


def test_fraction_temperature_dependence():
    # heating at constant pressure releases gas: F falls with T (eq. (20), T in the denominator)
    T0 = 350.0
    f_cold = fraction(3e4, T0, 0.0, 0.08, 1e5, T0)
    f_hot = fraction(3e4, T0 + 30.0, 0.0, 0.08, 1e5, T0)
    assert f_hot < f_cold
    assert f_hot == pytest.approx(eq20(3e4, T0 + 30.0, 0.0, 0.08, 1e5, T0), rel=1e-12)


def test_fraction_slope_matches_difference_quotient():
    for p in (2e3, 3e4, 9e4):
        F, s = fraction_and_slope(p, 320.0, 0.02, 0.085, 1e5, 330.0)
        d = 1e-3
        num = (fraction(p + d, 320.0, 0.02, 0.085, 1e5, 330.0)
               - fraction(p - d, 320.0, 0.02, 0.085, 1e5, 330.0)) / (2 * d)
        assert s == pytest.approx(num, rel=1e-6)
    assert fraction_and_slope(1e7, 320.0, 0.02, 0.085, 1e5, 330.0) == (1.0, 0.0)


def test_lubricant_vectorised_fraction():
    lub = eh.Lubricant.isoviscous(0.01, 850.0, alpha_b=0.08, r0=0.0, p0=1e5, T0=300.0)
    p = np.array([5e4, 1e4, 1e3])
    assert np.allclose(lub.fraction(p), [0.925926, 0.581395, 0.112108], atol=1e-6)
