"""Run-up figures as PNG files (the paper's Figures 11-14): spectrogram over rotor speed,
waterfall, orbits, normalised eccentricity, time signal with envelopes.

matplotlib is imported inside the functions, and figures are drawn on a bare
``matplotlib.figure.Figure`` (Agg canvas) without pyplot, so importing this module costs
nothing and no global backend state is touched. Every function writes one PNG and returns its
path. :func:`plot_runup` makes all of them from a result file (:mod:`.results`) and needs
nothing else: it reads the columns and metadata named in the ``results`` module docstring.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from . import spectra
from .results import read_results

#: Line plots are decimated to at most this many points (a PNG cannot show more).
MAX_LINE_POINTS = 200_000
_MICRO = "\u00b5m"


def _figure(w=6.4, h=4.8):
    from matplotlib.figure import Figure

    return Figure(figsize=(w, h), dpi=120, layout="constrained")


def _save(fig, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png")
    return path


def _decimate(*arrays, n_max=MAX_LINE_POINTS):
    n = len(arrays[0])
    step = max(1, int(math.ceil(n / n_max)))
    return tuple(np.asarray(a)[::step] for a in arrays)


# --------------------------------------------------------------------------- spectrogram
def plot_spectrogram(spec, path, *, side="forward", orders=(1.0, 0.5), freq_ratio_max=1.2,
                     db_range=40.0, scale=1e6, unit=_MICRO, title=None):
    """Spectrogram over speed: x = omega / omega_max, y = f / f_max, colour = amplitude (log).

    ``spec`` is a :class:`~.spectra.Spectrogram` (needs a rotor speed). For a full spectrum
    (complex input) ``side`` picks ``"forward"`` (f > 0), ``"backward"`` (f < 0, drawn as |f|)
    or ``"both"`` (y from -freq_ratio_max to +freq_ratio_max). ``orders`` draws the lines
    f = k f_rot (1X, 0.5X). Amplitudes are multiplied by ``scale`` (default m -> um) and shown
    over ``db_range`` dB below the maximum.
    """
    from matplotlib.colors import LogNorm

    if not np.all(np.isfinite(spec.omega)):
        raise ValueError("the spectrogram has no rotor speed (pass omega to spectrogram)")
    fr = spec.freq_ratio
    amp = spec.amplitude * scale
    if spec.two_sided and side == "forward":
        keep = fr >= 0
    elif spec.two_sided and side == "backward":
        keep = fr <= 0
    elif spec.two_sided and side == "both":
        keep = np.abs(fr) <= freq_ratio_max
    elif spec.two_sided:
        raise ValueError(f"side must be 'forward', 'backward' or 'both', got {side!r}")
    else:
        keep = fr >= 0
    keep &= np.abs(fr) <= freq_ratio_max * 1.001
    y = fr[keep]
    a = amp[keep]
    if side == "backward":
        y = -y
        o = np.argsort(y)
        y, a = y[o], a[o]
    vmax = float(np.nanmax(a)) if a.size else 1.0
    vmax = vmax if vmax > 0 else 1.0
    vmin = vmax * 10 ** (-db_range / 20)
    fig = _figure()
    ax = fig.add_subplot()
    m = ax.pcolormesh(spec.speed_ratio, y, np.maximum(a, vmin), shading="nearest",
                      norm=LogNorm(vmin=vmin, vmax=vmax), cmap="viridis", rasterized=True)
    fig.colorbar(m, ax=ax, label=f"amplitude ({unit})")
    sr = np.array([np.nanmin(spec.speed_ratio), np.nanmax(spec.speed_ratio)])
    for k in orders:
        for sgn in ((1, -1) if side == "both" else (1,)):
            ax.plot(sr, sgn * k * sr, "w--", lw=0.8)
        ax.annotate(f"{k:g}X", (sr[1], k * sr[1]), color="w", fontsize=8,
                    xytext=(-18, 3), textcoords="offset points")
    ax.set_xlabel(r"rotor speed $\Omega/\Omega_{max}$")
    ax.set_ylabel(r"response frequency $f/f_{max}$"
                  + (" (forward > 0)" if side == "both" else f" ({side})" if spec.two_sided
                     else ""))
    ax.set_ylim(-freq_ratio_max if side == "both" else 0.0, freq_ratio_max)
    ax.set_xlim(sr[0], sr[1])
    if title:
        ax.set_title(title)
    return _save(fig, path)


# --------------------------------------------------------------------------- waterfall
def plot_waterfall(wf, path, *, side="forward", freq_ratio_max=1.2, orders=(1.0, 0.5),
                   scale=1e6, unit=_MICRO, title=None):
    """Stacked spectra: each spectrum drawn at the height of its speed ratio, amplitudes
    scaled so that the largest peak spans three speed steps; 1X and 0.5X marked."""
    fr = wf.freq_ratio
    amp = wf.amplitude * scale
    if wf.two_sided and side == "forward":
        keep = (fr >= 0) & (fr <= freq_ratio_max)
    elif wf.two_sided and side == "backward":
        keep = (fr <= 0) & (fr >= -freq_ratio_max)
    else:
        keep = np.abs(fr) <= freq_ratio_max if wf.two_sided else fr <= freq_ratio_max
    x = fr[keep] if side != "backward" else -fr[keep]
    a = amp[:, keep]
    sr = wf.speed_ratio
    step = float(np.median(np.diff(sr))) if sr.size > 1 else 0.1
    amax = float(np.nanmax(a)) if a.size and np.nanmax(a) > 0 else 1.0
    g = 3.0 * step / amax
    fig = _figure(6.4, 6.0)
    ax = fig.add_subplot()
    for j in np.argsort(sr)[::-1]:            # back to front, so nearer spectra hide farther
        base = sr[j]
        ax.fill_between(x, base, base + g * a[j], color="w", lw=0, zorder=2 * (sr.size - j))
        ax.plot(x, base + g * a[j], "k", lw=0.6, zorder=2 * (sr.size - j) + 1)
    for k in orders:
        ax.plot(k * sr, sr, "r--", lw=0.8, zorder=1000)
        ax.annotate(f"{k:g}X", (k * sr[-1], sr[-1]), color="r", fontsize=8,
                    xytext=(2, 4), textcoords="offset points", zorder=1000)
    ax.set_xlabel(r"frequency $f/f_{max}$" + (" (|f|, backward)" if side == "backward" else ""))
    ax.set_ylabel(r"rotor speed $\Omega/\Omega_{max}$ (spectra: "
                  f"{step / g:.3g} {unit} per step)")
    ax.set_xlim(x.min() if x.size else 0, freq_ratio_max)
    if title:
        ax.set_title(title)
    return _save(fig, path)


# --------------------------------------------------------------------------- orbits
def plot_orbits(orbits, path, *, speed_ratio=None, circle=1.0, unit="x / C", title=None):
    """Orbits ``{label: (x, y)}`` (already normalised by the clearance) with the clearance
    circle of radius ``circle``; with ``speed_ratio`` the first orbit is coloured by speed."""
    from matplotlib.collections import LineCollection

    fig = _figure(5.6, 5.0)
    ax = fig.add_subplot()
    th = np.linspace(0, 2 * np.pi, 361)
    if circle:
        ax.plot(circle * np.cos(th), circle * np.sin(th), "k-", lw=1.0, label="clearance")
    colours = ["0.5", "C0", "C1", "C2", "C3"]
    r_max = circle or 0.0
    for i, (label, (x, y)) in enumerate(orbits.items()):
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if speed_ratio is not None and i == 0:
            xs, ys, ss = _decimate(x, y, np.asarray(speed_ratio, dtype=float))
            pts = np.column_stack([xs, ys])
            lc = LineCollection(np.stack([pts[:-1], pts[1:]], axis=1), cmap="plasma", lw=0.6,
                                label=label)
            lc.set_array(0.5 * (ss[:-1] + ss[1:]))
            ax.add_collection(lc)
            fig.colorbar(lc, ax=ax, label=r"$\Omega/\Omega_{max}$ (" + label + ")")
        else:
            xs, ys = _decimate(x, y)
            ax.plot(xs, ys, color=colours[i % len(colours)], lw=0.5, label=label)
        if x.size:
            r_max = max(r_max, float(np.nanmax(np.hypot(x, y))))
    lim = 1.08 * (r_max if r_max > 0 else 1.0)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel(unit)
    ax.set_ylabel(unit.replace("x", "y", 1))
    ax.axhline(0, color="0.85", lw=0.5, zorder=0)
    ax.axvline(0, color="0.85", lw=0.5, zorder=0)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8)
    if title:
        ax.set_title(title)
    return _save(fig, path)


# --------------------------------------------------------------------------- eccentricity
def plot_eccentricity(speed_ratio, eps, path, *, band_points=None, title=None):
    """Normalised eccentricities ``{label: eps}`` over speed ratio: each as the band between its
    running min and max over ``band_points`` samples (default 1/200 of the run) with its
    running mean, like the filled areas of the paper's Figure 13."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d, uniform_filter1d

    s = np.asarray(speed_ratio, dtype=float)
    n = max(1, band_points if band_points is not None else s.size // 200)
    fig = _figure(6.4, 4.0)
    ax = fig.add_subplot()
    for i, (label, e) in enumerate(eps.items()):
        e = np.asarray(e, dtype=float)
        up, lo = maximum_filter1d(e, n, mode="nearest"), minimum_filter1d(e, n, mode="nearest")
        mid = uniform_filter1d(e, n, mode="nearest")
        ss, up, lo, mid = _decimate(s, up, lo, mid)
        ax.fill_between(ss, lo, up, color=f"C{i}", alpha=0.35, lw=0)
        ax.plot(ss, mid, color=f"C{i}", lw=0.8, label=label)
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_xlabel(r"rotor speed $\Omega/\Omega_{max}$")
    ax.set_ylabel(r"normalised eccentricity $\varepsilon = e/C$")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=8, loc="lower right")
    if title:
        ax.set_title(title)
    return _save(fig, path)


