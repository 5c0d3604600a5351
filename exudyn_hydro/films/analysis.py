"""Operating point analysis of a journal film: static equilibrium, design numbers, K and C.

The classical bearing-design quantities of one steady operating point, computed with the
film solver itself (no tabulated charts):

* the static equilibrium of the journal under a given load (or the load and position that
  belong to a given eccentricity ratio);
* eccentricity ratio, attitude angle, Sommerfeld number, friction torque and coefficient,
  supply flow and side leakage, peak pressure and minimum film;
* the linearised stiffness and damping matrices K, C and their dimensionless forms.

Conventions follow ``exudyn_hydro.films.journal``: theta from x towards y, the journal
centre (ex, ey) relative to the bore, ``speed`` > 0 a counter-clockwise journal, forces on
the journal, the bore at rest. Every film solve is steady (``dt = inf``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from .. import constants as C
from .journal import JournalFilm, JournalResult

#: Largest eccentricity ratio the equilibrium search may visit: the film kernels limit the
#: gap to a floor of 1e-3 c, far beyond this the result would be contact, not a film.
EPS_SEARCH_MAX = 0.995
#: Largest eccentricity ratio accepted as input (and as a load-driven equilibrium).
EPS_INPUT_MAX = 0.99
#: Tolerance (rad) on the direction of the film force against the load. The film solver
#: converges to 1e-9 of the pressure span, which leaves ~1e-9 relative noise on the force
#: (measured: ~3e-10 rad on the force direction from different warm starts, 256x12).
ATTITUDE_TOL = 1e-8


@dataclass(frozen=True)
class OperatingPoint:
    """One steady operating point of a journal film (SI units; loads act on the journal).

    Definitions
    -----------
    W = |F|, the load magnitude; with ``load`` given, the film force balances it:
    F + W (cos a, sin a) = 0 for the load angle a.
    Attitude angle phi: angle from the load direction (cos a, sin a) to the line of
    centres (ex, ey), measured positive in the direction of rotation; the journal sits at
    angle a + sign(speed) phi. For a plain bearing 0 < phi < pi/2.
    Sommerfeld number S = eta N L D / W (R / c)^2 with N = |speed| / (2 pi) in rev/s,
    D = 2 R, eta the mean film viscosity.
    Friction coefficient mu = |T_journal| / (W R).
    Stiffness K_ij = -dF_i/dx_j and damping C_ij = -dF_i/dv_j (i, j in {x, y}), with
    dimensionless forms k_ij = K_ij c / W and c_ij = C_ij c |speed| / W.
    """

    speed: float                  #: journal angular speed (rad/s)
    load_angle: float             #: direction of the external load (rad)
    ex: float                     #: journal centre x relative to the bore (m)
    ey: float                     #: journal centre y relative to the bore (m)
    eccentricity: float           #: eccentricity ratio eps = |e| / c (-)
    attitude_angle: float         #: phi (rad), see the class docstring
    force: np.ndarray             #: film force (Fx, Fy) on the journal (N)
    load: float                   #: load magnitude W = |F| (N)
    force_residual: float         #: |F + W (cos a, sin a)| / W at the returned point (-)
    sommerfeld: float             #: S = eta N L D / W (R/c)^2, N in rev/s (-)
    friction_torque: float        #: friction torque on the journal about +z (N m)
    friction_coefficient: float   #: mu = |T| / (W R) (-)
    supply_flow: float            #: mass flow fed in by all supply features (kg/s)
    leakage_flow: float           #: side leakage, mass outflow through both edges (kg/s)
    supply_flow_volume: float     #: supply flow (m^3/s) at the film density
    leakage_flow_volume: float    #: side leakage (m^3/s) at the film density
    p_max: float                  #: largest gauge pressure (Pa)
    h_min: float                  #: smallest film thickness (m)
    viscosity: float              #: mean film viscosity used in S (Pa s)
    density: float                #: film density used for volume flows (kg/m^3)
    K: np.ndarray | None          #: stiffness (N/m), 2x2, None without ``coefficients``
    C: np.ndarray | None          #: damping (N s/m), 2x2, None without ``coefficients``
    k_dimless: np.ndarray | None  #: K c / W (-)
    c_dimless: np.ndarray | None  #: C c |speed| / W (-)
    position_step: float          #: finite-difference position step used for K (m)
    velocity_step: float          #: finite-difference velocity step used for C (m/s)
    n_solves: int                 #: film solves this analysis took
    result: JournalResult = field(repr=False)  #: the film solve at the operating point


# ---------------------------------------------------------------------- short bearing
def short_bearing_load(eps, viscosity, speed, radius, length, clearance):
    """Load capacity W (N) of the short (Ocvirk, pi-film) bearing.

    W = eta |omega| R L^3 / (4 c^2) eps / (1 - eps^2)^2 sqrt(16 eps^2 + pi^2 (1 - eps^2)).

    Parameters
    ----------
    eps : float
        Eccentricity ratio (-), 0 <= eps < 1.
    viscosity : float
        Dynamic viscosity (Pa s).
    speed : float
        Journal angular speed (rad/s).
    radius, length, clearance : float
        R, L, c (m).
    """
    e2 = eps * eps
    return (viscosity * abs(speed) * radius * length ** 3 / (4.0 * clearance ** 2)
            * eps / (1.0 - e2) ** 2 * math.sqrt(16.0 * e2 + math.pi ** 2 * (1.0 - e2)))


def short_bearing_attitude(eps):
    """Attitude angle (rad) of the short (Ocvirk) bearing: tan phi = pi sqrt(1-eps^2) / (4 eps).

    Parameters
    ----------
    eps : float
        Eccentricity ratio (-), 0 <= eps < 1.
    """
    return math.atan2(math.pi * math.sqrt(1.0 - eps * eps), 4.0 * eps)


def _short_bearing_eccentricity(W, eta, speed, R, L, c):
    """Eccentricity ratio (-) at which the short bearing carries W (N); capped at 0.98."""
    cap = 0.98
    if short_bearing_load(cap, eta, speed, R, L, c) <= W:
        return cap
    return optimize.brentq(lambda e: short_bearing_load(e, eta, speed, R, L, c) - W,
                           0.0, cap, xtol=1e-12)


# ---------------------------------------------------------------------- helpers
def _wrap(a):
    """Angle wrapped into [-pi, pi) (rad)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _finite_number(v):
    return (isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
            and math.isfinite(v))


