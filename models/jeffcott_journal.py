"""Rigid or Jeffcott rotor on two plain journal bearings: oil-whirl onset in a run-up.

The rotor (SI units):

* ``rigid=True`` (default): a rigid symmetric rotor, mass ``mass`` at one station carrying
  both bearings (the cylindrical mode; tilt and axial dofs held by linear springs, the
  films act on the translation). This is the case of ``tests/test_whirl_onset.py``.
* ``rigid=False``: a Jeffcott rotor: a disk of ``mass`` in the middle of a steel shaft
  (``shaft_length``, ``shaft_diameter``) whose end stations run in the two bearings.

Bearings: plain journals R = 10 mm, L = 10 mm (L/D = 0.5), c = 30 um, SAE 5W-30-like oil at
80 degC, half-Sommerfeld (the memory-free model whose K, C describe the time-domain force
exactly; see the test's docstring), 32 x 8 cells. With mass 20 kg the linearised threshold
is ~1430 rad/s (eccentricity 0.44, whirl ratio 0.52).

``compute(...)`` runs up through the threshold with a small kick and unbalance and returns
the threshold from the linearised system, the onset from the time domain and the whirl
frequencies; ``plot(...)`` writes the run-up figures; ``python models/jeffcott_journal.py``
does both (a few seconds plus a ~40 s threshold search on a cold numba cache).
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq

import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, Unbalance, ShaftSection, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing
from exudyn_hydro.elements.bearings import CreateJournalBearing
from exudyn_hydro.runup import RunUp, RunUpSettings
from exudyn_hydro.post.results import read_results
from exudyn_hydro.post import spectra

GRAVITY = 9.81
DEFAULTS = dict(mass=20.0, radius=10e-3, length=10e-3, clearance=30e-6, n_circ=32,
                n_axial=8, cavitation="half-sommerfeld", temperature=353.15)


def make_film(radius=DEFAULTS["radius"], length=DEFAULTS["length"],
              clearance=DEFAULTS["clearance"], n_circ=DEFAULTS["n_circ"],
              n_axial=DEFAULTS["n_axial"], cavitation=DEFAULTS["cavitation"],
              temperature=DEFAULTS["temperature"]):
    """One plain journal film (R, L, c in m; temperature in K)."""
    geo = eh.JournalGeometry(radius=radius, length=length, clearance=clearance)
    return eh.JournalFilm(geo, eh.DEFAULT_OIL, n_circ=n_circ, n_axial=n_axial,
                          cavitation=cavitation, temperature=temperature)


def build(speedProfile, mass=DEFAULTS["mass"], rigid=True, unbalance=2e-5,
          shaft_length=0.3, shaft_diameter=0.03, film_kwargs=None):
    """Create the model. Returns dict with ``SC``, ``mbs``, ``rotor`` (CreateRotor items),
    ``bearings`` (name -> CreateJournalBearing items), ``stations`` (name -> index)."""
    fk = dict(film_kwargs or {})
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    if rigid:
        rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, mass, 0.02, 0.1),),
                    unbalances=(Unbalance(0, unbalance),) if unbalance else ())
        stations_brg, disk = (0, 0), 0
    else:
        sec = ShaftSection(shaft_diameter)
        rot = Rotor.uniform(shaft_length, 4, sec, disks=[Disk(2, mass, 0.02, 0.1)],
                            unbalances=[Unbalance(2, unbalance)] if unbalance else [])
        stations_brg, disk = (0, 4), 2
    items = CreateRotor(mbs, rot, speedProfile, gravity=[0.0, -GRAVITY, 0.0])
    if rigid:
        CreateLinearBearing(mbs, items, 0, stiffness=0.0, tiltStiffness=1e5, tiltDamping=10.0,
                            axialStiffness=1e7, axialDamping=100.0)
    else:
        CreateLinearBearing(mbs, items, 0, stiffness=0.0, axialStiffness=1e7,
                            axialDamping=100.0)
    bearings = {}
    for k, st in enumerate(stations_brg):
        name = f"brg{k + 1}"
        bearings[name] = CreateJournalBearing(mbs, items, st, make_film(**fk), name=name)
    mbs.Assemble()
    return {"SC": SC, "mbs": mbs, "rotor": items, "bearings": bearings,
            "stations": {"disk": disk}}


def whirl_eigenvalue(film, speed, mass=DEFAULTS["mass"]):
    """Least stable eigenvalue (1/s) of the rigid rotor m s^2 + 2 C s + 2 K at ``speed``."""
    op = eh.operating_point(film, speed, load=0.5 * mass * GRAVITY)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-2 * op.K / mass, -2 * op.C / mass]])
    lam = np.linalg.eigvals(A)
    return lam[np.argmax(lam.real)]


def linear_threshold(mass=DEFAULTS["mass"], bracket=(1000.0, 2000.0), film_kwargs=None):
    """(threshold speed, whirl frequency) in rad/s from the linearised rigid rotor."""
    film = make_film(**(film_kwargs or {}))
    om = brentq(lambda w: whirl_eigenvalue(film, w, mass).real, *bracket, xtol=0.05)
    return om, abs(whirl_eigenvalue(film, om, mass).imag)


def onset_from_growth(t, omega, x, y, whirl, om_ref, clearance, fit_span=0.06):
    """Onset speed where the sub-synchronous amplitude stops decaying and starts to grow.

    Window amplitudes from ``detect_subsynchronous_onset`` (forward 0.3-0.7 X); the growth
    rate d ln A / dt between windows is fitted linearly in Omega within ``fit_span`` (of
    ``om_ref``) of the smallest amplitude; its zero is the onset. Returns a dict.
    """
    T = 2 * math.pi / whirl
    on = spectra.detect_subsynchronous_onset(
        t, omega, x, y, band=(0.3, 0.7), rel_threshold=None, abs_threshold=1e-3 * clearance,
        min_windows=3, window_time=6 * T, overlap=0.9, detrend="linear")
    ok = on.sub_amplitude > 0
    w, a, tw, fw = on.omega[ok], on.sub_amplitude[ok], on.time[ok], on.sub_frequency[ok]
    g = np.diff(np.log(a)) / np.diff(tw)
    gm = 0.5 * (w[1:] + w[:-1])
    k = int(np.argmin(a))
    near = np.abs(gm - w[k]) <= fit_span * om_ref
    slope, icpt = np.polyfit(gm[near], g[near], 1)
    om_on = -icpt / slope
    return {"onset_omega": float(om_on),
            "whirl_omega": float(2 * math.pi * np.interp(om_on, w, fw)),
            "growth_slope": float(slope), "amplitude_start": float(a[0]),
            "amplitude_min": float(a[k]), "amplitude_end": float(a[-1]),
            "detector_onset_omega": float(on.onset_omega)}


def compute(result_path="results/jeffcott_runup", span=0.15, rate=2000.0,
            steps_per_whirl=100, kick=0.1, threshold=None, rigid=True, progress=False,
            mass=DEFAULTS["mass"]):
    """Linear threshold, then a run-up from (1 - span) to (1 + span) of it at ``rate``
    (rad/s^2) with a kick of ``kick`` c of free whirl; returns a dict of measured values."""
    t0 = time.perf_counter()
    om_th, w_th = threshold if threshold is not None else linear_threshold(mass)
    t_lin = time.perf_counter() - t0
    om0, om1 = (1 - span) * om_th, (1 + span) * om_th
    sp = LinearRunUp(om0, om1, (om1 - om0) / rate)
    m = build(sp, mass=mass, rigid=rigid)
    c = DEFAULTS["clearance"]
    h = 2 * math.pi / w_th / steps_per_whirl
    disk = m["stations"]["disk"]
    s = RunUpSettings(stepSize=h, outputPeriod=h, resultPath=result_path, progress=progress,
                      perturbation={disk: (kick * c * w_th, 0.0)},
                      metadata={"model": "jeffcott_journal" + (" (rigid)" if rigid else ""),
                                "cavitation": DEFAULTS["cavitation"]})
    ru = RunUp(m["mbs"], m["rotor"], s, stations=m["stations"], bearings=m["bearings"])
    t1 = time.perf_counter()
    ru.run()
    wall = time.perf_counter() - t1
    res = read_results(result_path)
    out = onset_from_growth(res.time, res["omega"], res["disk.ux"], res["disk.uy"], w_th,
                            om_th, c)
    evals = sum(b["bearing"].film_evaluations for b in m["bearings"].values())
    n_steps = int(round(res.time[-1] / h))
    out.update({"threshold_omega": om_th, "threshold_whirl_omega": w_th,
                "onset_error": out["onset_omega"] / om_th - 1,
                "whirl_error": out["whirl_omega"] / w_th - 1, "linear_time": t_lin,
                "run_time": wall, "steps": n_steps, "film_evaluations_per_step":
                evals / max(n_steps, 1) / len(m["bearings"]), "result_path": str(result_path)})
    return out


def plot(result, out_dir="results/jeffcott"):
    """Run-up figures of ``compute``'s result file (PNG) into ``out_dir``."""
    from exudyn_hydro.post.plots import plot_runup
    return plot_runup(result["result_path"], out_dir, station="disk",
                      window_time=6 * 2 * math.pi / result["threshold_whirl_omega"],
                      band=(0.3, 0.7), rel_threshold=0.3)


if __name__ == "__main__":
    r = compute(progress=True)
    for k, v in r.items():
        print(f"{k:28s} {v}")
    print(plot(r))
