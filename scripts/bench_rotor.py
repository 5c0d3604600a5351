"""Benchmark: microseconds per generalized-alpha step of the Exudyn rotor element.

A 10-node Timoshenko rotor (50 dofs) with two disks on two linear bearings, h = 5 us; the
median of 5 runs of 2000 steps each, for: constant speed without unbalance, constant speed
with unbalance, a run-up with unbalance, and a run-up with one registered Python force (a
linear spring written as a hook, the stand-in for a bearing film). Prints the figures with
the versions and the CPU; ``--json FILE`` also writes them.

    python scripts/bench_rotor.py [--json results/bench_rotor.json]
"""
import argparse
import json
import platform
import sys
import time

import numpy as np
import numba
import exudyn as exu

import exudyn_hydro
from exudyn_hydro.rotor import ShaftSection, Disk, Unbalance, Rotor, ConstantSpeed, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing, RotorSimulationSettings, \
    SolveRotor

H = 5e-6
STEPS = 2000
REPEAT = 5


def build(case):
    unb = [] if case == "constant" else [Unbalance(3, 1e-5, 0.0), Unbalance(7, 1e-5, 1.0)]
    rot = Rotor.uniform(0.3, 9, ShaftSection(0.015), unbalances=unb,
                        disks=[Disk(3, 0.5, 2e-4, 1.2e-4), Disk(7, 0.3, 1e-4, 6e-5)])
    prof = ConstantSpeed(1.5e4) if case in ("constant", "unbalance") \
        else LinearRunUp(1e3, 2e4, 1.0)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    items = CreateRotor(mbs, rot, prof, gravity=(0.0, -9.81, 0.0))
    CreateLinearBearing(mbs, items, 1, 2e6, damping=200.0, axialStiffness=1e6)
    if case == "hook":
        kb, cb = 2e6, 200.0
        dofs = items["model"].station_dofs(8)[:2]
        J = (dofs, -kb * np.eye(2), -cb * np.eye(2))
        items["model"].add_force(lambda t, q, v: (dofs, -kb * q[dofs] - cb * v[dofs]),
                                 lambda t, q, v: J)
    else:
        CreateLinearBearing(mbs, items, 8, 2e6, damping=200.0)
    mbs.Assemble()
    return SC, mbs, items


def run(case):
    times, calls = [], []
    for _ in range(REPEAT):
        SC, mbs, items = build(case)
        s = RotorSimulationSettings(STEPS * H, H)
        s.solution.sensors.writePeriod = 1.0
        t0 = time.perf_counter()
        ok = SolveRotor(mbs, s)
        times.append((time.perf_counter() - t0) / STEPS * 1e6)
        calls.append(items["model"].force_calls / STEPS)
        assert ok
    return float(np.median(times)), float(np.median(calls))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    info = {"exudyn_hydro": exudyn_hydro.__version__, "exudyn": exu.config.Version(),
            "numba": numba.__version__, "numpy": np.__version__,
            "python": sys.version.split()[0], "cpu": platform.processor() or platform.machine()}
    print(", ".join(f"{k} {v}" for k, v in info.items()))
    print(f"10 nodes / 50 dofs, h = {H * 1e6:.0f} us, median of {REPEAT} x {STEPS} steps")
    print(f"{'case':<12} {'us/step':>8} {'force calls/step':>17}")
    out = {"info": info, "cases": {}}
    for case in ("constant", "unbalance", "runup", "hook"):
        us, c = run(case)
        out["cases"][case] = {"us_per_step": us, "force_calls_per_step": c}
        print(f"{case:<12} {us:8.1f} {c:17.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
