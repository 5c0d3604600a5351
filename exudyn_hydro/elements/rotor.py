"""Exudyn element for the linear Timoshenko rotor, linear bearings and the run helper.

Representation (see ``../shared/EXUDYN_NOTES.md``): one ``NodeGenericODE2`` per shaft
station with its 5 dofs (ux, uy, phi_x, phi_y, uz) and one ``ObjectGenericODE2`` over all
stations, with the constant mass, stiffness and damping matrices (dense). Object dof
``5 * station + k`` is coordinate k of node ``nodes[station]``. The object solves::

    M q'' + D q' + K q = f_grav + f_user(t, q, q')
    f_user = -Omega(t) G q' - dOmega/dt G q + f_unbalance(t) + sum of registered forces

For a constant speed Omega G is folded into the damping matrix and only the unbalance and
the registered forces remain in the user function. The ``jacobianUserFunction`` returns
Exudyn's convention ``fODE2 * (-df_user/dq) + fODE2_t * (-df_user/dq')`` (K and D are added
by Exudyn): ``fODE2 dOmega G + fODE2_t Omega G`` minus the registered force Jacobians.

Bearing elements attach through ``RotorModel.add_force`` (a Python callable
``force(t, q, q_t) -> (dofs, f)`` on object-local dof indices ``5 * station + k``, with an
optional ``jacobian(t, q, q_t) -> (dofs, df/dq, df/dq_t)``), so that every film of the rotor
is evaluated inside one user-function call. The per-station nodes also carry coordinate
markers for Exudyn's own coordinate connectors, loads and sensors.

Units SI throughout; forces and moments act on the rotor.
"""
from __future__ import annotations

import math

import numpy as np
import exudyn as exu
from exudyn.itemInterface import (NodeGenericODE2, ObjectGenericODE2, VObjectGenericODE2,
                                  MarkerNodeCoordinate)

from ..rotor.timoshenko import Rotor, assemble, gravity_load, whirl_eigenvalues, DOFS_PER_NODE
from .._checks import check_integer
from ..rotor.speed import check_speed_profile
from ._threads import HookRunner
from ._coupling import held_differences
from ..kernels import coupling_maps as CM
from .predictor import predicted_accelerations

__all__ = ["CreateRotor", "CreateLinearBearing", "RotorModel", "AddStepFunction",
           "RotorSimulationSettings", "SolveRotor"]

_ROTOR_KEY = "exudyn_hydro"
#: A step with this many force calls (2 Newton iterations) renews a Jacobian that is at
#: least JACOBIAN_MIN_AGE steps old for the next step. Modified Newton otherwise keeps a
#: Jacobian for as long as it converges within maxModifiedNewtonIterations: the Jeffcott
#: bench kept the one of its violent start for hundreds of steps, contracting 0.25 per
#: iteration instead of 0.004. scripts/bench_bearings.py, force calls per step (Jeffcott /
#: semi-floating ring), with film evaluations per film and step: never 4.26 / 4.29 (4.26 /
#: 4.85); (4, 5) 2.83 / 3.65 (2.90 / 5.06: 0.185 Jacobians per step); (4, 10) 2.82 / 3.84
#: (2.90 / 4.71); (4, 20) 2.94 / 4.12; (5, 5) 3.29 / 3.88 -- all from Exudyn's zero-
#: acceleration prediction. With the acceleration predictor (elements.predictor) a step
#: that converges takes 2 calls, and film iterations per film and step are: (4, 10) 9.4 /
#: 14.9; (4, 5) 9.4 / 15.6; (3, 5) 8.0 / 17.3; (3, 10) 8.0 / 15.2; (3, 20) 8.0 / 15.0
#: (2.02 / 3.60 force calls). The run-up renews on Omega already.
#: Session 21, with Newton's Jacobians at half the film solves
#: (_coupling.NEWTON_DIRECTION_DIFFERENCES) and RESIDUAL_FACTOR 300, 1000 steps: the
#: two-phase ring takes (3, 20) 2.69 force calls, 0.053 Jacobians and 34.7 film
#: iterations per step, (3, 10) 2.55, 0.076, 34.3, (3, 5) 2.43, 0.105, 34.3 -- the
#: same work; the Jeffcott rotor (200 steps) 1.45 iterations per solve at (3, 20) and
#: 1.91 at (3, 5) (649 against 759 us a step), with the same four Jacobians in 400 steps.
SLOW_STEP_CALLS = 3
JACOBIAN_MIN_AGE = 20