class _Evaluator:
    """Steady film forces at given kinematics, counting solves and committing base points."""

    def __init__(self, film, speed):
        self.film = film
        self.speed = float(speed)
        self.n = 0

    def solve(self, ex, ey, vx=0.0, vy=0.0, commit=False):
        """Steady solve; returns the JournalResult. ``commit``: accept as warm start."""
        r = self.film.solve(ex=ex, ey=ey, vx=vx, vy=vy, omega_journal=self.speed,
                            dt=math.inf)
        self.n += 1
        if commit:
            self.film.commit()
        return r

    def force(self, ex, ey, vx=0.0, vy=0.0, commit=False):
        return self.solve(ex, ey, vx, vy, commit).force

    def position_jacobian(self, ex, ey, dx):
        """dF/d(ex, ey) (N/m) by central differences; base state must be committed."""
        J = np.empty((2, 2))
        for j in range(2):
            d = np.zeros(2)
            d[j] = dx
            fp = self.force(ex + d[0], ey + d[1])
            fm = self.force(ex - d[0], ey - d[1])
            J[:, j] = (fp - fm) / (2.0 * dx)
        return J

    def velocity_jacobian(self, ex, ey, dv):
        """dF/d(vx, vy) (N s/m) by central differences; base state must be committed."""
        J = np.empty((2, 2))
        for j in range(2):
            d = np.zeros(2)
            d[j] = dv
            fp = self.force(ex, ey, d[0], d[1])
            fm = self.force(ex, ey, -d[0], -d[1])
            J[:, j] = (fp - fm) / (2.0 * dv)
        return J


def _attitude_error(F, a):
    """Angle (rad) by which the film force F misses the direction opposite to the load a."""
    return _wrap(math.atan2(F[1], F[0]) - (a + math.pi))


