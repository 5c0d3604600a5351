"""Turbocharger rotor on two semi-floating ring bearings and a thrust bearing (skeleton).

Fed by the paper's rotor data: total mass 20 kg, centre of gravity near the turbine-side
bearing, semi-floating ring (SFR) bearings at both ends of the bearing span and a
double-acting thrust bearing next to the compressor-side bearing. The paper gives no
dimensions; everything below is an **assumption**, chosen to be plausible for a large
(truck / genset) turbocharger of that mass and to be cheap on coarse grids:

Rotor (steel, E = 210 GPa, rho = 7850 kg/m^3), stations along +z from the compressor:

======  =====  ===============================  ===========================================
station z (m)  what                             mass (kg), Ip, Id (kg m^2)
======  =====  ===============================  ===========================================
0       0.000  compressor wheel                 4.5, 0.012, 0.008
1       0.050  thrust runner (collar)           0.5, 4e-4, 2e-4
2       0.090  compressor-side SFR bearing "cs" --
3       0.170  mid-span                         --
4       0.250  turbine-side SFR bearing "ts"    --
5       0.310  turbine wheel                    12.0, 0.045, 0.028
======  =====  ===============================  ===========================================

shaft 40 mm diameter (2.9 kg over 0.31 m): total 19.9 kg, centre of gravity at z = 0.21 m,
0.04 m from the turbine-side bearing (the bearing span is 0.16 m). Unbalance 5 g mm on each
wheel, 180 deg apart (a couple: excites the conical mode).

SFR bearings (both alike): inner film R = 20 mm, L = 20 mm, c = 40 um (plain bore, two
feed holes from the ring's connecting channels); outer squeeze film R = 30 mm, L = 25 mm,
c = 60 um, circumferential supply groove at 3 bar gauge; bushing 0.3 kg, Id = 1e-4 kg m^2.
Oil SAE 5W-30-like at 100 degC. Thrust bearing: 6 tapered-land pads, r = 22-36 mm, 15 um
per side at centre (30 um total axial play), same oil and supply.

Bearing-model levels of the paper:

=====  ======================  ==============================
level  journal films            thrust
=====  ======================  ==============================
V1     half-Sommerfeld         none (linear axial spring)
V2     two-phase               none (linear axial spring)
V3     half-Sommerfeld         double-acting thrust bearing
V4     two-phase               double-acting thrust bearing
=====  ======================  ==============================

``build(level, speedProfile, coarse=True)`` makes the model (coarse grids for CI, fine ones
for the long run); ``compute(...)`` runs the run-up and returns its result path and
timings; ``plot(...)`` writes the figures (``post.plots.plot_runup``).
"""
from __future__ import annotations

import math
import time

import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, Unbalance, ShaftSection, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing
from exudyn_hydro.elements.bearings import (CreateSemiFloatingRingBearing,
                                            CreateThrustBearing)
from exudyn_hydro.runup import RunUp, RunUpSettings

LEVELS = {"V1": ("half-sommerfeld", False), "V2": ("two-phase", False),
          "V3": ("half-sommerfeld", True), "V4": ("two-phase", True)}
NODE_Z = (0.0, 0.05, 0.09, 0.17, 0.25, 0.31)
STATIONS = {"compressor": 0, "runner": 1, "cs": 2, "mid": 3, "ts": 4, "turbine": 5}
SHAFT_DIAMETER = 0.040
OIL_TEMPERATURE = 373.15           #: K (100 degC)
SUPPLY_PRESSURE = 3e5              #: Pa gauge
INNER = dict(radius=20e-3, length=20e-3, clearance=40e-6)
OUTER = dict(radius=30e-3, length=25e-3, clearance=60e-6)
RING_MASS, RING_INERTIA = 0.3, 1e-4
OMEGA_MAX = 3000.0                 #: rad/s (28 650 rpm), end speed of the run-up
GRIDS = {True: dict(inner=(24, 6), outer=(24, 6), thrust=(16, 6)),      # coarse (CI)
         False: dict(inner=(64, 16), outer=(64, 12), thrust=(32, 10))}  # full run


def rotor():
    """The 20 kg rotor (see the module docstring)."""
    sec = ShaftSection(SHAFT_DIAMETER)
    disks = (Disk(0, 4.5, 0.012, 0.008), Disk(1, 0.5, 4e-4, 2e-4), Disk(5, 12.0, 0.045, 0.028))
    unb = (Unbalance(0, 5e-6, 0.0), Unbalance(5, 5e-6, math.pi))
    return Rotor(NODE_Z, sec, disks, unb)


def _journal(geometry, grid, cavitation, supply):
    geo = eh.JournalGeometry(**geometry)
    return eh.JournalFilm(geo, eh.DEFAULT_OIL, n_circ=grid[0], n_axial=grid[1],
                          cavitation=cavitation, supply=supply, temperature=OIL_TEMPERATURE)


def ring_films(cavitation, coarse=True):
    """(inner, outer) films of one SFR bearing."""
    g = GRIDS[coarse]
    # two feed holes (connecting channels) at the top and bottom of the ring's bore
    # (angles on cell centres of the coarse grid, 5 mm holes: resolved by 24 x 6 cells)
    feeds = [eh.FeedHole(angle=a, diameter=5e-3, pressure=SUPPLY_PRESSURE)
             for a in (6.5 * math.pi / 12, 18.5 * math.pi / 12)]
    inner = _journal(INNER, g["inner"], cavitation, feeds)
    outer = _journal(OUTER, g["outer"], cavitation,
                     [eh.CircumferentialGroove(z=0.0, width=5e-3, pressure=SUPPLY_PRESSURE)])
    return inner, outer


