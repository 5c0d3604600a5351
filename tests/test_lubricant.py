"""Lubricant property laws and their input checks."""
import math

import numpy as np
import pytest

import exudyn_hydro as eh


def test_default_oil_viscosity_points():
    """The Vogel law passes through the documented data-sheet points (module docstring)."""
    oil = eh.DEFAULT_OIL
    rho = lambda Tc: 850.0 * (1 - 6.5e-4 * (Tc - 15.0))
    assert oil.viscosity(313.15) == pytest.approx(64e-6 * rho(40.0), rel=1e-6)
    assert oil.viscosity(373.15) == pytest.approx(10.9e-6 * rho(100.0), rel=1e-6)
    assert oil.viscosity(423.15) == pytest.approx(4.6e-3, rel=1e-6)
    T = np.linspace(300, 420, 7)
    assert np.all(np.diff(oil.viscosity(T)) < 0)


def test_density_heat_capacity_conductivity():
    oil = eh.DEFAULT_OIL
    assert oil.density(288.15) == pytest.approx(850.0)
    assert oil.density(388.15) == pytest.approx(850.0 * (1 - 6.5e-4 * 100))
    s = 850.0 / 999.0
    # Cragoe (1929) at 100 degC
    assert oil.heat_capacity(373.15) == pytest.approx((1685 + 339) / math.sqrt(s), rel=1e-9)
    assert oil.conductivity(373.15) == pytest.approx(0.1167 * (1 - 0.054) / s, rel=1e-9)
    # typical engine-oil magnitudes: c_p ~ 2 kJ/(kg K), lambda ~ 0.13 W/(m K)
    assert 1.8e3 < oil.heat_capacity(353.15) < 2.4e3
    assert 0.11 < oil.conductivity(353.15) < 0.15


@pytest.mark.parametrize("kw, name", [
    (dict(alpha_b=1.2), "alpha_b"), (dict(r0=-0.1), "r0"), (dict(p0=0.0), "p0"),
    (dict(T0=-3.0), "T0"), (dict(density_ref=-1.0), "density_ref"),
])
def test_bad_lubricant_parameters(kw, name):
    with pytest.raises(ValueError, match=name):
        eh.Lubricant(**kw)


def test_bad_temperature():
    with pytest.raises(ValueError, match="temperature"):
        eh.DEFAULT_OIL.viscosity(float("nan"))
    with pytest.raises(ValueError, match="Vogel"):
        eh.DEFAULT_OIL.viscosity(200.0)
    with pytest.raises(ValueError, match="viscosity"):
        eh.Lubricant.isoviscous(0.0, 850.0)
