"""Journal-film solver: a finite-volume Reynolds film with warm start and explicit commit.

Conventions (SI): theta from the bore's x axis towards y, z along the axis from the
centre plane; the journal (inner surface, "shaft") sits at (ex, ey) relative to the bore
(outer surface: housing, bushing or ring) and is tilted by (phi_x, phi_y) about the bore's
axes. Loads are those on the journal; the bore receives the opposite force and moment.
See ``exudyn_hydro.kernels.journal_gap`` for the gap formula.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import constants as C
from ..lubricant import Lubricant, DEFAULT_OIL
from ..kernels import journal_film as K
from ..kernels.journal_film import journal_step
from ..kernels.journal_gap import face_fluidity, journal_coefficients
from .supply import FeedHole, AxialGroove, CircumferentialGroove
from ._base import FilmHistory, FilmConvergenceError  # noqa: F401  (re-exported)
from .._checks import check_positive as _positive


@dataclass(frozen=True)
class JournalGeometry:
    """Geometry of a journal film.

    Parameters
    ----------
    radius : float
        Journal radius R (m).
    length : float
        Axial film length L (m).
    clearance : float
        Radial clearance c (m): for a plain bore the bore-journal radius difference; for a
        lobed bore the assembled (minimum, set-bore) clearance c_b at the lobe's preload
        point, so that a centred journal sees h_min = c.
    n_lobes : int
        Number of lobes (1 with ``preload`` 0 is a plain bore).
    preload : float
        Lobe preload m = e_p / c_l in [0, 1): the lobe clearance is c_l = c / (1 - m).
    lobe_offset : float
        Offset alpha in [0, 1]: position of the lobe's closest point as a fraction of its arc.
    lobe_start : float
        Angle (rad) where the first lobe begins.
    """

    radius: float
    length: float
    clearance: float
    n_lobes: int = 1
    preload: float = 0.0
    lobe_offset: float = 0.5
    lobe_start: float = 0.0

    def __post_init__(self):
        _positive("radius", self.radius, "m")
        _positive("length", self.length, "m")
        _positive("clearance", self.clearance, "m")
        if self.clearance >= 0.1 * self.radius:
            raise ValueError(f"clearance must be < 0.1 * radius (thin film), got "
                             f"{self.clearance!r} m for radius {self.radius!r} m")
        if int(self.n_lobes) != self.n_lobes or not (1 <= self.n_lobes <= 12):
            raise ValueError(f"n_lobes must be an integer in [1, 12], got {self.n_lobes!r}")
        if not (0.0 <= self.preload < 1.0):
            raise ValueError(f"preload must lie in [0, 1), got {self.preload!r}")
        if not (0.0 <= self.lobe_offset <= 1.0):
            raise ValueError(f"lobe_offset must lie in [0, 1], got {self.lobe_offset!r}")
        if not np.isfinite(self.lobe_start):
            raise ValueError("lobe_start must be finite (rad)")

    @property
    def lobe_clearance(self):
        """Machined lobe clearance c_l = c / (1 - m) (m)."""
        return self.clearance / (1.0 - self.preload)

    def vector(self, h_floor):
        c_l = self.lobe_clearance
        return np.array([self.radius, self.length, c_l, self.preload * c_l, self.n_lobes,
                         self.lobe_start, self.lobe_offset, h_floor], dtype=float)


@dataclass
class JournalResult:
    """Everything one solve returns (SI units); loads act on the journal."""

    force: np.ndarray          #: (Fx, Fy) on the journal (N)
    moment: np.ndarray         #: (Mx, My) on the journal about the bore centre (N m)
    torque_journal: float      #: friction torque on the journal about +z (N m)
    torque_bore: float         #: friction torque on the bore about +z (N m)
    flow_edges: np.ndarray     #: mass outflow through the z = -L/2 and z = +L/2 edges (kg/s)
    flow_supply: np.ndarray    #: mass flow fed in by each supply feature (kg/s)
    storage_rate: float        #: rate of change of the film mass (kg/s)
    balance_error: float       #: edges + storage - supply (kg/s), the discrete mass error
    h_min: float               #: smallest geometric gap (m); negative where surfaces overlap
    contact: bool              #: the gap fell below the film floor somewhere
    p_max: float               #: largest gauge pressure (Pa)
    fraction_min: float        #: smallest lubricant fraction (-)
    iterations: int
    update: float              #: last relative pressure update (-)
    residual: float            #: normalised mass residual (-)
    converged: bool
    pressure: np.ndarray = field(repr=False)   #: absolute pressure field (Pa), (n_circ, n_axial)
    fraction: np.ndarray = field(repr=False)   #: lubricant fraction field (-)
    gap: np.ndarray = field(repr=False)        #: film thickness (m), limited to the floor

    @property
    def force_bore(self):
        """Force on the bore (N): equal and opposite."""
        return -self.force

    @property
    def moment_bore(self):
        return -self.moment


_KIN_NAMES = ("ex", "ey", "phi_x", "phi_y", "vx", "vy", "wx", "wy",
              "omega_journal", "omega_bore", "phi_bore")


class JournalFilm(FilmHistory):
    """A journal film solved online: warm-started solves, history advanced only by commit().

    Parameters
    ----------
    geometry : JournalGeometry
    lubricant : Lubricant
        Oil; its two-phase parameters are used by ``cavitation='two-phase'``.
    n_circ, n_axial : int
        Cells around the circumference (>= 8) and along the axis (>= 2).
    cavitation : str
        'none', 'half-sommerfeld', 'reynolds', 'two-phase' or 'jfo'.
    supply : sequence of FeedHole / AxialGroove / CircumferentialGroove
        Features held at supply pressure (gauge Pa).
    edges : (str, str)
        Boundary of the z = -L/2 and z = +L/2 edges: 'open' (ambient) or 'sealed'.
    p_ambient : float
        Ambient absolute pressure at open edges (Pa).
    p_cavitation : float or None
        Absolute cavitation pressure (Pa) of 'half-sommerfeld', 'reynolds' and 'jfo';
        default the ambient pressure.
    temperature : float
        Uniform film temperature (K); default the lubricant's T0. Change with
        ``set_temperature`` (scalar or field).
    tol, max_iter : float, int
        Relative tolerance on the pressure update and iteration limit.
    h_floor : float or None
        Smallest film thickness (m) the solver uses where surfaces touch; default
        1e-3 * clearance.
    on_fail : 'raise' or 'flag'
        A solve that misses its tolerance raises FilmConvergenceError, or only flags it
        in the result (``converged`` False).
    """

    KIN_NAMES = _KIN_NAMES
    _OUT_STATUS, _OUT_ITER = K.OUT_STATUS, K.OUT_ITER
    _OUT_UPDATE, _OUT_RESIDUAL = K.OUT_UPDATE, K.OUT_RESIDUAL
    _OUT_FLOW_FIRST = K.OUT_FLOW_LO
    _KIND = "journal film"

    def _grid_label(self):
        return f"{self.n_circ}x{self.n_axial}"

    def __init__(self, geometry, lubricant=DEFAULT_OIL, n_circ=64, n_axial=16,
                 cavitation="two-phase", supply=(), edges=("open", "open"), p_ambient=1e5,
                 p_cavitation=None, temperature=None, tol=C.TOL_DEFAULT,
                 max_iter=C.MAX_ITER_DEFAULT, h_floor=None, on_fail="raise"):
        if not isinstance(geometry, JournalGeometry):
            raise ValueError("geometry must be a JournalGeometry")
        if not isinstance(lubricant, Lubricant):
            raise ValueError("lubricant must be a Lubricant")
        if int(n_circ) != n_circ or n_circ < 8:
            raise ValueError(f"n_circ must be an integer >= 8, got {n_circ!r}")
        if int(n_axial) != n_axial or n_axial < 2:
            raise ValueError(f"n_axial must be an integer >= 2, got {n_axial!r}")
        _positive("p_ambient", p_ambient, "Pa")
        _positive("tol", tol, "(-)")
        if int(max_iter) != max_iter or max_iter < 1:
            raise ValueError(f"max_iter must be an integer >= 1, got {max_iter!r}")
        if on_fail not in ("raise", "flag"):
            raise ValueError("on_fail must be 'raise' or 'flag'")
        self.model = C.cavitation_code(cavitation)
        self.cavitation = C.Cavitation(self.model).name.lower().replace("_", "-")
        self.geometry = geometry
        self.lubricant = lubricant
        self.n_circ, self.n_axial = int(n_circ), int(n_axial)
        self.p_ambient = float(p_ambient)
        self.p_cavitation = self.p_ambient if p_cavitation is None else float(p_cavitation)
        if not np.isfinite(self.p_cavitation) or self.p_cavitation < 0:
            raise ValueError("p_cavitation must be a finite absolute pressure >= 0 Pa")
        self.h_floor = C.H_FLOOR_FRACTION * geometry.clearance if h_floor is None else h_floor
        _positive("h_floor", self.h_floor, "m")
        self.on_fail = on_fail
        edges = tuple(edges)
        if len(edges) != 2 or any(e not in ("open", "sealed") for e in edges):
            raise ValueError("edges must be two of 'open' / 'sealed'")
        self.edges = edges
        self.supply = tuple(supply)
        for s in self.supply:
            if not isinstance(s, (FeedHole, AxialGroove, CircumferentialGroove)):
                raise ValueError(f"supply features must be FeedHole, AxialGroove or "
                                 f"CircumferentialGroove, got {type(s).__name__}")

        n1, n2 = self.n_circ, self.n_axial
        R, L = geometry.radius, geometry.length
        self.theta = (np.arange(n1) + 0.5) * 2 * math.pi / n1   #: cell-centre angles (rad)
        self.z = -0.5 * L + (np.arange(n2) + 0.5) * L / n2      #: cell-centre axial positions (m)
        self._geo = geometry.vector(self.h_floor)
        # the lobed bore's profile at the grid's angles; prof[4, 0] holds the bore angle
        # it was formed for (NaN: none yet; journal_gap.bore_profile)
        self._prof = np.full((5, n1), np.nan)
        T0 = lubricant.T0 if temperature is None else float(temperature)
        self._T = np.full((n1, n2), T0)
        self._eta = np.empty((n1, n2))
        self._fl1 = np.empty((n1, n2))
        self._fl2 = np.empty((n1, n2 + 1))
        rho = lubricant.density(T0)

        # supply cells
        self._fixed = np.full((n1, n2), -1, dtype=np.int64)
        self._pfix = np.zeros((n1, n2))
        for k, s in enumerate(self.supply):
            cells = s.cells(self.theta, self.z, R)
            if not cells.any():
                raise ValueError(
                    f"supply feature {k} ({type(s).__name__}) covers no cell centre: the grid "
                    f"n_circ={n1}, n_axial={n2} is too coarse to resolve it (cell size "
                    f"{2 * math.pi * R / n1 * 1e3:.2f} x {L / n2 * 1e3:.2f} mm); refine the grid")
            self._fixed[cells] = k
            self._pfix[cells] = self.p_ambient + s.pressure
            if self.p_ambient + s.pressure <= 0:
                raise ValueError(f"supply feature {k}: absolute pressure must be > 0 Pa")
        self._pb_lo = np.full(n1, self.p_ambient)
        self._pb_hi = np.full(n1, self.p_ambient)
        if not any(e == "open" for e in edges) and not self.supply:
            raise ValueError("a film with both edges sealed needs at least one supply feature")

        self._prm = np.zeros(16)
        self._prm[0] = rho
        self._prm[1] = self.p_ambient
        self._prm[2] = self.p_cavitation
        self._prm[7] = self.model
        self._prm[8] = C.OMEGA_FULL_FILM
        self._prm[9] = C.OMEGA_TWO_PHASE
        self._prm[10] = C.OMEGA_POINT
        self._prm[11] = tol
        self._prm[12] = max_iter
        self._set_two_phase()

        # fields: trial (p, F) and accepted (p_acc, F_acc)
        self._allocate_workspace(n1, n2, len(self.supply), K.OUT_SIZE)
        self.set_temperature(T0)
        self.reset()

    # ------------------------------------------------------------------ configuration
    def _set_two_phase(self):
        lub = self.lubricant
        self._prm[3] = lub.r0
        self._prm[4] = lub.alpha_b
        self._prm[5] = lub.p0
        self._prm[6] = lub.T0
        lo_open = self.edges[0] == "open"
        hi_open = self.edges[1] == "open"
        fb = 1.0
        if self.model == C.Cavitation.TWO_PHASE:
            fb = lub.fraction(self.p_ambient, lub.T0)
        self._prm[14] = fb
        self._prm[15] = fb
        self._open = (lo_open, hi_open)

    def set_temperature(self, T):
        """Set the film temperature (K): a scalar or an (n_circ, n_axial) field.

        Updates viscosity and the two-phase fraction's temperature; density follows the
        mean temperature.
        """
        T = np.broadcast_to(np.asarray(T, dtype=float), self._T.shape)
        if not np.all(np.isfinite(T)) or np.any(T <= 0):
            raise ValueError("temperature must be finite and > 0 K")
        self._T[:] = T
        self._eta[:] = self.lubricant.viscosity(self._T)
        face_fluidity(self._eta, self._fl1, self._fl2)
        self._prm[0] = self.lubricant.density(float(self._T.mean()))
        # the edge conductances are switched off for sealed edges through eta -> inf would be
        # fragile; instead the kernel's edge faces are zeroed after assembly (see _solve)
        self._plan_separable()

    def _reference_conductances(self):
        """Face conductances (kg/(s Pa)) of the centred, aligned journal at rest, sealed
        edges zero: the grid's factors for the separable solver."""
        # own arrays: the workspace keeps the last solve's gap and coefficients (result())
        f1, f2 = np.zeros_like(self._g1), np.zeros_like(self._g2)
        g1, g2 = f1.copy(), f2.copy()
        journal_coefficients(np.zeros(11), self._geo, self._prm[0], self._fl1, self._fl2,
                             g1, np.zeros_like(f1), g2, np.zeros_like(f2), f1.copy(),
                             f1.copy(), f1.copy(), self._prof)
        if not self._open[0]:
            g2[:, 0] = 0.0
        if not self._open[1]:
            g2[:, -1] = 0.0
        return g1, g2

    # ------------------------------------------------------------------ solve / commit
    def kinematics(self, ex=0.0, ey=0.0, phi_x=0.0, phi_y=0.0, vx=0.0, vy=0.0, wx=0.0, wy=0.0,
                   omega_journal=0.0, omega_bore=0.0, phi_bore=0.0):
        """Pack relative kinematics (m, rad, m/s, rad/s) into the vector ``solve_kin`` takes."""
        k = np.array([ex, ey, phi_x, phi_y, vx, vy, wx, wy, omega_journal, omega_bore,
                      phi_bore], dtype=float)
        return k

    def solve(self, dt=math.inf, **kinematics):
        """Solve for keyword kinematics (see ``kinematics``); returns a JournalResult.

        ``dt`` (s) is the time since the last committed state, used by the time term of the
        mass-conserving models; ``inf`` gives the steady (quasi-static) film.
        """
        unknown = set(kinematics) - set(_KIN_NAMES)
        if unknown:
            raise ValueError(f"unknown kinematics {sorted(unknown)}; valid: {', '.join(_KIN_NAMES)}")
        kin = self.kinematics(**kinematics)
        if not np.all(np.isfinite(kin)):
            bad = [n for n, v in zip(_KIN_NAMES, kin) if not np.isfinite(v)]
            raise ValueError(f"kinematics {bad} must be finite")
        self.solve_kin(kin, dt)
        return self.result()

    def solve_kin(self, kin, dt=math.inf):
        """Hot path: solve for a kinematics vector; returns the raw output vector ``out``.

        Allocates nothing; the trial field starts from the last committed field.
        """
        if dt <= 0:
            raise ValueError(f"dt must be > 0 s (or inf for steady), got {dt!r}")
        self._prepare_step(dt)
        journal_step(kin, self._geo, self._prm, self._eta, self._fl1, self._fl2, self._T, self._p, self._F, self._dF,
                     self._p_acc, self._F_acc, self._fixed, self._pfix, self._pb_lo, self._pb_hi,
                     self._g1, self._c1, self._g2, self._c2, self._a, self._h, self._hdot,
                     self._mask, self._w1, self._w2, self._stats, self._supply_out, self.out,
                     self._open[0], self._open[1], self._prof, *self._mg)
        self._check_status(kin)
        return self.out

    # ------------------------------------------------------------------ results
    def result(self):
        """JournalResult of the last solve (copies the fields)."""
        self._ensure_flows()
        o = self.out
        ns = len(self.supply)
        return JournalResult(
            force=o[[K.OUT_FX, K.OUT_FY]].copy(), moment=o[[K.OUT_MX, K.OUT_MY]].copy(),
            torque_journal=o[K.OUT_TJ], torque_bore=o[K.OUT_TB],
            flow_edges=o[[K.OUT_FLOW_LO, K.OUT_FLOW_HI]].copy(),
            flow_supply=self._supply_out[:ns].copy(), storage_rate=o[K.OUT_STORAGE],
            balance_error=o[K.OUT_BALANCE], h_min=o[K.OUT_HMIN], contact=bool(o[K.OUT_CONTACT]),
            p_max=o[K.OUT_PMAX], fraction_min=o[K.OUT_FMIN], iterations=int(o[K.OUT_ITER]),
            update=o[K.OUT_UPDATE], residual=o[K.OUT_RESIDUAL], converged=o[K.OUT_STATUS] == 1,
            pressure=self._p.copy(), fraction=self._F.copy(), gap=self._h.copy())
