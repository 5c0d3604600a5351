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

    Both Thomas solves of the Sherman-Morrison formula share one elimination pass (one
    division per row instead of two). cp, z, dmod are scratch; lo, di, up, rhs are not
    modified.
    """
    gamma = -di[0]
    alpha = lo[0]
    beta_c = up[n - 1]
    # row 0 and row n-1 carry the modified diagonal; dmod holds 1/beta
    b0 = di[0] - gamma
    dmod[0] = 1.0 / b0
    cp[0] = up[0] * dmod[0]
    x[0] = rhs[0] * dmod[0]
    z[0] = gamma * dmod[0]
    for k in range(1, n):
        dk = di[k]
        if k == n - 1:
            dk = di[n - 1] - alpha * beta_c / gamma
        ib = 1.0 / (dk - lo[k] * cp[k - 1])
        dmod[k] = ib
        cp[k] = up[k] * ib
        x[k] = (rhs[k] - lo[k] * x[k - 1]) * ib
        uk = beta_c if k == n - 1 else 0.0
        z[k] = (uk - lo[k] * z[k - 1]) * ib
    for k in range(n - 2, -1, -1):
        x[k] -= cp[k] * x[k + 1]
        z[k] -= cp[k] * z[k + 1]
    fact = (x[0] + alpha * x[n - 1] / gamma) / (1.0 + z[0] + alpha * z[n - 1] / gamma)
    for k in range(n):
        x[k] -= fact * z[k]


@jit
def thomas_factor(n, lo, di, up, cp, invb):
    """Factor a tridiagonal matrix once: cp and 1/beta for repeated thomas_apply."""
    beta = di[0]
    invb[0] = 1.0 / beta
    cp[0] = up[0] * invb[0]
    for k in range(1, n):
        beta = di[k] - lo[k] * cp[k - 1]
        invb[k] = 1.0 / beta
        cp[k] = up[k] * invb[k]


@jit
def thomas_apply(n, lo, cp, invb, rhs, x):
    """Solve with a factorisation of thomas_factor (multiplications only)."""
    x[0] = rhs[0] * invb[0]
    for k in range(1, n):
        x[k] = (rhs[k] - lo[k] * x[k - 1]) * invb[k]
    for k in range(n - 2, -1, -1):
        x[k] -= cp[k] * x[k + 1]


@jit
def periodic_factor(n, lo, di, up, cp, invb, z, dmod, scal):
    """Factor a cyclic tridiagonal matrix once for periodic_apply.

    Stores the modified Thomas factors (cp, invb), the Sherman-Morrison vector z and
    scal = (lo[0] / gamma, 1 / (1 + z[0] + lo[0] z[n-1] / gamma)).
    """
    gamma = -di[0]
    alpha = lo[0]
    beta = up[n - 1]
    for k in range(n):
        dmod[k] = di[k]
    dmod[0] = di[0] - gamma
    dmod[n - 1] = di[n - 1] - alpha * beta / gamma
    thomas_factor(n, lo, dmod, up, cp, invb)
    for k in range(n):
        z[k] = 0.0
    z[0] = gamma
    z[n - 1] = beta
    thomas_apply(n, lo, cp, invb, z, z)
    scal[0] = alpha / gamma
    scal[1] = 1.0 / (1.0 + z[0] + scal[0] * z[n - 1])


@jit
def periodic_apply(n, lo, cp, invb, z, scal, rhs, x):
    """Solve a cyclic tridiagonal system with the factors of periodic_factor."""
    thomas_apply(n, lo, cp, invb, rhs, x)
    fact = (x[0] + scal[0] * x[n - 1]) * scal[1]
    for k in range(n):
        x[k] -= fact * z[k]
