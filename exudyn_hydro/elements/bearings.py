"""Film bearing elements for the Exudyn rotor: journal, semi- and full-floating ring, thrust.

Every element is created by one call that takes ``mbs`` first and returns a dict with the
item indices and the Python objects; it must be called after ``CreateRotor`` and before
``mbs.Assemble()``. Units SI: m, rad, kg, kg m^2, N, N m, s, Pa.

How the films enter the equations of motion (paper section 2.1, Figure 4): the kinematics
of both surfaces give the gap and its rate, the film solver returns forces and torques,
which act on both bodies with opposite signs. Here all of that happens in the rotor's one
``ObjectGenericODE2`` (``exudyn_hydro.elements.rotor``): a bearing registers

* a force hook: gathers the coordinates of both surfaces, forms the relative kinematics
  (journal relative to bore: ex, ey, phi_x, phi_y and their rates, the spin speeds), calls
  the film once (one numba call, preallocated vectors) and returns the loads on the
  object-local dofs of both bodies (by virtual work, ``A^T F``);
* a Jacobian hook: finite differences of the film in the relative variables,
  mapped back to both bodies (so the shaft-ring coupling blocks are in the Newton matrix);
* a post-step function: commits the film at every accepted step. Within a step every
  evaluation starts from the committed field (the film solvers do that) and sees
  ``dt`` = time since the last commit, so the force is a deterministic function of the
  state, as Newton needs.

Design choice for the rings (bushings): Exudyn's ``jacobianUserFunction`` of an
``ObjectGenericODE2`` only covers that object's own coordinates, and a film couples the
ring to the shaft. Therefore a ring is not a separate Exudyn object: its own
``NodeGenericODE2`` (4 coordinates x, y, phi_x, phi_y; 5 with the spin angle of a
full-floating ring) is appended to the rotor object's node list by
``RotorModel.add_body``. The ring's mass and inertia join the object's mass matrix, its
weight the object's force vector, and its films are evaluated with the shaft's in one
user-function call. The ring node keeps ordinary coordinate markers for Exudyn sensors and
connectors. A ring's gyroscopic moment (spin x tilt rate of its own polar inertia) and its
centrifugal terms are neglected.

Solid contact: beyond the clearance a C1-smooth penalty (quadratic over 2 % of the
clearance, then linear) acts at both film edges; a kinked penalty stalls Newton.
"""
from __future__ import annotations

import math

import numpy as np
from exudyn.itemInterface import MarkerNodeCoordinate

from .._checks import check_positive
from ..films.journal import JournalFilm
from ..films.supply import CircumferentialGroove
from ..films.thrust import DoubleActingThrustBearing
from .rotor import RotorModel, AddStepFunction, _check_station
from ._coupling import (JournalCoupling, ThrustCoupling, CONTACT_STIFFNESS_PER_LENGTH,
                        ONLINE_FILM_TOLERANCE, apply_film_tolerance, prepare_online_films,
                        registry, set_supply_pressure)

__all__ = ["CreateJournalBearing", "CreateSemiFloatingRingBearing",
           "CreateFullFloatingRingBearing", "CreateThrustBearing", "CreateBearingBody",
           "JournalBearing", "RingBearing", "ThrustBearing", "GetBearings"]

_UX, _UY, _PX, _PY, _UZ = range(5)


# ----------------------------------------------------------------------------- checks
def _model_of(mbs, rotorItems):
    model = rotorItems.get("model") if isinstance(rotorItems, dict) else None
    if not isinstance(model, RotorModel) or model.mbs is not mbs:
        raise ValueError("rotorItems must be the dict that CreateRotor(mbs, ...) returned "
                         "for this mbs")
    if mbs.systemIsConsistent:
        raise ValueError("create bearings before mbs.Assemble()")
    return model


def _positive(name, v, unit):
    check_positive(name, v, unit)
    return float(v)


