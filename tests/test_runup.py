"""Run-up driver: result file content, checkpoint/resume, failure reporting, bad input.

Linear bearings keep these fast (the driver does not care what the forces are); the
failure test uses a real JournalFilm that cannot converge (max_iter=1) switched on mid-run.
"""
import math

import numpy as np
import pytest

import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import ShaftSection, Disk, Unbalance, Rotor, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing
from exudyn_hydro.runup import RunUp, RunUpSettings, RunUpError
from exudyn_hydro.post.results import read_results

PROFILE = LinearRunUp(100.0, 600.0, 0.2)


def build(profile=PROFILE, hook=None):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor.uniform(0.4, 4, ShaftSection(0.02), disks=[Disk(2, 5.0, 0.01, 0.005)],
                        unbalances=[Unbalance(2, 1e-4)])
    items = CreateRotor(mbs, rot, profile, gravity=[0.0, -9.81, 0.0])
    for st in (0, 4):
        CreateLinearBearing(mbs, items, st, 1e6, 200.0, axialStiffness=1e6)
    if hook is not None:
        items["model"].add_force(hook.force, hook.jacobian)
    mbs.Assemble()
    return SC, mbs, items


def settings(path, **kw):
    base = dict(stepSize=1e-4, outputPeriod=5e-4, checkpointPeriod=0.05, resultPath=path,
                progress=False)
    base.update(kw)
    return RunUpSettings(**base)


def run(path, stations={"disk": 2, "b0": 0}, **kw):
    SC, mbs, items = build()
    ru = RunUp(mbs, items, settings(path, **kw), stations=stations)
    ru.run(resume=kw.pop("_resume", False))
    return read_results(path)


def test_result_file_content(tmp_path):
    res = run(tmp_path / "a", stationDofs=("ux", "uy", "phix", "phiy", "uz"))
    assert res.complete
    assert res.names[:2] == ("t", "omega")
    for st in ("disk", "b0"):
        for k in ("ux", "uy", "phix", "phiy", "uz"):
            assert f"{st}.{k}" in res
    assert res.units["t"] == "s" and res.units["omega"] == "rad/s"
    assert res.units["disk.ux"] == "m" and res.units["disk.phix"] == "rad"
    # rows every output period from 0 to the end, omega follows the profile
    assert res.n_rows == 401
    np.testing.assert_allclose(np.diff(res.time), 5e-4, rtol=1e-9)
    assert res.time[0] == 0.0 and res.time[-1] == pytest.approx(0.2, rel=1e-12)
    np.testing.assert_allclose(res["omega"], [PROFILE.omega(t) for t in res.time], rtol=1e-12)
    m = res.metadata
    assert m["stations"] == ["disk", "b0"] and m["omega_max"] == pytest.approx(600.0)
    assert m["sample_rate"] == pytest.approx(2000.0) and m["run_up_time"] == pytest.approx(0.2)
    # static equilibrium first: the run starts at rest in the sag under gravity
    # (gravity only: the unbalance is a rotating load, left out of the static solve; the
    # tiny ux comes from the dOmega/dt G q coupling at t = 0)
    assert res["disk.uy"][0] < 0 and abs(res["disk.ux"][0]) < 1e-4 * abs(res["disk.uy"][0])
    assert res.info["force_calls"] > 0


def test_checkpoint_resume_ends_where_uninterrupted_run_ends(tmp_path):
    ref = run(tmp_path / "ref")
    # interrupted after the checkpoint at 0.1 s, then resumed by a new model in a new mbs
    SC, mbs, items = build()
    RunUp(mbs, items, settings(tmp_path / "cut"), stations={"disk": 2, "b0": 0}).run(
        stopAfter=0.1)
    part = read_results(tmp_path / "cut")
    assert part.status == "running" and part.time[-1] == pytest.approx(0.1)
    # a killed run also leaves rows after the checkpoint: they are dropped on resume
    SC, mbs, items = build()
    RunUp(mbs, items, settings(tmp_path / "cut"), stations={"disk": 2, "b0": 0}).run(
        resume=True)
    res = read_results(tmp_path / "cut")
    assert res.complete and res.n_rows == ref.n_rows
    np.testing.assert_array_equal(res.time, ref.time)
    scale = np.max(np.abs(ref["disk.ux"]))
    assert np.max(np.abs(res.data - ref.data)) <= 1e-12 * scale
    # checkpoints themselves change nothing beyond Newton noise (one segment, no restart)
    one = run(tmp_path / "one", checkpointPeriod=None)
    assert np.max(np.abs(one["disk.ux"] - ref["disk.ux"])) < 1e-6 * scale


