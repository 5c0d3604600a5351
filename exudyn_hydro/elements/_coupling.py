"""Private glue between film solvers and the rotor's force hook (no Exudyn calls in the hot path).

A *coupling* is one film between two coordinate sets of the rotor's ``ObjectGenericODE2``
(a shaft station, a ring or housing body added by ``RotorModel.add_body``, or ground). It
owns

* a constant matrix ``A`` (4 x n_local) that maps the local coordinates ``q[dofs]`` to the
  film's relative kinematics (ex, ey, phi_x, phi_y of the journal relative to the bore;
  the same ``A`` maps velocities), so that by virtual work the generalised forces are
  ``A^T (Fx, Fy, Mx, My)``; friction torques go to spin coordinates where these are dofs;
* a preallocated kinematics vector (one numba call per evaluation, the film allocates
  nothing);
* the Jacobian by finite differences (forward by default, reusing the residual
  evaluation at the same state; central on request) in the relative variables
  (positions, velocities, spin rates), mapped back by ``B df A``;
* the history bookkeeping: every evaluation within a step starts from the committed field
  (the film does that), ``dt`` passed to the film is the time since the last commit, and
  the post-step function commits the film at the accepted state.

Step sizes of the finite differences (the reasons are in ``../shared/EXUDYN_NOTES.md``):
the velocity step must not cross the cavitation switch, dV = 1e-6 max(|v|, 1e-3 m/s);
positions use 1e-5 c (far above the solver noise of ~1e-9 of the force).
"""
from __future__ import annotations

import contextlib
import math
import time

import numpy as np

from .._checks import check_open_unit
from .. import constants as C
from ..films._base import FilmConvergenceError
from ..kernels import coupling_maps as CM
from ..kernels.extrapolation import predicted_start, field_sensitivity

#: Relative position step of the film Jacobian (-, of the clearance).
POSITION_STEP = 1e-5
#: Relative velocity step and its floor (m/s): dV = VELOCITY_STEP max(|v|, VELOCITY_FLOOR).
VELOCITY_STEP = 1e-6
VELOCITY_FLOOR = 1e-3
#: Relative spin-rate step and its floor (rad/s) for ring speeds that are dofs.
SPIN_STEP = 1e-6
SPIN_FLOOR = 1.0
#: Default finite-difference scheme of journal-film Jacobians ('central' or 'forward').
FD_SCHEME = "forward"
#: Smoothing length of the C1 contact penalty (-, of the clearance).
CONTACT_SMOOTHING = 0.02
#: The penalty starts CONTACT_ONSET smoothing lengths inside the clearance, so that it
#: carries the load before the film gap reaches its floor (where the floored film and the
#: finite-difference squeeze velocities give meaningless pressures).
CONTACT_ONSET = 2.0
#: Default contact stiffness per unit bearing length (N/m per m): 1 % of steel's E, a soft
#: line contact that keeps the penalty resolvable by the implicit step.
CONTACT_STIFFNESS_PER_LENGTH = 2e9

#: Film tolerance while a film runs inside a bearing element (the films' own default,
#: constants.TOL_DEFAULT = 1e-9, serves the closed-form tests). Measured on
#: scripts/bench_bearings.py's cases, 400 steps against a 1e-10 / full-Newton reference:
#: the trajectory error stays 6.6e-10 m (rings) and 2.2e-10 m (Jeffcott) from 1e-9 to 1e-6
#: (the Newton tolerance dominates it), film solves per step unchanged, film time -44 %
#: (rings) and -20 % (Jeffcott) at 1e-7. 1e-7 keeps the solver noise 100 times below the
#: Jacobian's finite-difference step (1e-5 of the clearance).
ONLINE_FILM_TOLERANCE = 1e-7

_REG = "exudyn_hydro"


def apply_film_tolerance(films, tolerance):
    """Set the tolerance of every film of an element (None: keep the films' own)."""
    if tolerance is None:
        return
    check_open_unit("filmTolerance", tolerance)
    for f in films:
        f.tolerance = tolerance


def prepare_online_films(films, tolerance):
    """Films that an element solves inside time steps: the element's tolerance (None:
    keep the films' own) and the mass balance on demand (``FilmHistory.flows_on_demand``:
    the loads do not need it, and nothing the elements report does)."""
    apply_film_tolerance(films, tolerance)
    for f in films:
        f.flows_on_demand = True


def registry(mbs):
    """The package's per-mbs dictionary (``mbs.sys['exudyn_hydro']``)."""
    return mbs.sys.setdefault(_REG, {})


def edge_contact(kin, f, clearance, half_length, k, delta):
    """Add the solid-contact loads on the journal to f[0:4] (Fx, Fy, Mx, My; N, N m): the
    C1 penalty of kernels/coupling_maps.py, each film edge carrying half the stiffness k
    (N/m) against the penetration beyond CONTACT_ONSET smoothing lengths ``delta`` (m)
    inside the clearance (m); half_length (m)."""
    CM.edge_contact(kin, f, clearance, half_length, k, delta, CONTACT_ONSET)


