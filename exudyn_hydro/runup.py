"""Run-up driver: static equilibrium, generalized-alpha run-up, result file, checkpoints.

One :class:`RunUp` drives a rotor built with :func:`exudyn_hydro.elements.CreateRotor` (and
any bearings on it) through its speed profile:

1. **Validation before the run** (``ValueError``): the speed profile gives finite Omega,
   dOmega/dt and angle over the whole run; the solver is implicit (explicit solvers need
   ~25x smaller steps with films and report NaN states as success); one Exudyn thread (two
   hung with Python user functions); step, end time, output and checkpoint periods positive
   and consistent.
2. **Static equilibrium** at Omega(t0) (``solve_static``): a damped Newton on the rotor
   object's residual f_gravity + f_user - K q (step limited to a quarter of the clearance /
   tilt play per iteration, halved while the residual grows or a film fails; accepted only
   with the residual below ``newtonTolerance`` times the total weight), then Exudyn's
   ``SolveStatic`` from there only if other objects or loads take part. Guess: semi-floating
   bushings resting on their housing contact (their outer squeeze film has no static
   stiffness), journals ``staticGuess`` of the inner clearance low, the shaft straight
   through them, thrust runners centred. Full-floating rings: the spin angle (no static
   stiffness) is held and the ring speed solved from the rings' torque balance instead. The
   films solve steady; gravity and the films enter, the unbalance (a rotating load) does
   not. A bushing left on its contact is then lifted rigidly with the whole model to
   ``contactLift`` of its clearance (the dynamic Newton fails on a film floored at a
   negative gap). The result becomes the initial state, plus an optional velocity
   perturbation.
3. **The run** in segments that end at the checkpoint times. Every segment is one
   ``mbs.SolveDynamic`` (generalized-alpha, modified Newton, relative and absolute tolerance
   1e-6; the rotor's pre-step asks for a Jacobian update when Omega moved by > 1 %). Exudyn
   writes its restart file (``solution.restart``) at the segment end; the driver stores that
   text together with every film's committed state (``get_state()``), any bearing's own
   ``get_state()``, the recorder position (rows written, next output time) and the Python-side
   rotor state in one ``<result>.checkpoint.npz`` (written to a temporary file, then
   ``os.replace``: a crash leaves the previous checkpoint intact). The next segment starts
   from that restart file (``continueIfAvailable``) -- the same path that :meth:`RunUp.run`
   with ``resume=True`` takes after an interruption, so a resumed run is the uninterrupted
   one.
4. **Recording** in a post-step function: every ``outputPeriod`` a row with time, speed,
   the chosen stations' coordinates and each bearing's ``outputs()`` (column names as in
   :mod:`exudyn_hydro.post.results`), appended to a :class:`~exudyn_hydro.post.ResultWriter`.
5. **Progress** on stderr: one line updated in place (``\\r``) with simulated time, speed,
   per cent done, wall time and time left (extrapolated from the rate of the run so far).
6. **Failure**: an exception inside a force function or a solver failure ends the run with a
   :class:`RunUpError` that says at what time (the last accepted step and the failing step),
   in which film (the film whose last solve did not converge, or whose output is not
   finite, or the one named in the exception) and why; the result set is closed with status
   ``"failed"`` and the same information (it stays readable with ``read_results``).

Bearings are passed as a dict ``name -> items`` (what ``CreateJournalBearing`` and friends
return, with an object under ``'bearing'``) or directly as objects; an object contributes

* ``outputs()`` -> dict of floats (or a dict of such dicts per film), recorded as
  ``<name>.<key>`` (or ``<name>.<film>.<key>``);
* its films, found as ``films`` (dict or sequence), or attributes ``film``, ``inner``,
  ``outer``, ``innerFilm``, ``outerFilm``, ``inner_film``, ``outer_film``, ``thrust``,
  ``compressor``, ``turbine`` that hold film solvers (anything with ``get_state`` /
  ``set_state`` / ``commit``); their clearances go into the metadata;
* optionally its own ``get_state()`` / ``set_state(state)`` (dict of arrays) for checkpoints.
"""
from __future__ import annotations

import functools
import math
import os
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import exudyn as exu

from .elements.rotor import (RotorModel, AddStepFunction, RotorSimulationSettings,
                             MAX_MODIFIED_NEWTON_ITERATIONS)
from .elements._coupling import held_differences
from .elements.predictor import predicted_accelerations
from .post.results import ResultWriter, result_paths
from .rotor.speed import check_speed_profile
from .rotor.timoshenko import DOFS_PER_NODE
from ._checks import check_positive, check_integer

__all__ = ["RunUp", "RunUpSettings", "RunUpError", "collect_films",
           "default_absolute_tolerance"]

_IMPLICIT = (exu.DynamicSolverType.GeneralizedAlpha, exu.DynamicSolverType.TrapezoidalIndex2)
_STATION_KEYS = ("ux", "uy", "phix", "phiy", "uz")
_STATION_UNITS = ("m", "m", "rad", "rad", "m")
_OUTPUT_UNITS = {"eps": "1", "ex": "m", "ey": "m", "Fx": "N", "Fy": "N", "Fz": "N",
                 "Mx": "N m", "My": "N m", "hmin": "m", "pmax": "Pa", "torque": "N m",
                 "contact": "1", "ux": "m", "uy": "m", "omega": "rad/s"}
_FILM_ATTRS = ("film", "coupling", "bearing", "inner", "outer", "innerFilm", "outerFilm",
               "inner_film", "outer_film", "thrust", "compressor", "turbine")
_SAME_PREFIX = ("film", "coupling", "bearing")
#: Default absolute Newton tolerance of the run-up steps per newton of total weight.
ABSOLUTE_TOLERANCE_WEIGHT = 1e-4
#: Tolerance (s) on the time of an Exudyn restart file against the checkpoint time: the
#: solver accumulates t by repeated addition of h (drift ~1e-14 s over 1e4 steps).
_TIME_SLACK = 1e-9


class RunUpError(RuntimeError):
    """A run-up that stopped: ``time`` (last accepted step, s), ``step_time`` (the failing
    step, s), ``film`` (name or None), ``reason`` (str), ``results`` (path of the set)."""

    def __init__(self, message, time=None, step_time=None, film=None, reason=None,
                 results=None):
        super().__init__(message)
        self.time = time
        self.step_time = step_time
        self.film = film
        self.reason = reason
        self.results = results


def default_absolute_tolerance(mbs, model):
    """``ABSOLUTE_TOLERANCE_WEIGHT`` times the weight (N) of a rotor object: the rotor's
    mass plus that of the bodies appended to it (rings, housings), at the model's gravity
    (9.81 m/s^2 if it has none)."""
    g = float(np.linalg.norm(getattr(model, "gravity", np.zeros(3))))
    mass = float(model.rotor.mass)
    k = model.rotor.n_dof
    for node in model.body_nodes:
        mass += float(model.M[k, k])            # a body's first coordinate: x, mass m
        k += len(mbs.GetNode(node)["referenceCoordinates"])
    return ABSOLUTE_TOLERANCE_WEIGHT * mass * (g if g > 0 else 9.81)