def _solve_attitude(ev, e, a, psi0, tol):
    """Journal angle psi (rad) at radius e (m) whose film force points against the load a.

    Secant iteration on the attitude error (rad) from psi0, to |error| < tol; for a plain
    bore the error is psi - psi* up to discretisation, so two or three solves suffice.
    Falls back to a scan over the circle plus brentq. Commits every base point.
    """
    def err(psi):
        F = ev.force(e * math.cos(psi), e * math.sin(psi), commit=True)
        return _attitude_error(F, a)

    x0, b0 = psi0, err(psi0)
    best_b, best_x = abs(b0), x0
    if best_b < tol:
        return x0
    x1 = x0 - b0
    b1 = err(x1)
    for _ in range(25):
        if abs(b1) < best_b:
            best_b, best_x = abs(b1), x1
        if best_b < tol:
            return best_x
        if b1 == b0:
            break
        x2 = x1 - b1 * (x1 - x0) / (b1 - b0)
        if not math.isfinite(x2) or abs(x2 - x1) > 1.0:
            x2 = x1 - b1           # safeguard: the fixed-point step of the plain bore
        x0, b0 = x1, b1
        x1, b1 = x2, err(x2)
    # scan for a sign change of the error that is a root, not the +-pi jump
    n = 36
    grid = best_x + np.linspace(-math.pi, math.pi, n + 1)
    vals = [err(p) for p in grid]
    for k in range(n):
        if vals[k] * vals[k + 1] < 0 and abs(vals[k] - vals[k + 1]) < math.pi:
            psi = optimize.brentq(err, grid[k], grid[k + 1], xtol=1e-14)
            if abs(err(psi)) < tol:
                return psi
    raise RuntimeError("operating_point: no journal angle found at which the film force "
                       f"opposes the load direction {a!r} rad within {tol:.1e} rad "
                       f"(eccentricity {e!r} m; best {best_b:.2e} rad)")


