"""Cosine and sine of a heading near a known one, without a library call per angle.

A kernel that needs ``cos psi`` and ``sin psi`` at several nearby angles (the stages or
quadrature nodes of one step) takes one exact pair at the step's start and turns it by
each small increment ``d`` with the angle-addition formulas, ``cos d`` and ``sin d`` from
their Taylor polynomials: a few multiply-adds instead of two transcendental calls.
"""

from __future__ import annotations

import math

from numba import njit

SMALL_ANGLE = 0.2
"""Largest increment [rad] for :func:`small_cos_sin`: the first terms left out,
``d^12 / 12!`` and ``d^13 / 13!``, are below 1e-17 there (rounding dominates)."""


@njit(cache=True, inline="always")
def small_cos_sin(d):
    """``(cos d, sin d)`` by their Taylor polynomials to ``d^11`` (``|d| <= SMALL_ANGLE``)."""
    d2 = d * d
    cos_d = 1.0 + d2 * (
        -1.0 / 2.0 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0 - d2 / 3628800.0)))
    )
    sin_d = d * (
        1.0
        + d2
        * (
            -1.0 / 6.0
            + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0 - d2 / 39916800.0)))
        )
    )
    return cos_d, sin_d


@njit(cache=True, inline="always")
def turned_cos_sin(cos_start, sin_start, start, angle):
    """``(cos angle, sin angle)`` from those of ``start`` [rad]: by the small increment
    where ``|angle - start| <= SMALL_ANGLE``, else by ``math.cos`` and ``math.sin``."""
    d = angle - start
    if abs(d) > SMALL_ANGLE:
        return math.cos(angle), math.sin(angle)
    cos_d, sin_d = small_cos_sin(d)
    return cos_start * cos_d - sin_start * sin_d, sin_start * cos_d + cos_start * sin_d
