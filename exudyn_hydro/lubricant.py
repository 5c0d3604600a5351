"""Lubricant properties as SI functions of temperature, and the two-phase gas parameters.

All temperatures are absolute (K), pressures absolute (Pa) unless a name says ``gauge``.

Default oil
-----------
The defaults describe a typical SAE 5W-30 turbocharger/engine oil. They are representative
data-sheet values, not one product:

* kinematic viscosity 64 mm^2/s at 40 degC and 10.9 mm^2/s at 100 degC (the middle of the
  SAE J300 "30" grade, KV100 9.3-12.5 mm^2/s), low-shear dynamic viscosity about 4.6 mPa s at
  150 degC; the Vogel law below passes through these three points exactly;
* density 850 kg/m^3 at 15 degC with a volumetric expansion of 6.5e-4 1/K (typical of
  mineral and PAO-based engine oils);
* specific heat and thermal conductivity from Cragoe's correlations for petroleum oils
  (C. S. Cragoe, "Thermal properties of petroleum products", US Bureau of Standards,
  Misc. Publ. 97, 1929): c_p = (1685 + 3.39 T_C) / sqrt(s) J/(kg K) and
  lambda = 0.1167 (1 - 5.4e-4 T_C) / s W/(m K), with s the specific gravity at 15 degC;
* two-phase parameters: Bunsen coefficient alpha_B = 0.085, the middle of the 0.08-0.09 that
  the paper (Lubricants 2021, 9, 44, section 2.3) gives for ISO VG 32-220 oils; reference
  bubble content r0 = 0 (no undissolved gas at the reference state), reference pressure
  p0 = 1e5 Pa (ambient) and reference temperature T0 = 353.15 K (80 degC supply).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .kernels.two_phase import fraction as _fraction_kernel
from ._checks import check_positive as _check_positive


@dataclass(frozen=True)
class Lubricant:
    """Temperature-dependent oil properties and two-phase parameters (SI units).

    Parameters
    ----------
    vogel_a : float
        Vogel factor a (Pa s) in eta(T) = a exp(b / (T - c)).
    vogel_b : float
        Vogel exponent b (K).
    vogel_c : float
        Vogel temperature c (K); the law is valid for T > c.
    density_ref : float
        Density (kg/m^3) at ``temperature_ref``.
    temperature_ref : float
        Reference temperature of the density (K).
    expansion : float
        Volumetric thermal expansion coefficient (1/K).
    alpha_b : float
        Bunsen solubility coefficient (dimensionless), 0 <= alpha_b < 1.
    r0 : float
        Reference bubble content V_B/V_oil at (p0, T0) (dimensionless), >= 0.
    p0 : float
        Reference (absolute) pressure of the two-phase model (Pa).
    T0 : float
        Reference temperature of the two-phase model (K).
    """

    vogel_a: float = 7.422189543e-4
    vogel_b: float = 349.8213108
    vogel_c: float = 231.3795892
    density_ref: float = 850.0
    temperature_ref: float = 288.15
    expansion: float = 6.5e-4
    alpha_b: float = 0.085
    r0: float = 0.0
    p0: float = 1.0e5
    T0: float = 353.15
    #: Constant viscosity (Pa s) overriding the Vogel law when > 0 (iso-viscous cases).
    eta_const: float = 0.0

    def __post_init__(self):
        _check_positive("density_ref", self.density_ref, "kg/m^3")
        _check_positive("temperature_ref", self.temperature_ref, "K")
        _check_positive("p0", self.p0, "Pa")
        _check_positive("T0", self.T0, "K")
        if self.eta_const <= 0:
            _check_positive("vogel_a", self.vogel_a, "Pa s")
            if not np.isfinite(self.vogel_b) or not np.isfinite(self.vogel_c):
                raise ValueError("vogel_b and vogel_c must be finite (K)")
        if not (0.0 <= self.alpha_b < 1.0):
            raise ValueError(f"alpha_b must lie in [0, 1), got {self.alpha_b!r}")
        if not (np.isfinite(self.r0) and self.r0 >= 0.0):
            raise ValueError(f"r0 must be a finite number >= 0, got {self.r0!r}")
        if not (np.isfinite(self.expansion) and 0.0 <= self.expansion < 1e-2):
            raise ValueError(f"expansion must lie in [0, 1e-2) 1/K, got {self.expansion!r}")

    # ------------------------------------------------------------------ constructors
    @classmethod
    def isoviscous(cls, viscosity, density, **two_phase):
        """Constant-property lubricant: ``viscosity`` (Pa s) and ``density`` (kg/m^3).

        Keyword arguments ``alpha_b``, ``r0``, ``p0``, ``T0`` set the two-phase parameters.
        """
        _check_positive("viscosity", viscosity, "Pa s")
        _check_positive("density", density, "kg/m^3")
        return cls(eta_const=float(viscosity), density_ref=float(density), expansion=0.0,
                   **two_phase)

    def with_two_phase(self, **kw):
        """Copy with other two-phase parameters (``alpha_b``, ``r0``, ``p0``, ``T0``)."""
        return replace(self, **kw)

    # ------------------------------------------------------------------ properties
    def _temperature(self, T):
        T = np.asarray(T, dtype=float)
        if not np.all(np.isfinite(T)) or np.any(T <= 0):
            raise ValueError("temperature must be finite and > 0 K")
        return T

    def viscosity(self, T):
        """Dynamic viscosity (Pa s) at temperature ``T`` (K), Vogel law."""
        T = self._temperature(T)
        if self.eta_const > 0:
            return np.full_like(T, self.eta_const) if T.ndim else float(self.eta_const)
        if np.any(T <= self.vogel_c + 1.0):
            raise ValueError(f"temperature must exceed the Vogel temperature vogel_c = "
                             f"{self.vogel_c:.1f} K")
        eta = self.vogel_a * np.exp(self.vogel_b / (T - self.vogel_c))
        return float(eta) if eta.ndim == 0 else eta

    def density(self, T):
        """Density (kg/m^3) at temperature ``T`` (K), linear volumetric expansion."""
        T = self._temperature(T)
        rho = self.density_ref * (1.0 - self.expansion * (T - self.temperature_ref))
        return float(rho) if np.ndim(rho) == 0 else rho

    def _specific_gravity(self):
        return self.density_ref * (1.0 - self.expansion * (288.15 - self.temperature_ref)) / 999.0

    def heat_capacity(self, T):
        """Specific heat capacity (J/(kg K)) at ``T`` (K), Cragoe's correlation."""
        T = self._temperature(T)
        cp = (1685.0 + 3.39 * (T - 273.15)) / math.sqrt(self._specific_gravity())
        return float(cp) if np.ndim(cp) == 0 else cp

    def conductivity(self, T):
        """Thermal conductivity (W/(m K)) at ``T`` (K), Cragoe's correlation."""
        T = self._temperature(T)
        lam = 0.1167 * (1.0 - 5.4e-4 * (T - 273.15)) / self._specific_gravity()
        return float(lam) if np.ndim(lam) == 0 else lam

    def saturation_pressure(self, T=None):
        """Absolute pressure (Pa) above which all gas is dissolved (F = 1), eq. (19) with r = 0."""
        T = self.T0 if T is None else T
        if self.alpha_b == 0.0:
            return math.inf
        return (self.r0 + self.alpha_b) * self.p0 * (T / self.T0) / self.alpha_b

    def fraction(self, p, T=None):
        """Lubricant fraction F(p, T) of the two-phase model, eq. (20), capped at 1.

        ``p`` absolute pressure (Pa), ``T`` temperature (K, default T0).
        """
        T = self.T0 if T is None else T
        p_arr, T_arr = np.broadcast_arrays(np.asarray(p, float), np.asarray(T, float))
        out = np.empty(p_arr.shape)
        flat_p, flat_T, flat_o = p_arr.ravel(), T_arr.ravel(), out.ravel()
        for k in range(flat_p.size):
            flat_o[k] = _fraction_kernel(flat_p[k], flat_T[k], self.r0, self.alpha_b,
                                         self.p0, self.T0)
        return float(out) if out.ndim == 0 else out


#: The documented default: a typical SAE 5W-30 turbocharger oil (see the module docstring).
DEFAULT_OIL = Lubricant()
