"""The rig's envelope: ABS on against ABS off over a grid of conditions.

For every point of a grid over one or two inputs (initial speed, control pressure, the
vertical loads) the same conditions run with the ECU on and off, and the adhesion
utilisation ε of :mod:`vdlab.abs_bench.utilisation` is measured. The three requirements
an anti-lock system must meet everywhere on the rig are checked per point
(:class:`EnvelopePoint`):

- **not later**: with ABS the drums stop no later and no farther than without, within one
  ECU cycle or 1 % (whichever is larger) — where the conventional brake locks no wheel,
  the ECU must stay out; a select-low pair of unequal wheels may be later by what
  select-low costs even an ideal controller (the closed-form bound of
  :mod:`vdlab.abs_bench.select_low_bound`, :attr:`EnvelopePoint.select_low_allowance`),
  and on a surface whose locked friction is above ε_min of its peak by what the utilisation
  requirement itself allows (:mod:`vdlab.abs_bench.locked_friction_bound`,
  :attr:`EnvelopePoint.locked_allowance`);
- **utilisation**: ε = z_AL / k_M ≥ :data:`MINIMUM_EPSILON` wherever ABS off locks a
  wheel (UNECE R13 Annex 13 asks 0.75 [7]);
- **no lock**: no wheel the ECU governs stays locked longer than :data:`LONGEST_LOCK`
  while the drums turn faster than the ECU's cut-out speed (select-high governs a pair by
  its better wheel and lets the other lock: that one is not counted, see
  :func:`longest_lock`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope_runs import (
    StopSummary,
    abs_off_stop,
    ecu_stayed_out,
    locked_slide,
    stop_summary,
)
from vdlab.abs_bench.layout import MODULATOR_WHEEL_INDICES, WHEEL_LABELS
from vdlab.abs_bench.locked_friction_bound import MINIMUM_EPSILON, locked_friction_allowance
from vdlab.abs_bench.parameters import RigParameters
from vdlab.abs_bench.select_low_bound import select_low_bound
from vdlab.abs_bench.utilisation import (
    PRESSURE_TOLERANCE,
    SweepSample,
    adhesion_coefficient,
    braking_rate,
    lock_pressure_guess,
)
from vdlab.errors import ParameterError, UnknownNameError, WorkBudgetError

ENVELOPE_AXES = {
    "initial_speed": "m/s",
    "control_pressure": "Pa",
    "vertical_load": "N",
    **{f"vertical_load_{label}": "N" for label in WHEEL_LABELS},
}
"""The inputs an envelope may vary, with their (SI) units."""

MAX_ENVELOPE_POINTS = 2500
"""Most grid points of one envelope [-] (a 50 × 50 grid; each point is two full stops and,
for each new load pattern or speed, a pressure sweep)."""

LONGEST_LOCK = 0.1
"""The longest a wheel may stay locked above the ECU's cut-out speed [s]."""

ENVELOPE_PRESSURE_TOLERANCE = PRESSURE_TOLERANCE
"""Width [Pa] to which an envelope's pressure sweep brackets the lock pressure."""

HEAT_MAP_TIME_STEP = 1.0e-3
"""The integration step of the ABS page's heat map [s], 4 × the paper rig's 0.25 ms: the
9 × 7 map in a third to a half of the time. Against the full step over the 9 × 7
load × pressure grid of the paper rig on drum, asphalt-dry, snow, magic-formula-dry and
cobblestone-wet (``benchmarks/abs_heat_map.py``): the distance gain within 0.03, ε within
0.08, the ABS-off stop within 2.6 %, k_M within 1.1 %, no requirement's verdict changed.
That is the size of the ECU's own sensitivity: a 0.1 % change of the loads at the full
step moves the gain by up to 0.05 and ε by up to 0.16 (one threshold crossed a cycle
earlier changes a whole ABS cycle). The CLI's envelope keeps the rig's step."""

