"""Flag vocabularies, tolerances and iteration limits, each with its reason."""
from enum import IntEnum


class Cavitation(IntEnum):
    """Cavitation models; the integer codes are what the kernels see."""

    #: Full Sommerfeld: sub-ambient (even negative absolute) pressures are kept.
    NONE = 0
    #: Guembel / Half-Sommerfeld: full-film solution, pressures below p_cav left out of the loads.
    HALF_SOMMERFELD = 1
    #: Swift-Stieber (Reynolds) condition p >= p_cav as a complementarity problem.
    REYNOLDS = 2
    #: The paper's mass-conserving two-phase (dissolved/undissolved gas) model, eqs. (19)-(22).
    TWO_PHASE = 3
    #: Jakobsson-Floberg-Olsson / Elrod-Adams p-theta mass-conserving model.
    JFO = 4


_NAMES = {
    "none": Cavitation.NONE,
    "full-sommerfeld": Cavitation.NONE,
    "sommerfeld": Cavitation.NONE,
    "half-sommerfeld": Cavitation.HALF_SOMMERFELD,
    "gumbel": Cavitation.HALF_SOMMERFELD,
    "reynolds": Cavitation.REYNOLDS,
    "swift-stieber": Cavitation.REYNOLDS,
    "two-phase": Cavitation.TWO_PHASE,
    "jfo": Cavitation.JFO,
    "elrod-adams": Cavitation.JFO,
}

CAVITATION_MODELS = ("none", "half-sommerfeld", "reynolds", "two-phase", "jfo")


def cavitation_code(name):
    """Return the kernel code of a cavitation model given by name (case-insensitive)."""
    if isinstance(name, Cavitation):
        return int(name)
    key = str(name).strip().lower().replace("_", "-")
    if key not in _NAMES:
        raise ValueError(
            f"cavitation={name!r} is not a known model; valid: {', '.join(CAVITATION_MODELS)}"
        )
    return int(_NAMES[key])


#: Default relative convergence tolerance on the pressure update (relative to the pressure
#: span of the field). 1e-9 keeps the film force smooth enough for Newton's finite-difference
#: Jacobians inside an implicit step and mass balances at 1e-7 relative or better.
TOL_DEFAULT = 1e-9
#: Iteration limit of the film solvers. A warm-started solve needs tens; a cold start on a
#: 128x32 grid a few hundred.
MAX_ITER_DEFAULT = 5000
#: Relaxation of line sweeps for the full-film (linear) problem. With the multigrid
#: correction plain Gauss-Seidel (1.0) is best: 9-10 warm iterations on 64x16, 16-17 at 1.5.
OMEGA_FULL_FILM = 1.0
#: Over-relaxation of the non-linear two-phase line-Newton sweeps: the fraction F(p) has a
#: kink at the saturation pressure; a full Newton line step (1.0) oscillates between the
#: full-film and the degassed branch there with lexicographic sweeps, 0.7 converged in
#: every case tried. With the zebra sweeps 0.8 saves one warm iteration on 64x16 journal
#: films (6 -> 5) and ~13 % of the cold-start iterations of the thrust segment. Since a
#: Newton step from the filled side stops at the saturation pressure
#: (reynolds.KINK_EPS) the full step converges best (measured with that stop alone):
#: warm-started 64x16, orbit step
#: 0.06 / 0.126 rad, tol 1e-7: 0.8: 8.6 / 12.1, 0.9: 7.7 / 10.9, 1.0: 7.3 / 10.1, 1.1:
#: 7.7 / 10.6 iterations; cold starts 0.8 -> 1.0: journal 128x32 114-123 -> 86-99, Hao
#: thrust segment 463-585 -> 361-462, 64x16 journal about equal.
OMEGA_TWO_PHASE = 1.0
#: Over-relaxation of point complementarity sweeps (Reynolds, JFO).
OMEGA_POINT = 1.6
#: Film thickness floor as a fraction of the nominal clearance: where the surfaces touch,
#: the film is limited to this thickness and contact is reported (never a division by zero).
H_FLOOR_FRACTION = 1e-3
