"""Laval (Jeffcott) rotor on two full-floating ring bearings: run-up with ring speeds.

Assumed data (SI): a 3 kg disk in the middle of a 0.24 m steel shaft of 16 mm diameter,
bearings at both ends. Each full-floating ring: inner film R = 8 mm, L = 8 mm, c = 15 um;
outer film R = 12 mm, L = 10 mm, c = 40 um with a circumferential groove at 2 bar; ring
0.02 kg, Id = 1e-6, Ip = 2e-6 kg m^2, free to spin (its speed from the two friction
torques). Half-Sommerfeld films on 24 x 6 cells by default; oil at 90 degC.

Static equilibrium first (``RunUp.solve_static``): the ring's spin angle has no static
stiffness (``mbs.SolveStatic`` on all coordinates is singular), so the driver holds the
spin angle and solves instead for the steady ring speed (torque balance of the two films,
started from ``concentric_speed_ratio``) together with the positions; the run then starts
from that steady state with the rings spinning at their equilibrium speed.

``compute(...)`` runs up from 200 to 2000 rad/s and returns the result path and the ring
speed ratio at the end; ``plot(...)`` writes the figures. The concentric torque balance
gives the ring speed ratio Omega_r / Omega = 1 / (1 + (mu_o / mu_i) (R_o / R_i)^3
(L_o / L_i) (c_i / c_o)) at equal viscosities (``concentric_speed_ratio``).
"""
from __future__ import annotations

import math
import time

import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, Unbalance, ShaftSection, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing
from exudyn_hydro.elements.bearings import CreateFullFloatingRingBearing
from exudyn_hydro.runup import RunUp, RunUpSettings

INNER = dict(radius=8e-3, length=8e-3, clearance=15e-6)
OUTER = dict(radius=12e-3, length=10e-3, clearance=40e-6)
TEMPERATURE = 363.15
SUPPLY = 2e5


def concentric_speed_ratio():
    """Ring / shaft speed of concentric films with equal viscosity (Petroff torques)."""
    ri, li, ci = INNER["radius"], INNER["length"], INNER["clearance"]
    ro, lo, co = OUTER["radius"], OUTER["length"], OUTER["clearance"]
    return 1.0 / (1.0 + (ro / ri) ** 3 * (lo / li) * (ci / co))


def build(speedProfile, cavitation="half-sommerfeld", grid=(24, 6)):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor.uniform(0.24, 4, ShaftSection(0.016), disks=[Disk(2, 3.0, 2e-3, 1.2e-3)],
                        unbalances=[Unbalance(2, 3e-6)])
    items = CreateRotor(mbs, rot, speedProfile, gravity=[0.0, -9.81, 0.0])
    CreateLinearBearing(mbs, items, 0, stiffness=0.0, axialStiffness=1e7, axialDamping=100.0)
    bearings = {}
    for name, st in (("b1", 0), ("b2", 4)):
        inner = eh.JournalFilm(eh.JournalGeometry(**INNER), eh.DEFAULT_OIL, n_circ=grid[0],
                               n_axial=grid[1], cavitation=cavitation, temperature=TEMPERATURE)
        outer = eh.JournalFilm(eh.JournalGeometry(**OUTER), eh.DEFAULT_OIL, n_circ=grid[0],
                               n_axial=grid[1], cavitation=cavitation, temperature=TEMPERATURE,
                               supply=[eh.CircumferentialGroove(z=0.0, width=3.5e-3,
                                                                pressure=SUPPLY)])
        bearings[name] = CreateFullFloatingRingBearing(
            mbs, items, st, inner, outer, 0.02, 1e-6, 2e-6, supplyPressure=SUPPLY,
            initialRingPosition=(0.0, -0.5 * OUTER["clearance"]), name=name)
    mbs.Assemble()
    return {"SC": SC, "mbs": mbs, "rotor": items, "bearings": bearings,
            "stations": {"disk": 2, "b1": 0, "b2": 4}}


def compute(result_path="results/laval_ffr", run_up_time=0.1, omega=(200.0, 2000.0),
            progress=False, end_time=None):
    """Run-up from omega[0] to omega[1] (rad/s) in ``run_up_time`` (s); ``end_time`` (s)
    stops earlier (short test runs). Returns a dict (result path, wall time, steps, ring
    speed ratios at the end and of the static equilibrium)."""
    sp = LinearRunUp(omega[0], omega[1], run_up_time)
    m = build(sp)
    h = 2 * math.pi / omega[1] / 50
    s = RunUpSettings(stepSize=h, outputPeriod=2 * h, resultPath=result_path,
                      progress=progress, staticEquilibrium=True, staticGuess=0.5,
                      endTime=end_time, metadata={"model": "laval_floating_ring"})
    ru = RunUp(m["mbs"], m["rotor"], s, stations=m["stations"], bearings=m["bearings"])
    t0 = time.perf_counter()
    ru.run()
    from exudyn_hydro.post.results import read_results
    res = read_results(result_path)
    ratio = {n: float(res[f"{n}.ring.omega"][-1] / res["omega"][-1]) for n in m["bearings"]}
    wall = time.perf_counter() - t0
    n_steps = int(round((end_time or run_up_time) / h))
    return {"result_path": str(result_path), "wall_time": wall, "steps": n_steps,
            "us_per_step": 1e6 * wall / n_steps,
            "film_evaluations_per_step": {n: b["bearing"].film_evaluations / n_steps
                                          for n, b in m["bearings"].items()},
            "static": dict(getattr(ru, "static_info", {})),
            "ring_speed_ratio_start": {n: float(res[f"{n}.ring.omega"][0] / res["omega"][0])
                                       for n in m["bearings"]},
            "ring_speed_ratio_end": ratio, "concentric_speed_ratio": concentric_speed_ratio()}


def plot(result, out_dir="results/laval_ffr_plots"):
    from exudyn_hydro.post.plots import plot_runup
    return plot_runup(result["result_path"], out_dir, station="disk", bearings=["b1", "b2"],
                      prefix="laval_ffr")


if __name__ == "__main__":
    r = compute(progress=True)
    print(r)
    print(plot(r))
