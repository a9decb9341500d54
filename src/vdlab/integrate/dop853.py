"""Adaptive DOP853 in numba, generic over the model: one kernel for every lab.

The 8th-order Dormand-Prince method with its embedded 5th/3rd-order error estimate and
7th-order dense output [8] (section II.10), with the step-size control of Hairer's
code as scipy's ``solve_ivp(method="DOP853")`` implements it [28] (the tests compare the
two step for step). The coefficients are vendored in :mod:`vdlab.integrate.dop853_coefficients`.

How a model uses it
-------------------
1. Its parameters travel in a :func:`collections.namedtuple` instance, the *system*
   (scalars, tuples, arrays: whatever its right-hand side reads).
2. It registers the right-hand side for that namedtuple class on the stub :func:`rhs`
   with ``numba.extending.overload(rhs, inline="always")``: ``rhs(system, t, y, dydt)``
   writes ``dy/dt`` at ``(t, y)`` into the array ``dydt``. numba picks the overload by the
   system's type when it compiles, so the right-hand side is inlined into the stage loop
   (no call per evaluation) and the compiled code can be cached.
3. Its own ``@njit(cache=True)`` entry point calls :func:`advance` (which is compiled
   into it, specialised for that system).

Why not pass the right-hand side as a function value: numba cannot cache a function
that receives a jitted function as an argument, nor a closure over one (measured: it
recompiles, ~7 s, at every start), and first-class function objects are called through
a pointer, never inlined (100-180 ns per call measured, against ~20-50 ns inlined).

A model with a driver in the loop (steer depending on the state) or another tyre kind
only changes its system and its overload; the kernel stays as it is.

:func:`advance` is resumable: it integrates until the samples up to ``sample_stop`` are
written, the step budget of the call is spent, or the run ends, and keeps its state in
two small arrays (``carry``, ``counters``) so that the caller can process the samples
written so far (while they are in the cache) and report progress between calls.
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple

import numpy as np
from numba import njit

from vdlab.integrate import dop853_coefficients as coefficients

SAFETY = 0.9
"""Safety factor of the step-size control: the next step aims at 0.9 of the step that
would meet the tolerance exactly [8] (II.4, eq. (4.13))."""

MIN_FACTOR = 0.2
"""Smallest factor a step may shrink by after a rejection [-]."""

MAX_FACTOR = 10.0
"""Largest factor a step may grow by after an accepted step [-]."""

ERROR_EXPONENT = -1.0 / (coefficients.ERROR_ESTIMATOR_ORDER + 1.0)
"""Exponent of the error norm in the step-size factor, ``-1/8`` [-]."""

THIRD_ORDER_WEIGHT = 0.01
"""Weight of the 3rd-order estimate in DOP853's combined error norm [8] (II.10)."""

MIN_STEP_SPACINGS = 10.0
"""A step shorter than this many float spacings of ``t`` is a step-size collapse [-]."""

LANDING_TOLERANCE = 1e-12
"""A step ending within this fraction of itself before a stop lands on the stop [-]."""

STARTING, RUNNING = 3, 2
"""Statuses between calls: not started yet; started, more to do."""

FINISHED = 0
"""Status: the last stop was reached."""

LEFT_BOUNDS = 1
"""Status: a state left its bound (``|y_i| >= bounds[i]``), e.g. a model's divergence."""

STEP_COLLAPSE = -1
"""Status: the step size fell below :data:`MIN_STEP_SPACINGS` float spacings of ``t``."""

STEP_LIMIT = -2
"""Status: the step ceiling (accepted + rejected steps) was reached."""

NON_FINITE = -3
"""Status: the right-hand side returned NaN or infinity at an accepted state."""

STATUS_NAMES = {
    FINISHED: "finished",
    LEFT_BOUNDS: "left bounds",
    STEP_COLLAPSE: "step-size collapse",
    STEP_LIMIT: "step limit",
    NON_FINITE: "non-finite derivative",
    RUNNING: "running",
    STARTING: "starting",
}
"""Readable name of each status code."""

