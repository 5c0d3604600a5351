"""Thrust film: the paper's Hao case (section 2.6.2), closed-form limits, tilt, conservation.

Expected values come from the paper (Lubricants 2021, 9, 44, section 2.6.2), from the
independent reproduction in shared/PHYSICS_NOTES.md, or from closed forms derived in the test
docstrings -- never from this code's output.
"""
import math

import numpy as np
import pytest

from exudyn_hydro import Lubricant, DEFAULT_OIL
from exudyn_hydro.films.thrust import (ThrustPadGeometry, ThrustFilm, DoubleActingThrustBearing)

deg = math.radians
HAO_OMEGA = 333.98 * 2 * math.pi / 60
HAO_H = 15.4e-6


def hao_film(r0=0.0, cavitation="two-phase", n_phi=120, n_r=9, **kw):
    """One periodic 15 deg segment of Hao's bearing: groove 8.4 deg (15.4 + 10.2 um), land 6.6 deg.

    n_r odd puts a row of cell centres on the centre radius r = 28 mm.
    """
    g = ThrustPadGeometry(24, 24e-3, 32e-3, deg(8.4), 10.2e-6, 0.0, 0.0, deg(6.6))
    lub = Lubricant.isoviscous(0.083, 812.0, alpha_b=0.08, r0=r0, p0=1e5, T0=295.65)
    return ThrustFilm(g, lub, clearance=HAO_H, n_phi=n_phi, n_r=n_r, cavitation=cavitation,
                      periodic_segment=True, p_ambient=1e5, **kw)


def centre_row(film, res):
    j = int(np.argmin(abs(film.r - 28e-3)))
    assert abs(film.r[j] - 28e-3) < 1e-9
    phi = np.degrees(film.phi - film.geometry.first_segment_angle)
    return phi, res.pressure[:, j] - film.p_ambient, res.fraction[:, j]


def crossings(phi, y):
    """First and last angle (deg) where y > 0, interpolated linearly between cell centres."""
    k = np.nonzero(y > 0)[0]
    a, b = k[0], k[-1]
    z0 = phi[a - 1] + (phi[a] - phi[a - 1]) * (-y[a - 1]) / (y[a] - y[a - 1])
    z1 = phi[b] + (phi[b + 1] - phi[b]) * (-y[b]) / (y[b + 1] - y[b])
    return z0, z1


# ---------------------------------------------------------------------------- Hao case
@pytest.mark.parametrize("r0, p_ref, f_ref, zone_ref", [
    # PHYSICS_NOTES: r0 = 0 -> 0.298 MPa, F_min 0.630, gauge > 0 on 6.2-14.1 deg (paper 0.30
    # MPa, 0.63, 6.2-13.9 deg); r0 = 0.025 -> 0.289 MPa, F_min 0.627, F = 1 on 6.5-13.8 deg
    # (paper 0.28 MPa, 0.62).
    (0.0, 0.298e6, 0.630, ("p", 6.2, 14.1)),
    (0.025, 0.289e6, 0.627, ("F", 6.5, 13.8)),
])
def test_hao_two_phase(r0, p_ref, f_ref, zone_ref):
    """Tolerances: p_max 3 % (the reproduction's own first-order discretisation error at its
    finest grid was 0.6 %, and 120 cells/segment here is within 1 % of 480, see the grid test);
    F_min 0.01 (paper quotes two digits); zone edges 0.35 deg (paper and reproduction differ by
    0.2 deg, the cell spacing is 0.125 deg)."""
    f = hao_film(r0)
    res = f.solve(z=HAO_H, omega_runner=HAO_OMEGA)
    phi, pg, F = centre_row(f, res)
    assert pg.max() == pytest.approx(p_ref, rel=0.03)
    assert F.min() == pytest.approx(f_ref, abs=0.01)
    kind, z0, z1 = zone_ref
    a, b = crossings(phi, pg) if kind == "p" else crossings(phi, F - (1.0 - 1e-12))
    assert a == pytest.approx(z0, abs=0.35)
    assert b == pytest.approx(z1, abs=0.35)
    # the pressure zone lies around the groove -> land step at 8.4 deg, cavitation in the groove
    assert phi[np.argmax(pg)] == pytest.approx(8.4, abs=0.2)
    assert F[phi < 4.0].max() < 0.7
    assert res.converged


