"""The turned cosine and sine of :mod:`vdlab.integrate.small_angle` against the library's."""

import math

import numpy as np
import pytest

from vdlab.integrate.small_angle import SMALL_ANGLE, small_cos_sin, turned_cos_sin

ROUNDING = 4e-16
"""[-]: the polynomial's truncation is below 1e-17 at SMALL_ANGLE; what is left is the
rounding of a dozen multiply-adds on values of magnitude <= 1 (a few units of 2^-53)."""


@pytest.mark.parametrize("increment", np.linspace(-SMALL_ANGLE, SMALL_ANGLE, 41))
def test_the_polynomials_are_the_cosine_and_sine_to_rounding(increment):
    cos_d, sin_d = small_cos_sin(increment)
    assert abs(cos_d - math.cos(increment)) <= ROUNDING
    assert abs(sin_d - math.sin(increment)) <= ROUNDING


@pytest.mark.parametrize("start", [0.0, 0.7, -2.9, 123.4])
@pytest.mark.parametrize("increment", [0.0, 1e-4, -0.05, 0.199, -0.2, 0.21, 1.5, -40.0])
def test_a_turned_heading_is_its_cosine_and_sine(start, increment):
    angle = start + increment
    cos_psi, sin_psi = turned_cos_sin(math.cos(start), math.sin(start), start, angle)
    # Two products of the rounded start values: one more rounding than the library's.
    assert abs(cos_psi - math.cos(angle)) <= 2 * ROUNDING
    assert abs(sin_psi - math.sin(angle)) <= 2 * ROUNDING
    assert cos_psi**2 + sin_psi**2 == pytest.approx(1.0, abs=4 * ROUNDING)
