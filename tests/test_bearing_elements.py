"""Film bearing elements in Exudyn against independent references.

References:

* static equilibrium of a rigid rotor on two identical journal films placed symmetrically
  about its centre: each film carries half the weight, so each journal sits where
  ``operating_point(film, speed, load=W/2)`` (scipy root on the film alone) puts it;
* a Jeffcott-like rotor (flexible shaft, disk in the middle, two-phase films) released
  near its equilibrium settles onto the same point;
* full-floating ring, concentric: Petroff torques T_i = 2 pi eta R_i^3 L_i (Omega - w)/c_i
  on the ring from the inner film and T_o = -2 pi eta R_o^3 L_o w / c_o from the outer film
  balance at w / Omega = 1 / (1 + R_o^3 L_o c_i / (R_i^3 L_i c_o));
* thrust bearing: a displaced/tilted runner feels a restoring force/moment; its tilt
  stiffness raises the rotor's conical natural frequency (eigenvalues of Exudyn's
  linearised system, which includes the elements' Jacobians);
* the elements' finite-difference Jacobian against Exudyn's own numerical differentiation
  of the whole object (object without ``jacobianUserFunction``).

Small grids (32 x 8 journal, 12 x 4 thrust pads) keep the module well under two minutes.
"""
import math

import numpy as np
import pytest
import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm, DoubleActingThrustBearing
from exudyn_hydro.rotor import Rotor, Disk, ShaftSection, ConstantSpeed
from exudyn_hydro.elements import (CreateRotor, CreateLinearBearing, CreateJournalBearing,
                                   CreateSemiFloatingRingBearing,
                                   CreateFullFloatingRingBearing, CreateThrustBearing,
                                   CreateBearingBody, RotorSimulationSettings, SolveRotor,
                                   AddStepFunction, GetBearings)

deg = math.radians
LUB = eh.Lubricant.isoviscous(0.005, 850.0)
C_J = 20e-6
GEO = eh.JournalGeometry(radius=0.01, length=0.01, clearance=C_J)
G = 9.81


def journal_film(cavitation="reynolds", geo=GEO, lub=LUB, **kw):
    return eh.JournalFilm(geo, lub, n_circ=32, n_axial=8, cavitation=cavitation, **kw)


def thrust_film():
    g = ThrustPadGeometry(8, 6e-3, 12e-3, deg(9), 100e-6, deg(27), 20e-6, deg(9),
                          feed_width=deg(4.5), feed_radii=(6e-3, 8e-3))
    return ThrustFilm(g, eh.DEFAULT_OIL, n_phi=12, n_r=4, clearance=15e-6)


def static_settings(end=0.01, step=1e-4):
    s = RotorSimulationSettings(end, step)
    s.staticSolver.newton.relativeTolerance = 1e-8
    s.staticSolver.newton.absoluteTolerance = 1e-8
    s.staticSolver.useLoadFactor = False
    s.staticSolver.numberOfLoadSteps = 1
    return s


def rigid_rotor(mbs, mass, speed, q0=None, gravity=(0.0, -G, 0.0), Id=1e-3, Ip=1e-3):
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, mass, Ip, Id),))
    return CreateRotor(mbs, rot, ConstantSpeed(speed), gravity=list(gravity),
                       initialCoordinates=q0)


# ----------------------------------------------------------------------------- journal
def test_rigid_rotor_static_equilibrium_equals_operating_point():
    m, om, a = 4.0, 100.0, 0.02
    op = eh.operating_point(journal_film(), om, load=m * G / 2, coefficients=False)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, m, om, q0=[0.0, -0.6 * C_J, 0.0, 0.0, 0.0])   # journals low
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6)
    b1 = CreateJournalBearing(mbs, it, 0, journal_film(), axialOffset=-a, name="left")
    b2 = CreateJournalBearing(mbs, it, 0, journal_film(), axialOffset=+a, name="right")
    mbs.Assemble()
    assert mbs.SolveStatic(static_settings())
    q, _ = it["model"].coordinates()
    for b in (b1, b2):
        o = b["bearing"].outputs()
        assert abs(o["ex"] - op.ex) < 2e-3 * C_J
        assert abs(o["ey"] - op.ey) < 2e-3 * C_J
        assert abs(o["eccentricity"] - op.eccentricity) < 2e-3
        assert o["Fy"] == pytest.approx(m * G / 2, rel=1e-5)
    assert abs(q[2]) < 1e-9 and abs(q[3]) < 1e-9    # symmetric: no tilt
    assert len(GetBearings(mbs)) == 2


