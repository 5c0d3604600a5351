"""Film bearings between the markers of ordinary Exudyn bodies (rigid bodies, beam nodes).

The same film solvers as the rotor elements of ``bearings.py``, coupled through Exudyn's
``ObjectConnectorRigidBodySpringDamper`` with a ``springForceTorqueUserFunction``: an
Exudyn user puts a film bearing into an existing machine with one call.

Frames and kinematics. Marker 0 is the *bore* (housing, ground, a ring), marker 1 the
*journal* (shaft, runner); both sit at the bearing centre, and marker 0's frame (its
``localHT`` rotation) is the bore frame: x, y of the film, z along the bearing axis. The
connector hands the user function the relative displacement, the Tait-Bryan (xyz) angles,
the relative velocity and angular velocity of marker 1, all in marker 0's frame. From them:

* the journal axis n = Rx(a) Ry(b) e_z, with (a, b) the first two angles (the third is the
  spin and drops out); the film's tilts are the axis slopes phi_x = -n_y / n_z,
  phi_y = n_x / n_z, their rates follow from dn/dt = omega x n (the rates of the angles
  themselves would mix in the spin: omega_x = dphi_x/dt + Omega phi_y);
* the journal centre on the film's centre plane: (dx, dy) - dz (n_x, n_y) / n_z;
* the journal spin omega . n; the bore is at rest in marker 0's frame (a spinning
  housing is not supported by this coupling: the velocities Exudyn gives are not the rates
  of the marker-0-frame displacements then).

Loads: the connector applies minus the returned 6-vector to marker 1 and plus it to
marker 0 (Exudyn's spring convention, measured), both in marker 0's frame; so the user
function returns minus the film's loads on the journal: (-Fx, -Fy, 0, -Mx, -My, -T_z).

Jacobian: Exudyn differentiates connectors numerically (about 15 user-function calls, i.e.
film solves, per Jacobian of one rigid body); with modified Newton
(``RotorSimulationSettings``) that is rare. Film history: every call within a step starts
from the committed field; a post-step function (registered with ``AddStepFunction``) reads
the accepted relative kinematics from the connector's outputs, re-solves there if the last
call was elsewhere, and commits.

Units SI: m, rad, s, N, N m.
"""
from __future__ import annotations

import math

import numpy as np
import exudyn as exu
from exudyn.itemInterface import (ObjectConnectorRigidBodySpringDamper,
                                  VObjectConnectorRigidBodySpringDamper)

from ..films.journal import JournalFilm
from ..films.thrust import DoubleActingThrustBearing
from .rotor import AddStepFunction
from ._coupling import (Coupling, JournalFilmLoads, ThrustFilmLoads, registry,
                        ONLINE_FILM_TOLERANCE, apply_film_tolerance,
                        prepare_online_films)
from .bearings import _contact_stiffness

__all__ = ["CreateJournalBearingConnector", "CreateThrustBearingConnector",
           "ConnectorBearing", "GetConnectorBearings"]

_OUT = exu.OutputVariableType


def _axis_kinematics(rot, w):
    """Journal-axis slopes (phi_x, phi_y) and their rates from the Tait-Bryan angles
    ``rot`` and the angular velocity ``w`` (rad/s) in marker 0's frame; also the spin
    omega . n (rad/s) and the slope vector (n_x / n_z, n_y / n_z)."""
    sa, ca = math.sin(rot[0]), math.cos(rot[0])
    sb, cb = math.sin(rot[1]), math.cos(rot[1])
    nx, ny, nz = sb, -sa * cb, ca * cb
    wx, wy, wz = w[0], w[1], w[2]
    dnx = wy * nz - wz * ny
    dny = wz * nx - wx * nz
    dnz = wx * ny - wy * nx
    inv = 1.0 / nz
    sx, sy = nx * inv, ny * inv
    dsx = (dnx - sx * dnz) * inv
    dsy = (dny - sy * dnz) * inv
    spin = wx * nx + wy * ny + wz * nz
    return sx, sy, dsx, dsy, spin


