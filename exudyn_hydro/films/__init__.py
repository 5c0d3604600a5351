"""Film solvers: grids, supply features, warm start and commit around the numba kernels."""
from .supply import FeedHole, AxialGroove, CircumferentialGroove
from .journal import JournalGeometry, JournalFilm, JournalResult, FilmConvergenceError
from .analysis import (operating_point, OperatingPoint, rigid_rotor_stability,
                       stability_from_coefficients, RigidRotorStability)
from .thrust import (ThrustPadGeometry, ThrustFilm, ThrustResult, DoubleActingThrustBearing,
                     DoubleActingResult)

__all__ = ["FeedHole", "AxialGroove", "CircumferentialGroove", "JournalGeometry",
           "JournalFilm", "JournalResult", "FilmConvergenceError", "ThrustPadGeometry", "ThrustFilm",
           "ThrustResult", "DoubleActingThrustBearing", "DoubleActingResult",
           "operating_point", "OperatingPoint", "rigid_rotor_stability",
           "stability_from_coefficients", "RigidRotorStability"]
