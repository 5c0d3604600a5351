"""Benchmark: direct Newton against the line sweeps and multigrid on a narrow two-phase film.

Two films of the same 24 x 6 two-phase journal bearing (``film.direct`` True / False) are
stepped along the same whirl orbit (tests/orbits.py: eccentricity 0.5, whirl 1000 rad/s,
journal 2000 rad/s), their solves interleaved in one process so that both see the same
state of the shared host; a third, iterative at tolerance 1e-11, is the reference. Prints
per orbit step: mean iterations (direct: chord steps counted), median times, the median
of the per-pair time ratios, and each solver's largest load error against the reference
relative to the load. A benchmark, not a test:

    python scripts/bench_direct.py [--grid 24 6] [--steps 300] [--orbit-step 1e-3 0.03 0.1]
"""
import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import host_reference  # noqa: E402
from bench_films import case  # noqa: E402
from exudyn_hydro.kernels.direct import DIRECT_MAX_N2  # noqa: E402


def film(grid, direct, tol=1e-7):
    """bench_films.py's two-phase bearing on ``grid``, solved by direct Newton or not."""
    f = case("two-phase", *grid)
    f.tolerance = tol
    f.direct = direct
    return f


def orbit_pairs(films, step, n, settle=20, tilt=0.0, time_commit=False):
    """Step films[0], films[1] (timed, interleaved in alternating order) and films[2] (the
    reference) along the same whirl orbit (eccentricity 0.5, whirl 1000 rad/s, journal
    2000 rad/s; ``tilt`` (rad): the journal tilt about x, precessing with the whirl),
    ``step`` rad per time step, each solve followed by a commit (timed with it if
    ``time_commit``). Returns (mean iterations, median times (s), median per-pair time
    ratio, largest load errors against the reference relative to the load)."""
    kins = [f.kinematics(omega_journal=2000.0) for f in films]
    e, whirl = 0.5 * 15e-6, 1000.0
    dt = step / whirl
    t = np.zeros((2, n))
    its = np.zeros(2)
    err = np.zeros(2)
    for k in range(settle + n):
        a = whirl * k * dt
        order = (0, 1, 2) if k % 2 else (1, 0, 2)
        for q in order:
            kin = kins[q]
            kin[0], kin[1] = e * math.cos(a), e * math.sin(a)
            kin[2] = tilt * math.cos(a)
            kin[4], kin[5] = -e * whirl * math.sin(a), e * whirl * math.cos(a)
            kin[6] = -tilt * whirl * math.sin(a)
            t0 = time.perf_counter()
            out = films[q].solve_kin(kin, dt)
            if time_commit:
                films[q].commit()
            dtime = time.perf_counter() - t0
            if k >= settle and q < 2:
                t[q, k - settle] = dtime
                its[q] += out[10]
        ref = films[2].out
        scale = abs(ref[0]) + abs(ref[1])
        if k >= settle:
            for q in range(2):
                o = films[q].out
                err[q] = max(err[q], max(abs(o[0] - ref[0]), abs(o[1] - ref[1])) / scale)
        if not time_commit:
            for f in films:
                f.commit()
    return its / n, np.median(t, axis=1), float(np.median(t[0] / t[1])), err


def report(step, it, med, ratio, err):
    """Print one orbit step's line of orbit_pairs' figures."""
    print(f"  orbit step {step:6.0e} rad: iterations {it[0]:.2f} / {it[1]:.2f}, median "
          f"{med[0] * 1e6:.0f} / {med[1] * 1e6:.0f} us, per-pair time ratio {ratio:.2f}, "
          f"load error vs 1e-11 {err[0]:.1e} / {err[1]:.1e}")


def compare(grid, step, n, settle=20):
    """(iterations, median times (s), median time ratio, load errors) direct / iterative."""
    films = [film(grid, True), film(grid, False), film(grid, False, 1e-11)]
    if not films[0].direct:
        raise SystemExit(f"grid {grid}: direct Newton serves at most "
                         f"{DIRECT_MAX_N2} cells across")
    return orbit_pairs(films, step, n, settle)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, nargs=2, default=(24, 6))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--orbit-step", type=float, nargs="+", default=(1e-3, 0.03, 0.1),
                    help="orbit angle per time step (rad)")
    a = ap.parse_args()
    print(host_reference.line())
    print(f"two-phase {a.grid[0]}x{a.grid[1]}, tolerance 1e-7, {a.steps} interleaved solves "
          f"per step size; direct / iterative")
    for step in a.orbit_step:
        report(step, *compare(tuple(a.grid), step, a.steps))
    print(host_reference.line())


if __name__ == "__main__":
    main()
