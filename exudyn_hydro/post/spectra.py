"""Run-up signal analysis: spectrogram over rotor speed, waterfall, order tracking, whirl onset.

All functions take plain arrays (time in s, rotor speed ``omega`` in rad/s, displacements in
any unit) sampled uniformly, as read from a result file (:mod:`.results`); nothing here
imports a solver or matplotlib.

Short-time spectra
------------------
A signal is cut into windows of ``nperseg`` samples (``window_time`` s) that overlap by
``overlap`` (hop ``H = round(nperseg (1 - overlap))``); each window is detrended (its mean,
or a straight line, removed: the shaft's static position is not a vibration), multiplied by
a Hann window ``w_n = sin^2(pi n / N)`` (periodic form) and transformed:

    X_k = sum_n w_n x_n exp(-2 pi i k n / N)

Amplitude-correct scaling: a real sinusoid ``A cos(2 pi f_k t + theta)`` on a bin gives
``A = 2 |X_k| / sum(w)``; a circular whirl ``A exp(+-2 pi i f_k t)`` of a complex signal
``z = x + i y`` gives ``A = |X_{+-k}| / sum(w)`` (full spectrum: positive frequencies are
forward whirl, in the direction of rotation x -> y, negative frequencies backward whirl).
Between bins the Hann response falls to ``sinc(d) / (1 - d^2)`` at an offset of ``d`` bins
(-15 % at d = 1/2); :func:`hann_peak` undoes this from the ratio of the two largest bins,
``d = (2 a - 1) / (a + 1)``, which is exact for one tone.

Each window is labelled with its centre time and its mean rotor speed; ``speed_ratio =
omega / omega_max`` and ``freq_ratio = f / f_max`` with ``f_max = omega_max / (2 pi)`` are the
axes of the paper's Figure 11 (1X is the line ``freq_ratio = speed_ratio``, 0.5X half of it)
and of its Table 3 ("ratio of the rotor response frequency and maximum rotational frequency").

Order tracking
--------------
The rotor angle ``phi(t) = phi0 + int omega dt`` (trapezoidal) is the phase reference;
the k-th order of a window is the Hann-weighted mean of the signal demodulated by it,

    c = sum_n w_n z_n exp(-i k phi_n) / sum_n w_n,

so the component ``F exp(i (k phi + theta))`` of ``z`` gives ``c = F exp(i theta)`` however fast
the speed changes within the window (no smearing of 1X in a fast run-up). A real signal
``A cos(k phi + theta)`` gives ``c = A/2 exp(i theta)``. ``theta`` is the phase of the response
relative to the rotor angle (the unbalance direction when ``phi0`` is its angle at t = 0).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

#: Relative spread of the time steps accepted as uniform sampling: a jitter of 0.1 % of a
#: step moves a spectral line by 0.1 % of its frequency at most, far below a bin.
UNIFORM_RTOL = 1e-3
#: Sub-synchronous search starts this many bins above 0 Hz: the detrended window still leaks
#: a slow drift (moving static position) into bins 0 and 1.
MIN_SUB_BIN = 2


# --------------------------------------------------------------------------- helpers
def sample_rate(t) -> float:
    """Sampling rate (Hz) of a uniformly sampled time vector; ValueError if not uniform."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("t must be a 1-D array of at least two times")
    dt = np.diff(t)
    h = (t[-1] - t[0]) / (t.size - 1)
    if not h > 0 or np.max(np.abs(dt - h)) > UNIFORM_RTOL * h:
        raise ValueError("spectra need uniformly sampled, increasing times (spread of the "
                         f"steps {np.ptp(dt):.3g} s at a mean step {h:.3g} s); resample with "
                         "resample_uniform(t, ...)")
    return 1.0 / h


def resample_uniform(t, *signals, fs=None):
    """Linear interpolation of ``signals`` onto a uniform grid; returns ``(t_uniform, *signals)``.

    ``fs`` defaults to the mean sampling rate of ``t``. Complex signals are allowed.
    """
    t = np.asarray(t, dtype=float)
    if fs is None:
        fs = (t.size - 1) / (t[-1] - t[0])
    n = int(math.floor((t[-1] - t[0]) * fs + 1e-9)) + 1
    tu = t[0] + np.arange(n) / fs
    out = [tu]
    for s in signals:
        s = np.asarray(s)
        if np.iscomplexobj(s):
            out.append(np.interp(tu, t, s.real) + 1j * np.interp(tu, t, s.imag))
        else:
            out.append(np.interp(tu, t, s.astype(float)))
    return tuple(out)


