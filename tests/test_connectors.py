"""Film bearings between markers of Exudyn's own bodies (elements/connectors.py).

The key check (issue 4): the same rigid rotor built from an Exudyn ``RigidBody`` with
connector bearings and from this package's rotor with rotor bearings gives the same orbit.
The two models share only the film solver: the Exudyn body has exact (nonlinear) rigid-body
kinematics with Euler parameters, its spin is free, and its bearing kinematics come from the
connector's relative displacement and Tait-Bryan angles; the package rotor is linear with a
prescribed speed and its gyroscopic matrix. Agreement therefore tests the connector's frames,
signs, tilt slopes and rates, load application point and film-history commit.
"""
import math

import numpy as np
import pytest
import exudyn as exu
from exudyn.itemInterface import (ObjectGround, MarkerBodyRigid, MarkerBodyPosition,
                                  LoadForceVector)
from exudyn.utilities import RigidBodyInertia

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, Unbalance, ConstantSpeed
from exudyn_hydro.elements import (CreateRotor, CreateJournalBearing, CreateThrustBearing,
                                   AddStepFunction, RotorSimulationSettings, SolveRotor)
from exudyn_hydro.elements.connectors import (CreateJournalBearingConnector,
                                              CreateThrustBearingConnector,
                                              GetConnectorBearings)

MASS, IP, ID = 8.0, 0.01, 0.08            # kg, kg m^2
Z_BRG = (-0.06, 0.04)                     # asymmetric: the rotor tilts, moments matter
OMEGA = 900.0                             # rad/s
UNBALANCE = 4e-5                          # kg m
AXIAL_FORCE = 40.0                        # N, pushes the runner into one thrust film
STEP, END = 5e-5, 0.05                    # s: 7 revolutions
THRUST_END = 0.015                        # s
GRAVITY = 9.81


def journal_film():
    geo = eh.JournalGeometry(radius=10e-3, length=10e-3, clearance=30e-6)
    return eh.JournalFilm(geo, eh.DEFAULT_OIL, n_circ=32, n_axial=8,
                          cavitation="half-sommerfeld", temperature=353.15)


def thrust_bearing():
    seg = 2 * math.pi / 6
    geo = eh.ThrustPadGeometry(6, 22e-3, 36e-3, 0.15 * seg, 100e-6, 0.55 * seg, 25e-6,
                               0.30 * seg)

    def side():
        return eh.ThrustFilm(geo, eh.DEFAULT_OIL, clearance=15e-6, n_phi=16, n_r=6,
                             cavitation="half-sommerfeld", temperature=353.15)
    return eh.DoubleActingThrustBearing(side(), side(), total_clearance=30e-6)


def run_package(thrust, end):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, MASS, IP, ID),),
                unbalances=(Unbalance(0, UNBALANCE),))
    items = CreateRotor(mbs, rot, ConstantSpeed(OMEGA), gravity=[0, -GRAVITY, 0])
    for k, z in enumerate(Z_BRG):
        CreateJournalBearing(mbs, items, 0, journal_film(), axialOffset=z, name=f"b{k}")
    if thrust:
        items["model"].add_force(lambda t, q, v: (np.array([4]), np.array([AXIAL_FORCE])))
        CreateThrustBearing(mbs, items, 0, thrust_bearing())
    mbs.Assemble()
    model, rec = items["model"], []

    def record(mbs_, t):
        q, _ = model.coordinates()
        rec.append([t] + [c for z in Z_BRG for c in (q[0] + z * q[3], q[1] - z * q[2])]
                   + [q[4]])
        return True
    AddStepFunction(mbs, postStep=record)
    assert SolveRotor(mbs, RotorSimulationSettings(end, STEP))
    return np.array(rec)