# ---------------------------------------------------------------------- main entry
def operating_point(film, speed, eccentricity=None, load=None, load_angle=-math.pi / 2,
                    coefficients=True, fd_step=0.05, force_tol=1e-7):
    """Steady operating point of a journal film: equilibrium, design numbers, K and C.

    Exactly one of ``eccentricity`` and ``load`` is given:

    * ``load`` W: the static equilibrium (ex, ey) at which film force + load = 0, the load
      acting on the journal in the direction ``load_angle``. Found with
      ``scipy.optimize.root`` (hybr, Jacobian by finite differences of the film) on
      (ex, ey), mapped so that |e| < 0.995 c throughout, from a short-bearing (Ocvirk)
      initial guess corrected by two film solves; a nested fall-back (attitude at fixed
      eps, then eps by brentq) covers cases where hybr stalls.
    * ``eccentricity`` eps: the journal sits at |e| = eps c with the line of centres free:
      the attitude angle is iterated until the film force points exactly against
      ``load_angle``; the load is then W = |F| (the load this bearing carries at eps).
      With eps = 0 the journal is centred and no angle is iterated: attitude NaN,
      W = |F| (zero for a plain bore: S and mu are then inf, k and c NaN), and
      ``force_residual`` tells how far F is from opposing ``load_angle``.
      Raises RuntimeError if no angle at |e| = eps c turns F against the load (e.g. a
      supply pressure's force dominates).

    Afterwards the film is left committed at the operating point (a warm start for what
    follows). K and C come from central differences of steady solves about the committed
    equilibrium field (perturbed solves are never committed), with the steps

        dx = fd_step c max(min(eps, 1 - eps), 0.01),      dv = dx |speed|.

    Why these: the force varies on the length min(e, c - e) -- the minimum film c - e, and
    the radius e on which a perpendicular step turns the line of centres and with it the
    cavitation boundary; dv is the squeeze velocity that matches dx in the Reynolds
    equation (dh/dt against omega/2 dh/dtheta). Why fd_step = 0.05 and not 1e-3: every
    cavitating model (half-Sommerfeld, Reynolds, JFO, two-phase) moves its film boundary
    cell by cell, so the discrete force is piecewise smooth with a kink each time a cell
    switches. A step much smaller than one cell of boundary motion returns the one-sided
    derivative of one cell configuration, which is off by O(1/n_circ): measured against
    the closed-form short bearing (L/D = 0.05, eps = 0.6, half-Sommerfeld) with
    fd_step = 1e-3 the worst coefficient erred by 1.7 % to 27 % on 128 to 512 cells,
    jumping with the grid. fd_step = 0.05 moves the boundary by ~0.05 rad, about a cell
    at 128 cells, which averages the kinks (worst 1.5 % over 128 to 512 cells), at a
    truncation error <= 0.5 % (central differences of the closed form, eps 0.1 to 0.95).
    The solver noise (1e-9 of the pressure span) is negligible at that step. For a full
    film ('none'), whose force is smooth, fd_step = 1e-3 is exact to ~1e-6.

    Parameters
    ----------
    film : JournalFilm
        The film (any cavitation model, supply and bore profile); its state is used as the
        first warm start and is left committed at the operating point.
    speed : float
        Journal angular speed (rad/s), finite and nonzero; > 0 counter-clockwise. The bore
        is at rest.
    eccentricity : float or None
        Eccentricity ratio eps (-) in [0, 0.99].
    load : float or None
        Static load magnitude W (N), finite and > 0.
    load_angle : float
        Direction (rad, from x towards y) in which the load acts on the journal; default
        -pi/2, gravity along -y.
    coefficients : bool
        Compute K and C (8 extra solves); otherwise they are None.
    fd_step : float
        Relative finite-difference step (-) in (0, 0.2], see above.
    force_tol : float
        Force balance (-) the ``load`` equilibrium must reach:
        |F + W u| <= force_tol max(W, p_max 2 R L). The second term, the peak pressure on
        the projected area, is the scale of the solver's force noise; it matters only
        for light loads on films with a supply pressure.

    Returns
    -------
    OperatingPoint
    """
    if not isinstance(film, JournalFilm):
        raise ValueError(f"film must be a JournalFilm, got {type(film).__name__}")
    if not _finite_number(speed) or speed == 0:
        raise ValueError(f"speed must be a finite, nonzero angular speed (rad/s), "
                         f"got {speed!r}")
    if (eccentricity is None) == (load is None):
        raise ValueError("give exactly one of eccentricity (ratio in [0, 0.99]) and "
                         "load (N, finite > 0)")
    if eccentricity is not None and not (_finite_number(eccentricity)
                                         and 0.0 <= eccentricity <= EPS_INPUT_MAX):
        raise ValueError(f"eccentricity must be a ratio in [0, {EPS_INPUT_MAX}], "
                         f"got {eccentricity!r}")
    if load is not None and not (_finite_number(load) and load > 0):
        raise ValueError(f"load must be a finite force > 0 N, got {load!r}")
    if not _finite_number(load_angle):
        raise ValueError(f"load_angle must be a finite angle (rad), got {load_angle!r}")
    if not (_finite_number(fd_step) and 0 < fd_step <= 0.2):
        raise ValueError(f"fd_step must lie in (0, 0.2], got {fd_step!r}")
    if not (_finite_number(force_tol) and 0 < force_tol < 1):
        raise ValueError(f"force_tol must lie in (0, 1), got {force_tol!r}")
    if (film.model == C.Cavitation.JFO and not film.supply
            and not ("open" in film.edges and film.p_ambient > film.p_cavitation)):
        # the mass-conserving film takes oil in only through a supply feature or an edge
        # above the cavitation pressure; without either its steady state is the dry film
        # (p = p_cav everywhere, no load), which the iteration approaches without end
        raise ValueError("a steady 'jfo' film needs a supply feature (feed hole or groove) "
                         "or an open edge with p_ambient > p_cavitation: without one it "
                         "runs dry and carries no load")

    speed = float(speed)
    a = float(load_angle)
    sgn = 1.0 if speed > 0 else -1.0
    g = film.geometry
    R, L, c = g.radius, g.length, g.clearance
    state = film.get_state()
    T = state["temperature"]
    eta = float(np.mean(film.lubricant.viscosity(T)))
    rho = float(film.lubricant.density(float(np.mean(T))))
    ev = _Evaluator(film, speed)
    u = np.array([math.cos(a), math.sin(a)])

    if eccentricity is not None:
        eps = float(eccentricity)
        e = eps * c
        if eps == 0.0:
            ex = ey = 0.0
        else:
            psi0 = a + sgn * short_bearing_attitude(eps)
            psi = _solve_attitude(ev, e, a, psi0, tol=ATTITUDE_TOL)
            ex, ey = e * math.cos(psi), e * math.sin(psi)
    else:
        W = float(load)
        (ex, ey), state = _equilibrium(ev, W, a, u, sgn, eta, R, L, c, force_tol)
        film.set_state(state)    # the converged field at the equilibrium as warm start

    # the operating point itself: solve, commit, record
    res = ev.solve(ex, ey, commit=True)
    F = res.force.copy()
    e = math.hypot(ex, ey)
    eps = e / c
    if load is None:
        W = float(np.hypot(F[0], F[1]))
    resid = float(np.hypot(*(F + W * u)) / W) if W > 0 else 0.0
    if load is not None and resid * W > 10.0 * force_tol * _balance_scale(W, res, R, L):
        raise RuntimeError(f"operating_point: equilibrium force balance {resid:.2e} (of W) "
                           f"misses force_tol {force_tol:.1e}")
    attitude = sgn * _wrap(math.atan2(ey, ex) - a) if e > 0 else math.nan

    T_j = float(res.torque_journal)
    N = abs(speed) / (2.0 * math.pi)
    if W > 0:
        S = eta * N * L * 2.0 * R / W * (R / c) ** 2
        mu = abs(T_j) / (W * R)
    else:
        S = mu = math.inf
    supply = float(np.sum(res.flow_supply))
    leak = float(np.sum(res.flow_edges))

    K = Cm = kd = cd = None
    dx = fd_step * c * max(min(eps, 1.0 - eps), 0.01)
    dv = dx * abs(speed)
    if coefficients:
        K = -ev.position_jacobian(ex, ey, dx)
        Cm = -ev.velocity_jacobian(ex, ey, dv)
        with np.errstate(divide="ignore", invalid="ignore"):
            kd = K * c / W if W > 0 else np.full((2, 2), math.nan)
            cd = Cm * c * abs(speed) / W if W > 0 else np.full((2, 2), math.nan)
    # leave the film committed at the operating point (perturbations are never committed)
    return OperatingPoint(
        speed=speed, load_angle=a, ex=float(ex), ey=float(ey), eccentricity=eps,
        attitude_angle=attitude, force=F, load=W, force_residual=resid, sommerfeld=S,
        friction_torque=T_j, friction_coefficient=mu, supply_flow=supply,
        leakage_flow=leak, supply_flow_volume=supply / rho, leakage_flow_volume=leak / rho,
        p_max=float(res.p_max), h_min=float(res.h_min), viscosity=eta, density=rho, K=K,
        C=Cm, k_dimless=kd, c_dimless=cd, position_step=dx, velocity_step=dv,
        n_solves=ev.n, result=res)