class FailingFilmHook:
    """A journal film that joins the rotor at t >= t_on and cannot converge (max_iter=1)."""

    def __init__(self, t_on):
        geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=30e-6)
        self.films = {"bad": eh.JournalFilm(geo, n_circ=16, n_axial=4, max_iter=1,
                                            tol=1e-14, cavitation="half-sommerfeld")}
        # by the line-multigrid solver: conjugate gradients solve this aligned film exactly
        # in its one iteration
        self.films["bad"].separable = False
        self.t_on = t_on
        self.kin = self.films["bad"].kinematics(ex=1e-6, omega_journal=100.0)

    def force(self, t, q, q_t):
        if t >= self.t_on:
            self.films["bad"].solve_kin(self.kin)
        return np.array([0, 1]), np.zeros(2)

    def jacobian(self, t, q, q_t):
        return np.array([0, 1]), np.zeros((2, 2)), np.zeros((2, 2))

    def outputs(self):
        return {"Fx": float(self.films["bad"].out[0])}


def test_failure_reports_time_film_reason_and_keeps_results(tmp_path):
    hook = FailingFilmHook(0.0731)
    SC, mbs, items = build(hook=hook)
    ru = RunUp(mbs, items, settings(tmp_path / "f", staticEquilibrium=False),
               stations={"disk": 2}, bearings={"hook": hook})
    with pytest.raises(RunUpError) as ei:
        ru.run()
    e = ei.value
    assert e.film == "hook.bad"
    assert "did not converge" in e.reason
    assert e.step_time == pytest.approx(0.0731, abs=2e-4)
    assert "hook.bad" in str(e) and "t = 0.07" in str(e)
    res = read_results(tmp_path / "f")
    assert res.status == "failed"
    assert res.info["film"] == "hook.bad" and "did not converge" in res.info["reason"]
    assert res.time[-1] == pytest.approx(0.073, abs=1e-3) and res.n_rows > 100


class NanProfile:
    is_constant = False

    def omega(self, t):
        return 100.0 if t < 0.1 else math.nan

    def acceleration(self, t):
        return 0.0

    def angle(self, t):
        return 100.0 * t


@pytest.mark.parametrize("bad, match", [
    (dict(solverType=exu.DynamicSolverType.RK44), "implicit"),
    (dict(solverType=exu.DynamicSolverType.ExplicitEuler), "implicit"),
    (dict(numberOfThreads=2), "numberOfThreads"),
    (dict(stepSize=-1e-4), "stepSize"),
    (dict(outputPeriod=1e-5), "outputPeriod"),
    (dict(endTime=math.inf), "endTime"),
    (dict(staticGuess=1.5), "staticGuess"),
    (dict(maxModifiedNewtonIterations=0), "maxModifiedNewtonIterations"),
    (dict(maxModifiedNewtonIterations=2.5), "maxModifiedNewtonIterations"),
])
def test_bad_settings_rejected_before_the_run(tmp_path, bad, match):
    SC, mbs, items = build()
    ru = RunUp(mbs, items, settings(tmp_path / "x", **bad), stations={"disk": 2})
    with pytest.raises(ValueError, match=match):
        ru.run()
    assert not (tmp_path / "x.json").exists()     # nothing ran, nothing written


def test_bad_speed_profile_and_station(tmp_path):
    SC, mbs, items = build(profile=NanProfile())
    with pytest.raises(ValueError, match="not finite"):
        RunUp(mbs, items, settings(tmp_path / "x", endTime=0.2), stations={"disk": 2}).run()
    SC, mbs, items = build()
    with pytest.raises(ValueError, match="station"):
        RunUp(mbs, items, settings(tmp_path / "x"), stations={"nope": 7})
    with pytest.raises(ValueError, match="outputs"):
        RunUp(mbs, items, settings(tmp_path / "x"), bearings={"b": object()})
    with pytest.raises(ValueError, match="CreateRotor"):
        RunUp(mbs, {"model": None}, settings(tmp_path / "x"))


