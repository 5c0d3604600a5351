"""The full-film (linear) journal solve against a direct sparse solve of the same system.

Guards the lockstep line factorisation and zebra sweeps of kernels/reynolds.py and the
multigrid correction: whatever the iteration does, the converged field must be the
solution of A p = b assembled from the film's own face coefficients -- also with an odd
number of cells around the circumference (zebra seam), a sealed edge and supply cells.
"""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import exudyn_hydro as eh
from exudyn_hydro.kernels.reynolds import linear_source

LUB = eh.Lubricant.isoviscous(0.02, 850.0, alpha_b=0.085, r0=0.01, p0=1e5, T0=353.15)


def direct_solution(f):
    """Solve A p = b with scipy from the coefficients of the film's last solve (Pa)."""
    n1, n2 = f._p.shape
    g1, g2, fixed = f._g1, f._g2, f._fixed
    b = np.zeros((n1, n2))
    linear_source(f._p, f._F, g1, f._c1, g2, f._c2, f._pb_lo, f._pb_hi, f._prm[14],
                  f._prm[15], f._a, f._h, f._hdot, f._F_acc, f._prm[13], fixed, b)
    rows, cols, vals = [], [], []
    k = lambda i, j: i * n2 + j   # noqa: E731
    for i in range(n1):
        ip = (i + 1) % n1
        im = (i - 1) % n1
        for j in range(n2):
            if fixed[i, j] >= 0:
                rows.append(k(i, j)); cols.append(k(i, j)); vals.append(1.0)
                continue
            d = g1[i, j] + g1[ip, j] + g2[i, j] + g2[i, j + 1]
            rows += [k(i, j), k(i, j), k(i, j)]
            cols += [k(i, j), k(im, j), k(ip, j)]
            vals += [d, -g1[i, j], -g1[ip, j]]
            if j > 0:
                rows.append(k(i, j)); cols.append(k(i, j - 1)); vals.append(-g2[i, j])
            if j < n2 - 1:
                rows.append(k(i, j)); cols.append(k(i, j + 1)); vals.append(-g2[i, j + 1])
    A = sp.csr_matrix((vals, (rows, cols)), shape=(n1 * n2, n1 * n2))
    return spla.spsolve(A.tocsc(), b.ravel()).reshape(n1, n2)


@pytest.mark.parametrize("n_circ, n_axial, edges", [
    (45, 7, ("open", "open")),       # odd: zebra seam, no coarse levels
    (64, 16, ("open", "sealed")),    # sealed edge, multigrid levels
    (50, 9, ("open", "open")),       # odd axial count: 1-D coarsening
])
def test_full_film_matches_direct_solve(n_circ, n_axial, edges):
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    hole = eh.FeedHole(angle=1.0, diameter=2.5e-3, pressure=2e5)
    f = eh.JournalFilm(geo, LUB, n_circ=n_circ, n_axial=n_axial, cavitation="none",
                       supply=(hole,), edges=edges)
    f.solve(ex=6e-6, ey=-4e-6, omega_journal=2000.0)
    f.commit()
    kin = f.kinematics(ex=6.5e-6, ey=-3.5e-6, vx=0.01, omega_journal=2000.0)
    f.solve_kin(kin, dt=1e-5)      # warm-started transient solve
    p = f.pressure.copy()
    ref = direct_solution(f)
    span = ref.max() - ref.min()
    assert np.abs(p - ref).max() < 1e-7 * span


def _assembled_matrix(f):
    """Dense full-film matrix A of the film's last solve (supply cells: identity rows)."""
    n1, n2 = f._p.shape
    g1, g2, fixed = f._g1, f._g2, f._fixed
    A = np.zeros((n1 * n2, n1 * n2))
    for i in range(n1):
        for j in range(n2):
            k = i * n2 + j
            if fixed[i, j] >= 0:
                A[k, k] = 1.0
                continue
            A[k, k] = g1[i, j] + g1[(i + 1) % n1, j] + g2[i, j] + g2[i, j + 1]
            A[k, ((i - 1) % n1) * n2 + j] -= g1[i, j]
            A[k, ((i + 1) % n1) * n2 + j] -= g1[(i + 1) % n1, j]
            if j > 0:
                A[k, k - 1] -= g2[i, j]
            if j < n2 - 1:
                A[k, k + 1] -= g2[i, j + 1]
    return A


def test_linear_source_is_the_cell_balance_minus_poiseuille():
    """b of the full-film system satisfies R(p) = A p - b for any p, with R the cell mass
    balance (reynolds.cell_residual): the right-hand side is written out term by term, so
    this pins it to the one definition of the balance (sealed edge, supply, squeeze)."""
    from exudyn_hydro.kernels.reynolds import residual_field
    geo = eh.JournalGeometry(radius=0.01, length=0.008, clearance=15e-6)
    hole = eh.FeedHole(angle=2.0, diameter=2.5e-3, pressure=2e5)
    f = eh.JournalFilm(geo, LUB, n_circ=24, n_axial=6, cavitation="none", supply=(hole,),
                       edges=("sealed", "open"))
    f.solve(ex=5e-6, ey=2e-6, vx=0.02, vy=-0.01, omega_journal=1500.0)
    n1, n2 = f._p.shape
    b = np.zeros((n1, n2))
    p = 1e5 + 3e5 * np.random.default_rng(1).random((n1, n2))
    linear_source(p, f._F, f._g1, f._c1, f._g2, f._c2, f._pb_lo, f._pb_hi, f._prm[14],
                  f._prm[15], f._a, f._h, f._hdot, f._F_acc, f._prm[13], f._fixed, b)
    R = np.zeros((n1, n2))
    residual_field(p, f._F, f._g1, f._c1, f._g2, f._c2, f._pb_lo, f._pb_hi, f._prm[14],
                   f._prm[15], f._a, f._h, f._hdot, f._F_acc, f._prm[13], f._fixed, R)
    Ap = (_assembled_matrix(f) @ p.ravel()).reshape(n1, n2)
    free = f._fixed < 0
    scale = np.abs(Ap).max()
    assert np.abs((Ap - b - R)[free]).max() < 1e-12 * scale
    assert np.all(b[~free] == p[~free])


