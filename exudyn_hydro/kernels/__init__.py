"""Numba kernels: float64 arrays and scalars in SI units, one module per equation.

Kernels import neither exudyn nor matplotlib, allocate nothing in the per-call path and
never see Python objects.
"""
