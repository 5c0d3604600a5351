"""History handling shared by every film solver: status checks, commit, reset, state."""
from __future__ import annotations

import numpy as np

from .. import constants as C
from .._checks import check_open_unit
from ..kernels import multigrid as MG


class FilmConvergenceError(RuntimeError):
    """A film solve that did not reach its tolerance; carries the residual."""

    def __init__(self, message, update, residual, iterations):
        super().__init__(message)
        self.update = update
        self.residual = residual
        self.iterations = iterations


class FilmHistory:
    """Mixin for film solvers: trial field (p, F) vs accepted field (p_acc, F_acc).

    A subclass sets the arrays ``_p, _F, _p_acc, _F_acc, _fixed, _pfix, _T, _prm``, the raw
    output vector ``out``, ``p_ambient, model, lubricant, cavitation, on_fail``, implements
    ``set_temperature`` and ``_grid_label``, and names its kinematics in ``KIN_NAMES`` and
    its output indices in ``_OUT_STATUS, _OUT_ITER, _OUT_UPDATE, _OUT_RESIDUAL``.
    """

    KIN_NAMES = ()
    _OUT_STATUS = _OUT_ITER = _OUT_UPDATE = _OUT_RESIDUAL = 0
    _KIND = "film"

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
                    np.zeros(shape), np.zeros(shape), np.zeros(shape), np.zeros(1))
        self._p_prev = self._mg[-2]
        self._ext = self._mg[-1]
        self._dt_trial = float("inf")
        self._dt_accepted = float("inf")
        self._n_commits = 0
        #: Extrapolate the warm start linearly in time from the last two accepted fields
        #: (smooth models, transient steps of similar size). Set False to start every
        #: step from the last accepted field itself.
        self.extrapolate = True
        self._solved = False

    def _check_status(self, kin):
        """Turn the kernel's status into a ValueError / FilmConvergenceError."""
        self._solved = True
        o = self.out
        status = o[self._OUT_STATUS]
        if status < 0:
            bad = [n for n, v in zip(self.KIN_NAMES, kin) if not np.isfinite(v)]
            raise ValueError(f"kinematics {bad} must be finite")
        if status == 0 and self.on_fail == "raise":
            raise FilmConvergenceError(
                f"{self._KIND} ({self.cavitation}, {self._grid_label()}) did not converge in "
                f"{int(o[self._OUT_ITER])} iterations: relative update "
                f"{o[self._OUT_UPDATE]:.3e} > tol {self._prm[11]:.1e}, residual "
                f"{o[self._OUT_RESIDUAL]:.3e}",
                o[self._OUT_UPDATE], o[self._OUT_RESIDUAL], int(o[self._OUT_ITER]))

    def _prepare_step(self, dt):
        """Set 1/dt and the warm-start extrapolation factor of the next solve."""
        self._prm[13] = 0.0 if dt == float("inf") else 1.0 / dt
        self._dt_trial = dt
        e = 0.0
        if (self.extrapolate and self._n_commits >= 2 and dt != float("inf")
                and self._dt_accepted != float("inf")):
            e = dt / self._dt_accepted
            if e > 2.0:   # a much larger step than the last one: extrapolation is a guess
                e = 0.0
        self._ext[0] = e

    @property
    def tolerance(self):
        """Relative tolerance of the solve on the pressure update (-)."""
        return float(self._prm[11])

    @tolerance.setter
    def tolerance(self, tol):
        check_open_unit("tolerance", tol)
        self._prm[11] = float(tol)

    def commit(self):
        """Accept the last solve as the new history state (call at accepted time steps)."""
        if not getattr(self, "_solved", False):
            raise RuntimeError("commit() before any solve")
        self._p_prev[:] = self._p_acc
        self._p_acc[:] = self._p
        self._F_acc[:] = self._F
        self._dt_accepted = self._dt_trial
        self._n_commits += 1

    def reset(self):
        """Forget the history: ambient pressure (supply pressure in feeds), full film."""
        self._p_acc[:] = self.p_ambient
        fed = self._fixed >= 0
        self._p_acc[fed] = self._pfix[fed]
        self._F_acc[:] = 1.0
        if self.model == C.Cavitation.TWO_PHASE:
            self._F_acc[:] = self.lubricant.fraction(self._p_acc, self._T)
        self._n_commits = 0

    def get_state(self):
        """Copy of the committed film state (pressure, fraction, temperature, history)."""
        return {"pressure": self._p_acc.copy(), "fraction": self._F_acc.copy(),
                "temperature": self._T.copy(), "pressure_previous": self._p_prev.copy(),
                "dt_accepted": self._dt_accepted, "n_commits": self._n_commits}

    def set_state(self, state):
        """Restore a state returned by ``get_state`` (checkpoint / resume)."""
        self._p_acc[:] = state["pressure"]
        self._F_acc[:] = state["fraction"]
        self.set_temperature(state["temperature"])
        self._p_prev[:] = state.get("pressure_previous", state["pressure"])
        self._dt_accepted = float(state.get("dt_accepted", float("inf")))
        self._n_commits = int(state.get("n_commits", 0))

    @property
    def pressure(self):
        """Absolute pressure field of the last solve (Pa)."""
        return self._p

    @property
    def fraction(self):
        """Lubricant fraction field of the last solve (-)."""
        return self._F
