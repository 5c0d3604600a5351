"""Supply features held at supply pressure: feed holes and grooves.

Positions are given on the unrolled film surface: ``angle`` (rad) around the circumference
from the x axis towards y, ``z`` (m) along the axis from the centre plane. Pressures are
gauge (Pa above ambient).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _finite(name, v):
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class FeedHole:
    """Circular feed hole of ``diameter`` (m) at (``angle`` rad, ``z`` m), gauge ``pressure`` (Pa)."""

    angle: float
    z: float = 0.0
    diameter: float = 2e-3
    pressure: float = 3e5

    def __post_init__(self):
        for n in ("angle", "z", "pressure"):
            _finite(n, getattr(self, n))
        if not (np.isfinite(self.diameter) and self.diameter > 0):
            raise ValueError(f"FeedHole diameter must be > 0 m, got {self.diameter!r}")

    def cells(self, theta_c, z_c, radius):
        """Boolean mask of the cells whose centres lie in the hole."""
        s = radius * _wrap(theta_c[:, None] - self.angle)
        return s ** 2 + (z_c[None, :] - self.z) ** 2 <= (0.5 * self.diameter) ** 2


@dataclass(frozen=True)
class AxialGroove:
    """Axial groove centred at ``angle`` (rad), ``width`` (rad), from ``z_start`` to ``z_end`` (m).

    ``z_start``/``z_end`` default to the whole film length (a groove open at the edges).
    """

    angle: float
    width: float
    pressure: float = 3e5
    z_start: float = -math.inf
    z_end: float = math.inf

    def __post_init__(self):
        _finite("angle", self.angle)
        _finite("pressure", self.pressure)
        if not (0 < self.width < 2 * math.pi):
            raise ValueError(f"AxialGroove width must lie in (0, 2 pi) rad, got {self.width!r}")
        if not self.z_start < self.z_end:
            raise ValueError("AxialGroove needs z_start < z_end (m)")

    def cells(self, theta_c, z_c, radius):
        ang = np.abs(_wrap(theta_c[:, None] - self.angle)) <= 0.5 * self.width
        ax = (z_c[None, :] >= self.z_start) & (z_c[None, :] <= self.z_end)
        return ang & ax


@dataclass(frozen=True)
class CircumferentialGroove:
    """Circumferential groove at axial position ``z`` (m) of axial ``width`` (m)."""

    z: float
    width: float
    pressure: float = 3e5

    def __post_init__(self):
        _finite("z", self.z)
        _finite("pressure", self.pressure)
        if not (np.isfinite(self.width) and self.width > 0):
            raise ValueError(f"CircumferentialGroove width must be > 0 m, got {self.width!r}")

    def cells(self, theta_c, z_c, radius):
        ax = np.abs(z_c[None, :] - self.z) <= 0.5 * self.width
        return np.broadcast_to(ax, (theta_c.size, z_c.size)).copy()
