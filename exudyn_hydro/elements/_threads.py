"""Evaluate the bearing hooks of one user-function call on several threads.

The film kernels are numba functions compiled with ``nogil=True``: while one runs, the
interpreter is free, so the films of one rotor (four journal films and a thrust bearing on
a semi-floating-ring turbocharger) can be solved concurrently. Only hooks registered as
thread-safe are shared out; each owns its film workspace, so the results are the same bit
for bit as on one thread, whatever thread solves which. Other hooks run on the calling
thread, in registration order.

The hand-over decides whether a second thread pays: a call of the rotor's force function
solves its films in 0.1-1 ms, two or three times per time step. A ``concurrent.futures``
pool wakes its sleeping worker through the kernel on every call, and the caller sleeps in
turn until the result is there; on this project's 2-vCPU virtual machines that cost 45-57
us per call (two 23 us numba kernels on two threads: 80 us, against 47 us on one), which
ate the smaller rotors' gain (Jeffcott bench, two films: slower on two threads). Here a
worker stays awake between calls instead: it waits for its next job in a numba loop that
releases the interpreter (``exudyn_hydro._spin``), the caller waits for the workers the
same way, and a job is handed over by writing a sequence number into a shared array:
~7 us a call (the same kernels: 29 us); two 64x16 journal-film solves ran in 636 us
concurrently against 1228 us one after the other. The threads take the hooks one by one
from a common queue, costliest first (by their smoothed times), so that a thread the host
slows down solves fewer of them. A worker that finds no job for ``SPIN_PAUSES`` passes
(~0.5 ms) sleeps on a condition variable, so that threads do not spin between runs; the
next call wakes it the slow way. Two guards keep a host that cannot give the run two
CPUs from paying for them: light calls stay on one thread (PARALLEL_MIN_WORK), and
workers that start late send the calls back to one thread for a while (LATE_START).
"""
from __future__ import annotations

import atexit
import collections
import numbers
import os
import threading
import time

import numpy as np

from .._spin import spin

#: Threads that evaluate thread-safe hooks (the calling one included) unless
#: ``EXUDYN_HYDRO_THREADS`` says otherwise, at most the CPUs the process may use. Two:
#: measured on 2-vCPU machines only (scripts/bench_bearings.py, README "Session 22");
#: set ``RotorModel.hooks.threads`` for more on larger ones, and 1 for processes that
#: share the CPUs with others (parallel parameter studies: each worker thread waits for
#: its jobs awake, see the module docstring).
DEFAULT_THREADS = 2
#: Passes of a waiting thread's loop (``_spin.spin``, ~25 ns each here) before a worker
#: sleeps, or the caller checks for a worker that died: ~0.5 ms, longer than the gaps
#: between the force calls of a time step (Exudyn's Newton update, the post-step
#: commits), short enough that a worker does not spin long after a lone Jacobian call
#: (a spinning vCPU slows its sibling when the two share a core).
SPIN_PAUSES = 20000
#: A worker that was waiting awake and starts its job more than LATE_START (s) after it
#: was posted was kept off its CPU: other work has the host's CPUs (healthy hand-overs
#: here: median 35 us, 99 % below 80 us, 0.07 % over 1 ms; with one busy process beside
#: the run 22-40 % took over 1 ms, and the ring's step rose from 2.4 ms on one thread to
#: 4.2-4.8 ms on two). When LATE_LIMIT of the last LATE_WINDOW shared calls had such a
#: start, the runner solves its hooks on the calling thread for the next LATE_BACKOFF
#: calls (doubled each time it happens again, up to LATE_BACKOFF_MAX; reset after a
#: window without one), then shares them again. (At 0.5 ms and two calls it also fell
#: back in spells of a merely slow host, where two threads still gained: ring 2193-2269
#: against 2387-2429 us.)
LATE_START = 1e-3
LATE_WINDOW = 32
LATE_LIMIT = 3
LATE_BACKOFF = 2000
LATE_BACKOFF_MAX = 64000
#: Smallest time (s) of a call's hooks on one thread for which the call is shared. On
#: this project's 2-vCPU hosts two threads sometimes run at about half speed each for
#: minutes (interleaved runs of scripts/bench_bearings.py: the half-Sommerfeld ring,
#: ~0.3 ms of film work a call, 1128-1182 against 892-894 us a step on one thread, in
#: other runs 752-816 us), while the two-phase ring, ~0.8 ms a call, gained in every run
#: (mean 1671-2211 against 2368-2429 us). Lighter calls stay on one thread; a Jacobian's,
#: 2-3 ms, are shared. The time is taken from calls made on one thread only (a shared
#: call's hooks take longer when the vCPUs slow each other down, which kept a light list
#: shared): every PROBE_EVERY-th call of a shared list is made on one thread to renew
#: it, and the times are averaged with weight 1/2 each, so that a heavy start (the first
#: steps after a release) is forgotten in a few renewals.
PARALLEL_MIN_WORK = 5e-4
PROBE_EVERY = 16