RELATIVE_TOLERANCE = 0.01
"""ABS on may stop this much later or farther than ABS off, as a fraction [-] (or one ECU
cycle, or the distance covered in one, whichever is larger)."""


def _lock_spans(run, mask, i):
    edges = np.diff(np.concatenate(([0], mask[:, i].astype(np.int8), [0])))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    return [
        float(run.time[end - 1] - run.time[start]) for start, end in zip(starts, ends, strict=True)
    ]


def longest_lock(run, above_speed: float) -> float:
    """The longest time a wheel the ECU governs stays locked (true slip >= lock slip) while
    the drums turn faster than ``above_speed`` [s].

    Every wheel counts, except that a modulator set to select-high governs by its
    better-gripping wheel and lets the other lock by design [6]: for such a pair the
    better of its two wheels counts.
    """
    p = run.parameters
    mask = (run.slip >= p.lock_slip) & (run.vehicle_speed[:, None] > above_speed)
    per_wheel = [max(_lock_spans(run, mask, i), default=0.0) for i in range(mask.shape[1])]
    selects = (p.ecu.rear_select, p.ecu.select, p.ecu.select)  # MA, MB, MC
    longest = 0.0
    for select, pair in zip(selects, MODULATOR_WHEEL_INDICES, strict=True):
        values = [per_wheel[i] for i in pair]
        longest = max(longest, min(values) if select == "high" else max(values))
    return longest


@dataclass(frozen=True)
class EnvelopePoint:
    """One grid point of an envelope.

    Attributes
    ----------
    x, y : float
        The point's values of the two inputs (SI; ``y`` is NaN for a one-axis envelope).
    stopping_time_off, stopping_time_on : float or None
        Stopping times without and with ABS [s] (None: not stopped within the run).
    stopping_distance_off, stopping_distance_on : float
        Stopping distances [m].
    abs_off_locks : bool
        Whether a wheel locks without ABS.
    k_peak, z_abs, epsilon : float or None
        R13's adhesion coefficient, the ABS braking rate and their ratio [-] (None when
        the drums do not slow to 0.4 v0 within the run).
    longest_lock : float
        The longest lock of a wheel with ABS while the drums turn faster than the cut-out
        speed [s].
    cycle_time : float
        The ECU cycle [s], for the "not later" tolerance.
    initial_speed : float
        [m/s], for the distance tolerance.
    select_low_allowance : float
        ``(ideal force) / (select-low bound)`` >= 1 (:mod:`~vdlab.abs_bench.select_low_bound`):
        "not later" compares ABS on with ABS off's stopping time and distance times this
        (1 unless a select-low pair has unequal wheels) [-].
    locked_allowance : float
        ``(Σ μ_locked F_z + drag) / (ε_min Σ μ_peak F_z + drag)`` >= 1
        (:mod:`~vdlab.abs_bench.locked_friction_bound`): on a surface whose locked friction
        is above ε_min of its peak, how much later than locked wheels the utilisation
        requirement lets ABS on stop; "not later" uses the product of the two [-].
    """

    x: float
    y: float
    stopping_time_off: float | None
    stopping_time_on: float | None
    stopping_distance_off: float
    stopping_distance_on: float
    abs_off_locks: bool
    k_peak: float | None
    z_abs: float | None
    epsilon: float | None
    longest_lock: float
    cycle_time: float
    initial_speed: float
    select_low_allowance: float = 1.0
    locked_allowance: float = 1.0

    @property
    def allowance(self) -> float:
        """The factor on ABS off's stop that "not later" compares with:
        :attr:`select_low_allowance` × :attr:`locked_allowance` [-] (an ABS that uses its
        select-low bound at 0.80 against locked wheels: F_locked / (0.80 F_select), each
        factor 1 where its case does not apply)."""
        return self.select_low_allowance * self.locked_allowance

    @property
    def distance_gain(self) -> float:
        """``1 - d_on / d_off``: the share of the stopping distance ABS saves [-]."""
        return 1.0 - self.stopping_distance_on / self.stopping_distance_off

    @property
    def lateness(self) -> float:
        """How much later or farther ABS on stops than ABS off (times
        :attr:`allowance`), in units of the allowed tolerance [-]; at most 1
        meets the requirement (inf if only ABS on failed to stop)."""
        if self.stopping_time_on is None:
            return 0.0 if self.stopping_time_off is None else math.inf
        if self.stopping_time_off is None:
            return -math.inf
        # a select-low ECU stops at best at its bound; an ideal brake at the ideal one:
        # ABS on must use its bound at least as well as ABS off uses the adhesion
        time_off = self.allowance * self.stopping_time_off
        distance_off = self.allowance * self.stopping_distance_off
        time_tolerance = max(self.cycle_time, RELATIVE_TOLERANCE * time_off)
        distance_tolerance = max(
            RELATIVE_TOLERANCE * distance_off, self.initial_speed * self.cycle_time
        )
        return max(
            (self.stopping_time_on - time_off) / time_tolerance,
            (self.stopping_distance_on - distance_off) / distance_tolerance,
        )

    @property
    def meets_not_later(self) -> bool:
        """ABS on stops no later and no farther than ABS off (within the tolerance)."""
        return self.lateness <= 1.0

    @property
    def meets_utilisation(self) -> bool:
        """ε ≥ :data:`MINIMUM_EPSILON`, or ABS off locks no wheel."""
        if not self.abs_off_locks:
            return True
        return self.epsilon is not None and self.epsilon >= MINIMUM_EPSILON

    @property
    def meets_no_lock(self) -> bool:
        """No wheel locked longer than :data:`LONGEST_LOCK` above the cut-out speed."""
        return self.longest_lock <= LONGEST_LOCK

    def to_json_dict(self) -> dict:
        """The point as plain numbers (the CLI's ``--json`` rows)."""
        return {
            "x": self.x,
            "y": None if math.isnan(self.y) else self.y,
            "stopping_time_off": self.stopping_time_off,
            "stopping_time_on": self.stopping_time_on,
            "stopping_distance_off": self.stopping_distance_off,
            "stopping_distance_on": self.stopping_distance_on,
            "distance_gain": self.distance_gain,
            "abs_off_locks": self.abs_off_locks,
            "k_peak": self.k_peak,
            "z_abs": self.z_abs,
            "epsilon": self.epsilon,
            "longest_lock": self.longest_lock,
            "meets_not_later": self.meets_not_later,
            "meets_utilisation": self.meets_utilisation,
            "meets_no_lock": self.meets_no_lock,
            "select_low_allowance": self.select_low_allowance,
            "locked_allowance": self.locked_allowance,
        }