def test_hao_half_sommerfeld_discriminates():
    """PHYSICS_NOTES: Half-Sommerfeld on the same case gives 0.445 MPa and about three times
    the two-phase load (3 % as above)."""
    fh = hao_film(cavitation="half-sommerfeld")
    rh = fh.solve(z=HAO_H, omega_runner=HAO_OMEGA)
    _, pg, _ = centre_row(fh, rh)
    assert pg.max() == pytest.approx(0.445e6, rel=0.03)
    ft = hao_film()
    rt = ft.solve(z=HAO_H, omega_runner=HAO_OMEGA)
    assert 2.3 < rh.force / rt.force < 3.3


def test_hao_grid_and_centrifugal():
    """The step is integrated exactly across the face interval, so p_max at r = 28 mm needs far
    fewer cells than first-order sampling of h (PHYSICS_NOTES: +9 % at 125 cells): 60
    cells/segment are within 1.5 % of 240. The centrifugal term changes p_max by ~3e-5 in this
    slow case (PHYSICS_NOTES: 0.003 %); assert < 1e-3."""
    p = {}
    for n in (60, 240):
        f = hao_film(n_phi=n)
        p[n] = centre_row(f, f.solve(z=HAO_H, omega_runner=HAO_OMEGA))[1].max()
    assert p[60] == pytest.approx(p[240], rel=0.015)
    f = hao_film(centrifugal=False)
    p_nc = centre_row(f, f.solve(z=HAO_H, omega_runner=HAO_OMEGA))[1].max()
    f = hao_film()
    p_c = centre_row(f, f.solve(z=HAO_H, omega_runner=HAO_OMEGA))[1].max()
    assert abs(p_c / p_nc - 1) < 1e-3


# ---------------------------------------------------------------------------- closed forms
ETA, RHO = 0.01, 850.0
R_IN, R_OUT, NSEG = 1.0, 1.01, 360
RC, WIDTH = 0.5 * (R_IN + R_OUT), R_OUT - R_IN
OMEGA = 10.0
U = OMEGA * RC
H0 = 20e-6


def _line_film(geo, n_phi, n_r=3):
    lub = Lubricant.isoviscous(ETA, RHO)
    return ThrustFilm(geo, lub, clearance=H0, n_phi=n_phi, n_r=n_r, cavitation="none",
                      periodic_segment=True, centrifugal=False)


