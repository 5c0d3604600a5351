"""Post-processing: result files, run-up spectra, whirl onset, plots.

Every expected value is built into a synthetic signal (closed form), never taken from this
code's output. Tolerances: amplitudes 2 % (the brief's criterion for amplitude-correct Hann
scaling), onset speed one window's speed increment (the window is the resolution of any
short-time method), response frequency one frequency bin.
"""
import json
import math
import warnings

import numpy as np
import pytest

from exudyn_hydro.post import spectra as sp
from exudyn_hydro.post.results import (ResultReader, ResultWriter, TruncatedResultWarning,
                                       read_results, result_paths)

TWO_PI = 2 * math.pi


# =========================================================================== result files
def _rows(n, n_col, seed=0):
    return np.random.default_rng(seed).standard_normal((n, n_col))


def test_round_trip(tmp_path):
    """Rows appended one by one and in blocks, across chunk boundaries, come back bit-exact;
    units, metadata (numpy values converted) and the status survive."""
    cols = ["t", "omega", "disc.ux", "disc.uy", "cs.inner.eps"]
    data = _rows(53, len(cols))
    meta = {"model": "jeffcott", "bearing_model": "V4", "stations": ["disc"],
            "films": {"cs.inner": {"clearance": np.float64(2e-5)}}, "sample_rate": np.int64(5000)}
    with ResultWriter(tmp_path / "run", cols, {"t": "s", "omega": "rad/s", "disc.ux": "m"},
                      meta, chunk_rows=7) as w:
        w.append(data[0])
        w.append(data[1:20])
        for r in data[20:]:
            w.append(r)
    res = read_results(tmp_path / "run.json")
    assert res.status == "complete" and res.complete and res.n_rows == 53
    assert np.array_equal(res.data, data)
    assert np.array_equal(res.time, data[:, 0])
    assert np.array_equal(res["cs.inner.eps"], data[:, 4])
    assert res.units["omega"] == "rad/s" and res.units["disc.uy"] == ""
    assert res.metadata["films"]["cs.inner"]["clearance"] == 2e-5
    assert res.metadata["sample_rate"] == 5000
    assert set(res.with_prefix("disc")) == {"ux", "uy"}
    with pytest.raises(ValueError):
        res.data[0, 0] = 1.0                      # read-only


def test_truncated_file_is_readable(tmp_path):
    """A run that dies mid-write: the flushed rows are read, the partial row is dropped with a
    warning, the header still says 'running'."""
    cols = ["t", "omega", "x"]
    data = _rows(40, 3, seed=1)
    w = ResultWriter(tmp_path / "run", cols, chunk_rows=1000)
    w.append(data[:25])
    w.flush()
    w.append(data[25:])                           # buffered, never written: lost in the crash
    hdr, dat = result_paths(tmp_path / "run")
    with open(dat, "ab") as f:                    # a row cut off after 13 of its 24 bytes
        f.write(data[25].astype("<f8").tobytes()[:13])
    with pytest.warns(TruncatedResultWarning, match="partial row"):
        res = read_results(tmp_path / "run")
    assert res.status == "running" and not res.complete
    assert res.n_rows == 25
    assert np.array_equal(res.data, data[:25])
    w._f.close()


def test_reader_while_running_and_failed_status(tmp_path):
    """A reader sees every flushed row while the writer runs; an exception inside ``with``
    marks the set 'failed' with the reason and keeps the rows."""
    cols = ["t", "x"]
    with pytest.raises(RuntimeError):
        with ResultWriter(tmp_path / "run", cols, chunk_rows=4) as w:
            w.append(np.arange(6.0).reshape(3, 2))           # buffered: nothing on disk
            rd = ResultReader(tmp_path / "run")
            assert rd.n_rows == 0 and rd.status == "running"
            w.append(np.arange(4.0).reshape(2, 2))           # chunk full: 5 rows written
            assert rd.n_rows == 5
            w.append([7.0, 8.0])
            assert rd.n_rows == 5
            w.flush()
            assert rd.n_rows == 6
            raise RuntimeError("film cs.inner did not converge at t = 0.125 s")
    res = read_results(tmp_path / "run")
    assert res.status == "failed" and "cs.inner" in res.info["error"]
    assert res.n_rows == 6