def rotor_angle(t, omega, phi0=0.0):
    """Rotor angle (rad) by trapezoidal integration of ``omega`` (rad/s) from ``phi0``."""
    t = np.asarray(t, dtype=float)
    omega = np.asarray(omega, dtype=float)
    phi = np.empty_like(t)
    phi[0] = phi0
    np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t), out=phi[1:])
    phi[1:] += phi0
    return phi


def _window_length(fs, n, nperseg, window_time):
    if nperseg is not None and window_time is not None:
        raise ValueError("give nperseg or window_time, not both")
    if window_time is not None:
        nperseg = int(round(window_time * fs))
    if nperseg is None:
        nperseg = max(64, n // 32)
    nperseg = int(nperseg)
    if nperseg < 8:
        raise ValueError(f"window of {nperseg} samples is too short (>= 8)")
    if nperseg > n:
        raise ValueError(f"window of {nperseg} samples is longer than the signal ({n})")
    return nperseg


def _hop(nperseg, overlap):
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"overlap must be in [0, 1), got {overlap!r}")
    return max(1, int(round(nperseg * (1.0 - overlap))))


def _hann(n):
    """Periodic Hann window (exact bin orthogonality of the DFT)."""
    return np.sin(np.pi * np.arange(n) / n) ** 2


def _detrend(seg, how):
    """Remove the mean (``"constant"``) or a least-squares line (``"linear"``) per row."""
    if how is None or how == "none":
        return seg
    if how == "constant":
        return seg - seg.mean(axis=-1, keepdims=True)
    if how == "linear":
        n = seg.shape[-1]
        u = np.arange(n) - 0.5 * (n - 1)
        slope = (seg @ u) / (u @ u)
        return seg - seg.mean(axis=-1, keepdims=True) - slope[..., None] * u
    raise ValueError(f"detrend must be 'constant', 'linear' or None, got {how!r}")


def _segments(x, nperseg, hop):
    """Windows as rows, shape (n_windows, nperseg), a view where possible."""
    view = np.lib.stride_tricks.sliding_window_view(x, nperseg)
    return view[::hop]


def hann_peak(amplitude, k):
    """Interpolated offset (bins) and amplitude of a Hann-windowed tone whose peak bin is ``k``.

    ``amplitude`` is an amplitude-correct spectrum (one window, ``nfft == nperseg``); returns
    ``(k + d, A)`` with ``d in [-0.5, 0.5]``. If ``k`` is not a local maximum or lies at an end
    of the array, returns ``(k, amplitude[k])`` unchanged.
    """
    a = np.asarray(amplitude)
    m = a[k]
    if k <= 0 or k >= a.size - 1 or m <= 0 or a[k - 1] > m or a[k + 1] > m:
        return float(k), float(m)
    if a[k + 1] >= a[k - 1]:
        r, s = a[k + 1] / m, 1.0
    else:
        r, s = a[k - 1] / m, -1.0
    d = (2.0 * r - 1.0) / (r + 1.0)
    d = min(max(d, 0.0), 0.5)
    gain = np.sinc(d) / (1.0 - d * d)
    return k + s * d, float(m / gain)


# --------------------------------------------------------------------------- spectrogram
@dataclass(frozen=True)
class Spectrogram:
    """Short-time amplitude spectra of a run-up.

    ``amplitude[i, j]`` is the amplitude (signal units) at ``freq[i]`` (Hz) in window ``j``,
    centred at ``time[j]`` (s) with mean rotor speed ``omega[j]`` (rad/s; NaN without a speed).
    For a complex input (``two_sided``), ``freq`` runs from -fs/2 to +fs/2: positive is forward,
    negative backward whirl.
    """

    freq: np.ndarray
    time: np.ndarray
    amplitude: np.ndarray
    omega: np.ndarray
    omega_max: float
    two_sided: bool
    nperseg: int
    hop: int
    fs: float

    @property
    def df(self) -> float:
        """Bin spacing (Hz)."""
        return self.fs / self.nperseg

    @property
    def window_time(self) -> float:
        return self.nperseg / self.fs

    @property
    def f_rot(self) -> np.ndarray:
        """Rotor frequency (Hz) of each window."""
        return self.omega / (2 * np.pi)

    @property
    def speed_ratio(self) -> np.ndarray:
        """omega / omega_max of each window."""
        return self.omega / self.omega_max

    @property
    def freq_ratio(self) -> np.ndarray:
        """freq / f_max with f_max = omega_max / 2 pi (the paper's Table 3 ratio)."""
        return self.freq / (self.omega_max / (2 * np.pi))