# ---------------------------------------------------------------------- load equilibrium
def _to_position(z, c):
    """Map z in R^2 to e = c eps_max tanh|z| z/|z| (m) and de/dz (m), so that |e| < c."""
    rho = math.hypot(z[0], z[1])
    em = EPS_SEARCH_MAX * c
    if rho < 1e-12:
        return em * z, em * np.eye(2)
    f = math.tanh(rho)
    fp = 1.0 - f * f
    zh = z / rho
    pos = em * f * zh
    J = em * ((f / rho) * np.eye(2) + (fp - f / rho) * np.outer(zh, zh))
    return pos, J


def _from_position(ex, ey, c):
    e = math.hypot(ex, ey)
    eps = min(e / c, EPS_SEARCH_MAX * (1 - 1e-9)) / EPS_SEARCH_MAX
    if e == 0:
        return np.zeros(2)
    rho = math.atanh(eps)
    return np.array([ex, ey]) / e * rho


def _balance_scale(W, res, R, L):
    """Force (N) against which the balance is measured: max(W, p_max 2 R L).

    The film's pressure converges to a fraction of its span, so its force noise scales
    with the peak pressure on the projected area, which a supply pressure can make much
    larger than a light load.
    """
    return max(W, abs(res.p_max) * 2.0 * R * L)