def test_reopen_after_checkpoint(tmp_path):
    """Resume: rows after the checkpoint time and a partial row are cut; appending continues."""
    cols = ["t", "x"]
    t = np.arange(20) * 0.01
    w = ResultWriter(tmp_path / "run", cols)
    w.append(np.column_stack([t, t ** 2]))
    w.flush()
    with open(result_paths(tmp_path / "run")[1], "ab") as f:
        f.write(b"\x00" * 5)
    w._f.close()                                  # the process died
    w2 = ResultWriter.reopen(tmp_path / "run", keep_until=0.095)
    assert w2.n_rows == 10
    t2 = 0.1 + np.arange(5) * 0.01
    w2.append(np.column_stack([t2, t2 ** 2]))
    w2.close()
    with warnings.catch_warnings():
        warnings.simplefilter("error")            # nothing truncated any more
        res = read_results(tmp_path / "run")
    assert res.n_rows == 15 and res.complete
    assert np.allclose(res.time, np.r_[t[:10], t2])
    assert res.info["reopened"][0]["rows_kept"] == 10


def test_writer_bad_input(tmp_path):
    with pytest.raises(ValueError, match="unique"):
        ResultWriter(tmp_path / "a", ["t", "x", "x"])
    with pytest.raises(ValueError, match="time_column"):
        ResultWriter(tmp_path / "b", ["time", "x"])
    with pytest.raises(TypeError, match="JSON"):
        ResultWriter(tmp_path / "c", ["t"], metadata={"bad": object()})
    w = ResultWriter(tmp_path / "d", ["t", "x"])
    with pytest.raises(ValueError, match="2 columns"):
        w.append([1.0, 2.0, 3.0])
    w.close()
    with pytest.raises(FileExistsError):
        ResultWriter(tmp_path / "d", ["t", "x"])


# =========================================================================== spectra
def test_amplitude_correct_scaling_off_bin():
    """A tone between bins (offset 0.37 bin: -8.5 % raw Hann loss) is recovered within 2 % by
    hann_peak, for a real signal and for each circle of a complex one; an on-bin tone is exact."""
    fs, n = 1000.0, 1000
    t = np.arange(n) / fs
    f_on, f_off = 50.0, 73.37                     # bins of 1 Hz
    x = 2.0 * np.cos(TWO_PI * f_on * t + 0.4) + 0.7 * np.cos(TWO_PI * f_off * t - 1.0)
    s = sp.spectrogram(t, x, nperseg=n, overlap=0.0)
    a = s.amplitude[:, 0]
    assert a[50] == pytest.approx(2.0, rel=1e-4)   # 1e-5: sidelobe of the other tone
    k = int(np.argmax(np.where(s.freq > 60, a, 0)))
    assert abs(a[k] / 0.7 - 1) > 0.05             # raw scalloping is visible ...
    kk, amp = sp.hann_peak(a, k)
    assert amp == pytest.approx(0.7, rel=0.02)   # ... and corrected
    assert kk * s.df == pytest.approx(f_off, abs=0.05)
    z = 3.0 * np.exp(1j * TWO_PI * f_off * t) + 1.0 * np.exp(-1j * (TWO_PI * f_off * t + 0.5))
    freq, az = sp.full_spectrum(z.real, z.imag, fs)
    df = freq[1] - freq[0]
    for sign, ref in ((+1, 3.0), (-1, 1.0)):
        k = int(np.argmin(abs(freq - sign * round(f_off))))
        kk, amp = sp.hann_peak(az, k)
        assert amp == pytest.approx(ref, rel=0.02)
        assert freq[0] + kk * df == pytest.approx(sign * f_off, abs=0.05)


def test_forward_backward_separation():
    """Full spectrum of x + i y: a forward circle gives nothing at -f; an ellipse splits into
    its forward (a+b)/2 and backward (a-b)/2 circles."""
    fs, n = 2000.0, 2000
    t = np.arange(n) / fs
    f = 40.0
    freq, a = sp.full_spectrum(np.cos(TWO_PI * f * t), np.sin(TWO_PI * f * t), fs)
    kp, km = np.argmin(abs(freq - f)), np.argmin(abs(freq + f))
    assert a[kp] == pytest.approx(1.0, rel=1e-9) and a[km] < 1e-9
    ax_, by_ = 5.0, 2.0                           # ellipse x = a cos, y = b sin
    freq, a = sp.full_spectrum(ax_ * np.cos(TWO_PI * f * t), by_ * np.sin(TWO_PI * f * t), fs)
    assert a[kp] == pytest.approx((ax_ + by_) / 2, rel=1e-9)
    assert a[km] == pytest.approx((ax_ - by_) / 2, rel=1e-9)


