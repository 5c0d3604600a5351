"""Oil-whirl onset: slow time-domain run-up against the linearised threshold (issue 4).

Rotor and bearings
------------------
A rigid symmetric rotor (mass m = 20 kg, centre of gravity midway) on two identical plain
journal bearings (R = 10 mm, L = 10 mm, L/D = 0.5, c = 30 um, oil at 80 degC,
32 x 8 cells). By symmetry the two bearings move together and the cylindrical (translational)
mode is decoupled from the conical one, so the rotor is a point mass on the two films:
2 lateral dofs, M = m I, and both bearings carry W/2 = m g / 2.

Cavitation model: half-Sommerfeld. Full Sommerfeld ('none') is no test: with no direct
stiffness a rigid rotor on it is unstable at every speed (there is no threshold). The
mass-conserving models have a film history (the fraction field) and with it a lag that the
quasi-static K, C of ``operating_point`` leave out. Half-Sommerfeld is memory-free, so the
time-domain film force is the same function of (x, y, vx, vy) that K and C linearise, and
the comparison tests the coupling (kinematics, signs, rotor equations, time integration,
detection), not a modelling difference. Its only roughness, the cell-by-cell motion of the
cavitation boundary, is averaged by operating_point's finite-difference step; the measured
threshold moves by 1 % from 32 to 64 cells around, less than the tolerance.

(a) Linearised threshold: for each speed, ``operating_point(film, speed, load=W/2)`` gives
    K, C per bearing; the eigenvalues of m s^2 I + 2 C s + 2 K; the speed where the whirl
    eigenvalue's real part crosses zero (brentq) and the whirl frequency ratio there.
(b) Time domain: the rotor sits at its static equilibrium at 0.85 of the threshold, gets a
    small velocity kick (free whirl of ~0.1 c) and a small unbalance, and runs up at constant
    acceleration to 1.15 of the threshold. Below the threshold the free whirl decays, above
    it grows: with a slow run-up its amplitude follows d ln A / dt = Re lambda(Omega(t)), so
    the onset is where the sub-synchronous amplitude is smallest. The amplitude per window
    comes from ``post.spectra.detect_subsynchronous_onset`` (forward peak in 0.3-0.7 X,
    Hann-corrected); the onset speed is the zero of the growth rate d ln A / dt, fitted as a
    straight line in Omega over the windows within +-6 % of the minimum. The whirl frequency
    is the sub-synchronous peak frequency at that speed.

The film force enters through a hook written here against ``JournalFilm.solve_kin`` and
``RotorModel.add_force`` -- independent of the package's bearing elements.
"""
import math
import time

import numpy as np
import pytest
from scipy.optimize import brentq

import exudyn as exu

import exudyn_hydro as eh
from exudyn_hydro.rotor import Rotor, Disk, Unbalance, LinearRunUp
from exudyn_hydro.elements import CreateRotor, CreateLinearBearing
from exudyn_hydro.runup import RunUp, RunUpSettings
from exudyn_hydro.post.results import read_results
from exudyn_hydro.post import spectra

MASS = 20.0
GRAVITY = 9.81
GEOMETRY = dict(radius=10e-3, length=10e-3, clearance=30e-6)
GRID = (32, 8)
TEMPERATURE = 353.15


def make_film():
    geo = eh.JournalGeometry(**GEOMETRY)
    return eh.JournalFilm(geo, eh.DEFAULT_OIL, n_circ=GRID[0], n_axial=GRID[1],
                          cavitation="half-sommerfeld", temperature=TEMPERATURE)


# ------------------------------------------------------------------ (a) linear threshold
def whirl_eigenvalue(film, speed):
    """Least stable eigenvalue of m s^2 + 2 C s + 2 K (rad/s) at ``speed``."""
    op = eh.operating_point(film, speed, load=0.5 * MASS * GRAVITY)
    Minv = np.eye(2) / MASS
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-Minv @ (2 * op.K), -Minv @ (2 * op.C)]])
    lam = np.linalg.eigvals(A)
    return lam[np.argmax(lam.real)]


def linear_threshold(film, bracket=(1000.0, 2000.0)):
    om = brentq(lambda w: whirl_eigenvalue(film, w).real, *bracket, xtol=0.05)
    lam = whirl_eigenvalue(film, om)
    return om, abs(lam.imag)


