"""Benchmark: time per warm-started journal-film solve, per cavitation model and grid.

Each timed call solves a state neighbouring the committed one (as in a time step: the
journal moved by a small step along a whirl orbit), after committing the previous
state. Two orbit steps: 1e-3 rad (a nearby state) and 0.1 rad, what a time step of the
run-ups moves the orbit (50 steps per revolution at the end speed: 0.126 rad of the 1X
orbit, ~0.06 rad of a half-frequency whirl) -- there the warm start is farther off and
solves take several times the iterations. Two tolerances: the one the bearing elements use inside time steps
(ONLINE_FILM_TOLERANCE, 1e-7; run-up trajectories do not change between 1e-9 and 1e-6)
and the films' own default (1e-9). The commit after each solve is timed separately: for
the full-film models it may rebuild the frozen operator (once per time step, however
many solves the step makes). A second solve per step, 1e-9 m from the first and started
from its field, is timed as well ("again"). Prints medians over repeated calls and the
first-call compile time (measured in a fresh process with an empty numba cache). A
benchmark, not a test:

    python scripts/bench_films.py [--repeat 200] [--orbit-step 1e-3 0.1] [--json out.json]
        [--models half-sommerfeld two-phase] [--grids 64x16] [--no-compile]
        [--on-demand-flows]
"""
import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

import host_reference


def case(model, n_circ, n_axial):
    import exudyn_hydro as eh
    lub = eh.Lubricant.isoviscous(0.015, 850.0, alpha_b=0.085, r0=0.0, p0=1e5, T0=353.15)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    return eh.JournalFilm(geo, lub, n_circ=n_circ, n_axial=n_axial, cavitation=model,
                          supply=(groove,))


def time_model(model, n_circ, n_axial, repeat, tol, step=1e-3, on_demand=False):
    """Median/quartile wall time (s) of warm-started solves along a whirl orbit, mean
    iterations, median commit time (s) and median time (s) of a second solve in the same
    step at a state 1e-9 m away, started from the first one's field (FilmHistory.hold_start,
    as the bearing elements start Newton's later evaluations and difference columns of a
    time step; the full-film solvers also reuse what the first solve of the step built).
    ``step``: orbit angle per time step (rad). ``on_demand``: the film forms its mass
    balance only when asked (FilmHistory.flows_on_demand, as the bearing elements' films
    do); else in every solve, a standalone film's default."""
    f = case(model, n_circ, n_axial)
    f.tolerance = tol
    f.flows_on_demand = on_demand
    omega, whirl, e = 2000.0, 1000.0, 0.5 * 15e-6
    dt = step / whirl  # orbit advances by `step` rad per time step
    kin = f.kinematics(omega_journal=omega)

    def set_state(t):
        a = whirl * t
        kin[0], kin[1] = e * math.cos(a), e * math.sin(a)
        kin[4], kin[5] = -e * whirl * math.sin(a), e * whirl * math.cos(a)

    set_state(0.0)
    f.solve_kin(kin, dt)
    for k in range(20):            # settle the history on the orbit
        set_state(k * dt)
        f.solve_kin(kin, dt)
        f.commit()
    times, iters, commits, again = [], [], [], []
    for k in range(20, 20 + repeat):
        set_state(k * dt)
        t0 = time.perf_counter()
        out = f.solve_kin(kin, dt)
        t1 = time.perf_counter()
        times.append(t1 - t0)
        iters.append(out[10])
        kin[0] += 1e-9
        f.hold_start()
        t2 = time.perf_counter()
        f.solve_kin(kin, dt)
        again.append(time.perf_counter() - t2)
        f.release_start()
        set_state(k * dt)
        f.solve_kin(kin, dt)        # the step's state again: the commit accepts it
        t1 = time.perf_counter()
        f.commit()
        commits.append(time.perf_counter() - t1)
    t = np.array(times)
    return (np.median(t), np.percentile(t, 25), np.percentile(t, 75), np.mean(iters),
            np.median(commits), np.median(again))


def compile_time():
    """First-call time of a fresh process with an empty cache (import + compile + solve)."""
    code = ("import time; t=time.perf_counter(); import sys; sys.path.insert(0, %r);"
            "from bench_films import case; f=case('two-phase',16,4);"
            "f.solve(ex=1e-6, omega_journal=100.0); print(time.perf_counter()-t)"
            % os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, NUMBA_CACHE_DIR=tempfile.mkdtemp())
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1]) if out.returncode == 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--orbit-step", type=float, nargs="+", default=(1e-3, 0.1),
                    help="orbit angle per time step (rad)")
    ap.add_argument("--on-demand-flows", action="store_true",
                    help="the films form their mass balance only when asked, as the "
                         "bearing elements' films do (default: in every solve)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--models", nargs="+",
                    default=("none", "half-sommerfeld", "reynolds", "two-phase", "jfo"))
    ap.add_argument("--grids", nargs="+", default=("64x16", "128x32"),
                    help="n_circ x n_axial")
    ap.add_argument("--no-compile", action="store_true",
                    help="skip the first-call compile time (a fresh process, ~100 s)")
    args = ap.parse_args()
    grids = [tuple(int(v) for v in g.lower().split("x")) for g in args.grids]
    import numba
    import exudyn_hydro
    print(f"exudyn_hydro {exudyn_hydro.__version__}, numba {numba.__version__}, numpy "
          f"{np.__version__}, Python {platform.python_version()}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores")
    from exudyn_hydro.elements._coupling import ONLINE_FILM_TOLERANCE
    ref_before = host_reference.reference_us()
    print(host_reference.line())
    print("mass balance " + ("on demand (as the bearing elements' films)"
                             if args.on_demand_flows else "in every solve"))
    rows = []
    print(f"{'model':>16} {'grid':>7} {'step':>6} {'tol':>6} {'median us':>10} "
          f"{'IQR us':>15} {'iterations':>10} {'commit us':>10} {'again us':>9}")
    for n_circ, n_axial in grids:
        for model in args.models:
            for step in args.orbit_step:
                for tol in (ONLINE_FILM_TOLERANCE, 1e-9):
                    med, q1, q3, it, cm, ag = time_model(model, n_circ, n_axial,
                                                         args.repeat, tol, step,
                                                         args.on_demand_flows)
                    rows.append(dict(model=model, grid=f"{n_circ}x{n_axial}", tol=tol,
                                     orbit_step=step, median_us=med * 1e6, q1_us=q1 * 1e6,
                                     q3_us=q3 * 1e6, iterations=it, commit_us=cm * 1e6,
                                     again_us=ag * 1e6))
                    print(f"{model:>16} {n_circ:>3}x{n_axial:<3} {step:6.0e} {tol:6.0e} "
                          f"{med * 1e6:10.1f} {q1 * 1e6:7.1f}-{q3 * 1e6:<7.1f} {it:10.1f} "
                          f"{cm * 1e6:10.1f} {ag * 1e6:9.1f}")
    ref_after = host_reference.reference_us()
    print(host_reference.line())
    ct = float("nan") if args.no_compile else compile_time()
    if not args.no_compile:
        print(f"first call in a fresh process (import + numba compile + solve): {ct:.1f} s")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(dict(rows=rows, compile_s=ct, on_demand_flows=args.on_demand_flows,
                           host_reference_us=dict(before=ref_before, after=ref_after)),
                      fh, indent=1)


if __name__ == "__main__":
    main()
