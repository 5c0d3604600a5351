"""Bearing hooks solved on two threads give the same run, bit for bit, as on one.

Each film owns its workspace and the kernels release the interpreter, so splitting the
films of a call over threads must not change a single number: a semi-floating-ring rotor
(four journal films on two bearings) is run both ways and compared exactly. On one
thread the rotor calls the elements' ``add_into`` (forces added in place), on two their
``force`` (dofs, f): the comparison covers that the two paths agree. Also: a
user hook that is not thread-safe still runs on the calling thread in registration order,
an exception in a worker reaches the caller, and a bad thread count is a ValueError.
The hand-over (elements._threads): two hooks run at the same time, a sleeping worker is
woken, the default follows the environment and the usable CPUs, a forked child starts its
own workers, light calls stay on the caller, and the wait loop (_spin) sees other
threads' writes.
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
    it["model"].hooks.min_work = 0.0     # every call on the workers, however light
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
    r = HookRunner(2, min_work=0.0)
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


@two_cores
def test_thread_safe_hooks_run_at_the_same_time_on_two_threads():
    # hook 0 waits until hook 1 has started: on one thread, or if the worker never took
    # a hook, it would time out
    r = HookRunner(2, min_work=0.0)
    started = threading.Event()
    idents = {}

    def first():
        idents[0] = threading.get_ident()
        return started.wait(timeout=10.0)

    def second():
        idents[1] = threading.get_ident()
        started.set()
        return True
    for _ in range(3):
        started.clear()
        assert r.run([first, second], [True, True]) == [True, True]
        assert idents[0] != idents[1]


@two_cores
def test_a_worker_that_fell_asleep_takes_the_next_call():
    # after SPIN_PAUSES passes without a job the worker sleeps on its condition variable;
    # the next call must wake it (not wait for it forever, not lose the job)
    from exudyn_hydro.elements import _threads as T
    r = HookRunner(2, min_work=0.0)
    gate = threading.Event()

    def first():
        return gate.wait(timeout=10.0)

    def second():
        gate.set()
        return 2
    assert r.run([first, second], [True, True]) == [True, 2]
    w = T._pool[0]
    for _ in range(200):            # ~0.5 ms of passes, then asleep
        if w._asleep:
            break
        __import__("time").sleep(0.01)
    assert w._asleep
    gate.clear()
    result = []
    caller = threading.Thread(target=lambda: result.append(r.run([first, second],
                                                                 [True, True])),
                              daemon=True)
    caller.start()
    caller.join(timeout=20.0)       # a lost wake-up would hang the call: fail instead
    assert result == [[True, 2]]


def test_default_threads_follow_the_environment_and_the_usable_cpus(monkeypatch):
    from exudyn_hydro.elements import _threads as T
    monkeypatch.delenv("EXUDYN_HYDRO_THREADS", raising=False)
    monkeypatch.setattr(T, "usable_cpus", lambda: 1)
    assert HookRunner().threads == 1
    monkeypatch.setattr(T, "usable_cpus", lambda: 64)
    assert HookRunner().threads == T.DEFAULT_THREADS
    monkeypatch.setenv("EXUDYN_HYDRO_THREADS", "1")
    assert HookRunner().threads == 1
    monkeypatch.setenv("EXUDYN_HYDRO_THREADS", "zero")
    with pytest.raises(ValueError, match="EXUDYN_HYDRO_THREADS must be an integer in"):
        HookRunner()


@two_cores
@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="needs fork")
def test_a_forked_child_starts_its_own_workers():
    import os
    r = HookRunner(2, min_work=0.0)
    assert r.run([lambda: 1, lambda: 2], [True, True]) == [1, 2]     # workers started
    pid = os.fork()
    if pid == 0:        # the child: the parent's workers do not exist here
        code = 1
        try:
            code = 0 if r.run([lambda: 3, lambda: 4], [True, True]) == [3, 4] else 1
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0


def test_spin_sees_another_threads_write_and_gives_up_after_its_passes():
    from exudyn_hydro._spin import spin
    flags = np.zeros(2, np.int64)
    assert not spin(flags, 0, 1, 1000)          # nothing written: gives up
    flags[1] = 7
    assert spin(flags, 1, 7, 1) and spin(flags, 1, 5, 1) and not spin(flags, 1, 8, 10)
    # a write from another thread while the loop runs (a load hoisted out of the loop
    # would never see it, and the call would return False after its passes)
    t = threading.Timer(0.05, lambda: flags.__setitem__(0, 3))
    t.start()
    assert spin(flags, 0, 3, 10 ** 9)           # ~25 s of passes at most
    t.join()


@two_cores
def test_light_calls_stay_on_the_calling_thread_and_heavy_ones_go_to_the_workers():
    import time
    r = HookRunner(2)
    me = threading.get_ident()

    def hook(seconds):
        def f():
            time.sleep(seconds)         # releases the interpreter, like a film kernel
            return threading.get_ident()
        return f
    light = [hook(0.0), hook(0.0)]
    for _ in range(5):
        assert r.run(light, [True, True]) == [me, me]
    heavy = [hook(2e-3), hook(2e-3)]    # 4 ms a call, above PARALLEL_MIN_WORK
    assert r.run(heavy, [True, True]) == [me, me]       # first call: measured
    seen = set()
    for _ in range(5):
        seen.update(r.run(heavy, [True, True]))
    assert len(seen) == 2 and r.threaded_calls == 5