NEXT_STOP, NEXT_SAMPLE, STATUS, ACCEPTED, REJECTED, EVALUATIONS = range(6)
"""Indices of the ``counters`` array: next stop, samples written, status, accepted and
rejected steps, right-hand-side evaluations."""

COUNTER_SIZE = 6

TIME, STEP = 0, 1
"""Indices of the ``carry`` array: time ``t`` [s], proposed step ``|h|`` [s]; then the
state (``n``) and its derivative (``n``)."""

Dop853Tableau = namedtuple("Dop853Tableau", ["a", "c", "e3", "e5", "d"])
"""The coefficients as the kernel takes them (``a`` and ``c`` of all 16 stages)."""

Dop853Settings = namedtuple(
    "Dop853Settings", ["rtol", "atol", "max_step", "first_step", "max_steps", "steps_per_call"]
)
"""Tolerances [-, state units], longest and first step [s], step ceiling of the run and
step budget of one call [-]."""


@functools.cache
def tableau() -> Dop853Tableau:
    """The vendored coefficients, contiguous, as :class:`Dop853Tableau`."""
    return Dop853Tableau(
        np.ascontiguousarray(coefficients.A),
        np.ascontiguousarray(coefficients.C),
        np.ascontiguousarray(coefficients.E3),
        np.ascontiguousarray(coefficients.E5),
        np.ascontiguousarray(coefficients.D),
    )


def new_carry(state_size: int) -> np.ndarray:
    """The float array the kernel keeps between calls: ``t``, ``|h|``, state, derivative."""
    return np.zeros(2 + 2 * state_size)


def new_counters() -> np.ndarray:
    """The int64 array of counts and status, set to :data:`STARTING`."""
    counters = np.zeros(COUNTER_SIZE, dtype=np.int64)
    counters[STATUS] = STARTING
    return counters


def rhs(system, t, y, dydt):
    """``dy/dt`` of ``system`` at ``(t, y)``, written into ``dydt``.

    A stub for compiled code: each model registers a numba overload of it for its system
    type (see the module docstring). Called from Python it has no meaning.
    """
    raise NotImplementedError("rhs is implemented by numba overloads of each model")


@njit
def _stages(system, t, h, y, k, a, c, first, stop, work, rates):
    """Stages ``first .. stop - 1``: ``k[s] = f(t + c_s h, y + h sum_q a_sq k_q)``.

    The one stage loop of the method: the step's stages (1..12, the last one the FSAL
    stage at ``y_new``, left in ``work``) and the dense output's (13..15).
    """
    n = y.shape[0]
    for s in range(first, stop):
        for i in range(n):
            total = 0.0
            for q in range(s):
                total += a[s, q] * k[q, i]
            work[i] = y[i] + h * total
        rhs(system, t + c[s] * h, work, rates)
        for i in range(n):
            k[s, i] = rates[i]


@njit
def _error_norm(k, h, y, y_new, e3, e5, rtol, atol):
    """DOP853's error norm of a step (scipy's ``DOP853._estimate_error_norm``)."""
    n = y.shape[0]
    err5 = 0.0
    err3 = 0.0
    for i in range(n):
        scale = atol + max(abs(y[i]), abs(y_new[i])) * rtol
        sum5 = 0.0
        sum3 = 0.0
        for q in range(e5.shape[0]):
            sum5 += e5[q] * k[q, i]
            sum3 += e3[q] * k[q, i]
        err5 += (sum5 / scale) ** 2
        err3 += (sum3 / scale) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / math.sqrt((err5 + THIRD_ORDER_WEIGHT * err3) * n)


