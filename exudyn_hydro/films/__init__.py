"""Film solvers: grids, supply features, warm start and commit around the numba kernels."""
from .supply import FeedHole, AxialGroove, CircumferentialGroove
from .journal import JournalGeometry, JournalFilm, JournalResult, FilmConvergenceError

__all__ = ["FeedHole", "AxialGroove", "CircumferentialGroove", "JournalGeometry",
           "JournalFilm", "JournalResult", "FilmConvergenceError"]