def _runup(forward_sub=True, fs=10_000.0, duration=10.0, f0=30.0, f_max=300.0, a1=10e-6,
           b1=2e-6, a2=5e-6, f_whip=0.16 * 300.0, onset_fraction=0.5, noise=1e-8):
    """Synthetic run-up: constant acceleration f0 -> f_max; forward 1X circle a1 plus backward
    1X b1 (an elliptical unbalance orbit); from the speed onset_fraction * f_max on, an oil whip
    of amplitude a2 at the constant frequency f_whip (forward or backward); white noise."""
    t = np.arange(int(round(duration * fs))) / fs
    omega = TWO_PI * (f0 + (f_max - f0) * t / duration)
    phi = sp.rotor_angle(t, omega)
    z = a1 * np.exp(1j * phi) + b1 * np.exp(-1j * (phi + 0.7))
    t_on = (onset_fraction * f_max - f0) / (f_max - f0) * duration
    sgn = 1.0 if forward_sub else -1.0
    z = z + (t >= t_on) * a2 * np.exp(sgn * 1j * (TWO_PI * f_whip * t + 0.3))
    rng = np.random.default_rng(7)
    z = z + noise * (rng.standard_normal(t.size) + 1j * rng.standard_normal(t.size))
    return dict(t=t, omega=omega, x=z.real, y=z.imag, t_on=t_on,
                alpha=TWO_PI * (f_max - f0) / duration, omega_max=TWO_PI * f_max,
                a1=a1, b1=b1, a2=a2, f_whip=f_whip, onset_fraction=onset_fraction)


def test_runup_onset_amplitudes_frequency():
    """Oil-whip onset on a run-up: onset speed within one window's speed increment, response
    frequency within one bin, 1X (forward and backward) and whip amplitudes within 2 %."""
    r = _runup()
    wt = 0.2
    on = sp.detect_subsynchronous_onset(r["t"], r["omega"], r["x"], r["y"], window_time=wt,
                                        band=(0.1, 0.7), rel_threshold=0.3, min_windows=3)
    assert on.detected
    d_omega_window = r["alpha"] * on.window_time
    omega_on = r["onset_fraction"] * r["omega_max"]
    assert abs(on.onset_omega - omega_on) <= d_omega_window
    assert on.onset_fraction == pytest.approx(r["onset_fraction"],
                                              abs=d_omega_window / r["omega_max"])
    df = 1.0 / on.window_time
    assert abs(on.response_frequency - r["f_whip"]) <= df
    assert on.response_ratio == pytest.approx(0.16, abs=df / 300.0)
    # amplitudes in windows that do not straddle the switch-on
    clean = np.abs(on.time - r["t_on"]) > on.window_time
    after = on.time > r["t_on"] + on.window_time
    assert np.allclose(on.sync_amplitude[clean], r["a1"], rtol=0.02)
    assert np.allclose(on.sub_amplitude[after], r["a2"], rtol=0.02)
    tr = sp.order_track(r["t"], r["omega"], r["x"] + 1j * r["y"], window_time=wt)
    assert np.allclose(tr.backward[clean], r["b1"], rtol=0.02)
    # no window before the switch-on is flagged
    assert not on.flagged[on.time < r["t_on"] - on.window_time / 2].any()


def test_backward_subsynchronous_is_not_an_onset():
    """The same whip whirling backward: the forward-whirl detector finds nothing; with the
    sign flipped (a forward whip) it does."""
    kw = dict(window_time=0.2, rel_threshold=0.3, min_windows=3)
    rb = _runup(forward_sub=False)
    assert not sp.detect_subsynchronous_onset(rb["t"], rb["omega"], rb["x"], rb["y"], **kw).detected
    rf = _runup(forward_sub=True)
    assert sp.detect_subsynchronous_onset(rf["t"], rf["omega"], rf["x"], rf["y"], **kw).detected


