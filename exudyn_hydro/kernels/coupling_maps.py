"""The maps between a rotor's coordinates and one journal film, and the journal's solid contact.

A journal coupling (elements._coupling) sees its local coordinates q[dofs] through a
constant matrix A (4 x n_local): the film's relative kinematics are
(ex, ey, phi_x, phi_y) = A q[dofs] and (vx, vy, wx, wy) = A q_t[dofs] (m, rad, m/s,
rad/s); by virtual work the generalised forces are f = B (Fx, Fy, Mx, My, T_journal,
T_bore) with B = [A^T, e_spin_journal, e_spin_bore] (N, N m). Each is one numba call per
force evaluation, in place of the four to six numpy calls on 4- to 11-element arrays that
took ~10 us of the interpreter's time per film and call.

Solid contact of the journal on its bore edges (C1 penalty: a kinked one stalls Newton):
the journal axis is tested at the two film edges z = -+L/2, where its centre sits at
(ex + z phi_y, ey - z phi_x); each edge carries half the stiffness k (N/m) against the
penetration |e(z)| - (c - onset delta), with the penalty
0 for d <= 0, k d^2 / (2 delta) for 0 < d < delta, k (d - delta / 2) beyond. A force F at
axial position z gives the moments (Mx, My) = (-z Fy, z Fx).
"""
import math

from .._jit import jit

#: Spin index meaning "the journal spins at the rotor's prescribed speed".
SPIN_ROTOR = -2


@jit
def smooth_penalty(d, k, delta):
    """C1 penalty force (N) and its slope (N/m) for a penetration d (m); see the module
    docstring."""
    if d <= 0.0:
        return 0.0, 0.0
    if d < delta:
        return 0.5 * k * d * d / delta, k * d / delta
    return k * (d - 0.5 * delta), k


@jit
def edge_contact(kin, f, clearance, half_length, k, delta, onset):
    """Add the solid-contact loads on the journal to f[0:4] (Fx, Fy, Mx, My; N, N m).

    kin: the film kinematics (ex, ey, phi_x, phi_y first; m, rad); clearance, half_length
    (m); k: contact stiffness (N/m); delta: smoothing length (m); the penalty starts
    ``onset`` smoothing lengths inside the clearance."""
    ex = kin[0]
    ey = kin[1]
    px = kin[2]
    py = kin[3]
    r_contact = clearance - onset * delta
    # |e(z)| <= |x| + |y| at both edges: most calls are far from contact
    if abs(ex) + abs(ey) + half_length * (abs(px) + abs(py)) <= r_contact:
        return
    for side in range(2):
        z = -half_length if side == 0 else half_length
        x = ex + z * py
        y = ey - z * px
        r = math.hypot(x, y)
        if r <= r_contact:
            continue
        fn, _ = smooth_penalty(r - r_contact, 0.5 * k, delta)
        fx = -fn * x / r
        fy = -fn * y / r
        f[0] += fx
        f[1] += fy
        f[2] -= z * fy
        f[3] += z * fx


@jit
def journal_kinematics(q, q_t, dofs, A, omega, spin_journal, spin_bore, kin):
    """Film kinematics kin (11, journal_gap's layout) from the coordinates q, q_t (m, rad,
    m/s, rad/s) at the local dofs: positions and rates by A; the journal's spin
    kin[8] = omega (rad/s) if spin_journal == SPIN_ROTOR, the rate of local dof
    spin_journal if >= 0, else 0; the bore's spin rate and angle kin[9], kin[10] from
    local dof spin_bore if >= 0, else 0."""
    n = dofs.shape[0]
    for r in range(4):
        s = 0.0
        v = 0.0
        for c in range(n):
            d = dofs[c]
            a = A[r, c]
            s += a * q[d]
            v += a * q_t[d]
        kin[r] = s
        kin[4 + r] = v
    if spin_journal == SPIN_ROTOR:
        kin[8] = omega
    elif spin_journal >= 0:
        kin[8] = q_t[dofs[spin_journal]]
    else:
        kin[8] = 0.0
    if spin_bore >= 0:
        kin[9] = q_t[dofs[spin_bore]]
        kin[10] = q[dofs[spin_bore]]
    else:
        kin[9] = 0.0
        kin[10] = 0.0


@jit
def journal_generalized_loads(out, B, kin, clearance, half_length, k, delta, onset, frel,
                              f):
    """frel <- the film loads out[0:6] (Fx, Fy, Mx, My, T_journal, T_bore) plus the edge
    contact (k > 0, see edge_contact); f <- B frel, the generalised forces on the local
    dofs (N, N m)."""
    for r in range(6):
        frel[r] = out[r]
    if k > 0.0:
        edge_contact(kin, frel, clearance, half_length, k, delta, onset)
    n = f.shape[0]
    for c in range(n):
        s = 0.0
        for r in range(6):
            s += B[c, r] * frel[r]
        f[c] = s


