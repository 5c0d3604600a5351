"""Benchmark: warm-started solve of a double-acting turbocharger thrust bearing (not a test).

Cases (``--case``):
  bench         2 x 8 taper-land pads, r = 6-12 mm, 150000 rpm, fed grooves at 3 bar (feed
                4.5 deg x 6-8 mm), 30 um total play;
  turbocharger  the thrust bearing of models/turbocharger.py (2 x 6 tapered-land pads,
                r = 22-36 mm, 3000 rad/s);
both two-phase unless ``--cavitation`` says otherwise.
Kinematics: runner 2 um off centre, tilted (bench 2e-5, 1e-5 rad; turbocharger 1e-5, 5e-6 rad).

The timed calls follow a transient as a run-up's time steps do (``--step``, default 0.126
rad of a synchronous precession of the runner's tilt per step, two perturbed trials and the
step's state per step, then a commit; the films form their mass balance on demand, as
the bearing elements' do, unless ``--eager-flows``); ``--steady`` times steady solves perturbed about a
committed state instead (the earlier protocol, which the time extrapolation of the warm
start cannot help). Prints the median time per call and
the errors of the net axial force and moments against a Richardson extrapolation of two fine
cell-centred grids (refined twice in both directions, second order); ``--study`` also prints
the grid study behind the default grids; ``--json FILE`` writes the figures.

    python scripts/bench_thrust.py [--case bench] [--n-phi 20 --n-r 14 --radial nodes]
                                   [--cavitation two-phase]
                                   [--step 0.126 | --steady] [--repeat 200] [--study]
                                   [--eager-flows] [--json out.json]

``--n-phi`` is per segment (the ring has n_segments * n_phi cells in the angle).
"""
import argparse
import json
import math
import os
import platform
import statistics
import sys
import time

import numba
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import exudyn_hydro  # noqa: E402
from exudyn_hydro import DEFAULT_OIL  # noqa: E402
from exudyn_hydro.films.thrust import (ThrustPadGeometry, ThrustFilm,  # noqa: E402
                                       DoubleActingThrustBearing)

OMEGA = 150000 * 2 * math.pi / 60
#: Cavitation model of both films (``--cavitation``; the run-ups' V2 / V4 levels use
#: two-phase, V1 / V3 half-Sommerfeld).
CAVITATION = "two-phase"
S_TOTAL = 30e-6

#: Per case: default grid (cells per segment in the angle, radial unknowns, radial scheme),
#: the two fine grids of the Richardson reference (cell-centred; the fed regions' edges on
#: cell faces), and the grids of ``--study``. The default is the coarsest grid of the study
#: whose net F_z, M_x and M_y are each within 1 % of the reference (for two-phase films;
#: ``grid_half_sommerfeld`` from that model's own study).
CASES = {
    "bench": dict(
        grid=(20, 14, "nodes"), ref=((80, 24), (160, 48)),
        # half-Sommerfeld's own study (--cavitation half-sommerfeld --study, session 13):
        # 20 x 11 nodes within 0.71 % (F_z 0.66, M_x 0.71, M_y 0.54 %), 20 x 8 not (1.05 %);
        # the 10 x 12 cells grid passes too but by cancellation (its angular refinement
        # moves the error from 0.36 % to 1.02 % and on to 1.29 %)
        grid_half_sommerfeld=(20, 11, "nodes"),
        # feed edges at 2.25 / 6.75 deg of 45: faces on them for n_phi = 20 k; feed radius
        # 8 mm of 6-12: on a face for n_r = 3 k (cells) or a node for n_r + 1 = 3 k (nodes).
        # Even n_r: the shared multigrid coarsens only even sizes (odd n_r >= ~20 stalls).
        study=[(10, 12, "cells"), (20, 12, "cells"), (40, 12, "cells"), (80, 12, "cells"),
               (40, 6, "cells"), (40, 24, "cells"), (40, 48, "cells"), (30, 15, "cells"),
               (20, 18, "cells"),
               (10, 8, "nodes"), (20, 8, "nodes"), (40, 8, "nodes"), (80, 8, "nodes"),
               (20, 2, "nodes"), (20, 5, "nodes"), (20, 11, "nodes"), (20, 23, "nodes"),
               (30, 8, "nodes"), (20, 14, "nodes")]),
    "turbocharger": dict(
        grid=(32, 10, "nodes"), ref=((80, 28), (160, 56)),
        # feed edges at 2.25 / 6.75 deg of 60: on faces for n_phi = 80 k only (groove,
        # taper, land for 20 k; any n_phi with angular='aligned'); feed radius 26 mm of
        # 22-36: n_r = 7 k (cells), n_r + 1 = 7 k (nodes). (16, 6) and (32, 10) cells are
        # the model's coarse and full GRIDS. The angle converges below second order here
        # (aligned cells, n_r = 14: F_z changes -17.6, -12.6, -6.7 N from 20 to 160 cells per
        # pad; first-order F upwinding of the cavitated zone), so the second-order reference
        # is itself uncertain by ~0.1 % (F_z, M_x) and more in the small M_y. Cells grids
        # near n_phi = 20 pass partly by cancellation of the angular error (F_z too small)
        # and the cell-centred radial one (too large), each ~1 % there.
        study=[(16, 6, "cells"), (32, 10, "cells"), (20, 14, "cells"), (40, 14, "cells"),
               (80, 14, "cells"), (160, 14, "cells"), (20, 7, "cells"), (20, 28, "cells"),
               (32, 28, "cells"), (40, 28, "cells"),
               (20, 14, "cells", "aligned"), (40, 14, "cells", "aligned"),
               (80, 14, "cells", "aligned"), (160, 14, "cells", "aligned"),
               (16, 6, "nodes"), (32, 6, "nodes"), (48, 6, "nodes"), (20, 6, "nodes"),
               (20, 13, "nodes"), (40, 13, "nodes"), (80, 13, "nodes"), (20, 27, "nodes"),
               (32, 8, "nodes"), (32, 10, "nodes"), (40, 10, "nodes"), (32, 20, "nodes"),
               (40, 13, "nodes", "aligned")]),
}


