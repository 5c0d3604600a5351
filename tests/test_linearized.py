"""Linearised rotor with film bearings (RotorModel.linearized / eigenvalues).

Reference: a rigid rotor (one station, 20 kg) on one plain journal film carrying its
weight, tilt and axial motion held by stiff springs, at its static equilibrium
(operating_point at load W puts the journal there). Its whirl eigenvalue is that of
m s^2 I + C s + K with the film's eight coefficients from ``operating_point``
(films/analysis.py: perturbation of the steady film solve), a code path apart from the
element's finite-difference Jacobian that ``linearized`` assembles. Full Sommerfeld film
(smooth in the state): within 1 % (measured 0.14 % and 0.05 %). The half-Sommerfeld
load is rough on the scale of a cell (the cavitation boundary moves cell by cell), so
derivatives from the element's small steps and operating_point's larger ones differ by
up to 2.4 % on 32 x 8 (0.1-1.1 % on 64 x 16 and 128 x 32); for it the test asks only
that the whirl decays below Lund's threshold and grows above it.
"""
import math

import numpy as np
import pytest
import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, ConstantSpeed
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing, CreateJournalBearing

MASS = 20.0
G = 9.81
GEO = eh.JournalGeometry(radius=10e-3, length=10e-3, clearance=30e-6)


def _film(cavitation="none"):
    return eh.JournalFilm(GEO, eh.DEFAULT_OIL, n_circ=32, n_axial=8,
                          cavitation=cavitation, temperature=353.15)


def _reference(speed, cavitation="none"):
    op = eh.operating_point(_film(cavitation), speed, load=MASS * G)
    Minv = np.eye(2) / MASS
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ op.K, -Minv @ op.C]])
    lam = np.linalg.eigvals(A)
    return op, lam[np.argmax(lam.real)]


def _model(speed, op, cavitation="none"):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, MASS, 0.1, 0.1),))
    it = CreateRotor(mbs, rot, ConstantSpeed(speed), gravity=[0, -G, 0])
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e8, tiltStiffness=1e7)
    CreateJournalBearing(mbs, it, 0, _film(cavitation))
    mbs.Assemble()
    model = it["model"]
    q = np.zeros(model.n_dof)
    q[0], q[1] = op.ex, op.ey
    return SC, model, q


@pytest.mark.parametrize("speed", [600.0, 2000.0])
def test_whirl_eigenvalue_equals_the_film_coefficients(speed):
    op, ref = _reference(speed)
    SC, model, q = _model(speed, op)
    lam = model.eigenvalues(0.0, q, np.zeros_like(q))
    # the translational whirl: the eigenvalue nearest the reference
    got = lam[np.argmin(np.abs(lam - ref))]
    assert abs(got.imag - ref.imag) < 0.01 * abs(ref.imag), (got, ref)
    assert abs(got.real - ref.real) < 0.01 * abs(ref), (got, ref)
    # and it is the least stable mode of the whole model
    assert lam[0] == pytest.approx(got) or lam[0].real < got.real + 1e-6 * abs(got)


def test_threshold_sign_change():
    """Below the threshold the whirl decays, above it grows (Lund's rigid-rotor threshold
    of this bearing lies between the two speeds, tests/test_whirl_onset.py)."""
    for speed, unstable in ((600.0, False), (2000.0, True)):
        op, ref = _reference(speed, "half-sommerfeld")
        SC, model, q = _model(speed, op, "half-sommerfeld")
        lam = model.eigenvalues(0.0, q, np.zeros_like(q))
        # the translational whirl (below the threshold the undamped axial and tilt modes of
        # the linear bearing, real parts at round-off of either sign, are the least stable)
        got = lam[np.argmin(np.abs(lam - ref))]
        assert (got.real > 0) == unstable, (speed, got, lam[:2])
        assert (ref.real > 0) == unstable


def test_linearized_bad_input():
    op, _ = _reference(600.0)
    SC, model, q = _model(600.0, op)
    with pytest.raises(ValueError, match="dofs"):
        model.linearized(0.0, q[:3], q[:3])