def _stft(x, fs, nperseg, hop, detrend):
    seg = _detrend(_segments(x, nperseg, hop), detrend)
    w = _hann(nperseg)
    sw = w.sum()
    if np.iscomplexobj(x):
        X = np.fft.fftshift(np.fft.fft(seg * w, axis=-1), axes=-1)
        freq = np.fft.fftshift(np.fft.fftfreq(nperseg, 1.0 / fs))
        amp = np.abs(X) / sw
    else:
        X = np.fft.rfft(seg * w, axis=-1)
        freq = np.fft.rfftfreq(nperseg, 1.0 / fs)
        amp = 2.0 * np.abs(X) / sw
        amp[:, 0] *= 0.5
        if nperseg % 2 == 0:
            amp[:, -1] *= 0.5
    return freq, amp.T


def _window_means(v, nperseg, hop):
    return _segments(np.asarray(v, dtype=float), nperseg, hop).mean(axis=-1)


def spectrogram(t, signal, omega=None, *, nperseg=None, window_time=None, overlap=0.75,
                detrend="constant", omega_max=None) -> Spectrogram:
    """Short-time FFT of ``signal`` (real, or complex ``x + i y`` for the full spectrum).

    Parameters
    ----------
    t : array (s), uniformly sampled.
    signal : array, real or complex, same length.
    omega : array (rad/s), optional: rotor speed, gives each window its mean speed.
    nperseg / window_time : window length in samples or seconds (default: 1/32 of the run).
    overlap : fraction of a window shared by consecutive windows (default 0.75).
    detrend : ``"constant"`` (default), ``"linear"`` or ``None``, per window.
    omega_max : reference speed of the ratios (default: max of ``omega``).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(signal)
    if x.shape != t.shape:
        raise ValueError(f"signal shape {x.shape} differs from t shape {t.shape}")
    fs = sample_rate(t)
    nperseg = _window_length(fs, t.size, nperseg, window_time)
    hop = _hop(nperseg, overlap)
    freq, amp = _stft(x if np.iscomplexobj(x) else x.astype(float), fs, nperseg, hop, detrend)
    tc = _window_means(t, nperseg, hop)
    if omega is None:
        om = np.full(tc.shape, np.nan)
        om_max = np.nan if omega_max is None else float(omega_max)
    else:
        om = _window_means(omega, nperseg, hop)
        om_max = float(np.nanmax(np.abs(omega))) if omega_max is None else float(omega_max)
    return Spectrogram(freq=freq, time=tc, amplitude=amp, omega=om, omega_max=om_max,
                       two_sided=bool(np.iscomplexobj(x)), nperseg=nperseg, hop=hop, fs=fs)


def full_spectrum(x, y, fs, *, detrend="constant"):
    """Amplitude-correct full spectrum of one Hann window of ``z = x + i y``.

    Returns ``(freq, amplitude)``; ``freq`` ascending from -fs/2, positive = forward whirl
    (x -> y, the direction of rotation), negative = backward whirl; ``amplitude`` is the
    radius of each circular component.
    """
    z = np.asarray(x, dtype=float) + 1j * np.asarray(y, dtype=float)
    freq, amp = _stft(z, float(fs), z.size, z.size, detrend)
    return freq, amp[:, 0]


# --------------------------------------------------------------------------- waterfall
@dataclass(frozen=True)
class Waterfall:
    """Spectra at speed steps: ``amplitude[j, i]`` at ``freq[i]`` (Hz) for the window centred
    at ``time[j]`` whose mean speed is ``omega[j]`` (rad/s)."""

    freq: np.ndarray
    omega: np.ndarray
    time: np.ndarray
    amplitude: np.ndarray
    omega_max: float
    two_sided: bool

    @property
    def speed_ratio(self):
        return self.omega / self.omega_max

    @property
    def freq_ratio(self):
        return self.freq / (self.omega_max / (2 * np.pi))


def waterfall(t, omega, signal, speeds=None, *, n_steps=20, nperseg=None, window_time=None,
              detrend="constant", omega_max=None) -> Waterfall:
    """Spectra of windows centred where the rotor passes ``speeds`` (rad/s).

    ``speeds`` defaults to ``n_steps`` speeds evenly spaced over the range that a whole window
    can be centred on. ``omega`` must increase (a run-up); the window centred at the first
    time the speed is reached is used.
    """
    t = np.asarray(t, dtype=float)
    omega = np.asarray(omega, dtype=float)
    x = np.asarray(signal)
    fs = sample_rate(t)
    nperseg = _window_length(fs, t.size, nperseg, window_time)
    half = nperseg // 2
    om_run = np.maximum.accumulate(omega)           # monotone for the inverse look-up
    lo, hi = om_run[half], om_run[t.size - nperseg + half]
    if speeds is None:
        speeds = np.linspace(lo, hi, int(n_steps))
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    centres = np.searchsorted(om_run, speeds, side="left")
    starts = np.clip(centres - half, 0, t.size - nperseg)
    seg = np.stack([x[s:s + nperseg] for s in starts])
    rows = []
    for s in seg:
        freq, a = _stft(s, fs, nperseg, nperseg, detrend)
        rows.append(a[:, 0])
    om_w = np.array([omega[s:s + nperseg].mean() for s in starts])
    t_w = np.array([t[s:s + nperseg].mean() for s in starts])
    om_max = float(np.max(np.abs(omega))) if omega_max is None else float(omega_max)
    return Waterfall(freq=freq, omega=om_w, time=t_w, amplitude=np.array(rows), omega_max=om_max,
                     two_sided=bool(np.iscomplexobj(x)))


# --------------------------------------------------------------------------- order tracking
@dataclass(frozen=True)
class OrderTrack:
    """Amplitude and phase of one order (k-times rotor speed) per window.

    Real input: ``amplitude`` and ``phase`` of ``A cos(k phi + theta)``. Complex input
    ``x + i y``: ``amplitude``/``phase`` are the forward circle ``F exp(i(k phi + theta))``,
    ``backward``/``backward_phase`` the backward one ``B exp(i(-k phi + theta_b))``, and
    ``major = F + B`` the semi-major axis of the elliptical orbit.
    """

    time: np.ndarray
    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    order: float
    backward: np.ndarray | None = None
    backward_phase: np.ndarray | None = None

    @property
    def major(self):
        return self.amplitude if self.backward is None else self.amplitude + self.backward


def order_track(t, omega, signal, order=1.0, *, nperseg=None, window_time=None, overlap=0.75,
                detrend="constant", phi0=0.0) -> OrderTrack:
    """Track order ``order`` of ``signal`` through a run-up (see the module docstring).

    ``phi0`` is the rotor angle at ``t[0]`` (rad), e.g. the unbalance's angular position, so
    that ``phase`` is the response's phase relative to the unbalance.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(signal)
    fs = sample_rate(t)
    nperseg = _window_length(fs, t.size, nperseg, window_time)
    hop = _hop(nperseg, overlap)
    phi = order * rotor_angle(t, omega, phi0)
    w = _hann(nperseg)
    sw = w.sum()
    seg = _detrend(_segments(x, nperseg, hop), detrend)
    ref = _segments(np.exp(-1j * phi), nperseg, hop)
    cf = ((seg * ref) @ w) / sw
    tc = _window_means(t, nperseg, hop)
    om = _window_means(omega, nperseg, hop)
    if np.iscomplexobj(x):
        cb = ((seg * np.conj(ref)) @ w) / sw
        return OrderTrack(time=tc, omega=om, amplitude=np.abs(cf), phase=np.angle(cf),
                          order=float(order), backward=np.abs(cb), backward_phase=np.angle(cb))
    return OrderTrack(time=tc, omega=om, amplitude=2.0 * np.abs(cf), phase=np.angle(cf),
                      order=float(order))


