"""Shared test helper: a flexible Jeffcott rotor on two two-phase journal films.

Shaft 0.2 m x 20 mm in two elements, a 3 kg disk at the middle node, journal films at
both end nodes (r = 10 mm, L = 10 mm, c = 20 um, eta 5 mPa s), an axial spring at the
disk, constant speed, gravity -y.
"""
import numpy as np
import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, ShaftSection, ConstantSpeed, Unbalance
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing, CreateJournalBearing

LUB = eh.Lubricant.isoviscous(0.005, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=20e-6)
OMEGA = 600.0       #: rad/s


def rotor(unbalance=0.0):
    """The Rotor, with ``unbalance`` (kg m) at the disk."""
    return Rotor.uniform(0.2, 2, ShaftSection(outer_diameter=0.02),
                         disks=(Disk(1, 3.0, 2e-3, 1e-3),),
                         unbalances=(Unbalance(1, unbalance),) if unbalance else ())


def film(grid=(32, 8), direct=False):
    """A two-phase film; ``direct`` True: solved by direct Newton (kernels/direct.py)
    instead of the line sweeps and multigrid."""
    f = eh.JournalFilm(GEO, LUB, n_circ=grid[0], n_axial=grid[1], cavitation="two-phase")
    f.direct = direct
    return f


def station_offsets(ex, ey):
    """Initial coordinates with every station at (ex, ey) (m)."""
    q0 = np.zeros(15)
    for n in range(3):
        q0[5 * n], q0[5 * n + 1] = ex, ey
    return q0


def build(q0, unbalance=0.0, grid=(32, 8), direct=False):
    """(SC, mbs, rotor items, [bearing of station 0, of station 2]), assembled."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rotor(unbalance), ConstantSpeed(OMEGA), gravity=[0, -9.81, 0],
                     initialCoordinates=q0)
    CreateLinearBearing(mbs, it, 1, stiffness=0.0, axialStiffness=1e6)
    bs = [CreateJournalBearing(mbs, it, s, film(grid, direct), name=f"b{s}")["bearing"]
          for s in (0, 2)]
    mbs.Assemble()
    return SC, mbs, it, bs