def _equilibrium(ev, W, a, u, sgn, eta, R, L, c, force_tol):
    """Static equilibrium (ex, ey) (m) with film force + W u = 0.

    Returns the position and the committed film state (warm start) found there.
    """
    film = ev.film
    # short-bearing guess, corrected twice by the ratio of the film's to Ocvirk's load
    eps0 = _short_bearing_eccentricity(W, eta, ev.speed, R, L, c)
    psi0 = a + sgn * short_bearing_attitude(eps0)
    for _ in range(2):
        F = ev.force(eps0 * c * math.cos(psi0), eps0 * c * math.sin(psi0), commit=True)
        ratio = math.hypot(F[0], F[1]) / short_bearing_load(eps0, eta, ev.speed, R, L, c)
        if not (ratio > 0 and math.isfinite(ratio)):
            break
        psi0 = psi0 - _attitude_error(F, a)
        eps0 = _short_bearing_eccentricity(W / ratio, eta, ev.speed, R, L, c)
    best = {}

    def reset_best():
        best.update(err=math.inf, pos=None, state=None)

    def fun(z):
        pos, _ = _to_position(z, c)
        res = ev.solve(pos[0], pos[1], commit=True)
        r = (res.force + W * u) / W
        err = math.hypot(r[0], r[1]) * W / _balance_scale(W, res, R, L)
        if err < best["err"]:
            best.update(err=err, pos=pos.copy(), state=film.get_state())
        return r

    def jac(z):
        pos, dpos = _to_position(z, c)
        ev.force(pos[0], pos[1], commit=True)   # base of the perturbations
        dx = 1e-3 * max(c - math.hypot(pos[0], pos[1]), 1e-3 * c)
        return ev.position_jacobian(pos[0], pos[1], dx) @ dpos / W

    def polish(pos, maxfev):
        reset_best()
        try:
            optimize.root(fun, _from_position(pos[0], pos[1], c), jac=jac, method="hybr",
                          options=dict(xtol=1e-12, maxfev=maxfev))
        except (RuntimeError, ArithmeticError, FloatingPointError):
            pass
        return best["err"] <= force_tol

    if polish((eps0 * c * math.cos(psi0), eps0 * c * math.sin(psi0)), 60):
        return _check_capacity(best["pos"], c, W), best["state"]
    eps_b = math.hypot(*best["pos"]) / c if best["pos"] is not None else eps0

    # fall-back: attitude at fixed eps (1-D), eps from |F(eps)| = W (1-D, monotone)
    psi = [psi0]

    def excess(eps):
        psi[0] = _solve_attitude(ev, eps * c, a, psi[0], tol=ATTITUDE_TOL)
        F = ev.force(eps * c * math.cos(psi[0]), eps * c * math.sin(psi[0]), commit=True)
        return math.log(math.hypot(F[0], F[1]) / W)

    hi = EPS_INPUT_MAX
    f_hi = excess(hi)
    if f_hi < 0:
        raise ValueError(f"load {W!r} N exceeds what the film carries at eccentricity "
                         f"{EPS_INPUT_MAX} ({W * math.exp(f_hi):.4g} N at speed "
                         f"{ev.speed!r} rad/s)")
    lo = None
    for k in range(1, 12):
        trial = min(eps_b, 0.9) * 0.5 ** k
        try:
            if excess(trial) < 0:
                lo = trial
                break
        except RuntimeError:     # no attitude exists there (e.g. a groove's force dominates)
            continue
    if lo is None:
        raise RuntimeError(f"operating_point: no equilibrium bracket found for load {W!r} N")
    eps = optimize.brentq(excess, lo, hi, xtol=1e-13, rtol=1e-13)
    psi_eq = _solve_attitude(ev, eps * c, a, psi[0], tol=ATTITUDE_TOL)
    # polish the 2-D balance from the fall-back point
    if not polish((eps * c * math.cos(psi_eq), eps * c * math.sin(psi_eq)), 30):
        raise RuntimeError(f"operating_point: no equilibrium within force_tol {force_tol:.1e}"
                           f" (best relative force balance {best['err']:.2e})")
    return _check_capacity(best["pos"], c, W), best["state"]