def synchronous_resonance(omega, amplitude):
    """Speed (rad/s) and amplitude of the peak of a resonance curve, refined by a parabola
    through the largest sample and its two neighbours (in omega).

    (NaN, amplitude) when the largest sample is the first or the last one: the curve still
    rises at the end of the run (or falls from its start), so the resonance lies outside
    the range and its speed is unknown.
    """
    om = np.asarray(omega, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    ok = np.isfinite(om) & np.isfinite(a)
    om, a = om[ok], a[ok]
    if om.size == 0:
        return math.nan, math.nan
    k = int(np.argmax(a))
    if k == 0 or k == a.size - 1:
        return math.nan, float(a[k])
    if 0 < k < a.size - 1:
        x0, x1, x2 = om[k - 1:k + 2]
        y0, y1, y2 = a[k - 1:k + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        if den != 0:
            c2 = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
            c1 = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
            c0 = y0 - c2 * x0 * x0 - c1 * x0
            if c2 < 0:
                xp = -c1 / (2 * c2)
                if min(x0, x2) <= xp <= max(x0, x2):
                    return float(xp), float(c0 + c1 * xp + c2 * xp * xp)
    return float(om[k]), float(a[k])


# --------------------------------------------------------------------------- whirl onset
@dataclass(frozen=True)
class SubsynchronousOnset:
    """Result of :func:`detect_subsynchronous_onset`; NaN entries when no onset was found.

    Scalars: ``onset_omega`` (rad/s, mean speed of the first window of the first persistent run
    of flagged windows), ``onset_time`` (s, its centre), ``onset_fraction`` (onset_omega /
    omega_max, the paper's "start of oil-whip"), ``response_frequency`` (Hz, median over that
    run of the forward sub-synchronous peak), ``response_ratio`` (response_frequency / f_max,
    the paper's Table 3 "response frequency"), ``response_order`` (response_frequency /
    rotor frequency at onset), ``resonance_omega`` / ``resonance_fraction`` /
    ``resonance_amplitude`` (peak of the forward 1X amplitude before the onset, over the
    whole run if there is none; NaN if it lies at an end of that range).
    Per window: ``time``, ``omega``, ``sync_amplitude`` (forward 1X), ``sub_amplitude``,
    ``sub_frequency`` (Hz) and ``flagged``.
    """

    detected: bool
    onset_omega: float
    onset_time: float
    onset_fraction: float
    response_frequency: float
    response_ratio: float
    response_order: float
    resonance_omega: float
    resonance_fraction: float
    resonance_amplitude: float
    omega_max: float
    time: np.ndarray
    omega: np.ndarray
    sync_amplitude: np.ndarray
    sub_amplitude: np.ndarray
    sub_frequency: np.ndarray
    flagged: np.ndarray
    window_time: float
    hop_time: float


def detect_subsynchronous_onset(t, omega, x, y, *, band=(0.1, 0.7), rel_threshold=0.3,
                                abs_threshold=None, min_windows=3, nperseg=None,
                                window_time=None, overlap=0.75, detrend="constant",
                                omega_max=None) -> SubsynchronousOnset:
    """First speed at which a forward sub-synchronous whirl appears and persists.

    In each window the full spectrum of ``z = x + i y`` (x, y: lateral displacements, x -> y
    the direction of rotation) is searched for its largest forward peak with
    ``band[0] <= f / f_rot <= band[1]`` (f_rot: the window's rotor frequency), amplitude and
    frequency refined by :func:`hann_peak`. A window is *flagged* when that amplitude is
    ``>= rel_threshold`` times the forward 1X amplitude (order tracking, same window) and
    ``>= abs_threshold`` (each test applies only if its threshold is not None; at least one
    must be given). The onset is the first window of the first run of ``min_windows``
    consecutive flagged windows. Backward whirl (negative frequencies) never triggers.

    ``omega_max`` (rad/s) is the reference of the fractions (default: max of ``omega``, the
    end speed of a run-up). The onset speed is resolved to about one hop of the windows
    (``hop_time`` times the acceleration); choose ``window_time`` long enough for several
    periods of the lowest frequency of the band and for a bin ``1/window_time`` well below the
    expected whirl frequency.
    """
    if rel_threshold is None and abs_threshold is None:
        raise ValueError("give rel_threshold, abs_threshold or both")
    lo, hi = (float(b) for b in band)
    if not 0.0 <= lo < hi:
        raise ValueError(f"band must satisfy 0 <= lo < hi, got {band!r}")
    if int(min_windows) < 1:
        raise ValueError(f"min_windows must be >= 1, got {min_windows!r}")
    t = np.asarray(t, dtype=float)
    omega = np.asarray(omega, dtype=float)
    z = np.asarray(x, dtype=float) + 1j * np.asarray(y, dtype=float)
    spec = spectrogram(t, z, omega, nperseg=nperseg, window_time=window_time, overlap=overlap,
                       detrend=detrend, omega_max=omega_max)
    track = order_track(t, omega, z, 1.0, nperseg=spec.nperseg, overlap=overlap, detrend=detrend)
    om_max = spec.omega_max
    freq, amp = spec.freq, spec.amplitude
    df = spec.df
    n_w = spec.time.size
    sub_a = np.zeros(n_w)
    sub_f = np.full(n_w, np.nan)
    f_rot = np.abs(spec.f_rot)
    for j in range(n_w):
        m = (freq >= lo * f_rot[j]) & (freq <= hi * f_rot[j]) & (freq >= MIN_SUB_BIN * df)
        idx = np.nonzero(m)[0]
        if idx.size == 0:
            continue
        k = idx[np.argmax(amp[idx, j])]
        kk, a = hann_peak(amp[:, j], k)
        sub_a[j] = a
        sub_f[j] = freq[0] + kk * df
    flag = np.ones(n_w, dtype=bool)
    if rel_threshold is not None:
        flag &= sub_a >= rel_threshold * track.amplitude
    if abs_threshold is not None:
        flag &= sub_a >= abs_threshold
    flag &= np.isfinite(sub_f)

    onset = None
    run = 0
    for j in range(n_w):
        run = run + 1 if flag[j] else 0
        if run == int(min_windows):
            onset = j - run + 1
            break
    # the resonance only from the windows before the onset: in a whirl at half the rotor
    # frequency the whirl orbit's second harmonic falls on 1X and the order track reads
    # it as synchronous response (the fine-grid turbocharger run-ups: "resonances" at
    # 0.40 and 0.96 of the end speed where the whirl amplitude, 30x the 1X, peaks)
    n_clean = n_w if onset is None else onset
    res_om, res_a = synchronous_resonance(track.omega[:n_clean], track.amplitude[:n_clean])
    nan = math.nan
    if onset is None:
        vals = dict(detected=False, onset_omega=nan, onset_time=nan, onset_fraction=nan,
                    response_frequency=nan, response_ratio=nan, response_order=nan)
    else:
        j0, j1 = onset, onset + int(min_windows)
        f_resp = float(np.median(sub_f[j0:j1]))
        om_on = float(spec.omega[j0])
        vals = dict(detected=True, onset_omega=om_on, onset_time=float(spec.time[j0]),
                    onset_fraction=om_on / om_max, response_frequency=f_resp,
                    response_ratio=f_resp / (om_max / (2 * np.pi)),
                    response_order=f_resp / (om_on / (2 * np.pi)))
    return SubsynchronousOnset(**vals, resonance_omega=res_om,
                               resonance_fraction=res_om / om_max, resonance_amplitude=res_a,
                               omega_max=om_max, time=spec.time, omega=spec.omega,
                               sync_amplitude=track.amplitude, sub_amplitude=sub_a,
                               sub_frequency=sub_f, flagged=flag,
                               window_time=spec.window_time, hop_time=spec.hop / spec.fs)


# --------------------------------------------------------------------------- envelopes
@dataclass(frozen=True)
class Envelopes:
    """Running upper and lower envelopes of a signal and ``half_range = (upper - lower) / 2``,
    the oscillation amplitude about the stationary position (the paper's Figure 12)."""

    upper: np.ndarray
    lower: np.ndarray
    half_range: np.ndarray
    centre: np.ndarray


def envelopes(t, x, window_time) -> Envelopes:
    """Running max and min of ``x`` over a centred window of ``window_time`` s.

    The window must span at least one period of the slowest oscillation of interest (for a
    sub-synchronous whirl at 0.15 of the maximum rotor frequency, a few of its periods);
    a shorter one follows the slow component instead of enveloping it.
    """
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    fs = (t.size - 1) / (t[-1] - t[0])
    size = max(1, int(round(window_time * fs)))
    if size > t.size:
        warnings.warn("envelope window longer than the signal; using the whole signal",
                      stacklevel=2)
        size = t.size
    up = maximum_filter1d(x, size, mode="nearest")
    lo = minimum_filter1d(x, size, mode="nearest")
    return Envelopes(upper=up, lower=lo, half_range=0.5 * (up - lo), centre=0.5 * (up + lo))
