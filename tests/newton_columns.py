"""Shared by the tests of Newton's direction columns (``_coupling.NEWTON_DIRECTION_DIFFERENCES``):
a coupling's Jacobian with separate columns and as Newton's own request, and their film
solves."""
from exudyn_hydro.elements import _coupling as CP


def both_jacobians(mbs, model, c, t, q, v, lam):
    """Inside ``held_differences``, after a residual evaluation each: the separate
    columns (Jq, Jv) and the columns of a Newton request at ``model.newton_rate`` = lam
    (Cq, Cv), with the film solves each took: (Jq, Jv, Cq, Cv, n_separate, n_newton)."""
    with CP.held_differences(mbs):
        c.force(t, q, v)
        n0 = c.n_solves
        _, Jq, Jv = c.jacobian(t, q, v)
        n_sep = c.n_solves - n0
        c.force(t, q, v)
        n0 = c.n_solves
        model.newton_rate = lam
        try:
            _, Cq, Cv = c.jacobian(t, q, v)
        finally:
            model.newton_rate = None
        n = c.n_solves - n0
    return Jq, Jv, Cq, Cv, n_sep, n
