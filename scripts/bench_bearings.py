"""Benchmark: cost per time step of rotors on online film bearings (not a test).

Cases
-----
* ``jeffcott``: flexible shaft (2 elements) with a disk in the middle on two journal films
  (default 64 x 16), constant speed, released near its equilibrium.
* ``sfr``: small turbocharger-like rotor (3 elements, compressor and turbine wheels) on two
  semi-floating ring bearings (three-lobe inner film, outer squeeze film with a
  circumferential groove: four journal films) and a double-acting thrust bearing.

All films two-phase (the V2 / V4 level) unless ``--cavitation half-sommerfeld`` (V1 / V3).

For each case: a short warm-up run (compiles, settles the film histories), then a timed
run; per-step wall times are taken in a post-step function and their median is printed,
together with film evaluations per step (force calls plus Jacobian differences), the
share of wall time spent inside film solves, and Newton force/Jacobian calls.

    python scripts/bench_bearings.py [--steps 200] [--warmup 200] [--grid 64 16]
                                     [--case all] [--fd central] [--json out.json]
                                     [--max-mod 3] [--rtol 1e-6] [--atol 1e-6]
                                     [--reference [--time-step-error]] [--no-predictor]
                                     [--cavitation two-phase|half-sommerfeld]

Counts (evaluations, force and Jacobian calls), the film shares (of the CPU time and of
the wall time; on one thread the films' CPU time is read as their wall time, so the
wall-based share is the like-for-like one there) and the mean are taken over
the timed steps only (after the warm-up, which also covers the violent release: the first
~100 steps need 5-8 Newton iterations, a running simulation 2); the median wall time too.
"""
import argparse
import json
import math
import platform
import sys
import time

import numpy as np

import host_reference


def _versions():
    import exudyn
    import numba
    import exudyn_hydro
    return {"exudyn_hydro": exudyn_hydro.__version__, "exudyn": exudyn.__version__,
            "numba": numba.__version__, "numpy": np.__version__,
            "python": sys.version.split()[0], "cpu": platform.processor() or platform.machine()}


#: Cavitation model of all films (``--cavitation``): two-phase, the run-ups' V2 / V4
#: level; half-Sommerfeld is V1 / V3's.
CAVITATION = "two-phase"


def _tol(film_tol):
    """filmTolerance keyword of the Create* calls (None: the elements' default)."""
    return {} if film_tol is None else {"filmTolerance": film_tol}


def build_jeffcott(grid, omega=600.0, film_tol=None):
    import exudyn as exu
    import exudyn_hydro as eh
    from exudyn_hydro.rotor import Rotor, Disk, ShaftSection, ConstantSpeed
    from exudyn_hydro.elements import CreateRotor, CreateLinearBearing, CreateJournalBearing
    lub = eh.Lubricant.isoviscous(0.005, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
    geo = eh.JournalGeometry(radius=0.01, length=0.01, clearance=20e-6)
    rot = Rotor.uniform(0.2, 2, ShaftSection(outer_diameter=0.02),
                        disks=(Disk(1, 3.0, 2e-3, 1e-3),))
    W = rot.mass * 9.81
    op = eh.operating_point(eh.JournalFilm(geo, lub, n_circ=grid[0], n_axial=grid[1],
                                           cavitation=CAVITATION), omega, load=W / 2,
                            coefficients=False)
    q0 = np.zeros(rot.n_dof)
    for n in range(3):
        q0[5 * n], q0[5 * n + 1] = op.ex + 1e-6, op.ey
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rot, ConstantSpeed(omega), gravity=[0, -9.81, 0],
                     initialCoordinates=q0)
    CreateLinearBearing(mbs, it, 1, stiffness=0.0, axialStiffness=1e6)
    bs = [CreateJournalBearing(mbs, it, s, eh.JournalFilm(geo, lub, n_circ=grid[0],
                                                          n_axial=grid[1],
                                                          cavitation=CAVITATION),
                               name=f"brg{s}", **_tol(film_tol))["bearing"] for s in (0, 2)]
    return SC, mbs, it, bs


