"""kernels/blas.py: the BLAS / LAPACK calls of the kernels against numpy's linear algebra."""
import numpy as np
import pytest

from exudyn_hydro.kernels.blas import (matmul_into, gemm, cholesky_upper, NO_TRANSPOSE,
                                       TRANSPOSE)


@pytest.mark.parametrize("n, q, k", [(160, 14, 14), (64, 16, 16), (3, 1, 5), (7, 5, 2)])
def test_matmul_into_is_the_matrix_product(n, q, k):
    rng = np.random.default_rng(n + q + k)
    a, b = rng.standard_normal((n, q)), rng.standard_normal((q, k))
    out = np.full((n, k), np.nan)
    assert matmul_into(a, b, out) == 0
    np.testing.assert_allclose(out, a @ b, rtol=1e-13, atol=1e-13)


def test_gemm_fills_a_column_block_of_a_row_major_matrix():
    # the separable factor's use: C[:, d0:d1] = U P_m^T for a row-major C, through the
    # column-major view C[:, d0:d1]^T = P_m U^T with leading dimension C.shape[1]
    rng = np.random.default_rng(1)
    ns, nm, d0, d1 = 9, 4, 3, 7
    P = rng.standard_normal((ns, nm))
    U = rng.standard_normal((ns, nm))
    C = np.zeros((ns, ns))
    assert gemm(TRANSPOSE, NO_TRANSPOSE, d1 - d0, ns, nm, P[d0], nm, U, nm, C[0, d0:],
                ns) == 0
    expect = np.zeros((ns, ns))
    expect[:, d0:d1] = U @ P[d0:d1].T
    np.testing.assert_allclose(C, expect, rtol=1e-13, atol=1e-13)


def test_cholesky_upper_factors_from_the_upper_triangle_and_keeps_the_lower_one():
    rng = np.random.default_rng(2)
    n = 12
    B = rng.standard_normal((n, n))
    A = B @ B.T + n * np.eye(n)
    a = np.zeros((n + 3, n))          # extra rows, as the scratch rows of chol
    a[:n] = np.triu(A)
    a[:n][np.tril_indices(n, -1)] = 7.0      # must survive
    assert cholesky_upper(a, n) == 0
    U = np.triu(a[:n])
    np.testing.assert_allclose(U.T @ U, A, rtol=1e-12)
    assert np.all(a[:n][np.tril_indices(n, -1)] == 7.0)
    assert np.all(np.diag(U) > 0)


def test_cholesky_upper_reports_an_indefinite_matrix():
    a = np.array([[1.0, 2.0], [0.0, 1.0]])    # upper triangle of [[1, 2], [2, 1]]
    assert cholesky_upper(a, 2) > 0