class _ConnectorCoupling(Coupling):
    """History bookkeeping of one film behind an Exudyn connector."""

    def __init__(self, mbs, name):
        super().__init__(None, name, (), mbs=mbs)
        self.connector = None
        self._ret = np.zeros(6)

    def _speed_text(self, t):
        return f"journal spin {self._kin[8 if self._kin.size > 8 else 6]:.6g} rad/s"

    def _set_kin(self, d, rot, v, w):
        raise NotImplementedError

    def user_function(self, mbs, t, itemNumber, displacement, rotation, velocity,
                      angularVelocity, stiffness, damping, rotJ0, rotJ1, offset):
        self._set_kin(displacement, rotation, velocity, angularVelocity)
        self._kin_base[:] = self._kin
        self._loads(t, self.dt(t))
        self.n_base += 1
        self._last_is_base = True
        return self._ret

    def accepted_kinematics(self):
        """Set ``_kin`` from the connector's outputs (the current, accepted state)."""
        c = self.connector
        self._set_kin(self.mbs.GetObjectOutput(c, _OUT.DisplacementLocal),
                      self.mbs.GetObjectOutput(c, _OUT.Rotation),
                      self.mbs.GetObjectOutput(c, _OUT.VelocityLocal),
                      self.mbs.GetObjectOutput(c, _OUT.AngularVelocityLocal))

    def post_step(self, mbs, t):
        """Commit at the accepted state (re-solve there first if the last call was a
        finite-difference perturbation of Exudyn's numerical Jacobian)."""
        self.accepted_kinematics()
        if not np.array_equal(self._kin, self._kin_base):
            self._kin_base[:] = self._kin
            self._loads(t, self.dt(t))
        self._commit_films()
        self._t_commit = t
        return True


class JournalConnectorCoupling(JournalFilmLoads, _ConnectorCoupling):
    kind = "journal film (connector)"

    def __init__(self, mbs, film, name, contact_stiffness, friction_torque):
        super().__init__(mbs, name)
        self._setup_film(film, contact_stiffness)
        self.friction_torque = bool(friction_torque)

    def _set_kin(self, d, rot, v, w):
        sx, sy, dsx, dsy, spin = _axis_kinematics(rot, w)
        k = self._kin
        k[0] = d[0] - d[2] * sx
        k[1] = d[1] - d[2] * sy
        k[2] = -sy
        k[3] = sx
        k[4] = v[0] - v[2] * sx - d[2] * dsx
        k[5] = v[1] - v[2] * sy - d[2] * dsy
        k[6] = -dsy
        k[7] = dsx
        k[8] = spin
        k[9] = k[10] = 0.0

    def _loads(self, t, dt):
        fr = self._film_loads(t, dt)
        r = self._ret
        r[0], r[1], r[2] = -fr[0], -fr[1], 0.0
        r[3], r[4] = -fr[2], -fr[3]
        r[5] = -fr[4] if self.friction_torque else 0.0
        return r

    def outputs(self):
        """Film outputs at the last accepted (committed) state, as ``JournalBearing``."""
        o = self.film.out
        k = self._kin_base
        return {"ex": float(k[0]), "ey": float(k[1]),
                "eccentricity": math.hypot(k[0], k[1]) / self.clearance,
                "phi_x": float(k[2]), "phi_y": float(k[3]), "omega_journal": float(k[8]),
                "Fx": float(o[0]), "Fy": float(o[1]), "Mx": float(o[2]), "My": float(o[3]),
                "torque_journal": float(o[4]), "torque_bore": float(o[5]),
                "h_min": float(o[8]), "p_max": float(o[6]), "contact": bool(o[9])}


