"""Benchmark: full-film solves by separable-preconditioned CG against the line-multigrid solver.

Two films of bench_films.py's grooved journal bearing (``film.separable`` True / False)
are stepped along the same whirl orbit (eccentricity 0.5, whirl 1000 rad/s, journal 2000
rad/s; ``--tilt``: the journal also tilted by that angle about x, precessing with the
whirl, so that the gap varies along the axis and the preconditioner is only approximate),
their solves interleaved in one process so that both see the same state of the shared
host; a third, by the line-multigrid solver at tolerance 1e-11, is the reference. Commits
are timed with the solves (the multigrid solver freezes its operator there). Prints per
orbit step: mean iterations, median times of solve + commit, the median of the per-pair
time ratios, and each solver's largest load error against the reference relative to the
load. A benchmark, not a test:

    python scripts/bench_separable.py [--model half-sommerfeld] [--grid 64 16]
                                      [--steps 300] [--orbit-step 1e-3 0.03 0.1] [--tilt 0]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import host_reference  # noqa: E402
from bench_films import case  # noqa: E402
from bench_direct import orbit_pairs, report  # noqa: E402


def film(model, grid, separable, tol=1e-7):
    """bench_films.py's bearing on ``grid``, full-film solves by CG or by multigrid."""
    f = case(model, *grid)
    f.tolerance = tol
    f.separable = separable
    return f


def compare(model, grid, step, n, tilt=0.0, settle=20):
    """(iterations, median times (s), median time ratio, load errors) CG / multigrid."""
    films = [film(model, grid, True), film(model, grid, False),
             film(model, grid, False, 1e-11)]
    if not films[0].separable:
        raise SystemExit(f"{model} {grid}: the separable solver does not serve this film")
    return orbit_pairs(films, step, n, settle, tilt, time_commit=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="half-sommerfeld", choices=("half-sommerfeld", "none"))
    ap.add_argument("--grid", type=int, nargs=2, default=(64, 16))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--orbit-step", type=float, nargs="+", default=(1e-3, 0.03, 0.1),
                    help="orbit angle per time step (rad)")
    ap.add_argument("--tilt", type=float, default=0.0, help="journal tilt amplitude (rad)")
    a = ap.parse_args()
    print(host_reference.line())
    print(f"{a.model} {a.grid[0]}x{a.grid[1]}, tilt {a.tilt:g} rad, tolerance 1e-7, "
          f"{a.steps} interleaved solves + commits per step size; CG / multigrid")
    for step in a.orbit_step:
        report(step, *compare(a.model, tuple(a.grid), step, a.steps, a.tilt))
    print(host_reference.line())


if __name__ == "__main__":
    main()
