"""Tridiagonal solvers (Thomas and periodic Thomas / Sherman-Morrison) on scratch arrays.

Row k of the system reads  lo[k] x[k-1] + di[k] x[k] + up[k] x[k+1] = rhs[k];
for the periodic solver lo[0] couples x[n-1] and up[n-1] couples x[0].
Nothing is allocated: the caller passes scratch arrays of length >= n.
"""
from .._jit import jit


@jit
def thomas(n, lo, di, up, rhs, x, cp):
    """Solve a tridiagonal system of size n into x; cp is scratch. di is not modified."""
    beta = di[0]
    cp[0] = up[0] / beta
    x[0] = rhs[0] / beta
    for k in range(1, n):
        beta = di[k] - lo[k] * cp[k - 1]
        cp[k] = up[k] / beta
        x[k] = (rhs[k] - lo[k] * x[k - 1]) / beta
    for k in range(n - 2, -1, -1):
        x[k] -= cp[k] * x[k + 1]


@jit
def thomas_periodic(n, lo, di, up, rhs, x, cp, z, dmod):
    """Solve a cyclic tridiagonal system of size n >= 3 into x (Sherman-Morrison).

    cp, z, dmod are scratch arrays; lo, di, up, rhs are not modified.
    """
    gamma = -di[0]
    alpha = lo[0]
    beta = up[n - 1]
    for k in range(n):
        dmod[k] = di[k]
    dmod[0] = di[0] - gamma
    dmod[n - 1] = di[n - 1] - alpha * beta / gamma
    thomas(n, lo, dmod, up, rhs, x, cp)
    # second right-hand side u = (gamma, 0, ..., 0, beta); reuse z for it in place
    for k in range(n):
        z[k] = 0.0
    z[0] = gamma
    z[n - 1] = beta
    # solve in place: thomas reads rhs before writing x at each index, so aliasing is safe
    thomas(n, lo, dmod, up, z, z, cp)
    fact = (x[0] + alpha * x[n - 1] / gamma) / (1.0 + z[0] + alpha * z[n - 1] / gamma)
    for k in range(n):
        x[k] -= fact * z[k]