class RotorModel:
    """Python side of one rotor object: matrices, speed profile, unbalance, force hooks.

    Attributes (SI): ``rotor``, ``speed_profile``, ``n_dof``, ``M``, ``K`` (shaft and
    bearings), ``D`` (Rayleigh plus bearings, without Omega G), ``G`` (per unit Omega),
    ``f_gravity``. The item indices live in the dict that ``CreateRotor`` returns.
    """

    def __init__(self, rotor, speed_profile, M, K, D, G, f_gravity, jacobian_update,
                 acceleration_term=True):
        self.rotor = rotor
        self.speed_profile = speed_profile
        self.n_dof = rotor.n_dof
        self.M, self.K, self.D, self.G = M, K, D, G
        self.f_gravity = f_gravity
        self.jacobian_update = jacobian_update
        self.acceleration_term = bool(acceleration_term)
        self._const = bool(getattr(speed_profile, "is_constant", False))
        self._unbalances = [(DOFS_PER_NODE * b.node, float(b.magnitude), float(b.angle))
                            for b in rotor.unbalances if b.magnitude > 0.0]
        self._forces = []            # list of (force, jacobian)
        self._force_pairs = []       # (force, addInto or None)
        self._safe = []              # per force: may run on a worker thread
        #: Evaluates the registered forces and Jacobians; the thread-safe ones (the
        #: bearing elements' films) on ``hooks.threads`` threads when a call's films take
        #: long enough (default 2 where the process may use two CPUs; see
        #: ``elements._threads``).
        self.hooks = HookRunner()
        self._zeros = np.zeros((self.n_dof, self.n_dof))
        self._omega_jac = None       # Omega at the last Jacobian update
        self.mbs = None
        self.object = None
        self.body_nodes = []         # extra bodies appended by add_body (rings, housings)
        self.gravity = np.zeros(3)
        self.force_calls = 0
        self.jacobian_calls = 0
        self.newton_rate = None
        self._calls_mark = 0
        self._jac_mark = 0
        self._jac_age = 0
        #: Force calls in one step from which the next step starts with a fresh Jacobian
        #: (None: never); see ``pre_step``.
        self.slow_step_calls = SLOW_STEP_CALLS
        #: Steps a Jacobian is kept at least before ``slow_step_calls`` renews it.
        self.jacobian_min_age = JACOBIAN_MIN_AGE

    # ---- matrices that Exudyn holds --------------------------------------------------
    @property
    def damping_matrix(self):
        """The object's damping matrix: D, plus Omega G for a constant speed."""
        if self._const:
            return self.D + self.speed_profile.omega(0.0) * self.G
        return self.D

    def _push_matrices(self):
        if self.mbs is None:
            return
        self.mbs.SetObjectParameter(self.object, "stiffnessMatrix", self.K)
        self.mbs.SetObjectParameter(self.object, "dampingMatrix", self.damping_matrix)

    def add_stiffness_damping(self, dofs, K, D):
        """Add constant stiffness and damping blocks (rows and columns ``dofs``); before
        ``mbs.Assemble()``."""
        dofs = np.asarray(dofs, dtype=np.int64)
        ix = np.ix_(dofs, dofs)
        self.K = self.K.copy(); self.D = self.D.copy()
        self.K[ix] += K
        self.D[ix] += D
        self._push_matrices()

    # ---- hooks -------------------------------------------------------------------------
    def add_force(self, force, jacobian=None, threadSafe=False, addInto=None):
        """Register a force on the rotor; returns its index.

        ``force(t, q, q_t) -> (dofs, f)``: ``q``, ``q_t`` are ndarrays over all rotor dofs
        (do not modify them), ``dofs`` an int array of object-local dof indices
        (``5 * station + k``), ``f`` the generalised forces added there (N, N m; the
        entries of a dof listed twice add up).

        ``jacobian(t, q, q_t) -> (dofs, dfdq, dfdq_t)``: the derivatives of those forces
        with respect to the coordinates and velocities of the same ``dofs``
        (len(dofs) x len(dofs)); or the string ``"numerical"`` for central differences over
        ``dofs`` (2 force calls per dof); or None (no contribution: Newton then relies on
        its iterations -- acceptable for weak forces only).

        ``threadSafe``: the hook touches only its own state (and releases the interpreter
        in its heavy part, as numba ``nogil`` kernels do), so it may run concurrently with
        other thread-safe hooks (``hooks``); the bearing elements register their films so.

        ``addInto(t, q, q_t, omega, f)``: optionally, the same forces added into the
        rotor's force vector ``f`` in place (omega: the rotor speed at t, rad/s), which
        the force function then calls instead of ``force`` while the hooks run on one
        thread: the bearing elements' path, without the (dofs, f) round trip.
        """
        if not callable(force):
            raise ValueError(f"force must be callable f(t, q, q_t) -> (dofs, f), got {force!r}")
        if not (jacobian is None or jacobian == "numerical" or callable(jacobian)):
            raise ValueError("jacobian must be None, 'numerical' or a callable "
                             f"(t, q, q_t) -> (dofs, dfdq, dfdq_t), got {jacobian!r}")
        if not (addInto is None or callable(addInto)):
            raise ValueError(f"addInto must be None or callable (t, q, q_t, omega, f), got "
                             f"{addInto!r}")
        self._forces.append((force, jacobian))
        self._safe.append(bool(threadSafe))
        self._force_pairs.append((force, addInto))
        self._force_hooks = [f for f, _ in self._forces]
        self._jacobian_hooks = [_jacobian_hook(f, j) for f, j in self._forces]
        self._install_user_functions()
        return len(self._forces) - 1

    # ---- Exudyn user functions --------------------------------------------------------
    def rhs(self, t, q, q_t):
        """f_user(t, q, q_t) as an ndarray (everything except M, D, K, gravity).

        Written for small per-call overhead (this runs ~2x per step): the coordinates are
        converted to arrays only when needed, the few unbalances are summed with scalar
        math (np.cos on a 2-element array costs more than the loop).
        """
        sp = self.speed_profile
        om = sp.omega(t)
        if self._const:
            f = np.zeros(self.n_dof)
            dom = 0.0
        else:
            q = np.asarray(q); q_t = np.asarray(q_t)
            dom = sp.acceleration(t)
            if self.acceleration_term and dom != 0.0:
                f = -(self.G @ (om * q_t + dom * q))
            else:
                f = -om * (self.G @ q_t)
        if self._unbalances:
            phi = sp.angle(t)
            w2 = om * om
            for ix, me, beta in self._unbalances:
                psi = phi + beta
                c, s = math.cos(psi), math.sin(psi)
                f[ix] += me * (w2 * c + dom * s)
                f[ix + 1] += me * (w2 * s - dom * c)
        if self._forces:
            q = np.asarray(q); q_t = np.asarray(q_t)
            hooks = self.hooks
            if not hooks.wants_threads(self._force_hooks):
                # one thread, a light call or late workers: the elements' add_into path
                hooks.serial(self._force_hooks, self._serial_forces, t, q, q_t, om, f)
            else:
                for dofs, fh in hooks.run_threaded(self._force_hooks, self._safe, t, q,
                                                   q_t):
                    _add_hook_forces(f, dofs, fh)
        return f

    def _serial_forces(self, t, q, q_t, om, f):
        """The registered forces into f on this thread, in registration order (the
        elements' ``add_into`` where they have one)."""
        for hook, adder in self._force_pairs:
            if adder is None:
                _add_hook_forces(f, *hook(t, q, q_t))
            else:
                adder(t, q, q_t, om, f)

    def _needs_force_function(self):
        return (not self._const) or bool(self._unbalances) or bool(self._forces)

    def _install_user_functions(self):
        """Give the object its force function only when there is something to compute
        (a constant-speed rotor without unbalance or hooks runs on its matrices alone,
        8.7 instead of 24 us per step at 50 dofs)."""
        if self.mbs is not None and self._needs_force_function():
            self.mbs.SetObjectParameter(self.object, "forceUserFunction",
                                        self.force_user_function)

    def force_user_function(self, mbs, t, itemNumber, q, q_t):
        self.force_calls += 1
        return self.rhs(t, q, q_t)

    def jacobian_user_function(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.jacobian_calls += 1
        sp = self.speed_profile
        if self._const and not self._forces:
            return self._zeros
        if self._const:
            J = np.zeros((self.n_dof, self.n_dof))
        else:
            om, dom = sp.omega(t), sp.acceleration(t)
            self._omega_jac = om
            if not self.acceleration_term:
                dom = 0.0
            J = (fODE2 * dom + fODE2_t * om) * self.G
        if self._forces:
            q = np.asarray(q); q_t = np.asarray(q_t)
            # Newton's ratio of rate to position increments (1/s), for this request only:
            # the bearings' Jacobians inside time integration differentiate along it
            # (elements._coupling, NEWTON_DIRECTION_DIFFERENCES, only inside
            # held_differences, so not in a linearisation); None where a factor is zero
            self.newton_rate = fODE2_t / fODE2 if fODE2 > 0.0 and fODE2_t > 0.0 else None
            try:
                for res in self.hooks.run(self._jacobian_hooks, self._safe, t, q, q_t):
                    if res is None:
                        continue
                    _add_hook_jacobian(J, *res, fODE2, fODE2_t)
            finally:
                self.newton_rate = None
        return J

    def pre_step(self, mbs, t):
        """Ask for a Jacobian update (modified Newton keeps the Jacobian otherwise) when
        Omega has moved by more than ``jacobian_update`` (relative) since the last one, or
        when the last step needed ``slow_step_calls`` force calls or more (a stale
        Jacobian: Newton contracts by ~0.25 per iteration instead of ~0.004) and the
        Jacobian is at least ``jacobian_min_age`` steps old."""
        calls = self.force_calls - self._calls_mark
        self._calls_mark = self.force_calls
        if self.jacobian_calls != self._jac_mark:
            self._jac_mark = self.jacobian_calls
            self._jac_age = 0
        else:
            self._jac_age += 1
        if (self.slow_step_calls is not None and calls >= self.slow_step_calls
                and self._jac_age >= self.jacobian_min_age):
            mbs.solverSignalJacobianUpdate = True
            return True
        if self._const or self.jacobian_update is None or self._omega_jac is None:
            return True
        om = self.speed_profile.omega(t)
        if abs(om - self._omega_jac) > self.jacobian_update * max(abs(self._omega_jac), 1.0):
            mbs.solverSignalJacobianUpdate = True
        return True

    # ---- helpers -------------------------------------------------------------------
    def add_body(self, massDiagonal, name="body", initialCoordinates=None,
                 initialVelocities=None, gravityForce=None):
        """Append a rigid body (bushing, ring, housing) to this rotor's object; before
        ``mbs.Assemble()``.

        The body gets its own ``NodeGenericODE2`` with ``len(massDiagonal)`` coordinates
        (for a bearing ring: x, y, phi_x, phi_y in m and rad, optionally its spin angle
        about z in rad) and is appended to the object's ``nodeNumbers``, so that its
        coordinates follow the rotor's in the object (local dof ``n_dof_before + k``) and
        a bearing film between a shaft station and the body is computed -- force and
        Jacobian, including the shaft-body coupling blocks -- inside the rotor's one
        ``ObjectGenericODE2``. Exudyn's ``jacobianUserFunction`` only covers its own
        object's coordinates; this is why bodies that films couple to the shaft live here.

        ``massDiagonal``: mass (kg) and inertias (kg m^2) per coordinate, all > 0;
        ``gravityForce``: constant generalised force per coordinate (N, N m), default from
        the rotor's gravity on the first two (translational) coordinates.
        Returns (node index, object-local dof indices of the body).
        """
        if self.mbs is None:
            raise RuntimeError("add_body needs a rotor created by CreateRotor")
        if self.mbs.systemIsConsistent:
            raise RuntimeError("add_body must be called before mbs.Assemble()")
        m = np.asarray(massDiagonal, dtype=float).ravel()
        if m.size < 1 or not np.all(np.isfinite(m)) or np.any(m <= 0):
            raise ValueError(f"massDiagonal must be finite values > 0 (kg, kg m^2), got "
                             f"{massDiagonal!r}")
        nb = m.size
        q0 = _vector("initialCoordinates", initialCoordinates, nb, "m, rad")
        v0 = _vector("initialVelocities", initialVelocities, nb, "m/s, rad/s")
        if gravityForce is None:
            fg = np.zeros(nb)
            g = getattr(self, "gravity", np.zeros(3))
            fg[:min(2, nb)] = m[0] * g[:min(2, nb)]
        else:
            fg = _vector("gravityForce", gravityForce, nb, "N, N m")
        n0 = self.n_dof
        n1 = n0 + nb

        def pad(A):
            B = np.zeros((n1, n1))
            B[:n0, :n0] = A
            return B
        self.M = pad(self.M)
        self.M[n0:, n0:] = np.diag(m)
        self.K, self.D, self.G = pad(self.K), pad(self.D), pad(self.G)
        self.f_gravity = np.concatenate([self.f_gravity, fg])
        self.n_dof = n1
        self._zeros = np.zeros((n1, n1))
        node = self.mbs.AddNode(NodeGenericODE2(
            name=name, referenceCoordinates=[0.0] * nb, initialCoordinates=list(q0),
            initialCoordinates_t=list(v0), numberOfODE2Coordinates=nb))
        self.body_nodes.append(node)
        mbs = self.mbs
        mbs.SetObjectParameter(self.object, "nodeNumbers", list(self.nodes) + self.body_nodes)
        mbs.SetObjectParameter(self.object, "massMatrix", self.M)
        mbs.SetObjectParameter(self.object, "forceVector", list(self.f_gravity))
        self._push_matrices()
        return node, np.arange(n0, n1)

    def station_dofs(self, station):
        """Object-local dof indices of ``station`` (ux, uy, phi_x, phi_y, uz)."""
        _check_station(station, self.rotor)
        b = DOFS_PER_NODE * station
        return np.arange(b, b + DOFS_PER_NODE)

    def linearized(self, t, q, q_t):
        """(M, C, K) of the rotor object linearised about the state (t, q, q_t): small
        motions obey M x'' + C x' + K x = 0.

        In the dofs' units (kg, kg m^2; N s/m, N m s/rad; N/m, N m/rad). C holds the
        damping matrix and Omega(t) G, K the stiffness matrix and Omega'(t) G; the films
        and every other registered force enter through their Jacobians (the bearing
        elements' finite differences), solved as steady films: quasi-static stiffness and
        damping coefficients, as a linear stability analysis of the bearings uses them
        (the mass-conserving films' history, which the time integration keeps, is left
        out). ``q``, ``q_t``: all object dofs (``coordinates()``), m and rad.
        """
        q = np.asarray(q, dtype=float)
        q_t = np.asarray(q_t, dtype=float)
        if q.shape != (self.n_dof,) or q_t.shape != (self.n_dof,):
            raise ValueError(f"q and q_t must have the object's {self.n_dof} dofs, got "
                             f"{q.shape} and {q_t.shape}")
        old = getattr(self, "static_mode", False)
        self.static_mode = True        # the films solve steady (Coupling.dt)
        try:
            Jq = np.array(self.jacobian_user_function(self.mbs, t, 0, q, q_t, 1.0, 0.0))
            Jv = np.array(self.jacobian_user_function(self.mbs, t, 0, q, q_t, 0.0, 1.0))
        finally:
            self.static_mode = old
        if self._const:
            # the object's damping matrix holds Omega G; the user Jacobian does not
            Jv = Jv + self.speed_profile.omega(t) * self.G
        return self.M.copy(), self.D + Jv, self.K + Jq

    def eigenvalues(self, t, q, q_t):
        """Eigenvalues (1/s) of ``linearized(t, q, q_t)``, least stable first: a positive
        real part is a growing mode (for a whirl: the growth rate, and |imag| its
        frequency in rad/s)."""
        M, C, K = self.linearized(t, q, q_t)
        lam, _ = whirl_eigenvalues(M, K, self.G, 0.0, D=C)   # C already holds Omega G
        return lam[np.argsort(-lam.real)]

    def coordinates(self, configuration=exu.ConfigurationType.Current):
        """(q, q_t) of all object dofs (stations, then added bodies) from the mbs."""
        q = np.concatenate([self.mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates,
                                                   configuration=configuration)
                            for n in list(self.nodes) + self.body_nodes])
        v = np.concatenate([self.mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates_t,
                                                   configuration=configuration)
                            for n in list(self.nodes) + self.body_nodes])
        return q, v