def _check_tolerance(tol):
    apply_film_tolerance((), tol)       # validates only


def _claim_film(mbs, film, what):
    """A film keeps one history; it may serve one bearing only."""
    if not isinstance(film, JournalFilm):
        raise ValueError(f"{what} must be a JournalFilm, got {type(film).__name__}")
    used = registry(mbs).setdefault("films", set())
    if id(film) in used:
        raise ValueError(f"{what}: this JournalFilm already belongs to another bearing; "
                         "create one film object per bearing")
    used.add(id(film))


def _contact_stiffness(value, film):
    if value is None:
        return CONTACT_STIFFNESS_PER_LENGTH * film.geometry.length
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
            or not math.isfinite(value) or value < 0:
        raise ValueError(f"contactStiffness must be a finite number >= 0 (N/m) or None, "
                         f"got {value!r}")
    return float(value)


def _station_matrix(axial_offset):
    """(4 x 4) map of a station's (ux, uy, phi_x, phi_y) to the centre of a journal that
    sits ``axial_offset`` (m) along +z from the node: (ux + a phi_y, uy - a phi_x, ...)."""
    a = float(axial_offset)
    return np.array([[1.0, 0.0, 0.0, a], [0.0, 1.0, -a, 0.0], [0.0, 0.0, 1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def _register(mbs, model, element, couplings, film_tolerance):
    prepare_online_films([f for c in couplings for f in c.films()], film_tolerance)
    for c in couplings:
        model.add_force(c.force, c.jacobian, threadSafe=True, addInto=c.add_into)
        AddStepFunction(mbs, postStep=c.post_step)
    registry(mbs).setdefault("bearings", []).append(element)


def GetBearings(mbs):
    """All bearing elements created in ``mbs`` (for recorders and checkpoints)."""
    return list(registry(mbs).get("bearings", []))


# ----------------------------------------------------------------------------- elements
class _Element:
    """Shared bookkeeping of bearing elements (counters, state for checkpoints)."""

    couplings = ()

    @property
    def film_evaluations(self):
        """Film evaluations so far (force calls plus Jacobian differences)."""
        return sum(c.n_solves for c in self.couplings)

    @property
    def film_time(self):
        """Wall time spent in film solves so far (s)."""
        return sum(c.solve_time for c in self.couplings)

    @property
    def film_iterations(self):
        """Film solver iterations so far, summed over the element's films (-): the
        deterministic measure of film work (times are noisy on shared machines)."""
        return sum(c.iterations for c in self.couplings)

    @property
    def film_cpu(self):
        """CPU time spent in this element's film solves so far (s), all threads."""
        return sum(c.solve_cpu for c in self.couplings)

    def get_state(self):
        """Committed film fields and commit time (for checkpoint / resume)."""
        return [c.get_state() for c in self.couplings]

    def set_state(self, state):
        for c, s in zip(self.couplings, state):
            c.set_state(s)


class JournalBearing(_Element):
    """A journal film between a rotor station and ground or a housing body."""

    def __init__(self, name, coupling):
        self.name = name
        self.coupling = coupling
        self.couplings = (coupling,)

    @property
    def film(self):
        return self.coupling.film

    def outputs(self):
        """Current film outputs (SI): ex, ey (journal relative to bore, m), eccentricity
        (ratio), Fx, Fy (N, on the journal), Mx, My (N m), torque_journal, torque_bore
        (N m), h_min (m), p_max (Pa, gauge), contact (bool)."""
        return self.coupling.outputs()


class RingBearing(_Element):
    """A floating ring (bushing) between the shaft and ground, with its two films."""

    def __init__(self, name, inner, outer, node, dofs, full_floating):
        self.name = name
        self.inner, self.outer = inner, outer
        self.couplings = (inner, outer)
        self.node, self.dofs = node, dofs
        self.full_floating = full_floating

    def outputs(self):
        """Flat dict: ``inner_*`` and ``outer_*`` film outputs (see JournalBearing.outputs;
        inner: journal relative to ring, outer: ring relative to housing), ``ring_x``,
        ``ring_y`` (m), ``ring_phi_x``, ``ring_phi_y`` (rad), ``ring_omega`` (rad/s, 0 for
        a semi-floating ring), ``speed_ratio`` (ring / shaft speed, NaN at rest)."""
        d = {}
        for pre, c in (("inner_", self.inner), ("outer_", self.outer)):
            for k, v in c.outputs().items():
                d[pre + k] = v
        k = self.outer._kin_base
        d["ring_x"], d["ring_y"] = float(k[0]), float(k[1])
        d["ring_phi_x"], d["ring_phi_y"] = float(k[2]), float(k[3])
        d["ring_omega"] = float(k[8])
        om = self.inner._kin_base[8]
        d["speed_ratio"] = float(k[8] / om) if om != 0 else math.nan
        return d


class ThrustBearing(_Element):
    def __init__(self, name, coupling):
        self.name = name
        self.coupling = coupling
        self.couplings = (coupling,)

    def outputs(self):
        """uz, tilt_x, tilt_y (m, rad, runner), Fz (N), Mx, My (N m) on the runner,
        torque (N m, friction on the runner about +z), h_min (m), p_max (Pa), contact."""
        return self.coupling.outputs()


# ----------------------------------------------------------------------------- bodies
def CreateBearingBody(mbs, rotorItems, mass, inertia, polarInertia=None,
                      initialCoordinates=None, name="body"):
    """A rigid body for bearing housings and rings, appended to the rotor's object.

    Coordinates x, y (m), phi_x, phi_y (rad) of its centre, and the spin angle about z
    (rad) if ``polarInertia`` is given. It carries mass (kg), diametral ``inertia`` and
    ``polarInertia`` (kg m^2), and the rotor's gravity. Use it as ``housing=`` of
    ``CreateJournalBearing``; tie it to ground with Exudyn coordinate connectors on
    ``markers`` (e.g. ``ObjectConnectorCoordinateSpringDamper``).

    Returns dict with ``node``, ``dofs`` (object-local), ``markers`` (one
    ``MarkerNodeCoordinate`` per coordinate), ``spin`` (bool).
    """
    model = _model_of(mbs, rotorItems)
    m = _positive("mass", mass, "kg")
    Id = _positive("inertia", inertia, "kg m^2")
    diag = [m, m, Id, Id]
    if polarInertia is not None:
        diag.append(_positive("polarInertia", polarInertia, "kg m^2"))
    node, dofs = model.add_body(diag, name=name, initialCoordinates=initialCoordinates)
    markers = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=k))
               for k in range(len(diag))]
    return {"node": node, "dofs": dofs, "markers": markers, "spin": polarInertia is not None,
            "model": model}