#: Inside ``held_differences``, a Jacobian that Newton asks for (``RotorModel.newton_rate``
#: known) differentiates the loads along Newton's own directions: Newton moves the
#: positions x and their rates v of a step together, dv = lambda dx with lambda =
#: fODE2_t / fODE2 = gamma / (beta h) (1/s), and uses only fODE2 (D_x + lambda D_v) of
#: the derivatives. One solve per position entry (x_j + e, v_j + lambda e) gives that
#: column exactly, half the solves of separate position and rate columns; the Jacobian
#: returns it as df/dq (df/dq_t: the spin columns only). The field derivatives kept for
#: the predicted starts (PREDICT_COLUMNS, PREDICT_CHAIN) are then those along Newton's
#: directions too, which is what a chained start moves along.
NEWTON_DIRECTION_DIFFERENCES = True

_HELD_KEY = "heldDifferences"
#: Inside ``held_differences``, Newton's residual evaluations after the first of a step
#: start from the previous one's fields instead of the accepted history's extrapolation
#: when that state is the nearer (``Coupling._chain_is_nearer``). Iterations per film
#: solve on scripts/bench_bearings.py's Jeffcott / semi-floating-ring cases: 6.96 / 6.38
#: with neither this nor the factors below, 6.66 / 5.45 with this alone, 4.79 / 5.03 with
#: the factors alone, 4.50 / 4.05 with both; force calls per step 2.82 / 3.84 throughout.
#: (Successive Newton states of a step differ by ~1 % of the squeeze velocity, then
#: ~0.05 %: at the film tolerance a chained solve still takes 4-6 iterations.)
CHAIN_BASE_SOLVES = True
#: Inside ``held_differences``, Newton's residual evaluations are solved to the film
#: tolerance times RESIDUAL_FACTOR, the first of a step (at the integrator's predictor,
#: a state Newton leaves) to it times PREDICTOR_FACTOR; the Jacobian's difference columns
#: and their base point keep the film tolerance (a difference needs the accuracy).
#: Inexact Newton: a residual needs the accuracy that Newton's absolute tolerance asks of
#: it (1e-4 of the weight in the run-up driver), not more; run-up trajectories do not
#: change between film tolerances 1e-9 and 1e-6 (ONLINE_FILM_TOLERANCE). The accuracy
#: of the factors is measured by ``scripts/bench_bearings.py --reference``.
#: The predictor's solve only sets Newton's first update, which the later residuals
#: correct: on scripts/bench_bearings.py's cases (400 steps, --reference) solving it to
#: 1e-4 instead of 1e-5 left the force calls, the evaluations and the trajectories'
#: difference to the reference the same (Jeffcott 1.62e-9 against 1.68e-9 m,
#: semi-floating ring 1.32e-9 against 1.33e-9 m two-phase, 1.6e-9 against 3.7e-9 m
#: half-Sommerfeld; time-step errors 1e-7 .. 7e-6 m) and cut the two-phase film
#: iterations per solve from 3.09 to 2.47 (Jeffcott) and 3.05 to 2.81 (ring).
#: The later residuals at 1e-5 (100 times 1e-7, the cap) instead of 1e-6 (session 17):
#: a load error of ~1e-5 of the bearing load, 10 times below Newton's absolute
#: tolerance. The same cases: trajectories as close to the reference (Jeffcott 1.68e-9
#: against 1.62e-9 m, ring 1.31e-9 against 1.36e-9 m two-phase, 2.46e-9 against 2.21e-9 m
#: half-Sommerfeld; time-step errors 1e-7 .. 7e-6 m), the same force calls and
#: evaluations, two-phase iterations per solve 2.09 -> 1.45 (Jeffcott) and 2.74 -> 2.28
#: (ring); the coarse V4 run-up's displacements within 5.4e-11 m, its onset the same.
#: 3e-5 (300 times) instead of 1e-5 (session 21, with the Jacobians of
#: NEWTON_DIRECTION_DIFFERENCES; 400 steps, --reference): the ring's trajectory 1.47e-9
#: m from the reference (1.50e-9 m before; 0.97e-9 m with rotor.JACOBIAN_MIN_AGE 5), the
#: Jeffcott rotor's 2.13e-9 m (1.68e-9 m; its second-half time-step error is 3.7e-8 m),
#: two-phase iterations per solve 2.56 -> 2.41 (ring). 1e-4 took 2.31 but moved the ring
#: 1.78e-9 m.
RESIDUAL_FACTOR = 300.0
PREDICTOR_FACTOR = 1000.0
#: ... but never looser than these (-), nor than the film's own tolerance.
MAX_RESIDUAL_TOLERANCE = 3e-5
MAX_PREDICTOR_TOLERANCE = 1e-4
#: Not for the complementarity models: while their cavitated set still changes, the
#: update-based stopping test is no bound on the error (a semi-floating ring with
#: Swift-Stieber films started in contact then failed in Newton, tests/
#: test_bearing_elements.py::test_semi_floating_ring_newton_law_for_the_bushing).
_COMPLEMENTARITY = (C.Cavitation.REYNOLDS, C.Cavitation.JFO)
#: Inside ``held_differences``, a difference column j starts from the base solve's
#: field plus h_j times the field derivative dp/dk_j that column j of the film's
#: previous Jacobian found, instead of from the base field itself (not for the
#: complementarity models, whose cavitated set the start fixes).
PREDICT_COLUMNS = True
#: Inside ``held_differences``, a chained base solve (CHAIN_BASE_SOLVES) of a film of
#: _MOVED_CHAIN_MODELS starts from the last base solve's field plus sum_k dk_k dp/dk_k,
#: the kinematics' change since that solve times the field derivatives of the previous
#: Jacobian's columns.
PREDICT_CHAIN = True
#: Two-phase films only: on scripts/bench_bearings.py's
#: semi-floating-ring case a two-phase film's chained solves then take 2.8 instead of 4.0
#: iterations (the thrust films 2.6 instead of 3.9), while half-Sommerfeld films, whose
#: conjugate gradients converge from the unmoved field in 1.4 iterations (the thrust
#: films 2.5), gained nothing (1.34, 2.59) and paid for the prediction.
_MOVED_CHAIN_MODELS = frozenset((C.Cavitation.TWO_PHASE,))