_F64 = np.dtype(np.float64)
_I64 = np.dtype(np.int64)


def _add_hook_forces(f, dofs, fh):
    """f[dofs] += fh for a hook's (dofs, forces), repeated dofs adding up: by one numba
    call for float and int64 arrays (the bearing elements' are), else by np.add.at."""
    if (type(fh) is np.ndarray and type(dofs) is np.ndarray and fh.dtype == _F64
            and dofs.dtype == _I64 and fh.ndim == 1 and fh.shape == dofs.shape):
        CM.add_at(f, dofs, fh)
    else:
        np.add.at(f, dofs, fh)


def _add_hook_jacobian(J, dofs, dfq, dfv, a, b):
    """J[dofs, dofs] -= a dfq + b dfv for a hook's local Jacobian (Exudyn's factors a, b),
    repeated dofs adding up: one numba call for the bearing elements' float and int64
    arrays, else numpy (np.subtract.at over the index grid)."""
    if (type(dfq) is np.ndarray and type(dfv) is np.ndarray and type(dofs) is np.ndarray
            and dfq.dtype == _F64 and dfv.dtype == _F64 and dofs.dtype == _I64
            and dofs.ndim == 1 and dfq.shape == (dofs.size, dofs.size) == dfv.shape):
        CM.add_local_jacobian(J, dofs, dfq, dfv, float(a), float(b))
    else:
        d = np.asarray(dofs, dtype=np.int64)
        np.subtract.at(J, np.ix_(d, d), a * np.asarray(dfq, dtype=float)
                       + b * np.asarray(dfv, dtype=float))