_pool = []                  # the process's workers, shared by all runners
_pool_lock = threading.Lock()
#: held while a run uses the workers: a second run at the same time (another rotor
#: solved on another thread) solves its hooks on its own thread instead
_run_lock = threading.Lock()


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


def usable_cpus():
    """CPUs this process may run on (its affinity mask where the platform has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def default_threads():
    """Hook threads from ``EXUDYN_HYDRO_THREADS``, else DEFAULT_THREADS capped at
    ``usable_cpus()``."""
    v = os.environ.get("EXUDYN_HYDRO_THREADS")
    if v is None:
        return max(1, min(DEFAULT_THREADS, usable_cpus()))
    return _check_threads(v, "EXUDYN_HYDRO_THREADS")


class _Worker:
    """One thread that runs the jobs handed to it: ``post(fn)`` then ``wait()``.

    flags[0]: the last job posted, flags[1]: the last job finished (sequence numbers).
    The worker waits for a job in the numba wait loop, then asleep on ``_cv``; ``post``
    notifies it when it sleeps. (The worker sets ``_asleep`` before it reads flags[0]
    under the lock, the poster writes flags[0] before it reads ``_asleep``: one of the
    two sees the other's write, so no job is missed.)"""

    def __init__(self):
        self.flags = np.zeros(2, np.int64)
        self._job = None
        self._error = None
        self._asleep = False
        self._stop = False
        self._cv = threading.Condition()
        spin(self.flags, 0, 0, 1)       # compiled (or loaded) here, not inside a step
        self.posted = self.started = 0.0
        self.woken = False
        self._thread = threading.Thread(target=self._loop, name="exudyn_hydro-hooks",
                                        daemon=True)
        self._thread.start()

    def _loop(self):
        flags = self.flags
        seen = 0
        while True:
            target = seen + 1
            if not spin(flags, 0, target, SPIN_PAUSES):
                with self._cv:
                    self._asleep = True
                    while flags[0] < target and not self._stop:
                        self._cv.wait()
                    self._asleep = False
            if self._stop:
                return
            seen = target
            self.started = time.perf_counter()
            try:
                self._job()
            except BaseException as e:      # re-raised on the caller's thread
                self._error = e
            finally:
                self._job = None
                flags[1] = target

    def post(self, fn):
        self.posted = time.perf_counter()
        self._error = None
        self._job = fn
        self.flags[0] += 1
        #: the worker slept and had to be woken (a slow start, but not a busy host's)
        self.woken = self._asleep
        if self.woken:
            with self._cv:
                self._cv.notify()

    def wait(self):
        """Until the posted job is done; re-raises its exception."""
        flags = self.flags
        target = flags[0]
        while not spin(flags, 1, target, SPIN_PAUSES):
            if not self._thread.is_alive():
                raise RuntimeError("exudyn_hydro: a hook thread ended unexpectedly")
        err, self._error = self._error, None
        if err is not None:
            raise err

    def stop(self):
        with self._cv:
            self._stop = True
            self.flags[0] += 1          # ends a wait loop at once
            self._cv.notify()
        self._thread.join(timeout=1.0)


def _workers(n):
    """n started workers (shared by all runners of the process)."""
    with _pool_lock:
        while len(_pool) < n:
            _pool.append(_Worker())
        return _pool[:n]


def _forget_workers():
    # a forked child has none of the parent's threads: it starts its own when it needs them
    global _run_lock, _pool_lock
    del _pool[:]
    _run_lock = threading.Lock()
    _pool_lock = threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_workers)


@atexit.register
def _stop_workers():
    # stop the wait loops before the interpreter frees what they read
    with _pool_lock:
        for w in _pool:
            w.stop()
        del _pool[:]


