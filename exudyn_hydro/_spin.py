"""A wait loop for handing work between threads without the operating system.

``spin(flags, idx, target, max_pauses)`` waits until ``flags[idx] >= target`` (an int64
array that another thread writes) and returns True, or returns False after
``max_pauses`` passes. It runs in numba without the interpreter lock, so the thread it
waits for can run Python meanwhile. Each pass reads the entry with a volatile load (the
compiler would otherwise read it once, before the loop, and never see the other thread's
write) and, on x86, executes ``pause``, which tells the CPU that this is a wait loop: a
hyper-threaded sibling then gets the core's resources (a pass takes ~25 ns on this
project's AMD EPYC vCPUs). Used by ``elements._threads``.
"""
import platform

from numba import types
from numba.extending import intrinsic
from llvmlite import ir

from ._jit import jit

_X86 = platform.machine().lower() in ("x86_64", "amd64", "i386", "i686", "x86")


@intrinsic
def _cpu_relax(typingctx):
    """The x86 ``pause`` instruction (nothing on other CPUs)."""
    sig = types.void()

    def codegen(context, builder, signature, args):
        if _X86:
            mod = builder.module
            fn = mod.globals.get("llvm.x86.sse2.pause")
            if fn is None:
                fn = ir.Function(mod, ir.FunctionType(ir.VoidType(), []),
                                 name="llvm.x86.sse2.pause")
            builder.call(fn, [])
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def _volatile_load(typingctx, arr, idx):
    """arr[idx] of a 1-d contiguous int64 array, read from memory every time (volatile)."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.int64 and arr.ndim == 1
            and arr.layout == "C" and isinstance(idx, types.Integer)):
        return None     # a typing error for anything else: the load below assumes it
    sig = types.int64(arr, idx)

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        ld = builder.load(builder.gep(ary.data, [args[1]]))
        ld.volatile = True
        return ld
    return sig, codegen


@jit
def spin(flags, idx, target, max_pauses):
    """True once flags[idx] >= target; False after max_pauses passes without."""
    for _ in range(max_pauses):
        if _volatile_load(flags, idx) >= target:
            return True
        _cpu_relax()
    return _volatile_load(flags, idx) >= target