def test_jeffcott_two_phase_settles_on_film_equilibrium():
    """Flexible shaft, 3 kg disk in the middle, two-phase films at both ends: released
    0.1 c off the equilibrium, the orbit decays (linear whirl damping ~30 1/s) onto the
    operating point of W/2 per film."""
    om, m_d = 200.0, 3.0
    sec = ShaftSection(outer_diameter=0.02)
    rot = Rotor.uniform(0.2, 2, sec, disks=(Disk(1, m_d, 2e-3, 1e-3),))
    W = (rot.mass if not callable(rot.mass) else rot.mass()) * G
    op = eh.operating_point(journal_film("two-phase"), om, load=W / 2, coefficients=False)
    q0 = np.zeros(rot.n_dof)
    for n in range(3):
        q0[5 * n] = op.ex + 0.1 * C_J
        q0[5 * n + 1] = op.ey
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rot, ConstantSpeed(om), gravity=[0, -G, 0], initialCoordinates=q0)
    CreateLinearBearing(mbs, it, 1, stiffness=0.0, axialStiffness=1e6)
    bs = [CreateJournalBearing(mbs, it, s, journal_film("two-phase"), name=f"b{s}")
          for s in (0, 2)]
    mbs.Assemble()
    s = RotorSimulationSettings(0.25, 1e-4)
    assert SolveRotor(mbs, s)
    for b in bs:
        o = b["bearing"].outputs()
        assert abs(o["ex"] - op.ex) < 5e-3 * C_J, (o, op.ex)
        assert abs(o["ey"] - op.ey) < 5e-3 * C_J, (o, op.ey)