# ----------------------------------------------------------------------------- journal
def CreateJournalBearing(mbs, rotorItems, station, film, housing=None, contactStiffness=None,
                         axialOffset=0.0, name="brg", filmTolerance=ONLINE_FILM_TOLERANCE):
    """Journal film between rotor station ``station`` (the journal) and its housing.

    Parameters
    ----------
    mbs : exudyn MainSystem
    rotorItems : dict returned by ``CreateRotor``
    station : int
        Rotor node carrying the journal; the film's centre plane sits ``axialOffset`` (m)
        along +z from it.
    film : JournalFilm
        The film (geometry, lubricant, grid, cavitation model, supply); owned by this
        bearing from now on (its history is advanced at accepted steps only).
    housing : None or dict
        None: the bore is ground. Otherwise a body from ``CreateBearingBody`` (or the
        ``ring`` entry of a ring bearing): the bore moves with it and receives the opposite
        loads; if the body has a spin coordinate, the bore turns with it.
    contactStiffness : float or None
        Solid-contact stiffness (N/m) once the journal axis leaves the clearance circle at
        a film edge (C1-smooth penalty); None: 2e9 N/m per m of film length; 0: none.
    name : str
    filmTolerance : float or None
        Tolerance of the film solves while the film runs in this element (-); default
        ``ONLINE_FILM_TOLERANCE`` = 1e-7 (elements/_coupling.py: the measurements behind
        it); None keeps the film's own.

    Returns
    -------
    dict with ``object`` (rotor object), ``station``, ``dofs`` (object-local dofs loaded),
    ``film``, ``bearing`` (JournalBearing: ``outputs()``, counters, state).
    """
    model = _model_of(mbs, rotorItems)
    _check_station(station, model.rotor)
    _check_tolerance(filmTolerance)
    if not (isinstance(axialOffset, (int, float)) and math.isfinite(axialOffset)):
        raise ValueError(f"axialOffset must be a finite length (m), got {axialOffset!r}")
    k_c = _contact_stiffness(contactStiffness, film) if isinstance(film, JournalFilm) else 0
    _claim_film(mbs, film, "film")
    sd = 5 * station + np.arange(4)
    As = _station_matrix(axialOffset)
    bore_spin = None
    if housing is None:
        dofs, A = sd, As
    else:
        if not (isinstance(housing, dict) and "dofs" in housing
                and housing.get("model") is model):
            raise ValueError("housing must be None or a body dict from CreateBearingBody "
                             "(or a ring bearing's 'ring') of the same rotor")
        hd = np.asarray(housing["dofs"], dtype=np.int64)
        dofs = np.concatenate([sd, hd])
        A = np.zeros((4, dofs.size))
        A[:, :4] = As
        A[:, 4:8] = -np.eye(4)
        if hd.size > 4:
            bore_spin = 8
    c = JournalCoupling(model, film, name, dofs, A, journal_spin="rotor", bore_spin=bore_spin,
                        contact_stiffness=k_c)
    el = JournalBearing(name, c)
    _register(mbs, model, el, (c,), filmTolerance)
    return {"object": model.object, "station": station, "dofs": dofs, "film": film,
            "bearing": el}