class ThrustConnectorCoupling(ThrustFilmLoads, _ConnectorCoupling):
    kind = "double-acting thrust bearing (connector)"

    def __init__(self, mbs, bearing, name, friction_torque):
        super().__init__(mbs, name)
        self._setup_bearing(bearing)
        self.friction_torque = bool(friction_torque)

    def _set_kin(self, d, rot, v, w):
        sx, sy, dsx, dsy, spin = _axis_kinematics(rot, w)
        k = self._kin
        k[0], k[1], k[2] = d[2], -sy, sx
        k[3], k[4], k[5] = v[2], -dsy, dsx
        k[6] = spin

    def _loads(self, t, dt):
        out = self._timed_solve(t, dt)
        r = self._ret
        r[0] = r[1] = 0.0
        r[2], r[3], r[4] = -out[0], -out[1], -out[2]
        r[5] = -out[3] if self.friction_torque else 0.0
        return r

    def outputs(self):
        """uz, tilt_x, tilt_y (m, rad) of the runner, Fz (N), Mx, My (N m), torque (N m),
        h_min (m), at the last accepted state."""
        o = self.bearing.out
        k = self._kin_base
        return {"uz": float(k[0]), "tilt_x": float(k[1]), "tilt_y": float(k[2]),
                "Fz": float(o[0]), "Mx": float(o[1]), "My": float(o[2]),
                "torque": float(o[3]), "h_min": float(o[4])}


class ConnectorBearing:
    """A film bearing behind an Exudyn connector: outputs, counters, checkpoint state."""

    def __init__(self, name, coupling):
        self.name = name
        self.coupling = coupling
        self.couplings = (coupling,)

    def outputs(self):
        """Film outputs (SI) at the last accepted state."""
        return self.coupling.outputs()

    @property
    def film_evaluations(self):
        return self.coupling.n_solves

    @property
    def film_time(self):
        return self.coupling.solve_time

    @property
    def film_cpu(self):
        return self.coupling.solve_cpu

    def get_state(self):
        return [self.coupling.get_state()]

    def set_state(self, state):
        self.coupling.set_state(state[0])


def GetConnectorBearings(mbs):
    """All connector bearings created in ``mbs``."""
    return list(registry(mbs).get("connectorBearings", []))


def _markers(mbs, markerNumbers):
    if not (isinstance(markerNumbers, (list, tuple)) and len(markerNumbers) == 2):
        raise ValueError("markerNumbers must be [bore marker, journal marker] (two rigid-body "
                         f"markers, e.g. MarkerBodyRigid or MarkerNodeRigid), got "
                         f"{markerNumbers!r}")
    n = mbs.systemData.NumberOfMarkers()
    for m in markerNumbers:
        if int(m) < 0 or int(m) >= n:
            raise ValueError(f"markerNumbers: marker {m!r} does not exist in mbs "
                             f"(0..{n - 1})")
    if mbs.systemIsConsistent:
        raise ValueError("create connector bearings before mbs.Assemble()")
    return [int(m) for m in markerNumbers]


def _default_name(mbs, name, stem):
    if name is None:
        return f"{stem}{len(registry(mbs).get('connectorBearings', []))}"
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string or None, got {name!r}")
    return name


def _add_connector(mbs, markers, coupling, name, show):
    z = np.zeros((6, 6))
    con = mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
        name=name, markerNumbers=markers, stiffness=z, damping=z,
        springForceTorqueUserFunction=coupling.user_function,
        visualization=VObjectConnectorRigidBodySpringDamper(show=show)))
    coupling.connector = con
    AddStepFunction(mbs, postStep=coupling.post_step)
    el = ConnectorBearing(name, coupling)
    registry(mbs).setdefault("connectorBearings", []).append(el)
    return {"object": con, "markerNumbers": markers, "bearing": el}


def _claim(mbs, films):
    used = registry(mbs).setdefault("films", set())
    for f in films:
        if id(f) in used:
            raise ValueError("this film already belongs to another bearing; create one film "
                             "object per bearing")
    for f in films:
        used.add(id(f))