def _jacobian_hook(force, jacobian):
    """The Jacobian callable of a registered force (None: a hook that returns None)."""
    if jacobian is None:
        return lambda t, q, q_t: None
    if jacobian == "numerical":
        return lambda t, q, q_t: _numerical_jacobian(force, t, q, q_t)
    return jacobian


def _numerical_jacobian(force, t, q, q_t):
    dofs, f0 = force(t, q, q_t)
    dofs = np.asarray(dofs, dtype=np.int64)
    m = dofs.size
    dfq = np.empty((m, m)); dfv = np.empty((m, m))
    for arr, out in ((q, dfq), (q_t, dfv)):
        for j, d in enumerate(dofs):
            h = 1e-7 * max(abs(arr[d]), 1e-6 if arr is q else 1e-3)
            a = arr.copy(); a[d] += h
            _, fp = force(t, a if arr is q else q, a if arr is q_t else q_t)
            a[d] -= 2 * h
            _, fm = force(t, a if arr is q else q, a if arr is q_t else q_t)
            out[:, j] = (np.asarray(fp) - np.asarray(fm)) / (2 * h)
    return dofs, dfq, dfv


def _check_station(station, rotor):
    if isinstance(station, bool) or not isinstance(station, (int, np.integer)) \
            or not (0 <= station < rotor.n_nodes):
        raise ValueError(f"station must be a node index of the rotor in 0..{rotor.n_nodes - 1}"
                         f", got {station!r}")