@njit
def _write_samples(out, out_row, times, first, stop, t, h, y, f):
    """The dense output (degree-7 polynomial, Horner form) at samples ``first .. stop-1``."""
    n = y.shape[0]
    inverse_h = 1.0 / h
    for i in range(n):
        f0, f1, f2, f3 = f[0, i], f[1, i], f[2, i], f[3, i]
        f4, f5, f6, start = f[4, i], f[5, i], f[6, i], y[i]
        row = out[out_row + i]
        for q in range(first, stop):  # contiguous: the compiler can vectorise it
            x = (times[q] - t) * inverse_h
            x1 = 1.0 - x
            # scipy's Dop853DenseOutput: the factors x and 1 - x alternate.
            value = (((((f6 * x + f5) * x1 + f4) * x + f3) * x1 + f2) * x + f1) * x1 + f0
            row[q] = start + value * x


@njit
def _finite_stages(k, count):
    """Whether the first ``count`` stage derivatives are all finite (an overflowing error
    estimate with finite derivatives is the step's fault, not the model's)."""
    for s in range(count):
        for i in range(k.shape[1]):
            if not math.isfinite(k[s, i]):
                return False
    return True


@njit(inline="always")
def float_spacing(t):
    """The distance from ``t`` to the next larger float, ``nextafter(t, inf) - t``, for
    ``t >= 0`` (the smallest subnormal at 0) [s]."""
    if t == 0.0:
        return 5e-324
    _, exponent = math.frexp(t)
    return math.ldexp(1.0, exponent - 53)


@njit(inline="always")
def _stop(out, out_row, n, first_sample, counters, status):
    """End the run with ``status``; the samples from ``first_sample`` on become NaN."""
    for i in range(n):
        for q in range(first_sample, out.shape[1]):
            out[out_row + i, q] = np.nan
    counters[NEXT_SAMPLE] = first_sample
    counters[STATUS] = status
    return first_sample