# ----------------------------------------------------------------------------- rings
def _groove_pressure(film):
    p = [s.pressure for s in film.supply if isinstance(s, CircumferentialGroove)]
    return max(p) if p else None


def _ring_bearing(mbs, rotorItems, station, innerFilm, outerFilm, ringMass, ringInertia,
                  ringPolarInertia, supplyPressure, contactStiffness, initialRingPosition,
                  name, filmTolerance):
    model = _model_of(mbs, rotorItems)
    _check_station(station, model.rotor)
    _check_tolerance(filmTolerance)
    m = _positive("ringMass", ringMass, "kg")
    Id = _positive("ringInertia", ringInertia, "kg m^2")
    full = ringPolarInertia is not None
    Ip = _positive("ringPolarInertia", ringPolarInertia, "kg m^2") if full else None
    for what, f in (("innerFilm", innerFilm), ("outerFilm", outerFilm)):
        if not isinstance(f, JournalFilm):
            raise ValueError(f"{what} must be a JournalFilm, got {type(f).__name__}")
    if innerFilm is outerFilm:
        raise ValueError("innerFilm and outerFilm must be two separate JournalFilm objects")
    if innerFilm.geometry.radius >= outerFilm.geometry.radius:
        raise ValueError(f"the inner film radius ({innerFilm.geometry.radius!r} m) must be "
                         f"smaller than the outer film radius ({outerFilm.geometry.radius!r} m)")
    if supplyPressure is not None and not (isinstance(supplyPressure, (int, float))
                                           and math.isfinite(supplyPressure)):
        raise ValueError(f"supplyPressure must be a finite gauge pressure (Pa) or None, got "
                         f"{supplyPressure!r}")
    k_c = _contact_stiffness(contactStiffness, outerFilm)
    k_ci = _contact_stiffness(contactStiffness, innerFilm)
    x0 = np.zeros(5 if full else 4)
    if initialRingPosition is not None:
        p = np.asarray(initialRingPosition, dtype=float).ravel()
        if p.size != 2 or not np.all(np.isfinite(p)):
            raise ValueError("initialRingPosition must be (x, y) in m")
        if math.hypot(*p) > outerFilm.geometry.clearance:
            raise ValueError("initialRingPosition lies outside the outer clearance")
        x0[:2] = p
    _claim_film(mbs, innerFilm, "innerFilm")
    _claim_film(mbs, outerFilm, "outerFilm")
    # oil path: the inner film's feeds are held at the outer film's groove pressure
    p_sup = supplyPressure if supplyPressure is not None else _groove_pressure(outerFilm)
    if p_sup is not None:
        if supplyPressure is not None and outerFilm.supply:
            set_supply_pressure(outerFilm, p_sup)
        if innerFilm.supply:
            set_supply_pressure(innerFilm, p_sup)
    diag = [m, m, Id, Id] + ([Ip] if full else [])
    node, rd = model.add_body(diag, name=f"{name}Ring", initialCoordinates=x0)
    markers = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=k))
               for k in range(len(diag))]
    sd = 5 * station + np.arange(4)
    # inner film: journal = shaft station, bore = ring (turning with the ring if full)
    di = np.concatenate([sd, rd])
    Ai = np.zeros((4, di.size))
    Ai[:, :4] = np.eye(4)
    Ai[:, 4:8] = -np.eye(4)
    inner = JournalCoupling(model, innerFilm, f"{name}.inner", di, Ai, journal_spin="rotor",
                            bore_spin=8 if full else None, contact_stiffness=k_ci)
    # outer squeeze film: journal = ring (spinning if full), bore = housing at rest
    Ao = np.zeros((4, rd.size))
    Ao[:, :4] = np.eye(4)
    outer = JournalCoupling(model, outerFilm, f"{name}.outer", rd, Ao,
                            journal_spin=4 if full else None, bore_spin=None,
                            contact_stiffness=k_c)
    el = RingBearing(name, inner, outer, node, rd, full)
    _register(mbs, model, el, (inner, outer), filmTolerance)
    ring = {"node": node, "dofs": rd, "markers": markers, "spin": full, "model": model}
    return {"object": model.object, "station": station, "ring": ring, "innerFilm": innerFilm,
            "outerFilm": outerFilm, "supplyPressure": p_sup, "bearing": el}