@contextlib.contextmanager
def held_differences(mbs):
    """Within the block, the films of ``mbs``'s rotor bearings start every solve of a
    time step after its first from the fields of the step's latest base solve
    (``FilmHistory.hold_start``): the finite-difference columns of the Jacobians (about
    half the iterations, derivatives good to 1e-4 .. 2e-2 instead of ~1e-7) and, with
    ``CHAIN_BASE_SOLVES``, Newton's further residual evaluations, whose states approach
    each other as Newton converges. The loads are then a function of the state to within
    the film tolerance, not bit for bit; the first solve of every step still starts
    from the accepted history, so a resumed run repeats an uninterrupted one exactly.
    Newton's residual evaluations are solved to a looser tolerance than the columns
    (RESIDUAL_FACTOR, PREDICTOR_FACTOR).
    For Newton inside time integration (``SolveRotor`` and the run-up driver use it); a
    linearisation outside it (``mbs.ComputeLinearizedSystem``) gets the accurate
    differences, and static solves start every solve from the history."""
    reg = registry(mbs)
    old = reg.get(_HELD_KEY, False)
    reg[_HELD_KEY] = True
    try:
        yield
    finally:
        reg[_HELD_KEY] = old


def set_supply_pressure(film, gauge_pressure):
    """Hold every supply cell of a JournalFilm at ``gauge_pressure`` (Pa) and reset its
    history (the features' own pressures are overridden)."""
    fed = film._fixed >= 0
    p = film.p_ambient + float(gauge_pressure)
    if p <= 0:
        raise ValueError(f"supply pressure must be > 0 Pa absolute, got gauge "
                         f"{gauge_pressure!r} Pa")
    film._pfix[fed] = p
    film.reset()