@dataclass(frozen=True)
class EnvelopeResult:
    """An envelope: the grid and its points (row-major: ``y`` outer, ``x`` inner).

    Attributes
    ----------
    x_name, y_name : str
        The inputs (keys of :data:`ENVELOPE_AXES`; ``y_name`` is None for one axis).
    x_values, y_values : tuple of float
        The grid's values (SI).
    points : tuple of EnvelopePoint
    """

    x_name: str
    x_values: tuple
    y_name: str | None
    y_values: tuple
    points: tuple

    def grid(self, name: str) -> np.ndarray:
        """A quantity of every point (an :class:`EnvelopePoint` attribute or property) as a
        (len(y), len(x)) array; None becomes NaN."""
        values = [getattr(point, name) for point in self.points]
        array = np.array([np.nan if v is None else float(v) for v in values])
        return array.reshape(max(1, len(self.y_values)), len(self.x_values))

    def worst(self) -> dict:
        """The worst point of each requirement: ``{"lateness", "epsilon", "longest_lock"}``
        → (value, point)."""
        locked = [p for p in self.points if p.abs_off_locks and p.epsilon is not None]
        out = {
            "lateness": max(((p.lateness, p) for p in self.points), key=lambda item: item[0]),
            "longest_lock": max(
                ((p.longest_lock, p) for p in self.points), key=lambda item: item[0]
            ),
        }
        if locked:
            out["epsilon"] = min(((p.epsilon, p) for p in locked), key=lambda item: item[0])
        return out

    def to_json_dict(self) -> dict:
        """``{"x", "y", "points"}`` with each axis ``{"name", "unit", "values"}``."""
        axes = {"x": (self.x_name, self.x_values), "y": (self.y_name, self.y_values)}
        out = {
            key: None if name is None else {
                "name": name, "unit": ENVELOPE_AXES[name], "values": list(values)
            }
            for key, (name, values) in axes.items()
        }  # fmt: skip
        out["points"] = [point.to_json_dict() for point in self.points]
        return out

    def plot(self):
        """The heat maps of the distance gain and ε (a matplotlib Figure)."""
        from vdlab.plotting.abs import plot_envelope

        return plot_envelope(self)

    def __repr__(self) -> str:
        y = f", {self.y_name} x {len(self.y_values)}" if self.y_name else ""
        return f"EnvelopeResult({self.x_name} x {len(self.x_values)}{y}, {len(self.points)} points)"


