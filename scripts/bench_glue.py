"""Benchmark: the glue between the rotor and its films, with the films taken out (not a test).

Builds the semi-floating-ring rotor of ``bench_bearings.py`` (four journal films and a
double-acting thrust bearing), runs it ``--settle`` steps so that every film has a history
and a Jacobian, then replaces every film solve by a function that returns the film's last
output. What is left of the rotor's force function, of its Jacobian and of the bearings'
commits is the glue in the interpreter (Exudyn's own step not included) that issue 4's
film share measures against. Prints the median over ``--rounds`` rounds of the time per call:

* force call: ``RotorModel.rhs`` at the settled state, each call a new time (the first
  Newton evaluation of a step), inside ``held_differences`` as in a run-up;
* Jacobian: one force call followed by ``RotorModel.jacobian_user_function`` (the
  difference columns of all films, the rotor's Jacobian assembled);
* commits: every bearing's post-step function (the films' history shift included; this
  part is kernel work, not glue).

    python scripts/bench_glue.py [--cavitation half-sommerfeld] [--calls 3000] [--rounds 5]

A micro-benchmark: inside a run the same lines run slower (the films' kernels evict the
caches between them), so it ranks changes to the glue, it does not predict a run's share.
"""
import argparse
import statistics
import sys
import time

import numpy as np

import bench_bearings as BB
import host_reference


def settled_model(cavitation, settle):
    """(mbs, model, couplings, t, q, q_t) of the semi-floating-ring bench after ``settle``
    steps of 5 us."""
    from exudyn_hydro.elements import RotorSimulationSettings, SolveRotor
    from exudyn_hydro.runup import default_absolute_tolerance, RunUpSettings
    BB.CAVITATION = cavitation
    _, mbs, items, bearings = BB.build_sfr((64, 16))
    model = items["model"]
    mbs.Assemble()
    s = RotorSimulationSettings(settle * 5e-6, 5e-6,
                                absoluteTolerance=default_absolute_tolerance(mbs, model),
                                spectralRadius=RunUpSettings().spectralRadius)
    if not SolveRotor(mbs, s):
        raise RuntimeError("the settling run failed")
    sd = mbs.systemData
    q = np.array(sd.GetODE2Coordinates())
    q_t = np.array(sd.GetODE2Coordinates_t())
    couplings = [c for b in bearings for c in b.couplings]
    return mbs, model, couplings, sd.GetTime() + 5e-6, q, q_t


def stub_films(couplings):
    """Every film solve returns the film's last output vector (no solve)."""
    for c in couplings:
        for f in c.films():
            f.solve_kin = (lambda out: (lambda kin, dt=None: out))(f.out)
        bearing = getattr(c, "bearing", None)
        if bearing is not None:
            bearing.solve_runner = (lambda out: (lambda kin, dt=None, omega_carrier=0.0:
                                                 out))(bearing.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cavitation", default="half-sommerfeld",
                    choices=("half-sommerfeld", "two-phase"))
    ap.add_argument("--settle", type=int, default=300, help="steps before the timing")
    ap.add_argument("--calls", type=int, default=3000, help="force calls per round")
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    from exudyn_hydro.elements._coupling import held_differences
    mbs, model, couplings, t, q, q_t = settled_model(a.cavitation, a.settle)
    stub_films(couplings)
    ref_before = host_reference.reference_us()
    force, jac, commit = [], [], []
    n_jac = max(1, a.calls // 20)
    with held_differences(mbs):
        for _ in range(a.rounds):
            t0 = time.perf_counter()
            for k in range(a.calls):
                model.rhs(t + (k % 3) * 1e-12, q, q_t)
            force.append((time.perf_counter() - t0) / a.calls)
            t0 = time.perf_counter()
            for _ in range(n_jac):
                model.rhs(t, q, q_t)
                model.jacobian_user_function(mbs, t, 0, q, q_t, 1.0, 0.5)
            jac.append((time.perf_counter() - t0) / n_jac)
            t0 = time.perf_counter()
            for _ in range(n_jac):
                for c in couplings:
                    # as after a step whose last evaluation was Newton's: no re-solve
                    c._last_is_base = True
                    c._base_tol = 1.0
                    c.post_step(mbs, t)
            commit.append((time.perf_counter() - t0) / n_jac)
    ref_after = host_reference.reference_us()
    print(f"glue of the semi-floating-ring rotor ({len(couplings)} couplings, "
          f"{a.cavitation} films stubbed out), median of {a.rounds} rounds:")
    print(f"  force call           {1e6 * statistics.median(force):8.1f} us "
          f"(rounds {', '.join(f'{1e6 * x:.1f}' for x in force)})")
    print(f"  force call + Jacobian {1e6 * statistics.median(jac):7.1f} us")
    print(f"  commits of all bearings {1e6 * statistics.median(commit):5.1f} us per step")
    print(f"  host reference (scripts/host_reference.py) before / after: min "
          f"{ref_before[0]:.1f} / {ref_after[0]:.1f} us")


if __name__ == "__main__":
    sys.exit(main())