# ------------------------------------------------------------------ (b) time domain
class FilmHook:
    """Two identical journal films at one rotor station, through ``add_force``.

    Film kinematics: the journal at (ux, uy) in the fixed bore, velocities (ux', uy'),
    journal speed Omega(t); the force on the rotor is twice the film force on the journal.
    The Jacobian is one-sided finite differences (used only at Jacobian updates).
    """

    def __init__(self, films, speed_profile, station=0):
        self.films = films
        self.sp = speed_profile
        self.dofs = np.array([5 * station, 5 * station + 1])
        self.kin = films[0].kinematics()
        self.c = films[0].geometry.clearance

    def _f(self, t, x, y, vx, vy):
        k = self.kin
        k[0], k[1], k[4], k[5], k[8] = x, y, vx, vy, self.sp.omega(t)
        F = np.zeros(2)
        for film in self.films:
            out = film.solve_kin(k)
            F += out[0:2]
        return F

    def force(self, t, q, q_t):
        d = self.dofs
        return d, self._f(t, q[d[0]], q[d[1]], q_t[d[0]], q_t[d[1]])

    def jacobian(self, t, q, q_t):
        d = self.dofs
        s = [q[d[0]], q[d[1]], q_t[d[0]], q_t[d[1]]]
        f0 = self._f(t, *s)
        J = np.zeros((2, 4))
        steps = [1e-4 * self.c] * 2 + [1e-6 * max(abs(s[2]), abs(s[3]), 1e-3)] * 2
        for j in range(4):
            p = list(s)
            p[j] += steps[j]
            J[:, j] = (self._f(t, *p) - f0) / steps[j]
        self._f(t, *s)          # leave the films at the state itself
        return d, J[:, :2], J[:, 2:]

    def post_step(self, mbs, t):
        # Exudyn's static solver calls post-step functions too, possibly before any solve
        for f in self.films:
            if getattr(f, "_solved", False):
                f.commit()
        return True

    def outputs(self):
        o = self.films[0].out
        ex, ey = self.kin[0], self.kin[1]
        return {"ex": ex, "ey": ey, "eps": math.hypot(ex, ey) / self.c,
                "Fx": 2 * o[0], "Fy": 2 * o[1]}


def build_rotor(speed_profile, unbalance=2e-5):
    """Rigid rotor: one station with the mass; tilt and axial dofs held by linear springs
    (the films act on the translation only). Returns (SC, mbs, items, hook)."""
    from exudyn_hydro.elements.rotor import AddStepFunction
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, MASS, 0.02, 0.1),),
                unbalances=(Unbalance(0, unbalance),))
    items = CreateRotor(mbs, rot, speed_profile, gravity=[0.0, -GRAVITY, 0.0])
    CreateLinearBearing(mbs, items, 0, stiffness=0.0, tiltStiffness=1e5, tiltDamping=10.0,
                        axialStiffness=1e7, axialDamping=100.0)
    hook = FilmHook([make_film(), make_film()], speed_profile)
    items["model"].add_force(hook.force, hook.jacobian)
    AddStepFunction(mbs, postStep=hook.post_step)
    mbs.Assemble()
    return SC, mbs, items, hook


def time_domain_onset(om_th, whirl_th, path, span=0.15, rate=2000.0, steps_per_whirl=100,
                      kick=0.1):
    """Run up through ``om_th`` and detect the onset; returns a dict of measured values."""
    om0, om1 = (1 - span) * om_th, (1 + span) * om_th
    sp = LinearRunUp(om0, om1, (om1 - om0) / rate)
    SC, mbs, items, hook = build_rotor(sp)
    h = 2 * math.pi / whirl_th / steps_per_whirl
    c = GEOMETRY["clearance"]
    s = RunUpSettings(stepSize=h, outputPeriod=h, resultPath=path, progress=False,
                      perturbation={0: (kick * c * whirl_th, 0.0)},
                      metadata={"model": "rigid rotor, two plain journals (test)"})
    ru = RunUp(mbs, items, s, stations={"rotor": 0}, bearings={"brg": hook})
    t0 = time.perf_counter()
    ru.run()
    wall = time.perf_counter() - t0
    res = read_results(path)
    t, om = res.time, res["omega"]
    T_whirl = 2 * math.pi / whirl_th
    on = spectra.detect_subsynchronous_onset(
        t, om, res["rotor.ux"], res["rotor.uy"], band=(0.3, 0.7), rel_threshold=None,
        abs_threshold=1e-3 * c, min_windows=3, window_time=6 * T_whirl, overlap=0.9,
        detrend="linear")
    w_om, a = on.omega, on.sub_amplitude
    ok = a > 0
    w_om, a, tw, fw = w_om[ok], a[ok], on.time[ok], on.sub_frequency[ok]
    # growth rate d ln A / dt between windows, at the mid speeds
    g = np.diff(np.log(a)) / np.diff(tw)
    gm = 0.5 * (w_om[1:] + w_om[:-1])
    k_min = int(np.argmin(a))
    near = np.abs(gm - w_om[k_min]) <= 0.06 * om_th
    slope, icpt = np.polyfit(gm[near], g[near], 1)
    om_on = -icpt / slope
    f_on = float(np.interp(om_on, w_om, fw))
    return {"onset_omega": om_on, "whirl_omega": 2 * math.pi * f_on,
            "min_window_omega": float(w_om[k_min]), "growth_slope": slope,
            "detector_onset": on.onset_omega, "amplitude_min": float(a[k_min]),
            "amplitude_start": float(a[0]), "amplitude_end": float(a[-1]),
            "wall_time": wall, "steps": int(round(t[-1] / h)), "step_size": h,
            "force_calls": items["model"].force_calls}


