"""Dense products of the kernels by BLAS (dgemm), callable from numba kernels.

The separable preconditioner's mode transforms are small dense products (160 x 14 by
14 x 14 for a thrust film, 64 x 16 by 16 x 16 for a journal film). Written as numba loops
over rows of 14-16 values they ran near one multiply-add per cycle (16.7 us for the
thrust film's product); dgemm takes 3.0 us for it and 0.9 us for the journal film's
(scripts/bench_separable.py prints the solves they serve). The call goes through
numba's own BLAS binding (``numba_xxgemm`` of its helper library, which calls the dgemm
of scipy.linalg.cython_blas), so the kernels that use it stay cacheable and need no
numba runtime; a ctypes function pointer would make every caller uncacheable.

Results are reproducible on one machine; BLAS chooses its kernels by CPU, so across CPUs
the transforms may differ in the last bits (the solves they precondition then agree to
their tolerance, not bit for bit).
"""
import numpy as np
from numba import config, types

from .._jit import jit

#: alpha = 1, beta = 0 of dgemm (read through pointers)
_ALPHA_BETA = np.array([1.0, 0.0])
_DOUBLE = ord("d")
_NO_TRANSPOSE = ord("N")

if config.DISABLE_JIT:
    def matmul_into(a, b, out):
        """out <- a b (see the compiled version)."""
        np.dot(a, b, out=out)
        return 0
else:
    from numba.np.linalg import ensure_blas

    ensure_blas()
    _F64P = types.CPointer(types.float64)
    _xxgemm = types.ExternalFunction("numba_xxgemm", types.intc(
        types.char, types.char, types.char, types.intp, types.intp, types.intp,
        _F64P, _F64P, types.intp, _F64P, types.intp, _F64P, _F64P, types.intp))

    @jit
    def matmul_into(a, b, out):
        """out <- a b for C-contiguous float64 arrays a (n, q), b (q, k), out (n, k) (any
        units: the product's); returns BLAS's status (0: done). out must not overlap a or b.

        Row-major out = a b is column-major out^T = b^T a^T: dgemm on (b, a) untransposed.
        """
        n, q = a.shape
        k = b.shape[1]
        return _xxgemm(_DOUBLE, _NO_TRANSPOSE, _NO_TRANSPOSE, k, n, q, _ALPHA_BETA[0:].ctypes,
                       b.ctypes, k, a.ctypes, q, _ALPHA_BETA[1:].ctypes, out.ctypes, k)