def slider_case(n_phi, K=1.2):
    """Infinitely wide inclined slider as the large-radius, narrow-pad limit.

    Ring 1.00-1.01 m, 360 pads of 1 deg: pad length B = 0.9 deg * r = 15.8 mm, width 10 mm,
    both edges sealed so there is no side leakage; U = Omega r varies by +-0.5 % over the
    width, whose effect on the mean is (w/r)^2 ~ 1e-4. A deep fed groove (0.1 deg, 11 h0,
    ambient) separates the pads. With h = h0 (1 + K (1 - x/B)), q = U h*/2 and
    h* = 2 h0 (1 + K)/(2 + K), integrating h^3 p' = 6 eta U (h - h*) gives
        p(h) = 6 eta U B / (K h0) [(1/h - 1/h_in) - h*/2 (1/h^2 - 1/h_in^2)],  p_max = p(h*),
        W/L  = 6 eta U B^2 / (h0^2 K^2) [ln(1 + K) - 2K/(2 + K)].
    Returns (relative error of p_max on the centre row, relative error of load per width).
    """
    G, A = deg(0.1), deg(0.9)
    geo = ThrustPadGeometry(NSEG, R_IN, R_OUT, G, 10 * H0, A, K * H0, 0.0, feed_width=G,
                            edges=("sealed", "sealed"))
    f = _line_film(geo, n_phi)
    res = f.solve(z=H0, omega_runner=OMEGA)
    B = RC * A
    hs, hin = 2 * H0 * (1 + K) / (2 + K), H0 * (1 + K)
    pmax = 6 * ETA * U * B / (K * H0) * ((1 / hs - 1 / hin) - hs / 2 * (1 / hs ** 2 - 1 / hin ** 2))
    W = 6 * ETA * U * B ** 2 / (H0 ** 2 * K ** 2) * (math.log(1 + K) - 2 * K / (2 + K))
    pc = res.pressure[:, f.n_r // 2] - f.p_ambient
    return pc.max() / pmax - 1, res.force / (NSEG * WIDTH) / W - 1


def step_case(n_phi):
    """Rayleigh step: inlet region h1 = 2 h0 of length B1, land h2 = h0 of length B2, ambient
    at both ends (a fed region at the groove start). Constant flow through both regions gives
        p_s = 6 eta U (h1 - h2) / (h1^3 / B1 + h2^3 / B2),   W/L = p_s (B1 + B2) / 2.
    """
    G, L = deg(0.5), deg(0.5)
    fw = G / 10
    geo = ThrustPadGeometry(NSEG, R_IN, R_OUT, G, H0, 0.0, 0.0, L, feed_width=fw,
                            feed_offset=fw / 2, edges=("sealed", "sealed"))
    f = _line_film(geo, n_phi)
    res = f.solve(z=H0, omega_runner=OMEGA)
    h1, h2, B1, B2 = 2 * H0, H0, RC * (G - fw), RC * L
    ps = 6 * ETA * U * (h1 - h2) / (h1 ** 3 / B1 + h2 ** 3 / B2)
    pc = res.pressure[:, f.n_r // 2] - f.p_ambient
    return pc.max() / ps - 1, res.force / (NSEG * WIDTH) / (ps * (B1 + B2) / 2) - 1


def test_inclined_slider_limit():
    """2 % as the brief asks; measured errors are ~1e-3 (p_max) and ~1e-4 (load)."""
    ep, ew = slider_case(160)
    assert abs(ep) < 0.02
    assert abs(ew) < 0.02


def test_rayleigh_step_limit():
    """2 %; the peak sits on the step face and is sampled half a cell away (0.3 % at 160)."""
    ep, ew = step_case(160)
    assert abs(ep) < 0.02
    assert abs(ew) < 0.02


def test_full_film_convergence_order():
    """Load of the slider: in 1-D the face coefficients are exact, so the cell-centre pressures
    are exact and the load error is that of the midpoint rule: second order in dphi."""
    ns = np.array([20, 40, 80, 160])
    err = np.array([abs(slider_case(n)[1]) for n in ns])
    order = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert 1.8 < order < 2.2, (order, err)


# ---------------------------------------------------------------------------- tilt
TC_OMEGA = 150000 * 2 * math.pi / 60


def tc_geometry():
    """Turbocharger-size taper-land ring: 8 pads, r 6-12 mm, groove 9 deg fed over 4.5 deg x 6-8 mm."""
    return ThrustPadGeometry(8, 6e-3, 12e-3, deg(9), 100e-6, deg(27), 20e-6, deg(9),
                             feed_width=deg(4.5), feed_radii=(6e-3, 8e-3))


def tc_film(cavitation="two-phase", n_phi=24, n_r=8, **kw):
    kw.setdefault("clearance", 15e-6)
    return ThrustFilm(tc_geometry(), DEFAULT_OIL, n_phi=n_phi, n_r=n_r,
                      cavitation=cavitation, supply_pressure=3e5, temperature=380.0, **kw)


def _moments(f, **kin):
    return f.solve(z=15e-6, omega_runner=TC_OMEGA, **kin).moment


def test_tilt_linear_restoring_isotropic():
    """Small tilts (2e-5 rad opens the gap by 0.24 um of 15 um at r_out): the moment doubles
    with the tilt to 1 % and opposes it. An 8-fold symmetric ring has a stiffness matrix
    [[k, c], [-c, k]] exactly (any linear map commuting with a rotation by 2 pi / 8), up to the
    solver tolerance: assert k_xx = k_yy and k_yx = -k_xy to 1e-5 relative."""
    f = tc_film()
    f.solve(z=15e-6, omega_runner=TC_OMEGA)
    f.commit()
    th = 2e-5
    m1 = _moments(f, tilt_x=th)
    m2 = _moments(f, tilt_x=2 * th)
    assert m2[0] == pytest.approx(2 * m1[0], rel=0.01)
    mxm = _moments(f, tilt_x=-th)
    kxx = (m1[0] - mxm[0]) / (2 * th)
    kyx = (m1[1] - mxm[1]) / (2 * th)
    assert kxx < 0          # restoring: tilt about +x opens the gap at +y
    my1 = _moments(f, tilt_y=th)
    mym = _moments(f, tilt_y=-th)
    kyy = (my1[1] - mym[1]) / (2 * th)
    kxy = (my1[0] - mym[0]) / (2 * th)
    assert kyy == pytest.approx(kxx, rel=1e-5)
    assert kxy == pytest.approx(-kyx, rel=1e-5, abs=1e-5 * abs(kxx))
    # the rotating runner couples the axes (pads ahead of the gap opening lose load): the
    # cross term is real but smaller than the direct one
    assert abs(kyx) < 0.5 * abs(kxx)


def test_tilt_squeeze_has_no_cross_moment():
    """At rest the film operator is symmetric (Stokes reciprocity), so the damping matrix is
    symmetric; with the 8-fold isotropy [[d, c], [-c, d]] this forces c = 0: a tilt rate about x
    gives no moment about y (zero to the solver tolerance) and a restoring moment about x."""
    f = tc_film(cavitation="none")
    r = f.solve(z=15e-6, wx=1.0)
    assert r.moment[0] < 0
    assert abs(r.moment[1]) < 1e-7 * abs(r.moment[0])


# ---------------------------------------------------------------------------- conservation
def _throughput(r):
    return abs(r.flow_edges).sum() + abs(r.flow_supply).sum() + abs(r.storage_rate)


@pytest.mark.parametrize("cavitation", ["two-phase", "jfo"])
def test_mass_conservation_transient(cavitation):
    """Edges + storage - feeds balance to 1e-6 of the throughput on a squeezing, fed film with a
    cavitated zone, and the reported balance is exactly the sum of its pieces."""
    f = tc_film(cavitation, p_cavitation=2e4)
    f.solve(z=15e-6, omega_runner=TC_OMEGA)
    f.commit()
    r = f.solve(z=15e-6, omega_runner=TC_OMEGA, vz=0.05, tilt_x=2e-5, wx=1.0, dt=1e-5)
    assert r.fraction_min < 0.9             # a cavitated zone exists
    assert abs(r.storage_rate) > 1e-2 * _throughput(r)
    assert abs(r.balance_error) < 1e-6 * _throughput(r)
    pieces = r.flow_edges.sum() + r.storage_rate - r.flow_supply.sum()
    assert pieces == pytest.approx(r.balance_error, abs=1e-12 * _throughput(r))


@pytest.mark.parametrize("cavitation, kw", [("two-phase", {}), ("jfo", {"p_cavitation": 2e4})])
def test_mass_conservation_hao(cavitation, kw):
    """Hao case, steady, no feeds: the weak centrifugal pumping draws oil in at the inner edge
    and out at the outer one (1e-5 of the circumferential Couette flow), and the two balance to
    1e-6 of that edge flow. This small difference needs a tighter tolerance than the default
    (at tol 1e-9 the balance is 6e-4 of the edge flow but 6e-9 of the Couette flow)."""
    f = hao_film(cavitation=cavitation, tol=1e-12, max_iter=20000, **kw)
    r = f.solve(z=HAO_H, omega_runner=HAO_OMEGA)
    assert r.flow_edges[0] < 0 < r.flow_edges[1]
    assert abs(r.flow_edges.sum() + r.storage_rate) < 1e-6 * abs(r.flow_edges).max()


# ---------------------------------------------------------------------------- double acting
def test_double_acting_mirror():
    """Two identical films: centred runner -> zero net force; the runner pushed towards the
    compressor side (+z) is pushed back; tilt moments of the two films add (both restoring, the
    compressor film sees the mirrored tilt), so they equal twice one film's moments."""
    s = 30e-6
    b = DoubleActingThrustBearing(tc_film(), tc_film(), total_clearance=s)
    r0 = b.solve(omega=TC_OMEGA)
    assert abs(r0.force) < 1e-9 * r0.turbine.force
    r = b.solve(u=3e-6, omega=TC_OMEGA)
    assert r.force < 0
    single = tc_film()
    rt = single.solve(z=s / 2, tilt_x=2e-5, tilt_y=-1e-5, omega_runner=TC_OMEGA)
    rb = b.solve(tilt_x=2e-5, tilt_y=-1e-5, omega=TC_OMEGA)
    assert rb.moment == pytest.approx(2 * rt.moment, rel=1e-6)
    assert rb.torque == pytest.approx(2 * rt.torque_runner, rel=1e-9)
    assert rb.torque < 0  # friction opposes the runner's rotation


# ---------------------------------------------------------------------------- bad input
def test_bad_geometry():
    ok = dict(n_segments=24, r_in=24e-3, r_out=32e-3, groove_angle=deg(8.4),
              groove_depth=10.2e-6, land_angle=deg(6.6))
    ThrustPadGeometry(**ok)
    for bad in (dict(land_angle=deg(6.5)), dict(groove_depth=-1e-6),
                dict(taper_angle=deg(1), taper_depth=-1e-6, land_angle=deg(5.6)),
                dict(r_in=0.0), dict(r_in=-1e-3), dict(r_out=24e-3), dict(r_out=float("nan")),
                dict(groove_angle=-deg(1), land_angle=deg(16)), dict(n_segments=0),
                dict(edges=("open", "closed")), dict(feed_width=deg(9)),
                dict(edges=("sealed", "sealed"))):
        with pytest.raises(ValueError):
            ThrustPadGeometry(**{**ok, **bad})


def test_bad_film_input_and_contact():
    with pytest.raises(ValueError):
        tc_film(clearance=0.0)
    with pytest.raises(ValueError):
        tc_film(clearance=-1e-6)
    f = tc_film()
    for kin in (dict(z=float("nan")), dict(tilt_x=float("inf")), dict(omega_runner=float("nan"))):
        with pytest.raises(ValueError):
            f.solve(**kin)
    with pytest.raises(ValueError):
        f.solve(z=1e-5, bogus=1.0)
    with pytest.raises(ValueError):
        hao_film().solve(z=HAO_H, tilt_x=1e-5)   # a periodic segment cannot tilt
    with pytest.raises(ValueError):
        DoubleActingThrustBearing(tc_film(), tc_film(), total_clearance=0.0)
    b = DoubleActingThrustBearing(tc_film(), tc_film(), total_clearance=30e-6)
    with pytest.raises(ValueError):
        b.solve(u=float("nan"))
    # a closing gap is contact, not an exception
    r = f.solve(z=-1e-6, omega_runner=TC_OMEGA, tilt_x=1e-4)
    assert r.contact and r.h_min < 0 and np.isfinite(r.force)
    assert not f.solve(z=15e-6, omega_runner=TC_OMEGA).contact


# ---------------------------------------------------------------------------- radial nodes
def test_cubic_weights_exact():
    """The radial load weights of radial='nodes' integrate f(r) r dr exactly for cubic f,
    with and without the end points among the nodes (closed form: int r^(k+1) dr)."""
    from exudyn_hydro.films.thrust import _cubic_weights
    a, b = 0.02, 0.05
    for x in (np.linspace(a, b, 7), np.linspace(a, b, 9)[1:-1], np.array([0.03, 0.04])):
        w = _cubic_weights(x, a, b)
        for k in range(4 if len(x) >= 4 else len(x)):
            exact = (b ** (k + 2) - a ** (k + 2)) / (k + 2)
            assert (w * x ** k).sum() == pytest.approx(exact, rel=1e-12)


def squeeze_annulus(n_r, radial):
    """Flat annulus a = 20 mm .. b = 40 mm, gap H opening at vz, both edges open (gauge 0),
    full film, no rotation: (1/r) (r p')' = 12 eta vz / H^3 gives
        p = C r^2 + A ln r + B,  C = 3 eta vz / H^3,  A = -C (b^2 - a^2) / ln(b / a),
        B = -C a^2 - A ln a,     W = 2 pi int_a^b p r dr.
    Returns the relative error of the load."""
    a, b, H, eta, vz = 0.02, 0.04, 20e-6, 0.01, 1e-3
    C = 3 * eta * vz / H ** 3
    A = -C * (b * b - a * a) / math.log(b / a)
    B = -C * a * a - A * math.log(a)

    def prim(r):
        return C * r ** 4 / 4 + A * (r * r / 2 * math.log(r) - r * r / 4) + B * r * r / 2
    W = 2 * math.pi * (prim(b) - prim(a))
    g = ThrustPadGeometry(4, a, b, 0.0, 0.0, 0.0, 0.0, 2 * math.pi / 4)
    f = ThrustFilm(g, Lubricant.isoviscous(eta, 850.0), clearance=H, n_phi=8, n_r=n_r,
                   cavitation="none", periodic_segment=True, centrifugal=False, tol=1e-10,
                   radial=radial)
    return f.solve(z=H, vz=vz).force / W - 1


def test_radial_nodes_squeeze_annulus():
    """Cell-centred radii carry the first-order edge flux: load error 2 / n_r^2 as for 1-D
    Poisson (3.2 % at 8 cells; assert 2.5-4 %). Edge nodes remove it: measured 0.29 % with 3
    unknowns and 0.064 % with 7, second order (assert < 0.5 %, < 0.1 %, order 1.7-2.5)."""
    assert 0.025 < squeeze_annulus(8, "cells") < 0.04
    e3, e7 = abs(squeeze_annulus(3, "nodes")), abs(squeeze_annulus(7, "nodes"))
    assert e3 < 5e-3
    assert e7 < 1e-3
    assert 1.7 < math.log2(e3 / e7) < 2.5


def test_radial_nodes_sealed_slider():
    """Sealed edges under radial='nodes' are control-volume faces: the inclined slider of
    test_inclined_slider_limit stays within the same 2 %."""
    K, G, A = 1.2, deg(0.1), deg(0.9)
    geo = ThrustPadGeometry(NSEG, R_IN, R_OUT, G, 10 * H0, A, K * H0, 0.0, feed_width=G,
                            edges=("sealed", "sealed"))
    f = ThrustFilm(geo, Lubricant.isoviscous(ETA, RHO), clearance=H0, n_phi=160, n_r=3,
                   cavitation="none", periodic_segment=True, centrifugal=False, radial="nodes")
    res = f.solve(z=H0, omega_runner=OMEGA)
    B = RC * A
    W = 6 * ETA * U * B ** 2 / (H0 ** 2 * K ** 2) * (math.log(1 + K) - 2 * K / (2 + K))
    assert res.force / (NSEG * WIDTH) / W == pytest.approx(1.0, rel=0.02)
    assert np.allclose(f.r_faces[[0, -1]], [R_IN, R_OUT])


@pytest.mark.parametrize("cavitation", ["two-phase", "jfo"])
def test_radial_nodes_conservation_and_tilt(cavitation):
    """radial='nodes' on the fed, squeezing, cavitating film: the discrete balance closes to
    1e-6 of the throughput, and the tilt stiffness keeps the 8-fold isotropy (1e-5)."""
    f = tc_film(cavitation, p_cavitation=2e4, radial="nodes", n_r=8)
    f.solve(z=15e-6, omega_runner=TC_OMEGA)
    f.commit()
    r = f.solve(z=15e-6, omega_runner=TC_OMEGA, vz=0.05, tilt_x=2e-5, wx=1.0, dt=1e-5)
    assert r.fraction_min < 0.9
    assert abs(r.balance_error) < 1e-6 * _throughput(r)
    if cavitation == "two-phase":
        f = tc_film(radial="nodes", n_r=8)
        th = 2e-5
        kxx = (_moments(f, tilt_x=th)[0] - _moments(f, tilt_x=-th)[0]) / (2 * th)
        kyy = (_moments(f, tilt_y=th)[1] - _moments(f, tilt_y=-th)[1]) / (2 * th)
        assert kxx < 0
        assert kyy == pytest.approx(kxx, rel=1e-5)


def test_radial_bad_input():
    with pytest.raises(ValueError):
        tc_film(radial="vertex")


# ---------------------------------------------------------------------------- aligned angle
def test_aligned_faces_on_breaks():
    """angular='aligned' puts faces on the groove, taper and land ends and on the fed
    region's edges, so the fed cells span exactly feed_width; the cell angles sum to the
    segment and vary only between pieces."""
    seg = 2 * math.pi / 6
    geo = ThrustPadGeometry(6, 22e-3, 36e-3, 0.15 * seg, 100e-6, 0.55 * seg, 25e-6, 0.30 * seg,
                            feed_width=0.075 * seg, feed_radii=(22e-3, 26e-3))
    f = ThrustFilm(geo, DEFAULT_OIL, clearance=15e-6, n_phi=20, n_r=6, supply_pressure=3e5,
                   angular="aligned")
    faces = f.phi[:20] - 0.5 * f.dphi[:20]
    for brk in (0.0375 * seg, 0.1125 * seg, 0.15 * seg, 0.70 * seg):
        assert np.min(np.abs(faces - brk)) < 1e-12
    assert f.dphi.sum() == pytest.approx(2 * math.pi, rel=1e-12)
    fed = (f._fixed >= 0).any(axis=1)
    assert f.dphi[fed].sum() == pytest.approx(6 * geo.feed_width, rel=1e-12)
    # a uniform grid of 20 cells feeds whole cells: 3 deg instead of 4.5 deg
    fu = ThrustFilm(geo, DEFAULT_OIL, clearance=15e-6, n_phi=20, n_r=6, supply_pressure=3e5)
    assert fu.dphi[(fu._fixed >= 0).any(axis=1)].sum() == pytest.approx(6 * math.radians(3))


def test_aligned_equals_uniform_when_faces_already_align():
    """On the tc ring with 20 cells per pad every break already lies on a uniform face: the
    aligned grid is the same grid and gives the same loads (1e-12)."""
    ru = tc_film(n_phi=20).solve(z=15e-6, tilt_x=2e-5, omega_runner=TC_OMEGA)
    ra = tc_film(n_phi=20, angular="aligned").solve(z=15e-6, tilt_x=2e-5, omega_runner=TC_OMEGA)
    assert ra.force == pytest.approx(ru.force, rel=1e-12)
    assert ra.moment == pytest.approx(ru.moment, rel=1e-10)
    assert ra.torque_runner == pytest.approx(ru.torque_runner, rel=1e-12)


def test_aligned_rayleigh_step():
    """The Rayleigh step of test_rayleigh_step_limit on non-uniform aligned cells (the fed
    tenth of the groove is one piece): load and peak within the same 2 %, and the film's
    mass balance closes (1e-6 of the Couette flow, the default tolerance)."""
    G, L = deg(0.5), deg(0.5)
    fw = G / 10
    geo = ThrustPadGeometry(NSEG, R_IN, R_OUT, G, H0, 0.0, 0.0, L, feed_width=fw,
                            feed_offset=fw / 2, edges=("sealed", "sealed"))
    f = ThrustFilm(geo, Lubricant.isoviscous(ETA, RHO), clearance=H0, n_phi=150, n_r=3,
                   cavitation="none", periodic_segment=True, centrifugal=False,
                   angular="aligned")
    assert f.dphi.max() / f.dphi.min() > 1.01     # really non-uniform
    res = f.solve(z=H0, omega_runner=OMEGA)
    h1, h2, B1, B2 = 2 * H0, H0, RC * (G - fw), RC * L
    ps = 6 * ETA * U * (h1 - h2) / (h1 ** 3 / B1 + h2 ** 3 / B2)
    pc = res.pressure[:, f.n_r // 2] - f.p_ambient
    assert pc.max() / ps == pytest.approx(1.0, rel=0.02)
    assert res.force / (NSEG * WIDTH) / (ps * (B1 + B2) / 2) == pytest.approx(1.0, rel=0.02)
    # sealed edges, steady: the feed passes (almost) nothing; measure the balance against
    # the circumferential Couette mass flow of the ring, rho U h0 / 2 * width
    assert abs(res.balance_error) < 1e-6 * RHO * U * H0 / 2 * WIDTH   # default tol 1e-6


def test_aligned_bad_input():
    with pytest.raises(ValueError):
        tc_film(angular="nonuniform")
    with pytest.raises(ValueError):
        tc_film(n_phi=4, angular="aligned")      # 5 pieces need >= 5 cells


def test_full_film_multigrid_divergence_restarts_with_plain_correction():
    """The over-corrected multigrid diverged on a pure-squeeze full film with an odd radial
    count (16 x 17 per pad: the radius is not coarsened); the solve now restarts from its
    warm start with the plain correction (kernels/film_solve.py) and converges to the value
    of the neighbouring grids."""
    seg = 2 * math.pi / 8
    geo = ThrustPadGeometry(8, 6e-3, 12e-3, 0.15 * seg, 100e-6, 0.55 * seg, 25e-6, 0.30 * seg)
    forces = {}
    for n_phi, n_r in ((16, 17), (16, 16)):
        f = ThrustFilm(geo, DEFAULT_OIL, clearance=15e-6, n_phi=n_phi, n_r=n_r,
                       cavitation="none")
        forces[n_r] = f.solve(z=15e-6, vz=-1e-3).force       # raises if not converged
    assert forces[17] == pytest.approx(forces[16], rel=5e-3)


# ------------------------------------------------------------------ speed paths
@pytest.mark.parametrize("radial, angular", [("nodes", "uniform"), ("cells", "aligned")])
def test_fast_coefficients_identical(radial, angular):
    """The radius-inner coefficient assembly with the precomputed viscosity factors
    (thrust_gap.face_factors) gives the cell-by-cell reference kernel's coefficients to
    round-off, with tilt, squeeze, feeds and a viscosity field."""
    from exudyn_hydro.kernels import thrust_gap as TG
    import thrust_reference
    g = ThrustPadGeometry(8, 6e-3, 12e-3, deg(9), 100e-6, deg(27), 20e-6, deg(9),
                          feed_width=deg(4.5), feed_radii=(6e-3, 8e-3))
    f = ThrustFilm(g, DEFAULT_OIL, clearance=15e-6, n_phi=12, n_r=11, radial=radial,
                   angular=angular, supply_pressure=3e5)
    f.set_temperature(np.linspace(330.0, 390.0, f.n_phi * f.n_r).reshape(f.n_phi, f.n_r))
    kin = f.kinematics(z=12e-6, tilt_x=3e-4, tilt_y=-2e-4, vz=1e-3, wx=0.3, wy=-0.2,
                       omega_runner=1500.0, omega_carrier=20.0)
    res = []
    for fast in (False, True):
        arrs = [np.zeros_like(a) for a in (f._g1, f._c1, f._g2, f._c2, f._a, f._h, f._hdot)]
        if fast:
            face = np.zeros((TG.FACE_ROWS, f.n_phi, f.n_r + 1))
            TG.face_factors(f._prm[0], f._eta, f.r, f.r_faces, f._redge, f._gmul2, face)
            hmin = TG.thrust_coefficients(kin, f._prm[0], f._prm[17], True, f.dphi, f.r,
                                          f.r_faces, f._qa, f._nqa, f._qb, f._nqb, f._qc,
                                          f._nqc, f._fmode, face, *arrs,
                                          np.zeros((TG.COEF_ROWS, f.n_r + 1)))
        else:
            hmin = thrust_reference.thrust_coefficients(
                kin, f._prm[0], f._prm[17], True, f.dphi, f.r, f.r_faces, f._redge, f._qa,
                f._nqa, f._qb, f._nqb, f._qc, f._nqc, f._fmode, f._gmul2, f._eta, *arrs)
        res.append([hmin] + arrs)
    for a, b in zip(*res):
        # the factors are multiplied in another order: a few ulp
        assert np.allclose(a, b, rtol=1e-14, atol=0.0)
        assert np.any(a != 0.0)
