"""Plotted traces decimated to what the screen can show, keeping every peak.

A browser draws at most a few points per horizontal pixel; sending more costs transfer
and drawing time and shows nothing new. Each trace is cut to about
:data:`POINTS_PER_PIXEL` points per pixel of the plot's width with MinMaxLTTB
(``tsdownsample``): the minimum and maximum of every bucket are kept, then
largest-triangle-three-buckets picks among them, so a peak or a spike is never lost.
Exports and the feedback always use every sample; only what is drawn is decimated, and a
zoom re-decimates the visible window from the full data. A long run's overview, which is
decimated again for drawing, keeps each bucket's minimum and maximum alone
(:func:`bucket_extremes`, one pass over each column).
"""

from __future__ import annotations

import numpy as np
from tsdownsample import MinMaxDownsampler, MinMaxLTTBDownsampler, NaNMinMaxLTTBDownsampler

POINTS_PER_PIXEL = 2
"""Points kept per horizontal pixel of a plot."""

DEFAULT_PLOT_PIXELS = 1000
"""Plot width assumed before the browser has reported one [pixels] (wider than any
plot of the pages at 1366 x 768; a wider screen reports its own)."""

_MINMAX_LTTB = MinMaxLTTBDownsampler()
_NAN_MINMAX_LTTB = NaNMinMaxLTTBDownsampler()
_MINMAX = MinMaxDownsampler()


def target_points(pixels: int | None) -> int:
    """Points to keep per trace for a plot ``pixels`` wide (at least 100)."""
    width = DEFAULT_PLOT_PIXELS if not pixels or pixels <= 0 else int(pixels)
    return max(100, POINTS_PER_PIXEL * width)


def decimated_indices(traces, points: int, start: int = 0, stop: int | None = None):
    """Sample indices that keep every trace's shape within ``points`` per trace.

    Parameters
    ----------
    traces : sequence of 1-d arrays
        Columns sampled at the same uniformly spaced instants (time histories).
    points : int
        Points to keep per trace (the union over traces can hold up to ``len(traces)``
        times as many).
    start, stop : int
        The window of samples to keep (default: all).

    Returns
    -------
    numpy.ndarray of int64
        Sorted, unique indices into the full arrays, always including the window's first
        and last sample and each trace's largest and smallest value in the window.
    """
    traces = [np.asarray(trace) for trace in traces]
    size = traces[0].size if traces else 0
    stop = size if stop is None else max(0, min(int(stop), size))
    start = max(0, min(int(start), stop))
    count = stop - start
    if count <= points or points < 4:
        return np.arange(start, stop, dtype=np.int64)
    # MinMaxLTTB needs an even number of output points of at least 4.
    n_out = points - points % 2
    picked = [np.array([start, stop - 1], dtype=np.int64)]
    for trace in traces:
        window = np.ascontiguousarray(trace[start:stop])
        found = _extremes(window)
        if found is None:
            continue
        sampler = _MINMAX_LTTB if found[2] else _NAN_MINMAX_LTTB
        indices = sampler.downsample(window, n_out=n_out)
        # LTTB picks one point per bucket among the buckets' extremes, which can pass over
        # the window's own maximum or minimum: those are always kept.
        extremes = found[:2]
        picked.append(np.asarray(indices, dtype=np.int64) + start)
        picked.append(np.asarray(extremes, dtype=np.int64) + start)
    return np.unique(np.concatenate(picked))


def bucket_extremes(traces, points: int):
    """Sample indices of each trace's minimum and maximum in each of ``points / 2`` equal
    buckets, and the first and last sample: at most ``points + 2`` per trace.

    Every trace's extremes are kept by construction, and a bucket of NaN keeps a NaN (a
    diverged run's gap stays visible). One pass over each column: 0.55 ms for 1e6
    float64 samples against 2.4 ms for :func:`decimated_indices` (MinMaxLTTB and the
    extremes' own search), measured on the development machine; for a long run's
    overview of 24 columns that was 50 ms of a redraw.
    """
    traces = [np.ascontiguousarray(trace) for trace in traces]
    size = traces[0].size if traces else 0
    if size <= points or points < 4:
        return np.arange(size, dtype=np.int64)
    n_out = points - points % 2
    picked = [np.array([0, size - 1], dtype=np.int64)]
    picked += [np.asarray(_MINMAX.downsample(trace, n_out=n_out), dtype=np.int64)
               for trace in traces]  # fmt: skip
    return np.unique(np.concatenate(picked))


def window_of(time, low: float | None, high: float | None, margin: float = 0.05):
    """``(start, stop)`` sample indices of the instants in ``[low, high]`` of the sorted
    array ``time``, widened by ``margin`` of the window on each side (so a small pan does
    not show an empty edge). None bounds mean the whole run."""
    size = len(time)
    if low is None or high is None or not high > low or size == 0:
        return 0, size
    pad = margin * (high - low)
    start = int(np.searchsorted(time, low - pad, side="left"))
    stop = int(np.searchsorted(time, high + pad, side="right"))
    return max(0, start - 1), min(size, stop + 1)


def strided_indices(traces, points: int):
    """Every k-th sample (about ``points`` in all), the last one, and each trace's minimum
    and maximum: a cheap selection for a faded reference line that keeps every extreme."""
    traces = [np.asarray(trace) for trace in traces]
    size = traces[0].size if traces else 0
    if size <= points:
        return np.arange(size, dtype=np.int64)
    stride = -(-size // points)
    picked = [np.arange(0, size, stride, dtype=np.int64), np.array([size - 1], dtype=np.int64)]
    for trace in traces:
        found = _extremes(trace)
        if found is not None:
            picked.append(np.array(found[:2], dtype=np.int64))
    return np.unique(np.concatenate(picked))


def _extremes(values):
    """``(index of the minimum, index of the maximum, all finite)`` of ``values``, NaN
    ignored; None if no value is finite.

    ``nanargmin`` copies the array to replace its NaN, which was half of the decimation's
    time for a 1e6-sample run; a trace without NaN (the usual case) is searched in place.
    """
    low, high = int(np.argmin(values)), int(np.argmax(values))
    if np.isfinite(values[low]) and np.isfinite(values[high]):
        # argmin/argmax point at a NaN if there is one, at an infinity if there is one:
        # both finite means every value is.
        return low, high, True
    finite = np.isfinite(values)
    if not finite.any():
        return None
    return int(np.nanargmin(values)), int(np.nanargmax(values)), False
