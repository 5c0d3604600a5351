"""exudyn_hydro: online hydrodynamic bearing films for Exudyn rotor models.

Layers: ``kernels`` (numba, one equation each) -> ``films`` (solvers: grids, iteration,
warm start, commit) -> ``elements`` (Exudyn glue) ; ``post`` reads result files.
"""
from .lubricant import Lubricant, DEFAULT_OIL
from .constants import Cavitation, CAVITATION_MODELS
from .films import (JournalGeometry, JournalFilm, JournalResult, FeedHole, AxialGroove,
                    CircumferentialGroove, FilmConvergenceError, ThrustPadGeometry, ThrustFilm,
                    ThrustResult, DoubleActingThrustBearing, operating_point,
                    OperatingPoint, rigid_rotor_stability, RigidRotorStability)

__version__ = "0.1.0"
__all__ = ["Lubricant", "DEFAULT_OIL", "Cavitation", "CAVITATION_MODELS", "JournalGeometry",
           "JournalFilm", "JournalResult", "FeedHole", "AxialGroove", "CircumferentialGroove",
           "FilmConvergenceError", "ThrustPadGeometry", "ThrustFilm", "ThrustResult",
           "DoubleActingThrustBearing", "operating_point", "OperatingPoint",
           "rigid_rotor_stability", "RigidRotorStability"]