def exudyn_rotor(friction_torque=False, thrust=True):
    """The rigid rotor as an Exudyn RigidBody; returns (mbs, body, recorded rows)."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    body = mbs.CreateRigidBody(
        inertia=RigidBodyInertia(mass=MASS, inertiaTensor=np.diag([ID, ID, IP])),
        referencePosition=[0, 0, 0], initialAngularVelocity=[0, 0, OMEGA],
        gravity=[0, -GRAVITY, 0])
    ground = mbs.AddObject(ObjectGround())
    for k, z in enumerate(Z_BRG):
        bore = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, z]))
        journal = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, z]))
        CreateJournalBearingConnector(mbs, [bore, journal], journal_film(),
                                      frictionTorque=friction_torque, name=f"c{k}")
    centre = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[0, 0, 0]))
    if thrust:
        housing = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
        runner = mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, 0]))
        CreateThrustBearingConnector(mbs, [housing, runner], thrust_bearing(),
                                     frictionTorque=friction_torque)
        mbs.AddLoad(LoadForceVector(markerNumber=centre, loadVector=[0, 0, AXIAL_FORCE]))

    def unbalance(mbs_, t, load):
        f = UNBALANCE * OMEGA ** 2
        return [f * math.cos(OMEGA * t), f * math.sin(OMEGA * t), 0.0]
    mbs.AddLoad(LoadForceVector(markerNumber=centre, loadVector=[0, 0, 0],
                                loadVectorUserFunction=unbalance))
    points = [mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[0, 0, z]))
              for z in Z_BRG]
    mbs.Assemble()
    rec = []

    def record(mbs_, t):
        row = [t]
        for p in points:
            row += list(mbs_.GetMarkerOutput(p, exu.OutputVariableType.Position)[:2])
        row.append(mbs_.GetMarkerOutput(centre, exu.OutputVariableType.Position)[2])
        rec.append(row)
        return True
    AddStepFunction(mbs, postStep=record)
    return mbs, body, rec


def both(thrust, end):
    a = run_package(thrust, end)
    mbs, _, rec = exudyn_rotor(thrust=thrust)
    assert SolveRotor(mbs, RotorSimulationSettings(end, STEP))
    return a, np.array(rec), mbs


@pytest.fixture(scope="module")
def orbits():
    return both(thrust=False, end=END)


@pytest.fixture(scope="module")
def thrust_runs():
    return both(thrust=True, end=THRUST_END)


def test_exudyn_body_and_package_rotor_give_the_same_orbit(orbits):
    a, b, _ = orbits
    assert a.shape == b.shape
    assert np.array_equal(a[:, 0], b[:, 0])
    last = a[:, 0] >= END - 2 * (2 * math.pi / OMEGA)        # the last two revolutions
    for j in range(1, 5):                                    # x, y at both bearings
        amp = np.ptp(a[last, j])
        assert amp > 1e-6                                    # an orbit, not a point
        err = np.max(np.abs(a[:, j] - b[:, j]))              # whole run, transient included
        assert err < 0.01 * amp, (j, err, amp)
    # the two bearing stations differ (the rotor tilts, the film moments matter)
    tilt = np.hypot(a[last, 1] - a[last, 3], a[last, 2] - a[last, 4])
    assert np.min(tilt) > 0.03 * 30e-6


def test_thrust_connector_equals_the_rotor_thrust_bearing(thrust_runs):
    """Axial load on the runner and the thrust films' tilting moments (they hold the rotor's
    tilt, which differs between the bearings by ~0.5 % of the clearance)."""
    a, b, _ = thrust_runs
    uz = a[-1, 5]
    assert uz > 1e-8 and abs(b[-1, 5] - uz) < 0.01 * uz
    dxa = a[:, 1] - a[:, 3]
    dxb = b[:, 1] - b[:, 3]
    assert np.max(np.abs(dxa)) > 5e-8
    assert np.max(np.abs(dxa - dxb)) < 0.01 * np.max(np.abs(dxa))
    for j in range(1, 5):
        assert np.max(np.abs(a[:, j] - b[:, j])) < 0.01 * np.ptp(a[:, j])


def test_connector_bearings_are_listed_with_outputs(thrust_runs):
    _, _, mbs = thrust_runs
    brg = GetConnectorBearings(mbs)
    assert [b.name for b in brg] == ["c0", "c1", "thrustBearing2"]
    o = brg[0].outputs()
    assert 0.0 < o["eccentricity"] < 1.0 and o["Fy"] > 0.0   # the film carries the weight
    assert brg[2].outputs()["Fz"] == pytest.approx(-AXIAL_FORCE, rel=0.05)
    assert all(b.film_evaluations > 0 for b in brg)


def test_friction_torque_brakes_a_free_spinning_body():
    """With frictionTorque=True the films' friction torques decelerate the Exudyn body:
    Ip dOmega/dt = sum of the journal torques (each ~ -5e-3 N m here)."""
    end = 0.02
    mbs, body, _ = exudyn_rotor(friction_torque=True, thrust=False)
    torques = []

    def record(mbs_, t):
        torques.append(sum(b.outputs()["torque_journal"] for b in GetConnectorBearings(mbs_)))
        return True
    AddStepFunction(mbs, postStep=record)
    assert SolveRotor(mbs, RotorSimulationSettings(end, STEP))
    w = mbs.GetObjectOutputBody(body, exu.OutputVariableType.AngularVelocity, [0, 0, 0])
    expected = OMEGA + STEP * np.sum(torques) / IP
    assert np.sum(torques) < 0
    assert w[2] - OMEGA == pytest.approx(expected - OMEGA, rel=0.02)


def test_connector_input_errors():
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    g = mbs.AddObject(ObjectGround())
    m0 = mbs.AddMarker(MarkerBodyRigid(bodyNumber=g, localPosition=[0, 0, 0]))
    with pytest.raises(ValueError, match="markerNumbers"):
        CreateJournalBearingConnector(mbs, [m0], journal_film())
    with pytest.raises(ValueError, match="does not exist"):
        CreateJournalBearingConnector(mbs, [m0, 7], journal_film())
    with pytest.raises(ValueError, match="JournalFilm"):
        CreateJournalBearingConnector(mbs, [m0, m0], film=None)
    with pytest.raises(ValueError, match="DoubleActingThrustBearing"):
        CreateThrustBearingConnector(mbs, [m0, m0], bearing=journal_film())
    f = journal_film()
    CreateJournalBearingConnector(mbs, [m0, m0], f)
    with pytest.raises(ValueError, match="another bearing"):
        CreateJournalBearingConnector(mbs, [m0, m0], f)


def test_beam_nodes_carry_the_load_at_the_film_equilibrium():
    """Connector bearings on the end nodes of Exudyn's ObjectBeamGeometricallyExact (axis
    along the nodes' local x, hence markers whose localHT turns the bearing z onto x): a
    stiff spinning beam shaft (free spin, no friction torque) loaded at mid-span settles
    where the film's own steady solution for half the load puts each journal
    (operating_point). Measured: 1e-5 of the eccentricity; a wrong frame would be off by
    the whole eccentricity. (A slender shaft bends: its slope at the bearings, 3e-4 rad,
    tilts the journals and moves the equilibrium by 0.3 %.)"""
    from exudyn.itemInterface import (MarkerNodeRigid, MarkerNodePosition, NodeRigidBodyEP,
                                      ObjectBeamGeometricallyExact)
    from exudyn.utilities import RotationMatrix2EulerParameters, AngularVelocity2EulerParameters_t
    omega, load, length, d = 900.0, 200.0, 0.2, 0.05
    E, G, rho = 2.1e11, 8.1e10, 7850.0
    A, I = math.pi * d ** 2 / 4, math.pi * d ** 4 / 64
    sec = exu.BeamSection()
    sec.stiffnessMatrix = np.diag([E * A, 0.9 * G * A, 0.9 * G * A, 2 * G * I, E * I, E * I])
    sec.dampingMatrix = 1e-4 * sec.stiffnessMatrix
    sec.massPerLength = rho * A
    sec.inertia = rho * np.diag([2 * I, I, I])
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ep0 = RotationMatrix2EulerParameters(np.eye(3))
    ep_t = AngularVelocity2EulerParameters_t([omega, 0, 0], ep0)
    xs = (-length / 2, 0.0, length / 2)
    nodes = [mbs.AddNode(NodeRigidBodyEP(referenceCoordinates=[x, 0, 0] + list(ep0),
                                         initialVelocities=[0, 0, 0] + list(ep_t)))
             for x in xs]
    for k in range(2):
        mbs.AddObject(ObjectBeamGeometricallyExact(nodeNumbers=[nodes[k], nodes[k + 1]],
                                                   length=length / 2, sectionData=sec))
    ground = mbs.AddObject(ObjectGround())
    z_to_x = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)
    for k, (n, x) in enumerate(((nodes[0], xs[0]), (nodes[2], xs[2]))):
        bore = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground,
                                             localHT=exu.HT(z_to_x, [x, 0, 0])))
        shaft = mbs.AddMarker(MarkerNodeRigid(nodeNumber=n, localHT=exu.HT(z_to_x, [0, 0, 0])))
        CreateJournalBearingConnector(mbs, [bore, shaft], journal_film(), frictionTorque=False,
                                      name=f"beam{k}")
    mid = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[1]))
    mbs.AddLoad(LoadForceVector(markerNumber=mid, loadVector=[0, -load, 0]))
    mbs.Assemble()
    rec = []

    def record(mbs_, t):
        rec.append([o for b in GetConnectorBearings(mbs_)
                    for o in (b.outputs()["ex"], b.outputs()["ey"])])
        return True
    AddStepFunction(mbs, postStep=record)
    end = 0.03
    assert SolveRotor(mbs, RotorSimulationSettings(end, STEP))
    op = eh.operating_point(journal_film(), omega, load=load / 2, coefficients=False)
    e_op = math.hypot(op.ex, op.ey)
    last = np.array(rec[-int(2 * math.pi / omega / STEP):])
    assert np.ptp(last, axis=0).max() < 1e-4 * e_op            # settled
    for k in range(2):
        assert abs(last[-1, 2 * k] - op.ex) < 1e-3 * e_op
        assert abs(last[-1, 2 * k + 1] - op.ey) < 1e-3 * e_op