def test_synchronous_resonance_of_jeffcott_curve():
    """Unbalance response a(r) = e r^2 / sqrt((1-r^2)^2 + (2 zeta r)^2) swept through
    resonance: the 1X peak lies at r = 1/sqrt(1 - 2 zeta^2) (within 0.5 %, i.e. well inside
    the window's speed increment of 1.7 %), the phase lag there is 90 deg (within 3 deg)."""
    fs, duration, fn, zeta, e = 5000.0, 20.0, 100.0, 0.05, 1e-5
    t = np.arange(int(fs * duration)) / fs
    omega = TWO_PI * fn * (0.3 + 1.7 * t / duration)
    r = omega / (TWO_PI * fn)
    amp = e * r ** 2 / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)
    lag = np.arctan2(2 * zeta * r, 1 - r ** 2)
    phi = sp.rotor_angle(t, omega)
    z = amp * np.exp(1j * (phi - lag))
    on = sp.detect_subsynchronous_onset(t, omega, z.real, z.imag, window_time=0.2,
                                        rel_threshold=0.3)
    r_peak = 1 / math.sqrt(1 - 2 * zeta ** 2)
    assert on.resonance_omega / (TWO_PI * fn) == pytest.approx(r_peak, rel=0.005)
    assert on.resonance_amplitude == pytest.approx(e / (2 * zeta * math.sqrt(1 - zeta ** 2)),
                                                   rel=0.02)
    assert not on.detected
    tr = sp.order_track(t, omega, z, window_time=0.2)
    j = int(np.argmin(abs(tr.omega - TWO_PI * fn)))
    assert math.degrees(tr.phase[j]) == pytest.approx(-90.0, abs=3.0)
    # a real signal: same peak from the real-signal order tracking
    trx = sp.order_track(t, omega, z.real, window_time=0.2)
    om_pk, _ = sp.synchronous_resonance(trx.omega, trx.amplitude)
    assert om_pk / (TWO_PI * fn) == pytest.approx(r_peak, rel=0.005)


def test_resonance_is_not_read_off_a_half_frequency_whirl():
    """Jeffcott 1X curve with its resonance at r = 1.0 of fn; from r = 1.4 on, an oil whirl
    at half the rotor frequency whose orbit is not a circle: its second harmonic, on 1X,
    grows to 20 times the resonance peak. The order track reads that harmonic as 1X; the
    resonance must still be the Jeffcott peak, and with the whirl starting before the
    resonance (r = 0.8), there is none to report (NaN), not the harmonic's maximum."""
    fs, duration, fn, zeta, e = 5000.0, 20.0, 100.0, 0.05, 1e-5
    t = np.arange(int(fs * duration)) / fs
    omega = TWO_PI * fn * (0.3 + 1.7 * t / duration)
    r = omega / (TWO_PI * fn)
    amp = e * r ** 2 / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)
    phi = sp.rotor_angle(t, omega)
    z1 = amp * np.exp(1j * (phi - np.arctan2(2 * zeta * r, 1 - r ** 2)))
    peak = e / (2 * zeta)
    r_peak = 1 / math.sqrt(1 - 2 * zeta ** 2)

    def with_whirl(r_on):
        on = r >= r_on
        grow = np.clip((r - r_on) / 0.2, 0.0, 1.0)          # to full size in 0.2 fn
        whirl = 40 * peak * grow * np.exp(0.5j * phi)        # the whirl at 0.5X
        harmonic = 20 * peak * grow * np.exp(1j * phi + 0.4j)  # its 2nd harmonic, on 1X
        return z1 + on * (whirl + harmonic)
    kw = dict(window_time=0.2, rel_threshold=0.3, min_windows=3)
    z = with_whirl(1.4)
    o = sp.detect_subsynchronous_onset(t, omega, z.real, z.imag, **kw)
    assert o.detected and o.onset_omega / (TWO_PI * fn) == pytest.approx(1.4, abs=0.05)
    assert np.max(o.sync_amplitude) > 10 * peak            # the track does see the harmonic
    assert o.resonance_omega / (TWO_PI * fn) == pytest.approx(r_peak, rel=0.005)
    z = with_whirl(0.8)
    o = sp.detect_subsynchronous_onset(t, omega, z.real, z.imag, **kw)
    assert o.detected and math.isnan(o.resonance_omega)