# --------------------------------------------------------------------------- time signal
def plot_time_signal(speed_ratio, x, env, path, *, scale=1e6, unit=_MICRO, title=None):
    """Signal over speed ratio with its upper and lower envelopes (an :class:`~.spectra.Envelopes`)
    and, below, half their difference: the oscillation about the stationary position (Fig. 12)."""
    s, x, up, lo, hr = _decimate(np.asarray(speed_ratio, dtype=float), np.asarray(x) * scale,
                                 env.upper * scale, env.lower * scale, env.half_range * scale)
    fig = _figure(6.4, 5.2)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(s, x, color="0.6", lw=0.3, label="signal")
    ax1.plot(s, up, "k", lw=0.8, label="envelopes")
    ax1.plot(s, lo, "k", lw=0.8)
    ax1.set_ylabel(f"displacement ({unit})")
    ax1.legend(fontsize=8, loc="upper left")
    ax2.plot(s, hr, "C3", lw=0.9)
    ax2.set_ylabel(f"(upper - lower)/2 ({unit})")
    ax2.set_xlabel(r"rotor speed $\Omega/\Omega_{max}$")
    ax2.set_ylim(bottom=0)
    if title:
        ax1.set_title(title)
    return _save(fig, path)


# --------------------------------------------------------------------------- one call
def _films_of(res, bearing):
    meta_films = dict(res.metadata.get("films") or {})
    names = list(meta_films) or sorted({c[:-3] for c in res.names if c.endswith(".ex")})
    return [f for f in names if (f == bearing or f.startswith(bearing + "."))
            and f + ".ex" in res and f + ".ey" in res]


