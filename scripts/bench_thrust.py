"""Benchmark: warm-started solve of a double-acting turbocharger thrust bearing (not a test).

2 x 8 taper-land pads, r = 6-12 mm, 150000 rpm, fed grooves at 3 bar, two-phase cavitation.
Each timed call perturbs the kinematics slightly (as the Newton iterations of an implicit time
step do) and solves both films from their committed state. Prints the median time per call,
the grid-convergence of the moments, and the versions; ``--json FILE`` also writes them.

    python scripts/bench_thrust.py [--n-phi 24 --n-r 8 --repeat 50 --json out.json]
"""
import argparse
import json
import math
import platform
import statistics
import sys
import time

import numba
import numpy as np

import exudyn_hydro
from exudyn_hydro import DEFAULT_OIL
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm, DoubleActingThrustBearing

OMEGA = 150000 * 2 * math.pi / 60
S_TOTAL = 30e-6


def geometry():
    d = math.radians
    return ThrustPadGeometry(8, 6e-3, 12e-3, d(9), 100e-6, d(27), 20e-6, d(9),
                             feed_width=d(4.5), feed_radii=(6e-3, 8e-3))


def bearing(n_phi, n_r, tol):
    def film():
        return ThrustFilm(geometry(), DEFAULT_OIL, clearance=S_TOTAL / 2, n_phi=n_phi, n_r=n_r,
                          cavitation="two-phase", supply_pressure=3e5, temperature=380.0,
                          tol=tol)
    return DoubleActingThrustBearing(film(), film(), S_TOTAL)


def moments(n_phi, n_r, tol):
    b = bearing(n_phi, n_r, tol)
    r = b.solve(u=2e-6, tilt_x=2e-5, tilt_y=1e-5, omega=OMEGA)
    return r.force, r.moment.copy()


def time_solves(n_phi, n_r, tol, repeat):
    b = bearing(n_phi, n_r, tol)
    b.solve(u=2e-6, tilt_x=2e-5, tilt_y=1e-5, omega=OMEGA)
    b.commit()
    times, iters = [], []
    for k in range(repeat):
        e = 1e-3 * ((k % 7) - 3)
        t0 = time.perf_counter()
        b.solve_kin(2e-6 * (1 + e), 2e-5 * (1 - e), 1e-5, 1e-4 * e, 0.0, 0.0, OMEGA)
        times.append(time.perf_counter() - t0)
        iters.append(b.compressor.out[9] + b.turbine.out[9])
    return statistics.median(times), statistics.median(iters)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-phi", type=int, default=30, help="cells per pad in the angle")
    ap.add_argument("--n-r", type=int, default=15, help="cells across the radius")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--repeat", type=int, default=50)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    fz, m = moments(a.n_phi, a.n_r, a.tol)
    # Richardson extrapolation from the grid refined twice in both directions: the moments
    # converge at second order (measured successive-difference ratios 3.2-4 on 10x6 .. 80x48)
    fz2, m2 = moments(2 * a.n_phi, 2 * a.n_r, 1e-9)
    m_ref = m2 + (m2 - moments(a.n_phi, a.n_r, 1e-9)[1]) / 3.0
    t, it = time_solves(a.n_phi, a.n_r, a.tol, a.repeat)
    res = dict(
        grid=f"2 x {8 * a.n_phi} x {a.n_r}", tol=a.tol, median_time_s=t, median_iterations=it,
        force_N=fz, moment_Nm=m.tolist(), moment_error_vs_extrapolated=(
            float(np.linalg.norm(m - m_ref) / np.linalg.norm(m_ref))),
        fine_grid=f"Richardson from 2 x {16 * a.n_phi} x {2 * a.n_r}",
        exudyn_hydro=exudyn_hydro.__version__, numba=numba.__version__, numpy=np.__version__,
        python=sys.version.split()[0], cpu=platform.processor() or platform.machine())
    print(f"double-acting thrust bearing, grid {res['grid']}, tol {a.tol:g}")
    print(f"  median time per warm-started solve (both films): {t * 1e6:.0f} us, "
          f"{it:.0f} iterations (both films)")
    print(f"  net force {fz:.2f} N, moments {m[0]:.5f} {m[1]:.5f} N m; moment error vs "
          f"{res['fine_grid']}: {100 * res['moment_error_vs_extrapolated']:.2f} %")
    print(f"  exudyn_hydro {res['exudyn_hydro']}, numba {res['numba']}, numpy {res['numpy']}, "
          f"python {res['python']}, cpu {res['cpu']}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=2)


if __name__ == "__main__":
    main()