def default_grid(case, cavitation):
    """(n_phi per segment, n_r, radial scheme) of the case for a cavitation model: the
    model's own study where one was made (``grid_<model>``), else the two-phase one."""
    c = CASES[case]
    return c.get("grid_" + cavitation.replace("-", "_"), c["grid"])


def bench_geometry():
    d = math.radians
    return ThrustPadGeometry(8, 6e-3, 12e-3, d(9), 100e-6, d(27), 20e-6, d(9),
                             feed_width=d(4.5), feed_radii=(6e-3, 8e-3))


geometry = bench_geometry   # name kept for older callers


def bearing(n_phi, n_r, tol, radial="cells", case="bench", max_iter=None, angular="uniform"):
    """The case's double-acting bearing on an (n_phi per segment, n_r) grid."""
    kw = dict(tol=tol, radial=radial, angular=angular, cavitation=CAVITATION)
    if max_iter is not None:
        kw["max_iter"] = max_iter
    if case == "bench":
        def film():
            return ThrustFilm(bench_geometry(), DEFAULT_OIL, clearance=S_TOTAL / 2, n_phi=n_phi,
                              n_r=n_r, supply_pressure=3e5, temperature=380.0, **kw)
        return DoubleActingThrustBearing(film(), film(), S_TOTAL)
    from models import turbocharger as tc
    model = tc.thrust_bearing(CAVITATION).turbine   # geometry, oil and supply of the model

    def film():
        return ThrustFilm(model.geometry, model.lubricant, clearance=model.clearance,
                          n_phi=n_phi, n_r=n_r, supply_pressure=model.supply_pressure,
                          temperature=tc.OIL_TEMPERATURE, **kw)
    return DoubleActingThrustBearing(film(), film(), 2 * model.clearance)


def operating_point(case):
    """(u m, tilt_x rad, tilt_y rad, omega rad/s) of the case."""
    if case == "bench":
        return 2e-6, 2e-5, 1e-5, OMEGA
    from models import turbocharger as tc
    return 2e-6, 1e-5, 5e-6, tc.OMEGA_MAX


def loads(n_phi, n_r, radial, case, tol=1e-10, angular="uniform"):
    """Net (F_z N, M_x N m, M_y N m) of a steady solve."""
    b = bearing(n_phi, n_r, tol, radial, case, max_iter=20000, angular=angular)
    u, tx, ty, om = operating_point(case)
    r = b.solve(u=u, tilt_x=tx, tilt_y=ty, omega=om)
    if not (r.turbine.converged and r.compressor.converged):
        raise RuntimeError(f"{case} {n_phi}x{n_r} {radial} {angular} did not converge")
    return np.array([r.force, r.moment[0], r.moment[1]])


def reference(case):
    """Richardson extrapolation (second order, ratio 2) of the case's two fine grids."""
    (a1, b1), (a2, b2) = CASES[case]["ref"]
    f1 = loads(a1, b1, "cells", case)
    f2 = loads(a2, b2, "cells", case)
    return f2 + (f2 - f1) / 3.0, f2