def _clearance(res, film):
    info = (res.metadata.get("films") or {}).get(film) or {}
    c = info.get("clearance") if isinstance(info, dict) else None
    if c is None or not c > 0:
        raise ValueError(f"metadata['films'][{film!r}]['clearance'] (m) is needed to normalise "
                         f"the film's orbit and eccentricity")
    return float(c)


def plot_runup(path_to_results, out_dir, station=None, bearings=None, *, window_time=None,
               overlap=0.75, band=(0.1, 0.7), rel_threshold=0.3, abs_threshold=None,
               min_windows=3, station_clearance=None, prefix="runup"):
    """All run-up figures and a summary (Table 3 quantities) from one result file.

    Parameters
    ----------
    path_to_results : the result set (``run``, ``run.json`` or ``run.f64``).
    out_dir : directory for the PNG files and ``<prefix>_summary.json``.
    station : rotor station for the spectrogram, waterfall, time signal and station orbit
        (columns ``<station>.ux``, ``.uy``); default: first of ``metadata['stations']``.
    bearings : bearing names; the films ``<bearing>`` or ``<bearing>.*`` with ``.ex``/``.ey``
        columns and a clearance in ``metadata['films']`` give one normalised orbit figure per
        bearing and the eccentricity figure; default: all films, grouped by the name before
        the first dot.
    window_time : spectral window (s); default: 50 revolutions at the maximum speed, at most
        1/16 of the run.
    band, rel_threshold, abs_threshold, min_windows : passed to
        :func:`~.spectra.detect_subsynchronous_onset`.
    station_clearance : clearance (m) to normalise the station orbit; default: draw it in um.

    Returns a dict figure name -> path (``spectrogram``, ``full_spectrogram``, ``waterfall``,
    ``time_signal``, ``orbit_<station>``, ``orbit_<bearing>``, ``eccentricity``, ``summary``).
    """
    res = read_results(path_to_results)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = res.metadata
    if res.time is None or "omega" not in res:
        raise ValueError("the result set needs a time column and an 'omega' column")
    if station is None:
        stations = list(meta.get("stations") or [])
        station = stations[0] if stations else next(
            (c[:-3] for c in res.names if c.endswith(".ux")), None)
        if station is None:
            raise ValueError("no station: pass station= or write '<station>.ux' columns")
    for c in (f"{station}.ux", f"{station}.uy"):
        if c not in res:
            raise ValueError(f"no column {c!r}; columns are {list(res.names)}")
    t, om = res.time, res["omega"]
    xs, ys = res[f"{station}.ux"], res[f"{station}.uy"]
    try:
        spectra.sample_rate(t)
        tu, omu, xu, yu = t, om, xs, ys
    except ValueError:
        tu, omu, xu, yu = spectra.resample_uniform(t, om, xs, ys)
    om_max = float(meta.get("omega_max") or np.nanmax(np.abs(om)))
    f_max = om_max / (2 * np.pi)
    duration = float(tu[-1] - tu[0])
    if window_time is None:
        window_time = min(50.0 / f_max, duration / 16)
    z = xu + 1j * yu
    paths = {}
    label = meta.get("model", "run")
    level = meta.get("bearing_model")
    head = f"{label}" + (f" ({level})" if level else "") + f", {station}"

    spec = spectra.spectrogram(tu, z, omu, window_time=window_time, overlap=overlap,
                               omega_max=om_max)
    paths["spectrogram"] = plot_spectrogram(spec, out / f"{prefix}_spectrogram.png",
                                            side="forward", title=head + ", forward whirl")
    paths["full_spectrogram"] = plot_spectrogram(spec, out / f"{prefix}_full_spectrogram.png",
                                                 side="both", title=head + ", full spectrum")
    wf = spectra.waterfall(tu, omu, z, window_time=window_time, n_steps=24, omega_max=om_max)
    paths["waterfall"] = plot_waterfall(wf, out / f"{prefix}_waterfall.png", title=head)
    env = spectra.envelopes(tu, xu, window_time)
    paths["time_signal"] = plot_time_signal(omu / om_max, xu, env,
                                            out / f"{prefix}_time_signal.png",
                                            title=head + ", horizontal (x)")
    if station_clearance:
        orb, circ, unit = {station: (xs / station_clearance, ys / station_clearance)}, 1.0, "x / C"
    else:
        orb, circ, unit = {station: (xs * 1e6, ys * 1e6)}, 0.0, f"x ({_MICRO})"
    paths[f"orbit_{station}"] = plot_orbits(orb, out / f"{prefix}_orbit_{station}.png",
                                            speed_ratio=om / om_max, circle=circ, unit=unit,
                                            title=head)
    if bearings is None:
        films_all = list((meta.get("films") or {})) or sorted(
            {c[:-3] for c in res.names if c.endswith(".ex")})
        bearings = list(dict.fromkeys(f.split(".")[0] for f in films_all))
    eps = {}
    for b in bearings:
        films = _films_of(res, b)
        if not films:
            raise ValueError(f"bearing {b!r}: no film columns '<{b}>[.<film>].ex/.ey'")
        orb = {}
        for f in films:
            c = _clearance(res, f)
            ex, ey = res[f + ".ex"] / c, res[f + ".ey"] / c
            orb[f] = (ex, ey)
            eps[f] = res[f + ".eps"] if f + ".eps" in res else np.hypot(ex, ey)
        paths[f"orbit_{b}"] = plot_orbits(orb, out / f"{prefix}_orbit_{b}.png",
                                          speed_ratio=om / om_max, title=f"{label}, {b}")
    if eps:
        n_band = int(round(window_time * (len(t) - 1) / (t[-1] - t[0])))
        paths["eccentricity"] = plot_eccentricity(om / om_max, eps,
                                                  out / f"{prefix}_eccentricity.png",
                                                  band_points=n_band, title=str(label))
    on = spectra.detect_subsynchronous_onset(tu, omu, xu, yu, band=band,
                                             rel_threshold=rel_threshold,
                                             abs_threshold=abs_threshold,
                                             min_windows=min_windows, window_time=window_time,
                                             overlap=overlap, omega_max=om_max)
    summary = {
        "results": str(Path(path_to_results)), "station": station, "status": res.status,
        "model": meta.get("model"), "bearing_model": level, "omega_max": om_max,
        "window_time": on.window_time, "hop_time": on.hop_time,
        # None: the 1X amplitude peaks at an end of the run, or of its part before the
        # whirl onset (resonance outside it, or hidden by the whirl)
        "synchronous_resonance": None if math.isnan(on.resonance_fraction)
        else on.resonance_fraction,
        "synchronous_resonance_omega": None if math.isnan(on.resonance_omega)
        else on.resonance_omega,
        "oil_whip_detected": on.detected,
        "start_of_oil_whip": on.onset_fraction if on.detected else None,
        "onset_omega": on.onset_omega if on.detected else None,
        "response_frequency": on.response_ratio if on.detected else None,
        "response_frequency_hz": on.response_frequency if on.detected else None,
        "response_order": on.response_order if on.detected else None,
        "criterion": {"band": list(band), "rel_threshold": rel_threshold,
                      "abs_threshold": abs_threshold, "min_windows": min_windows},
    }
    sp = out / f"{prefix}_summary.json"
    sp.write_text(json.dumps(summary, indent=1))
    paths["summary"] = sp
    return paths
