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