def _conditions(name: str, value: float) -> dict:
    if name.startswith("vertical_load_"):
        return {"wheel_loads": {name[len("vertical_load_") :]: value}}
    return {name: value}


def _check_axis(name, values):
    if name not in ENVELOPE_AXES:
        raise UnknownNameError(
            f"axis = {name!r} is not known; choose one of: {', '.join(ENVELOPE_AXES)}",
            "axis",
            name,
        )
    values = tuple(float(v) for v in values)
    if not values:
        raise ParameterError(f"{name}: an envelope axis needs at least one value", name)
    return values


def _sweep_key(rig: RigParameters):
    # the adhesion coefficient does not depend on the control pressure or the ECU
    return rig.replace(pneumatics__control_pressure=0.0, ecu__enabled=False)


def evaluate_point(rig: RigParameters, k_cache: dict | None = None) -> dict:
    """Run ``rig`` with the ECU on and off and measure ε; returns the fields of an
    :class:`EnvelopePoint` except ``x`` and ``y``. ``k_cache`` keeps the pressure sweeps
    of conditions already seen (a dict, filled in).

    One point on its own, with R13's full pressure sweep (:data:`PRESSURE_TOLERANCE`);
    :func:`evaluate_group` evaluates the points of a grid that share a sweep together,
    several times faster.
    """
    from vdlab.abs_bench.rig import run_parameters

    off = run_parameters(rig.replace(ecu__enabled=False))
    on = run_parameters(rig.replace(ecu__enabled=True))
    key = _sweep_key(rig)
    cache = k_cache if k_cache is not None else {}
    if key not in cache:
        cache[key] = adhesion_coefficient(rig)[0]
    return _fields(rig, on, off.metrics, cache[key], select_low_bound(rig).allowance,
                   locked_friction_allowance(rig))  # fmt: skip


def _fields(rig, on, off_metrics, k_peak, allowance, locked_allowance) -> dict:
    z_abs = braking_rate(on)
    epsilon = None if z_abs is None or not k_peak > 0.0 else z_abs / k_peak
    return {
        "stopping_time_off": off_metrics.stopping_time,
        "stopping_time_on": on.metrics.stopping_time,
        "stopping_distance_off": off_metrics.stopping_distance,
        "stopping_distance_on": on.metrics.stopping_distance,
        "abs_off_locks": off_metrics.first_lock_time is not None,
        "k_peak": k_peak if k_peak > 0.0 else None,
        "z_abs": z_abs,
        "epsilon": epsilon,
        "longest_lock": longest_lock(on, rig.ecu.cutout_speed),
        "cycle_time": rig.ecu.cycle_time,
        "initial_speed": rig.initial_speed,
        "select_low_allowance": allowance,
        "locked_allowance": locked_allowance,
    }


