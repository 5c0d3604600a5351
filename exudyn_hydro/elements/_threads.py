"""Evaluate the bearing hooks of one user-function call on several threads.

The film kernels are numba functions compiled with ``nogil=True``: while one runs, the
interpreter is free, so the films of one rotor (four journal films and a thrust bearing on
a semi-floating-ring turbocharger) can be solved concurrently. Only hooks registered as
thread-safe are split; each owns its film workspace, so the results are the same bit for
bit as on one thread, whatever the split. Other hooks run on the calling thread, in
registration order.

Measured on the 2-vCPU machines of this project (``scripts/bench_bearings.py --threads``):
the two vCPUs share one core's floating-point units (an L1-resident SIMD loop runs 1.25x
faster on two threads, a latency-bound one 1.7x), and two concurrent film solves each take
~1.5x as long as one alone; the Jeffcott bench ran 4.5 -> 3.0 ms per step (median;
mean 4.5 -> 3.5), the semi-floating-ring bench anywhere from 0.8x to 1.15x. Hence the
default of one thread; on machines with real cores set ``RotorModel.hooks.threads`` or the
environment variable ``EXUDYN_HYDRO_THREADS``.
"""
from __future__ import annotations

import numbers
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

#: Threads that evaluate thread-safe hooks (the calling one included) unless
#: ``EXUDYN_HYDRO_THREADS`` says otherwise.
DEFAULT_THREADS = 1

_pool = None
_pool_size = 0
_pool_lock = threading.Lock()


def _check_threads(n, name="threads"):
    """n as an int in [1, cores] (n may be a digit string, from the environment)."""
    cores = os.cpu_count() or 1
    if isinstance(n, str):
        k = int(n) if n.strip().isdigit() else 0
    elif isinstance(n, numbers.Integral) and not isinstance(n, bool):
        k = int(n)
    else:
        k = 0
    if not 1 <= k <= cores:
        raise ValueError(f"{name} must be an integer in [1, {cores}] (the cores), got {n!r}")
    return k


def default_threads():
    """Hook threads from ``EXUDYN_HYDRO_THREADS``, else DEFAULT_THREADS."""
    v = os.environ.get("EXUDYN_HYDRO_THREADS")
    if v is None:
        return DEFAULT_THREADS
    return _check_threads(v, "EXUDYN_HYDRO_THREADS")


def _workers(n):
    """The shared pool, with at least n workers."""
    global _pool, _pool_size
    with _pool_lock:
        if _pool_size < n:
            if _pool is not None:
                _pool.shutdown(wait=True)
            _pool = ThreadPoolExecutor(max_workers=n, thread_name_prefix="exudyn_hydro")
            _pool_size = n
        return _pool


class HookRunner:
    """Calls a list of hooks with the same arguments; the thread-safe ones are split over
    ``threads`` threads by their measured cost (s, smoothed), the rest run on the calling
    thread."""

    def __init__(self, threads=None):
        self.threads = default_threads() if threads is None else threads
        self._cost = []

    @property
    def threads(self):
        """Threads that solve thread-safe hooks, the calling one included (1: all on it)."""
        return self._threads

    @threads.setter
    def threads(self, n):
        self._threads = _check_threads(n)

    def run(self, hooks, safe, *args):
        """[hook(*args) for hook in hooks]; ``safe[k]``: hook k may run on a worker."""
        n = len(hooks)
        while len(self._cost) < n:
            self._cost.append(0.0)
        out = [None] * n
        n_safe = sum(1 for s in safe if s)
        nt = min(self._threads, n_safe)
        if nt < 2:
            for k in range(n):
                out[k] = hooks[k](*args)
            return out
        cost = self._cost
        # greedy split of the thread-safe hooks, costliest first, onto the lightest thread
        bins = [[] for _ in range(nt)]
        load = [0.0] * nt
        for k in sorted((k for k in range(n) if safe[k]), key=lambda k: -cost[k]):
            b = load.index(min(load))
            bins[b].append(k)
            load[b] += cost[k]

        def work(ks):
            for k in ks:
                t0 = time.perf_counter()
                out[k] = hooks[k](*args)
                dt = time.perf_counter() - t0
                cost[k] = dt if cost[k] == 0.0 else 0.7 * cost[k] + 0.3 * dt

        pool = _workers(nt - 1)
        futures = [pool.submit(work, ks) for ks in bins[1:]]
        try:
            work(bins[0])
            for k in range(n):
                if not safe[k]:
                    out[k] = hooks[k](*args)
        finally:
            for f in futures:
                f.result()      # waits; re-raises a worker's exception
        return out
