"""Shared test helper: a journal film stepped along a circular whirl orbit."""
import math

import numpy as np

WHIRL = 1000.0      #: orbit angular speed (rad/s)
OMEGA = 2000.0      #: journal speed (rad/s)


def whirl_orbit(film, step, n, clearance=15e-6, ratio=0.5):
    """Solve and commit ``film`` at n time steps of a centred circular orbit (radius
    ``ratio`` x ``clearance``, m) that advances ``step`` rad per step; returns the
    iterations per solve and the raw output vectors, each as an array."""
    e = ratio * clearance
    dt = step / WHIRL
    kin = film.kinematics(omega_journal=OMEGA)
    its, outs = [], []
    for k in range(n):
        a = WHIRL * k * dt
        kin[0], kin[1] = e * math.cos(a), e * math.sin(a)
        kin[4], kin[5] = -e * WHIRL * math.sin(a), e * WHIRL * math.cos(a)
        out = film.solve_kin(kin, dt)
        its.append(out[10])
        outs.append(out.copy())
        film.commit()
    return np.array(its), np.array(outs)