def CreateSemiFloatingRingBearing(mbs, rotorItems, station, innerFilm, outerFilm, ringMass,
                                  ringInertia, supplyPressure=None, contactStiffness=None,
                                  initialRingPosition=None, name="sfr",
                                  filmTolerance=ONLINE_FILM_TOLERANCE):
    """Semi-floating ring bearing (paper Figure 2): a bushing with radial and tilt motion,
    its rotation about the axis prevented, between two films.

    The bushing is its own ``NodeGenericODE2`` (x, y, phi_x, phi_y) appended to the rotor
    object (see the module docstring). The inner film (``innerFilm``, e.g. three-lobe)
    acts between the journal at ``station`` and the bushing bore (journal speed Omega(t),
    bore at rest); the outer squeeze film (``outerFilm``, with its circumferential groove)
    between the bushing (as journal, omega 0) and the housing (ground). Each film's loads
    act equal and opposite on its two bodies; the smooth contact penalty acts in both films
    (bushing on housing in the outer one).

    Oil path (simple model): the inner film's supply features (feed holes at the
    connecting channels) are held at the groove pressure of the outer film, i.e. the
    channels are taken as loss-free. The groove pressure is ``supplyPressure`` (gauge Pa;
    it then also overrides the outer film's groove) or, if None, the outer film's
    ``CircumferentialGroove`` pressure. A channel resistance (feed pressure falling with
    the inner film's supply flow) is not modelled.

    Parameters
    ----------
    ringMass : float
        Bushing mass (kg), > 0.
    ringInertia : float
        Diametral moment of inertia of the bushing about its centre (kg m^2), > 0.
    supplyPressure : float or None
        Groove (oil supply) gauge pressure (Pa).
    contactStiffness : float or None
        As in ``CreateJournalBearing`` (N/m), for both films.
    initialRingPosition : (x, y) or None
        Initial bushing centre (m), e.g. resting low in the housing for a static solve.
    filmTolerance : float or None
        As in ``CreateJournalBearing``, for both films.

    Returns
    -------
    dict with ``object``, ``station``, ``ring`` (``node``, ``dofs``, ``markers``),
    ``innerFilm``, ``outerFilm``, ``supplyPressure``, ``bearing`` (RingBearing).
    """
    return _ring_bearing(mbs, rotorItems, station, innerFilm, outerFilm, ringMass,
                         ringInertia, None, supplyPressure, contactStiffness,
                         initialRingPosition, name, filmTolerance)


