"""The mass balance on demand (FilmHistory.flows_on_demand) equals the one every solve forms.

A film with ``flows_on_demand`` skips the balance in converged solves and forms it when
``result()`` asks, from the fields the solve left (for a mass-conserving model, before a
commit overwrites the accepted fraction its storage term reads). The arithmetic is the
same, so every flow, the balance error and the residual must equal those of a twin film
that forms them in every solve, bit for bit, whether asked for before or after the commit.
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm

FLOW_FIELDS = ("flow_edges", "flow_supply", "storage_rate", "balance_error", "residual",
               "force", "moment", "iterations")


def _journal(model):
    lub = eh.Lubricant.isoviscous(0.01, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=20e-6)
    groove = eh.AxialGroove(angle=math.pi / 2, width=math.radians(25), pressure=2e5,
                            z_start=-0.003, z_end=0.003)
    return eh.JournalFilm(geo, lub, n_circ=32, n_axial=8, cavitation=model,
                          supply=(groove,))


def _journal_kin(film, k):
    a = 0.3 * k
    e = 10e-6
    return film.kinematics(ex=e * math.cos(a), ey=e * math.sin(a), vx=-3e-3 * math.sin(a),
                           vy=3e-3 * math.cos(a), phi_x=1e-4, omega_journal=1500.0)


def _thrust(model):
    deg = math.radians
    tg = ThrustPadGeometry(8, 6e-3, 12e-3, deg(9), 100e-6, deg(27), 20e-6, deg(9),
                           feed_width=deg(4.5), feed_radii=(6e-3, 8e-3))
    return ThrustFilm(tg, eh.DEFAULT_OIL, n_phi=12, n_r=5, clearance=15e-6,
                      cavitation=model)


def _thrust_kin(film, k):
    a = 0.3 * k
    return film.kinematics(z=15e-6 + 1e-6 * math.sin(a), tilt_x=2e-4 * math.cos(a),
                           tilt_y=2e-4 * math.sin(a), vz=1e-3 * math.cos(a),
                           omega_runner=1500.0)


def _same(r_eager, r_lazy):
    for name in FLOW_FIELDS:
        a, b = np.asarray(getattr(r_eager, name)), np.asarray(getattr(r_lazy, name))
        assert np.array_equal(a, b), (name, a, b)


@pytest.mark.parametrize("kind", ["journal", "thrust"])
@pytest.mark.parametrize("model", ["half-sommerfeld", "two-phase"])
def test_balance_on_demand_equals_the_balance_of_every_solve(kind, model):
    make, kin_of = (_journal, _journal_kin) if kind == "journal" else (_thrust, _thrust_kin)
    eager, lazy = make(model), make(model)
    lazy.flows_on_demand = True
    assert lazy.flows_on_demand and not eager.flows_on_demand
    dt = 1e-4
    for k in range(6):
        for trial in range(2):      # two solves per step, as Newton makes
            kin = kin_of(eager, k + 0.01 * trial)
            eager.solve_kin(kin, dt)
            lazy.solve_kin(kin.copy(), dt)
            if trial == 0 and k % 2 == 0:
                # asked before the commit (the balance of this solve, then of the next)
                _same(eager.result(), lazy.result())
        assert eager.out[eager._OUT_STATUS] == 1.0
        if k % 2 == 0:
            _same(eager.result(), lazy.result())
        eager.commit()
        lazy.commit()
        if k == 3:
            # a restored state replaces the accepted fields again: the balance the commit
            # left pending still reads the fraction field its solve was made against
            for f in (eager, lazy):
                f.set_state(f.get_state())
        if k % 2 == 1:
            # asked after the commit: still the committed solve's balance
            _same(eager.result(), lazy.result())
    # the balance closes (a check that it is formed at all, not left at zero)
    r = lazy.result()
    flows = np.abs(np.concatenate([r.flow_edges, r.flow_supply])).max()
    assert flows > 0.0
    assert abs(r.balance_error) < 1e-6 * flows


def test_bearing_elements_solve_their_films_with_the_balance_on_demand():
    import exudyn as exu
    from exudyn_hydro.rotor import Rotor, ShaftSection, ConstantSpeed
    from exudyn_hydro.elements import CreateRotor, CreateJournalBearing
    rot = Rotor.uniform(0.2, 2, ShaftSection(outer_diameter=0.02))
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rot, ConstantSpeed(500.0))
    film = _journal("half-sommerfeld")
    assert not film.flows_on_demand
    CreateJournalBearing(mbs, it, 0, film)
    assert film.flows_on_demand
