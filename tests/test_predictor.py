"""Newton's starting point (elements.predictor): the integrator's own formulas, the same
step solutions, fewer force calls on a rotor in an orbit."""
import numpy as np
import pytest
import exudyn as exu
from exudyn.itemInterface import (NodeGenericODE2, ObjectGenericODE2, MarkerNodeCoordinate,
                                  LoadCoordinate, NodeRigidBodyRotVecLG)

import exudyn_hydro as eh
from exudyn_hydro.elements import RotorSimulationSettings, SolveRotor
from exudyn_hydro.elements.predictor import (predicted_accelerations, predictor_factors,
                                             has_lie_group_nodes)

import jeffcott as J

M, F = 2.0, 3.0         # kg, N


def _pushed_mass():
    """A free mass (one coordinate) under a constant force: a = F / M at all times."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    n = mbs.AddNode(NodeGenericODE2(numberOfODE2Coordinates=1, referenceCoordinates=[0.0],
                                    initialCoordinates=[0.0], initialCoordinates_t=[0.5]))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[n], massMatrix=np.array([[M]]),
                                    stiffnessMatrix=np.zeros((1, 1)),
                                    dampingMatrix=np.zeros((1, 1))))
    mk = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0))
    mbs.AddLoad(LoadCoordinate(markerNumber=mk, load=F))
    mbs.Assemble()
    return SC, mbs


@pytest.mark.parametrize("solver, rho", [(exu.DynamicSolverType.GeneralizedAlpha, 0.6),
                                         (exu.DynamicSolverType.GeneralizedAlpha, 0.9),
                                         (exu.DynamicSolverType.TrapezoidalIndex2, 1.0)])
def test_prediction_is_exact_for_constant_acceleration(solver, rho):
    """With a = F/M constant, the prediction a_n+1 = a_n must put Newton's start on the
    exact step q_n + h v_n + h^2 a / 2, v_n + h a (independent of the integrator's
    parameters): a check of the factors (b, g) against Exudyn's own update formulas."""
    SC, mbs = _pushed_mass()
    h = 1e-2
    seen = []

    def after(mbs_, t, it, dit):
        if it == 0:
            sd = mbs_.systemData
            C = exu.ConfigurationType
            seen.append((sd.GetODE2Coordinates()[0], sd.GetODE2Coordinates_t()[0],
                         sd.GetODE2Coordinates_tt()[0],
                         sd.GetODE2Coordinates(configuration=C.StartOfStep)[0],
                         sd.GetODE2Coordinates_t(configuration=C.StartOfStep)[0]))
    mbs.SetPreNewtonResidualUserFunction(after)
    s = RotorSimulationSettings(10 * h, h, spectralRadius=rho, newtonTolerance=1e-12,
                                absoluteTolerance=1e-12)
    assert SolveRotor(mbs, s, solverType=solver)
    a = F / M
    assert len(seen) == 10
    for q, v, acc, q0, v0 in seen:
        assert acc == pytest.approx(a, rel=1e-12)
        assert q == pytest.approx(q0 + h * v0 + 0.5 * h * h * a, rel=1e-12, abs=1e-15)
        assert v == pytest.approx(v0 + h * a, rel=1e-12)
    # the user's function is put back after the solve
    back = mbs.GetPreNewtonResidualUserFunction()
    assert (back.get("function") if isinstance(back, dict) else back) is after


def test_factors_of_the_integrators():
    """(b, g) in closed form: Newmark beta, gamma; generalized-alpha at rho = 1 is the
    trapezoidal rule (b = 1/4, g = 1/2), at rho = 0 alpha_m = -1, alpha_f = 0."""
    s = RotorSimulationSettings(1.0, 1e-3, spectralRadius=1.0)
    assert predictor_factors(s) == pytest.approx((0.25, 0.5))
    s.timeIntegration.generalizedAlpha.spectralRadius = 0.0
    # gamma = 3/2, beta = 1, ratio (1 - 0) / (1 + 1) = 1/2
    assert predictor_factors(s) == pytest.approx((0.5, 0.75))
    s.timeIntegration.generalizedAlpha.newmarkBeta = 0.3
    s.timeIntegration.generalizedAlpha.newmarkGamma = 0.6
    assert predictor_factors(s, exu.DynamicSolverType.TrapezoidalIndex2) == \
        pytest.approx((0.3, 0.6))


def test_lie_group_systems_are_left_alone():
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    mbs.AddNode(NodeRigidBodyRotVecLG())
    assert has_lie_group_nodes(mbs)
    with predicted_accelerations(mbs, RotorSimulationSettings(1.0, 1e-3)) as p:
        assert p is None
        assert mbs.GetPreNewtonResidualUserFunction() == 0


def _jeffcott():
    """The unbalanced Jeffcott rotor of tests/jeffcott.py released on its static
    equilibrium (each film carrying half the weight)."""
    op = eh.operating_point(J.film(), J.OMEGA, load=J.rotor().mass * 9.81 / 2,
                            coefficients=False)
    return J.build(J.station_offsets(op.ex, op.ey), unbalance=3e-5)


def _orbit(predict, steps=300, h=5e-5):
    SC, mbs, it, bs = _jeffcott()
    model = it["model"]
    q = []
    from exudyn_hydro.elements import AddStepFunction
    AddStepFunction(mbs, postStep=lambda m, t: q.append(model.coordinates()[0][5:7].copy())
                    or True)
    s = RotorSimulationSettings(steps * h, h, spectralRadius=0.6, absoluteTolerance=3e-4)
    assert SolveRotor(mbs, s, accelerationPredictor=predict)
    evals = sum(b.film_evaluations for b in bs)
    return np.array(q), model.force_calls / steps, evals / steps


def test_same_orbit_with_fewer_force_calls():
    """The unbalanced Jeffcott rotor on two-phase films, released on the static
    equilibrium: with the prediction the disk's orbit is the same to Newton's accuracy
    (1e-4 of the orbit size; the 300 steps move the disk by ~1 um), and Newton needs fewer
    force calls and film evaluations per step."""
    q0, calls0, ev0 = _orbit(False)
    q1, calls1, ev1 = _orbit(True)
    size = np.abs(q0 - q0[0]).max()
    assert size > 1e-7
    assert np.abs(q1 - q0).max() < 1e-4 * size
    assert calls1 < calls0 - 0.3, (calls0, calls1)
    assert ev1 < ev0, (ev0, ev1)
