"""The one place that sets the numba options of every kernel.

Set the environment variable ``NUMBA_DISABLE_JIT=1`` to run all kernels as plain Python
(debugging, coverage); nothing else in the package needs to change.
"""
import numba
from numba import njit

#: Options shared by every kernel: cached to disk so that a second process does not
#: recompile; no fastmath so that results are reproducible across CPUs; and no numba
#: runtime (``_nrt=False``). Kernels work on arrays the caller owns, so they need no
#: reference counting -- which otherwise costs ~150 ns on every call of a per-cell helper
#: that takes a dozen arrays (measured: 160 us vs 6 us for one residual pass on 64x16).
#: A kernel that tried to allocate would fail to compile: the rule "no allocation in the
#: per-step path" is enforced by the compiler. ``error_model="numpy"``: a division by zero
#: gives inf/NaN instead of raising (kernels guard their divisions, and every solver checks
#: its result for convergence), which saves the per-division exception branch.
JIT_OPTIONS = dict(cache=True, fastmath=False, nogil=True, _nrt=False, error_model="numpy")


def jit(fn):
    """Compile ``fn`` with the package's numba options."""
    return njit(**JIT_OPTIONS)(fn)


def jit_inline(fn):
    """Compile ``fn`` with the package's options, inlined into its callers (numba IR), so
    that it is compiled with them (with the SLP vectoriser in a ``jit_slp`` caller) and
    costs no call: a call passes every array as seven arguments."""
    return njit(inline="always", **JIT_OPTIONS)(fn)


def jit_slp(*signatures):
    """Compile ``fn`` now, for ``signatures`` only, with LLVM's SLP vectoriser on.

    numba turns the SLP vectoriser off for all code since it miscompiled some (numba
    #8705, #8852); this switches it on for the few kernels that are written for it (the
    direct solver's block elimination and chord step, whose 16-wide block products,
    direct._gemv16, sixteen named sums over a matrix row, are 2-3 times faster with it)
    and leaves every other compilation as numba's default. Tests compare these kernels'
    products with the same sums in plain Python, bit for bit, and their solves with
    dense ones.
    """
    def deco(fn):
        # numba reads the switch whenever it builds an LLVM pass pipeline (checked with
        # numba 0.68); one that does not compiles these kernels correctly, only slower
        old = getattr(numba.config, "SLP_VECTORIZE", 0)
        numba.config.SLP_VECTORIZE = 1
        try:
            return njit(list(signatures), **JIT_OPTIONS)(fn)
        finally:
            numba.config.SLP_VECTORIZE = old
    return deco
