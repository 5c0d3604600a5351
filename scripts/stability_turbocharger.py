"""Linear stability of the turbocharger model: the oil-whirl threshold per bearing level.

For each speed the model (models/turbocharger.py) is built at that constant speed, put at
its static equilibrium (the run-up driver's ``solve_static``) and linearised there
(``RotorModel.eigenvalues``: the bearing elements' Jacobians of steady films, i.e.
quasi-static stiffness and damping; the two-phase films' history is left out). Prints the
least stable oscillatory eigenvalue per speed of the scan, then the threshold speed where
its real part crosses zero (bisection to ``--xtol`` of the end speed) and the whirl
frequency ratio there, next to the run-up onsets of ``scripts/compare_levels.py`` if
their summaries are in ``--results``. A run-up detects its onset later than the linear
threshold: the whirl must first grow from the start transient's amplitude. Not a test:

    python scripts/stability_turbocharger.py [--level V1 V2] [--full] [--speeds 0.1 0.2 ...]
                                             [--xtol 0.005] [--results results]
"""
import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

import exudyn as exu
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from models import turbocharger as tc  # noqa: E402
from exudyn_hydro import runup as RU  # noqa: E402
from exudyn_hydro.rotor import ConstantSpeed  # noqa: E402
import compare_levels  # noqa: E402


def whirl_eigenvalue(level, fraction, coarse=True):
    """Least stable oscillatory eigenvalue (1/s) at ``fraction`` of the end speed."""
    om = fraction * tc.OMEGA_MAX
    m = tc.build(level, ConstantSpeed(om), coarse)
    # the driver only for its static solve: nothing is written under resultPath
    s = RU.RunUpSettings(stepSize=1e-5, outputPeriod=1e-4, progress=False, staticGuess=0.5,
                         resultPath=os.path.join(tempfile.gettempdir(), "stability"))
    ru = RU.RunUp(m["mbs"], m["rotor"], s, stations={"compressor": m["stations"]["compressor"]},
                  bearings=m["bearings"])
    ru.solve_static()
    model = m["rotor"]["model"]
    q, v = model.coordinates(configuration=exu.ConfigurationType.Initial)
    lam = model.eigenvalues(0.0, q, np.zeros_like(v))
    osc = lam[np.abs(lam.imag) > 1e-6 * om]     # whirl modes; drops the rigid-body zeros
    return osc[0]


def threshold(level, speeds, coarse, xtol):
    """(scan rows, threshold fraction or None, whirl ratio there)."""
    rows = [(f, whirl_eigenvalue(level, f, coarse)) for f in speeds]
    for (f0, l0), (f1, l1) in zip(rows, rows[1:]):
        if l0.real <= 0.0 < l1.real:
            a, b = f0, f1
            while b - a > xtol:
                c = 0.5 * (a + b)
                if whirl_eigenvalue(level, c, coarse).real > 0.0:
                    b = c
                else:
                    a = c
            f = 0.5 * (a + b)
            lam = whirl_eigenvalue(level, f, coarse)
            return rows, f, abs(lam.imag) / (f * tc.OMEGA_MAX)
    return rows, None, None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--level", nargs="+", default=["V1", "V2", "V3", "V4"],
                    choices=sorted(tc.LEVELS))
    ap.add_argument("--full", action="store_true", help="the fine grids")
    ap.add_argument("--speeds", type=float, nargs="+",
                    default=[0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    ap.add_argument("--xtol", type=float, default=0.005)
    ap.add_argument("--results", default="results")
    a = ap.parse_args(argv)
    coarse = not a.full
    for level in a.level:
        rows, f, ratio = threshold(level, sorted(a.speeds), coarse, a.xtol)
        print(f"{level} ({'coarse' if coarse else 'fine'} grids): least stable whirl "
              f"eigenvalue, growth rate 1/s and frequency / rotor frequency")
        for fr, lam in rows:
            print(f"  {fr:5.3f} of the end speed: {lam.real:+9.2f} 1/s, "
                  f"{abs(lam.imag) / (fr * tc.OMEGA_MAX):.3f}")
        s = compare_levels.read_level(a.results, level, coarse)
        onset = s.get("start_of_oil_whip") if s else None
        print("  linear threshold: " + (f"{f:.3f} of the end speed, whirl at {ratio:.3f} of "
                                        f"the rotor frequency" if f is not None else
                                        "none in the scan")
              + (f"; run-up onset {onset:.3f} ({s['results']})" if onset is not None
                 else ""))


if __name__ == "__main__":
    main()