@dataclass
class RunUpSettings:
    """Settings of a run-up (SI units; camelCase like the other Exudyn-facing calls).

    Parameters
    ----------
    endTime : float or None
        End of the run (s); None: the end of the speed profile's ramp
        (``start_time + duration``).
    stepSize : float
        Constant generalized-alpha step (s). The notes: 1 % orbit error at 50 steps per
        revolution, 0.2 % at 100.
    outputPeriod : float or None
        Time between written rows (s), a multiple of the step in effect; None: every step.
    checkpointPeriod : float or None
        Simulated time between checkpoints (s); None: one segment, no checkpoint.
    resultPath : str or Path
        Stem of the result set (``<stem>.json``, ``<stem>.f64``); the checkpoint is
        ``<stem>.checkpoint.npz`` and Exudyn's working restart file ``<stem>.restart.txt``.
    overwrite : bool
        Replace an existing result set at a fresh start (False: an error).
    staticEquilibrium : bool
        Solve the static equilibrium at Omega(t0) first (True) or start from the coordinates
        given to ``CreateRotor``.
    staticGuess : float
        Initial guess of the static solve: every rotor station at uy = -staticGuess * c,
        with c the smallest journal clearance found among the bearings (0: start at zero).
    perturbation : dict or None
        ``{station: (vx, vy)}`` (m/s) added to the initial velocities after the static
        solve: a kick that starts free whirl (e.g. to watch its growth or decay).
    spectralRadius : float
        Generalized-alpha rho_inf. 0.6 (default): the stiff squeeze-film modes of light
        rings (damping / mass ~ 1e5..1e7 1/s, far beyond 1/h) alternate in sign from step
        to step and decay by rho_inf per step; at 0.9 they took ~65 steps after the
        static solve with Newton restarts in every step (turbocharger V1: 6.8 film
        solves per film and step over the first 0.02 s, 3.7 at 0.5, 4.2 at 0.7). The
        resolved modes are not affected measurably (the whirl-onset test passes at both).
        Keep 0.9 or more where the spin of a free Exudyn body matters: its numerical
        dissipation slowed a 900 rad/s rigid body by 1.7e-5 relative in 0.02 s at 0.6.
    newtonTolerance : float
        Relative Newton tolerance of the run-up steps (the residual against the step's
        initial one) and the static solve's tolerance (against the total weight).
    absoluteTolerance : float or None
        Absolute Newton tolerance (N) of the run-up steps; None: ``ABSOLUTE_TOLERANCE_WEIGHT``
        (1e-4) times the total weight of the rotor object (rotor and bearing bodies; at
        9.81 m/s^2 if the model has no gravity). Chosen against the time-step error
        (``scripts/bench_bearings.py --reference --time-step-error``; README,
        Benchmarks, session 14): on the semi-floating-ring bench (half-Sommerfeld films,
        400 steps after a release) 1e-4 moves the trajectory by 2.4e-9 m from a
        tight-Newton reference (1e-5: 3.1e-10 m), where halving the time step moves it
        by 9.2e-7 m (1.6e-7 m over the settled second half), and cuts the force calls
        per step from 3.51 to 2.52; the Jeffcott bench moves by 1.9e-9 m (1e-5: 2.5e-10)
        against 7.3e-6 m (7.8e-8 m); the fine V3 run-up's onset (0.3 s) is the same to
        the last digit.
    maxModifiedNewtonIterations : int
        Modified-Newton iterations before Exudyn renews the Jacobian (and, beyond them,
        at every further iteration of the step); ``RotorSimulationSettings``' default 3.
        In a half-Sommerfeld whirl 8 saved 20 % of the film iterations (V1 coarse, 0.5-0.6
        s: 152 against 189 per step); in a two-phase whirl it gained nothing (V2: 378
        against 374); before the whirl the counts do not change (README, Benchmarks).
    accelerationPredictor : bool
        Newton starts every step from the last step's accelerations instead of Exudyn's
        zero ones (``elements.predictor``): the same step solutions from nearer (first
        residual 0.1-0.2 N instead of 8 N on the semi-floating-ring bench).
    solverType : exudyn.DynamicSolverType
        Must be implicit (GeneralizedAlpha or TrapezoidalIndex2).
    numberOfThreads : int
        Exudyn threads; must be 1.
    progress : bool
        Show a progress line on stderr.
    progressInterval : float
        Wall-clock seconds between progress updates.
    metadata : dict
        Extra metadata for the result header (``model``, ``bearing_model``, ...).
    stationDofs : sequence of str
        Which station coordinates to record, of ``ux, uy, phix, phiy, uz``.
    contactLift : float or None
        Start of the run after a static equilibrium in which semi-floating bushings rest on
        their housing contact (their squeeze film has no static stiffness): the whole model
        (stations and bodies) is translated rigidly in x, y so that the deepest bushing
        sits at ``contactLift`` of its outer clearance (inner films, shaft bending and
        thrust film unchanged); the squeeze film then catches the bushing in the first
        steps. A film floored at a negative gap (bushing in contact) makes the dynamic
        Newton fail at once. None: start on the contact.
    """

    endTime: float | None = None
    stepSize: float = 5e-6
    outputPeriod: float | None = None
    checkpointPeriod: float | None = None
    resultPath: str | Path = "results/runup"
    overwrite: bool = True
    staticEquilibrium: bool = True
    staticGuess: float = 0.5
    perturbation: dict | None = None
    spectralRadius: float = 0.6
    newtonTolerance: float = 1e-6
    absoluteTolerance: float | None = None
    maxModifiedNewtonIterations: int = MAX_MODIFIED_NEWTON_ITERATIONS
    accelerationPredictor: bool = True
    solverType: object = exu.DynamicSolverType.GeneralizedAlpha
    numberOfThreads: int = 1
    progress: bool = True
    progressInterval: float = 2.0
    metadata: dict = field(default_factory=dict)
    stationDofs: tuple = ("ux", "uy")
    contactLift: float | None = 0.95


# ------------------------------------------------------------------------------ films
def _is_film(obj):
    return all(callable(getattr(obj, m, None)) for m in ("get_state", "set_state", "commit"))


def collect_films(obj, prefix):
    """Films of a bearing object as ``{name: film}`` (see the module docstring)."""
    if _is_film(obj) and not hasattr(obj, "outputs"):
        return {prefix: obj}
    found = {}
    films = getattr(obj, "films", None)
    if isinstance(films, dict):
        for k, f in films.items():
            found.update(collect_films(f, f"{prefix}.{k}"))
    elif isinstance(films, (list, tuple)):
        for k, f in enumerate(films):
            found.update(collect_films(f, f"{prefix}.{k}"))
    else:
        for a in _FILM_ATTRS:
            f = getattr(obj, a, None)
            if f is None or f is obj or callable(f):
                continue
            if _is_film(f) or hasattr(f, "compressor") or hasattr(f, "film"):
                found.update(collect_films(f, prefix if a in _SAME_PREFIX else f"{prefix}.{a}"))
    if not found and _is_film(obj):
        found[prefix] = obj
    return found


def _clearance(film):
    for attr in ("geometry", "geo"):
        g = getattr(film, attr, None)
        c = getattr(g, "clearance", None)
        if isinstance(c, (int, float)) and c > 0:
            return float(c)
    c = getattr(film, "total_clearance", None)
    return float(c) if isinstance(c, (int, float)) and c > 0 else None


def _flatten(prefix, d, out):
    for k, v in d.items():
        if isinstance(v, dict):
            _flatten(f"{prefix}.{k}", v, out)
        else:
            out[f"{prefix}.{_column_key(k)}"] = v
    return out


