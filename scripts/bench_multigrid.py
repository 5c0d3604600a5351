"""Benchmark: how fast the film iteration can contract, per coarse space (not a test).

A film solve alternates one zebra line sweep with a coarse-grid correction
(film_solve.solve_smooth). This script builds the matrices of both for the actual
linearised operator of a solved journal film -- the conductances of the cells that take
corrections: free cells, and for two-phase only the filled ones, with supply and degassed
cells held -- and prints the spectral radius of the error propagation of one iteration,
S then C (what one iteration of the solver does), and of S C S, with an exact coarse solve:

* aggregation: 2 x 2 cells per coarse cell, piecewise-constant P, Galerkin P^T A P (the
  package's multigrid.py), with its over-correction ``OVER`` and without;
* linear interpolation from every other cell (vertex-centred scheme on cell centres),
  Galerkin P^T A P (nine-point coarse stencils);
* bilinear cell-centred interpolation (9/16, 3/16, 1/16), Galerkin (up to 25 points);
* the aggregation's coarse operator with the cell-centred bilinear prolongation
  (a Petrov-Galerkin pair).

The solver's observed contraction (iterations per decade of the relative update) follows
the first row: e.g. 0.27 per iteration on 64x16 half-Sommerfeld. Dense linear algebra:
64x16 takes about a minute, 128x32 far longer.

    python scripts/bench_multigrid.py [--model half-sommerfeld] [--eps 0.5] [--grid 64 16]
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def film_operator(model, eps, n_circ, n_axial):
    """(A, cells) over the cells that take corrections of a solved bench film."""
    from bench_films import case
    f = case(model, n_circ, n_axial)
    kin = f.kinematics(omega_journal=2000.0)
    kin[0] = eps * 15e-6
    f.solve_kin(kin)
    g1, g2, fixed = f._g1, f._g2, f._fixed
    held = fixed >= 0
    if model == "two-phase":
        held = held | (f._F < 1.0)
    n1, n2 = g1.shape
    idx = -np.ones((n1, n2), dtype=int)
    cells = np.argwhere(~held)
    for k, (i, j) in enumerate(cells):
        idx[i, j] = k
    A = np.zeros((len(cells), len(cells)))
    for k, (i, j) in enumerate(cells):
        for ii, jj, g in (((i - 1) % n1, j, g1[i, j]), ((i + 1) % n1, j, g1[(i + 1) % n1, j]),
                          (i, j - 1, g2[i, j]), (i, j + 1, g2[i, j + 1])):
            A[k, k] += g
            if 0 <= jj < n2 and idx[ii, jj] >= 0:
                A[k, idx[ii, jj]] -= g
    return A, cells, idx, (n1, n2)


def smoother(A, idx, shape):
    """Error propagation of one zebra sweep: i-lines of even then odd j, j-lines of even
    then odd i (the order of reynolds.sweep_linear)."""
    n1, n2 = shape
    E = np.eye(A.shape[0])
    sets = [[idx[i, j] for j in range(c, n2, 2) for i in range(n1) if idx[i, j] >= 0]
            for c in (0, 1)]
    sets += [[idx[i, j] for i in range(c, n1, 2) for j in range(n2) if idx[i, j] >= 0]
             for c in (0, 1)]
    for s in sets:
        s = np.array(s)
        E[s, :] -= np.linalg.solve(A[np.ix_(s, s)], (A @ E)[s, :])
    return E


def aggregation(cells, shape):
    n1, n2 = shape
    c2 = n2 // 2
    P = np.zeros((len(cells), (n1 // 2) * c2))
    for k, (i, j) in enumerate(cells):
        P[k, (i // 2) * c2 + j // 2] = 1.0
    return P


def vertex_linear(cells, shape):
    n1, n2 = shape
    c1, c2 = n1 // 2, (n2 + 1) // 2

    def w(k, n, periodic):
        if k % 2 == 0:
            return [(k // 2, 1.0)]
        if k + 1 < n:
            return [(k // 2, 0.5), ((k + 1) // 2, 0.5)]
        return [(k // 2, 0.5), (0, 0.5)] if periodic else [(k // 2, 0.5)]
    P = np.zeros((len(cells), c1 * c2))
    for k, (i, j) in enumerate(cells):
        for a, wa in w(i, n1, True):
            for b, wb in w(j, n2, False):
                P[k, a * c2 + b] += wa * wb
    return P


def cell_bilinear(cells, shape):
    n1, n2 = shape
    c1, c2 = n1 // 2, n2 // 2
    P = np.zeros((len(cells), c1 * c2))
    for k, (i, j) in enumerate(cells):
        a, b = i // 2, j // 2
        si = -1 if i % 2 == 0 else 1
        sj = -1 if j % 2 == 0 else 1
        for di, wi in ((0, 0.75), (si, 0.25)):
            for dj, wj in ((0, 0.75), (sj, 0.25)):
                bb = b + dj
                if 0 <= bb < c2:
                    P[k, ((a + di) % c1) * c2 + bb] += wi * wj
                else:   # open edge: zero correction on the edge face
                    P[k, ((a + di) % c1) * c2 + b] -= wi * wj
    return P


def radius(M):
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def two_grid(A, S, P, R, Ac, scale):
    """(rho(C S), rho(S C S)) with the exact coarse solve of Ac, C = I - scale P Ac^-1 R A."""
    Ac = Ac.copy()
    empty = np.abs(np.diag(Ac)) < 1e-300 * max(np.abs(Ac).max(), 1e-300)
    Ac[empty, :] = 0.0
    Ac[:, empty] = 0.0
    Ac[empty, empty] = 1.0
    C = np.eye(A.shape[0]) - scale * P @ np.linalg.solve(Ac, R @ A)
    return radius(C @ S), radius(S @ C @ S)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="half-sommerfeld",
                    choices=("none", "half-sommerfeld", "two-phase"))
    ap.add_argument("--eps", type=float, default=0.5, help="eccentricity ratio")
    ap.add_argument("--grid", type=int, nargs=2, default=(64, 16))
    args = ap.parse_args()
    from exudyn_hydro.kernels.multigrid import OVER
    A, cells, idx, shape = film_operator(args.model, args.eps, *args.grid)
    S = smoother(A, idx, shape)
    print(f"{args.model}, eps {args.eps}, {shape[0]}x{shape[1]}: {len(cells)} cells take "
          f"corrections; one sweep alone contracts by {radius(S):.3f}")
    P0 = aggregation(cells, shape)
    Pv = vertex_linear(cells, shape)
    Pb = cell_bilinear(cells, shape)
    rows = [("aggregation, Galerkin (multigrid.py)", P0, P0.T, P0.T @ A @ P0, OVER),
            ("aggregation, Galerkin, no over-correction", P0, P0.T, P0.T @ A @ P0, 1.0),
            ("vertex-centred linear, Galerkin", Pv, Pv.T, Pv.T @ A @ Pv, 1.0),
            ("cell-centred bilinear, Galerkin", Pb, Pb.T, Pb.T @ A @ Pb, 1.0),
            ("cell-centred bilinear, aggregation restriction", Pb, P0.T, P0.T @ A @ Pb, 1.0)]
    print(f"{'coarse space':48s} {'scale':>5s} {'rho(CS)':>8s} {'rho(SCS)':>9s} "
          f"{'it/decade':>9s}")
    for name, P, R, Ac, scale in rows:
        r1, r2 = two_grid(A, S, P, R, Ac, scale)
        print(f"{name:48s} {scale:5.2f} {r1:8.3f} {r2:9.3f} {-1.0 / math.log10(r1):9.2f}")


if __name__ == "__main__":
    main()