class Coupling:
    """Base: history bookkeeping, counters and error context shared by all films."""

    kind = "film"
    #: the element chains Newton's base solves (``CHAIN_BASE_SOLVES``): rotor couplings,
    #: whose Jacobians are their own; not connectors, whose Jacobian Exudyn takes by
    #: differences of the base calls, which a chained start would make noisy
    chain = False
    #: 'central' or 'forward' finite differences for the Jacobian (see ``jacobian``).
    fd_scheme = FD_SCHEME

    def __init__(self, model, name, dofs, mbs=None):
        self.model = model
        self.mbs = model.mbs if model is not None else mbs
        # the package's dict of this mbs, looked up once (mbs.sys costs ~1 us a call)
        self._reg = registry(self.mbs) if self.mbs is not None else {}
        self.name = name
        self.dofs = np.asarray(dofs, dtype=np.int64)
        self.n_local = self.dofs.size
        self._f = np.zeros(self.n_local)
        self._t_commit = -math.inf
        self._last_is_base = False
        self.n_solves = 0           #: film evaluations so far (base and Jacobian)
        self.n_base = 0             #: base evaluations (force calls)
        self.n_jacobian = 0         #: Jacobian evaluations
        self.solve_time = 0.0       #: wall time spent in film solves (s)
        #: CPU time of the solving thread in film solves (s): with the films solved two at
        #: a time (``RotorModel.hooks``) the wall times overlap, the CPU times add up; on
        #: one thread it is the wall time of the solves
        self.solve_cpu = 0.0
        self._iter0 = 0             # the films' iterations before the element (iterations)
        self._tol_factor = 1.0      # tolerance factor of the next solves (see force)
        self._base_tol = 1.0        # the factor of the last base solve
        self._calls_in_step = 0     # base solves since the last commit
        self._t_base = math.nan     # time of the last base solve (s)
        self._kin_acc = None        # kinematics of the last two commits, and the step
        self._kin_acc_prev = None   # between them (s): the history's trajectory
        self._dt_acc = 0.0
        # film index -> (base field, dp/dk per kinematics entry, entry known), see
        # _column_predictors
        self._sens = {}
        self._scale_buf = None      # the kinematics' units (_chain_is_nearer)
        self._dk_buf = None         # kinematics change of a chained solve (scratch)
        self._f_rotor = None        # the rotor's force vector during add_into
        self.error = None

    # -- subclass interface -------------------------------------------------------
    def _solve(self, dt):           # solve at self._kin; returns the raw output vector
        raise NotImplementedError

    def _commit_films(self):
        raise NotImplementedError

    # -- helpers ----------------------------------------------------------------------
    def dt(self, t):
        """Time since the last commit (s); inf (steady film) when none precedes t.

        Also inf while the rotor model is in a static solve (``model.static_mode``): the
        static solver's pinned time would otherwise give the history term a 1e-12 s step.
        """
        if getattr(self.model, "static_mode", False):
            return math.inf
        d = t - self._t_commit
        return d if d > 0.0 else math.inf

    def _timed_solve(self, t, dt):
        # the thread's CPU clock is a system call (two per solve were ~6 % of the glue
        # around the films): read only while films run on several threads, where CPU
        # and wall times differ; on one thread the solve's wall time is its CPU time
        threaded = self.model is not None and self.model.hooks.sharing
        c0 = time.thread_time() if threaded else 0.0
        t0 = time.perf_counter()
        loose = self._tol_factor
        if loose != 1.0:
            cap = (MAX_PREDICTOR_TOLERANCE if loose > RESIDUAL_FACTOR
                   else MAX_RESIDUAL_TOLERANCE)
            for f in self._loose_films():
                tol = f._prm.item(11)       # a float: numpy scalars are slower here
                f.solve_tolerance(max(tol, min(tol * loose, cap)))
        try:
            out = self._solve(dt)
        except FilmConvergenceError as e:
            msg = self._fail_message(t, e)
            self.error = msg
            self._reg["filmError"] = msg
            raise FilmConvergenceError(msg, e.update, e.residual, e.iterations) from e
        except ValueError as e:
            msg = self._fail_message(t, e)
            self.error = msg
            self._reg["filmError"] = msg
            raise FloatingPointError(msg) from e
        wall = time.perf_counter() - t0
        self.solve_time += wall
        self.solve_cpu += (time.thread_time() - c0) if threaded else wall
        self.n_solves += 1
        return out

    @property
    def iterations(self):
        """Film iterations of the element's films since it was made (-): the films count
        them (``FilmHistory.iterations_total``)."""
        return sum(f.iterations_total for f in self._film_list()) - self._iter0

    def _count_from_here(self):
        """Count the films' iterations from now on (when the films are set up)."""
        self._iter0 = sum(f.iterations_total for f in self._film_list())

    def _film_list(self):
        """The element's films, listed once (they are fixed once the element exists)."""
        fl = self.__dict__.get("_films_t")
        if fl is None:
            fl = self._films_t = tuple(self.films())
        return fl

    def _loose_films(self):
        """The element's films that take the residual tolerances (not the complementarity
        models): fixed once the element exists, so listed once."""
        lf = self.__dict__.get("_loose")
        if lf is None:
            lf = self._loose = tuple(f for f in self._film_list()
                                     if f.model not in _COMPLEMENTARITY)
        return lf

    def _fail_message(self, t, e):
        return (f"exudyn_hydro: bearing '{self.name}' ({self.kind}) failed at t = {t:.9g} s "
                f"({self._speed_text(t)}): {e}; kinematics {self.kinematics_text()}")

    def _speed_text(self, t):
        return f"Omega = {self.model.speed_profile.omega(t):.6g} rad/s"


    def kinematics_text(self):
        return np.array2string(self._kin, precision=4)

    def _newton_rate(self):
        """Newton's rate-to-position ratio lambda (1/s) for NEWTON_DIRECTION_DIFFERENCES,
        or None (separate position and rate columns)."""
        if not (NEWTON_DIRECTION_DIFFERENCES and self.model is not None
                and self._reg.get(_HELD_KEY, False)):
            return None
        return getattr(self.model, "newton_rate", None)

    def _position_rate_columns(self, t, dt, k0, f0, pos_steps, rate_steps):
        """Load derivatives (Dx, Dv) with respect to the n position entries 0 .. n-1 of the
        kinematics (steps pos_steps) and their rates n .. 2n-1 (steps rate_steps): separate
        columns, or inside Newton's request (``_newton_rate``) the n columns along
        Newton's directions as Dx, whose rate parts take the steps rate_steps, and Dv
        zero (NEWTON_DIRECTION_DIFFERENCES)."""
        n = len(pos_steps)
        rate = self._newton_rate()
        if rate is None:
            D = self._differences(t, dt, k0, f0, range(2 * n),
                                  tuple(pos_steps) + tuple(rate_steps))
            return D[:, :n], D[:, n:]
        D = self._differences(t, dt, k0, f0, range(n), [h / rate for h in rate_steps],
                              rate, n)
        return D, np.zeros_like(D)

    def _differences(self, t, dt, k0, f0, index, steps, rate=None, n_pos=0):
        """Finite-difference columns of the loads (``self._loads``) with respect to the
        kinematics entries ``index`` (steps ``steps``) about ``k0``: forward from ``f0``,
        or central when ``f0`` is None. ``rate`` lambda (1/s): entry index[c] + n_pos (its
        rate) moves by lambda steps[c] along with it (NEWTON_DIRECTION_DIFFERENCES). Leaves
        ``self._kin`` at k0."""
        kin = self._kin
        D = None
        films = self.films() if self._reg.get(_HELD_KEY, False) else ()
        for f in films:     # the columns start from the last (base) solve's fields
            if not f.held:  # (chained: already held at the step's latest base solve)
                f.hold_start()
            else:
                f.reuse_hold()
        pred = self._column_predictors(films) if PREDICT_COLUMNS else ()
        try:
            for col, (j, hj) in enumerate(zip(index, steps)):
                kin[:] = k0
                kin[j] += hj
                if rate is not None:
                    kin[j + n_pos] += rate * hj
                fp = self._column_loads(t, dt, pred, j, hj)
                if D is None:
                    D = np.empty((fp.size, len(steps)))
                if f0 is None:
                    fp = fp.copy()      # the next solve overwrites the loads' buffer
                    kin[j] -= 2.0 * hj
                    if rate is not None:
                        kin[j + n_pos] -= 2.0 * rate * hj
                    CM.difference_column(fp, self._column_loads(t, dt, pred, j, -hj),
                                         2.0 * hj, D, col)
                else:
                    CM.difference_column(fp, f0, hj, D, col)
            if rate is not None:
                # the position entries' field derivatives are along Newton's directions,
                # which include the rates': a chained start moves by the positions' change
                for _, _, _, known in pred:
                    for j in index:
                        known[j + n_pos] = False
        finally:
            for f, base, _, _ in pred:     # back to the base solve's fields
                f.held_pressure[:] = base
            if not (self.chain and CHAIN_BASE_SOLVES):
                for f in films:
                    f.release_start()
        kin[:] = k0
        return D

    def _column_predictors(self, films):
        """(film, base field, sensitivities, known flags) of the films whose difference
        columns start from a predicted field (``PREDICT_COLUMNS``); the base is the held
        start. Buffers are allocated at the first Jacobian only."""
        out = []
        store = self._sens
        for k, f in enumerate(films):
            if f.model in _COMPLEMENTARITY:
                continue
            held = f.held_pressure
            buf = store.get(k)
            if buf is None:
                n = self._kin.size
                buf = store[k] = (np.empty_like(held), np.zeros((n,) + held.shape),
                                  np.zeros(n, bool))
            buf[0][:] = held
            out.append((f,) + buf)
        return out

    def _column_loads(self, t, dt, pred, j, hj):
        """Loads at self._kin (a difference step hj in entry j) with every predicted film
        starting from base + hj dp/dk_j of its previous column j, then storing this
        column's dp/dk_j."""
        for f, base, sens, known in pred:
            if known[j]:
                predicted_start(base, sens[j], hj, f.held_pressure)
        out = self._loads(t, dt)
        inv = 1.0 / hj
        for f, base, sens, known in pred:
            known[j] = field_sensitivity(f.pressure, base, inv, sens[j])
        return out

    def _held_base(self, held=None):
        """After a base solve inside ``held_differences``: the step's following solves
        start from its fields (``CHAIN_BASE_SOLVES``; ``commit`` releases them). held:
        the caller's ``chain and inside held_differences`` if it has it."""
        if held is None:
            held = self.chain and self._reg.get(_HELD_KEY, False)
        if held and CHAIN_BASE_SOLVES:
            for f in self._film_list():
                # for the next solve only: Newton's next residual evaluation, which holds
                # its own result in turn, or the Jacobian's columns (reuse_hold)
                f.hold_start(reuse=False)

    def _base_solve(self, t):
        """Newton's residual evaluation at self._kin: the raw output of the solve, with the
        tolerance of RESIDUAL_FACTOR / PREDICTOR_FACTOR inside ``held_differences``."""
        factor = 1.0
        films = self._film_list()
        if t != self._t_base:
            # a new step, or the integrator retrying one with a smaller step: not a
            # continuation of the last base solve's Newton iterations
            self._calls_in_step = 0
            self._t_base = t
            for f in films:
                f.release_start()
        held = self.chain and self._reg.get(_HELD_KEY, False)
        if held:
            factor = PREDICTOR_FACTOR if self._calls_in_step == 0 else RESIDUAL_FACTOR
            if self._calls_in_step > 0:
                if not self._chain_is_nearer(t):
                    for f in films:
                        f.release_start()
                elif PREDICT_CHAIN:
                    self._move_chained_starts()
        self._tol_factor = factor
        try:
            out = self._loads(t, self.dt(t))
        finally:
            self._tol_factor = 1.0
        self._base_tol = factor
        self._calls_in_step += 1
        # the base keeps these kinematics; the next gather overwrites all of _kin
        self._kin, self._kin_base = self._kin_base, self._kin
        self._last_is_base = True
        self.n_base += 1
        self._held_base(held)
        return out

    def _move_chained_starts(self):
        """A chained base solve (``CHAIN_BASE_SOLVES``) starts from the last base solve's
        field carried to the new kinematics with the field derivatives of the film's last
        Jacobian (``PREDICT_CHAIN``, films of _MOVED_CHAIN_MODELS; the others, and films
        without derivatives yet, start from the field itself)."""
        moved = self._moved_films()
        if not moved:
            return
        dk = self._dk_buf
        if dk is None or dk.size != self._kin.size:
            dk = self._dk_buf = np.zeros(self._kin.size)
        for k, f in moved:
            buf = self._sens.get(k)
            if buf is None or not f.held:
                continue
            f.move_held_start(buf[1], buf[2], self._kin, self._kin_base, dk)

    def _moved_films(self):
        """(index, film) of the element's films whose chained starts are moved
        (_MOVED_CHAIN_MODELS), listed once: a half-Sommerfeld element has none and skips
        the loop."""
        mf = self.__dict__.get("_moved")
        if mf is None:
            mf = self._moved = tuple((k, f) for k, f in enumerate(self._film_list())
                                     if f.model in _MOVED_CHAIN_MODELS)
        return mf

    def _chain_is_nearer(self, t):
        """True if the kinematics self._kin lie nearer the last base solve's than the
        accepted ones extrapolated linearly to t (the history's warm start), in the
        film's own scales (``_nearer``): the nearer start is the better one. At the
        integrator's predictor the extrapolation often is (Jeffcott bench: from the
        history 6.6 iterations, from the predictor's solve 8.0); in a violent start
        neither is near, and Newton's iterates jump about."""
        ka = self._kin_acc
        if ka is None:
            return True
        h = t - self._t_commit
        w = 0.0
        kp = ka
        if self._kin_acc_prev is not None and 0.0 < h <= 2.0 * self._dt_acc:
            w = h / self._dt_acc
            kp = self._kin_acc_prev
        scale = self._scale_buf
        if scale is None or scale.size != self._kin.size:
            scale = self._scale_buf = np.ones(self._kin.size)
        return self._nearer(ka, kp, w, scale)

    def _nearer(self, ka, kp, w, scale):
        """``CM.nearer_to_base`` of self._kin in the units ``_fill_kin_scale`` puts into
        the scratch ``scale``; the rotor couplings form their units and test in one numba
        call (``CM.journal_nearer``, ``CM.thrust_nearer``)."""
        self._fill_kin_scale(scale)
        return CM.nearer_to_base(self._kin, self._kin_base, ka, kp, w, scale)

    def _fill_kin_scale(self, scale):
        """Scales of the kinematics entries (their units) for ``_chain_is_nearer`` into
        ``scale``; here all 1."""
        scale[:] = 1.0

    def _base_loads(self, t, dt, k0, base):
        """Loads at k0 for forward differences (None for central): the last residual
        evaluation ``base`` if it was made at k0, else a fresh solve."""
        if self.fd_scheme == "central":
            return None
        if (self._last_is_base and self._base_tol == 1.0
                and np.array_equal(k0, self._kin_base)):
            return base.copy()
        f0 = self._loads(t, dt).copy()
        self._held_base()
        return f0

    def post_step(self, mbs, t):
        """Commit at the accepted step: the last base evaluation is the accepted state (the
        Newton loop ends with a residual evaluation there); if finite-difference solves came
        after it, re-solve the base state first."""
        if not self._last_is_base or self._base_tol > RESIDUAL_FACTOR:
            # a Jacobian came after it, or Newton stopped at its predictor-tolerance solve
            self._kin[:] = self._kin_base
            self._tol_factor = min(self._base_tol, RESIDUAL_FACTOR)
            try:
                self._timed_solve(t, self.dt(t))
            finally:
                self._tol_factor = 1.0
        self._commit_films()
        if self._t_commit > -math.inf:
            self._dt_acc = t - self._t_commit
        if self._kin_acc is None:
            self._kin_acc = self._kin_base.copy()
        else:
            # the older array takes the new commit: no allocation per step
            older = self._kin_acc_prev if self._kin_acc_prev is not None else \
                np.empty_like(self._kin_acc)
            self._kin_acc_prev = self._kin_acc
            older[:] = self._kin_base
            self._kin_acc = older
        self._t_commit = t
        self._last_is_base = True
        self._calls_in_step = 0
        return True

    def get_state(self):
        """Commit time, the films' states and the committed kinematics that choose the
        start of Newton's later solves (``_chain_is_nearer``): a resumed run repeats an
        uninterrupted one bit for bit."""
        return {"t_commit": self._t_commit, "films": [f.get_state() for f in self.films()],
                "kin_acc": None if self._kin_acc is None else self._kin_acc.copy(),
                "kin_acc_prev": (None if self._kin_acc_prev is None
                                 else self._kin_acc_prev.copy()),
                "dt_acc": self._dt_acc,
                # the difference columns' predicted starts (_column_predictors)
                "column_sensitivities": {str(k): {"dp_dk": b[1].copy(), "known": b[2].copy()}
                                         for k, b in self._sens.items()}}

    def set_state(self, state):
        self._t_commit = state["t_commit"]
        for key in ("kin_acc", "kin_acc_prev"):
            v = state.get(key)
            setattr(self, "_" + key, None if v is None else np.array(v, dtype=float))
        self._dt_acc = float(state.get("dt_acc", 0.0))
        self._t_base = math.nan
        self._calls_in_step = 0
        self._sens = {}
        for k, v in (state.get("column_sensitivities") or {}).items():
            sens = np.array(v["dp_dk"], dtype=float)
            self._sens[int(k)] = (np.empty(sens.shape[1:]), sens,
                                  np.array(v["known"], dtype=bool).reshape(-1))
        for f, s in zip(self.films(), state["films"]):
            f.set_state(s)

    def films(self):
        return ()