def _vector(name, v, n, unit):
    a = np.zeros(n) if v is None else np.asarray(v, dtype=float).ravel()
    if a.size != n or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be {n} finite values ({unit}), got shape {a.shape}")
    return a


def AddStepFunction(mbs, preStep=None, postStep=None):
    """Register ``preStep(mbs, t)`` / ``postStep(mbs, t)`` (return True to continue).

    Exudyn has one pre-step and one post-step function per system; this installs a
    dispatcher once and appends to its lists (in ``mbs.sys['exudyn_hydro']``), so that the
    rotor and every bearing element can add their own. Do not call
    ``mbs.SetPreStepUserFunction`` yourself afterwards; register through here.
    """
    reg = mbs.sys.setdefault(_ROTOR_KEY, {})
    for key, fn, setter in (("preStep", preStep, mbs.SetPreStepUserFunction),
                            ("postStep", postStep, mbs.SetPostStepUserFunction)):
        if fn is None:
            continue
        if not callable(fn):
            raise ValueError(f"{key} must be callable f(mbs, t) -> bool, got {fn!r}")
        lst = reg.get(key)
        if lst is None:
            lst = reg[key] = []

            def dispatch(mbs_, t, _lst=lst):
                ok = True
                for f in _lst:
                    ok = (f(mbs_, t) is not False) and ok
                return ok
            setter(dispatch)
        lst.append(fn)


