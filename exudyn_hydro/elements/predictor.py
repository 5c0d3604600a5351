"""Newton's starting point in Exudyn's implicit second-order steps: the last accelerations.

Exudyn's generalized-alpha step (Arnold and Bruls 2007, Algorithm 1) starts Newton from a
state predicted with zero physical accelerations a_n+1. A rotor in an orbit (unbalance,
whirl) accelerates by omega^2 e all the time, so the first residual of every step is
mostly M a_n: 8 N on scripts/bench_bearings.py's semi-floating-ring rotor, against an
absolute tolerance of 5e-5 N, and Newton's first iteration is spent getting back to it.
Predicting a_n+1 = a_n instead (and q, v moved along the integration formulas, which is
what a Newton increment does) leaves a first residual of 0.1-0.2 N there: the change of
the accelerations over one step. The step's solution is the same; Newton converges to
it from nearer. ``SolveRotor`` and the run-up driver install it for their dynamic solves.
"""
from contextlib import contextmanager

import numpy as np
import exudyn as exu

_C = exu.ConfigurationType


def predictor_factors(simulationSettings, solverType=exu.DynamicSolverType.GeneralizedAlpha):
    """(b, g) of the integrator: a change da of the step's acceleration guess moves the
    predicted coordinates by b h^2 da and velocities by g h da (h the step, s).

    Generalized-alpha (Arnold and Bruls): b = beta (1 - alpha_f) / (1 - alpha_m),
    g = gamma (1 - alpha_f) / (1 - alpha_m) from the spectral radius, as Exudyn computes
    them; Newmark (``useNewmark`` or ``TrapezoidalIndex2``): b = beta, g = gamma.
    """
    ga = simulationSettings.timeIntegration.generalizedAlpha
    if solverType == exu.DynamicSolverType.TrapezoidalIndex2 or ga.useNewmark:
        return float(ga.newmarkBeta), float(ga.newmarkGamma)
    rho = float(ga.spectralRadius)
    alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
    alpha_f = rho / (rho + 1.0)
    gamma = 0.5 + alpha_f - alpha_m
    beta = 0.25 * (gamma + 0.5) ** 2
    ratio = (1.0 - alpha_f) / (1.0 - alpha_m)
    return beta * ratio, gamma * ratio


def has_lie_group_nodes(mbs):
    """True if ``mbs`` has a node integrated on its Lie group (``...LG`` node types), whose
    rotation coordinates Exudyn does not update additively: the predictor leaves such
    systems alone."""
    return any(str(mbs.GetNode(n)["nodeType"]).endswith("LG")
               for n in range(mbs.systemData.NumberOfNodes()))


class AccelerationPredictor:
    """``PreNewtonResidualUserFunction`` that moves the integrator's prediction from
    a_n+1 = 0 to a_n+1 = a_n before the first residual of every step (see the module
    docstring); calls a previously set user function after it."""

    def __init__(self, factors, previous=None):
        self.b, self.g = factors
        self.previous = previous
        self._mbs = None
        self._sd = None

    def __call__(self, mbs, t, newtonIt, discontinuousIt):
        if newtonIt == 0:
            if mbs is not self._mbs:
                # the system data's wrapper, looked up once per system (mbs.systemData
                # costs ~7 us a call inside a solve)
                self._mbs, self._sd = mbs, mbs.systemData
            sd = self._sd
            h = t - sd.GetTime(_C.StartOfStep)
            if h > 0.0:
                # (positional configuration and lists: pybind11 converts them several
                # microseconds faster than a keyword argument and arrays)
                a = np.asarray(sd.GetODE2Coordinates_tt(_C.StartOfStep))
                q = np.asarray(sd.GetODE2Coordinates()) + (self.b * h * h) * a
                v = np.asarray(sd.GetODE2Coordinates_t()) + (self.g * h) * a
                sd.SetODE2Coordinates(q.tolist())
                sd.SetODE2Coordinates_t(v.tolist())
                sd.SetODE2Coordinates_tt(a.tolist())
        if self.previous:
            self.previous(mbs, t, newtonIt, discontinuousIt)


@contextmanager
def predicted_accelerations(mbs, simulationSettings,
                            solverType=exu.DynamicSolverType.GeneralizedAlpha, active=True):
    """Within the block, dynamic solves of ``mbs`` start Newton from the last accelerations
    (``AccelerationPredictor``); a user function set before is called after it and put
    back at the end. Not installed (the block runs unchanged) if ``active`` is False or the
    system has Lie-group nodes. Yields the predictor or None."""
    if not active or has_lie_group_nodes(mbs):
        yield None
        return
    previous = _user_function(mbs.GetPreNewtonResidualUserFunction())
    pred = AccelerationPredictor(predictor_factors(simulationSettings, solverType), previous)
    mbs.SetPreNewtonResidualUserFunction(pred)
    try:
        yield pred
    finally:
        mbs.SetPreNewtonResidualUserFunction(previous if previous is not None else 0)


def _user_function(value):
    """The Python function of Exudyn's Get...UserFunction answer (0, a function, or a dict
    ``{'function': f, 'type': 'Python'}``), or None."""
    if isinstance(value, dict):
        value = value.get("function")
    return value if callable(value) else None