class JournalFilmLoads:
    """The journal film's part of a coupling: kinematics vector, film and contact loads.

    Shared by the rotor coupling below and the connector coupling of ``connectors.py``.
    """

    def _setup_film(self, film, contact_stiffness):
        self.film = film
        g = film.geometry
        self.clearance = g.clearance
        self.half_length = 0.5 * g.length
        self.contact_stiffness = float(contact_stiffness)
        self.contact_delta = CONTACT_SMOOTHING * g.clearance
        self._count_from_here()
        self._kin = np.zeros(11)
        self._kin_base = np.zeros(11)
        self._frel = np.zeros(6)
        # generalised-force map (no local dofs here; a rotor coupling sets its own)
        self.B = np.zeros((0, 6))

    def films(self):
        return (self.film,)

    def _commit_films(self):
        self.film.commit()

    def _solve(self, dt):
        return self.film.solve_kin(self._kin, dt)

    def _film_loads(self, t, dt):
        """Film plus contact loads at self._kin into self._frel (Fx, Fy, Mx, My, Tj, Tb),
        and their generalised forces B frel into self._f (inside ``add_into`` also added
        into the rotor's force vector)."""
        out = self._timed_solve(t, dt)
        fr = self._f_rotor
        if fr is None:
            CM.journal_generalized_loads(out, self.B, self._kin, self.clearance,
                                         self.half_length, self.contact_stiffness,
                                         self.contact_delta, CONTACT_ONSET, self._frel,
                                         self._f)
        else:
            CM.journal_loads_into(out, self.B, self._kin, self.clearance, self.half_length,
                                  self.contact_stiffness, self.contact_delta, CONTACT_ONSET,
                                  self._frel, self._f, self.dofs, fr)
        return self._frel


