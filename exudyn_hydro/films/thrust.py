"""Thrust-film solver: segmented pads on a polar finite-volume grid, warm start and commit.

Conventions (SI, see ``exudyn_hydro.kernels.thrust_gap``): the film frame is attached to the
pad carrier, z points from the carrier towards the runner, phi runs from x towards y in the
direction of runner motion for omega_runner > 0. Each segment is, in the direction of runner
motion, a groove, a taper (wedge: depth falling linearly to zero) and a flat land. The
runner's land gap at the axis is ``z`` and its face is tilted by (tilt_x, tilt_y) about the
carrier's x and y axes:

    h = h_profile(phi) + z + r (tilt_x sin(phi) - tilt_y cos(phi))

Loads are those on the runner: F_z > 0 pushes it away from the carrier, the moments are
about the carrier centre, torques about the axis in the sense of increasing phi.

The generic finite-volume core (``kernels.reynolds``, ``kernels.complementarity``) is shared
with the journal film; ``kernels.thrust_gap`` supplies polar coefficients that integrate the
1-D Reynolds equation exactly between cell centres, so steps and tapers need not lie on faces.
Options of ``ThrustFilm``: ``radial='nodes'`` (edge nodes instead of cell centres across the
radius: the loads converge with a ~3.6x smaller constant) and ``angular='aligned'`` (faces on
the profile's breaks and the fed regions' edges); scripts/bench_thrust.py --study has the
grid study behind them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import constants as C
from ..lubricant import Lubricant, DEFAULT_OIL
from ..kernels import thrust_film as K
from ..kernels.thrust_film import thrust_step
from ..kernels.thrust_gap import COEF_ROWS, FACE_ROWS, face_factors, thrust_coefficients
from ..kernels.double_acting import split_runner, net_loads
from ._base import FilmHistory, FilmConvergenceError  # noqa: F401  (re-exported)
from .._checks import check_number as _finite

TWO_PI = 2.0 * math.pi
#: Relative tolerance of the segment-angle sum check (rounding of degree -> rad conversions).
ANGLE_SUM_RTOL = 1e-9
#: Gauss-Legendre points per smooth piece of a quadrature interval: pieces are split at the
#: profile's kinks and steps, so h is linear (no tilt) or nearly so on each; 2 points
#: integrate h^-3 over a cell-sized piece of a taper to < 1e-6 relative.
GAUSS_POINTS = 2
_GX, _GW = np.polynomial.legendre.leggauss(GAUSS_POINTS)


@dataclass(frozen=True)
class ThrustPadGeometry:
    """Geometry of a segmented thrust film (lengths m, angles rad, depths below the land m).

    Parameters
    ----------
    n_segments : int
        Number of identical segments around the ring.
    r_in, r_out : float
        Inner and outer radius of the film (m), 0 < r_in < r_out.
    groove_angle, groove_depth : float
        Angular width (rad) and depth below the land (m) of the groove that starts each
        segment.
    taper_angle, taper_depth : float
        Angular width (rad) of the taper (wedge) after the groove and its depth below the
        land at the groove side (m); it falls linearly to zero at the land.
    land_angle : float
        Angular width (rad) of the flat land that ends each segment. groove + taper + land
        must equal 2 pi / n_segments.
    feed_width : float
        Angular width (rad) of the fed region (feed hole or fed groove) in each groove, held
        at supply pressure; 0 for no feed, ``groove_angle`` for a fed groove.
    feed_offset : float or None
        Angle (rad) from the groove start to the fed region's centre; default the groove
        centre.
    feed_radii : (float, float) or None
        Radial extent (m) of the fed region; default the whole width. A round hole of
        diameter d at radius r_h is approximated by ``feed_width = d / r_h`` and
        ``feed_radii = (r_h - d/2, r_h + d/2)``.
    edges : (str, str)
        Inner and outer edge: 'open' (ambient pressure) or 'sealed'.
    first_segment_angle : float
        Angle (rad) of the groove start of segment 0.
    """

    n_segments: int
    r_in: float
    r_out: float
    groove_angle: float
    groove_depth: float
    taper_angle: float = 0.0
    taper_depth: float = 0.0
    land_angle: float = 0.0
    feed_width: float = 0.0
    feed_offset: float | None = None
    feed_radii: tuple | None = None
    edges: tuple = ("open", "open")
    first_segment_angle: float = 0.0

    def __post_init__(self):
        if not (isinstance(self.n_segments, (int, np.integer)) and 1 <= self.n_segments <= 360):
            raise ValueError(f"n_segments must be an integer in [1, 360], got {self.n_segments!r}")
        _finite("r_in", self.r_in, "m", 0.0, strict=True)
        _finite("r_out", self.r_out, "m", 0.0, strict=True)
        if not self.r_out > self.r_in:
            raise ValueError(f"r_out must exceed r_in, got r_in={self.r_in!r}, r_out={self.r_out!r} m")
        for n in ("groove_angle", "taper_angle", "land_angle"):
            _finite(n, getattr(self, n), "rad", 0.0)
        for n in ("groove_depth", "taper_depth"):
            _finite(n, getattr(self, n), "m", 0.0)
        s = self.groove_angle + self.taper_angle + self.land_angle
        seg = self.segment_angle
        if abs(s - seg) > ANGLE_SUM_RTOL * seg:
            raise ValueError(
                f"groove_angle + taper_angle + land_angle = {math.degrees(s):.6f} deg must equal "
                f"360 / n_segments = {math.degrees(seg):.6f} deg")
        if self.taper_angle > 0 and self.taper_depth == 0:
            pass  # a taper of zero depth is land; allowed
        _finite("feed_width", self.feed_width, "rad", 0.0)
        if self.feed_width > self.groove_angle * (1 + 1e-12):
            raise ValueError(f"feed_width ({self.feed_width!r} rad) must not exceed groove_angle "
                             f"({self.groove_angle!r} rad): feeds sit in the groove")
        if self.feed_width > 0:
            off = self.feed_center
            _finite("feed_offset", off, "rad")
            tol = 1e-12 * seg
            if off - 0.5 * self.feed_width < -tol or off + 0.5 * self.feed_width > self.groove_angle + tol:
                raise ValueError("the fed region (feed_offset +- feed_width/2) must lie inside the groove")
            if self.feed_radii is not None:
                r1, r2 = self.feed_radii
                _finite("feed_radii[0]", r1, "m")
                _finite("feed_radii[1]", r2, "m")
                if not (self.r_in <= r1 < r2 <= self.r_out):
                    raise ValueError("feed_radii must satisfy r_in <= r1 < r2 <= r_out (m)")
        edges = tuple(self.edges)
        if len(edges) != 2 or any(e not in ("open", "sealed") for e in edges):
            raise ValueError(f"edges must be two of 'open' / 'sealed' (inner, outer), got {self.edges!r}")
        object.__setattr__(self, "edges", edges)
        _finite("first_segment_angle", self.first_segment_angle, "rad")
        if edges == ("sealed", "sealed") and self.feed_width == 0:
            raise ValueError("a thrust film with both edges sealed needs a feed (feed_width > 0)")

    @property
    def segment_angle(self):
        """Angle of one segment, 2 pi / n_segments (rad)."""
        return TWO_PI / self.n_segments

    @property
    def feed_center(self):
        return 0.5 * self.groove_angle if self.feed_offset is None else self.feed_offset

    def breakpoints(self):
        """Segment-local angles (rad) where the profile has a kink or a step."""
        return np.array([0.0, self.groove_angle, self.groove_angle + self.taper_angle])

    def profile(self, psi):
        """Depth below the land (m) at segment-local angles ``psi`` (rad, any real)."""
        psi = np.mod(np.asarray(psi, dtype=float), self.segment_angle)
        g, a = self.groove_angle, self.taper_angle
        d = np.zeros_like(psi)
        d[psi < g] = self.groove_depth
        if a > 0:
            m = (psi >= g) & (psi < g + a)
            d[m] = self.taper_depth * (1.0 - (psi[m] - g) / a)
        return d


@dataclass
class ThrustResult:
    """Everything one thrust-film solve returns (SI units); loads act on the runner."""

    force: float               #: axial force F_z on the runner, away from the carrier (N)
    moment: np.ndarray         #: (M_x, M_y) on the runner about the carrier centre (N m)
    torque_runner: float       #: friction torque on the runner, sense of +phi (N m)
    torque_carrier: float      #: friction torque on the carrier (N m)
    flow_edges: np.ndarray     #: mass outflow through the inner and outer edge (kg/s)
    flow_supply: np.ndarray    #: mass flow fed in by each feed (kg/s), one per modelled segment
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
    pressure: np.ndarray = field(repr=False)   #: absolute pressure (Pa), (n_phi_total, n_r)
    fraction: np.ndarray = field(repr=False)   #: lubricant fraction (-)
    gap: np.ndarray = field(repr=False)        #: cell-average film thickness (m)

    @property
    def force_carrier(self):
        return -self.force

    @property
    def moment_carrier(self):
        return -self.moment


KIN_NAMES = ("z", "tilt_x", "tilt_y", "vz", "wx", "wy", "omega_runner", "omega_carrier")


def _quadrature(a, b, geo, phi0):
    """Gauss nodes of the intervals [a_k, b_k] (absolute rad), split at the profile's breaks.

    Returns (q (n, nq, 4): weight, depth, cos, sin; nq (n,) int64).
    """
    S = geo.segment_angle
    brk = np.unique(geo.breakpoints())
    rows = []
    for lo, hi in zip(a, b):
        k0 = math.floor((lo - phi0) / S) - 1
        k1 = math.floor((hi - phi0) / S) + 1
        cuts = [lo, hi]
        for k in range(k0, k1 + 1):
            for bp in brk:
                x = phi0 + k * S + bp
                if lo < x < hi:
                    cuts.append(x)
        cuts = np.unique(cuts)
        nodes, weights = [], []
        for x0, x1 in zip(cuts[:-1], cuts[1:]):
            if x1 - x0 <= 1e-14 * S:
                continue
            nodes.extend(0.5 * (x0 + x1) + 0.5 * (x1 - x0) * _GX)
            weights.extend(0.5 * (x1 - x0) * _GW)
        rows.append((np.array(nodes), np.array(weights)))
    nq = max(len(r[0]) for r in rows)
    q = np.zeros((len(rows), nq, 4))
    cnt = np.zeros(len(rows), dtype=np.int64)
    for k, (x, w) in enumerate(rows):
        m = len(x)
        cnt[k] = m
        q[k, :m, 0] = w
        q[k, :m, 1] = geo.profile(x - phi0)
        q[k, :m, 2] = np.cos(x)
        q[k, :m, 3] = np.sin(x)
    return q, cnt


def _aligned_faces(geo, n):
    """Segment-local face angles (rad, n + 1 from 0 to the segment angle) with faces on the
    profile's breaks and the fed region's edges; the n cells are shared among the pieces in
    proportion to their angles (largest remainders), at least one per piece."""
    S = geo.segment_angle
    brk = [0.0, geo.groove_angle, geo.groove_angle + geo.taper_angle, S]
    if geo.feed_width > 0:
        brk += [geo.feed_center - 0.5 * geo.feed_width, geo.feed_center + 0.5 * geo.feed_width]
    brk = np.unique(np.clip(brk, 0.0, S))
    keep = np.concatenate([[True], np.diff(brk) > 1e-12 * S])
    brk = brk[keep]
    brk[-1] = S
    L = np.diff(brk)
    if n < len(L):
        raise ValueError(f"angular='aligned' needs n_phi >= {len(L)} (one cell per piece of "
                         f"the segment), got {n}")
    share = L / S * n
    cnt = np.maximum(1, np.floor(share).astype(int))
    while cnt.sum() > n:          # the minimum of one cell per piece took too many
        k = int(np.argmax(np.where(cnt > 1, cnt - share, -np.inf)))
        cnt[k] -= 1
    while cnt.sum() < n:          # largest remainders get the rest
        k = int(np.argmax(share - cnt))
        cnt[k] += 1
    faces = np.concatenate([np.linspace(a, b, c + 1)[:-1]
                            for a, b, c in zip(brk[:-1], brk[1:], cnt)])
    return np.concatenate([faces, [S]])


def _cubic_weights(x, lo, hi):
    """Weights w_k (m^2) with sum_k w_k f(x_k) = int_lo^hi f(r) r dr for f cubic on x.

    Piecewise: on each interval between points (and on [lo, x_0], [x_-1, hi] when the ends
    are not points) the cubic through the four nearest points, integrated exactly (3-point
    Gauss of a degree-4 integrand). x increasing, at least 2 points (lower degree below 4).
    """
    x = np.asarray(x, dtype=float)
    n = len(x)
    m = min(4, n)
    w = np.zeros(n)
    gx, gw = np.polynomial.legendre.leggauss(3)
    edges = np.concatenate([[lo] if lo < x[0] else [], x, [hi] if hi > x[-1] else []])
    for a, b in zip(edges[:-1], edges[1:]):
        c = 0.5 * (a + b)
        k0 = int(np.clip(np.searchsorted(x, c) - m // 2, 0, n - m))
        xs = x[k0:k0 + m]
        for t, wt in zip(gx, gw):
            r = c + 0.5 * (b - a) * t
            for q in range(m):
                others = np.delete(xs, q)
                lq = np.prod((r - others) / (xs[q] - others))
                w[k0 + q] += 0.5 * (b - a) * wt * lq * r
    return w


class ThrustFilm(FilmHistory):
    """A thrust film solved online: warm-started solves, history advanced only by commit().

    Parameters
    ----------
    geometry : ThrustPadGeometry
    lubricant : Lubricant
    clearance : float
        Nominal land gap (m, > 0): the default axial position ``z`` and the scale of the
        film floor.
    n_phi : int
        Cells per segment in the angle (>= 4; the whole ring has n_segments * n_phi, or
        n_phi with ``periodic_segment``).
    n_r : int
        Cells across the radius (>= 2).
    cavitation : str
        'none', 'half-sommerfeld', 'reynolds', 'two-phase' or 'jfo'.
    periodic_segment : bool
        Solve one segment with periodic conditions (identical pads, no tilt): force, torques
        and flows are scaled to the whole ring, the moments are zero.
    supply_pressure : float
        Gauge pressure (Pa) of the fed regions.
    p_ambient : float
        Absolute pressure (Pa) at open edges.
    p_cavitation : float or None
        Absolute cavitation pressure (Pa) of 'half-sommerfeld', 'reynolds', 'jfo'; default
        the ambient pressure.
    temperature : float or None
        Uniform film temperature (K); default the lubricant's T0.
    centrifugal : bool
        Include the centrifugal radial flow of eq. (9).
    tol, max_iter, h_floor, on_fail
        As for JournalFilm; the floor defaults to 1e-3 * clearance.
    radial : str
        Placement of the n_r radial unknowns. 'cells' (default): n_r equal cells from r_in
        to r_out, the pressure at their centres, an open edge's pressure acting on the edge
        face half a cell from the nearest centre, loads by the midpoint rule. Its load
        error is about 2 / n_r^2 (the edge flux is first-order; measured 1.9 / n_r^2 on the
        bench_thrust case, as for 1-D Poisson). 'nodes': the unknowns are nodes spaced
        h, an open edge is itself a node at ambient pressure (h from the nearest unknown,
        whose control volume ends h/2 from the edge; a sealed edge is the outer face of its
        control volume, h/2 from the node), fed regions end at their outermost fed node,
        and the loads integrate a piecewise cubic through the nodes and the edge pressures.
        This is the vertex-centred scheme: second order without the edge-flux error, so
        the loads converge with a smaller constant (bench_thrust case: F_z error
        0.53 / (n_r + 1)^2 against 1.9 / n_r^2 for 'cells'; scripts/bench_thrust.py).
        The strips between an open edge and its nearest control volume carry no mass
        balance of their own, so edge flows miss their squeeze term (O(h)).
    angular : str
        'uniform' (default): n_phi equal cells per segment. 'aligned': cell faces on every
        break of the segment (groove, taper and land ends, the fed region's edges), the
        n_phi cells shared among the pieces in proportion to their angles (at least one
        each), equal within a piece. Steps and kinks inside a cell are integrated exactly
        either way; what alignment adds is a fed region of exactly its angular width
        (a uniform grid feeds the whole cells whose centres lie in it).
    """

    KIN_NAMES = KIN_NAMES
    _OUT_STATUS, _OUT_ITER = K.OUT_STATUS, K.OUT_ITER
    _OUT_UPDATE, _OUT_RESIDUAL = K.OUT_UPDATE, K.OUT_RESIDUAL
    _OUT_FLOW_FIRST = K.OUT_FLOW_IN
    _KIND = "thrust film"
    #: Two-phase thrust films go by direct Newton (kernels/direct.py), held starts included.
    #: Their cavitated zones are small, so the chord steps on kept factors carry nearly
    #: every solve: scripts/bench_thrust.py (2 x 160 x 14 nodes, transient) 2.1-2.2 ms ->
    #: 0.6-0.7 ms per solve of both films (median; mean 0.77-0.84 ms, a factoring in ~9 %
    #: of the solves); in the semi-floating-ring rotor of scripts/bench_bearings.py with
    #: that thrust bearing, 552 -> 485 us per solve with the held starts left to the line
    #: sweeps, 410-455 us with them by direct Newton, the same force calls.
    _DIRECT_HELD = True

    def _direct_default(self):
        return self.model == C.Cavitation.TWO_PHASE

    @property
    def _default_order(self):
        """Cubic for two-phase thrust films too (the journals' two-phase default is
        quadratic): their cavitated zones are small, and the cubic in the filled cells
        (linear in the others, as ever) starts bench_thrust's transient solves 4.9e-5 of
        the span off instead of 2.1e-4 (median), 3.73 instead of 4.06 iterations."""
        if self.model == C.Cavitation.TWO_PHASE:
            return 3
        return super()._default_order

    def _grid_label(self):
        return f"{self.n_phi}x{self.n_r}"

    def __init__(self, geometry, lubricant=DEFAULT_OIL, clearance=20e-6, n_phi=24, n_r=8,
                 cavitation="two-phase", periodic_segment=False, supply_pressure=0.0,
                 p_ambient=1e5, p_cavitation=None, temperature=None, centrifugal=True,
                 tol=C.TOL_DEFAULT, max_iter=C.MAX_ITER_DEFAULT, h_floor=None, on_fail="raise",
                 radial="cells", angular="uniform"):
        if not isinstance(geometry, ThrustPadGeometry):
            raise ValueError("geometry must be a ThrustPadGeometry")
        if not isinstance(lubricant, Lubricant):
            raise ValueError("lubricant must be a Lubricant")
        _finite("clearance", clearance, "m", 0.0, strict=True)
        if int(n_phi) != n_phi or n_phi < 4:
            raise ValueError(f"n_phi must be an integer >= 4, got {n_phi!r}")
        if int(n_r) != n_r or n_r < 2:
            raise ValueError(f"n_r must be an integer >= 2, got {n_r!r}")
        _finite("p_ambient", p_ambient, "Pa", 0.0, strict=True)
        _finite("supply_pressure", supply_pressure, "Pa (gauge)")
        if p_ambient + supply_pressure <= 0:
            raise ValueError("supply pressure must be > 0 Pa absolute")
        _finite("tol", tol, "(-)", 0.0, strict=True)
        if int(max_iter) != max_iter or max_iter < 1:
            raise ValueError(f"max_iter must be an integer >= 1, got {max_iter!r}")
        if on_fail not in ("raise", "flag"):
            raise ValueError("on_fail must be 'raise' or 'flag'")
        if radial not in ("cells", "nodes"):
            raise ValueError(f"radial must be 'cells' or 'nodes', got {radial!r}")
        if angular not in ("uniform", "aligned"):
            raise ValueError(f"angular must be 'uniform' or 'aligned', got {angular!r}")
        self.radial = radial
        self.angular = angular
        self.model = C.cavitation_code(cavitation)
        self.cavitation = C.Cavitation(self.model).name.lower().replace("_", "-")
        self.geometry = geometry
        self.lubricant = lubricant
        self.clearance = float(clearance)
        self.periodic_segment = bool(periodic_segment)
        self.p_ambient = float(p_ambient)
        self.supply_pressure = float(supply_pressure)
        self.p_cavitation = self.p_ambient if p_cavitation is None else float(p_cavitation)
        if not np.isfinite(self.p_cavitation) or self.p_cavitation < 0:
            raise ValueError("p_cavitation must be a finite absolute pressure >= 0 Pa")
        self.h_floor = C.H_FLOOR_FRACTION * self.clearance if h_floor is None else h_floor
        _finite("h_floor", self.h_floor, "m", 0.0, strict=True)
        self.on_fail = on_fail

        g = geometry
        nseg_model = 1 if self.periodic_segment else g.n_segments
        n1 = int(n_phi) * nseg_model
        n2 = int(n_r)
        self.n_phi, self.n_r = n1, n2
        domain = g.segment_angle * nseg_model
        dphi = domain / n1
        phi0 = g.first_segment_angle
        if angular == "uniform":
            faces = phi0 + np.arange(n1) * dphi
            self.dphi = np.full(n1, dphi)                    #: cell angles (rad)
        else:
            local = _aligned_faces(g, int(n_phi))
            faces = np.concatenate([phi0 + k * g.segment_angle + local[:-1]
                                    for k in range(nseg_model)])
            self.dphi = np.diff(np.concatenate([faces, [phi0 + domain]]))
        #: cell-centre angles (rad); the uniform form is kept as it was, to the last bit
        self.phi = (phi0 + (np.arange(n1) + 0.5) * dphi if angular == "uniform"
                    else faces + 0.5 * self.dphi)
        dprev = np.roll(self.dphi, 1)
        # angle between the centres of the neighbours i - 1 and i + 1 (periodic)
        self._dpc = 0.5 * dprev + self.dphi + 0.5 * np.roll(self.dphi, -1)
        if angular == "uniform":
            self._dpc[:] = 2.0 * dphi
        open_lo, open_hi = g.edges[0] == "open", g.edges[1] == "open"
        if radial == "cells":
            self.r_faces = np.linspace(g.r_in, g.r_out, n2 + 1)  #: radial faces (m)
            self.r = 0.5 * (self.r_faces[1:] + self.r_faces[:-1])  #: cell-centre radii (m)
            #: radii (m) where the edge pressures act: the edge faces
            self._redge = np.array([self.r_faces[0], self.r_faces[-1]])
            self._wp = self.r * np.diff(self.r_faces)     # midpoint rule, r dr (m^2)
            self._wt = self._wp
        else:
            # an open edge is a node (one spacing from the first unknown), a sealed edge
            # the outer face of the first control volume (half a spacing)
            e_lo = 1.0 if open_lo else 0.5
            e_hi = 1.0 if open_hi else 0.5
            hr = (g.r_out - g.r_in) / (n2 - 1 + e_lo + e_hi)
            self.r = g.r_in + (e_lo + np.arange(n2)) * hr
            self.r_faces = np.concatenate([self.r - 0.5 * hr, [self.r[-1] + 0.5 * hr]])
            if not open_lo:
                self.r_faces[0] = g.r_in      # exactly the wall (rounding)
            if not open_hi:
                self.r_faces[-1] = g.r_out
            self._redge = np.array([g.r_in if open_lo else self.r_faces[0],
                                    g.r_out if open_hi else self.r_faces[-1]])
            # pressure: the open edges are nodes at ambient (gauge 0: their weights drop
            # out); shear: its edge value is no boundary condition, the end cubics
            # extrapolate it from the nodes
            pts = np.concatenate([[g.r_in] if open_lo else [], self.r,
                                  [g.r_out] if open_hi else []])
            w = _cubic_weights(pts, g.r_in, g.r_out)
            k0 = 1 if open_lo else 0
            self._wp = np.ascontiguousarray(w[k0:k0 + n2])
            self._wt = _cubic_weights(self.r, g.r_in, g.r_out)
        self._qa, self._nqa = _quadrature(faces - 0.5 * dprev, faces, g, phi0)
        self._qb, self._nqb = _quadrature(faces, faces + 0.5 * self.dphi, g, phi0)
        self._qc, self._nqc = _quadrature(faces, faces + self.dphi, g, phi0)
        self._cs = np.ascontiguousarray(np.stack([np.cos(self.phi), np.sin(self.phi)], axis=1))

        T0 = lubricant.T0 if temperature is None else float(temperature)
        shape = (n1, n2)
        self._T = np.full(shape, T0)
        self._eta = np.empty(shape)

        # fed regions: one supply feature per modelled segment
        self._fixed = np.full(shape, -1, dtype=np.int64)
        self._pfix = np.zeros(shape)
        self.n_feeds = 0
        if g.feed_width > 0:
            psi = np.mod(self.phi - phi0, g.segment_angle)
            seg = np.floor((self.phi - phi0) / g.segment_angle + 1e-12).astype(np.int64)
            ang = np.abs(psi - g.feed_center) <= 0.5 * g.feed_width * (1 + 1e-9)
            r1, r2 = (g.r_in, g.r_out) if g.feed_radii is None else g.feed_radii
            if radial == "cells":
                rad = (self.r >= r1) & (self.r <= r2)
            else:   # nodes placed on r1 or r2 by the grid are fed (rounding tolerance)
                tr = 1e-9 * (g.r_out - g.r_in)
                rad = (self.r >= r1 - tr) & (self.r <= r2 + tr)
            cells = ang[:, None] & rad[None, :]
            for k in range(nseg_model):
                ck = cells & (seg == k)[:, None]
                if not ck.any():
                    raise ValueError(
                        f"the feed of segment {k} covers no cell centre: n_phi={n_phi}, n_r={n_r} "
                        f"is too coarse for feed_width={g.feed_width:.4g} rad (cell "
                        f"{self.dphi.max():.4g} rad x {(g.r_out - g.r_in) / n2 * 1e3:.3g} mm); "
                        f"refine the grid")
                self._fixed[ck] = k
            self._pfix[self._fixed >= 0] = self.p_ambient + self.supply_pressure
            self.n_feeds = nseg_model
        fed = self._fixed >= 0
        fed_m = np.roll(fed, 1, axis=0)     # cell i-1
        self._fmode = np.zeros(shape, dtype=np.int64)
        self._fmode[fed_m & ~fed] = 1
        self._fmode[fed & ~fed_m] = 2
        rc, rf = self.r, self.r_faces
        self._gmul2 = np.ones((n1, n2 + 1))
        # cells: a fed region starts at its cell faces; nodes: at its outermost fed node,
        # so node-to-node conductances stay as they are
        radial_faces = range(1, n2) if radial == "cells" else range(0)
        for jf in radial_faces:
            lo, hi = fed[:, jf - 1], fed[:, jf]
            self._gmul2[lo & ~hi, jf] = (rc[jf] - rc[jf - 1]) / (rc[jf] - rf[jf])
            self._gmul2[hi & ~lo, jf] = (rc[jf] - rc[jf - 1]) / (rf[jf] - rc[jf - 1])
        self._pb_lo = np.full(n1, self.p_ambient)
        self._pb_hi = np.full(n1, self.p_ambient)

        p = np.zeros(K.PRM_SIZE)
        p[1] = self.p_ambient
        p[2] = self.p_cavitation
        p[7] = self.model
        p[8] = C.OMEGA_FULL_FILM
        p[9] = C.OMEGA_TWO_PHASE
        p[10] = C.OMEGA_POINT
        p[11] = tol
        p[12] = max_iter
        p[16] = 1.0 if centrifugal else 0.0
        p[17] = self.h_floor
        p[18] = 1.0 if g.edges[0] == "open" else 0.0
        p[19] = 1.0 if g.edges[1] == "open" else 0.0
        p[20] = dphi
        p[21] = float(g.n_segments) if self.periodic_segment else 1.0
        lub = lubricant
        p[3], p[4], p[5], p[6] = lub.r0, lub.alpha_b, lub.p0, lub.T0
        fb = lub.fraction(self.p_ambient, T0) if self.model == C.Cavitation.TWO_PHASE else 1.0
        p[14] = p[15] = fb
        self._prm = p

        self._allocate_workspace(n1, n2, self.n_feeds, K.OUT_SIZE)
        self._cscr = np.zeros((COEF_ROWS, n2 + 1))   # scratch of the coefficient assembly
        self._face = np.zeros((FACE_ROWS, n1, n2 + 1))   # set with the temperature
        self.set_temperature(T0)
        self.reset()

    # ------------------------------------------------------------------ configuration
    def set_temperature(self, T):
        """Film temperature (K): scalar or (n_phi, n_r) field; sets viscosity and density."""
        T = np.broadcast_to(np.asarray(T, dtype=float), self._T.shape)
        if not np.all(np.isfinite(T)) or np.any(T <= 0):
            raise ValueError("temperature must be finite and > 0 K")
        self._T[:] = T
        self._eta[:] = self.lubricant.viscosity(self._T)
        self._prm[0] = self.lubricant.density(float(self._T.mean()))
        face_factors(self._prm.item(0), self._eta, self.r, self.r_faces, self._redge,
                     self._gmul2, self._face)
        self._plan_separable()

    def _reference_conductances(self):
        """Face conductances (kg/(s Pa)) of the untilted runner at its nominal clearance,
        at rest, sealed edges zero: the grid's factors for the separable solver."""
        p = self._prm
        # own arrays: the workspace keeps the last solve's gap and coefficients (result())
        f1, f2 = np.zeros_like(self._g1), np.zeros_like(self._g2)
        g1, g2 = f1.copy(), f2.copy()
        thrust_coefficients(self.kinematics(), p[0], p[17], p[16] != 0.0, self.dphi, self.r,
                            self.r_faces, self._qa, self._nqa, self._qb, self._nqb, self._qc,
                            self._nqc, self._fmode, self._face, g1, np.zeros_like(f1), g2,
                            np.zeros_like(f2),
                            f1.copy(), f1.copy(), f1.copy(), np.zeros_like(self._cscr))
        if p[18] == 0.0:
            g2[:, 0] = 0.0
        if p[19] == 0.0:
            g2[:, -1] = 0.0
        return g1, g2

    def kinematics(self, z=None, tilt_x=0.0, tilt_y=0.0, vz=0.0, wx=0.0, wy=0.0,
                   omega_runner=0.0, omega_carrier=0.0):
        """Pack kinematics (m, rad, m/s, rad/s) into the vector ``solve_kin`` takes."""
        z = self.clearance if z is None else z
        return np.array([z, tilt_x, tilt_y, vz, wx, wy, omega_runner, omega_carrier], dtype=float)

    # ------------------------------------------------------------------ solve / commit
    def solve(self, dt=math.inf, **kinematics):
        """Solve for keyword kinematics (see ``kinematics``); returns a ThrustResult.

        ``dt`` (s) is the time since the last committed state (``inf``: steady film).
        """
        unknown = set(kinematics) - set(KIN_NAMES)
        if unknown:
            raise ValueError(f"unknown kinematics {sorted(unknown)}; valid: {', '.join(KIN_NAMES)}")
        kin = self.kinematics(**kinematics)
        self._check_kin(kin)
        self.solve_kin(kin, dt)
        return self.result()

    def _check_kin(self, kin):
        if not np.all(np.isfinite(kin)):
            bad = [n for n, v in zip(KIN_NAMES, kin) if not np.isfinite(v)]
            raise ValueError(f"kinematics {bad} must be finite")
        if self.periodic_segment and (kin[1] != 0 or kin[2] != 0 or kin[4] != 0 or kin[5] != 0):
            raise ValueError("periodic_segment=True models identical untilted pads: tilt_x, "
                             "tilt_y, wx, wy must be 0 (solve the whole ring instead)")

    def solve_kin(self, kin, dt=math.inf):
        """Hot path: solve for a kinematics vector; returns the raw output vector ``out``."""
        if not dt > 0:
            raise ValueError(f"dt must be > 0 s (or inf for steady), got {dt!r}")
        if self.periodic_segment:
            self._check_kin(kin)
        self._prepare_step(dt)
        thrust_step(kin, self._prm, self.dphi, self._dpc, self.r, self.r_faces, self._wp,
                    self._wt, self._qa, self._nqa, self._qb, self._nqb, self._qc,
                    self._nqc, self._fmode, self._face, self._cs, self._eta, self._T, self._p,
                    self._F, self._dF,
                    self._p_acc, self._F_acc, self._fixed, self._pfix, self._pb_lo, self._pb_hi,
                    self._g1, self._c1, self._g2, self._c2, self._a, self._h, self._hdot,
                    self._mask, self._w1, self._w2, self._stats, self._supply_out, self.out, *self._mg,
                    self._cscr)
        self._check_status(kin)
        return self.out

    def _balance_scale(self):
        return self._prm.item(21)

    # ------------------------------------------------------------------ results
    def result(self):
        """ThrustResult of the last solve (copies the fields)."""
        self._ensure_flows()
        o = self.out
        return ThrustResult(
            force=o[K.OUT_FZ], moment=o[[K.OUT_MX, K.OUT_MY]].copy(),
            torque_runner=o[K.OUT_TR], torque_carrier=o[K.OUT_TC],
            flow_edges=o[[K.OUT_FLOW_IN, K.OUT_FLOW_OUT]].copy(),
            flow_supply=self._supply_out[:self.n_feeds].copy(), storage_rate=o[K.OUT_STORAGE],
            balance_error=o[K.OUT_BALANCE], h_min=o[K.OUT_HMIN], contact=bool(o[K.OUT_CONTACT]),
            p_max=o[K.OUT_PMAX], fraction_min=o[K.OUT_FMIN], iterations=int(o[K.OUT_ITER]),
            update=o[K.OUT_UPDATE], residual=o[K.OUT_RESIDUAL], converged=o[K.OUT_STATUS] == 1,
            pressure=self._p.copy(), fraction=self._F.copy(), gap=self._h.copy())


@dataclass
class DoubleActingResult:
    """Net loads of a double-acting thrust bearing on the runner (global frame, SI)."""

    force: float               #: net axial force on the runner along +z (N)
    moment: np.ndarray         #: net (M_x, M_y) on the runner (N m)
    torque: float              #: net friction torque on the runner about +z (N m)
    compressor: ThrustResult   #: the compressor-side film in its own frame
    turbine: ThrustResult      #: the turbine-side film in its own frame

    @property
    def h_min(self):
        return min(self.compressor.h_min, self.turbine.h_min)

    @property
    def contact(self):
        return self.compressor.contact or self.turbine.contact


class DoubleActingThrustBearing:
    """Compressor-side and turbine-side thrust films acting on one runner.

    Global frame: z along the shaft; the runner is displaced by ``u`` (m) along +z from the
    centre of the total axial clearance ``total_clearance`` (sum of both land gaps) and tilted
    by (tilt_x, tilt_y) about x and y. The turbine-side carrier faces the runner from -z; its
    film frame is the global frame (land gap s/2 + u). The compressor-side carrier faces it
    from +z; its film frame is the global frame mirrored in z (x, y kept, z reversed), so that
    both pad geometries are given for runner motion in +phi when omega > 0; its land gap is
    s/2 - u and it sees the tilt (-tilt_x, -tilt_y). Both films should use the same
    ``clearance`` convention; each keeps its own warm start and history.

    Parameters
    ----------
    compressor, turbine : ThrustFilm
    total_clearance : float
        Sum of the two land gaps (m) with the runner centred, > 0.
    """

    def __init__(self, compressor, turbine, total_clearance):
        if not isinstance(compressor, ThrustFilm) or not isinstance(turbine, ThrustFilm):
            raise ValueError("compressor and turbine must be ThrustFilm instances")
        if compressor is turbine:
            raise ValueError("compressor and turbine must be two separate ThrustFilm objects")
        _finite("total_clearance", total_clearance, "m", 0.0, strict=True)
        self.compressor = compressor
        self.turbine = turbine
        self.total_clearance = float(total_clearance)
        self._kc = np.zeros(8)
        self._kt = np.zeros(8)
        self._kr = np.zeros(7)
        self.out = np.zeros(5)  #: net F_z, M_x, M_y, torque, h_min of the last solve

    def solve_kin(self, u, tilt_x, tilt_y, vu, wx, wy, omega, omega_carrier=0.0, dt=math.inf):
        """Hot path: solve both films; returns ``out`` = (F_z, M_x, M_y, torque, h_min)."""
        k = self._kr
        k[0] = u
        k[1] = tilt_x
        k[2] = tilt_y
        k[3] = vu
        k[4] = wx
        k[5] = wy
        k[6] = omega
        return self.solve_runner(k, dt, omega_carrier)

    def solve_runner(self, kin, dt=math.inf, omega_carrier=0.0):
        """Hot path: solve both films for the runner kinematics ``kin`` (u, tilt_x, tilt_y,
        vu, wx, wy, omega; m, rad, m/s, rad/s); returns ``out`` as ``solve_kin``."""
        split_runner(kin, 0.5 * self.total_clearance, omega_carrier, self._kc, self._kt)
        oc = self.compressor.solve_kin(self._kc, dt)
        ot = self.turbine.solve_kin(self._kt, dt)
        net_loads(oc, ot, self.out)
        return self.out

    def solve(self, u=0.0, tilt_x=0.0, tilt_y=0.0, vu=0.0, wx=0.0, wy=0.0, omega=0.0,
              omega_carrier=0.0, dt=math.inf):
        """Solve both films for the runner's kinematics; returns a DoubleActingResult."""
        vals = dict(u=u, tilt_x=tilt_x, tilt_y=tilt_y, vu=vu, wx=wx, wy=wy, omega=omega,
                    omega_carrier=omega_carrier)
        bad = [k for k, v in vals.items() if not np.isfinite(v)]
        if bad:
            raise ValueError(f"kinematics {bad} must be finite")
        o = self.solve_kin(u, tilt_x, tilt_y, vu, wx, wy, omega, omega_carrier, dt)
        return DoubleActingResult(force=o[0], moment=o[1:3].copy(), torque=o[3],
                                  compressor=self.compressor.result(),
                                  turbine=self.turbine.result())

    def commit(self):
        self.compressor.commit()
        self.turbine.commit()

    def reset(self):
        self.compressor.reset()
        self.turbine.reset()
