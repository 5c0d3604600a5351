"""Input checks shared by the user-facing classes: a ValueError that names the parameter."""
import numpy as np


def check_number(name, v, unit, lo=None, strict=False):
    """Require a finite real ``v`` (>= lo, or > lo if ``strict``); else a ValueError naming it."""
    ok = (isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
          and bool(np.isfinite(v)))
    if ok and lo is not None:
        ok = v > lo if strict else v >= lo
    if not ok:
        rel = "" if lo is None else (f" > {lo}" if strict else f" >= {lo}")
        raise ValueError(f"{name} must be a finite number{rel} {unit}, got {v!r}")


def check_positive(name, v, unit):
    """Require a finite number > 0 (in ``unit``)."""
    check_number(name, v, unit, lo=0, strict=True)


def check_open_unit(name, v):
    """Require a number in the open interval (0, 1), e.g. a relative tolerance."""
    ok = (isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
          and 0.0 < v < 1.0)
    if not ok:
        raise ValueError(f"{name} must be a number in (0, 1), got {v!r}")


def check_integer(name, v, lo):
    """Require an integer >= lo (not a bool)."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ValueError(f"{name} must be an integer >= {lo}, got {v!r}")