def time_solves(n_phi, n_r, tol, repeat, radial="cells", case="bench", step=None,
                eager_flows=False):
    """Median wall and CPU time (s) of a warm-started solve of both films, the mean
    iterations (both films) and the mean wall time (s; the run-up's cost per solve, which
    the slower solves that refactor or meet a new cavitation front weigh into).

    ``step`` (rad): transient, as in a run-up's time steps: the runner's tilt (the case's
    magnitude) precesses synchronously and the runner oscillates axially by a quarter of
    its offset, the orbit advancing ``step`` per time step (0.126: 50 steps per
    revolution, as the run-ups). Each step solves two perturbed trials (Newton iterate,
    finite-difference column) and the step's state, then commits it; all three are timed.
    ``step=None``: steady solves perturbed about a committed steady state (the protocol
    of earlier versions; no time extrapolation of the warm start applies there).
    ``eager_flows``: every solve forms its mass balance (a standalone film's default);
    else as in the bearing elements, on demand (FilmHistory.flows_on_demand), which a
    run-up never asks for.
    """
    b = bearing(n_phi, n_r, tol, radial, case)
    b.compressor.flows_on_demand = b.turbine.flows_on_demand = not eager_flows
    u, tx, ty, om = operating_point(case)
    times, cpu, iters = [], [], []

    def timed(*args, **kw):
        t0 = time.perf_counter()
        c0 = time.thread_time()
        b.solve_kin(*args, **kw)
        cpu.append(time.thread_time() - c0)
        times.append(time.perf_counter() - t0)
        iters.append(b.compressor.out[9] + b.turbine.out[9])

    if step is None:
        b.solve(u=u, tilt_x=tx, tilt_y=ty, omega=om)
        b.commit()
        for k in range(repeat):
            e = 1e-3 * ((k % 7) - 3)
            timed(u * (1 + e), tx * (1 - e), ty, 1e-4 * e, 0.0, 0.0, om)
    else:
        tau = math.hypot(tx, ty)
        dt = step / om
        warm = 20
        for k in range(warm + repeat // 3 + 1):
            a = step * k
            ca, sa = math.cos(a), math.sin(a)
            st = (u * (1 + 0.25 * sa), tau * ca, tau * sa, 0.25 * u * om * ca,
                  -tau * om * sa, tau * om * ca, om)
            trials = ((st[0] * (1 + 1e-3),) + st[1:], (st[0] + 1e-5 * S_TOTAL,) + st[1:], st)
            for kin in trials:
                if k < warm:
                    b.solve_kin(*kin, dt=dt)
                else:
                    timed(*kin, dt=dt)
            b.commit()
    return (statistics.median(times), float(np.mean(iters)), statistics.median(cpu),
            statistics.fmean(times))


def _err(v, ref):
    return np.abs(v / ref - 1.0)


def study(case, ref):
    print(f"grid study ({case}): errors of the net loads vs Richardson of "
          f"{' and '.join(f'{a}x{b}' for a, b in CASES[case]['ref'])} cells/segment (cells)")
    print(f"  {'n_phi':>5s} {'n_r':>4s} {'radial':>6s} {'angle':>7s} {'c/seg':>6s} {'F_z N':>11s} "
          f"{'M_x N m':>11s} {'M_y N m':>11s} {'err F_z':>8s} {'err M_x':>8s} {'err M_y':>8s}")
    rows = {}
    for entry in CASES[case]["study"]:
        a, b, rad = entry[:3]
        ang = entry[3] if len(entry) > 3 else "uniform"
        try:
            v = loads(a, b, rad, case, angular=ang)
        except RuntimeError as exc:
            print(f"  {a:5d} {b:4d} {rad:>6s} {ang:>7s}  {exc}")
            continue
        e = _err(v, ref)
        ok = "  <1 %" if np.all(e < 0.01) else ""
        print(f"  {a:5d} {b:4d} {rad:>6s} {ang:>7s} {a * b:6d} {v[0]:11.4f} {v[1]:11.6f} "
              f"{v[2]:11.6f} {100 * e[0]:7.2f}% {100 * e[1]:7.2f}% {100 * e[2]:7.2f}%{ok}")
        rows[(a, b, rad, ang)] = v
    # observed orders of F_z from successive halvings of the spacing in one direction
    seqs = {}
    for (a, b, rad, ang) in rows:
        seqs.setdefault(("angle", b, rad, ang), []).append(a)
        seqs.setdefault(("radius", a, rad, ang), []).append(b)
    for (direction, fixed, rad, ang), ns in sorted(seqs.items()):
        # the spacing halves: n_phi doubles; n_r doubles (cells) or n_r + 1 does (nodes)
        s = 1 if (direction == "radius" and rad == "nodes") else 0
        for n0 in sorted(ns):
            n1, n2 = 2 * (n0 + s) - s, 4 * (n0 + s) - s
            if n1 not in ns or n2 not in ns:
                continue
            if direction == "angle":
                f = [rows[(n, fixed, rad, ang)][0] for n in (n0, n1, n2)]
            else:
                f = [rows[(fixed, n, rad, ang)][0] for n in (n0, n1, n2)]
            d1, d2 = f[1] - f[0], f[2] - f[1]
            order = math.log2(abs(d1 / d2)) if d2 != 0 else float("nan")
            print(f"  observed order of F_z in the {direction} ({rad}, {ang}, "
                  f"{'n_r' if direction == 'angle' else 'n_phi'} = {fixed}, "
                  f"{n0}/{n1}/{n2}): {order:.2f}")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=sorted(CASES), default="bench")
    ap.add_argument("--n-phi", type=int, default=None, help="cells per pad in the angle")
    ap.add_argument("--n-r", type=int, default=None, help="radial unknowns")
    ap.add_argument("--radial", choices=("cells", "nodes"), default=None)
    ap.add_argument("--tol", type=float, default=1e-7,
                    help="film tolerance (default: the bearing elements' online tolerance)")
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--step", type=float, default=0.126,
                    help="orbit angle per time step (rad) of the transient timing")
    ap.add_argument("--steady", action="store_true",
                    help="time steady solves about a committed state instead (old protocol)")
    ap.add_argument("--study", action="store_true", help="print the grid study")
    ap.add_argument("--cavitation", default="two-phase",
                    choices=("two-phase", "half-sommerfeld", "jfo", "reynolds", "none"))
    ap.add_argument("--eager-flows", action="store_true",
                    help="form the mass balance in every solve (standalone films' default) "
                         "instead of on demand, as the bearing elements' films do")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    global CAVITATION
    CAVITATION = a.cavitation
    c = CASES[a.case]
    grid = default_grid(a.case, CAVITATION)
    n_phi = a.n_phi or grid[0]
    n_r = a.n_r or grid[1]
    radial = a.radial or grid[2]
    ref, fine = reference(a.case)
    v = loads(n_phi, n_r, radial, a.case, a.tol)
    e = _err(v, ref)
    m_err = float(np.linalg.norm(v[1:] - ref[1:]) / np.linalg.norm(ref[1:]))
    import host_reference
    ref_before = host_reference.reference_us()
    t, it, tcpu, tmean = time_solves(n_phi, n_r, a.tol, a.repeat, radial, a.case,
                              None if a.steady else a.step, a.eager_flows)
    ref_after = host_reference.reference_us()
    nseg = bearing(n_phi, n_r, a.tol, radial, a.case).turbine.geometry.n_segments
    res = dict(
        case=a.case, grid=f"2 x {nseg * n_phi} x {n_r} ({radial})", tol=a.tol,
        protocol=("steady" if a.steady else f"transient, {a.step} rad per step")
        + (", balance in every solve" if a.eager_flows else ", balance on demand"),
        median_time_s=t, median_cpu_time_s=tcpu, mean_time_s=tmean, mean_iterations=it, force_N=v[0],
        moment_Nm=v[1:].tolist(),
        reference=ref.tolist(), error_force=e[0], error_moment=e[1:].tolist(),
        moment_error_vs_extrapolated=m_err,
        exudyn_hydro=exudyn_hydro.__version__, numba=numba.__version__, numpy=np.__version__,
        python=sys.version.split()[0], cpu=platform.processor() or platform.machine(),
        host_reference_us=dict(before=ref_before, after=ref_after))
    res["cavitation"] = CAVITATION
    print(f"double-acting thrust bearing ({a.case}), {CAVITATION}, grid {res['grid']}, "
          f"tol {a.tol:g}")
    print(f"  median time per warm-started solve (both films, {res['protocol']}): "
          f"{t * 1e6:.0f} us (CPU {tcpu * 1e6:.0f} us; mean {tmean * 1e6:.0f} us), {it:.1f} "
          f"iterations (both films)")
    print(f"  host reference (scripts/host_reference.py) before / after: min "
          f"{ref_before[0]:.1f} / {ref_after[0]:.1f} us, median {ref_before[1]:.1f} / "
          f"{ref_after[1]:.1f} us")
    print(f"  net force {v[0]:.2f} N, moments {v[1]:.5f} {v[2]:.5f} N m")
    print(f"  reference (Richardson): {ref[0]:.2f} N, {ref[1]:.5f} {ref[2]:.5f} N m; errors "
          f"F_z {100 * e[0]:.2f} %, M_x {100 * e[1]:.2f} %, M_y {100 * e[2]:.2f} %, "
          f"|M| {100 * m_err:.2f} %")
    print(f"  exudyn_hydro {res['exudyn_hydro']}, numba {res['numba']}, numpy {res['numpy']}, "
          f"python {res['python']}, cpu {res['cpu']}")
    if a.study:
        rows = study(a.case, ref)
        res["study"] = [dict(n_phi=k[0], n_r=k[1], radial=k[2], angular=k[3], loads=v.tolist())
                        for k, v in rows.items()]
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=2, default=float)


if __name__ == "__main__":
    main()