def thrust_bearing(cavitation, coarse=True):
    """Double-acting thrust bearing (6 tapered-land pads per side).

    Radial unknowns on nodes with the open edges as nodes (``radial='nodes'``): on this
    bearing the full grid (32 x 10 per pad) then converges F_z, M_x, M_y to 0.7 / 0.8 /
    0.5 % of the Richardson values, where cell centres were 1.4 / 1.5 / 2.7 % off
    (``python scripts/bench_thrust.py --case turbocharger --study``)."""
    n_phi, n_r = GRIDS[coarse]["thrust"]
    seg = 2 * math.pi / 6
    geo = eh.ThrustPadGeometry(6, 22e-3, 36e-3, 0.15 * seg, 100e-6, 0.55 * seg, 25e-6,
                               0.30 * seg, feed_width=0.075 * seg, feed_radii=(22e-3, 26e-3))

    def side():
        return eh.ThrustFilm(geo, eh.DEFAULT_OIL, clearance=15e-6, n_phi=n_phi, n_r=n_r,
                             cavitation=cavitation, supply_pressure=SUPPLY_PRESSURE,
                             temperature=OIL_TEMPERATURE, periodic_segment=False,
                             radial="nodes")
    return eh.DoubleActingThrustBearing(side(), side(), total_clearance=30e-6)


def build(level="V1", speedProfile=None, coarse=True):
    """Create the model at bearing level ``level``; returns a dict (SC, mbs, rotor items,
    bearings name -> items, stations, level)."""
    if level not in LEVELS:
        raise ValueError(f"level must be one of {sorted(LEVELS)}, got {level!r}")
    cavitation, with_thrust = LEVELS[level]
    sp = speedProfile or LinearRunUp(0.1 * OMEGA_MAX, OMEGA_MAX, 1.0)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    items = CreateRotor(mbs, rotor(), sp, gravity=[0.0, -9.81, 0.0])
    bearings = {}
    for name in ("cs", "ts"):
        inner, outer = ring_films(cavitation, coarse)
        bearings[name] = CreateSemiFloatingRingBearing(
            mbs, items, STATIONS[name], inner, outer, RING_MASS, RING_INERTIA,
            supplyPressure=SUPPLY_PRESSURE, initialRingPosition=(0.0, -0.9 * OUTER["clearance"]),
            name=name)
    if with_thrust:
        bearings["thr"] = CreateThrustBearing(mbs, items, STATIONS["runner"],
                                              thrust_bearing(cavitation, coarse), name="thr")
    else:
        CreateLinearBearing(mbs, items, STATIONS["runner"], stiffness=0.0,
                            axialStiffness=5e7, axialDamping=2e3)
    mbs.Assemble()
    return {"SC": SC, "mbs": mbs, "rotor": items, "bearings": bearings,
            "stations": dict(STATIONS), "level": level, "cavitation": cavitation}


def compute(level="V1", coarse=True, result_path=None, run_up_time=None, step_size=None,
            checkpoint_period=None, resume=False, progress=True, end_time=None):
    """Run-up from 0.1 to 1.0 of OMEGA_MAX in ``run_up_time`` (s); ``end_time`` (s) stops
    earlier (short test runs). Returns a dict (result path, timings, film evaluations per
    step, the static equilibrium's Newton report)."""
    run_up_time = run_up_time or (0.15 if coarse else 2.0)
    # 50 steps per revolution at the end speed (notes: 1 % orbit error)
    step_size = step_size or 2 * math.pi / OMEGA_MAX / 50
    result_path = result_path or f"results/turbocharger_{level}" + ("_coarse" if coarse else "")
    sp = LinearRunUp(0.1 * OMEGA_MAX, OMEGA_MAX, run_up_time)
    m = build(level, sp, coarse)
    s = RunUpSettings(stepSize=step_size, outputPeriod=2 * step_size,
                      checkpointPeriod=checkpoint_period, resultPath=result_path,
                      progress=progress, staticGuess=0.5, endTime=end_time,
                      metadata={"model": "turbocharger", "bearing_model": level,
                                "cavitation": m["cavitation"],
                                "grids": GRIDS[coarse], "unbalance": "5 g mm per wheel, 180 deg"})
    ru = RunUp(m["mbs"], m["rotor"], s, stations={k: m["stations"][k] for k in
                                                  ("compressor", "cs", "ts", "turbine")},
               bearings=m["bearings"])
    t0 = time.perf_counter()
    ru.run(resume=resume)
    wall = time.perf_counter() - t0
    evals = {n: b["bearing"].film_evaluations for n, b in m["bearings"].items()}
    ftime = sum(b["bearing"].film_time for b in m["bearings"].values())
    n_steps = int(round((end_time or run_up_time) / step_size))
    return {"result_path": str(result_path), "level": level, "wall_time": wall,
            "steps": n_steps, "us_per_step": 1e6 * wall / n_steps,
            # per run step, without the static solve's evaluations
            "film_evaluations_per_step": {
                n: (v - getattr(ru, "static_info", {}).get("film_evaluations", {}).get(n, 0))
                / n_steps for n, v in evals.items()},
            "static": dict(getattr(ru, "static_info", {})),
            "film_time_share": ftime / wall if wall > 0 else math.nan,
            "film_evaluations": evals, "timings": ru.timings}


def plot(result, out_dir=None):
    """Run-up figures (spectrogram, waterfall, orbits, eccentricities) as PNG files."""
    from exudyn_hydro.post.plots import plot_runup
    out_dir = out_dir or result["result_path"] + "_plots"
    return plot_runup(result["result_path"], out_dir, station="compressor",
                      bearings=["cs", "ts"], prefix=f"turbocharger_{result['level']}")


if __name__ == "__main__":
    import sys
    r = compute(sys.argv[1] if len(sys.argv) > 1 else "V1")
    print(r)
    print(plot(r))