def CreateRotor(mbs, rotor, speedProfile, gravity=(0.0, 0.0, 0.0), rayleighDamping=(0.0, 0.0),
                initialCoordinates=None, initialVelocities=None, jacobianUpdate=0.01,
                accelerationTerm=True, show=False):
    """Add a Timoshenko rotor to ``mbs``: one node per station, one ``ObjectGenericODE2``.

    Parameters
    ----------
    mbs : exudyn MainSystem
    rotor : exudyn_hydro.rotor.Rotor
        Nodes, sections, disks and unbalances.
    speedProfile : ConstantSpeed, LinearRunUp or an object with omega(t) (rad/s),
        acceleration(t) (rad/s^2), angle(t) (rad).
    gravity : 3 floats
        Gravitational acceleration (m/s^2) in the inertial frame, e.g. [0, -9.81, 0].
    rayleighDamping : (alpha, beta)
        Shaft damping D = alpha M + beta K_shaft (1/s, s).
    initialCoordinates, initialVelocities : arrays of rotor.n_dof or None
        Initial q (m, rad) and q_t (m/s, rad/s), dof order ``5 * station + k``.
    jacobianUpdate : float or None
        For a varying speed: relative change of Omega after which a Jacobian update is
        signalled to modified Newton (None: never).
    accelerationTerm : bool
        Include dOmega/dt G q (True): the rate of change of the spin angular momentum
        Ip Omega n along the tilted axis n, with the drive torque acting about the fixed
        z axis (the speed is prescribed in the inertial frame). If the driving torque acts
        about the tilted shaft axis itself, it cancels this term: pass False. The
        unbalance's tangential dOmega/dt force is always included.
    show : bool
        Show the (undrawn) object in Exudyn's renderer.

    Returns
    -------
    dict with ``nodes`` (node index per station), ``object``, ``markers`` (per station a
    list of 5 ``MarkerNodeCoordinate`` indices in dof order), ``model`` (the
    ``RotorModel``: matrices, force hooks), ``rotor``.
    """
    if not isinstance(rotor, Rotor):
        raise ValueError(f"rotor must be an exudyn_hydro.rotor.Rotor, got {type(rotor).__name__}")
    check_speed_profile(speedProfile)
    g = _vector("gravity", gravity, 3, "m/s^2")
    ab = _vector("rayleighDamping", rayleighDamping, 2, "1/s, s")
    if np.any(ab < 0):
        raise ValueError(f"rayleighDamping must be >= 0, got {tuple(ab)}")
    if jacobianUpdate is not None and not (isinstance(jacobianUpdate, (int, float))
                                           and 0 < jacobianUpdate < math.inf):
        raise ValueError(f"jacobianUpdate must be a positive number or None, got "
                         f"{jacobianUpdate!r}")
    n = rotor.n_dof
    q0 = _vector("initialCoordinates", initialCoordinates, n, "m, rad")
    v0 = _vector("initialVelocities", initialVelocities, n, "m/s, rad/s")
    mats = assemble(rotor)
    D = ab[0] * mats.M + ab[1] * mats.K
    model = RotorModel(rotor, speedProfile, mats.M, mats.K.copy(), D, mats.G,
                       gravity_load(rotor, g, mats.M), jacobianUpdate,
                       acceleration_term=accelerationTerm)
    nodes = []
    for i in range(rotor.n_nodes):
        s = slice(DOFS_PER_NODE * i, DOFS_PER_NODE * (i + 1))
        nodes.append(mbs.AddNode(NodeGenericODE2(
            name=f"rotorStation{i}", referenceCoordinates=[0.0] * DOFS_PER_NODE,
            initialCoordinates=list(q0[s]), initialCoordinates_t=list(v0[s]),
            numberOfODE2Coordinates=DOFS_PER_NODE)))
    obj = mbs.AddObject(ObjectGenericODE2(
        name="rotor", nodeNumbers=nodes, massMatrix=model.M, stiffnessMatrix=model.K,
        dampingMatrix=model.damping_matrix, forceVector=list(model.f_gravity),
        jacobianUserFunction=model.jacobian_user_function,
        visualization=VObjectGenericODE2(show=show)))
    markers = [[mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nd, coordinate=k))
                for k in range(DOFS_PER_NODE)] for nd in nodes]
    model.mbs, model.object, model.nodes = mbs, obj, nodes
    model.gravity = g
    model._install_user_functions()
    AddStepFunction(mbs, preStep=model.pre_step)
    return {"nodes": nodes, "object": obj, "markers": markers, "model": model,
            "rotor": rotor}