def build_sfr(grid, omega=3000.0, film_tol=None):
    import exudyn as exu
    import exudyn_hydro as eh
    from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm, DoubleActingThrustBearing
    from exudyn_hydro.rotor import Rotor, Disk, ShaftSection, ConstantSpeed
    from exudyn_hydro.elements import (CreateRotor, CreateSemiFloatingRingBearing,
                                       CreateThrustBearing)
    lub = eh.Lubricant.isoviscous(0.008, 850.0, alpha_b=0.085, r0=1e-3, p0=1e5)
    gi = eh.JournalGeometry(radius=5e-3, length=6e-3, clearance=15e-6, n_lobes=3,
                            preload=0.3)
    go = eh.JournalGeometry(radius=8e-3, length=8e-3, clearance=40e-6)
    groove = eh.CircumferentialGroove(z=0.0, width=1.5e-3, pressure=3e5)
    deg = math.radians
    tg = ThrustPadGeometry(8, 6e-3, 12e-3, deg(9), 100e-6, deg(27), 20e-6, deg(9),
                           feed_width=deg(4.5), feed_radii=(6e-3, 8e-3))
    rot = Rotor(node_z=(0.0, 0.03, 0.07, 0.10), sections=ShaftSection(outer_diameter=0.01),
                disks=(Disk(0, 0.15, 4e-5, 2.5e-5), Disk(3, 0.3, 1e-4, 6e-5)))
    x0 = np.zeros(rot.n_dof)
    for n in range(4):
        x0[5 * n + 1] = -go.clearance - 0.5 * gi.clearance
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = CreateRotor(mbs, rot, ConstantSpeed(omega), gravity=[0, -9.81, 0],
                     initialCoordinates=x0)
    bs = []
    for k, st in enumerate((1, 2)):
        fi = eh.JournalFilm(gi, lub, n_circ=grid[0], n_axial=grid[1], cavitation=CAVITATION,
                            supply=(eh.FeedHole(angle=a, z=0.0, diameter=1.5e-3)
                                    for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)))
        fo = eh.JournalFilm(go, lub, n_circ=grid[0], n_axial=grid[1], cavitation=CAVITATION,
                            supply=(groove,))
        bs.append(CreateSemiFloatingRingBearing(
            mbs, it, st, fi, fo, ringMass=0.01, ringInertia=2e-7,
            initialRingPosition=(0.0, -go.clearance), name=f"sfr{k}",
            **_tol(film_tol))["bearing"])
    tb = DoubleActingThrustBearing(
        ThrustFilm(tg, eh.DEFAULT_OIL, n_phi=12, n_r=4, clearance=15e-6,
                   cavitation=CAVITATION),
        ThrustFilm(tg, eh.DEFAULT_OIL, n_phi=12, n_r=4, clearance=15e-6,
                   cavitation=CAVITATION), 30e-6)
    bs.append(CreateThrustBearing(mbs, it, 1, tb, **_tol(film_tol))["bearing"])
    return SC, mbs, it, bs