def _check_capacity(pos, c, W):
    eps = math.hypot(pos[0], pos[1]) / c
    if eps > EPS_INPUT_MAX:
        raise ValueError(f"load {W!r} N drives the journal to eccentricity {eps:.4f} > "
                         f"{EPS_INPUT_MAX}: beyond the range of a film bearing")
    return float(pos[0]), float(pos[1])


# ---------------------------------------------------------------------- stability
@dataclass(frozen=True)
class RigidRotorStability:
    """Linear stability of a rigid symmetric rotor on identical films (Lund's criterion).

    A rigid rotor of mass ``2 m`` on two bearings, each carrying W = m g at the operating
    point, whirls in its cylindrical mode with m s^2 + C s + K = 0 (per bearing). Written
    with the dimensionless coefficients k_ij = K_ij c / W, c_ij = C_ij c omega / W, the
    threshold of instability is the purely imaginary root s = i gamma omega, which gives

        k_eq    = (k_xx c_yy + k_yy c_xx - k_xy c_yx - k_yx c_xy) / (c_xx + c_yy)
        gamma^2 = ((k_xx - k_eq)(k_yy - k_eq) - k_xy k_yx) / (c_xx c_yy - c_xy c_yx)
        M_crit  = k_eq / gamma^2      (the critical mass parameter m c omega^2 / W)

    gamma is the whirl ratio (whirl frequency / speed) at the threshold. The rotor is
    stable when m c omega^2 / W < M_crit; where gamma^2 <= 0 or k_eq <= 0 it is stable
    for every mass (M_crit = inf). J. W. Lund, "The stability of an elastic rotor in
    journal bearings with flexible, damped supports", J. Appl. Mech. 32 (1965); the short
    pi-film bearing is stable for every mass above eps = 0.756.
    """

    stiffness_equivalent: float      #: k_eq (-)
    whirl_ratio_squared: float       #: gamma^2 (-)
    whirl_ratio: float               #: gamma (-), NaN where gamma^2 <= 0
    critical_mass_parameter: float   #: M_crit = m c omega^2 / W at the threshold (-)

    def is_stable(self, mass, speed, load, clearance):
        """True if a journal mass ``mass`` (kg per bearing) at ``speed`` (rad/s) with the
        bearing load ``load`` (N) and ``clearance`` (m) lies below the threshold."""
        return mass * clearance * speed ** 2 / load < self.critical_mass_parameter


def rigid_rotor_stability(op):
    """Lund's stability threshold of a rigid symmetric rotor at an ``OperatingPoint``
    (computed with ``coefficients=True``); see ``RigidRotorStability``."""
    if not isinstance(op, OperatingPoint) or op.k_dimless is None or op.c_dimless is None:
        raise ValueError("op must be an OperatingPoint computed with coefficients=True")
    return stability_from_coefficients(op.k_dimless, op.c_dimless)


def stability_from_coefficients(k, c):
    """``RigidRotorStability`` from dimensionless 2x2 stiffness ``k`` and damping ``c``."""
    k = np.asarray(k, dtype=float)
    c = np.asarray(c, dtype=float)
    if k.shape != (2, 2) or c.shape != (2, 2) or not (np.all(np.isfinite(k))
                                                      and np.all(np.isfinite(c))):
        raise ValueError("k and c must be finite 2x2 arrays (dimensionless coefficients)")
    (kxx, kxy), (kyx, kyy) = k
    (cxx, cxy), (cyx, cyy) = c
    keq = (kxx * cyy + kyy * cxx - kxy * cyx - kyx * cxy) / (cxx + cyy)
    g2 = ((kxx - keq) * (kyy - keq) - kxy * kyx) / (cxx * cyy - cxy * cyx)
    stable_always = g2 <= 0.0 or keq <= 0.0
    return RigidRotorStability(
        stiffness_equivalent=float(keq), whirl_ratio_squared=float(g2),
        whirl_ratio=math.sqrt(g2) if g2 > 0 else math.nan,
        critical_mass_parameter=math.inf if stable_always else float(keq / g2))
