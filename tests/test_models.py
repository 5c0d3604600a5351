"""Example models complete a run: the Laval rotor on full-floating rings and the turbocharger.

Short runs (a few ms of simulated time, coarse grids) check that the static equilibrium is
a real one (residual), that the run completes with finite results and that every bushing
stays within its clearance (plus the contact penalty's penetration). The whole coarse
run-ups (minutes each) are marked ``slow`` and run only with ``EXUDYN_HYDRO_SLOW=1``
(the default ``pytest`` run does not deselect the marker).
"""
import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from models import laval_floating_ring as laval  # noqa: E402
from models import turbocharger as tc  # noqa: E402
from exudyn_hydro.post.results import read_results  # noqa: E402

#: allowed bushing eccentricity (of the outer clearance): the C1 contact penalty lets a
#: bushing pressed by ~150 N sink ~3 um (5 %) into a 60 um clearance.
ECC_LIMIT = 1.1

slow = pytest.mark.skipif(not os.environ.get("EXUDYN_HYDRO_SLOW"),
                          reason="long run-up: set EXUDYN_HYDRO_SLOW=1")


def _check_finite_and_clearances(res, bearings):
    assert res.complete
    assert np.all(np.isfinite(res.data))
    for b in bearings:
        assert np.max(res[f"{b}.outer.eps"]) < ECC_LIMIT, b
        assert np.max(res[f"{b}.inner.eps"]) < ECC_LIMIT, b


def _check_static(static, f_ref_rtol=1e-5):
    assert static["residual_force"] <= f_ref_rtol * static["residual_force_ref"]


def test_laval_full_floating_rings_short_run(tmp_path):
    r = laval.compute(result_path=tmp_path / "laval", end_time=0.004)
    res = read_results(r["result_path"])
    assert res.complete
    _check_finite_and_clearances(res, ("b1", "b2"))
    _check_static(r["static"])
    # the static solve finds the rings' steady spin (torque balance of the two films):
    # below the concentric (Petroff) ratio, since the loaded inner film is eccentric
    assert r["static"]["residual_torque"] < 1e-9
    conc = laval.concentric_speed_ratio()
    for b in ("b1", "b2"):
        ratio = r["ring_speed_ratio_start"][b]
        assert 0.2 * conc < ratio < 1.2 * conc
        assert 0.0 < r["ring_speed_ratio_end"][b] < 1.0


def test_turbocharger_V4_short_run(tmp_path):
    r = tc.compute("V4", result_path=str(tmp_path / "tcV4"), end_time=0.003, progress=False)
    res = read_results(r["result_path"])
    assert res.complete
    _check_finite_and_clearances(res, ("cs", "ts"))
    _check_static(r["static"])
    # the thrust runner stays in its axial play and tilts far less than it allows
    assert np.max(np.abs(res["thr.uz"])) < 15e-6
    play = 15e-6 / 36e-3
    assert np.max(np.abs(res["thr.tilt_x"])) < play
    assert np.max(np.abs(res["thr.tilt_y"])) < play


@pytest.mark.slow
@slow
@pytest.mark.parametrize("level", ["V1", "V2", "V3", "V4"])
def test_turbocharger_coarse_runup(tmp_path, level):
    r = tc.compute(level, result_path=str(tmp_path / f"tc{level}"), progress=False)
    res = read_results(r["result_path"])
    assert res.complete
    _check_finite_and_clearances(res, ("cs", "ts"))


@pytest.mark.slow
@slow
def test_laval_full_runup(tmp_path):
    r = laval.compute(result_path=tmp_path / "laval_full")
    res = read_results(r["result_path"])
    assert res.complete
    _check_finite_and_clearances(res, ("b1", "b2"))


def test_turbocharger_linear_threshold_script():
    """scripts/stability_turbocharger.py on the coarse V1 model: the whirl eigenvalue
    crosses zero inside the bracket of a two-speed scan, the bisection lands between the
    two speeds, and the whirl runs at about half the rotor frequency there (the classical
    oil whirl of plain half-Sommerfeld films, 0.45-0.55)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
    import stability_turbocharger as st
    rows, f, ratio = st.threshold("V1", [0.15, 0.2], True, 0.01)
    assert rows[0][1].real < 0.0 < rows[1][1].real
    assert 0.15 < f < 0.2
    assert 0.45 < ratio < 0.55
    # at the threshold the real part is small against the whirl frequency
    lam = st.whirl_eigenvalue("V1", f)
    assert abs(lam.real) < 0.05 * abs(lam.imag)