def evaluate_group(rigs, pressure_tolerance: float = ENVELOPE_PRESSURE_TOLERANCE) -> list:
    """The fields of :class:`EnvelopePoint` (as :func:`evaluate_point`) for points that
    differ only in their control pressure, so that they share R13's pressure sweep.

    Faster than one :func:`evaluate_point` each, with the same runs:

    - where the ECU stayed out (:func:`ecu_stayed_out`), the ECU-on run is the ABS-off
      run as well (no second run);
    - an ABS-off run that locks every wheel is simulated only until every wheel stands
      still, the locked slide after it in closed form (:func:`abs_off_stop`);
    - the ABS-off runs are constant-pressure runs, samples of the pressure sweep: they
      bracket the lock pressure, and the sweep bisects only between the two grid
      pressures that bracket it, to ``pressure_tolerance`` (:data:`ENVELOPE_PRESSURE_TOLERANCE`),
      each of its runs ending at its first lock (all the sweep needs of a run that locks).
    """
    from vdlab.abs_bench.rig import run_parameters

    rigs = list(rigs)
    if not rigs:
        return []
    key = _sweep_key(rigs[0])
    if any(_sweep_key(rig) != key for rig in rigs[1:]):
        raise ParameterError("rigs: the points of a group may differ only in control_pressure",
                             "rigs")  # fmt: skip
    runs = []
    samples = []
    for rig in rigs:
        on = run_parameters(rig.replace(ecu__enabled=True))
        if ecu_stayed_out(on):
            off, sample = stop_summary(on), SweepSample.of_run(on)
        else:
            off, sample = abs_off_stop(rig)
        samples.append(sample)
        runs.append((rig, on, off))
    k_peak = adhesion_coefficient(
        rigs[0], samples, pressure_tolerance, guess=lock_pressure_guess(rigs[0]),
        end_at_lock=True,
    )[0]  # fmt: skip
    # loads, surfaces and select modes are the group's own: one bound for all its points
    allowance = select_low_bound(rigs[0]).allowance
    locked = locked_friction_allowance(rigs[0])
    return [_fields(rig, on, off_metrics, k_peak, allowance, locked)
            for rig, on, off_metrics in runs]  # fmt: skip


@dataclass(frozen=True)
class EnvelopePlan:
    """An envelope's grid before it is run: the axes, the rig of every point and the
    groups of points that share a pressure sweep (:func:`plan_envelope`).

    Attributes
    ----------
    x_name, x_values, y_name, y_values
        As :class:`EnvelopeResult`.
    rigs : tuple of RigParameters
        Every point's rig, row-major (``y`` outer, ``x`` inner).
    groups : tuple of tuple of int
        Indices into ``rigs`` of the points evaluated together (:func:`evaluate_group`);
        each is one unit of work, and they may run in parallel.
    """

    x_name: str
    x_values: tuple
    y_name: str | None
    y_values: tuple
    rigs: tuple
    groups: tuple

    @property
    def coordinates(self) -> list:
        """``(x, y)`` of every point, in the order of :attr:`rigs` (y NaN for one axis)."""
        return [(x, y) for y in (self.y_values or (math.nan,)) for x in self.x_values]

    def result(self, fields: list) -> EnvelopeResult:
        """The result from every point's fields (in the order of :attr:`rigs`)."""
        points = tuple(
            EnvelopePoint(x=x, y=y, **point)
            for (x, y), point in zip(self.coordinates, fields, strict=True)
        )
        return EnvelopeResult(self.x_name, self.x_values, self.y_name, self.y_values, points)


