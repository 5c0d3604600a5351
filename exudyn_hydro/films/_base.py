"""History handling shared by every film solver: status checks, commit, reset, state."""
from __future__ import annotations

import math

import numpy as np

from .. import constants as C
from .._checks import check_open_unit
from ..kernels import multigrid as MG
from ..kernels import direct as DIRECT
from ..kernels import separable as SEP
from ..kernels.film_solve import (build_full_film_operator,
                                  balance_on_demand)
from ..kernels.extrapolation import (extrapolation_weights as _lagrange, shift_history,
                                      moved_start)

#: Commits after which a frozen full-film operator is rebuilt even if the solves have not
#: slowed down (its state drifts from the current one).
FREEZE_MAX_AGE = 50


#: A cubic warm start (extrapolate order 3) is used only while the accepted fields' third
#: difference (extrapolation.shift_history) exceeds this many tolerances; below it the
#: difference is solve noise, which the cubic amplifies: at orbit steps of 1e-3 / 3e-3 /
#: 1e-2 / 3e-2 / 0.1 rad (64x16, tol 1e-7) it is 1.5e-7 / 1.4e-7 / 6e-7 / 2.5e-5 / 3.7e-4,
#: and the cubic takes half-Sommerfeld solves from 1.3 / - / 3.0 / 4.6 / 7.8 iterations
#: (quadratic) to 2.1 / - / 2.1 / 3.0 / 6.9.
CUBIC_GATE = 3.0
#: Default of ``FilmHistory.direct``: off. Direct Newton (kernels/direct.py) solves a
#: 24x6 two-phase film along a whirl orbit in 0.62-0.76 of the multigrid's time, but it
#: does not make the run-up faster. Used for every solve, it made the coarse V2
#: turbocharger run-up to 0.6 s slower (234 s against 177 s side by side; in the whirl 7.15
#: against 6.72 force calls, 2.25 against 1.87 Jacobians, 109 against 94 film solves per
#: step): the cause was its held solves (the Jacobian's difference columns and Newton's
#: chained evaluations, FilmHistory.hold_start) -- with those left to the iterative solver
#: (as now) the counts are the iterative solver's to the digit, and the run took 166 s
#: against 163 s (session 9, side by side).
DIRECT_DEFAULT = False
#: The direct solver's scratch of a film it does not serve (or that does not use it).
_NO_DIRECT = np.zeros((1, 1, 1, 1))
#: Default of ``FilmHistory.separable``: full-film solves (half-Sommerfeld, full Sommerfeld)
#: by conjugate gradients with the separable preconditioner of kernels/separable.py on the
#: films it serves, instead of the line sweeps and multigrid.
SEPARABLE_DEFAULT = True
#: The separable solver's five arrays in the kernels' workspace tuple ``_mg`` (plan,
#: cells, scratch: kernels/separable.py), between bsrc and the direct solver's scratch.
_SEP_SLOTS = slice(13, 18)
#: Entries of the kernels' control vector ``_ext`` (kernels/film_solve.py): 0-5 the warm
#: start, 6-7 the balance on demand, 8 the one-shot tolerance of the next solve
#: (``solve_tolerance``), 9 the iterations so far, 10 the last solve's tolerance, 11 held
#: starts by direct Newton too (``_DIRECT_HELD``).
_EXT_SIZE = 12
#: Models solved as a full film (F = 1 everywhere).
_FULL_FILM_MODELS = frozenset((C.Cavitation.NONE, C.Cavitation.HALF_SOMMERFELD))
#: Models whose default warm start (``extrapolate=True``) is quadratic, not cubic.
_QUADRATIC_MODELS = frozenset((C.Cavitation.TWO_PHASE, C.Cavitation.REYNOLDS,
                               C.Cavitation.JFO))


class FilmConvergenceError(RuntimeError):
    """A film solve that did not reach its tolerance; carries the residual."""

    def __init__(self, message, update, residual, iterations):
        super().__init__(message)
        self.update = update
        self.residual = residual
        self.iterations = iterations