def test_commit_happens_at_the_accepted_state():
    """The post-step commit uses the last base evaluation; it must be the accepted state."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, 4.0, 100.0, q0=[1.1e-5, -4e-6, 0, 0, 0])
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6, tiltStiffness=1e3)
    b = CreateJournalBearing(mbs, it, 0, journal_film("two-phase"))
    c = b["bearing"].coupling
    node = it["nodes"][0]
    worst = []

    def check(mbs_, t):
        q = mbs_.GetNodeOutput(node, exu.OutputVariableType.Coordinates)
        worst.append(np.max(np.abs(q[:2] - c._kin_base[:2])))
        return True
    AddStepFunction(mbs, postStep=check)
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(0.005, 5e-5))
    assert max(worst) < 1e-18


def test_film_failure_names_time_film_and_reason():
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, 4.0, 100.0, q0=[0.0, -0.5 * C_J, 0, 0, 0])
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6, tiltStiffness=1e3)
    CreateJournalBearing(mbs, it, 0, journal_film("two-phase", max_iter=2), name="weak")
    mbs.Assemble()
    with pytest.raises(Exception) as ei:
        SolveRotor(mbs, RotorSimulationSettings(0.001, 1e-4))
    msg = str(ei.value)
    assert "'weak'" in msg and "t = " in msg and "did not converge" in msg
    assert "weak" in mbs.sys["exudyn_hydro"]["filmError"]


# ----------------------------------------------------------------------------- rings
def _ring_films(cavitation="none"):
    gi = eh.JournalGeometry(radius=5e-3, length=5e-3, clearance=15e-6)
    go = eh.JournalGeometry(radius=8e-3, length=6e-3, clearance=30e-6)
    lub = eh.Lubricant.isoviscous(0.01, 850.0)
    return (eh.JournalFilm(gi, lub, n_circ=32, n_axial=8, cavitation=cavitation),
            eh.JournalFilm(go, lub, n_circ=32, n_axial=8, cavitation=cavitation), gi, go)


def test_full_floating_ring_speed_ratio_petroff():
    fi, fo, gi, go = _ring_films("none")
    om = 1000.0
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, 0.5, om)
    CreateLinearBearing(mbs, it, 0, stiffness=1e8, tiltStiffness=1e4, axialStiffness=1e6)
    r = CreateFullFloatingRingBearing(mbs, it, 0, fi, fo, ringMass=5e-3, ringInertia=5e-9,
                                      ringPolarInertia=1e-8)
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(0.012, 5e-5))
    o = r["bearing"].outputs()
    ratio = 1.0 / (1.0 + go.radius ** 3 * go.length * gi.clearance
                   / (gi.radius ** 3 * gi.length * go.clearance))
    assert o["outer_eccentricity"] < 0.05 and o["inner_eccentricity"] < 0.05
    assert o["speed_ratio"] == pytest.approx(ratio, rel=3e-3)
    # torque balance on the ring at the settled speed
    assert abs(o["inner_torque_bore"] + o["outer_torque_journal"]) \
        < 1e-2 * abs(o["inner_torque_bore"])


def test_semi_floating_ring_newton_law_for_the_bushing():
    """Shaft and bushing (no spin) start low; during the run the bushing obeys
    m_r a = -(inner film on journal) + (outer film + contact on bushing) + weight, i.e. the
    inner film's load reaches the bushing equal and opposite (checked with Exudyn's own
    accelerations of the bushing node)."""
    fi, fo, gi, go = _ring_films("reynolds")
    m, m_r = 0.3, 0.01
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    y0 = -go.clearance - 0.5 * gi.clearance
    it = rigid_rotor(mbs, m, 2000.0, q0=[0, y0, 0, 0, 0])
    CreateLinearBearing(mbs, it, 0, stiffness=0.0, damping=50.0, tiltStiffness=10.0,
                        tiltDamping=0.1, axialStiffness=1e6)
    r = CreateSemiFloatingRingBearing(mbs, it, 0, fi, fo, ringMass=m_r, ringInertia=1e-7,
                                      initialRingPosition=(0.0, -go.clearance))
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(0.01, 1e-4))
    o = r["bearing"].outputs()
    a = mbs.GetNodeOutput(r["ring"]["node"], exu.OutputVariableType.Coordinates_tt)
    assert o["ring_omega"] == 0.0
    res_x = -o["inner_Fx"] + o["outer_Fx"] + o["outer_contact_Fx"] - m_r * a[0]
    res_y = -o["inner_Fy"] + o["outer_Fy"] + o["outer_contact_Fy"] - m_r * G - m_r * a[1]
    scale = abs(o["inner_Fy"]) + m_r * G
    assert abs(res_x) < 1e-4 * scale and abs(res_y) < 1e-4 * scale, (res_x, res_y)
    assert o["outer_eccentricity"] > 0.3                # the bushing moved in its clearance
    q, _ = it["model"].coordinates()
    assert q.size == 5 + 4


# ----------------------------------------------------------------------------- thrust
def _thrust_rotor(thrust, no_jacobian=False):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, 1.0, 1000.0, gravity=(0, 0, 0), Id=1e-3, Ip=1e-4)
    CreateLinearBearing(mbs, it, 0, stiffness=1e6, tiltStiffness=100.0,
                        axialStiffness=0.0 if thrust else 1e6)
    tb = None
    if thrust:
        tb = CreateThrustBearing(mbs, it, 0,
                                 DoubleActingThrustBearing(thrust_film(), thrust_film(), 30e-6))
    mbs.Assemble()
    if no_jacobian:
        mbs.SetObjectParameter(it["object"], "jacobianUserFunction", 0)
        mbs.Assemble()
    return SC, mbs, it, tb


def _conical_frequency(mbs):
    M, K, D = mbs.ComputeLinearizedSystem()
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam, V = np.linalg.eig(A)
    w = [abs(l.imag) for l, v in zip(lam, V.T)
         if abs(l.imag) > 0 and np.abs(v[2:4]).max() > 10 * np.abs(v[[0, 1, 4]]).max()]
    return min(w)


def test_thrust_restoring_force_and_moment():
    SC, mbs, it, tb = _thrust_rotor(True)
    c = tb["bearing"].coupling
    z = np.zeros(5)
    for k, d in ((4, 2e-6), (2, 2e-4), (3, -2e-4)):
        q = z.copy()
        q[k] = d
        dofs, f = c.force(0.0, q, z)
        gen = dict(zip(dofs, f))
        assert gen[k] * d < 0, (k, gen)
    assert np.isfinite(tb["bearing"].outputs()["torque"])


def test_thrust_bearing_raises_conical_mode_frequency():
    _, mbs0, _, _ = _thrust_rotor(False)
    _, mbs1, _, _ = _thrust_rotor(True)
    w0, w1 = _conical_frequency(mbs0), _conical_frequency(mbs1)
    # without thrust: backward conical mode of Id s^2 + Ip Omega G s + k_t
    Id, IpO, kt = 1e-3, 1e-4 * 1000.0, 100.0
    wb = (-IpO + math.sqrt(IpO ** 2 + 4 * Id * kt)) / (2 * Id)
    assert w0 == pytest.approx(wb, rel=1e-6)
    assert w1 > 1.5 * w0


@pytest.mark.parametrize("lam", [2e2, 2e5])
def test_thrust_newton_direction_columns(lam):
    """Newton's own Jacobian request (``RotorModel.newton_rate`` lambda known, inside
    ``held_differences``) differentiates the thrust loads along (x_j + e, v_j + lambda e):
    df/dq must be D_x + lambda D_v of the separate columns (within 5e-3 of the largest
    entry), df/dq_t zero, in 3 film solves fewer (3 columns instead of 6). lambda (1/s):
    stiffness-dominated and damping-dominated."""
    from newton_columns import both_jacobians
    SC, mbs, it, tb = _thrust_rotor(True)
    q = np.zeros(5)
    q[4], q[2], q[3] = 2e-6, 1e-4, -5e-5
    v = np.zeros(5)
    v[4], v[2] = 1e-3, 0.05
    Jq, Jv, Cq, Cv, n_sep, n = both_jacobians(mbs, it["model"], tb["bearing"].coupling,
                                              1e-3, q, v, lam)
    ref = Jq + lam * Jv
    assert np.abs(Cq - ref).max() < 5e-3 * np.abs(ref).max()
    assert not Cv.any()
    assert n == n_sep - 3, (n, n_sep)


def test_jacobian_matches_exudyn_numerical_jacobian():
    _, mbs1, _, _ = _thrust_rotor(True)
    _, mbs2, _, _ = _thrust_rotor(True, no_jacobian=True)
    _, K1, D1 = mbs1.ComputeLinearizedSystem()
    _, K2, D2 = mbs2.ComputeLinearizedSystem()
    assert np.allclose(K1, K2, rtol=1e-4, atol=1e-6 * np.abs(K1).max())
    assert np.allclose(D1, D2, rtol=1e-4, atol=1e-6 * np.abs(D1).max())


def test_journal_jacobian_with_housing_matches_exudyn_numerical():
    def build(no_jac):
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        it = rigid_rotor(mbs, 2.0, 300.0, q0=[8e-6, -6e-6, 1e-5, -2e-5, 0])
        CreateLinearBearing(mbs, it, 0, stiffness=0.0, axialStiffness=1e6)
        h = CreateBearingBody(mbs, it, mass=1.0, inertia=1e-3,
                              initialCoordinates=[1e-6, -1e-6, 0.0, 0.0])
        CreateJournalBearing(mbs, it, 0, journal_film("none"), housing=h, axialOffset=0.01)
        mbs.Assemble()
        if no_jac:
            mbs.SetObjectParameter(it["object"], "jacobianUserFunction", 0)
            mbs.Assemble()
        return SC, mbs
    _, m1 = build(False)
    _, m2 = build(True)
    _, K1, D1 = m1.ComputeLinearizedSystem()
    _, K2, D2 = m2.ComputeLinearizedSystem()
    assert K1.shape == (9, 9)
    # equal and opposite: the housing rows are minus the journal rows (no offset there)
    assert np.allclose(K1[5:7, :], -K1[0:2, :], rtol=1e-8, atol=1e-8 * np.abs(K1).max())
    assert np.allclose(K1, K2, rtol=1e-3, atol=1e-5 * np.abs(K1).max())
    assert np.allclose(D1, D2, rtol=1e-3, atol=1e-5 * np.abs(D1).max())


# ----------------------------------------------------------------------------- bad input
def test_bad_input_raises_before_the_run():
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = rigid_rotor(mbs, 1.0, 100.0)
    with pytest.raises(ValueError, match="station"):
        CreateJournalBearing(mbs, it, 3, journal_film())
    with pytest.raises(ValueError, match="JournalFilm"):
        CreateJournalBearing(mbs, it, 0, "film")
    fi, fo, _, _ = _ring_films()
    for kw in (dict(ringMass=0.0, ringInertia=1e-7), dict(ringMass=0.01, ringInertia=-1.0),
               dict(ringMass=float("nan"), ringInertia=1e-7)):
        with pytest.raises(ValueError, match="ring"):
            CreateSemiFloatingRingBearing(mbs, it, 0, fi, fo, **kw)
    with pytest.raises(ValueError, match="ringPolarInertia"):
        CreateFullFloatingRingBearing(mbs, it, 0, fi, fo, 0.01, 1e-7, 0.0)
    with pytest.raises(ValueError, match="separate"):
        CreateSemiFloatingRingBearing(mbs, it, 0, fi, fi, 0.01, 1e-7)
    with pytest.raises(ValueError, match="inner film radius"):
        CreateSemiFloatingRingBearing(mbs, it, 0, fo, fi, 0.01, 1e-7)
    with pytest.raises(ValueError, match="clearance"):
        eh.JournalGeometry(radius=0.01, length=0.01, clearance=0.0)
    with pytest.raises(ValueError, match="contactStiffness"):
        CreateJournalBearing(mbs, it, 0, journal_film(), contactStiffness=-1.0)
    for tol in (0.0, 1.0, -1e-7, "1e-7"):
        with pytest.raises(ValueError, match="filmTolerance"):
            CreateJournalBearing(mbs, it, 0, journal_film(), filmTolerance=tol)
    f = journal_film()
    assert f.tolerance == 1e-9                      # the film's own default
    CreateJournalBearing(mbs, it, 0, f)
    assert f.tolerance == 1e-7                      # the element's online tolerance
    g = journal_film()
    CreateJournalBearing(mbs, it, 0, g, name="own", filmTolerance=None)
    assert g.tolerance == 1e-9
    with pytest.raises(ValueError, match="tolerance"):
        g.tolerance = 2.0
    with pytest.raises(ValueError, match="already belongs"):
        CreateJournalBearing(mbs, it, 0, f)
    with pytest.raises(ValueError, match="DoubleActingThrustBearing"):
        CreateThrustBearing(mbs, it, 0, thrust_film())
    with pytest.raises(ValueError, match="station"):
        CreateThrustBearing(mbs, it, -1, DoubleActingThrustBearing(thrust_film(),
                                                                   thrust_film(), 30e-6))
    mbs.Assemble()
    with pytest.raises(ValueError, match="Assemble"):
        CreateJournalBearing(mbs, it, 0, journal_film())