@njit(error_model="numpy")
def advance(
    system, y0, times, stops, out, out_row, sample_stop, carry, counters, tab, settings, bounds
):
    """Integrate ``system`` from ``y0`` at ``t = 0`` and write its dense output at ``times``.

    Parameters
    ----------
    system : namedtuple
        The model, with an overload of :func:`rhs`.
    y0 : (n,) array
        State at ``t = 0`` (read on the first call only).
    times : array [s]
        Output instants, increasing, from 0.
    stops : array [s]
        Instants the steps land on (an input's kinks), increasing; the last ends the run.
    out : 2-D array
        Rows ``out_row .. out_row + n - 1`` receive the state at ``times``.
    sample_stop : int
        Return once every sample before this index is written.
    carry, counters : arrays
        :func:`new_carry` and :func:`new_counters`; updated in place.
    tab : Dop853Tableau
    settings : Dop853Settings
    bounds : (n,) array
        The run stops with :data:`LEFT_BOUNDS` when ``|y_i| >= bounds[i]`` (``inf``: none).

    Returns
    -------
    int
        Samples written so far. ``counters[STATUS]`` is :data:`RUNNING` (call again),
        :data:`FINISHED` or a stop code; the samples after a stop are NaN.
    """
    n = y0.shape[0]
    a, c, e3, e5, d = tab.a, tab.c, tab.e3, tab.e5, tab.d
    rtol, atol, max_step = settings.rtol, settings.atol, settings.max_step
    stages = e5.shape[0] - 1
    extended = a.shape[0]
    count = times.shape[0]
    k = np.zeros((extended, n))
    f = np.zeros((d.shape[0] + 3, n))
    y = np.zeros(n)
    y_new = np.zeros(n)
    work = np.zeros(n)
    rates = np.zeros(n)
    if counters[STATUS] == STARTING:
        for i in range(n):
            y[i] = y0[i]
        t = 0.0
        h_abs = settings.first_step
        stop, j = 0, 0
        rhs(system, t, y, rates)
        counters[EVALUATIONS] += 1
        for i in range(n):
            k[0, i] = rates[i]
            if not math.isfinite(rates[i]):
                return _stop(out, out_row, n, 0, counters, NON_FINITE)
        while j < count and times[j] <= 0.0:  # the initial state is a sample
            for i in range(n):
                out[out_row + i, j] = y[i]
            j += 1
    else:  # resume where the previous call stopped
        t, h_abs = carry[TIME], carry[STEP]
        for i in range(n):
            y[i] = carry[2 + i]
            k[0, i] = carry[2 + n + i]
        stop, j = counters[NEXT_STOP], counters[NEXT_SAMPLE]
    counters[STATUS] = RUNNING
    steps_this_call = 0
    while stop < stops.shape[0] and j < sample_stop:
        if steps_this_call >= settings.steps_per_call:
            break
        target = stops[stop]
        min_step = MIN_STEP_SPACINGS * float_spacing(t)
        h_abs = min(max(h_abs, min_step), max_step)
        rejected = False
        finite = True
        while True:
            if counters[ACCEPTED] + counters[REJECTED] >= settings.max_steps:
                return _stop(out, out_row, n, j, counters, STEP_LIMIT)
            if h_abs < min_step:  # non-finite derivatives: the model, not the step size
                return _stop(out, out_row, n, j, counters, STEP_COLLAPSE if finite else NON_FINITE)
            h = h_abs
            landing = t + h >= target - LANDING_TOLERANCE * h
            if landing:
                h = target - t
            # np.int64(1), not the literal 1: numba specialises a callee on a literal
            # argument, and this call and the dense output's below would then compile two
            # copies of the stage loop, each with the model's right-hand side inlined.
            _stages(system, t, h, y, k, a, c, np.int64(1), stages + 1, work, rates)
            counters[EVALUATIONS] += stages
            for i in range(n):
                y_new[i] = work[i]
            error = _error_norm(k, h, y, y_new, e3, e5, rtol, atol)
            if error < 1.0:
                if error == 0.0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error**ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                if landing and not rejected:
                    # A step cut short to land on a stop says nothing against the
                    # longer step proposed before: keep it if it is the longer one.
                    h_abs = max(h_abs, h * factor)
                else:
                    h_abs = h * factor
                counters[ACCEPTED] += 1
                break
            if not math.isfinite(error):  # NaN or overflow in the stages: shrink hard
                factor = MIN_FACTOR
                finite = _finite_stages(k, stages + 1)
            else:
                factor = max(MIN_FACTOR, SAFETY * error**ERROR_EXPONENT)
            h_abs = h * factor
            rejected = True
            counters[REJECTED] += 1
        steps_this_call += 1
        t_new = target if landing else t + h
        for i in range(n):
            if math.isnan(y_new[i]) or math.isnan(k[stages, i]):
                return _stop(out, out_row, n, j, counters, NON_FINITE)
            if not abs(y_new[i]) < bounds[i]:
                return _stop(out, out_row, n, j, counters, LEFT_BOUNDS)
        last = landing and stop == stops.shape[0] - 1
        if j < count and (times[j] <= t_new or last):
            _stages(system, t, h, y, k, a, c, stages + 1, extended, work, rates)
            counters[EVALUATIONS] += extended - stages - 1
            for i in range(n):
                delta_y = y_new[i] - y[i]
                f[0, i] = delta_y
                f[1, i] = h * k[0, i] - delta_y
                f[2, i] = 2.0 * delta_y - h * (k[stages, i] + k[0, i])
                for p in range(d.shape[0]):
                    total = 0.0
                    for q in range(d.shape[1]):
                        total += d[p, q] * k[q, i]
                    f[3 + p, i] = h * total
            first = j
            while j < count and (times[j] <= t_new or last):
                j += 1
            _write_samples(out, out_row, times, first, j, t, h, y, f)
        t = t_new
        for i in range(n):
            y[i] = y_new[i]
            k[0, i] = k[stages, i]
        if landing:
            stop += 1
    carry[TIME], carry[STEP] = t, h_abs
    for i in range(n):
        carry[2 + i] = y[i]
        carry[2 + n + i] = k[0, i]
    counters[NEXT_STOP], counters[NEXT_SAMPLE] = stop, j
    counters[STATUS] = FINISHED if stop == stops.shape[0] else RUNNING
    return j