def test_envelopes_half_range():
    """Half the difference of the envelopes of offset + A(t) cos is A(t) (within 2 %), the
    centre is the offset."""
    fs = 5000.0
    t = np.arange(int(fs * 4)) / fs
    a = 1e-6 * (1 + t)
    x = 3e-6 + a * np.cos(TWO_PI * 50 * t)
    env = sp.envelopes(t, x, 0.05)
    inner = slice(500, -500)
    assert np.allclose(env.half_range[inner], a[inner], rtol=0.02)
    assert np.allclose(env.centre[inner], 3e-6, atol=0.02 * a.max())


def test_spectra_reject_nonuniform_sampling():
    t = np.cumsum(np.r_[0.0, np.full(99, 1e-3)])
    t[50:] += 3e-4
    with pytest.raises(ValueError, match="resample_uniform"):
        sp.spectrogram(t, np.sin(t))
    tu, xu = sp.resample_uniform(t, np.sin(t))
    assert sp.sample_rate(tu) == pytest.approx(1 / np.mean(np.diff(t)), rel=1e-9)


# =========================================================================== plots
def _write_synthetic_run(path):
    """A result file as the run-up driver writes it: a station and a floating-ring bearing
    'cs' with an inner and an outer film, and a plain bearing 'ts'."""
    r = _runup(fs=4000.0, duration=5.0, f_max=250.0, f_whip=40.0)
    t, om = r["t"], r["omega"]
    cols = ["t", "omega", "disc.ux", "disc.uy"]
    films = {"cs.inner": 20e-6, "cs.outer": 50e-6, "ts": 25e-6}
    for f in films:
        cols += [f"{f}.ex", f"{f}.ey", f"{f}.eps", f"{f}.Fx"]
    blocks = [t, om, r["x"], r["y"]]
    for k, (f, c) in enumerate(films.items()):
        ex = 0.3 * c * r["x"] / r["a1"] * 0.5
        ey = -(0.5 + 0.15 * k) * c + 0.2 * c * r["y"] / r["a1"]
        blocks += [ex, ey, np.hypot(ex, ey) / c, 10 * ex / c]
    meta = {"model": "synthetic", "bearing_model": "V4", "stations": ["disc"],
            "films": {f: {"clearance": c, "bearing": f.split(".")[0]} for f, c in films.items()},
            "omega_max": float(r["omega_max"]), "sample_rate": 4000.0}
    with ResultWriter(path, cols, metadata=meta, chunk_rows=2048) as w:
        data = np.column_stack(blocks)
        for i in range(0, len(data), 1500):       # in pieces, as a run writes
            w.append(data[i:i + 1500])
    return r


def test_plot_runup_writes_all_figures(tmp_path):
    """plot_runup reads only the result file and writes every figure and the summary."""
    from exudyn_hydro.post.plots import plot_runup

    r = _write_synthetic_run(tmp_path / "run")
    paths = plot_runup(tmp_path / "run", tmp_path / "fig", station="disc")
    expected = {"spectrogram", "full_spectrogram", "waterfall", "time_signal", "orbit_disc",
                "orbit_cs", "orbit_ts", "eccentricity", "summary"}
    assert expected <= set(paths)
    for name, p in paths.items():
        assert p.exists() and p.stat().st_size > 100, name
        if p.suffix == ".png":
            assert p.stat().st_size > 10_000, name
            assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    s = json.loads(paths["summary"].read_text())
    assert s["oil_whip_detected"]
    assert s["start_of_oil_whip"] == pytest.approx(r["onset_fraction"], abs=0.05)
    assert s["response_frequency"] == pytest.approx(40.0 / 250.0, abs=0.01)


def test_synchronous_resonance_outside_the_run_is_not_reported():
    """A 1X curve still rising at the end of the run has no resonance inside it."""
    om = np.linspace(100.0, 1000.0, 50)
    fn = 1500.0                                  # natural frequency above the range
    amp = (om / fn) ** 2 / np.abs(1.0 - (om / fn) ** 2)
    w, a = sp.synchronous_resonance(om, amp)
    assert math.isnan(w) and a == pytest.approx(amp[-1])
    w, _ = sp.synchronous_resonance(om[::-1], amp[::-1])   # falling from the start
    assert math.isnan(w)
