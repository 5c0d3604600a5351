"""Dense products and a Cholesky factor by BLAS / LAPACK, callable from numba kernels.

The separable preconditioner's mode transforms are small dense products (160 x 14 by
14 x 14 for a thrust film, 64 x 16 by 16 x 16 for a journal film), and its capacitance
matrix (up to MAX_CAPACITANCE cells) is built from such products and factored. Written as
numba loops over rows of 14-16 values they ran near one multiply-add per cycle (16.7 us
for the thrust film's transform, in-process minimum); dgemm takes 3.0 us for it and 0.9 us
for the journal film's. The calls go through numba's own BLAS / LAPACK binding
(``numba_xxgemm``, ``numba_xxpotrf`` of its helper library, which call scipy's
cython_blas / cython_lapack), so the kernels that use them stay cacheable and need no
numba runtime; a ctypes function pointer would make every caller uncacheable.

Results are reproducible on one machine; BLAS chooses its kernels by CPU, so across CPUs
the products may differ in the last bits (the solves they precondition then agree to their
tolerance, not bit for bit). With ``NUMBA_DISABLE_JIT=1`` the same calls run in numpy.
"""
import numpy as np
from numba import config, types

from .._jit import jit

#: alpha = 1, beta = 0 of dgemm (read through pointers)
_ALPHA_BETA = np.array([1.0, 0.0])
_DOUBLE = ord("d")
NO_TRANSPOSE = ord("N")
TRANSPOSE = ord("T")
_LOWER = ord("L")

if config.DISABLE_JIT:
    def _view(x, rows, cols, ld):
        # the column-major (rows x cols, leading dimension ld) matrix that starts at x[0]
        return np.lib.stride_tricks.as_strided(x, (rows, cols), (8, 8 * ld))

    def gemm(ta, tb, m, n, k, a, lda, b, ldb, c, ldc):
        """c <- op(a) op(b), column-major (see the compiled version)."""
        A = _view(a, k, m, lda).T if ta == TRANSPOSE else _view(a, m, k, lda)
        B = _view(b, n, k, ldb).T if tb == TRANSPOSE else _view(b, k, n, ldb)
        _view(c, m, n, ldc)[:] = A @ B
        return 0

    def cholesky_upper(a, n):
        """Upper factor in place (see the compiled version)."""
        try:
            u = np.linalg.cholesky(a[:n, :n].T).T     # reads the upper triangle
        except np.linalg.LinAlgError:
            return 1
        iu = np.triu_indices(n)
        a[:n, :n][iu] = u[iu]
        return 0
else:
    from numba.np.linalg import ensure_blas, ensure_lapack

    ensure_blas()
    ensure_lapack()
    _F64P = types.CPointer(types.float64)
    _xxgemm = types.ExternalFunction("numba_xxgemm", types.intc(
        types.char, types.char, types.char, types.intp, types.intp, types.intp,
        _F64P, _F64P, types.intp, _F64P, types.intp, _F64P, _F64P, types.intp))
    _xxpotrf = types.ExternalFunction("numba_xxpotrf", types.intc(
        types.char, types.char, types.intp, _F64P, types.intp))

    @jit
    def gemm(ta, tb, m, n, k, a, lda, b, ldb, c, ldc):
        """c <- op(a) op(b) in BLAS's column-major terms: c (m x n, leading dimension ldc),
        op(a) (m x k), op(b) (k x n); ta, tb NO_TRANSPOSE or TRANSPOSE. a, b, c are the
        arrays (any shape, contiguous as the leading dimensions say) whose first elements
        start the matrices. Returns BLAS's status (0: done)."""
        return _xxgemm(_DOUBLE, ta, tb, m, n, k, _ALPHA_BETA[0:].ctypes, a.ctypes, lda,
                       b.ctypes, ldb, _ALPHA_BETA[1:].ctypes, c.ctypes, ldc)

    @jit
    def cholesky_upper(a, n):
        """a[:n, :n] (row-major, C-contiguous rows of a.shape[1]) <- U with A = U^T U, U
        upper triangular, from A's upper triangle; the strict lower triangle is left as
        it was. Returns 0, or > 0 if A is not positive definite (LAPACK dpotrf's info).

        A row-major upper triangle is LAPACK's column-major lower one, and its factor L
        (A = L L^T) is U^T."""
        return _xxpotrf(_DOUBLE, _LOWER, n, a.ctypes, a.shape[1])


@jit
def matmul_into(a, b, out):
    """out <- a b for C-contiguous float64 arrays a (n, q), b (q, k), out (n, k) (the
    product's units); out must not overlap a or b. Returns BLAS's status (0: done).

    Row-major out = a b is column-major out^T = b^T a^T: dgemm on (b, a) untransposed.
    """
    n, q = a.shape
    k = b.shape[1]
    return gemm(NO_TRANSPOSE, NO_TRANSPOSE, k, n, q, b, k, a, q, out, k)