def _pack(prefix, state, out):
    """Flatten a nested state (dicts, lists, arrays, numbers) into npz keys ``prefix/key``;
    list items get the keys ``#0``, ``#1``, ..."""
    items = state.items() if isinstance(state, dict) else \
        ((f"#{i}", v) for i, v in enumerate(state))
    for k, v in items:
        if v is None:
            # left out: np.asarray(None) is an object array, which np.load refuses without
            # pickle; the reader's state.get(k) gives None back
            continue
        if isinstance(v, (dict, list, tuple)):
            _pack(f"{prefix}/{k}", v, out)
        else:
            out[f"{prefix}/{k}"] = np.asarray(v)
    return out


def _listify(node):
    if isinstance(node, dict):
        node = {k: _listify(v) for k, v in node.items()}
        if node and all(k.startswith("#") for k in node):
            return [node[f"#{i}"] for i in range(len(node))]
    return node


def _unpack(prefix, data):
    state = {}
    p = prefix + "/"
    for key in data.files:
        if key.startswith(p):
            node = state
            parts = key[len(p):].split("/")
            for part in parts[:-1]:
                node = node.setdefault(part, {})
            try:
                v = data[key]
            except ValueError:
                # an object array: a None that older checkpoints stored (e.g. the
                # frozen operator of a two-phase film); read back as absent
                continue
            node[parts[-1]] = v.item() if v.ndim == 0 else v
    return _listify(state)


#: Output keys of the bearing elements -> the result-file convention (post/results.py).
_RENAME = {"eccentricity": "eps", "h_min": "hmin", "p_max": "pmax",
           "torque_journal": "torque", "ring_x": "ring.ux", "ring_y": "ring.uy",
           "ring_phi_x": "ring.phix", "ring_phi_y": "ring.phiy", "ring_omega": "ring.omega"}


@functools.lru_cache(maxsize=None)
def _column_key(key):
    """``inner_h_min`` -> ``inner.hmin`` (film outputs of ring bearings), ``h_min`` -> ``hmin``."""
    for pre in ("inner_", "outer_"):
        if key.startswith(pre):
            return pre[:-1] + "." + _RENAME.get(key[len(pre):], key[len(pre):])
    return _RENAME.get(key, key)


def _restart_fields(text):
    """The ``key=value`` lines of an Exudyn restart file as a dict of strings."""
    return dict(line.split("=", 1) for line in text.splitlines()
                if "=" in line and not line.startswith("#"))


def _restart_vectors(text):
    """(ODE2 coordinates, ODE2 velocities) of an Exudyn restart file (None if absent)."""
    f = _restart_fields(text)
    return tuple(None if f.get(k) is None else
                 np.array([float(x) for x in f[k].split(",") if x]) for k in ("ODE2", "ODE2_t"))


def _restart_time(text):
    f = _restart_fields(text)
    if "time" not in f:
        raise ValueError("Exudyn restart file without a 'time=' line")
    return float(f["time"])