def run_case(build, grid, steps, step_size, warmup, newton=None, film_tol=None, threads=None,
             held=True, record=None, predictor=True):
    """Time ``steps`` steps after ``warmup``; ``record``: a list that receives the ODE2
    coordinates after every step (m, rad); ``held``, ``predictor``: SolveRotor's
    heldDifferences and accelerationPredictor."""
    from exudyn_hydro.elements import RotorSimulationSettings, SolveRotor, AddStepFunction
    from exudyn_hydro.runup import default_absolute_tolerance, RunUpSettings
    SC, mbs, it, bs = build(grid, film_tol=film_tol)
    model = it["model"]
    if threads is not None:
        model.hooks.threads = threads
    stamps, snap = [], {}

    def counters():
        return {"evals": sum(b.film_evaluations for b in bs),
                "iters": sum(b.film_iterations for b in bs),
                "film_time": sum(b.film_time for b in bs),
                "film_cpu": sum(b.film_cpu for b in bs),
                "force": model.force_calls, "jac": model.jacobian_calls,
                "clock": time.perf_counter(), "cpu": time.process_time(),
                "serial": model.hooks.fallback_calls, "threaded": model.hooks.threaded_calls}

    def post(mbs_, t):
        stamps.append(time.perf_counter())
        if record is not None:
            record.append(np.array(mbs_.systemData.GetODE2Coordinates()))
        if len(stamps) == warmup + 1:       # end of the warm-up step: start counting
            snap.update(counters())
        return True
    AddStepFunction(mbs, postStep=post)
    mbs.Assemble()
    newton = dict(newton or {})
    # the run-up driver's settings: absolute tolerance 1e-4 x weight, rho_inf 0.6
    newton.setdefault("absoluteTolerance", default_absolute_tolerance(mbs, model))
    newton.setdefault("spectralRadius", RunUpSettings().spectralRadius)
    s = RotorSimulationSettings((warmup + steps) * step_size, step_size, **newton)
    ok = SolveRotor(mbs, s, heldDifferences=held, accelerationPredictor=predictor)
    end = counters()
    st = np.diff(np.array(stamps))[warmup:]
    n = len(st)
    n_films = sum(len(b.couplings) for b in bs)
    evals = end["evals"] - snap["evals"]
    wall = end["clock"] - snap["clock"]
    return {"ok": bool(ok), "median_us_per_step": float(np.median(st) * 1e6),
            "mean_us_per_step": wall / n * 1e6,
            "film_evaluations_per_step": evals / n,
            "film_evaluations_per_step_per_film": evals / n / n_films,
            "film_iterations_per_evaluation": (end["iters"] - snap["iters"]) / max(evals, 1),
            "film_share": (end["film_cpu"] - snap["film_cpu"]) / (end["cpu"] - snap["cpu"]),
            # films' wall time over the run's: on one thread the films' "CPU" is their
            # wall time (Coupling.solve_cpu), so this is the like-for-like share there
            # (a host that deschedules the process inflates the CPU-based one)
            "film_share_wall": (end["film_time"] - snap["film_time"]) / wall,
            "cpu_us_per_step": (end["cpu"] - snap["cpu"]) / n * 1e6,
            "threads": model.hooks.threads,
            # calls of the timed steps that the runner solved on one thread because its
            # workers started late (elements._threads.LATE_START: a busy host)
            "late_fallback_calls": end["serial"] - snap["serial"],
            "threaded_calls": end["threaded"] - snap["threaded"],
            "calls": (end["force"] - snap["force"]) + (end["jac"] - snap["jac"]),
            "force_calls_per_step": (end["force"] - snap["force"]) / n,
            "jacobian_calls": end["jac"] - snap["jac"],
            "jacobians_per_step": (end["jac"] - snap["jac"]) / n, "steps": n,
            "films": n_films, "absolute_tolerance": newton["absoluteTolerance"],
            "spectral_radius": newton["spectralRadius"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=200)
    ap.add_argument("--grid", type=int, nargs=2, default=(64, 16))
    ap.add_argument("--case", choices=("jeffcott", "sfr", "all"), default="all")
    ap.add_argument("--max-mod", type=int, default=None,
                    help="maxModifiedNewtonIterations (default: RotorSimulationSettings')")
    ap.add_argument("--rtol", type=float, default=None, help="relative Newton tolerance")
    ap.add_argument("--atol", type=float, default=None,
                    help="absolute Newton tolerance (N); default: the run-up driver's, "
                         "1e-4 x the weight")
    ap.add_argument("--fd", choices=("central", "forward"), default="forward",
                    help="finite-difference scheme of the film Jacobians")
    ap.add_argument("--film-tol", type=float, default=None,
                    help="filmTolerance of the bearings (default: ONLINE_FILM_TOLERANCE)")
    ap.add_argument("--threads", type=int, choices=(1, 2), default=None,
                    help="threads that solve the films (default: RotorModel.hooks, 2 where "
                         "the process may use 2 CPUs)")
    ap.add_argument("--reference", action="store_true",
                    help="also run each case with every film solve at 1e-10 from the "
                         "accepted history and Newton to 1e-9 N, and print the largest "
                         "difference of the coordinates over all steps (the accuracy of "
                         "the speed settings)")
    ap.add_argument("--time-step-error", action="store_true",
                    help="also run the reference at half the time step and print the "
                         "largest coordinate difference at the common times (the "
                         "time-step error that --reference's difference is to be small "
                         "against)")
    ap.add_argument("--no-predictor", action="store_true",
                    help="Newton from Exudyn's zero-acceleration prediction "
                         "(SolveRotor(accelerationPredictor=False))")
    ap.add_argument("--cavitation", default="two-phase",
                    choices=("two-phase", "half-sommerfeld"),
                    help="cavitation model of the journal and thrust films")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    global CAVITATION
    CAVITATION = a.cavitation
    from exudyn_hydro.elements._coupling import Coupling
    Coupling.fd_scheme = a.fd
    newton = {k: v for k, v in (("maxModifiedNewtonIterations", a.max_mod),
                                 ("newtonTolerance", a.rtol),
                                 ("absoluteTolerance", a.atol)) if v is not None}
    res = {"versions": _versions(), "grid": list(a.grid), "fd": a.fd, "newton": newton,
           "film_tol": a.film_tol, "predictor": not a.no_predictor,
           "cavitation": CAVITATION}
    res["host_reference_us_before"] = host_reference.reference_us()
    print(host_reference.line())
    cases = {"jeffcott": (build_jeffcott, 5e-5), "sfr": (build_sfr, 5e-6)}
    for name, (b, h) in cases.items():
        if a.case not in (name, "all"):
            continue
        q_run = [] if a.reference else None
        r = run_case(b, tuple(a.grid), a.steps, h, a.warmup, newton, a.film_tol, a.threads,
                     record=q_run, predictor=not a.no_predictor)
        res[name] = r
        if a.reference:
            q_ref = []
            run_case(b, tuple(a.grid), a.steps, h, a.warmup,
                     dict(newton, absoluteTolerance=1e-9, newtonTolerance=1e-12), 1e-10,
                     a.threads, held=False, record=q_ref)
            d = np.abs(np.array(q_run) - np.array(q_ref))
            r["reference_max_difference"] = float(d.max())
            r["reference_max_coordinate"] = float(np.abs(np.array(q_ref)).max())
            print(f"{name:9s} largest coordinate difference to the reference over "
                  f"{len(q_ref)} steps: {d.max():.3e} (m or rad; largest coordinate "
                  f"{r['reference_max_coordinate']:.3e})")
            if a.time_step_error:
                q_half = []
                run_case(b, tuple(a.grid), 2 * a.steps, 0.5 * h, 2 * a.warmup,
                         dict(newton, absoluteTolerance=1e-9, newtonTolerance=1e-12), 1e-10,
                         a.threads, held=False, record=q_half)
                # both runs record the initial state first, then every step: the half
                # step's record 2k is at the time of the reference's record k
                qh = np.array(q_half)[0::2]
                n = min(len(q_ref), len(qh))
                e = np.abs(np.array(q_ref)[:n] - qh[:n])
                r["time_step_error"] = float(e.max())
                r["time_step_error_last_half"] = float(e[len(e) // 2:].max())
                print(f"{name:9s} time-step error (reference at h against h / 2): "
                      f"{e.max():.3e} over all steps, {e[len(e) // 2:].max():.3e} over "
                      f"the second half")
        print(f"{name:9s} h={h:.0e}s: median {r['median_us_per_step']:9.0f} us/step, "
              f"{r['film_evaluations_per_step']:.2f} film evals/step "
              f"({r['film_evaluations_per_step_per_film']:.2f} per film, {r['films']} films, "
              f"{r['film_iterations_per_evaluation']:.2f} iterations each), "
              f"film share {100 * r['film_share']:.0f} % of CPU, "
              f"{100 * r['film_share_wall']:.0f} % of wall ({r['threads']} threads"
              + (f" [{r['threaded_calls']} of {r['calls']} calls shared"
                 + (f", {r['late_fallback_calls']} on one: workers late"
                    if r['late_fallback_calls'] else "") + "]"
                 if r['threads'] > 1 else "") + ", "
              f"CPU {r['cpu_us_per_step']:.0f} us/step), "
              f"{r['force_calls_per_step']:.2f} force calls/step, "
              f"{r['jacobians_per_step']:.3f} Jacobians/step ({r['jacobian_calls']}), "
              f"mean {r['mean_us_per_step']:.0f} us/step, "
              f"atol {r['absolute_tolerance']:.2g} N, "
              f"ok={r['ok']}")
    res["host_reference_us_after"] = host_reference.reference_us()
    print(host_reference.line())
    print(json.dumps(res["versions"]))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=2)


if __name__ == "__main__":
    main()