def CreateJournalBearingConnector(mbs, markerNumbers, film, contactStiffness=None,
                                  frictionTorque=True, name=None, show=False,
                                  filmTolerance=ONLINE_FILM_TOLERANCE):
    """Journal film between two rigid-body markers of ordinary Exudyn bodies.

    Parameters
    ----------
    mbs : exudyn MainSystem
    markerNumbers : [bore marker, journal marker]
        Rigid-body markers (``MarkerBodyRigid``, ``MarkerNodeRigid``) at the film's centre;
        the bore marker's frame is the bore frame (z = bearing axis), e.g. ground or a
        housing body; the journal marker sits on the shaft (a rigid body, a beam node) with
        its z along the shaft axis. Where a frame's z is not the axis, the marker's
        ``localHT`` turns it there: the nodes of ``ObjectBeamGeometricallyExact`` have the
        beam axis along local x, so ``MarkerNodeRigid(nodeNumber=n,
        localHT=exu.HT([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], [0, 0, 0]))`` (and the same
        rotation on the bore marker of a shaft along global x).
    film : JournalFilm
        Geometry, lubricant, grid, cavitation model; owned by this bearing from now on.
    contactStiffness : float or None
        Solid contact at the film edges (N/m), as in ``CreateJournalBearing``; None: 2e9 N/m
        per m of film length; 0: none.
    frictionTorque : bool
        Apply the film's friction torque about the axis (True); False for a shaft whose speed
        is imposed elsewhere and should not be braked by the film.
    name : str or None
        Exudyn name of the connector (unique); None: ``journalBearing<k>``.
    show : bool
        Draw the connector in Exudyn's renderer.
    filmTolerance : float or None
        As in ``CreateJournalBearing``: the film's tolerance in this element (default 1e-7;
        None keeps the film's own).

    Returns
    -------
    dict with ``object`` (the connector index), ``markerNumbers``, ``bearing``
    (ConnectorBearing: ``outputs()``, counters, state).
    """
    if not isinstance(film, JournalFilm):
        raise ValueError(f"film must be a JournalFilm, got {type(film).__name__}")
    markers = _markers(mbs, markerNumbers)
    k_c = _contact_stiffness(contactStiffness, film)
    name = _default_name(mbs, name, "journalBearing")
    apply_film_tolerance((), filmTolerance)
    _claim(mbs, (film,))
    prepare_online_films((film,), filmTolerance)
    c = JournalConnectorCoupling(mbs, film, name, k_c, frictionTorque)
    return _add_connector(mbs, markers, c, name, show)


def CreateThrustBearingConnector(mbs, markerNumbers, bearing, frictionTorque=True,
                                 name=None, show=False, filmTolerance=ONLINE_FILM_TOLERANCE):
    """Double-acting thrust bearing between a housing marker and a runner marker.

    ``markerNumbers`` = [housing marker, runner marker]: rigid-body markers at the runner's
    centre when centred in its axial clearance, the housing marker's z axis along the shaft.
    The runner's axial displacement (m), tilts (rad), their rates and its spin give the two
    films' gaps; the net axial force (N), tilting moments and friction torque (N m, if
    ``frictionTorque``) act on the runner, the opposite on the housing.

    Returns dict with ``object``, ``markerNumbers``, ``bearing`` (ConnectorBearing).
    """
    if not isinstance(bearing, DoubleActingThrustBearing):
        raise ValueError(f"bearing must be a DoubleActingThrustBearing, got "
                         f"{type(bearing).__name__}")
    markers = _markers(mbs, markerNumbers)
    name = _default_name(mbs, name, "thrustBearing")
    apply_film_tolerance((), filmTolerance)
    _claim(mbs, (bearing.compressor, bearing.turbine))
    prepare_online_films((bearing.compressor, bearing.turbine), filmTolerance)
    c = ThrustConnectorCoupling(mbs, bearing, name, frictionTorque)
    return _add_connector(mbs, markers, c, name, show)