class JournalCoupling(JournalFilmLoads, Coupling):
    """A JournalFilm between local coordinate sets; see the module docstring.

    Parameters
    ----------
    model : RotorModel
    film : JournalFilm
    name : str
    dofs : int array, object-local dof indices the film acts on
    A : (4, n_local) float, relative kinematics = A @ q[dofs]
    journal_spin : 'rotor' (Omega(t) of the speed profile), None (at rest) or the local
        index of the journal's spin coordinate
    bore_spin : None (at rest) or the local index of the bore's spin coordinate (its value
        is the bore angle phi_bore, its rate omega_bore)
    contact_stiffness : float (N/m), 0 for none
    """

    kind = "journal film"
    chain = True

    def __init__(self, model, film, name, dofs, A, journal_spin="rotor", bore_spin=None,
                 contact_stiffness=0.0):
        super().__init__(model, name, dofs)
        self._setup_film(film, contact_stiffness)
        self.A = np.ascontiguousarray(A, dtype=float)
        n = self.n_local
        self.journal_spin = journal_spin
        self._sj = int(journal_spin) if isinstance(journal_spin, (int, np.integer)) else -1
        self._sb = int(bore_spin) if bore_spin is not None else -1
        self._rotor_spin = journal_spin == "rotor"
        self.B = np.zeros((n, 6))
        self.B[:, :4] = self.A.T
        if self._sj >= 0:
            self.B[self._sj, 4] = 1.0
        if self._sb >= 0:
            self.B[self._sb, 5] = 1.0
        self._f_base = np.zeros(6)
        self._spin_code = CM.SPIN_ROTOR if self._rotor_spin else self._sj

    def _set_kin(self, t, q, q_t, omega=None):
        """Film kinematics from the rotor coordinates q, q_t (float arrays; m, rad);
        omega: the rotor speed at t (rad/s), None: from the speed profile."""
        if not self._rotor_spin:
            omega = 0.0
        elif omega is None:
            omega = self.model.speed_profile.omega(t)
        CM.journal_kinematics(q, q_t, self.dofs, self.A, omega, self._spin_code, self._sb,
                              self._kin)

    def _loads(self, t, dt):
        return self._film_loads(t, dt)

    def _nearer(self, ka, kp, w, scale):
        return CM.journal_nearer(self._kin, self._kin_base, ka, kp, w, self.clearance,
                                 self.half_length, scale)

    def force(self, t, q, q_t):
        self._set_kin(t, q, q_t)
        self._base_solve(t)         # _film_loads formed self._frel and self._f
        self._keep_base_loads()
        return self.dofs, self._f

    def add_into(self, t, q, q_t, omega, f):
        """``force`` with its generalised forces added into the rotor's force vector f
        (N, N m) by the same numba call that forms them: the rotor's path for its own
        bearings (RotorModel.add_force, ``addInto``); omega: the rotor speed at t (rad/s)."""
        self._set_kin(t, q, q_t, omega)
        self._f_rotor = f
        try:
            self._base_solve(t)
        finally:
            self._f_rotor = None
        self._keep_base_loads()

    def _keep_base_loads(self):
        # the base evaluation's loads (_base_loads) keep their buffer; the next solve
        # writes into the other one
        self._f_base, self._frel = self._frel, self._f_base

    def jacobian(self, t, q, q_t):
        """(dofs, df/dq, df/dq_t) by finite differences in the relative variables.

        ``fd_scheme`` 'forward' (default: reuses the residual evaluation just made at the
        same state as base point: 8 film solves plus 1 per spin dof) or 'central' (16 plus
        2 per spin dof). On the semi-floating-ring bench (scripts/bench_bearings.py) both
        give the same trajectory within 4e-10 m of a full-Newton 1e-10 reference over 250
        steps of a violent start (the time-step error there is 1.4e-6 m), with 20 % fewer
        film solves for forward. (Forward once made the semi-floating ring run with
        bushing contact fail; that ended with the contact onset inside the clearance.)
        Newton's own request inside time integration differentiates along Newton's
        directions instead (NEWTON_DIRECTION_DIFFERENCES): 4 film solves plus 1 per spin
        dof, df/dq the combination fODE2 df/dq + fODE2_t df/dq_t over fODE2, df/dq_t
        the spin columns only."""
        self.n_jacobian += 1
        self._set_kin(t, q, q_t)
        dt = self.dt(t)
        k0 = self._kin.copy()
        f0 = self._base_loads(t, dt, k0, self._f_base)
        c, hl = self.clearance, self.half_length
        hx = POSITION_STEP * c
        v = max(math.hypot(k0[4], k0[5]), hl * math.hypot(k0[6], k0[7]))
        hv = VELOCITY_STEP * max(v, VELOCITY_FLOOR)
        Dx, Dv = self._position_rate_columns(t, dt, k0, f0, (hx, hx, hx / hl, hx / hl),
                                             (hv, hv, hv / hl, hv / hl))
        Jq = self.B @ Dx @ self.A
        Jv = self.B @ Dv @ self.A
        for s, ik in ((self._sj, 8), (self._sb, 9)):
            if s >= 0:
                hs = SPIN_STEP * max(abs(k0[ik]), SPIN_FLOOR)
                Jv[:, s] += self.B @ self._differences(t, dt, k0, f0, (ik,), (hs,))[:, 0]
        self._last_is_base = False
        return self.dofs, Jq, Jv

    def outputs(self):
        """Film outputs of the last base evaluation (SI): journal relative to bore; film
        loads on the journal (Fx, Fy, Mx, My) and the solid-contact force on the journal
        (contact_Fx, contact_Fy, N) separately."""
        o = self.film.out
        k = self._kin_base
        e = math.hypot(k[0], k[1])
        fc = np.zeros(4)
        if self.contact_stiffness > 0.0:
            edge_contact(k, fc, self.clearance, self.half_length, self.contact_stiffness,
                         self.contact_delta)
        return {"contact_Fx": float(fc[0]), "contact_Fy": float(fc[1]),"ex": float(k[0]), "ey": float(k[1]), "eccentricity": e / self.clearance,
                "Fx": float(o[0]), "Fy": float(o[1]), "Mx": float(o[2]), "My": float(o[3]),
                "torque_journal": float(o[4]), "torque_bore": float(o[5]),
                "h_min": float(o[8]), "p_max": float(o[6]), "contact": bool(o[9])}


