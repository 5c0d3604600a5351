"""Timoshenko rotor and its Exudyn element against closed forms.

References (derived in the docstrings, independent of the element code):

* pinned-pinned uniform Timoshenko shaft: w = W sin(k z), theta = T cos(k z), k = n pi / L
  satisfies the boundary conditions exactly; the two field equations
  rho A w_tt = kGA (w'' - theta'), rho I theta_tt = E I theta'' + kGA (w' - theta) give
  (kGA k^2 - rho A w^2)(E I k^2 + kGA - rho I w^2) - (kGA k)^2 = 0, a quadratic in w^2
  whose smaller root is the bending frequency of mode n (Timoshenko 1921).
* spinning shaft: each slice adds the gyroscopic moment of polar inertia rho J = 2 rho I;
  for the complex coordinates u = ux + i uy, theta = phi_y - i phi_x the rotary-inertia term
  rho I theta_tt becomes rho I theta_tt - 2 i rho I Omega theta_t, so a forward whirl
  e^{+i w t} replaces rho I w^2 by rho I (w^2 - 2 Omega w) and a backward one by
  rho I (w^2 + 2 Omega w): a quartic in w per direction.
* rigid disk at the middle of a massless pinned-pinned shaft: by symmetry translation and
  tilt decouple; Castigliano with the Timoshenko complementary energy
  int M^2/(2EI) + V^2/(2 kGA) gives k = 1/(L^3/(48EI) + L/(4kGA)) and
  k_t = 1/(L/(12EI) + 1/(kGA L)); Id phi'' -/+ i Ip Omega phi' + k_t phi = 0 gives
  w_f,b = (+/- Ip Omega + sqrt((Ip Omega)^2 + 4 Id k_t)) / (2 Id) and w = sqrt(k/m).
* unbalance steady state: (K - Omega^2 M + i Omega (D + Omega G)) X = F.
"""
import math

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.integrate import solve_ivp

import exudyn as exu
from exudyn.itemInterface import SensorNode

from exudyn_hydro.rotor import (ShaftSection, Disk, Unbalance, Rotor, ConstantSpeed,
                                LinearRunUp, assemble, dof_index, element_matrices,
                                whirl_eigenvalues, gravity_load)
from exudyn_hydro.elements import (CreateRotor, CreateLinearBearing, RotorSimulationSettings,
                                   SolveRotor)


# ----------------------------------------------------------------------------- helpers
def _section_props(sec):
    return (sec.E, sec.inertia, sec.area, sec.rho,
            sec.shear_factor * sec.shear_modulus * sec.area)


def timoshenko_pinned(sec, L, n):
    """Closed-form bending frequency (rad/s) of mode n of a pinned-pinned shaft."""
    E, I, A, rho, kGA = _section_props(sec)
    k = n * math.pi / L
    a = rho * A * rho * I
    b = rho * A * (E * I * k * k + kGA) + rho * I * kGA * k * k
    c = kGA * E * I * k ** 4
    return math.sqrt((b - math.sqrt(b * b - 4 * a * c)) / (2 * a))


def timoshenko_pinned_spinning(sec, L, omega, direction):
    """Lowest forward (+1) or backward (-1) whirl frequency (rad/s), mode 1."""
    E, I, A, rho, kGA = _section_props(sec)
    k = math.pi / L
    p = np.polysub(np.polymul([-rho * A, 0.0, kGA * k * k],
                              [-rho * I, direction * 2 * rho * I * omega, E * I * k * k + kGA]),
                   [kGA ** 2 * k * k])
    r = np.roots(p)
    r = r[np.abs(r.imag) < 1e-9 * np.abs(r).max()].real
    return r[r > 0].min()


def pinned_fe(sec, L, n_el):
    """Sorted FE frequencies (rad/s) of the pinned-pinned shaft, axial dofs removed."""
    rot = Rotor.uniform(L, n_el, sec)
    m = assemble(rot)
    fixed = [dof_index(0, "ux"), dof_index(0, "uy"), dof_index(n_el, "ux"),
             dof_index(n_el, "uy")] + [dof_index(i, "uz") for i in range(n_el + 1)]
    free = np.setdiff1d(np.arange(rot.n_dof), fixed)
    w2 = sla.eigh(m.K[np.ix_(free, free)], m.M[np.ix_(free, free)], eigvals_only=True)
    return np.sqrt(w2)