@pytest.fixture(scope="module")
def threshold():
    return linear_threshold(make_film())


def test_linear_threshold_is_a_hopf_crossing(threshold):
    om_th, w_th = threshold
    film = make_film()
    below = whirl_eigenvalue(film, 0.9 * om_th)
    above = whirl_eigenvalue(film, 1.1 * om_th)
    assert below.real < 0 < above.real
    # a half-frequency-type whirl: the classical 0.4..0.55 of the running speed
    assert 0.4 < w_th / om_th < 0.56


def test_lund_criterion_agrees_with_the_eigenvalues(threshold):
    """Lund's closed-form threshold (exudyn_hydro.rigid_rotor_stability) from the same K, C
    at the eigenvalue threshold: critical mass parameter = m c omega^2 / W there, whirl
    ratio = the eigenvalue's frequency over the speed."""
    om_th, w_th = threshold
    W = 0.5 * MASS * GRAVITY
    op = eh.operating_point(make_film(), om_th, load=W)
    st = eh.rigid_rotor_stability(op)
    m_par = 0.5 * MASS * GEOMETRY["clearance"] * om_th ** 2 / W
    assert st.critical_mass_parameter == pytest.approx(m_par, rel=2e-3)
    assert st.whirl_ratio == pytest.approx(w_th / om_th, rel=2e-3)
    assert st.is_stable(0.5 * MASS * 0.98, om_th, W, GEOMETRY["clearance"])
    assert not st.is_stable(0.5 * MASS * 1.02, om_th, W, GEOMETRY["clearance"])


def test_whirl_onset_time_domain_vs_linear(threshold, tmp_path):
    om_th, w_th = threshold
    r = time_domain_onset(om_th, w_th, tmp_path / "whirl")
    print(f"\nlinear threshold {om_th:.1f} rad/s, whirl {w_th:.1f} rad/s "
          f"(ratio {w_th / om_th:.4f}); time domain onset {r['onset_omega']:.1f} rad/s "
          f"({100 * (r['onset_omega'] / om_th - 1):+.2f} %), whirl {r['whirl_omega']:.1f} "
          f"rad/s ({100 * (r['whirl_omega'] / w_th - 1):+.2f} %), amplitude "
          f"{r['amplitude_start']:.2e} -> {r['amplitude_min']:.2e} -> "
          f"{r['amplitude_end']:.2e} m, {r['steps']} steps in {r['wall_time']:.1f} s")
    # the free whirl decays first and grows after the threshold: an onset was crossed
    assert r["amplitude_min"] < 0.5 * r["amplitude_start"]
    assert r["amplitude_end"] > 2.0 * r["amplitude_min"]
    assert r["growth_slope"] > 0
    assert abs(r["onset_omega"] / om_th - 1) < 0.03
    assert abs(r["whirl_omega"] / w_th - 1) < 0.03


def test_whirl_onset_with_bearing_elements(threshold, tmp_path):
    """The same check through the package's CreateJournalBearing (models/jeffcott_journal)."""
    pytest.importorskip("exudyn_hydro.elements.bearings")
    import importlib.util
    import pathlib
    spec = importlib.util.spec_from_file_location(
        "jeffcott_journal", pathlib.Path(__file__).parents[1] / "models" / "jeffcott_journal.py")
    J = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(J)
    r = J.compute(result_path=tmp_path / "jj", threshold=threshold)
    print(f"\nbearing elements: onset {r['onset_omega']:.1f} rad/s "
          f"({100 * r['onset_error']:+.2f} %), whirl {r['whirl_omega']:.1f} rad/s "
          f"({100 * r['whirl_error']:+.2f} %), {r['steps']} steps in {r['run_time']:.1f} s, "
          f"{r['film_evaluations_per_step']:.2f} film evaluations per step and film")
    assert r["amplitude_min"] < 0.5 * r["amplitude_start"]
    assert r["amplitude_end"] > 2.0 * r["amplitude_min"]
    assert abs(r["onset_error"]) < 0.03
    assert abs(r["whirl_error"]) < 0.03
