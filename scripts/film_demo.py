"""Main job of this stage: a turbocharger inner ring film under each cavitation model.

Until the Exudyn run-up lands (issue 4) this is what the package's main command runs: a
three-lobe inner film of a semi-floating ring bearing (journal R = 7.5 mm, L = 8 mm,
c = 20 um, fed through four holes at 3 bar) at 100 000 rpm and eccentricity 0.6, solved with
'half-sommerfeld', 'reynolds', 'two-phase' and 'jfo'. It prints the loads and writes
results/film_demo.png (centre-plane pressure and lubricant fraction over the angle).

    python scripts/film_demo.py
"""
import math
import os

import numpy as np

import exudyn_hydro as eh

MODELS = ("half-sommerfeld", "reynolds", "two-phase", "jfo")


def compute(n_circ=96, n_axial=16):
    oil = eh.DEFAULT_OIL
    geo = eh.JournalGeometry(radius=7.5e-3, length=8e-3, clearance=20e-6, n_lobes=3,
                             preload=0.3, lobe_offset=0.5, lobe_start=math.radians(-20))
    holes = tuple(eh.FeedHole(angle=a, z=0.0, diameter=1.5e-3, pressure=3e5)
                  for a in np.radians([45.0, 135.0, 225.0, 315.0]))
    out = {}
    for model in MODELS:
        f = eh.JournalFilm(geo, oil, n_circ=n_circ, n_axial=n_axial, cavitation=model,
                           supply=holes, temperature=373.15)
        r = f.solve(ex=0.6 * 20e-6 * math.cos(-1.2), ey=0.6 * 20e-6 * math.sin(-1.2),
                    omega_journal=100000 * 2 * math.pi / 60)
        out[model] = dict(result=r, theta=f.theta.copy())
    return out


def plot(out, path="results/film_demo.png"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for model, d in out.items():
        r, th = d["result"], np.degrees(d["theta"])
        j = r.pressure.shape[1] // 2
        p = r.pressure[:, j]
        if model == "half-sommerfeld":   # what the model carries in its loads
            p = np.maximum(p, 1e5)
        a1.plot(th, (p - 1e5) / 1e6, label=model)
        a2.plot(th, r.fraction[:, j], label=model)
    a1.set_ylabel("gauge pressure (MPa)")
    a2.set_ylabel("lubricant fraction (-)")
    a2.set_xlabel("angle (deg)")
    a1.legend()
    a1.set_title("three-lobe inner film, 100 000 rpm, eps = 0.6 (centre plane)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return path


def main():
    out = compute()
    for model, d in out.items():
        r = d["result"]
        print(f"{model:>16}: F = ({r.force[0]:8.2f}, {r.force[1]:8.2f}) N, p_max "
              f"{r.p_max / 1e6:6.2f} MPa, F_min {r.fraction_min:5.3f}, torque "
              f"{r.torque_journal * 1e3:6.3f} N mm, {r.iterations} iterations")
    print("wrote", plot(out))


if __name__ == "__main__":
    main()