def extrapolation_weights(order, n_commits, dt, h1, h2, h3=float("inf")):
    """(c1, c2, c3) of the warm start
    p = p_n + c1 (p_n - p_n-1) + c2 (p_n-1 - p_n-2) + c3 (p_n-2 - p_n-3): Lagrange
    extrapolation to t_n + dt from the accepted fields at t_n, t_n - h1, t_n - h1 - h2
    and t_n - h1 - h2 - h3 (s); see kernels/extrapolation.py."""
    return _lagrange(int(order), int(n_commits), float(dt), float(h1), float(h2), float(h3))


class FilmHistory:
    """Mixin for film solvers: trial field (p, F) vs accepted field (p_acc, F_acc).

    A subclass sets the arrays ``_p, _F, _p_acc, _F_acc, _fixed, _pfix, _T, _prm``, the raw
    output vector ``out``, ``p_ambient, model, lubricant, cavitation, on_fail``, implements
    ``set_temperature`` and ``_grid_label``, and names its kinematics in ``KIN_NAMES`` and
    its output indices in ``_OUT_STATUS, _OUT_ITER, _OUT_UPDATE, _OUT_RESIDUAL`` and the
    first of its four balance entries (edge flows, storage rate, balance error) in
    ``_OUT_FLOW_FIRST``.
    """

    KIN_NAMES = ()
    _OUT_STATUS = _OUT_ITER = _OUT_UPDATE = _OUT_RESIDUAL = _OUT_FLOW_FIRST = 0
    _KIND = "film"
    #: Held starts (``hold_start``) of a film solved by direct Newton go by it too.
    _DIRECT_HELD = False

    def _direct_default(self):
        """Initial value of ``direct`` (DIRECT_DEFAULT; a subclass may choose by model)."""
        return DIRECT_DEFAULT

    def _allocate_workspace(self, n1, n2, n_supply, out_size):
        """Preallocate fields, face coefficients and scratch of an (n1, n2) film once."""
        shape = (n1, n2)
        self._p = np.empty(shape)
        self._F = np.ones(shape)
        self._dF = np.zeros(shape)
        self._p_acc = np.full(shape, float(self.p_ambient))
        self._F_acc = np.ones(shape)
        self._g1 = np.zeros(shape)
        self._c1 = np.zeros(shape)
        self._g2 = np.zeros((n1, n2 + 1))
        self._c2 = np.zeros((n1, n2 + 1))
        self._a = np.zeros(shape)
        self._h = np.zeros(shape)
        self._hdot = np.zeros(shape)
        self._mask = np.zeros(shape, dtype=np.int64)
        self._w1 = np.zeros((8, n1))
        self._w2 = np.zeros((8, n2))
        self._stats = np.zeros(4)
        self._supply_out = np.zeros(max(n_supply, 1))
        self.out = np.zeros(out_size)   #: raw output vector of the last solve
        plan = MG.plan_levels(n1, n2)
        self._mg = (plan["m1"], plan["m2"], plan["off"], plan["first"], plan["ratio"],
                    MG.allocate(plan), np.zeros((8, max(n1, 1))), np.zeros((8, max(n2, 1))),
                    np.zeros((4, n1, n2)), np.zeros((n2, 2)), np.zeros((3, n1, n2)),
                    np.zeros(shape), np.zeros(shape)) + SEP.dummy() + (
                    _NO_DIRECT, np.zeros((3, n1, n2)), np.zeros(_EXT_SIZE))
        self._p_prev = self._mg[-2]
        self._ext = self._mg[-1]
        self._ext[11] = 1.0 if self._DIRECT_HELD else 0.0
        # direct Newton's scratch (kernels/direct.py), allocated when ``direct`` is first
        # switched on (~0.8 MB per 64 x 16 film)
        self._dw = _NO_DIRECT
        self.direct = self._direct_default()
        self._sep = None        # the separable solver's arrays for this film (or None)
        self._separable = SEPARABLE_DEFAULT
        self._p_hold = np.empty(shape)
        # the accepted fraction field of a solve whose balance is pending at a commit
        self._F_kept = np.empty(shape)
        self._F_hold = np.ones(shape)
        self._held = False      # solves start from (_p_hold, _F_hold): see hold_start
        self._hold_fresh = False  # and (_p, _F) still equal them (hold_start)
        self._hold_saved = True   # (_p_hold, _F_hold) hold the held fields (hold_start)
        self._hold_reuse = True   # more than one solve may start from them
        self._dt_trial = float("inf")
        self._dt_accepted = float("inf")
        self._dt_before = float("inf")     # the accepted step before that one
        self._dt_before2 = float("inf")    # and the one before that
        self._third = 0.0                  # third difference of the accepted fields
        self._n_commits = 0
        self._ext_key = None    # (order, dt) of the warm-start weights in _ext
        self._freeze_age = 0
        self._freeze_iters = 0
        self._frozen = None     # copy of the frozen operator (the kernels use the workspace)
        self._fell_back = False  # the last solve did not use the frozen operator
        #: Freeze the full-film line factors and multigrid hierarchy at accepted time steps
        #: and reuse them in the solves of the following steps (rebuilt when the accepted
        #: solve needs more iterations than the fewest since the last rebuild, did not use
        #: it -- the state moved too far, film_solve.FROZEN_FIT --, or after
        #: FREEZE_MAX_AGE commits). Converged results are the same within the tolerance;
        #: set False to build them in every solve.
        self.freeze = True
        #: Extrapolate the warm start in time from the last accepted fields (transient
        #: steps of similar size): polynomial order 3 (four fields; used only while the
        #: fields' third difference is above CUBIC_GATE tolerances, else 2), 2, 1, or 0 /
        #: False (start every step from the last accepted field itself); True: 3 for the
        #: full-film models, 2 for Swift-Stieber, JFO and two-phase. Two-phase cells that
        #: were not fully filled in every field the extrapolation uses take the linear
        #: order (_warm_start): across the saturation kink of F(p) a higher order
        #: overshoots. Iterations per
        #: solve at tol 1e-7 along a whirl orbit of a 64x16 film, orbit steps 1e-3 / 1e-2 /
        #: 3e-2 / 0.1 rad (scripts/bench_films.py --orbit-step), orders 1 / 2 / 3 (ungated):
        #: half-Sommerfeld 2.0 / 5.6 / 6.8 / 8.7, 1.3 / 3.0 / 4.6 / 7.8, 2.1 / 2.1 / 3.0 / 6.9;
        #: JFO 2.2 / 5.0 / 5.9 / 9.9, 2.3 / 4.5 / 5.6 / 9.2, 2.4 / 4.8 / 5.7 / 9.3;
        #: Swift-Stieber 1.7 / 5.0 / 5.8 / 7.2, 1.8 / 3.3 / 4.4 / 6.5, 1.9 / 3.4 / 4.0 / 6.0;
        #: two-phase 2.3 / 5.2 / 6.3 / 8.3, 1.8 / 5.1 / 6.2 / 8.6, 2.4 / 5.3 / 6.6 / 8.7;
        #: two-phase with the filled-cell gate (remeasured, order 1: 2.17 / 5.12 /
        #: 6.45 / 8.12): order 2 1.55 / 4.67 / 5.97 / 7.78, order 3 1.77 / 4.92 / 6.17 /
        #: 7.75; Jeffcott bench (scripts/bench_bearings.py) 4.50 -> 4.23 iterations per
        #: solve with order 2.
        self.extrapolate = True
        self._solved = False

    def _check_status(self, kin):
        """Turn the kernel's status into a ValueError / FilmConvergenceError."""
        self._solved = True
        self._hold_fresh = False
        self._fell_back = self._frozen is not None and self._ext.item(1) == 0.0
        if self._fell_back:
            # the solve fell back to an operator of its own state: put the frozen one back,
            # so that every solve until the next commit starts from the same operator
            self._restore_operator(self._frozen)
        o = self.out
        status = o.item(self._OUT_STATUS)
        if status == 1.0:
            return
        if status < 0:
            self._ext[8] = 0.0      # the kernel stopped before it used the tolerance
            bad = [n for n, v in zip(self.KIN_NAMES, kin) if not np.isfinite(v)]
            raise ValueError(f"kinematics {bad} must be finite")
        if status == 0 and self.on_fail == "raise":
            raise FilmConvergenceError(
                f"{self._KIND} ({self.cavitation}, {self._grid_label()}) did not converge in "
                f"{int(o[self._OUT_ITER])} iterations: relative update "
                f"{o[self._OUT_UPDATE]:.3e} > tol {self._ext[10]:.1e}, residual "
                f"{o[self._OUT_RESIDUAL]:.3e}",
                o[self._OUT_UPDATE], o[self._OUT_RESIDUAL], int(o[self._OUT_ITER]))

    def hold_start(self, reuse=True):
        """Start the following solves from the last solve's fields, not from the accepted
        history, until ``release_start()`` (``reuse`` False: only the next solve).

        For the finite-difference columns of a Newton Jacobian: their states lie a
        perturbation away from the last solve's, so they converge in about half the
        iterations (semi-floating-ring bench: 6.5 -> 3.6). The price is accuracy: solves
        that all start from the accepted history follow the same iterations, so their
        errors cancel in the difference (derivatives good to ~1e-7), while a held solve
        stops on its update criterion at an error of a few tolerances, which is 1e-4 to
        2e-2 of a difference (worst seen: a thrust film's squeeze damping, tests/
        test_bearing_elements.py). Newton does not notice (same iterations per step);
        a linearisation would, hence the elements use it only inside time integration
        (elements._coupling.held_differences), where Newton's later residual evaluations
        of a step also start from the step's latest base solve when it is the nearer
        start (``_coupling.CHAIN_BASE_SOLVES``). The first solve of a step, and every
        solve after ``commit`` or ``release_start``, starts from the accepted history.
        """
        if not self._solved:
            raise RuntimeError("hold_start() before any solve")
        self._held = True
        # the held fields are the trial fields as they are; they are copied aside only
        # when a solve or a caller is about to change them while another solve may still
        # start from them (_save_hold). reuse=False: only the next solve starts from them
        # (Newton's chained base solves, each of which holds its own result): no copy.
        self._hold_fresh = True
        self._hold_saved = False
        self._hold_reuse = bool(reuse)

    def _save_hold(self):
        """Copy the held fields aside (hold_start) if they are not yet and the trial
        fields still are them (no solve since: else the single solve of a
        hold_start(reuse=False) has used them up)."""
        if not self._hold_saved and self._hold_fresh:
            self._p_hold[:] = self._p
            if self.model not in _FULL_FILM_MODELS:     # a full film's F stays 1
                self._F_hold[:] = self._F
            self._hold_saved = True

    def _check_hold_kept(self):
        """The held fields are needed from their copy: there must be one (a
        hold_start(reuse=False) has none once its solve has run)."""
        if not self._hold_saved:
            raise RuntimeError("a hold_start(reuse=False) serves one solve only")

    def reuse_hold(self):
        """Let more than one of the following solves start from the held fields (a
        hold_start(reuse=False) that a Jacobian's difference columns take over)."""
        self._hold_reuse = True

    @property
    def held(self):
        """True while solves start from held fields (``hold_start``)."""
        return self._held

    @property
    def held_pressure(self):
        """The pressure field (Pa) that held solves start from (``hold_start``), in place:
        a caller may write a predicted start into it (the difference columns of
        ``elements._coupling``)."""
        self._save_hold()
        self._check_hold_kept()
        self._hold_fresh = False
        return self._p_hold

    def move_held_start(self, sens, known, kin, kin_from, dk):
        """Start the next solve from the held pressure field (``hold_start``), solved at
        the kinematics ``kin_from``, carried to ``kin`` to first order: p_held + sum_k
        (kin_k - kin_from_k) sens[k] over the entries whose derivative is ``known``
        (sens: Pa per unit of each kinematics entry; dk: scratch of kin's size;
        extrapolation.moved_start)."""
        if not self._held:
            raise RuntimeError("move_held_start() without a held start")
        self._save_hold()
        self._check_hold_kept()
        moved_start(self._p_hold, self._p, sens, known, kin, kin_from, dk)
        if self.model not in _FULL_FILM_MODELS:
            self._F[:] = self._F_hold
        # the next solve starts from the trial fields as they are now; the held copy is
        # no longer its start
        self._hold_fresh = True
        self._hold_saved = False

    def release_start(self):
        """Back to solves that start from the accepted history (see ``hold_start``)."""
        self._held = False
        self._ext[3] = 0.0

    def _prepare_step(self, dt):
        """Set 1/dt and the warm-start extrapolation factor of the next solve."""
        if self._held:
            if not self._hold_fresh:
                self._check_hold_kept()
                self._p[:] = self._p_hold
                if self.model not in _FULL_FILM_MODELS:
                    self._F[:] = self._F_hold
            elif self._hold_reuse:
                self._save_hold()     # this solve changes the fields that later ones need
            self._ext[3] = 1.0
        order = self._order
        if order is None:
            order = self._order = self._extrapolation_order()
        if order == 3:
            tol = self._ext.item(8) or self._prm.item(11)      # this solve's tolerance
            if self._third < CUBIC_GATE * tol:
                order = 2
        # the weights depend on the history only through commits (which clear the key),
        # and 1/dt on dt, so the solves of one time step set them once
        key = (order, dt)
        if key == self._ext_key:
            return
        self._prm[13] = 0.0 if dt == math.inf else 1.0 / dt
        self._dt_trial = float(dt)
        self._ext_key = key
        ext = self._ext
        ext[0], ext[2], ext[4] = _lagrange(order, self._n_commits, float(dt),
                                           self._dt_accepted, self._dt_before,
                                           self._dt_before2)
        # two-phase: the linear weight dt / h1 for the cells not filled throughout
        # (_warm_start); it exists wherever a higher order does (ext[0] != 0)
        ext[5] = 0.0
        if order > 1 and ext[0] != 0.0 and self.model == C.Cavitation.TWO_PHASE:
            ext[5] = dt / self._dt_accepted

    @property
    def extrapolate(self):
        """Warm-start extrapolation in time (see ``_allocate_workspace``): 3, 2, 1, 0 /
        False, or True (the model's default order)."""
        return self._extrapolate

    @extrapolate.setter
    def extrapolate(self, order):
        self._extrapolate = order
        self._order = None          # _prepare_step's cached _extrapolation_order()

    def _extrapolation_order(self):
        """The polynomial order that ``extrapolate`` asks for (before the cubic gate)."""
        order = self._extrapolate
        if order is True:
            return self._default_order
        return int(order)

    @property
    def _default_order(self):
        """The order of ``extrapolate=True``: quadratic for the models in
        _QUADRATIC_MODELS, cubic for the full films."""
        return 2 if self.model in _QUADRATIC_MODELS else 3

    @property
    def direct(self):
        """True if two-phase solves go by direct Newton (kernels/direct.py; films with at
        most DIRECT_MAX_N2 cells in the open direction; off by default for journal films,
        DIRECT_DEFAULT, on for two-phase thrust films); False: the line sweeps and
        multigrid. Set it before the first solve or after a commit."""
        return self._mg[-3].shape[0] > 1

    @direct.setter
    def direct(self, on):
        if on and self._dw.shape[0] == 1:
            self._dw = np.zeros(DIRECT.workspace_shape(*self._p.shape))
        dw = self._dw if on else _NO_DIRECT
        self._mg = self._mg[:-3] + (dw, self._p_prev, self._ext)

    @property
    def separable(self):
        """True if full-film solves go by conjugate gradients with the separable
        preconditioner (kernels/separable.py; SEPARABLE_DEFAULT), on films it serves: a
        full-film model whose supply features outside held rows and columns have at most
        separable.MAX_CAPACITANCE rim cells. False: the line sweeps and multigrid."""
        return self._mg[_SEP_SLOTS.start].shape[0] > 1     # its plan (no tuple slice)

    @separable.setter
    def separable(self, on):
        self._separable = bool(on)
        self._use_separable()

    def _use_separable(self):
        arrays = self._sep if (self._separable and self._sep is not None) else SEP.dummy()
        mg = list(self._mg)
        mg[_SEP_SLOTS] = arrays
        self._mg = tuple(mg)
        if self.separable:
            self._ext[1] = 0.0      # no frozen multigrid operator while it serves
            self._frozen = None

    def _plan_separable(self):
        """Plan the separable solver from the grid's reference conductances (at set-up and
        when the temperature changes)."""
        self._sep = None
        if self.model in (C.Cavitation.NONE, C.Cavitation.HALF_SOMMERFELD):
            g1, g2 = self._reference_conductances()
            plan = SEP.plan(g1, g2, self._fixed)
            if plan is not None:
                n1, n2 = self._fixed.shape
                self._sep = plan + SEP.allocate(n1, n2, plan[1])
        self._use_separable()

    def _reference_conductances(self):
        """(g1, g2) face conductances (kg/(s Pa)) of a reference state (subclasses)."""
        raise NotImplementedError

    def solve_tolerance(self, tol):
        """Solve the next solve (only that one) to the relative tolerance ``tol`` (-)
        instead of ``tolerance``; 0: to ``tolerance``. For an element's looser residual
        solves (elements._coupling); not checked: 0 <= tol < 1."""
        self._ext[8] = tol

    @property
    def iterations_total(self):
        """Iterations of all solves of this film so far (-)."""
        return int(self._ext[9])

    @property
    def tolerance(self):
        """Relative tolerance of the solve on the pressure update (-)."""
        return float(self._prm[11])

    @tolerance.setter
    def tolerance(self, tol):
        check_open_unit("tolerance", tol)
        self._prm[11] = float(tol)

    @property
    def flows_on_demand(self):
        """True: a converged solve leaves its mass balance (the edge, feature and storage
        flows, the balance error and the normalised residual) for later; ``result()``
        forms it from that solve's fields when asked. The loads do not need it, and on a
        64x16 journal film it is 13 of ~80 us per solve, so the bearing elements' films
        (which solve ~3 times per time step and report no flows) use it. A solve that
        does not converge forms it at once (its residual goes into the error). Default
        False: every solve forms it."""
        return self._ext[6] != 0.0

    @flows_on_demand.setter
    def flows_on_demand(self, on):
        self._ext[6] = 1.0 if on else 0.0

    def _ensure_flows(self):
        """Form the balance that the last solve left for later (``flows_on_demand``)."""
        if self._ext[7] != 0.0:
            self._balance_kernel()

    def _settle_flows(self):
        """Before the history changes: form a pending balance of a mass-conserving model,
        whose storage term reads the accepted fraction field. (A full film's does not:
        F = 1 in both fields, so its balance stays valid until the next solve.)"""
        if self._ext[7] != 0.0 and self.model not in _FULL_FILM_MODELS:
            self._balance_kernel()

    def _keep_flows(self):
        """At a commit, before the history shift: a pending balance of a mass-conserving
        model reads the accepted fraction field, which the shift replaces. Keep that field
        for it (control entry 7 + 2, kernels/film_solve.balance_on_demand) instead of
        forming the balance: the bearing elements' films commit every time step and never
        ask for it (64x16 two-phase: a copy instead of ~13 us of balance per commit)."""
        e = self._ext.item(7)
        if e != 0.0 and e <= 2.0 and self.model not in _FULL_FILM_MODELS:
            self._F_kept[:] = self._F_acc
            self._ext[7] = e + 2.0

    def _balance_kernel(self):
        """Form the balance the last solve left for later (kernels/film_solve.py), into
        ``out`` at the subclass's _OUT_FLOW_FIRST and _OUT_RESIDUAL."""
        mg = self._mg
        balance_on_demand(self._prm, self._p, self._F, self._g1, self._c1, self._g2,
                          self._c2, self._pb_lo, self._pb_hi, self._a, self._h, self._hdot,
                          self._F_acc, self._F_kept, self._fixed, self._w1, self._stats,
                          self._supply_out, self.out, mg[11], mg[12], mg[15], self._ext,
                          self._OUT_FLOW_FIRST, self._OUT_RESIDUAL, self._balance_scale())

    def _balance_scale(self):
        """Factor of the flows in ``out`` (1; a thrust film of one segment: the ring)."""
        return 1.0

    def commit(self):
        """Accept the last solve as the new history state (call at accepted time steps)."""
        if not getattr(self, "_solved", False):
            raise RuntimeError("commit() before any solve")
        self._keep_flows()
        # the cubic gate's third difference, once the history holds four fields
        order = self._order
        if order is None:
            order = self._order = self._extrapolation_order()
        third = self._n_commits >= 3 and order >= 3
        d3 = shift_history(self._p, self._F, self._p_acc, self._F_acc, self._p_prev,
                           self._fixed, third)
        if third:
            self._third = d3
        self._dt_before2 = self._dt_before
        self._dt_before = self._dt_accepted
        self._dt_accepted = self._dt_trial
        self._n_commits += 1
        self._ext_key = None
        self.release_start()
        self._update_frozen_operator()
        if self._dw.shape[0] > 1:
            DIRECT.keep_factors(self._dw, self._prm[13])

    def _update_frozen_operator(self):
        """Rebuild the frozen full-film operator from the accepted state when it is due."""
        if self.model not in _FULL_FILM_MODELS:
            return
        if self.separable:
            # the separable solver's preconditioner serves the following steps too, while
            # it fits their conductances (kernels/film_solve.py); get_state keeps it
            self._frozen = None
            return
        if not self.freeze:
            self._ext[1] = 0.0
            self._frozen = None
            return
        iters = int(self.out[self._OUT_ITER])
        if (self._frozen is None or self._fell_back or self._freeze_age >= FREEZE_MAX_AGE
                or iters > self._freeze_iters):
            m1, m2, off, first, ratio, A, wl, wm, Li, Si, Lj = self._mg[:11]
            build_full_film_operator(self._p, self._F, self._dF, self._g1, self._c1,
                                     self._g2, self._c2, self._a, self._h, self._hdot,
                                     self._prm[13], self._fixed, self._w1, m1, m2, off,
                                     first, ratio, A, wl, Li, Si, Lj)
            self._frozen = self._copy_operator(self._frozen)
            self._ext[1] = 1.0
            self._freeze_age = 0
            self._freeze_iters = 1 << 30
        else:
            self._freeze_age += 1
            self._freeze_iters = min(self._freeze_iters, iters)

    def _copy_operator(self, into=None):
        """Copy of the workspace's line factors and multigrid hierarchy (into ``into``)."""
        A, wl, wm, Li, Si, Lj = self._mg[5:11]
        if into is None:
            return {"A": A.copy(), "Li": Li.copy(), "Si": Si.copy(), "Lj": Lj.copy()}
        for k, v in (("A", A), ("Li", Li), ("Si", Si), ("Lj", Lj)):
            into[k][...] = v
        return into

    def _restore_operator(self, op):
        A, wl, wm, Li, Si, Lj = self._mg[5:11]
        A[...] = op["A"]
        Li[...] = op["Li"]
        Si[...] = op["Si"]
        Lj[...] = op["Lj"]
        self._ext[1] = 1.0

    def reset(self):
        """Forget the history: ambient pressure (supply pressure in feeds), full film."""
        self._settle_flows()
        self._p_acc[:] = self.p_ambient
        fed = self._fixed >= 0
        self._p_acc[fed] = self._pfix[fed]
        self._F_acc[:] = 1.0
        if self.model == C.Cavitation.TWO_PHASE:
            self._F_acc[:] = self.lubricant.fraction(self._p_acc, self._T)
        self._n_commits = 0
        self._ext_key = None
        self._third = 0.0
        self._ext[1] = 0.0
        self._frozen = None
        if self._dw.shape[0] > 1:
            self._dw[...] = 0.0
        self.release_start()

    def get_state(self):
        """Copy of the committed film state (pressure, fraction, temperature, history)."""
        return {"pressure": self._p_acc.copy(), "fraction": self._F_acc.copy(),
                "temperature": self._T.copy(), "pressure_previous": self._p_prev[0].copy(),
                "pressure_before": self._p_prev[1].copy(),
                "pressure_before2": self._p_prev[2].copy(), "dt_accepted": self._dt_accepted,
                "dt_before": self._dt_before, "dt_before2": self._dt_before2,
                "third_difference": self._third,
                "n_commits": self._n_commits,
                "operator": self._operator_state(),
                "preconditioner": self._preconditioner_state(),
                # the factors the last commit kept start the next solves (direct.py)
                "direct_factors": self._dw[1].copy() if self.direct else None}

    def _preconditioner_state(self):
        """Copy of the separable solver's factored preconditioner (None if it has none):
        a resumed run then iterates as the uninterrupted one."""
        if not self.separable or self._ext[1] == 0.0:
            return None
        return [a.copy() for a in self._mg[_SEP_SLOTS][2:]]

    def _operator_state(self):
        """Copy of the frozen full-film operator (None if there is none): a resumed run
        then solves with the same operator as the uninterrupted one."""
        if self._frozen is None:
            return None
        op = {k: v.copy() for k, v in self._frozen.items()}
        op.update(age=self._freeze_age, iterations=self._freeze_iters)
        return op

    def set_state(self, state):
        """Restore a state returned by ``get_state`` (checkpoint / resume)."""
        self._settle_flows()
        self._p_acc[:] = state["pressure"]
        self._F_acc[:] = state["fraction"]
        self.set_temperature(state["temperature"])
        self._p_prev[0] = state.get("pressure_previous", state["pressure"])
        self._p_prev[1] = state.get("pressure_before", self._p_prev[0])
        self._p_prev[2] = state.get("pressure_before2", self._p_prev[1])
        self._dt_accepted = float(state.get("dt_accepted", float("inf")))
        self._dt_before = float(state.get("dt_before", float("inf")))
        self._dt_before2 = float(state.get("dt_before2", float("inf")))
        self._third = float(state.get("third_difference", 0.0))
        self._n_commits = int(state.get("n_commits", 0))
        self._ext_key = None
        factors = state.get("direct_factors")
        if self._dw.shape[0] > 1:
            self._dw[...] = 0.0
            if factors is not None and np.shape(factors) == self._dw.shape[1:]:
                self._dw[1] = factors
        op = state.get("operator")
        self.release_start()
        self._ext[1] = 0.0
        self._frozen = None
        pre = state.get("preconditioner")
        if pre is not None and self.separable:
            arrays = self._mg[_SEP_SLOTS][2:]
            if all(np.shape(a) == np.shape(b) for a, b in zip(pre, arrays)):
                for a, b in zip(pre, arrays):
                    b[...] = a
                self._ext[1] = 1.0
        if op is not None:
            self._restore_operator(op)
            self._frozen = self._copy_operator()
            self._freeze_age = int(op["age"])
            self._freeze_iters = int(op["iterations"])

    @property
    def pressure(self):
        """Absolute pressure field of the last solve (Pa), in place."""
        if self._held:
            self._save_hold()           # a caller may write into it
        self._hold_fresh = False
        return self._p

    @property
    def fraction(self):
        """Lubricant fraction field of the last solve (-), in place."""
        if self._held:
            self._save_hold()
        self._hold_fresh = False
        return self._F
