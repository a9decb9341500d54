"""Exact stepping of linear time-invariant systems: ``z <- expm(M h) z``.

A linear model driven by an input that an autonomous linear "exosystem" generates (a
constant, a harmonic oscillator, a ramp) is, with the exosystem's state appended, one
autonomous system ``dz/dt = M z``. Its exact step is ``z(t + h) = expm(M h) z(t)``:
exact up to rounding for any step length, so the steps need only be as fine as the
outputs that are not linear in ``z`` (the cornering lab's global position) require.

* :func:`matrix_exponential` — ``expm`` by scaling and squaring a Taylor series [16];
* :func:`augmented_exponentials` — the transition matrices of several step lengths;
* :func:`apply_transition` — one step ``out = phi z`` inside compiled loops;
* :func:`gauss_legendre_rule` — quadrature nodes to integrate outputs of the exactly
  known state over a step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

TAYLOR_DEGREE = 13
"""Degree of the Taylor series in :func:`matrix_exponential` (truncation < 1e-19)."""

SCALED_NORM = 0.25
"""1-norm the matrix is scaled down to before the series is summed [-]."""


def matrix_exponential(matrix) -> np.ndarray:
    """``expm(matrix)`` of a small matrix by scaling and squaring a Taylor series.

    The matrix is scaled by ``2^-s`` until its 1-norm is <= 1/4, the series is summed to
    degree 13 (truncation error below ``0.25^14 / 14! ~ 4e-20`` relative), and the
    result is squared ``s`` times ([16], section 2). For the steps used here (norm of
    ``M h`` of order 1) ``s <= 2`` and the result is exact to a few units of rounding;
    the tests compare it with scipy's Pade-based ``scipy.linalg.expm``.

    Parameters
    ----------
    matrix : (n, n) array
        ``M h`` [-].

    Returns
    -------
    (n, n) numpy.ndarray
    """
    matrix = np.asarray(matrix, dtype=float)
    norm = float(np.abs(matrix).sum(axis=0).max()) if matrix.size else 0.0
    squarings = max(0, math.ceil(math.log2(norm / SCALED_NORM))) if norm > SCALED_NORM else 0
    scaled = matrix / 2.0**squarings
    result = np.eye(matrix.shape[0])
    term = np.eye(matrix.shape[0])
    for degree in range(1, TAYLOR_DEGREE + 1):
        term = term @ scaled / degree
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def augmented_exponentials(matrix, lengths):
    """``expm(matrix * h)`` for every ``h`` in ``lengths`` (:func:`matrix_exponential`).

    Parameters
    ----------
    matrix : (n, n) array
        System matrix of ``dz/dt = M z`` [1/s].
    lengths : array
        Step lengths [s].

    Returns
    -------
    (len(lengths), n, n) numpy.ndarray [-]
    """
    matrix = np.asarray(matrix, dtype=float)
    lengths = np.atleast_1d(np.asarray(lengths, dtype=float))
    out = np.empty((lengths.size, *matrix.shape))
    for index, length in enumerate(lengths):
        out[index] = matrix_exponential(length * matrix)
    return out


@njit(cache=True, inline="always")
def apply_transition(phi, z, out):
    """``out = phi @ z`` for a small square ``phi`` (one exact step), in compiled loops."""
    n = z.shape[0]
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += phi[i, j] * z[j]
        out[i] = total


def gauss_legendre_rule(count: int):
    """Gauss-Legendre nodes on ``[0, 1]`` and weights summing to 1.

    Exact for polynomials of degree ``2 count - 1``.
    """
    nodes, weights = np.polynomial.legendre.leggauss(count)
    return 0.5 * (nodes + 1.0), 0.5 * weights