def _is_forward(X, station):
    """Whirl sense of a mode with eigenvalue +i w: forward if (ux, uy) turns like +z."""
    d = np.conj(X[dof_index(station, "ux")]) * X[dof_index(station, "uy")]
    return d.imag < 0.0


# ----------------------------------------------------------------- element matrices
def test_element_stiffness_matches_closed_form():
    """IIE Timoshenko stiffness in both planes equals the textbook matrix
    E I / ((1 + Phi) L^3) [[12, 6L, -12, 6L], [6L, (4+Phi)L^2, ...]] (Przemieniecki)."""
    sec = ShaftSection(0.05, 0.02)
    L = 0.07
    M, K, G = element_matrices(L, sec)
    E, I, A, rho, kGA = _section_props(sec)
    P = 12 * E * I / (kGA * L * L)
    Kc = E * I / ((1 + P) * L ** 3) * np.array(
        [[12, 6 * L, -12, 6 * L], [6 * L, (4 + P) * L * L, -6 * L, (2 - P) * L * L],
         [-12, -6 * L, 12, -6 * L], [6 * L, (2 - P) * L * L, -6 * L, (4 + P) * L * L]])
    ix = [0, 3, 5, 8]                       # (ux, phi_y) of both nodes
    iy = [1, 2, 6, 7]                       # (uy, phi_x): slope is -phi_x
    S = np.diag([1.0, -1.0, 1.0, -1.0])
    scale = np.abs(Kc).max()
    assert np.abs(K[np.ix_(ix, ix)] - Kc).max() < 1e-12 * scale
    assert np.abs(K[np.ix_(iy, iy)] - S @ Kc @ S).max() < 1e-12 * scale
    assert K[4, 4] == pytest.approx(E * A / L, rel=1e-12)
    # rigid translation carries the element mass; G is skew
    r = np.zeros(10); r[[0, 5]] = 1.0
    assert r @ M @ r == pytest.approx(rho * A * L, rel=1e-12)
    assert np.abs(G + G.T).max() == 0.0


# ------------------------------------------------------------ natural frequencies
@pytest.mark.parametrize("slenderness", [20.0, 2.5])
def test_pinned_pinned_frequencies_vs_timoshenko(slenderness):
    """Modes 1-3 within 0.5 % of the closed form with 32 elements; each appears twice
    (x-z and y-z planes). For L/D = 2.5 the Euler-Bernoulli value is > 10 % too high, so
    shear and rotary inertia are visible."""
    sec = ShaftSection(0.04)
    L = slenderness * 0.04
    w = pinned_fe(sec, L, 32)
    for n in (1, 2, 3):
        ref = timoshenko_pinned(sec, L, n)
        assert abs(w[2 * n - 2] / ref - 1) < 5e-3
        assert abs(w[2 * n - 1] / w[2 * n - 2] - 1) < 1e-8
    w_eb = (math.pi / L) ** 2 * math.sqrt(sec.E * sec.inertia / (sec.rho * sec.area))
    if slenderness < 5:
        assert w_eb / w[0] - 1 > 0.10
    else:
        assert abs(w_eb / w[0] - 1) < 5e-3


def _order(errors, n_el):
    return -np.polyfit(np.log(n_el), np.log(errors), 1)[0]


def test_frequency_convergence_order():
    """Measured orders of the first-frequency error in the mesh size h.

    While elements are long compared with the shear length (Phi_e = 12EI/(kGA h^2) << 1:
    L/D = 100 and 2..8 elements) the cubic deflection and quadratic rotation fields give
    order 4 (like Euler-Bernoulli Hermite elements). When Phi_e >> 1 (stubby shaft, fine
    mesh) the IIE interpolation tends to linear rotations, so the bending energy converges
    at O(h) and the frequency at order 2. Measured: 3.9-4.0 and 2.0.
    """
    sec = ShaftSection(0.01)
    n_el = np.array([2, 4, 8])
    L = 1.0
    ref = timoshenko_pinned(sec, L, 1)
    err = np.array([pinned_fe(sec, L, n)[0] / ref - 1 for n in n_el])
    assert np.all(err > 0)                        # consistent mass: upper bounds
    assert 3.7 < _order(err, n_el) < 4.3
    sec = ShaftSection(0.04)
    L = 0.1
    n_el = np.array([16, 32, 64])
    ref = timoshenko_pinned(sec, L, 1)
    err = np.array([pinned_fe(sec, L, n)[0] / ref - 1 for n in n_el])
    assert np.all(err > 0)
    assert 1.9 < _order(err, n_el) < 2.1


