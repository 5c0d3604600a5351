"""Prescribed rotor speed profiles Omega(t) (rad/s), dOmega/dt (rad/s^2) and angle phi(t) (rad).

The shaft spins about +z (counter-clockwise seen from +z); ``angle`` is the rotation angle
of the shaft's body-fixed reference mark, phi(t) = phi0 + integral of Omega, which places the
unbalances. Every profile is a frozen dataclass with the same three methods and the flag
``is_constant`` (the rotor element folds a constant Omega * G into the damping matrix).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .._checks import check_number, check_positive

__all__ = ["ConstantSpeed", "LinearRunUp", "check_speed_profile"]


@dataclass(frozen=True)
class ConstantSpeed:
    """Omega(t) = ``speed`` (rad/s) for all t; ``angle0`` is phi at t = 0 (rad)."""

    speed: float
    angle0: float = 0.0

    def __post_init__(self):
        check_number("speed", self.speed, "rad/s")
        check_number("angle0", self.angle0, "rad")

    is_constant = True

    def omega(self, t):
        return float(self.speed)

    def acceleration(self, t):
        return 0.0

    def angle(self, t):
        return self.angle0 + self.speed * t


@dataclass(frozen=True)
class LinearRunUp:
    """Constant acceleration from ``start_speed`` to ``end_speed`` (rad/s) in ``duration`` (s).

    Omega = start_speed for t <= start_time, linear in [start_time, start_time + duration],
    end_speed afterwards; dOmega/dt (the right derivative: ``rate`` on
    [start_time, start_time + duration), 0 elsewhere) jumps at both ends (a step in the Omega-dot terms, which
    the implicit integrator takes without trouble). ``angle0`` is phi at t = 0 (rad).
    """

    start_speed: float
    end_speed: float
    duration: float
    start_time: float = 0.0
    angle0: float = 0.0

    def __post_init__(self):
        check_number("start_speed", self.start_speed, "rad/s")
        check_number("end_speed", self.end_speed, "rad/s")
        check_positive("duration", self.duration, "s")
        check_number("start_time", self.start_time, "s", lo=0.0)
        check_number("angle0", self.angle0, "rad")

    is_constant = False

    @property
    def rate(self):
        """dOmega/dt during the ramp (rad/s^2)."""
        return (self.end_speed - self.start_speed) / self.duration

    def omega(self, t):
        s = t - self.start_time
        if s <= 0.0:
            return float(self.start_speed)
        if s >= self.duration:
            return float(self.end_speed)
        return self.start_speed + self.rate * s

    def acceleration(self, t):
        s = t - self.start_time
        return self.rate if 0.0 <= s < self.duration else 0.0

    def angle(self, t):
        # phi0 + int_0^t Omega: before the ramp (if start_time > 0), on it, after it
        t0, w0 = self.start_time, self.start_speed
        if t <= t0:
            return self.angle0 + w0 * t
        s = min(t - t0, self.duration)
        a = self.angle0 + w0 * t0 + w0 * s + 0.5 * self.rate * s * s
        if t - t0 > self.duration:
            a += self.end_speed * (t - t0 - self.duration)
        return a


def check_speed_profile(profile, name="speedProfile"):
    """Require an object with omega/acceleration/angle giving finite numbers at t = 0."""
    for m in ("omega", "acceleration", "angle"):
        if not callable(getattr(profile, m, None)):
            raise ValueError(f"{name} must provide {m}(t) (e.g. ConstantSpeed, LinearRunUp), "
                             f"got {profile!r}")
        v = getattr(profile, m)(0.0)
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"{name}.{m}(0) must be a finite number, got {v!r}")
