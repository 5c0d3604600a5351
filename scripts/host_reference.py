"""Host speed reference for the benchmarks: a fixed kernel that does not change with the package.

The machines this project runs on are shared: the same code has run 2-2.5 times slower on
one host than on another, and by 2x between back-to-back runs on the same one (its two
vCPUs share one core). The benchmarks print this reference before and after their timed
runs, so that a time can be read against the state of the host it was measured on:

    python scripts/host_reference.py [--repeat 200]

The kernel is 20 red-black Gauss-Seidel sweeps of a five-point, periodic-in-i Poisson
problem on a 64 x 16 grid with open edges (the film grids' shape and memory pattern: one
division-free stencil pass per cell and sweep). It is a reference, not a film solve.
"""
import argparse
import time

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _sweeps(p, b, n_sweeps):
    n1, n2 = p.shape
    for _ in range(n_sweeps):
        for colour in range(2):
            for i in range(n1):
                im = i - 1 if i > 0 else n1 - 1
                ip = i + 1 if i < n1 - 1 else 0
                for j in range((i + colour) % 2, n2, 2):
                    lo = p[i, j - 1] if j > 0 else 0.0
                    hi = p[i, j + 1] if j < n2 - 1 else 0.0
                    p[i, j] = 0.25 * (b[i, j] + p[im, j] + p[ip, j] + lo + hi)
    return p[0, 0]


def reference_us(repeat=200):
    """(min, median) wall time (us) of the reference kernel over ``repeat`` calls."""
    p = np.zeros((64, 16))
    b = np.ones((64, 16))
    _sweeps(p, b, 1)
    t = np.empty(repeat)
    for k in range(repeat):
        p[:] = 0.0
        t0 = time.perf_counter()
        _sweeps(p, b, 20)
        t[k] = time.perf_counter() - t0
    return float(t.min() * 1e6), float(np.median(t) * 1e6)


def line(repeat=200):
    """One printable line with the reference times."""
    lo, med = reference_us(repeat)
    return f"host reference (scripts/host_reference.py): min {lo:.1f} us, median {med:.1f} us"


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    print(line(ap.parse_args().repeat))
