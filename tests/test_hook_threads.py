"""Bearing hooks solved on two threads give the same run, bit for bit, as on one.

Each film owns its workspace and the kernels release the interpreter, so splitting the
films of a call over threads must not change a single number: a semi-floating-ring rotor
(four journal films on two bearings) is run both ways and compared exactly. On one
thread the rotor calls the elements' ``add_into`` (forces added in place), on two their
``force`` (dofs, f): the comparison covers that the two paths agree. Also: a
user hook that is not thread-safe still runs on the calling thread in registration order,
an exception in a worker reaches the caller, and a bad thread count is a ValueError.
"""
import math
import threading

import numpy as np
import pytest
import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, ShaftSection, ConstantSpeed
from exudyn_hydro.elements import (CreateRotor, CreateLinearBearing,
                                   CreateSemiFloatingRingBearing, RotorSimulationSettings,
                                   SolveRotor)
from exudyn_hydro.elements._threads import HookRunner

two_cores = pytest.mark.skipif((__import__("os").cpu_count() or 1) < 2,
                               reason="needs 2 cores")


def _sfr_run(threads, steps=40):
    lub = eh.Lubricant.isoviscous(0.008, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
    gi = eh.JournalGeometry(radius=5e-3, length=6e-3, clearance=15e-6)
    go = eh.JournalGeometry(radius=8e-3, length=8e-3, clearance=40e-6)
    rot = Rotor(node_z=(0.0, 0.04, 0.08), sections=ShaftSection(outer_diameter=0.01),
                disks=(Disk(1, 0.3, 1e-4, 6e-5),))
    x0 = np.zeros(rot.n_dof)
    for n in range(3):
        x0[5 * n + 1] = -go.clearance - 0.5 * gi.clearance
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rot, ConstantSpeed(2000.0), gravity=[0, -9.81, 0],
                     initialCoordinates=x0)
    CreateLinearBearing(mbs, it, 1, stiffness=0.0, axialStiffness=1e6)
    calls = []
    it["model"].add_force(lambda t, q, v: (calls.append(threading.get_ident())
                                           or (np.array([1]), np.array([0.0]))))
    for st in (0, 2):
        films = [eh.JournalFilm(g, lub, n_circ=24, n_axial=6, cavitation=cav)
                 for g, cav in ((gi, "two-phase"), (go, "half-sommerfeld"))]
        CreateSemiFloatingRingBearing(mbs, it, st, *films, ringMass=0.01, ringInertia=2e-7,
                                      initialRingPosition=(0.0, -go.clearance),
                                      name=f"sfr{st}")
    it["model"].hooks.threads = threads
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(steps * 2e-5, 2e-5))
    q, v = it["model"].coordinates()
    return np.concatenate([q, v]), set(calls)


@two_cores
def test_two_threads_give_the_same_run_bit_for_bit():
    x1, callers1 = _sfr_run(1)
    x2, callers2 = _sfr_run(2)
    assert np.array_equal(x1, x2), np.max(np.abs(x1 - x2))
    # the user hook (not thread-safe) ran on Exudyn's thread only
    assert callers2 == {threading.get_ident()} and callers1 == callers2
    assert np.abs(x1[1]) > 0.0      # the rotor moved


@two_cores
def test_worker_exception_reaches_the_caller_and_order_is_kept():
    r = HookRunner(2)
    seen = []

    def ok(k):
        return lambda: (seen.append(k), k)[1]

    def bad():
        raise FloatingPointError("film failed")
    out = r.run([ok(0), ok(1), ok(2)], [True, False, True])
    assert out == [0, 1, 2]
    for _ in range(3):      # whichever thread gets it, the caller sees the error
        with pytest.raises(FloatingPointError, match="film failed"):
            r.run([ok(0), bad, ok(2)], [True, True, True])


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "two", 10 ** 6])
def test_bad_thread_count_is_a_value_error(bad):
    with pytest.raises(ValueError, match="threads must be an integer in"):
        HookRunner(bad)


def test_add_into_must_be_callable():
    import exudyn as exu
    from exudyn_hydro.elements import CreateRotor
    from exudyn_hydro.rotor import ConstantSpeed, Rotor, ShaftSection
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, Rotor.uniform(0.3, 3, ShaftSection(0.02)), ConstantSpeed(100.0))
    with pytest.raises(ValueError, match="addInto must be None or callable"):
        it["model"].add_force(lambda t, q, v: (np.array([0]), np.array([0.0])), addInto=3)
