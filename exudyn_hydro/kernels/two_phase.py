"""Two-phase (dissolved / undissolved gas) lubricant fraction, paper eqs. (19)-(21).

    F(p, T) = p / ((r0 + alpha_B) p0 T/T0 + (1 - alpha_B) p),     capped at F <= 1

p absolute pressure (Pa), T temperature (K), p0 (Pa) and T0 (K) the reference state with
bubble content r0. Above the saturation pressure p_sat = (r0 + alpha_B) p0 (T/T0) / alpha_B
the bubble content of eq. (19) would become negative: all gas is dissolved and F = 1.
The pressure-related fraction F_D = F/p of eq. (21) is what multiplies p in eq. (22).
"""
from .._jit import jit


@jit
def fraction(p, T, r0, alpha_b, p0, T0):
    """Lubricant fraction F (-) at absolute pressure p (Pa) and temperature T (K)."""
    if p <= 0.0:
        return 0.0
    a = (r0 + alpha_b) * p0 * T / T0
    F = p / (a + (1.0 - alpha_b) * p)
    return F if F < 1.0 else 1.0


@jit
def saturation_pressure(T, r0, alpha_b, p0, T0):
    """p_sat (Pa) at temperature T (K): the lowest absolute pressure with F = 1 (alpha_b > 0)."""
    return (r0 + alpha_b) * p0 * T / (T0 * alpha_b)


@jit
def fraction_and_slope(p, T, r0, alpha_b, p0, T0):
    """F(p, T) (-) and dF/dp (1/Pa); the slope is 0 where F is capped at 1."""
    aT0 = (r0 + alpha_b) * p0 * T      # a T0 (Pa K), a = aT0 / T0
    if p <= 0.0:
        # one-sided slope at p = 0 keeps Newton moving out of a fully degassed cell
        return 0.0, 1.0 / (aT0 / T0)
    # at or above the saturation pressure (alpha_B p >= a, multiplied out by T0): all gas
    # dissolved -- tested first, without the two divisions, for the filled cells that
    # most sweeps and updates visit
    if alpha_b * p * T0 >= aT0:
        return 1.0, 0.0
    a = aT0 / T0
    d = a + (1.0 - alpha_b) * p
    F = p / d
    if F >= 1.0:
        return 1.0, 0.0
    return F, a / (d * d)