# ------------------------------------------------------------------------------ driver
class RunUp:
    """Run a rotor model through its speed profile (see the module docstring).

    Parameters
    ----------
    mbs : exudyn MainSystem holding the rotor (assembled here if needed).
    rotorItems : dict returned by ``CreateRotor(mbs, ...)``.
    settings : RunUpSettings
    stations : dict name -> station index, or a sequence of station indices (named
        ``s<i>``); the coordinates recorded per station are ``settings.stationDofs``.
        Default: every station.
    bearings : dict name -> bearing items (with ``'bearing'``) or bearing object.
        Default: every bearing element created in ``mbs`` (named by their ``name``).
    films : dict name -> extra film solvers to checkpoint (e.g. films inside your own
        force hooks); their clearances go into the metadata.
    """

    def __init__(self, mbs, rotorItems, settings=None, stations=None, bearings=None, films=None):
        model = rotorItems.get("model") if isinstance(rotorItems, dict) else None
        if not isinstance(model, RotorModel) or model.mbs is not mbs:
            raise ValueError("rotorItems must be the dict that CreateRotor(mbs, ...) returned "
                             "for this mbs")
        self.mbs = mbs
        self.items = rotorItems
        self.model = model
        self.settings = settings if settings is not None else RunUpSettings()
        if not isinstance(self.settings, RunUpSettings):
            raise ValueError(f"settings must be a RunUpSettings, got {type(settings).__name__}")
        n = model.rotor.n_nodes
        if stations is None or (not isinstance(stations, dict) and len(stations) == 0):
            # default: record every station
            stations = {f"s{i}": i for i in range(n)}
        if isinstance(stations, dict):
            st = dict(stations)
        else:
            st = {f"s{int(i)}": i for i in stations}
        for name, i in st.items():
            if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < n:
                raise ValueError(f"station {name!r}: {i!r} is not a rotor station (0..{n - 1})")
        self.stations = st
        if bearings is None:
            # default: every bearing element of this mbs, so that none is left out of the
            # records or the checkpoints
            from .elements.bearings import GetBearings
            bearings = {}
            for b in GetBearings(mbs):
                name = str(getattr(b, "name", "brg"))
                k, base = 1, name
                while name in bearings:
                    k += 1
                    name = f"{base}{k}"
                bearings[name] = b
        self.bearings = {}
        for name, b in bearings.items():
            obj = b.get("bearing") if isinstance(b, dict) else b
            if obj is None or not callable(getattr(obj, "outputs", None)):
                raise ValueError(f"bearing {name!r} has no object with outputs() (pass the "
                                 f"dict that Create...Bearing returned, or the object)")
            self.bearings[str(name)] = obj
        self.films = {}
        for name, obj in self.bearings.items():
            self.films.update(collect_films(obj, name))
        # checkpoint state: a bearing's own get_state/set_state (film fields plus its commit
        # time), else its films one by one
        self._state_bearings = {n: b for n, b in self.bearings.items()
                                if callable(getattr(b, "get_state", None))
                                and callable(getattr(b, "set_state", None)) and not _is_film(b)}
        self._state_films = {n: f for n, f in self.films.items()
                             if n.split(".")[0] not in self._state_bearings}
        for name, f in (films or {}).items():
            if not _is_film(f):
                raise ValueError(f"films[{name!r}] has no get_state/set_state/commit")
            self.films[str(name)] = f
            self._state_films[str(name)] = f
        stem = result_paths(self.settings.resultPath)[0].with_suffix("")
        self.result_stem = stem
        self.checkpoint_path = stem.with_name(stem.name + ".checkpoint.npz")
        self.restart_path = stem.with_name(stem.name + ".restart.txt")
        self.writer = None
        self.columns = None
        self._installed = False
        self._t_last = None          # last accepted step time
        self._i_out = 0
        self._wall0 = None
        self._wall_last = 0.0
        self._t_start_run = 0.0
        self.timings = {}

    # ---------------------------------------------------------------- validation
    def _times(self):
        s = self.settings
        sp = self.model.speed_profile
        t_end = s.endTime
        if t_end is None:
            d = getattr(sp, "duration", None)
            if d is None:
                raise ValueError("settings.endTime is None and the speed profile has no "
                                 "duration; give endTime (s)")
            t_end = float(getattr(sp, "start_time", 0.0)) + float(d)
        return float(t_end)

    def validate(self):
        """Check the settings and the speed profile before anything runs (ValueError)."""
        s = self.settings
        if s.solverType not in _IMPLICIT:
            raise ValueError(f"solverType must be implicit (GeneralizedAlpha or "
                             f"TrapezoidalIndex2): explicit solvers need steps ~25x smaller "
                             f"with bearing films and report NaN states as success; got "
                             f"{s.solverType}")
        if s.numberOfThreads != 1:
            raise ValueError(f"numberOfThreads must be 1 with Python user functions (2 "
                             f"threads hung); parallelise inside numba instead; got "
                             f"{s.numberOfThreads!r}")
        for name in ("stepSize",):
            v = getattr(s, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0 (s), got {v!r}")
        t_end = self._times()
        if not (math.isfinite(t_end) and t_end > 0):
            raise ValueError(f"endTime must be a finite number > 0 (s), got {t_end!r}")
        if s.stepSize > t_end:
            raise ValueError(f"stepSize {s.stepSize!r} s exceeds endTime {t_end!r} s")
        for name in ("outputPeriod", "checkpointPeriod"):
            v = getattr(s, name)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v)
                                      and v >= s.stepSize):
                raise ValueError(f"{name} must be None or a finite number >= stepSize "
                                 f"({s.stepSize} s), got {v!r}")
        if s.absoluteTolerance is not None:
            check_positive("absoluteTolerance", s.absoluteTolerance, "(N), or None")
        check_integer("maxModifiedNewtonIterations", s.maxModifiedNewtonIterations, 1)
        if not (isinstance(s.staticGuess, (int, float)) and 0.0 <= s.staticGuess < 1.0):
            raise ValueError(f"staticGuess must lie in [0, 1) (of the clearance), got "
                             f"{s.staticGuess!r}")
        sp = self.model.speed_profile
        check_speed_profile(sp)
        for t in np.linspace(0.0, t_end, 257):
            for m in ("omega", "acceleration", "angle"):
                v = getattr(sp, m)(float(t))
                if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v)):
                    raise ValueError(f"speed profile {m}({t:.6g}) is not finite: {v!r}")
        if s.perturbation is not None:
            for st, v in dict(s.perturbation).items():
                self.model.station_dofs(st)
                a = np.asarray(v, dtype=float)
                if a.shape != (2,) or not np.all(np.isfinite(a)):
                    raise ValueError(f"perturbation[{st}] must be (vx, vy) finite (m/s), "
                                     f"got {v!r}")
        return t_end

    # ---------------------------------------------------------------- set-up
    def _columns(self):
        cols, units = ["t", "omega"], ["s", "rad/s"]
        self._station_sel = []
        for name, i in self.stations.items():
            for key in self.settings.stationDofs:
                if key not in _STATION_KEYS:
                    raise ValueError(f"stationDofs: {key!r} is not one of {_STATION_KEYS}")
                k = _STATION_KEYS.index(key)
                cols.append(f"{name}.{key}")
                units.append(_STATION_UNITS[k])
                self._station_sel.append((self.items["nodes"][i], k))
        self._bearing_keys = {}
        for name, b in self.bearings.items():
            flat = _flatten(name, b.outputs(), {})
            self._bearing_keys[name] = list(flat)
            for c in flat:
                cols.append(c)
                units.append(_OUTPUT_UNITS.get(c.rsplit(".", 1)[-1], ""))
        return cols, units

    def _metadata(self, t_end):
        sp = self.model.speed_profile
        films = {}
        for name, f in self.films.items():
            info = {"bearing": name.split(".")[0],
                    "kind": "thrust" if "thrust" in type(f).__name__.lower() else "journal"}
            c = _clearance(f)
            if c is not None:
                info["clearance"] = c
            cav = getattr(f, "cavitation", None)
            if cav is not None:
                info["cavitation"] = str(cav)
            films[name] = info
        om = [abs(sp.omega(float(t))) for t in np.linspace(0.0, t_end, 257)]
        s = self.settings
        out_period = self._n_out * self._h
        from . import __version__
        meta = {"stations": list(self.stations), "station_index": dict(self.stations),
                "bearings": list(self.bearings), "films": films,
                "sample_rate": 1.0 / out_period, "omega_max": max(om),
                "omega_start": sp.omega(0.0), "run_up_time": t_end,
                "step_size": self._h, "exudyn_hydro": __version__,
                "exudyn": getattr(exu, "__version__", "")}
        meta.update(s.metadata or {})
        return meta

    def _install(self):
        if self._installed:
            return
        AddStepFunction(self.mbs, preStep=self._pre_step, postStep=self._post_step)
        self._installed = True

    def _min_clearance(self):
        cs = [_clearance(f) for f in self.films.values()]
        cs = [c for c in cs if c is not None]
        return min(cs) if cs else 0.0

    # ---------------------------------------------------------------- step functions
    def _pre_step(self, mbs, t):
        self._t_step = t
        return True

    def _post_step(self, mbs, t):
        self._t_last = t
        if self.writer is None:
            return True
        # a row at the first accepted step at or past each output time i * n_out * h;
        # after an adaptive step reduction the steps leave the grid t = i h, and a row
        # then lands on the first step past the output time (post.spectra resamples
        # non-uniform rows)
        period = self._n_out * self._h
        i = int(math.floor(t / period + 1e-6)) * self._n_out
        if i > self._i_out:
            self._record(t)
            self._i_out = i
        if self.settings.progress:
            self._progress(t)
        return True

    def _row(self, t):
        mbs = self.mbs
        row = [t, self.model.speed_profile.omega(t)]
        cache = {}
        for node, k in self._station_sel:
            q = cache.get(node)
            if q is None:
                q = cache[node] = mbs.GetNodeOutput(node, exu.OutputVariableType.Coordinates)
            row.append(q[k])
        for name, b in self.bearings.items():
            flat = _flatten(name, b.outputs(), {})
            row.extend(float(flat.get(c, math.nan)) for c in self._bearing_keys[name])
        return row

    def _record(self, t):
        self.writer.append(self._row(t))

    def _progress(self, t, final=False):
        now = _time.perf_counter()
        if not final and now - self._wall_last < self.settings.progressInterval:
            return
        self._wall_last = now
        t_end = self._t_end
        done = (t - self._t_start_run) / max(t_end - self._t_start_run, 1e-300)
        wall = now - self._wall0
        left = wall * (1.0 - done) / done if done > 0 else math.inf
        om = self.model.speed_profile.omega(t)
        msg = (f"\rrun-up t = {t:.5f} / {t_end:.5f} s  Omega = {om * 30 / math.pi:8.0f} rpm  "
               f"{100 * t / t_end:5.1f} %  elapsed {_fmt(wall)}  left {_fmt(left)}   ")
        sys.stderr.write(msg + ("\n" if final else ""))
        sys.stderr.flush()

    # ---------------------------------------------------------------- static equilibrium
    def _initial_from_restart(self):
        """Set the nodes' initial coordinates and velocities to the restart file's state.

        Exudyn evaluates the force function once at the initial coordinates before it
        continues from the restart file: left at the static equilibrium (or, resumed, at
        the model's build state, a journal outside its clearance in the turbocharger),
        that is a film solve at a state the run is not in, which can fail (the fine-grid
        V2 run-up stopped so at t = 0.95 s)."""
        if not self.restart_path.exists():
            return
        q, v = _restart_vectors(self.restart_path.read_text())
        if q is None or v is None:
            return
        qs, vs = [], []
        for n in self._all_nodes():
            i0 = self.mbs.GetNodeODE2Index(n)
            k = len(self.mbs.GetNode(n)["referenceCoordinates"])
            if i0 + k > q.size:
                return
            qs.append(q[i0:i0 + k])
            vs.append(v[i0:i0 + k])
        self._set_nodes(qs, vs)

    def _all_nodes(self):
        """Every node of the rotor object: the stations, then the added bodies (rings,
        housings) in object dof order."""
        nodes = list(getattr(self.model, "nodes", None) or self.items["nodes"])
        return nodes + [n for n in getattr(self.model, "body_nodes", ()) if n not in nodes]

    def _node_q(self, configuration=exu.ConfigurationType.Current):
        return [np.array(self.mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates,
                                                configuration=configuration))
                for n in self._all_nodes()]

    # -- static equilibrium: guess ----------------------------------------------------
    def _ring_bearings(self):
        return [b for b in self.bearings.values()
                if getattr(b, "node", None) is not None and hasattr(b, "inner")
                and hasattr(b, "outer") and hasattr(b.inner, "dofs")]

    def _support_reactions(self, stations):
        """Gravity reactions (N, along the gravity direction) of a rigid rotor on supports
        at ``stations``: force and moment balance of the stations' gravity loads (least
        norm for more than two supports)."""
        model = self.model
        g = np.asarray(getattr(model, "gravity", np.zeros(3)), dtype=float)[:2]
        gn = float(np.hypot(*g))
        if gn == 0.0 or not stations:
            return np.zeros(len(stations)), np.zeros(2)
        ghat = g / gn
        z = np.asarray(model.rotor.node_z, dtype=float)
        fg = np.asarray(model.f_gravity, dtype=float)
        n = model.rotor.n_nodes
        w = np.array([fg[DOFS_PER_NODE * i] * ghat[0] + fg[DOFS_PER_NODE * i + 1] * ghat[1]
                      for i in range(n)])
        zs = z[list(stations)]
        A = np.vstack([np.ones(len(stations)), zs])
        b = np.array([w.sum(), (w * z).sum()])
        R = np.linalg.lstsq(A, b, rcond=None)[0] if len(stations) > 1 else b[:1]
        return R, ghat

    def _guess(self):
        """Initial coordinates per node (stations, then bodies) for the static solve.

        With ``staticGuess`` g > 0: a semi-floating ring (no spin dof) rests on its housing
        contact (its outer squeeze film has no static stiffness), pressed in by its share
        of the rotor weight plus its own (inverse of the smooth contact penalty); a
        full-floating ring (spinning: its outer film carries) sits at g of its outer
        clearance; the journal sits g of the inner clearance below the ring; a plain
        journal g of its clearance low. The shaft is a straight line through the journal
        positions (no bending, tilt = slope), its axial coordinates at zero (thrust runner
        centred). Directions along gravity (-y without gravity).
        """
        g = self.settings.staticGuess
        q = self._node_q(exu.ConfigurationType.Initial)
        if g <= 0:
            return q
        model = self.model
        nodes = self._all_nodes()
        n_st = model.rotor.n_nodes
        rings = self._ring_bearings()
        journals = [b for b in self.bearings.values()
                    if b not in rings and hasattr(getattr(b, "coupling", None), "A")
                    and getattr(b.coupling, "dofs", np.zeros(0)).size == 4]
        st_of = {}
        for b in rings:
            st_of[id(b)] = int(b.inner.dofs[0]) // DOFS_PER_NODE
        for b in journals:
            st_of[id(b)] = int(b.coupling.dofs[0]) // DOFS_PER_NODE
        sup = rings + journals
        R, ghat = self._support_reactions([st_of[id(b)] for b in sup])
        if not np.any(ghat):
            ghat = np.array([0.0, -1.0])
        body_index = {n: i for i, n in enumerate(nodes)}
        pts = []                                   # (z, position of the journal centre)
        z = np.asarray(model.rotor.node_z, dtype=float)
        for k, b in enumerate(sup):
            st = st_of[id(b)]
            if b in rings:
                ci, co = b.inner.clearance, b.outer.clearance
                qr = q[body_index[b.node]]
                qr[:] = 0.0
                if getattr(b, "full_floating", False):
                    r_pos = g * co
                else:
                    # load on the bushing contact: its share plus its own weight, at two
                    # film edges of k/2 each, through the C1 penalty (quadratic below delta)
                    m_r = float(model.M[b.dofs[0], b.dofs[0]])
                    F = max(float(R[k]), 0.0) + m_r * float(np.hypot(*model.gravity[:2]))
                    kc, dl = b.outer.contact_stiffness, b.outer.contact_delta
                    if kc > 0.0 and F > 0.0:
                        d = F / kc + 0.5 * dl
                        if d < dl:
                            d = math.sqrt(2.0 * dl * F / kc)
                    else:
                        d = 0.0
                    r_pos = co + d
                qr[0:2] = r_pos * ghat
                pts.append((z[st], (r_pos + g * ci) * ghat))
            else:
                pts.append((z[st], g * b.coupling.clearance * ghat))
        if not pts:                                # no film bearings: the old guess
            drop = g * self._min_clearance()
            for i in range(n_st):
                q[i][1] = -drop
            return q
        zp = np.array([p[0] for p in pts])
        xy = np.array([p[1] for p in pts])
        if len(pts) > 1 and np.ptp(zp) > 0:
            cx = np.polyfit(zp, xy[:, 0], 1)
            cy = np.polyfit(zp, xy[:, 1], 1)
        else:
            cx = np.array([0.0, xy[:, 0].mean()])
            cy = np.array([0.0, xy[:, 1].mean()])
        for i in range(n_st):
            qi = q[i]
            qi[0] = cx[0] * z[i] + cx[1]
            qi[1] = cy[0] * z[i] + cy[1]
            qi[2] = -cy[0]            # (ux + a phi_y, uy - a phi_x) along z
            qi[3] = cx[0]
            qi[4] = 0.0
        return q

    # -- static equilibrium: residual and Newton --------------------------------------
    def _spin_dofs(self):
        """Object-local spin-angle dofs of full-floating rings (no static stiffness: held;
        their rates are unknowns of the torque balance instead)."""
        out = []
        for b in self._ring_bearings():
            if getattr(b, "full_floating", False) and len(b.dofs) > 4:
                out.append(int(b.dofs[4]))
        return out

    def _static_residual(self, t, q, v):
        """r = f_gravity + f_user(t, q, v) - K q - D v over the rotor object's dofs (N, N m):
        zero at a (steady) equilibrium. The unbalance is left out by the caller."""
        m = self.model
        return m.f_gravity + m.rhs(t, q, v) - m.K @ q - m.damping_matrix @ v

    def _static_scales(self):
        """Per-dof length / angle / rate scales for step limits and convergence."""
        m = self.model
        n = m.n_dof
        journal_c = [c for c in (_clearance(f) for f in self.films.values()
                                 if "thrust" not in type(f).__name__.lower()) if c]
        c = min(journal_c) if journal_c else (self._min_clearance() or 1e-4)
        axial = [b.coupling.bearing.total_clearance for b in self.bearings.values()
                 if hasattr(getattr(b, "coupling", None), "bearing")]
        ca = min(axial) if axial else c
        r_thr = [b.coupling._scale[1] for b in self.bearings.values()
                 if hasattr(getattr(b, "coupling", None), "bearing")]
        # tilt scale: the thrust runner's tilt play (gap / outer radius), else c / 0.1 m
        tilt = min(0.5 * ca / r_thr[0], c / 0.1) if r_thr else c / 0.1
        s = np.empty(n)
        for i in range(m.rotor.n_nodes):
            b = DOFS_PER_NODE * i
            s[b:b + 5] = (c, c, tilt, tilt, ca)
        for b in self._ring_bearings():
            d = np.asarray(b.dofs)
            s[d[0]] = s[d[1]] = c
            s[d[2]] = s[d[3]] = tilt
            if d.size > 4:
                s[d[4]] = 1.0
        return s, c

    def _static_newton(self, t0, max_iter=60, max_step=0.25):
        """Damped Newton on the rotor object's static residual from the node guess.

        Unknowns: every object dof except the full-floating rings' spin angles, whose rates
        are unknowns instead (torque balance of the ring at steady spin). Each step is
        limited to ``max_step`` of the per-dof scales (clearance, tilt play) and halved
        while the scaled residual grows or a film fails. Returns (q, v, info)."""
        m = self.model
        mbs = self.mbs
        n = m.n_dof
        q = np.concatenate(self._guess())
        v = np.zeros(n)
        spin = self._spin_dofs()
        if spin:
            # ring speed guess: Petroff torque balance (concentric films, equal viscosity)
            om = m.speed_profile.omega(t0)
            for b in self._ring_bearings():
                if getattr(b, "full_floating", False) and len(b.dofs) > 4:
                    gi, go = b.inner.film.geometry, b.outer.film.geometry
                    k = (go.radius / gi.radius) ** 3 * (go.length / gi.length) \
                        * (gi.clearance / go.clearance)
                    v[int(b.dofs[4])] = om / (1.0 + k)
        free = np.array([i for i in range(n) if i not in spin], dtype=np.int64)
        spin = np.array(spin, dtype=np.int64)
        scale, c = self._static_scales()
        zref = max(float(np.ptp(m.rotor.node_z)), 1e-3)
        w_res = scale.copy()                    # residual weights: work per scale (J)
        w_res[spin] = c / zref
        F_ref = max(float(np.sum(np.abs(m.f_gravity))), 1.0)
        tol = max(self.settings.newtonTolerance, 1e-9)

        def unknowns_to_state(x):
            qq, vv = q.copy(), v.copy()
            qq[free] = x[:free.size]
            vv[spin] = x[free.size:]
            return qq, vv

        def residual(x):
            qq, vv = unknowns_to_state(x)
            r = self._static_residual(t0, qq, vv)
            return np.concatenate([r[free], r[spin]])

        def merit(r):
            return float(np.linalg.norm(r * wx))

        x = np.concatenate([q[free], v[spin]])
        sx = np.concatenate([scale[free], np.maximum(np.abs(v[spin]), 1.0)])
        wx = np.concatenate([w_res[free], w_res[spin]])
        r = residual(x)
        phi = merit(r)
        info = {"iterations": 0, "halvings": 0}
        for it in range(max_iter):
            qq, vv = unknowns_to_state(x)
            r_full = self._static_residual(t0, qq, vv)   # base state for the Jacobian
            Jq = m.K + m.jacobian_user_function(mbs, t0, m.object, qq, vv, 1.0, 0.0)
            J = np.empty((x.size, x.size))
            J[:free.size, :free.size] = Jq[np.ix_(free, free)]
            J[free.size:, :free.size] = Jq[np.ix_(spin, free)]
            if spin.size:
                Jv = m.damping_matrix + m.jacobian_user_function(mbs, t0, m.object, qq, vv,
                                                                0.0, 1.0)
                J[:free.size, free.size:] = Jv[np.ix_(free, spin)]
                J[free.size:, free.size:] = Jv[np.ix_(spin, spin)]
            r = np.concatenate([r_full[free], r_full[spin]])
            # dr/dx = -J  ->  dx = J^-1 r (scaled columns for conditioning)
            try:
                dx = sx * np.linalg.solve(J * sx[None, :], r)
            except np.linalg.LinAlgError:
                dx = sx * np.linalg.lstsq(J * sx[None, :], r, rcond=1e-12)[0]
            big = float(np.max(np.abs(dx / sx)))
            lam = min(1.0, max_step / big) if big > 0 else 1.0
            accepted = False
            for _ in range(12):
                try:
                    r_new = residual(x + lam * dx)
                    ok = np.all(np.isfinite(r_new))
                except Exception:           # a film that does not converge there
                    ok = False
                if ok and (merit(r_new) < phi or lam * big < 1e-3):
                    accepted = True
                    break
                lam *= 0.5
                info["halvings"] += 1
            if not accepted:
                raise RuntimeError(f"static Newton stalled at iteration {it} (no decrease "
                                   f"of the residual along the Newton step)")
            x = x + lam * dx
            r = r_new
            phi = merit(r)
            info["iterations"] = it + 1
            step = lam * big
            if step < 1e-6 and self._static_converged(r, free, spin, F_ref, zref, tol):
                break
        else:
            raise RuntimeError(f"static Newton did not converge in {max_iter} iterations "
                               f"(last scaled step {step:.3g})")
        qq, vv = unknowns_to_state(x)
        r_full = self._static_residual(t0, qq, vv)
        info["residual_force"] = float(np.max(np.abs(r_full[free]))) if free.size else 0.0
        info["residual_torque"] = float(np.max(np.abs(r_full[spin]))) if spin.size else 0.0
        info["residual_force_ref"] = F_ref
        return qq, vv, info

    def _static_converged(self, r, free, spin, F_ref, zref, tol):
        m = self.model
        # forces (N) against tol * total weight; moments (N m) against tol * weight * span
        rot = np.zeros(m.n_dof, dtype=bool)
        for i in range(m.rotor.n_nodes):
            rot[DOFS_PER_NODE * i + 2: DOFS_PER_NODE * i + 4] = True
        for b in self._ring_bearings():
            rot[np.asarray(b.dofs)[2:4]] = True
        rf = r[:free.size]
        lim = np.where(rot[free], tol * F_ref * zref, tol * F_ref)
        if np.any(np.abs(rf) > lim):
            return False
        return bool(np.all(np.abs(r[free.size:]) <= tol * F_ref * zref))

    def _exudyn_only_rotor(self):
        """True if the rotor object is the only object with forces in the mbs (then the
        rotor residual is the whole static residual)."""
        sd = self.mbs.systemData
        return sd.NumberOfObjects() == 1 and sd.NumberOfLoads() == 0

    def _exudyn_solve_static(self):
        s = self.settings
        ss = exu.SimulationSettings()
        ss.staticSolver.newton.relativeTolerance = s.newtonTolerance
        ss.staticSolver.newton.absoluteTolerance = s.newtonTolerance
        ss.staticSolver.newton.useModifiedNewton = False
        ss.staticSolver.useLoadFactor = False
        ss.staticSolver.numberOfLoadSteps = 1
        # the static solver's time runs loadStepStart -> + loadStepDuration (default 0 -> 1 s):
        # user functions would see Omega(1 s); keep the static time at t = 0
        ss.staticSolver.loadStepStart = 0.0
        ss.staticSolver.loadStepDuration = 1e-12
        ss.staticSolver.verboseMode = 0
        ss.solution.file.write = False
        ss.parallel.numberOfThreads = 1
        ss.show.computationTime = False
        ss.show.statistics = False
        return self.mbs.SolveStatic(ss)

    def solve_static(self):
        """Static equilibrium at Omega(0) from the guess; becomes the initial state.

        A damped Newton on the rotor object's residual (``_static_newton``: step limits in
        units of the clearances, backtracking; full-floating rings at steady spin, their
        speed from their torque balance), then -- only if other Exudyn objects or loads
        take part -- Exudyn's ``SolveStatic`` from there. The result is accepted only if
        the residual of the rotor object is below ``newtonTolerance`` times the total
        weight (moments: times the rotor length)."""
        mbs = self.mbs
        model = self.model
        s = self.settings
        t0 = _time.perf_counter()
        # the unbalance is a rotating load, not part of the static equilibrium
        unbalances, model._unbalances = model._unbalances, []
        model.static_mode = True     # films solve steady (dt = inf) during the static solve
        try:
            try:
                q_all, v_all, info = self._static_newton(0.0)
            except RunUpError:
                raise
            except Exception as e:
                film, why = self._diagnose(e)
                raise RunUpError("static equilibrium failed" + (f" in film '{film}'" if film
                                                                 else "") + f": {why}",
                                 time=0.0, film=film, reason=why) from e
            sizes = [len(x) for x in self._node_q(exu.ConfigurationType.Initial)]
            split = np.cumsum(sizes)[:-1]
            self._set_nodes(np.split(q_all, split), np.split(v_all, split))
            if not self._exudyn_only_rotor():
                try:
                    ok = self._exudyn_solve_static()
                except Exception as e:
                    film, why = self._diagnose(e)
                    raise RunUpError("static equilibrium failed" + (f" in film '{film}'" if
                                     film else "") + f": {why}", time=0.0, film=film,
                                     reason=why) from e
                if not ok:
                    raise RunUpError("static equilibrium did not converge (Exudyn SolveStatic "
                                     "from the rotor's own equilibrium); give a better guess "
                                     "(staticGuess) or initial coordinates", time=0.0,
                                     reason="SolveStatic failed")
                q_all = np.concatenate(self._node_q())
        finally:
            model._unbalances = unbalances
            model.static_mode = False
        info["film_evaluations"] = {n: int(getattr(b, "film_evaluations", 0))
                                    for n, b in self.bearings.items()}
        self.static_info = info
        self.timings["static"] = _time.perf_counter() - t0
        sizes = [len(x) for x in self._node_q(exu.ConfigurationType.Initial)]
        split = np.cumsum(sizes)[:-1]
        q = np.split(q_all, split)
        v = np.split(v_all, split)
        if s.perturbation:
            index = {n: i for i, n in enumerate(self._all_nodes())}
            for st, dv in dict(s.perturbation).items():
                i = index[self.items["nodes"][st]]
                v[i][0] += dv[0]
                v[i][1] += dv[1]
        self._lift_off_contact(q)
        self._set_nodes(q, v)
        # the films at the equilibrium itself (not a Jacobian perturbation), committed at t0
        qa, va = model.coordinates(exu.ConfigurationType.Initial)
        if model._forces:
            model.rhs(0.0, qa, va)
        for b in self.bearings.values():
            for c in getattr(b, "couplings", ()):
                c.post_step(mbs, 0.0)
        for name, f in self.films.items():
            if not any(getattr(b, "couplings", ()) for n, b in self.bearings.items()
                       if name.split(".")[0] == n):
                if getattr(f, "_solved", True):
                    f.commit()
        return q

    def _lift_off_contact(self, q):
        """Rigid x, y translation of all nodes (in place) that brings the deepest bushing
        in housing contact to ``contactLift`` of its outer clearance (see RunUpSettings)."""
        lift = self.settings.contactLift
        if lift is None:
            return None
        nodes = self._all_nodes()
        index = {n: i for i, n in enumerate(nodes)}
        best = None
        for b in self._ring_bearings():
            if getattr(b, "full_floating", False):
                continue
            qr = q[index[b.node]]
            e = float(np.hypot(qr[0], qr[1]))
            co = b.outer.clearance
            if e > lift * co and (best is None or e / co > best[0]):
                best = (e / co, qr[0:2].copy(), co)
        if best is None:
            return None
        ratio, p, co = best
        shift = -(1.0 - lift / ratio) * p
        for i, x in enumerate(q):
            x[0:2] += shift
        self.static_info["lift"] = [float(shift[0]), float(shift[1])]
        return shift

    def _set_nodes(self, q, v):
        mbs = self.mbs
        for i, n in enumerate(self._all_nodes()):
            if q is not None:
                mbs.SetNodeParameter(n, "initialCoordinates", [float(x) for x in q[i]])
            if v is not None:
                mbs.SetNodeParameter(n, "initialCoordinates_t", [float(x) for x in v[i]])
        mbs.Assemble()

    # ---------------------------------------------------------------- checkpoints
    def _save_checkpoint(self, t):
        text = self.restart_path.read_text()
        t_file = _restart_time(text)
        if abs(t_file - t) > _TIME_SLACK + 1e-6 * self.settings.stepSize:
            raise RuntimeError(f"Exudyn's restart file is at t = {t_file!r} s, expected the "
                               f"segment end {t!r} s")
        self.writer.flush(fsync=True)
        data = {"time": np.float64(t), "restart_text": np.array(text),
                "n_rows": np.int64(self.writer.n_rows),
                "last_output_step": np.int64(self._i_out),
                "omega_jac": np.float64(np.nan if self.model._omega_jac is None
                                        else self.model._omega_jac),
                "film_names": np.array(sorted(self._state_films), dtype=str),
                "bearing_names": np.array(sorted(self._state_bearings), dtype=str)}
        for name, f in self._state_films.items():
            _pack(f"film:{name}", f.get_state(), data)
        for name, b in self._state_bearings.items():
            _pack(f"bearing:{name}", b.get_state(), data)
        tmp = self.checkpoint_path.with_name(self.checkpoint_path.name + ".tmp.npz")
        np.savez(tmp, **data)
        os.replace(tmp, self.checkpoint_path)

    def _load_checkpoint(self):
        with np.load(self.checkpoint_path, allow_pickle=False) as data:
            names = sorted(str(n) for n in data["film_names"])
            bnames = sorted(str(n) for n in data["bearing_names"])
            if names != sorted(self._state_films) or bnames != sorted(self._state_bearings):
                raise ValueError(f"checkpoint {self.checkpoint_path} holds films {names} and "
                                 f"bearings {bnames}; the model has {sorted(self._state_films)}"
                                 f" and {sorted(self._state_bearings)}: not the same model")
            for name, f in self._state_films.items():
                f.set_state(_unpack(f"film:{name}", data))
            for name, b in self._state_bearings.items():
                b.set_state(_unpack(f"bearing:{name}", data))
            self.restart_path.write_text(str(data["restart_text"]))
            oj = float(data["omega_jac"])
            self.model._omega_jac = None if math.isnan(oj) else oj
            return float(data["time"]), int(data["last_output_step"])

    # ---------------------------------------------------------------- run
    def run(self, resume=False, stopAfter=None):
        """Static equilibrium (fresh start) and the run-up; returns the result stem (Path).

        ``resume``: continue from ``<stem>.checkpoint.npz`` if it exists (the model must be
        built again the same way; static equilibrium is skipped), else start fresh.
        ``stopAfter`` (s): stop after the first checkpoint at or beyond this time, as if
        the run were interrupted there (the result set stays ``"running"``); for tests and
        for splitting a long run over several jobs.
        """
        t_end = self.validate()
        self._t_end = t_end
        s = self.settings
        # one step size for the whole run: t_end / N, so that every segment has the same h
        self._n_steps = max(1, int(round(t_end / s.stepSize)))
        self._h = t_end / self._n_steps
        self._n_out = max(1, int(round((s.outputPeriod or s.stepSize) / self._h)))
        mbs = self.mbs
        if not mbs.systemIsConsistent:
            mbs.Assemble()
        self._install()
        resuming = bool(resume) and self.checkpoint_path.exists()
        cols, units = self._columns()
        self.columns = cols
        t0 = 0.0
        if resuming:
            t0, self._i_out = self._load_checkpoint()
            self.writer = ResultWriter.reopen(self.result_stem, keep_until=t0 + 1e-6 * s.stepSize)
            if list(self.writer.columns) != cols:
                raise ValueError("the result set's columns differ from this model's: not the "
                                 "same model")
        else:
            for p in (self.checkpoint_path, self.restart_path):
                if p.exists():
                    p.unlink()
            if s.staticEquilibrium:
                self.solve_static()
            self.writer = ResultWriter(self.result_stem, cols, units, self._metadata(t_end),
                                       overwrite=s.overwrite)
            self._record(0.0)
            self._i_out = 0
        per_ck = s.checkpointPeriod
        if per_ck is None:
            bounds = [t_end]
        else:
            n_ck = max(1, int(round(per_ck / self._h)))
            bounds = [min(self._n_steps, k * n_ck) * self._h
                      for k in range(1, -(-self._n_steps // n_ck) + 1)]
        bounds = [b for b in bounds if b > t0 + 0.5 * self._h]
        self._wall0 = _time.perf_counter()
        self._wall_last = 0.0
        self._t_start_run = t0
        self._t_last = t0
        t_a = t0
        first = not resuming
        for t_b in bounds:
            self._segment(t_a, t_b, continue_restart=not first)
            first = False
            if per_ck is not None:
                self._save_checkpoint(t_b)
            t_a = t_b
            if stopAfter is not None and t_b >= stopAfter - 0.5 * s.stepSize and t_b < t_end:
                self.writer.flush(fsync=True)
                if s.progress:
                    self._progress(t_b, final=True)
                self.timings["run"] = _time.perf_counter() - self._wall0
                return self.result_stem
        if s.progress:
            self._progress(t_end, final=True)
        self.timings["run"] = _time.perf_counter() - self._wall0
        self.writer.close("complete", wall_time=self.timings["run"],
                          force_calls=self.model.force_calls)
        return self.result_stem

    def absolute_tolerance(self):
        """Absolute Newton tolerance (N) of the run-up steps (see RunUpSettings)."""
        if self.settings.absoluteTolerance is not None:
            return float(self.settings.absoluteTolerance)
        return default_absolute_tolerance(self.mbs, self.model)

    def _segment(self, t_a, t_b, continue_restart):
        s = self.settings
        n = max(1, int(round((t_b - t_a) / self._h)))
        sim = RotorSimulationSettings(t_b, self._h, spectralRadius=s.spectralRadius,
                                      newtonTolerance=s.newtonTolerance,
                                      absoluteTolerance=self.absolute_tolerance(),
                                      maxModifiedNewtonIterations=s.maxModifiedNewtonIterations)
        ti = sim.timeIntegration
        ti.startTime = float(t_a)
        ti.endTime = float(t_b)
        ti.numberOfSteps = n
        ti.adaptiveStep = True
        ti.verboseMode = 0
        sim.solution.sensors.writePeriod = max(s.stepSize, t_b - t_a)
        sim.solution.restart.write = True
        sim.solution.restart.name = str(self.restart_path)
        # one write at the segment end (the period is the segment length)
        sim.solution.restart.writePeriod = float(t_b - t_a) * (1.0 - 1e-9)
        sim.solution.restart.continueIfAvailable = bool(continue_restart)
        sim.parallel.numberOfThreads = s.numberOfThreads
        if continue_restart:
            self._initial_from_restart()
        try:
            with predicted_accelerations(self.mbs, sim, s.solverType,
                                         active=s.accelerationPredictor), \
                    held_differences(self.mbs):
                ok = self.mbs.SolveDynamic(sim, solverType=s.solverType)
            err = None
        except Exception as e:  # a Python user function raised (exudyn ModelError)
            ok, err = False, e
        if not ok:
            self._fail(err, t_b)
        t_now = self.mbs.systemData.GetTime()
        if abs(t_now - t_b) > _TIME_SLACK + 1e-6 * s.stepSize:
            self._fail(None, t_b, reason=f"the solver stopped at t = {t_now:.9g} s before the "
                                          f"segment end {t_b:.9g} s")

    # ---------------------------------------------------------------- failure
    def _diagnose(self, exc):
        """(film name or None, reason) for an exception or a solver failure."""
        text = "" if exc is None else str(exc)
        # the original Python error is the line after 'USER FUNCTION ...':
        lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
        reason = None
        for i, ln in enumerate(lines):
            if "USER FUNCTION" in ln and i + 1 < len(lines):
                reason = lines[i + 1]
                break
        if reason is None:
            reason = lines[0] if lines else "the Newton iteration did not converge (step " \
                                            "size fell below the minimum)"
        film = None
        for name in self.films:              # named in the message
            if f"'{name}'" in text or f'"{name}"' in text:
                film = name
                break
        if film is None:                     # a bearing named in the message
            for name in self.bearings:
                if f"'{name}'" in text:
                    film = name
                    break
        if film is None:
            for name, f in self.films.items():   # last solve not converged / not finite
                out = getattr(f, "out", None)
                st = getattr(f, "_OUT_STATUS", None)
                if out is None:
                    continue
                if (st is not None and getattr(f, "_solved", True) and out[st] != 1) \
                        or not np.all(np.isfinite(out)):
                    film = name
                    break
        return film, reason

    def _fail(self, exc, t_b, reason=None):
        film, why = self._diagnose(exc)
        if reason is not None:
            why = reason if exc is None else f"{reason}; {why}"
        t_acc = self._t_last
        t_step = getattr(self, "_t_step", None)
        try:
            t_now = float(self.mbs.systemData.GetTime())
        except Exception:
            t_now = t_step
        where = f"in film '{film}'" if film else "(no film flagged)"
        om = self.model.speed_profile.omega(t_acc or 0.0)
        msg = (f"run-up failed at t = {t_now:.9g} s (last accepted step t = {t_acc:.9g} s, "
               f"Omega = {om:.6g} rad/s) {where}: {why}. Results up to t = {t_acc:.9g} s are "
               f"in {self.result_stem} (status 'failed')")
        if self.settings.progress:
            sys.stderr.write("\n")
        if self.writer is not None and not self.writer.closed:
            self.writer.close("failed", time=t_now, last_accepted_time=t_acc, film=film,
                              reason=why, omega=om)
        raise RunUpError(msg, time=t_acc, step_time=t_now, film=film, reason=why,
                         results=self.result_stem) from exc


def _fmt(sec):
    if not math.isfinite(sec):
        return "--:--"
    sec = int(round(sec))
    h, r = divmod(sec, 3600)
    m, s = divmod(r, 60)
    return f"{h:d}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"