@jit
def journal_loads_into(out, B, kin, clearance, half_length, k, delta, onset, frel, f,
                       dofs, f_rotor):
    """journal_generalized_loads, and f added into the rotor's force vector at the
    coupling's dofs (f_rotor[dofs[c]] += f[c], N, N m): a base evaluation's loads in one
    call (elements._coupling, ``add_into``)."""
    journal_generalized_loads(out, B, kin, clearance, half_length, k, delta, onset, frel, f)
    add_at(f_rotor, dofs, f)


@jit
def thrust_kinematics(q, q_t, dofs, omega, kin):
    """Runner kinematics kin (7: uz, tilt_x, tilt_y, their rates, omega) of a thrust
    coupling from the coordinates q, q_t at its three local dofs (uz, phi_x, phi_y; m,
    rad, m/s, rad/s) and the rotor speed omega (rad/s)."""
    for r in range(3):
        kin[r] = q[dofs[r]]
        kin[3 + r] = q_t[dofs[r]]
    kin[6] = omega


@jit
def nearer_to_base(kin, base, acc, acc_prev, w, scale):
    """True if kin lies nearer base than the accepted kinematics extrapolated linearly,
    acc + w (acc - acc_prev), in the largest entry difference divided by ``scale``
    (each entry's unit)."""
    d_base = 0.0
    d_ext = 0.0
    for k in range(kin.shape[0]):
        x = kin[k]
        sc = scale[k]
        d = abs(x - base[k]) / sc
        d_base = d if d > d_base else d_base
        a = acc[k]
        d = abs(x - (a + w * (a - acc_prev[k]))) / sc
        d_ext = d if d > d_ext else d_ext
    return d_base < d_ext


@jit
def journal_kin_scale(kin, clearance, half_length, scale):
    """Units of a journal film's kinematics (nearer_to_base): gap offsets by the clearance,
    tilts by clearance / half length, rates by the larger of the Couette surface speed
    (times the clearance) and the squeeze rate, spins by their sum, the bore angle by
    2 pi (m, rad, m/s, rad/s)."""
    c = clearance
    hl = half_length
    w = abs(kin[8]) + abs(kin[9])
    w = w if w > 1.0 else 1.0
    v = c * w
    t = math.hypot(kin[4], kin[5])
    v = t if t > v else v
    t = hl * math.hypot(kin[6], kin[7])
    v = t if t > v else v
    scale[0] = c
    scale[1] = c
    scale[2] = c / hl
    scale[3] = c / hl
    scale[4] = v
    scale[5] = v
    scale[6] = v / hl
    scale[7] = v / hl
    scale[8] = w
    scale[9] = w
    scale[10] = 2.0 * math.pi


@jit
def thrust_kin_scale(kin, total_clearance, radius, scale):
    """Units of a thrust runner's kinematics (nearer_to_base): the axial offset by the
    total clearance s, tilts by s / r, rates by the larger of s omega and the squeeze
    rate, the speed by itself (m, rad, m/s, rad/s)."""
    s = total_clearance
    r = radius
    w = abs(kin[6])
    w = w if w > 1.0 else 1.0
    v = s * w
    t = abs(kin[3])
    v = t if t > v else v
    t = r * math.hypot(kin[4], kin[5])
    v = t if t > v else v
    scale[0] = s
    scale[1] = s / r
    scale[2] = s / r
    scale[3] = v
    scale[4] = v / r
    scale[5] = v / r
    scale[6] = w


@jit
def journal_nearer(kin, base, acc, acc_prev, w, clearance, half_length, scale):
    """nearer_to_base in the units of journal_kin_scale (into the scratch ``scale``): one
    call per chained solve instead of two."""
    journal_kin_scale(kin, clearance, half_length, scale)
    return nearer_to_base(kin, base, acc, acc_prev, w, scale)


@jit
def thrust_nearer(kin, base, acc, acc_prev, w, total_clearance, radius, scale):
    """nearer_to_base in the units of thrust_kin_scale (into the scratch ``scale``)."""
    thrust_kin_scale(kin, total_clearance, radius, scale)
    return nearer_to_base(kin, base, acc, acc_prev, w, scale)


@jit
def add_at(f, dofs, values):
    """f[dofs[k]] += values[k], a dof listed twice adding both (as np.add.at): a hook's
    generalised forces into the rotor's force vector (N, N m) in one call instead of
    numpy's indexed update."""
    for k in range(dofs.shape[0]):
        f[dofs[k]] += values[k]


@jit
def difference_column(fp, f0, h, D, col):
    """D[:, col] <- (fp - f0) / h: a finite-difference column of a coupling's Jacobian
    (the loads' units per unit of the kinematics entry; h its step, or 2 h with f0 the
    loads at -h for a central difference)."""
    for r in range(fp.shape[0]):
        D[r, col] = (fp[r] - f0[r]) / h


@jit
def add_local_jacobian(J, dofs, dfq, dfv, a, b):
    """J[dofs[r], dofs[c]] -= a dfq[r, c] + b dfv[r, c]: a hook's local Jacobian into the
    rotor's (Exudyn's factors a = fODE2, b = fODE2_t), a dof listed twice adding up (as
    the forces, add_at)."""
    n = dofs.shape[0]
    for r in range(n):
        dr = dofs[r]
        for c in range(n):
            J[dr, dofs[c]] -= a * dfq[r, c] + b * dfv[r, c]