def CreateFullFloatingRingBearing(mbs, rotorItems, station, innerFilm, outerFilm, ringMass,
                                  ringInertia, ringPolarInertia, supplyPressure=None,
                                  contactStiffness=None, initialRingPosition=None,
                                  name="ffr", filmTolerance=ONLINE_FILM_TOLERANCE):
    """Full-floating ring bearing: as ``CreateSemiFloatingRingBearing``, with the ring free
    to spin.

    The ring node has a fifth coordinate, its spin angle about +z (rad), whose rate is the
    ring speed; its inertia is ``ringPolarInertia`` (kg m^2). The ring speed follows from
    the friction torques: the inner film's bore torque (journal at Omega(t), bore = ring at
    its speed, its profile turning with the ring angle) and the outer film's journal torque
    (ring as the spinning journal, housing at rest): Ip d(omega_r)/dt = T_inner + T_outer.
    """
    return _ring_bearing(mbs, rotorItems, station, innerFilm, outerFilm, ringMass,
                         ringInertia, ringPolarInertia, supplyPressure, contactStiffness,
                         initialRingPosition, name, filmTolerance)


# ----------------------------------------------------------------------------- thrust
def CreateThrustBearing(mbs, rotorItems, station, bearing, name="thr",
                        filmTolerance=ONLINE_FILM_TOLERANCE):
    """Double-acting thrust bearing between the runner at ``station`` and ground.

    The runner moves with the station's axial displacement uz (m) and tilts phi_x, phi_y
    (rad), spinning at Omega(t); the films' net axial force (N) and tilting moments (N m)
    act on the station's uz, phi_x, phi_y (the housing is ground). The friction torque is
    reported in ``outputs()`` (the speed is prescribed). Jacobian by local finite
    differences in (uz, phi_x, phi_y) and their rates. ``filmTolerance``: as in
    ``CreateJournalBearing``, for both films.

    Returns dict with ``object``, ``station``, ``dofs``, ``bearing`` (ThrustBearing).
    """
    model = _model_of(mbs, rotorItems)
    _check_station(station, model.rotor)
    _check_tolerance(filmTolerance)
    if not isinstance(bearing, DoubleActingThrustBearing):
        raise ValueError(f"bearing must be a DoubleActingThrustBearing, got "
                         f"{type(bearing).__name__}")
    used = registry(mbs).setdefault("films", set())
    for f in (bearing.compressor, bearing.turbine):
        if id(f) in used:
            raise ValueError("this thrust film already belongs to another bearing")
        used.add(id(f))
    b = 5 * station
    dofs = np.array([b + _UZ, b + _PX, b + _PY])
    c = ThrustCoupling(model, bearing, name, dofs)
    el = ThrustBearing(name, c)
    _register(mbs, model, el, (c,), filmTolerance)
    return {"object": model.object, "station": station, "dofs": dofs, "bearing": el}