def test_resume_with_two_phase_films(tmp_path):
    """A run-up on two-phase journal films resumes from its checkpoint and ends where the
    uninterrupted run ends: the film states (two-phase: no frozen operator, a None in the
    state) go through the npz checkpoint and back."""
    from exudyn_hydro.elements import CreateJournalBearing
    profile = LinearRunUp(200.0, 400.0, 0.02)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=30e-6)

    def make():
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        rot = Rotor.uniform(0.4, 2, ShaftSection(0.02), disks=[Disk(1, 2.0, 0.01, 0.005)],
                            unbalances=[Unbalance(1, 1e-5)])
        items = CreateRotor(mbs, rot, profile, gravity=[0.0, -9.81, 0.0])
        CreateLinearBearing(mbs, items, 1, 0.0, axialStiffness=1e6)
        for st in (0, 2):
            film = eh.JournalFilm(geo, eh.DEFAULT_OIL, n_circ=16, n_axial=4,
                                  cavitation="two-phase")
            CreateJournalBearing(mbs, items, st, film, name=f"b{st}")
        mbs.Assemble()
        return SC, mbs, items

    def go(path, _calls=None, _accepted=None, **kw):
        SC, mbs, items = make()
        model = items["model"]
        if _calls is not None:
            rhs = model.rhs

            def recorded(t, q, q_t):
                _calls.append((t, np.array(q)))
                return rhs(t, q, q_t)
            model.rhs = recorded

            def post(mbs_, t):
                _accepted[t] = np.array(model.coordinates()[0])
                return True
            from exudyn_hydro.elements import AddStepFunction
            AddStepFunction(mbs, postStep=post)
        s = RunUpSettings(stepSize=1e-4, outputPeriod=5e-4, checkpointPeriod=0.01,
                          resultPath=path, progress=False)
        RunUp(mbs, items, s, stations={"disk": 1}).run(**kw)
        return read_results(path)
    ref = go(tmp_path / "ref")
    go(tmp_path / "cut", stopAfter=0.01)
    calls, accepted = [], {}
    res = go(tmp_path / "cut", resume=True, _calls=calls, _accepted=accepted)
    assert res.complete and res.n_rows == ref.n_rows
    scale = np.max(np.abs(ref["disk.uy"]))
    assert scale > 0.0
    assert np.max(np.abs(res.data - ref.data)) <= 1e-12 * np.max(np.abs(ref.data))
    # Exudyn evaluates the forces once at the initial coordinates before it continues
    # from a restart file: those are the restart state, not the model's build state
    # (the shaft centred here, 0.3 c from the running position)
    for tc in (0.01, 0.02):
        q_acc = accepted[min(accepted, key=lambda t: abs(t - tc))]
        at = [q for t, q in calls if abs(t - tc) < 1e-9]
        assert at, tc
        assert max(np.abs(q - q_acc).max() for q in at) < 0.05 * np.abs(q_acc).max()


def test_max_modified_newton_iterations_reaches_the_solver(tmp_path, monkeypatch):
    """RunUpSettings.maxModifiedNewtonIterations is what every segment's Exudyn settings
    carry (the default: RotorSimulationSettings')."""
    import exudyn_hydro.runup as RU
    seen = []
    orig = RU.RotorSimulationSettings

    def spy(*a, **k):
        s = orig(*a, **k)
        seen.append(s.timeIntegration.newton.maxModifiedNewtonIterations)
        return s
    monkeypatch.setattr(RU, "RotorSimulationSettings", spy)
    for value, want in ((None, RU.MAX_MODIFIED_NEWTON_ITERATIONS), (8, 8)):
        seen.clear()
        SC, mbs, items = build()
        kw = {} if value is None else {"maxModifiedNewtonIterations": value}
        RunUp(mbs, items, settings(tmp_path / f"m{value}", **kw), stations={"disk": 2}).run()
        assert seen and all(v == want for v in seen), seen
