"""The lobed (multi-lobe, preloaded) bore of journal_gap.py: the assembled gap against the
profile written out here, and the profile that the film keeps between solves
(journal_gap.bore_profile) renewed when the bore turns.

Lobe k spans [theta_s + k s, theta_s + (k + 1) s), s = 2 pi / n_lobes, its centre offset by
e_p = m c_l towards theta_s + (k + alpha) s, so that c(theta) = c_l - e_p cos(theta -
theta_pk); the profile turns with the bore angle phi_b (gap at theta uses theta - phi_b).
"""
import math

import numpy as np
import pytest

import exudyn_hydro as eh

GEO = dict(radius=5e-3, length=6e-3, clearance=15e-6, n_lobes=3, preload=0.3,
           lobe_offset=0.5, lobe_start=0.2)


def _profile(theta, c, m, n, alpha, th_s):
    """c(theta) (m) of the lobed bore, written out independently of the package."""
    c_l = c / (1.0 - m)
    s = 2 * math.pi / n
    k = np.floor(((theta - th_s) % (2 * math.pi)) / s)
    return c_l - m * c_l * np.cos(theta - (th_s + (k + alpha) * s))


def _film():
    return eh.JournalFilm(eh.JournalGeometry(**GEO), eh.DEFAULT_OIL, n_circ=48, n_axial=8,
                          cavitation="half-sommerfeld")


@pytest.mark.parametrize("phi_b", [0.0, 0.7])
def test_gap_is_the_lobed_profile(phi_b):
    """At the cell centres h = c(theta - phi_b) - ex cos(theta) - ey sin(theta) (aligned
    journal), to round-off."""
    f = _film()
    ex, ey = 2e-6, -3e-6
    r = f.solve(ex=ex, ey=ey, omega_journal=500.0, phi_bore=phi_b)
    th = f.theta[:, None]
    h = (_profile(th - phi_b, GEO["clearance"], GEO["preload"], GEO["n_lobes"],
                  GEO["lobe_offset"], GEO["lobe_start"])
         - ex * np.cos(th) - ey * np.sin(th)) * np.ones((1, f.n_axial))
    assert np.abs(r.gap - h).max() < 1e-12 * GEO["clearance"]


def test_kept_profile_follows_the_turning_bore():
    """A film solved at bore angle 0 and then 0.7 rad gives, at 0.7, the gap and loads of
    a film solved there first: the kept profile is renewed when the bore turns (and at
    0.7 the gap differs from the one at 0, so a stale profile would show)."""
    kw = dict(ex=2e-6, ey=-3e-6, omega_journal=500.0)
    a = _film()
    g0 = a.solve(phi_bore=0.0, **kw).gap
    ra = a.solve(phi_bore=0.7, **kw)
    rb = _film().solve(phi_bore=0.7, **kw)
    assert np.abs(g0 - rb.gap).max() > 1e-7
    assert np.array_equal(ra.gap, rb.gap)
    assert ra.force == pytest.approx(rb.force, rel=1e-9)