class HookRunner:
    """Calls a list of hooks with the same arguments; the thread-safe ones are shared out
    over ``threads`` threads from a queue ordered by their measured cost (s, smoothed),
    the rest run on the calling thread.

    A call goes to the workers only when its list's hooks took ``min_work`` (s, smoothed
    total, measured on one thread; PARALLEL_MIN_WORK) or more: lighter calls do not gain
    enough to risk a host whose two vCPUs slow each other down (see PARALLEL_MIN_WORK).
    Lists are told apart by identity (the rotor's force hooks and its Jacobian hooks)."""

    def __init__(self, threads=None, min_work=None):
        self.threads = default_threads() if threads is None else threads
        self.min_work = PARALLEL_MIN_WORK if min_work is None else float(min_work)
        # id(hooks) -> [hook costs (s), total per call on one thread (s), shared calls
        # since the last call on one thread]
        self._lists = {}
        self._late = collections.deque(maxlen=LATE_WINDOW)   # 1: a call with a late start
        self._serial_left = 0       # calls left on the calling thread (see LATE_START)
        self._backoff = LATE_BACKOFF
        #: shared calls, and calls solved on the calling thread because workers started
        #: late (LATE_START), since the runner was made
        self.threaded_calls = 0
        self.fallback_calls = 0
        #: True while a call's hooks run on several threads
        self.sharing = False

    @property
    def threads(self):
        """Threads that solve thread-safe hooks, the calling one included (1: all on it)."""
        return self._threads

    @threads.setter
    def threads(self, n):
        self._threads = _check_threads(n)

    def _entry(self, hooks):
        e = self._lists.get(id(hooks))
        if e is None or len(e[0]) != len(hooks):
            if len(self._lists) > 64:       # lists made per call: forget the old ones
                self._lists.clear()
            e = self._lists[id(hooks)] = [[0.0] * len(hooks), 0.0, 0]
        return e

    def wants_threads(self, hooks):
        """True if the next call of ``hooks`` goes to the workers (else: call them on this
        thread through ``serial``, which times the call)."""
        if self._threads < 2:
            return False
        if self._serial_left > 0:
            self._serial_left -= 1
            self.fallback_calls += 1
            return False
        e = self._entry(hooks)
        if e[1] < self.min_work:
            return False
        if e[2] >= PROBE_EVERY:             # renew the one-thread time now and then
            e[2] = 0
            return False
        e[2] += 1
        return True

    def serial(self, hooks, fn, *args):
        """fn(*args), the call of ``hooks`` on this thread: timed for ``wants_threads``
        when the runner has workers to choose (the one-thread time of the list)."""
        if self._threads < 2:
            return fn(*args)
        t0 = time.perf_counter()
        out = fn(*args)
        seconds = time.perf_counter() - t0
        e = self._entry(hooks)
        e[1] = seconds if e[1] == 0.0 else 0.5 * (e[1] + seconds)
        return out

    def run(self, hooks, safe, *args):
        """[hook(*args) for hook in hooks]; ``safe[k]``: hook k may run on a worker."""
        if not self.wants_threads(hooks):
            return self.serial(hooks, lambda: [hook(*args) for hook in hooks])
        return self.run_threaded(hooks, safe, *args)

    def run_threaded(self, hooks, safe, *args):
        """``run`` on the workers, whatever ``wants_threads`` says (still on this thread
        if fewer than two hooks are thread-safe or another rotor's run holds the
        workers)."""
        n = len(hooks)
        out = [None] * n
        nt = min(self._threads, sum(1 for s in safe if s))
        if nt < 2 or not _run_lock.acquire(blocking=False):
            for k in range(n):
                out[k] = hooks[k](*args)
            return out
        lock = _run_lock
        self.sharing = True
        try:
            return self._shared(hooks, safe, args, out, nt)
        finally:
            self.sharing = False
            lock.release()

    def _shared(self, hooks, safe, args, out, nt):
        n = len(hooks)
        entry = self._entry(hooks)
        cost = entry[0]
        # a common queue, costliest first: each thread takes the next hook when it is free
        queue = collections.deque(sorted((k for k in range(n) if safe[k]),
                                         key=lambda k: -cost[k]))

        def work():
            while True:
                try:
                    k = queue.popleft()     # atomic: no two threads get the same hook
                except IndexError:
                    return
                t0 = time.perf_counter()
                out[k] = hooks[k](*args)
                dt = time.perf_counter() - t0
                cost[k] = dt if cost[k] == 0.0 else 0.7 * cost[k] + 0.3 * dt

        workers = _workers(nt - 1)
        for w in workers:
            w.post(work)
        errors = []
        try:
            work()
            for k in range(n):
                if not safe[k]:
                    out[k] = hooks[k](*args)
        except BaseException:
            queue.clear()           # the workers stop after their current hook
            raise
        finally:
            for w in workers:       # waits for every worker, then re-raises
                try:
                    w.wait()
                except BaseException as e:
                    errors.append(e)
        if errors:
            raise errors[0]
        self.threaded_calls += 1
        # a worker woken from its sleep starts late anyway (the kernel wakes its vCPU):
        # only one that was waiting awake and still started late was kept off a CPU
        late = any(w.started - w.posted > LATE_START and not w.woken for w in workers)
        self._late.append(1 if late else 0)
        if late and sum(self._late) >= LATE_LIMIT:
            self._serial_left = self._backoff
            self._backoff = min(2 * self._backoff, LATE_BACKOFF_MAX)
            self._late.clear()
        elif len(self._late) == LATE_WINDOW and not any(self._late):
            self._backoff = LATE_BACKOFF    # a healthy spell: the next back-off is short
        return out