class ThrustFilmLoads:
    """The double-acting thrust bearing's part of a coupling (rotor and connector)."""

    def _setup_bearing(self, bearing):
        self.bearing = bearing
        self._count_from_here()
        self._kin = np.zeros(7)        # u, tilt_x, tilt_y, vu, wx, wy, omega
        self._kin_base = np.zeros(7)

    def films(self):
        return (self.bearing.compressor, self.bearing.turbine)

    def _commit_films(self):
        self.bearing.commit()

    def _solve(self, dt):
        return self.bearing.solve_runner(self._kin, dt)


class ThrustCoupling(ThrustFilmLoads, Coupling):
    """A DoubleActingThrustBearing between a station's (uz, phi_x, phi_y) and ground.

    Runner tilts equal the rotor tilts: a runner-face point at (r cos p, r sin p) moves by
    r (phi_x sin p - phi_y cos p) along z, which is the thrust film's tilt convention.
    """

    kind = "double-acting thrust bearing"
    chain = True

    def __init__(self, model, bearing, name, dofs):
        super().__init__(model, name, dofs)
        self._setup_bearing(bearing)
        r = bearing.turbine.geometry.r_out
        self._scale = (bearing.total_clearance, r)

    def _set_kin(self, t, q, q_t, omega=None):
        # dofs ordered uz, phi_x, phi_y; omega None: from the speed profile
        if omega is None:
            omega = self.model.speed_profile.omega(t)
        CM.thrust_kinematics(q, q_t, self.dofs, omega, self._kin)

    def _loads(self, t, dt):
        """Net axial force and tilting moments on the runner (N, N m)."""
        return self._timed_solve(t, dt)[0:3]

    def _nearer(self, ka, kp, w, scale):
        return CM.thrust_nearer(self._kin, self._kin_base, ka, kp, w, self._scale[0],
                                self._scale[1], scale)

    def force(self, t, q, q_t):
        self._set_kin(t, q, q_t)
        self._f[:] = self._base_solve(t)
        return self.dofs, self._f

    def add_into(self, t, q, q_t, omega, f):
        """``force`` with the loads added into the rotor's force vector f (N, N m); see
        JournalCoupling.add_into."""
        self._set_kin(t, q, q_t, omega)
        CM.add_at(f, self.dofs, self._base_solve(t))

    def jacobian(self, t, q, q_t):
        """(dofs, df/dq, df/dq_t) by finite differences in (uz, tilts) and their rates:
        forward (6 solves, the residual evaluation at the same state as base point) or
        central (12), as ``fd_scheme``; Newton's own request along Newton's directions
        (3 solves, see JournalCoupling.jacobian)."""
        self.n_jacobian += 1
        self._set_kin(t, q, q_t)
        dt = self.dt(t)
        k0 = self._kin.copy()
        f0 = self._base_loads(t, dt, k0, self.bearing.out[0:3])
        s, r = self._scale
        hx = POSITION_STEP * s
        hv = VELOCITY_STEP * max(abs(k0[3]), VELOCITY_FLOOR)
        Dx, Dv = self._position_rate_columns(t, dt, k0, f0, (hx, hx / r, hx / r),
                                             (hv, hv / r, hv / r))
        self._last_is_base = False
        return self.dofs, Dx, Dv

    def outputs(self):
        o = self.bearing.out
        k = self._kin_base
        return {"uz": float(k[0]), "tilt_x": float(k[1]), "tilt_y": float(k[2]),
                "Fz": float(o[0]), "Mx": float(o[1]), "My": float(o[2]),
                "torque": float(o[3]), "h_min": float(o[4]),
                "p_max": float(max(self.bearing.compressor.out[5],
                                   self.bearing.turbine.out[5])),
                "contact": bool(self.bearing.compressor.out[8] or
                                self.bearing.turbine.out[8])}