def _matrix2(name, v, unit):
    a = np.zeros((2, 2)) if v is None else np.asarray(v, dtype=float)
    if a.ndim == 0:
        a = float(a) * np.eye(2)
    if a.shape != (2, 2) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a finite number or 2x2 [[xx, xy], [yx, yy]] "
                         f"({unit}), got {v!r}")
    return a


def CreateLinearBearing(mbs, rotorItems, station, stiffness, damping=0.0, tiltStiffness=0.0,
                        tiltDamping=0.0, axialStiffness=0.0, axialDamping=0.0):
    """Linear spring-damper bearing between a rotor station and the ground.

    Force on the rotor: -K (ux, uy) - C (ux', uy') with K = [[kxx, kxy], [kyx, kyy]] (N/m)
    and C = [[cxx, cxy], [cyx, cyy]] (N s/m) (a scalar means isotropic); optional
    isotropic tilt stiffness/damping on (phi_x, phi_y) (N m/rad, N m s/rad) and axial
    stiffness/damping on uz (N/m, N s/m). Added to the rotor object's constant matrices, so
    it costs nothing per step; call before ``mbs.Assemble()``.

    Returns dict with ``object`` (the rotor object), ``station``, ``dofs`` (object-local),
    ``stiffness`` and ``damping`` (5 x 5 blocks over the station's dofs).
    """
    model = rotorItems.get("model") if isinstance(rotorItems, dict) else None
    if not isinstance(model, RotorModel) or model.mbs is not mbs:
        raise ValueError("rotorItems must be the dict that CreateRotor(mbs, ...) returned "
                         "for this mbs")
    _check_station(station, model.rotor)
    Kxy = _matrix2("stiffness", stiffness, "N/m")
    Cxy = _matrix2("damping", damping, "N s/m")
    vals = {}
    for name, v, unit in (("tiltStiffness", tiltStiffness, "N m/rad"),
                          ("tiltDamping", tiltDamping, "N m s/rad"),
                          ("axialStiffness", axialStiffness, "N/m"),
                          ("axialDamping", axialDamping, "N s/m")):
        if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v)):
            raise ValueError(f"{name} must be a finite number ({unit}), got {v!r}")
        vals[name] = float(v)
    K = np.zeros((5, 5)); C = np.zeros((5, 5))
    K[:2, :2] = Kxy; C[:2, :2] = Cxy
    K[2, 2] = K[3, 3] = vals["tiltStiffness"]; C[2, 2] = C[3, 3] = vals["tiltDamping"]
    K[4, 4] = vals["axialStiffness"]; C[4, 4] = vals["axialDamping"]
    dofs = model.station_dofs(station)
    model.add_stiffness_damping(dofs, K, C)
    return {"object": model.object, "station": station, "dofs": dofs, "stiffness": K,
            "damping": C}


#: Default relative Newton tolerance: the residual must fall to this fraction of the step's
#: initial (predictor) residual.
NEWTON_RELATIVE_TOLERANCE = 1e-6
#: Default absolute Newton tolerance (N, L2 norm of the force residual).
NEWTON_ABSOLUTE_TOLERANCE = 1e-6
#: Modified Newton refreshes the Jacobian inside a step after this many iterations. Film
#: Jacobians go stale fast (reused they contract only 0.2-0.4 per iteration, fresh 0.015):
#: 3 cut film evaluations per step by ~25 % against Exudyn's 8 at the same accuracy
#: (scripts/bench_bearings.py); it needs the contact penalty to start inside the clearance
#: (elements._coupling.CONTACT_ONSET), else semi-floating bushings on contact fail.
MAX_MODIFIED_NEWTON_ITERATIONS = 3


