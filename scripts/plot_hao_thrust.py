"""Paper Figures 8 and 9 (Lubricants 2021, 9, 44, section 2.6.2): Hao's grooved thrust bearing.

Figure 8: gauge pressure and lubricant fraction at the centre radius r = 28 mm against the
angle, for reference bubble contents r0 = 0 and 0.025 (two-phase model).
Figure 9: gauge pressure and fraction over one segment (r0 = 0).

    python scripts/plot_hao_thrust.py            # writes results/hao_fig8.png, hao_fig9.png
    python scripts/plot_hao_thrust.py --table    # also prints the convergence table

``compute`` returns the numbers (tests and readers can import it); ``plot`` draws them.
"""
import argparse
import math
import os

import numpy as np

from exudyn_hydro import Lubricant
from exudyn_hydro.films.thrust import ThrustPadGeometry, ThrustFilm

OMEGA = 333.98 * 2 * math.pi / 60   #: runner speed (rad/s), paper Table 2
H_MIN = 15.4e-6                     #: land gap (m)


def hao_film(r0=0.0, cavitation="two-phase", n_phi=240, n_r=17):
    """One periodic segment: groove 8.4 deg at 15.4 + 10.2 um, then land 6.6 deg (Table 1)."""
    g = ThrustPadGeometry(24, 24e-3, 32e-3, math.radians(8.4), 10.2e-6, 0.0, 0.0,
                          math.radians(6.6))
    lub = Lubricant.isoviscous(0.083, 812.0, alpha_b=0.08, r0=r0, p0=1e5, T0=295.65)
    return ThrustFilm(g, lub, clearance=H_MIN, n_phi=n_phi, n_r=n_r, cavitation=cavitation,
                      periodic_segment=True)


def compute(r0_values=(0.0, 0.025), n_phi=240, n_r=17):
    """Solve the case for each r0; returns a dict r0 -> dict of angle (deg), radius (m) and
    the fields (gauge pressure Pa, fraction), the r = 28 mm rows and the scalar results."""
    out = {}
    for r0 in r0_values:
        f = hao_film(r0, n_phi=n_phi, n_r=n_r)
        res = f.solve(z=H_MIN, omega_runner=OMEGA)
        j = int(np.argmin(abs(f.r - 28e-3)))
        phi = np.degrees(f.phi)
        pg = res.pressure - f.p_ambient
        out[r0] = dict(phi=phi, r=f.r.copy(), p=pg, F=res.fraction, p28=pg[:, j],
                       F28=res.fraction[:, j], p_max28=pg[:, j].max(),
                       F_min28=res.fraction[:, j].min(), force=res.force,
                       zone=_zone(phi, pg[:, j]), full=_zone(phi, res.fraction[:, j] - 1 + 1e-12))
    return out


def _zone(phi, y):
    k = np.nonzero(y > 0)[0]
    if k.size == 0:
        return (math.nan, math.nan)
    a, b = k[0], k[-1]
    if a == 0 or b == len(y) - 1:
        return (phi[a], phi[b])
    return (phi[a - 1] + (phi[a] - phi[a - 1]) * (-y[a - 1]) / (y[a] - y[a - 1]),
            phi[b] + (phi[b + 1] - phi[b]) * (-y[b]) / (y[b + 1] - y[b]))


def convergence_table(cells=(30, 60, 120, 240, 480), n_r=9):
    """Rows (cells per segment, p_max at 28 mm in MPa, F_min at 28 mm) for r0 = 0."""
    rows = []
    for n in cells:
        d = compute((0.0,), n_phi=n, n_r=n_r)[0.0]
        rows.append((n, d["p_max28"] / 1e6, d["F_min28"]))
    return rows


def plot(data, folder="results"):
    """Draw Figures 8 and 9 into ``folder``; returns the file names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(folder, exist_ok=True)
    fig, ax = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for r0, d in data.items():
        ax[0].plot(d["phi"], d["p28"] / 1e6, label=f"r0 = {r0:g}")
        ax[1].plot(d["phi"], d["F28"], label=f"r0 = {r0:g}")
    ax[0].set_ylabel("gauge pressure (MPa)")
    ax[1].set_ylabel("lubricant fraction F (-)")
    ax[1].set_xlabel("angle (deg)")
    ax[0].set_title("Fig. 8: r = 28 mm, h_min = 15.4 um, n = 333.98 rpm")
    for a in ax:
        a.grid(True)
        a.legend()
        a.axvline(8.4, color="0.6", lw=0.8)
    f8 = os.path.join(folder, "hao_fig8.png")
    fig.tight_layout()
    fig.savefig(f8, dpi=120)
    plt.close(fig)

    d = data[min(data)]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    P, R = np.meshgrid(d["phi"], d["r"] * 1e3, indexing="ij")
    c0 = ax[0].contourf(P, R, d["p"] / 1e6, 30)
    fig.colorbar(c0, ax=ax[0], label="gauge pressure (MPa)")
    c1 = ax[1].contourf(P, R, d["F"], 30)
    fig.colorbar(c1, ax=ax[1], label="lubricant fraction (-)")
    for a in ax:
        a.set_xlabel("angle (deg)")
        a.set_ylabel("radius (mm)")
    fig.suptitle(f"Fig. 9: one segment, r0 = {min(data):g}")
    f9 = os.path.join(folder, "hao_fig9.png")
    fig.tight_layout()
    fig.savefig(f9, dpi=120)
    plt.close(fig)
    return f8, f9


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", action="store_true", help="print the grid-convergence table")
    ap.add_argument("--out", default="results")
    args = ap.parse_args()
    data = compute()
    print("paper: r0=0 -> 0.30 MPa, 6.2-13.9 deg, F_min 0.63; r0=0.025 -> 0.28 MPa, "
          "6.7-13.2 deg, F_min 0.62")
    for r0, d in data.items():
        print(f"r0={r0:<6g} p_max(28 mm)={d['p_max28'] / 1e6:.4f} MPa  F_min={d['F_min28']:.4f}  "
              f"p>0 on {d['zone'][0]:.2f}-{d['zone'][1]:.2f} deg  F=1 on "
              f"{d['full'][0]:.2f}-{d['full'][1]:.2f} deg  ring load {d['force']:.2f} N")
    hs = hao_film(cavitation="half-sommerfeld")
    rh = hs.solve(z=H_MIN, omega_runner=OMEGA)
    j = int(np.argmin(abs(hs.r - 28e-3)))
    print(f"half-sommerfeld p_max(28 mm)={(rh.pressure[:, j].max() - 1e5) / 1e6:.4f} MPa, "
          f"ring load {rh.force:.2f} N")
    if args.table:
        print("cells/segment  p_max(28 mm) MPa  F_min")
        for n, p, fm in convergence_table():
            print(f"{n:13d}  {p:16.4f}  {fm:.4f}")
    for name in plot(data, args.out):
        print("wrote", name)
