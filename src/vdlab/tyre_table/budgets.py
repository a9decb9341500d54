"""Work budgets of the tyre lab: each run's work estimated from its inputs, refused if too big.

The unit of work is a *bristle update*: one element of one strip advanced once (a step of
the table in the transient, a pass of the steady marching). On the shared development
machine the kernels do about 6e7 of them per second, so :data:`MAX_BRISTLE_UPDATES`
(1e8) bounds a run to a few seconds; the lab's largest documented experiment (1.2 m of
travel at 3 deg camber, 15 strips, 200 elements) needs 3.3e6. Output rows are bounded by
:data:`vdlab.budget.MAX_SAMPLES` and :data:`vdlab.budget.MAX_OUTPUT_BYTES`.
"""

from __future__ import annotations

import math

from vdlab.budget import MAX_OUTPUT_BYTES, MAX_SAMPLES, require_within_budget

MAX_BRISTLE_UPDATES = 100_000_000
"""Largest number of bristle updates of one run or sweep [-] (a few seconds of kernel time,
30 times the largest documented experiment)."""

FREE_ROLLING_PASSES = 10
"""Marching passes of one steady point with camber [-]: the free-rolling longitudinal slip is
solved by the Illinois method, which takes 8-10 passes on the presets (measured; at most
102, so a run never takes more than ten times its estimate)."""

MAX_LIST_POINTS = 100_000
"""Largest number of values in one list option (``--slip-angles-deg``, ``--loads``, ...) [-]:
a 0.001 deg step over ±50 deg; beyond it the list is a typing slip."""

BYTES_PER_ROW = 8 * 11
"""Bytes of one sweep row in memory (eleven 8-byte columns) [bytes]."""


def steady_work(points: int, strips: int, elements: int, cambered: bool) -> float:
    """Bristle updates of ``points`` steady states of a patch of ``strips`` x ``elements``."""
    passes = 1 + (FREE_ROLLING_PASSES if cambered else 0)
    return float(points) * strips * elements * passes


def require_steady_budget(parameter: str, points: int, strips: int, elements: int, cambered):
    """Refuse a steady sweep whose work exceeds :data:`MAX_BRISTLE_UPDATES`; the error names
    ``parameter`` (the list), or ``strips``/``elements`` when one patch alone is too much."""
    if steady_work(1, strips, elements, cambered) > MAX_BRISTLE_UPDATES:
        # one point is over the budget: the patch, not the list; name its larger factor
        # against the lab's usual patch (200 elements, 15 strips)
        parameter = "strips" if strips / 15 > elements / 200 else "elements"
    require_within_budget(
        parameter,
        steady_work(points, strips, elements, cambered),
        MAX_BRISTLE_UPDATES,
        "bristle updates",
        "use fewer slip angles, loads or cambers, or fewer elements or strips",
    )


def require_rows_budget(parameter: str, rows: float) -> None:
    """Refuse a table of more than :data:`~vdlab.budget.MAX_SAMPLES` rows (or 1 GiB)."""
    require_within_budget(
        parameter, rows, MAX_SAMPLES, "output rows", "use fewer values in the lists"
    )
    require_within_budget(
        parameter,
        rows * BYTES_PER_ROW,
        MAX_OUTPUT_BYTES,
        "bytes of output",
        "use fewer values in the lists",
    )


def transient_steps(travel: float, element_length: float, slip_angle: float) -> int:
    """Table steps of a transient run: the tread moves back one element per step."""
    per_step = element_length / math.cos(slip_angle)
    return int(math.ceil(travel / per_step - 1e-9))


def require_transient_budget(travel, element_length, slip_angle, strips, elements) -> int:
    """The number of steps of a transient run, refused (naming ``travel``) when its bristle
    updates exceed :data:`MAX_BRISTLE_UPDATES` or its rows :data:`~vdlab.budget.MAX_SAMPLES`.
    """
    per_step = element_length / math.cos(slip_angle)
    estimate = travel / per_step  # a float: no overflow for any finite travel
    advice = "shorten travel or use fewer elements or strips"
    require_within_budget(
        "travel", estimate * strips * elements, MAX_BRISTLE_UPDATES, "bristle updates", advice
    )
    require_within_budget("travel", estimate, MAX_SAMPLES, "output samples", advice)
    return transient_steps(travel, element_length, slip_angle)