def RotorSimulationSettings(endTime, stepSize, spectralRadius=0.9, newtonTolerance=None,
                            sensorWritePeriod=None, verboseMode=0, writeSolutionToFile=False,
                            absoluteTolerance=None,
                            maxModifiedNewtonIterations=MAX_MODIFIED_NEWTON_ITERATIONS):
    """Generalized-alpha settings that the notes found robust with Python user functions.

    ``endTime`` and ``stepSize`` in s; one Exudyn thread; sensors every
    ``sensorWritePeriod`` s (default: every step); no solution file unless asked.

    Newton (modified: the Jacobian is kept across steps): Exudyn stops when the force
    residual (N) has fallen to ``newtonTolerance`` times the step's initial residual, or
    below ``absoluteTolerance`` (N); both default to 1e-6 (``newtonTolerance`` alone sets
    both). A relative tolerance alone is unsafe: at a violent start (initial residual
    8e5 N on the film bench) 1e-4 left 1e-2 c errors. The run-up driver uses an absolute
    tolerance scaled by the weight instead (``RunUpSettings.absoluteTolerance``). The
    Jacobian is refreshed inside a step once modified Newton has needed more than
    ``maxModifiedNewtonIterations`` iterations (default 3; Exudyn's is 8): film Jacobians
    go stale fast, and 3 cut the film solves per step by ~25 % against 8 at the same
    accuracy (scripts/bench_bearings.py).
    """
    for name, v in (("endTime", endTime), ("stepSize", stepSize)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a finite number > 0 (s), got {v!r}")
    if not (0.0 <= spectralRadius <= 1.0):
        raise ValueError(f"spectralRadius must lie in [0, 1], got {spectralRadius!r}")
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = float(endTime)
    ti.numberOfSteps = max(1, int(round(endTime / stepSize)))
    ti.generalizedAlpha.spectralRadius = float(spectralRadius)
    if absoluteTolerance is None:
        absoluteTolerance = (NEWTON_ABSOLUTE_TOLERANCE if newtonTolerance is None
                             else newtonTolerance)
    if newtonTolerance is None:
        newtonTolerance = NEWTON_RELATIVE_TOLERANCE
    for name, v in (("newtonTolerance", newtonTolerance),
                    ("absoluteTolerance", absoluteTolerance)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
    check_integer("maxModifiedNewtonIterations", maxModifiedNewtonIterations, 1)
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = float(newtonTolerance)
    ti.newton.absoluteTolerance = float(absoluteTolerance)
    ti.newton.maxModifiedNewtonIterations = int(maxModifiedNewtonIterations)
    ti.verboseMode = int(verboseMode)
    s.parallel.numberOfThreads = 1
    s.solution.file.write = bool(writeSolutionToFile)
    s.solution.sensors.writePeriod = float(stepSize if sensorWritePeriod is None
                                           else sensorWritePeriod)
    s.show.computationTime = False
    s.show.statistics = False
    return s


def SolveRotor(mbs, simulationSettings, solverType=exu.DynamicSolverType.GeneralizedAlpha,
               heldDifferences=True, accelerationPredictor=True):
    """Check the settings against what is known to fail with Python force functions, then
    ``mbs.SolveDynamic``. Returns the solver's success flag.

    ``heldDifferences``: the bearings' Newton Jacobians from finite-difference solves that
    start at the base solve's fields (about half the film iterations, derivatives good to
    1e-4 .. 2e-2; see ``elements._coupling.held_differences``); False: from the accepted
    history like the trial solves (derivatives good to ~1e-7).
    ``accelerationPredictor``: Newton starts every step from the last step's accelerations
    instead of Exudyn's zero ones (``elements.predictor``; the same step solutions, about
    one force call per step fewer on the film benches).
    """
    implicit = (exu.DynamicSolverType.GeneralizedAlpha, exu.DynamicSolverType.TrapezoidalIndex2)
    if solverType not in implicit:
        raise ValueError(f"solverType must be implicit (GeneralizedAlpha or "
                         f"TrapezoidalIndex2); explicit solvers need steps ~25x smaller with "
                         f"bearing films and report NaN states as success; got {solverType}")
    if simulationSettings.parallel.numberOfThreads != 1:
        raise ValueError("simulationSettings.parallel.numberOfThreads must be 1 with Python "
                         "user functions (2 threads hung); parallelise inside numba instead")
    if not mbs.systemIsConsistent:
        mbs.Assemble()
    with predicted_accelerations(mbs, simulationSettings, solverType,
                                 active=accelerationPredictor):
        if not heldDifferences:
            return mbs.SolveDynamic(simulationSettings, solverType=solverType)
        with held_differences(mbs):
            return mbs.SolveDynamic(simulationSettings, solverType=solverType)