# ----------------------------------------------------------------- whirl splitting
def test_disk_whirl_splitting_vs_closed_form():
    """Central disk on a massless pinned-pinned shaft: the FE stiffness condensed onto the
    disk's lateral dofs (exact for a massless shaft) with the disk's M and G gives the
    closed-form translational and forward/backward tilt frequencies over speed."""
    sec = ShaftSection(0.03, rho=0.0)
    L, n_el = 0.6, 8
    m, Ip, Id = 10.0, 0.08, 0.05
    rot = Rotor.uniform(L, n_el, sec, disks=[Disk(n_el // 2, m, Ip, Id)])
    mats = assemble(rot)
    c = n_el // 2
    keep = [dof_index(c, k) for k in ("ux", "uy", "phi_x", "phi_y")]
    fixed = [dof_index(0, "ux"), dof_index(0, "uy"), dof_index(n_el, "ux"),
             dof_index(n_el, "uy"), dof_index(0, "uz")]
    other = np.setdiff1d(np.arange(rot.n_dof), np.r_[keep, fixed])
    Kaa = mats.K[np.ix_(keep, keep)]
    Kab = mats.K[np.ix_(keep, other)]
    Kc = Kaa - Kab @ np.linalg.solve(mats.K[np.ix_(other, other)], Kab.T)
    Mc = mats.M[np.ix_(keep, keep)]
    Gc = mats.G[np.ix_(keep, keep)]
    E, I, A, rho, kGA = _section_props(sec)
    k = 1.0 / (L ** 3 / (48 * E * I) + L / (4 * kGA))
    kt = 1.0 / (L / (12 * E * I) + 1.0 / (kGA * L))
    w_t = math.sqrt(k / m)
    w_tilt0 = math.sqrt(kt / Id)
    for omega in (0.0, 0.5 * w_tilt0, 2.0 * w_tilt0, 5.0 * w_tilt0):
        lam, X = whirl_eigenvalues(Mc, Kc, Gc, omega)
        pos = lam.imag > 0
        lam, X = lam[pos], X[:, pos]
        root = math.sqrt((Ip * omega) ** 2 + 4 * Id * kt)
        w_f, w_b = (Ip * omega + root) / (2 * Id), (-Ip * omega + root) / (2 * Id)
        w = np.sort(lam.imag)
        ref = np.sort([w_t, w_t, w_f, w_b])
        assert np.allclose(w, ref, rtol=1e-9)
        if omega > 0:
            # tilt modes: the spin axis n = (phi_y, -phi_x) whirls forward for w_f
            for j in range(lam.size):
                if abs(lam[j].imag - w_f) < 1e-6 * w_f:
                    d = np.conj(X[3, j]) * (-X[2, j])
                    assert d.imag < 0                     # forward
                if abs(lam[j].imag - w_b) < 1e-6 * w_b:
                    d = np.conj(X[3, j]) * (-X[2, j])
                    assert d.imag > 0                     # backward


def test_spinning_shaft_whirl_vs_closed_form():
    """Distributed gyroscopic matrix: first forward/backward whirl of a stubby spinning
    pinned-pinned shaft (L/D = 5) within 0.1 % of the closed-form quartic, with the
    forward branch identified from the eigenvector rising and the backward falling."""
    sec = ShaftSection(0.1)
    L, n_el = 0.5, 24
    rot = Rotor.uniform(L, n_el, sec)
    mats = assemble(rot)
    fixed = [dof_index(0, "ux"), dof_index(0, "uy"), dof_index(n_el, "ux"),
             dof_index(n_el, "uy")] + [dof_index(i, "uz") for i in range(n_el + 1)]
    w1 = timoshenko_pinned(sec, L, 1)
    for omega in (w1, 3 * w1):
        lam, X = whirl_eigenvalues(mats.M, mats.K, mats.G, omega, fixed=fixed)
        pos = lam.imag > 0
        lam, X = lam[pos][:2], X[:, pos][:, :2]
        fw = _is_forward(X, n_el // 2)
        assert fw.sum() == 1
        w_f, w_b = lam[fw][0].imag, lam[~fw][0].imag
        assert w_f == pytest.approx(timoshenko_pinned_spinning(sec, L, omega, +1), rel=1e-3)
        assert w_b == pytest.approx(timoshenko_pinned_spinning(sec, L, omega, -1), rel=1e-3)
        assert w_b < w1 < w_f


# -------------------------------------------------------------- Exudyn element
def _jeffcott_like(unbalance_angle=0.3):
    sec = ShaftSection(0.025)
    return Rotor.uniform(0.5, 6, sec, disks=[Disk(3, 5.0, 0.01, 0.006)],
                         unbalances=[Unbalance(3, 1e-4, unbalance_angle),
                                     Unbalance(1, 3e-5, -1.0)])


def _build(rot, profile, Kb, Cb, gravity=(0.0, 0.0, 0.0)):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    items = CreateRotor(mbs, rot, profile, gravity=gravity, rayleighDamping=(0.0, 1e-5))
    for st in (0, rot.n_nodes - 1):
        CreateLinearBearing(mbs, items, st, Kb, damping=Cb, axialStiffness=1e6 if st == 0
                            else 0.0)
    return SC, mbs, items


def unbalance_orbit_errors(Kb, Cb, omega=300.0, revolutions=80, steps_per_rev=200):
    """Largest deviation of the Exudyn orbit over the last 5 revolutions from the
    frequency-domain steady state, relative to the amplitude: {(station, dof): error}."""
    rot = _jeffcott_like()
    SC, mbs, items = _build(rot, ConstantSpeed(omega), Kb, Cb)
    model = items["model"]
    stations = (3, 0)
    sens = [mbs.AddSensor(SensorNode(nodeNumber=items["nodes"][st], storeInternal=True,
                                     writeToFile=False,
                                     outputVariableType=exu.OutputVariableType.Coordinates))
            for st in stations]
    mbs.Assemble()
    # precondition: the system is stable (transients decay)
    lam, _ = whirl_eigenvalues(model.M, model.K, model.G, omega, D=model.D,
                               fixed=[dof_index(i, "uz") for i in range(1, rot.n_nodes)])
    assert lam.real.max() < -1.0
    period = 2 * math.pi / omega
    settings = RotorSimulationSettings(revolutions * period, period / steps_per_rev)
    assert SolveRotor(mbs, settings)
    # frequency-domain steady state, written out independently of the element
    F = np.zeros(rot.n_dof, dtype=complex)
    for u in rot.unbalances:
        F[dof_index(u.node, "ux")] += u.magnitude * omega ** 2 * np.exp(1j * u.angle)
        F[dof_index(u.node, "uy")] += -1j * u.magnitude * omega ** 2 * np.exp(1j * u.angle)
    X = np.linalg.solve(model.K - omega ** 2 * model.M
                        + 1j * omega * (model.D + omega * model.G), F)
    errors = {}
    for s, st in zip(sens, stations):
        d = mbs.GetSensorStoredData(s)
        sel = d[:, 0] > (revolutions - 5) * period
        t = d[sel, 0]
        for k, name in ((1, "ux"), (2, "uy")):
            ref = np.real(X[dof_index(st, name)] * np.exp(1j * omega * t))
            amp = abs(X[dof_index(st, name)])
            errors[(st, name)] = np.max(np.abs(d[sel, k] - ref)) / amp
    return errors


@pytest.mark.parametrize("Kb, Cb", [
    (1e6, 800.0),                                               # isotropic
    ([[1.0e6, 2.0e5], [-1.0e5, 2.5e6]], [[900.0, 50.0], [50.0, 1500.0]]),   # anisotropic
])
def test_unbalance_orbit_time_vs_frequency_domain(Kb, Cb):
    """Constant speed below the first critical: after 80 revolutions (transients decayed)
    the Exudyn generalized-alpha orbit (200 steps per revolution) of the disk and of a
    bearing station equals Re(X e^{i Omega t}) within 1 % of the amplitude."""
    errors = unbalance_orbit_errors(Kb, Cb)
    assert max(errors.values()) < 0.01, errors


def test_jacobian_matches_exudyn_numerical():
    """Run-up (Omega and dOmega terms) plus a nonlinear registered force with a numerical
    local Jacobian: the linearised K and D that Exudyn assembles from the
    jacobianUserFunction equal those from Exudyn's own numerical differentiation."""
    rot = Rotor.uniform(0.5, 3, ShaftSection(0.025), disks=[Disk(1, 5.0, 0.01, 0.006)],
                        unbalances=[Unbalance(1, 1e-4, 0.3)])
    out = []
    for numerical in (False, True):
        SC, mbs, items = _build(rot, LinearRunUp(100.0, 1000.0, 1.0), 1e6, 800.0)

        def film_like(t, q, v):
            return np.array([5, 6]), -np.array([3e15 * q[5] ** 3 + 100 * v[5],
                                                2e5 * q[6] + 5e7 * v[6] * q[5]])
        items["model"].add_force(film_like, "numerical")
        if numerical:
            mbs.SetObjectParameter(items["object"], "jacobianUserFunction", 0)
        mbs.Assemble()
        mbs.systemData.SetODE2Coordinates(list(np.linspace(1e-5, 2e-5, rot.n_dof)),
                                          exu.ConfigurationType.Initial)
        mbs.systemData.SetODE2Coordinates_t(list(np.linspace(1e-3, -2e-3, rot.n_dof)),
                                            exu.ConfigurationType.Initial)
        M, K, D = exu.ComputeLinearizedSystem(mbs, RotorSimulationSettings(0.1, 1e-4))
        out.append((K, D))
    (K0, D0), (K1, D1) = out
    assert np.abs(K1 - K0).max() < 1e-6 * np.abs(K0).max()
    assert np.abs(D1 - D0).max() < 1e-6 * np.abs(D0).max()
    G = items["model"].G
    assert np.abs(D0 - items["model"].D - 100.0 * G).max() > 0     # Omega G is in there


def test_runup_vs_independent_integration():
    """Linear run-up through the first critical speed with gravity: Exudyn equals a
    Radau integration (rtol 1e-8) of M q'' + (D + Omega G) q' + (K + Omega' G) q =
    f_g + f_u(t), with the unbalance force written out from Omega = a t, phi = a t^2 / 2,
    to 1 % of the largest displacement."""
    rot = Rotor.uniform(0.4, 2, ShaftSection(0.02), disks=[Disk(1, 3.0, 0.004, 0.003)],
                        unbalances=[Unbalance(1, 5e-5, 0.7)])
    prof = LinearRunUp(0.0, 900.0, 0.3)
    SC, mbs, items = _build(rot, prof, 2e6, 300.0, gravity=(0.0, -9.81, 0.0))
    model = items["model"]
    s = mbs.AddSensor(SensorNode(nodeNumber=items["nodes"][1], storeInternal=True,
                                 writeToFile=False,
                                 outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(0.3, 2e-5))
    d = mbs.GetSensorStoredData(s)
    n = rot.n_dof
    Minv = np.linalg.inv(model.M)
    fg = gravity_load(rot, (0.0, -9.81, 0.0))
    a = 900.0 / 0.3
    ix, iy = dof_index(1, "ux"), dof_index(1, "uy")

    def rhs(t, y):
        q, v = y[:n], y[n:]
        om, phi = a * t, 0.5 * a * t * t + 0.7
        f = fg - model.K @ q - (model.D + om * model.G) @ v - a * (model.G @ q)
        f[ix] += 5e-5 * (om * om * math.cos(phi) + a * math.sin(phi))
        f[iy] += 5e-5 * (om * om * math.sin(phi) - a * math.cos(phi))
        return np.r_[v, Minv @ f]

    def jac(t, y):
        return np.block([[np.zeros((n, n)), np.eye(n)],
                         [-Minv @ (model.K + a * model.G), -Minv @ (model.D + a * t * model.G)]])
    sol = solve_ivp(rhs, (0.0, 0.3), np.zeros(2 * n), method="Radau", jac=jac, rtol=1e-8,
                    atol=1e-13, t_eval=d[::50, 0], dense_output=False)
    assert sol.success
    for k, idx in ((1, ix), (2, iy)):
        ref = sol.y[idx]
        assert np.max(np.abs(d[::50, k] - ref)) < 0.01 * np.abs(ref).max()


def spin_up_tilt_error(accelerationTerm=True):
    """Largest tilt deviation of the Exudyn run from the angular-momentum reference,
    relative to the largest reference tilt (see the test below)."""
    m, Ip, Id, kt, ct = 1.0, 0.2, 0.1, 100.0, 0.05
    rot = Rotor(node_z=(0.0,), sections=(), disks=[Disk(0, m, Ip, Id)])
    prof = LinearRunUp(0.0, 200.0, 0.5)
    a = prof.rate
    q0 = np.zeros(5); q0[2] = 1e-3
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    items = CreateRotor(mbs, rot, prof, initialCoordinates=q0,
                        accelerationTerm=accelerationTerm)
    CreateLinearBearing(mbs, items, 0, 1e4, tiltStiffness=kt, tiltDamping=ct,
                        axialStiffness=1e4)
    s = mbs.AddSensor(SensorNode(nodeNumber=items["nodes"][0], storeInternal=True,
                                 writeToFile=False,
                                 outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    assert SolveRotor(mbs, RotorSimulationSettings(0.5, 2e-5))
    d = mbs.GetSensorStoredData(s)[::100]

    def rhs(t, y):
        px, py, vx, vy = y
        om = a * t
        # d/dt(Ip om (py, -px)) + Id (vx', vy') = -kt (px, py) - ct (vx, vy)
        ax = (-kt * px - ct * vx - Ip * (a * py + om * vy)) / Id
        ay = (-kt * py - ct * vy + Ip * (a * px + om * vx)) / Id
        return [vx, vy, ax, ay]
    sol = solve_ivp(rhs, (0.0, 0.5), [1e-3, 0.0, 0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-14, t_eval=d[:, 0])
    assert sol.success
    scale = np.abs(sol.y[:2]).max()
    return max(np.max(np.abs(d[:, 3] - sol.y[0])), np.max(np.abs(d[:, 4] - sol.y[1]))) / scale


def test_rigid_disk_spin_up_vs_angular_momentum():
    """Omega-dot terms: a rigid disk (one node, no shaft) on tilt springs, spun up hard
    (Ip dOmega = 80 N m/rad against k_t = 100 N m/rad) from an initial tilt. Reference:
    dH/dt = M with H = Ip Omega n + Id (phi_x', phi_y'), n = (phi_y, -phi_x, 1), the speed
    prescribed about the fixed z axis, integrated by DOP853. Exudyn agrees to 0.5 % of the
    largest tilt; without the dOmega G q term it is off by more than 5 %, so the check
    sees that term."""
    assert spin_up_tilt_error(True) < 5e-3
    assert spin_up_tilt_error(False) > 5e-2


# ---------------------------------------------------------------------- bad input
def test_bad_input_errors():
    sec = ShaftSection(0.02)
    with pytest.raises(ValueError, match="outer_diameter"):
        ShaftSection(-0.02)
    with pytest.raises(ValueError, match="inner_diameter"):
        ShaftSection(0.02, 0.03)
    with pytest.raises(ValueError, match="nu"):
        ShaftSection(0.02, nu=0.6)
    with pytest.raises(ValueError, match="kappa"):
        ShaftSection(0.02, kappa=1.5)
    with pytest.raises(ValueError, match="node_z"):
        Rotor(node_z=(0.0, 0.2, 0.1), sections=sec)
    with pytest.raises(ValueError, match="sections"):
        Rotor(node_z=(0.0, 0.1, 0.2), sections=(sec,))
    with pytest.raises(ValueError, match="node 5 does not exist"):
        Rotor.uniform(0.2, 2, sec, disks=[Disk(5, 1.0)])
    with pytest.raises(ValueError, match="mass"):
        Disk(0, -1.0)
    with pytest.raises(ValueError, match="magnitude"):
        Unbalance(0, float("nan"))
    with pytest.raises(ValueError, match="speed"):
        ConstantSpeed(float("inf"))
    with pytest.raises(ValueError, match="duration"):
        LinearRunUp(0.0, 100.0, 0.0)
    with pytest.raises(ValueError, match="end_speed"):
        LinearRunUp(0.0, float("nan"), 1.0)
    rot = Rotor.uniform(0.2, 2, sec)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    with pytest.raises(ValueError, match="rotor"):
        CreateRotor(mbs, "rotor", ConstantSpeed(1.0))
    with pytest.raises(ValueError, match="speedProfile"):
        CreateRotor(mbs, rot, 100.0)
    with pytest.raises(ValueError, match="gravity"):
        CreateRotor(mbs, rot, ConstantSpeed(1.0), gravity=(0, -9.81))
    items = CreateRotor(mbs, rot, ConstantSpeed(1.0))
    with pytest.raises(ValueError, match="station"):
        CreateLinearBearing(mbs, items, 3, 1e6)
    with pytest.raises(ValueError, match="stiffness"):
        CreateLinearBearing(mbs, items, 0, [[1e6, 0.0]])
    with pytest.raises(ValueError, match="rotorItems"):
        CreateLinearBearing(mbs, {"object": 0}, 0, 1e6)
    with pytest.raises(ValueError, match="stepSize"):
        RotorSimulationSettings(1.0, -1e-5)
    settings = RotorSimulationSettings(1e-3, 1e-5)
    with pytest.raises(ValueError, match="implicit"):
        SolveRotor(mbs, settings, solverType=exu.DynamicSolverType.RK44)
    settings.parallel.numberOfThreads = 2
    with pytest.raises(ValueError, match="numberOfThreads"):
        SolveRotor(mbs, settings)


def test_slow_step_renews_an_old_jacobian():
    """pre_step asks Exudyn for a fresh Jacobian after a step with slow_step_calls force
    calls, but only once the Jacobian is jacobian_min_age steps old."""
    from exudyn_hydro.rotor import ConstantSpeed
    from exudyn_hydro.elements import CreateRotor

    class FakeMbs:
        solverSignalJacobianUpdate = False

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    rot = Rotor(node_z=(0.0,), sections=(), disks=(Disk(0, 1.0, 1e-3, 1e-3),))
    model = CreateRotor(mbs, rot, ConstantSpeed(100.0))["model"]
    model.slow_step_calls, model.jacobian_min_age = 4, 3
    fake = FakeMbs()
    signals = []
    for calls, jac in [(4, 1), (2, 0), (4, 0), (4, 0), (4, 0), (3, 0), (4, 0)]:
        model.force_calls += calls
        model.jacobian_calls += jac
        fake.solverSignalJacobianUpdate = False
        model.pre_step(fake, 0.0)
        signals.append(fake.solverSignalJacobianUpdate)
    # ages 0, 1, 2, 3 (slow: renew), 4, 5 (fast step), 6 (slow, no Jacobian came: renew)
    assert signals == [False, False, False, True, True, False, True]


def test_hook_jacobian_into_the_rotor_jacobian():
    """A hook's local Jacobian enters J[dofs, dofs] -= a dfq + b dfv, by the numba path
    for float / int64 arrays and by numpy for anything else, a repeated dof adding up
    (as its forces do)."""
    from exudyn_hydro.elements.rotor import _add_hook_jacobian
    rng = np.random.default_rng(3)
    dofs = np.array([4, 1, 4, 7], dtype=np.int64)
    dfq, dfv = rng.normal(size=(4, 4)), rng.normal(size=(4, 4))
    a, b = 0.7, 0.2
    ref = np.zeros((9, 9))
    for r in range(4):
        for c in range(4):
            ref[dofs[r], dofs[c]] -= a * dfq[r, c] + b * dfv[r, c]
    for args in ((dofs, dfq, dfv), (dofs.tolist(), dfq.tolist(), dfv.tolist())):
        J = np.zeros((9, 9))
        _add_hook_jacobian(J, *args, a, b)
        assert np.allclose(J, ref, rtol=1e-15, atol=1e-15)
    assert ref[4, 4] != 0.0 and ref[4, 4] == pytest.approx(
        -sum(a * dfq[r, c] + b * dfv[r, c] for r in (0, 2) for c in (0, 2)))
