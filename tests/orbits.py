"""Shared test helpers: the grooved journal film of scripts/bench_films.py, and a film
stepped along a circular whirl orbit."""
import math

import numpy as np

import exudyn_hydro as eh

WHIRL = 1000.0      #: orbit angular speed (rad/s)
OMEGA = 2000.0      #: journal speed (rad/s)
CLEARANCE = 15e-6   #: radial clearance of grooved_film (m)


def grooved_film(model, n_circ, n_axial):
    """The benchmarks' journal film: R = L = 10 mm, c = 15 um, 0.015 Pa s, an axial
    groove at 90 deg (25 deg wide, z = -3 .. 3 mm) at 2 bar."""
    lub = eh.Lubricant.isoviscous(0.015, 850.0, alpha_b=0.085, r0=0.0, p0=1e5, T0=353.15)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=CLEARANCE)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    return eh.JournalFilm(geo, lub, n_circ=n_circ, n_axial=n_axial, cavitation=model,
                          supply=(groove,))


def orbit_steps(film, step, n, clearance=CLEARANCE, ratio=0.5):
    """Yield (kin, dt) for n time steps of a centred circular orbit (radius ``ratio`` x
    ``clearance``, m) that advances ``step`` rad per step; ``kin`` is one array, updated
    in place."""
    e = ratio * clearance
    dt = step / WHIRL
    kin = film.kinematics(omega_journal=OMEGA)
    for k in range(n):
        a = WHIRL * k * dt
        kin[0], kin[1] = e * math.cos(a), e * math.sin(a)
        kin[4], kin[5] = -e * WHIRL * math.sin(a), e * WHIRL * math.cos(a)
        yield kin, dt


def whirl_orbit(film, step, n, clearance=CLEARANCE, ratio=0.5):
    """Solve and commit ``film`` at n time steps of a centred circular orbit (radius
    ``ratio`` x ``clearance``, m) that advances ``step`` rad per step; returns the
    iterations per solve and the raw output vectors, each as an array."""
    its, outs = [], []
    for kin, dt in orbit_steps(film, step, n, clearance, ratio):
        out = film.solve_kin(kin, dt)
        its.append(out[10])
        outs.append(out.copy())
        film.commit()
    return np.array(its), np.array(outs)
