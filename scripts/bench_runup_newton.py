"""Benchmark: Newton work per time step of the turbocharger run-up, before and in whirl.

Runs the coarse turbocharger model of ``models/turbocharger.py`` at one bearing level from
the start of its 2 s run-up to ``--end`` (s), with the run-up driver's settings, and prints
for two windows (before the whirl, 0.05-0.3 s, and in it, 0.5-0.8 s by default) the
rotor object's force calls and Jacobian calls per step and the film solves per step (all
films), plus the wall time and the compressor station's orbit amplitude at the end (to
compare settings). ``--max-mod`` overrides maxModifiedNewtonIterations, ``--film-tol``
the films' tolerance. A benchmark, not a test:

    python scripts/bench_runup_newton.py [--level V1] [--max-mod 3] [--film-tol 1e-7]
                                         [--end 0.8] [--steps-per-rev 50] [--rho 0.6]
                                         [--no-predictor] [--direct] [--json out.json]
"""
import argparse
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import host_reference  # noqa: E402
from models import turbocharger as tc  # noqa: E402
from exudyn_hydro import runup as RU  # noqa: E402
from exudyn_hydro.rotor import LinearRunUp  # noqa: E402
from exudyn_hydro.elements import AddStepFunction  # noqa: E402

WINDOWS = ((0.05, 0.3), (0.5, 0.8))


def run(level, max_mod, film_tol, end, steps_per_rev=50, rho=None, predictor=True,
        direct=False):
    """Counters per step in WINDOWS (clipped to ``end``), wall time (s), end amplitudes."""
    if max_mod is not None:
        orig = RU.RotorSimulationSettings

        def settings(*a, **k):
            k["maxModifiedNewtonIterations"] = max_mod
            return orig(*a, **k)
        RU.RotorSimulationSettings = settings
    step = 2 * math.pi / tc.OMEGA_MAX / steps_per_rev   # 50: as models.turbocharger.compute
    m = tc.build(level, LinearRunUp(0.1 * tc.OMEGA_MAX, tc.OMEGA_MAX, 2.0), True)
    for b in m["bearings"].values():
        for c in b["bearing"].couplings:
            for f in c.films():
                if film_tol is not None:
                    f.tolerance = film_tol
                f.direct = direct
    s = RU.RunUpSettings(stepSize=step, outputPeriod=2 * step, progress=False,
                         resultPath=os.path.join(tempfile.mkdtemp(), "newton"),
                         staticGuess=0.5, endTime=end, accelerationPredictor=predictor,
                         **({} if rho is None else {"spectralRadius": rho}))
    ru = RU.RunUp(m["mbs"], m["rotor"], s, stations={"compressor": m["stations"]["compressor"]},
                  bearings=m["bearings"])
    model = m["rotor"]["model"]
    rows = []

    def post(mbs, t):
        q, _ = model.coordinates()
        rows.append((t, model.force_calls, model.jacobian_calls,
                     sum(b["bearing"].film_evaluations for b in m["bearings"].values()),
                     q[0], q[1],
                     sum(b["bearing"].film_iterations for b in m["bearings"].values())))
        return True
    AddStepFunction(m["mbs"], postStep=post)
    wall = time.perf_counter()
    ru.run()
    wall = time.perf_counter() - wall
    r = np.array(rows)
    out = {"level": level, "max_mod": max_mod, "film_tol": film_tol, "wall_s": wall,
           "predictor": predictor,
           "steps_per_rev": steps_per_rev}
    for a, b in WINDOWS:
        sel = (r[:, 0] > a) & (r[:, 0] < min(b, end))
        if sel.sum() < 2:
            continue
        d = r[sel][-1] - r[sel][0]
        n = sel.sum() - 1
        out[f"{a}-{b} s"] = {"force_calls": d[1] / n, "jacobians": d[2] / n,
                             "film_solves": d[3] / n,
                             "film_iterations": d[6] / n,
                             "film_solves_per_ms": d[3] / (r[sel][-1, 0] - r[sel][0, 0]) * 1e-3}
    last = r[:, 0] > end - 0.05
    out["compressor_orbit_ptp_m"] = [float(np.ptp(r[last, 4])), float(np.ptp(r[last, 5]))]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--level", choices=("V1", "V2", "V3", "V4"), default="V1")
    ap.add_argument("--max-mod", type=int, default=None)
    ap.add_argument("--film-tol", type=float, default=None)
    ap.add_argument("--end", type=float, default=0.8)
    ap.add_argument("--steps-per-rev", type=int, default=50,
                    help="time steps per revolution at the end speed (the model's 50)")
    ap.add_argument("--rho", type=float, default=None,
                    help="generalized-alpha spectral radius (default: RunUpSettings')")
    ap.add_argument("--no-predictor", action="store_true",
                    help="Newton from Exudyn's zero-acceleration prediction "
                         "(RunUpSettings.accelerationPredictor=False)")
    ap.add_argument("--direct", action="store_true",
                    help="two-phase films by direct Newton (film.direct = True)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    print(host_reference.line())
    res = run(a.level, a.max_mod, a.film_tol, a.end, a.steps_per_rev, a.rho,
              not a.no_predictor, a.direct)
    res["host_reference_us_after"] = host_reference.reference_us()
    print(f"turbocharger {a.level} (coarse), {a.steps_per_rev} steps per revolution, run-up "
          f"to {a.end} s, {'with' if res['predictor'] else 'without'} the acceleration "
          f"predictor: wall {res['wall_s']:.0f} s")
    for k, v in res.items():
        if isinstance(v, dict):
            print(f"  {k}: {v['force_calls']:.2f} force calls, {v['jacobians']:.3f} "
                  f"Jacobians, {v['film_solves']:.1f} film solves per step "
                  f"({v['film_iterations']:.0f} iterations), "
                  f"{v['film_solves_per_ms']:.0f} per ms simulated")
    print(f"  {host_reference.line()} (after)")
    print(f"  compressor orbit (last 0.05 s): {res['compressor_orbit_ptp_m'][0]:.4e} x "
          f"{res['compressor_orbit_ptp_m'][1]:.4e} m peak to peak")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
