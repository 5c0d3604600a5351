r"""Linear rotordynamic Timoshenko beam finite elements in the non-rotating (inertial) frame.

Equation of motion of the assembled rotor (SI units)::

    M q'' + (D + Omega G) q' + (K + dOmega/dt G) q = f(t)

with the shaft spinning at the prescribed speed Omega(t) about +z (counter-clockwise seen
from +z). M, K are symmetric, G is skew-symmetric.

Degrees of freedom (5 per node, in this order; global index ``5 * node + k``)::

    k = 0: ux     lateral displacement along x (m)
    k = 1: uy     lateral displacement along y (m)
    k = 2: phi_x  small rotation of the cross-section about +x (rad)
    k = 3: phi_y  small rotation of the cross-section about +y (rad)
    k = 4: uz     axial displacement along +z (m)

Rotations are right-handed. A rotation phi_y about +y turns the axis e_z towards +x and a
rotation phi_x about +x turns it towards -y, so the tilted spin axis is
n = (phi_y, -phi_x, 1): the bending plane x-z couples ux with +phi_y (Euler-Bernoulli limit
phi_y = dux/dz) and the plane y-z couples uy with -phi_x (phi_x = -duy/dz).

Element (length L, node a at z = 0, node b at z = L, xi = z / L). Each bending plane uses
the interdependent (IIE) Timoshenko interpolation, which solves the static homogeneous
Timoshenko equations exactly; with the in-plane slope dofs d = (w_a, t_a, w_b, t_b) ---
(ux, phi_y) in x-z and (uy, -phi_x) in y-z --- and Phi = 12 E I / (kappa G A L^2)::

    w(xi)     = [ (1 - 3xi^2 + 2xi^3 + Phi(1 - xi)),  L(xi - 2xi^2 + xi^3 + Phi/2 (xi - xi^2)),
                  (3xi^2 - 2xi^3 + Phi xi),           L(-xi^2 + xi^3 - Phi/2 (xi - xi^2)) ] d / (1+Phi)
    theta(xi) = [ 6(xi^2 - xi)/L, 1 - 4xi + 3xi^2 + Phi(1 - xi), 6(xi - xi^2)/L,
                  3xi^2 - 2xi + Phi xi ] d / (1+Phi)

The shear strain w' - theta is constant along the element. The matrices are the quadratic
forms of the energies, integrated exactly by 4-point Gauss quadrature (polynomials of
degree <= 6):

* M: rho A (ux^2 + uy^2 + uz^2) + rho I (phi_x^2 + phi_y^2)  (translational + rotary inertia)
* K: E I (phi_x'^2 + phi_y'^2) + kappa G A ((ux' - phi_y)^2 + (uy' + phi_x)^2) + E A uz'^2
* G: from the angular momentum of each spinning slice, Ip' Omega n with Ip' = rho J
  (J = 2 I, polar area moment): the left-hand side gains rho J Omega (phi_y', -phi_x') in the
  (phi_x, phi_y) equations, i.e. G = int rho J (N_phix^T N_phiy - N_phiy^T N_phix) dz.

A rigid disk (mass m, polar Ip, diametral Id) on a node adds m to the three translations, Id
to both tilts and G[phi_x, phi_y] = +Ip, G[phi_y, phi_x] = -Ip: Id phi_x'' + Ip Omega phi_y'
= M_x, Id phi_y'' - Ip Omega phi_x' = M_y. Forward whirl (same sense as the spin) stiffens,
backward whirl softens. The d/dt of Ip Omega n gives the Omega-dot G q term with the same G.

Unbalance u = m e (kg m) at angle beta from the shaft's reference mark: its position is
e (cos psi, sin psi), psi = phi(t) + beta with phi' = Omega, and the force on the shaft is
u (Omega^2 cos psi + Omega' sin psi, Omega^2 sin psi - Omega' cos psi) on (ux, uy).

Matrices are dense numpy arrays: fine up to ~100 DOF (20 nodes); the rotor element hands
them to Exudyn as dense matrices.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._checks import check_number, check_positive

__all__ = ["DOF_NAMES", "DOFS_PER_NODE", "ShaftSection", "Disk", "Unbalance", "Rotor",
           "RotorMatrices", "element_matrices", "assemble", "gravity_load",
           "unbalance_force", "dof_index", "whirl_eigenvalues"]

DOF_NAMES = ("ux", "uy", "phi_x", "phi_y", "uz")
DOFS_PER_NODE = 5
_UX, _UY, _PX, _PY, _UZ = range(5)

# 4-point Gauss-Legendre on [0, 1]: exact for polynomials up to degree 7 (the integrands here
# are at most degree 6: products of two cubics)
_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


@dataclass(frozen=True)
class ShaftSection:
    """Circular (hollow) shaft cross-section and material, SI units.

    Parameters
    ----------
    outer_diameter : float
        Outer diameter D (m), > 0.
    inner_diameter : float
        Bore diameter d (m), 0 <= d < D.
    E : float
        Young's modulus (Pa), > 0.
    rho : float
        Density (kg/m^3), >= 0 (0 gives a massless shaft).
    nu : float
        Poisson's ratio in (-1, 0.5); used for G = E / (2 (1 + nu)) and the shear factor.
    G : float or None
        Shear modulus (Pa); None: from E and nu.
    kappa : float or None
        Timoshenko shear correction factor in (0, 1]; None: Cowper's value for a hollow
        circle, 6 (1+nu)(1+m^2)^2 / ((7+6nu)(1+m^2)^2 + (20+12nu) m^2), m = d/D
        (6(1+nu)/(7+6nu) for a solid shaft).
    """

    outer_diameter: float
    inner_diameter: float = 0.0
    E: float = 2.1e11
    rho: float = 7850.0
    nu: float = 0.3
    G: float | None = None
    kappa: float | None = None

    def __post_init__(self):
        check_positive("outer_diameter", self.outer_diameter, "m")
        check_number("inner_diameter", self.inner_diameter, "m", lo=0.0)
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError(f"inner_diameter must be < outer_diameter "
                             f"({self.outer_diameter!r} m), got {self.inner_diameter!r} m")
        check_positive("E", self.E, "Pa")
        check_number("rho", self.rho, "kg/m^3", lo=0.0)
        check_number("nu", self.nu, "(-)")
        if not (-1.0 < self.nu < 0.5):
            raise ValueError(f"nu must lie in (-1, 0.5), got {self.nu!r}")
        if self.G is not None:
            check_positive("G", self.G, "Pa")
        if self.kappa is not None:
            check_positive("kappa", self.kappa, "(-)")
            if self.kappa > 1.0:
                raise ValueError(f"kappa must lie in (0, 1], got {self.kappa!r}")

    @property
    def area(self):
        """Cross-section area A (m^2)."""
        return 0.25 * math.pi * (self.outer_diameter ** 2 - self.inner_diameter ** 2)

    @property
    def inertia(self):
        """Diametral area moment I (m^4); the polar one is 2 I."""
        return math.pi / 64.0 * (self.outer_diameter ** 4 - self.inner_diameter ** 4)

    @property
    def shear_modulus(self):
        return self.G if self.G is not None else self.E / (2.0 * (1.0 + self.nu))

    @property
    def shear_factor(self):
        if self.kappa is not None:
            return self.kappa
        m2 = (self.inner_diameter / self.outer_diameter) ** 2
        nu = self.nu
        return 6.0 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2
                                                 + (20 + 12 * nu) * m2)


@dataclass(frozen=True)
class Disk:
    """Rigid body on a node: ``mass`` (kg), ``polar_inertia`` Ip and ``diametral_inertia``
    Id (kg m^2) about its centre, which sits on the node."""

    node: int
    mass: float
    polar_inertia: float = 0.0
    diametral_inertia: float = 0.0

    def __post_init__(self):
        _check_node_index("Disk.node", self.node)
        check_number("mass", self.mass, "kg", lo=0.0)
        check_number("polar_inertia", self.polar_inertia, "kg m^2", lo=0.0)
        check_number("diametral_inertia", self.diametral_inertia, "kg m^2", lo=0.0)


@dataclass(frozen=True)
class Unbalance:
    """Static unbalance ``magnitude`` = m e (kg m) at ``angle`` (rad) from the shaft's
    reference mark (measured like theta, from x towards y at phi = 0), on ``node``."""

    node: int
    magnitude: float
    angle: float = 0.0

    def __post_init__(self):
        _check_node_index("Unbalance.node", self.node)
        check_number("magnitude", self.magnitude, "kg m", lo=0.0)
        check_number("angle", self.angle, "rad")


def _check_node_index(name, v):
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
        raise ValueError(f"{name} must be a node index (int >= 0), got {v!r}")


@dataclass(frozen=True)
class Rotor:
    """Frozen description of a rotor: shaft nodes, sections, disks and unbalances.

    Parameters
    ----------
    node_z : sequence of float
        Axial node positions (m), strictly increasing, at least 1 node (one node and no
        element is a rigid body).
    sections : ShaftSection or sequence of ShaftSection
        One section for all elements, or one per element (``len(node_z) - 1``).
    disks : sequence of Disk
    unbalances : sequence of Unbalance
    """

    node_z: tuple
    sections: tuple
    disks: tuple = ()
    unbalances: tuple = ()

    def __post_init__(self):
        z = np.asarray(self.node_z, dtype=float).ravel()
        if z.size < 1 or not np.all(np.isfinite(z)):
            raise ValueError(f"node_z must be a non-empty sequence of finite axial positions "
                             f"(m), got {self.node_z!r}")
        if np.any(np.diff(z) <= 0.0):
            raise ValueError("node_z must be strictly increasing (m)")
        object.__setattr__(self, "node_z", tuple(float(v) for v in z))
        secs = self.sections
        if isinstance(secs, ShaftSection):
            secs = (secs,) * (z.size - 1)
        secs = tuple(secs)
        if len(secs) != z.size - 1 or not all(isinstance(s, ShaftSection) for s in secs):
            raise ValueError(f"sections must be one ShaftSection or one per element "
                             f"({z.size - 1}), got {len(secs)} items")
        object.__setattr__(self, "sections", secs)
        for name, items, cls in (("disks", self.disks, Disk),
                                 ("unbalances", self.unbalances, Unbalance)):
            items = tuple(items)
            for it in items:
                if not isinstance(it, cls):
                    raise ValueError(f"{name} must hold {cls.__name__} items, got {it!r}")
                if it.node >= z.size:
                    raise ValueError(f"{name}: node {it.node} does not exist; the rotor has "
                                     f"nodes 0..{z.size - 1}")
            object.__setattr__(self, name, items)

    @property
    def n_nodes(self):
        return len(self.node_z)

    @property
    def n_dof(self):
        return DOFS_PER_NODE * self.n_nodes

    @property
    def mass(self):
        """Total mass of shaft and disks (kg)."""
        zz = np.diff(self.node_z)
        return (sum(s.rho * s.area * L for s, L in zip(self.sections, zz))
                + sum(d.mass for d in self.disks))

    @classmethod
    def uniform(cls, length, n_elements, section, disks=(), unbalances=(), z0=0.0):
        """A shaft of ``length`` (m) split into ``n_elements`` equal elements."""
        check_positive("length", length, "m")
        if isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)) \
                or n_elements < 1:
            raise ValueError(f"n_elements must be an int >= 1, got {n_elements!r}")
        return cls(node_z=tuple(z0 + np.linspace(0.0, length, n_elements + 1)),
                   sections=section, disks=disks, unbalances=unbalances)


def dof_index(node, name):
    """Global index of dof ``name`` (one of DOF_NAMES) of ``node``."""
    return DOFS_PER_NODE * int(node) + DOF_NAMES.index(name)


def _plane_shapes(xi, L, phi):
    """IIE shape functions (w, w', theta, theta') at xi for the in-plane dofs (w, t)_a,b."""
    c = 1.0 / (1.0 + phi)
    x2, x3 = xi * xi, xi * xi * xi
    w = c * np.array([1 - 3 * x2 + 2 * x3 + phi * (1 - xi),
                      L * (xi - 2 * x2 + x3 + 0.5 * phi * (xi - x2)),
                      3 * x2 - 2 * x3 + phi * xi,
                      L * (-x2 + x3 - 0.5 * phi * (xi - x2))])
    dw = c / L * np.array([-6 * xi + 6 * x2 - phi,
                           L * (1 - 4 * xi + 3 * x2 + 0.5 * phi * (1 - 2 * xi)),
                           6 * xi - 6 * x2 + phi,
                           L * (-2 * xi + 3 * x2 - 0.5 * phi * (1 - 2 * xi))])
    t = c * np.array([6 * (x2 - xi) / L, 1 - 4 * xi + 3 * x2 + phi * (1 - xi),
                      6 * (xi - x2) / L, 3 * x2 - 2 * xi + phi * xi])
    dt = c / L * np.array([6 * (2 * xi - 1) / L, -4 + 6 * xi - phi,
                           6 * (1 - 2 * xi) / L, 6 * xi - 2 + phi])
    return w, dw, t, dt


def element_matrices(length, section):
    """Mass, stiffness and gyroscopic matrices (10 x 10) of one element.

    Local dof order: (ux, uy, phi_x, phi_y, uz) of node a, then of node b.
    Returns (M, K, G).
    """
    L = float(length)
    E, A, I = section.E, section.area, section.inertia
    kGA = section.shear_factor * section.shear_modulus * A
    phi = 12.0 * E * I / (kGA * L * L)
    rho = section.rho
    # in-plane dof (w_a, t_a, w_b, t_b) -> element dof index and sign
    # x-z: (ux, +phi_y); y-z: (uy, -phi_x)
    ix = np.array([_UX, _PY, 5 + _UX, 5 + _PY])
    iy = np.array([_UY, _PX, 5 + _UY, 5 + _PX])
    sy = np.array([1.0, -1.0, 1.0, -1.0])
    M = np.zeros((10, 10))
    K = np.zeros((10, 10))
    G = np.zeros((10, 10))
    for xi, wq in zip(_GX, _GW):
        w, dw, t, dt = _plane_shapes(xi, L, phi)
        # field rows over the 10 element dofs
        Nux = np.zeros(10); Nux[ix] = w
        Nuy = np.zeros(10); Nuy[iy] = w * sy
        Npy = np.zeros(10); Npy[ix] = t                  # phi_y = theta_xz
        Npx = np.zeros(10); Npx[iy] = -t * sy            # phi_x = -theta_yz
        dNux = np.zeros(10); dNux[ix] = dw
        dNuy = np.zeros(10); dNuy[iy] = dw * sy
        dNpy = np.zeros(10); dNpy[ix] = dt
        dNpx = np.zeros(10); dNpx[iy] = -dt * sy
        Nuz = np.zeros(10); Nuz[_UZ] = 1.0 - xi; Nuz[5 + _UZ] = xi
        dNuz = np.zeros(10); dNuz[_UZ] = -1.0 / L; dNuz[5 + _UZ] = 1.0 / L
        s = wq * L
        M += s * (rho * A * (np.outer(Nux, Nux) + np.outer(Nuy, Nuy) + np.outer(Nuz, Nuz))
                  + rho * I * (np.outer(Npx, Npx) + np.outer(Npy, Npy)))
        gxz = dNux - Npy                                  # shear strain x-z
        gyz = dNuy + Npx                                  # shear strain y-z
        K += s * (E * I * (np.outer(dNpx, dNpx) + np.outer(dNpy, dNpy))
                  + kGA * (np.outer(gxz, gxz) + np.outer(gyz, gyz))
                  + E * A * np.outer(dNuz, dNuz))
        G += s * rho * 2.0 * I * (np.outer(Npx, Npy) - np.outer(Npy, Npx))
    return 0.5 * (M + M.T), 0.5 * (K + K.T), 0.5 * (G - G.T)


@dataclass(frozen=True)
class RotorMatrices:
    """Assembled global matrices (n_dof x n_dof, dense): mass M, stiffness K (shaft only,
    no bearings), gyroscopic G (per unit Omega)."""

    M: np.ndarray = field(repr=False)
    K: np.ndarray = field(repr=False)
    G: np.ndarray = field(repr=False)


def assemble(rotor):
    """Global M, K, G of shaft elements and disks (no bearings, no damping)."""
    n = rotor.n_dof
    M = np.zeros((n, n)); K = np.zeros((n, n)); G = np.zeros((n, n))
    for e, sec in enumerate(rotor.sections):
        Me, Ke, Ge = element_matrices(rotor.node_z[e + 1] - rotor.node_z[e], sec)
        sl = slice(DOFS_PER_NODE * e, DOFS_PER_NODE * (e + 2))
        M[sl, sl] += Me; K[sl, sl] += Ke; G[sl, sl] += Ge
    for d in rotor.disks:
        b = DOFS_PER_NODE * d.node
        for k in (_UX, _UY, _UZ):
            M[b + k, b + k] += d.mass
        M[b + _PX, b + _PX] += d.diametral_inertia
        M[b + _PY, b + _PY] += d.diametral_inertia
        G[b + _PX, b + _PY] += d.polar_inertia
        G[b + _PY, b + _PX] -= d.polar_inertia
    return RotorMatrices(M=M, K=K, G=G)


def gravity_load(rotor, gravity, M=None):
    """Consistent gravity load M r (N, N m), r = rigid translation by ``gravity`` (m/s^2).

    The IIE interpolation reproduces a rigid translation exactly (the w shape functions sum
    to one, the theta ones to zero), so M r is the exact weight of shaft and disks.
    """
    g = np.asarray(gravity, dtype=float).ravel()
    if g.size != 3 or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity must be 3 finite components (m/s^2), got {gravity!r}")
    if M is None:
        M = assemble(rotor).M
    r = np.zeros(rotor.n_dof)
    r[_UX::DOFS_PER_NODE] = g[0]
    r[_UY::DOFS_PER_NODE] = g[1]
    r[_UZ::DOFS_PER_NODE] = g[2]
    return M @ r


def unbalance_force(rotor, angle, omega, domega):
    """Unbalance force vector (N) at shaft angle phi = ``angle`` (rad), speed ``omega``
    (rad/s) and acceleration ``domega`` (rad/s^2)."""
    f = np.zeros(rotor.n_dof)
    for u in rotor.unbalances:
        psi = angle + u.angle
        c, s = math.cos(psi), math.sin(psi)
        b = DOFS_PER_NODE * u.node
        f[b + _UX] += u.magnitude * (omega * omega * c + domega * s)
        f[b + _UY] += u.magnitude * (omega * omega * s - domega * c)
    return f


def whirl_eigenvalues(M, K, G, omega, D=None, fixed=()):
    """Eigenvalues and eigenvectors of M q'' + (D + omega G) q' + K q = 0 (state space).

    ``fixed``: dof indices held at zero (removed). Returns (lam, X) with X the displacement
    part over all dofs (zeros at fixed ones), sorted by |Im lam| then Re lam. Requires M to
    be nonsingular on the free dofs.
    """
    n = M.shape[0]
    free = np.setdiff1d(np.arange(n), np.asarray(fixed, dtype=int))
    Mf = M[np.ix_(free, free)]
    Kf = K[np.ix_(free, free)]
    Cf = omega * G[np.ix_(free, free)]
    if D is not None:
        Cf = Cf + D[np.ix_(free, free)]
    m = free.size
    Minv = np.linalg.inv(Mf)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Minv @ Kf, -Minv @ Cf]])
    lam, V = np.linalg.eig(A)
    order = np.lexsort((lam.real, np.abs(lam.imag)))
    lam, V = lam[order], V[:m, order]
    X = np.zeros((n, lam.size), dtype=complex)
    X[free] = V
    return lam, X