@pytest.mark.parametrize("edges", [("open", "open"), ("sealed", "open")])
def test_branch_free_kernels_equal_the_cell_by_cell_ones_bit_for_bit(edges):
    """The full-film specialisations of kernels/reynolds.py do the general kernels'
    operations in the same order: filled_source_residual gives linear_source_residual's
    b and R, mass_flows with its flow-scale scratch gives the flows and balance of the
    cell-by-cell scales -- exactly, with a supply feature, a squeeze and a transient."""
    from exudyn_hydro.kernels.reynolds import (linear_source_residual,
                                               filled_source_residual, all_filled,
                                               mass_flows)
    geo = eh.JournalGeometry(radius=0.01, length=0.008, clearance=15e-6)
    hole = eh.FeedHole(angle=2.0, diameter=2.5e-3, pressure=2e5)
    f = eh.JournalFilm(geo, LUB, n_circ=24, n_axial=6, cavitation="none", supply=(hole,),
                       edges=edges)
    f.solve(ex=5e-6, ey=2e-6, vx=0.02, vy=-0.01, omega_journal=1500.0)
    f.commit()
    f.solve(ex=5.1e-6, ey=2e-6, vx=0.02, vy=-0.01, omega_journal=1500.0, dt=1e-5)
    assert all_filled(f._F, f._F_acc)
    n1, n2 = f._p.shape
    p = 1e5 + 3e5 * np.random.default_rng(2).random((n1, n2))
    args = (p, f._F, f._g1, f._c1, f._g2, f._c2, f._pb_lo, f._pb_hi, f._prm[14],
            f._prm[15], f._a, f._h, f._hdot, f._F_acc, f._prm[13], f._fixed)
    b0, R0, b1, R1 = (np.zeros((n1, n2)) for _ in range(4))
    linear_source_residual(*args, b0, R0)
    filled_source_residual(*args, b1, R1)
    assert np.array_equal(b0, b1) and np.array_equal(R0, R1)
    out = []
    for S in (np.zeros((1, 1)), np.zeros((n1, n2))):
        supply, flows = np.zeros(len(f.supply)), np.zeros(5)
        mass_flows(*args, -1e300, supply, flows, R0.copy(), True, S)
        out.append((supply, flows))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
    F = f._F.copy()
    F[0, 0] = 0.9
    assert not all_filled(F, f._F_acc)


@pytest.mark.parametrize("n_circ, n_axial", [(64, 16), (30, 9)])
def test_first_coarse_operator_is_galerkin_product(n_circ, n_axial):
    """The first multigrid level equals P^T A P with piecewise-constant aggregation P over
    the free cells (supply cells take no correction), built here densely."""
    from exudyn_hydro.kernels import multigrid as MG
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=15e-6)
    groove = eh.AxialGroove(angle=1.5, width=0.4, pressure=2e5, z_start=-0.003, z_end=0.003)
    f = eh.JournalFilm(geo, LUB, n_circ=n_circ, n_axial=n_axial, cavitation="none",
                       supply=(groove,))
    f.solve(ex=6e-6, ey=-4e-6, omega_journal=2000.0)
    m1, m2, off, first, ratio, A, wl = f._mg[:7]
    MG.build_coarse(f._p, f._F, f._dF, f._g1, f._c1, f._g2, f._c2, f._a, f._h, f._hdot,
                    0.0, f._fixed, False, m1.shape[0], m1, m2, off, first, ratio, A, wl)
    n1, n2 = f._p.shape
    c1, c2 = m1[0], m2[0]
    P = np.zeros((n1 * n2, c1 * c2))
    for i in range(n1):
        for j in range(n2):
            if f._fixed[i, j] < 0:
                P[i * n2 + j, (i // first[0]) * c2 + j // first[1]] = 1.0
    Ac = P.T @ _assembled_matrix(f) @ P
    D, W, E, S, N, ACT = (A[r, off[0]:off[1]] for r in (0, 1, 2, 3, 4, 7))
    scale = np.abs(Ac).max()
    for a in range(c1):
        for b in range(c2):
            k = a * c2 + b
            if ACT[k] == 0.0:
                assert not P[:, k].any()
                continue
            row = Ac[k].copy()
            assert D[k] == pytest.approx(row[k], abs=1e-12 * scale)
            row[k] = 0.0
            nb = {((a - 1) % c1) * c2 + b: W[k], ((a + 1) % c1) * c2 + b: E[k]}
            if b > 0:
                nb[k - 1] = S[k]
            if b < c2 - 1:
                nb[k + 1] = N[k]
            for kk, v in nb.items():
                assert v == pytest.approx(row[kk], abs=1e-12 * scale)
                row[kk] = 0.0
            assert np.abs(row).max() <= 1e-12 * scale     # a five-point stencil