def plan_envelope(
    rig: RigParameters, x: tuple, y: tuple | None = None, preview_time_step: float | None = None
) -> EnvelopePlan:
    """The grid of :func:`envelope` (checked against :data:`MAX_ENVELOPE_POINTS`), with
    its points grouped by pressure sweep.

    ``preview_time_step`` [s], if given and coarser than the rig's integration step,
    replaces it in every point (the page's preview, :data:`HEAT_MAP_TIME_STEP`) — unless
    the rig's ECU cycle or output step is no whole multiple of it: then the rig's step
    stays.
    """
    if preview_time_step is not None and preview_time_step > rig.time_step:
        try:
            rig = rig.replace(time_step=preview_time_step)
        except ParameterError:
            pass  # the cycle or output step is no multiple of the preview step
    x_name, x_values = x[0], _check_axis(*x)
    y_name, y_values = (None, ()) if y is None else (y[0], _check_axis(*y))
    if y_name is not None and y_name == x_name:
        raise ParameterError(f"y = {y_name!r}: the two axes must be different inputs", "y")
    count = len(x_values) * max(1, len(y_values))
    if count > MAX_ENVELOPE_POINTS:
        raise WorkBudgetError(
            f"x: the grid has {count} points, more than the budget of {MAX_ENVELOPE_POINTS}; "
            "use fewer values (a larger STEP)",
            "x",
        )
    rigs = []
    for y_value in y_values or (math.nan,):
        for x_value in x_values:
            changes = _conditions(x_name, x_value)
            if y_name is not None:
                extra = _conditions(y_name, y_value)
                if "wheel_loads" in extra and "wheel_loads" in changes:
                    changes["wheel_loads"] = {**changes["wheel_loads"], **extra["wheel_loads"]}
                else:
                    changes.update(extra)
            rigs.append(_apply(rig, changes))
    groups: dict = {}
    for index, point_rig in enumerate(rigs):
        groups.setdefault(_sweep_key(point_rig), []).append(index)
    return EnvelopePlan(x_name, x_values, y_name, y_values, tuple(rigs),
                        tuple(tuple(group) for group in groups.values()))  # fmt: skip


def envelope(
    rig: RigParameters,
    x: tuple,
    y: tuple | None = None,
    progress=None,
    pressure_tolerance: float = ENVELOPE_PRESSURE_TOLERANCE,
    preview_time_step: float | None = None,
) -> EnvelopeResult:
    """ABS on against ABS off over a grid of one or two inputs.

    Parameters
    ----------
    rig : RigParameters
        The rig and every other condition.
    x, y : (name, values)
        An input of :data:`ENVELOPE_AXES` and its values (SI: m/s, Pa, N).
    progress : callable, optional
        Called with (points done, points in all) after each group of points
        (:func:`evaluate_group`).
    pressure_tolerance : float
        Width [Pa] to which R13's pressure sweep brackets the lock pressure (default
        :data:`ENVELOPE_PRESSURE_TOLERANCE`).
    preview_time_step : float, optional
        A coarser integration step for every run [s] (:func:`plan_envelope`; default the
        rig's own; :data:`HEAT_MAP_TIME_STEP` for a quick preview, its accuracy stated
        there).

    Raises
    ------
    WorkBudgetError
        More than :data:`MAX_ENVELOPE_POINTS` points.
    """
    plan = plan_envelope(rig, x, y, preview_time_step)
    fields: list = [None] * len(plan.rigs)
    done = 0
    for group in plan.groups:
        for index, point in zip(
            group, evaluate_group([plan.rigs[i] for i in group], pressure_tolerance), strict=True
        ):
            fields[index] = point
        done += len(group)
        if progress is not None:
            progress(done, len(plan.rigs))
    return plan.result(fields)


def _apply(rig, changes):
    # a per-wheel load on top of an all-wheels load: the all-wheels value first
    loads = changes.pop("wheel_loads", None)
    if "vertical_load" in changes:
        rig = apply_conditions(rig, vertical_load=changes.pop("vertical_load"))
    return apply_conditions(rig, wheel_loads=loads, **changes)


__all__ = [
    "ENVELOPE_AXES",
    "HEAT_MAP_TIME_STEP",
    "EnvelopePlan",
    "EnvelopePoint",
    "EnvelopeResult",
    "StopSummary",
    "abs_off_stop",
    "ecu_stayed_out",
    "envelope",
    "evaluate_group",
    "evaluate_point",
    "locked_slide",
    "longest_lock",
    "plan_envelope",
]
